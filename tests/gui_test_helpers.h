// Shared by the GUI worker tests: waiting on the simulation thread.
#pragma once
#include "sim_worker.h"

#include <chrono>
#include <thread>

namespace aq::test {

// Polls the worker until pred(status) holds or 120 s pass (a generous bound: CI runs tests in parallel).
template <class P> gui::WorkerStatus wait_for(const gui::SimWorker& w, P pred) {
    const auto t0 = std::chrono::steady_clock::now();
    for (;;) {
        const gui::WorkerStatus s = w.status();
        if (pred(s) || std::chrono::steady_clock::now() - t0 > std::chrono::seconds(120)) return s;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
}

}  // namespace aq::test
