// The pictures `aquaform demo` (2D) adds to its output folder after a completed run.
#pragma once
#include <string>

namespace aq::app {

// Reads the run in dir (frames/NNNN.png, metrics.csv and, when present, scene.json for the frames'
// times) and writes
//   dir/strip.png: five frames side by side, the first, those nearest t = 0.3 s, 1 s and 2.5 s, and
//                  the last (a frame picked twice on a short run is shown once), each about 256 px
//                  wide under a label "t = 1.0 s   IoU 0.81" (IoU from the metrics.csv row nearest
//                  the frame's time);
//   dir/iou.png:   iou_target against t, with the 0.92 goal of issue #4 as a dashed line.
// Throws std::runtime_error naming the file that is missing, unreadable or cannot be written.
void write_demo_pictures(const std::string& dir);

}  // namespace aq::app
