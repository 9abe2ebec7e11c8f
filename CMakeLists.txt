cmake_minimum_required(VERSION 3.20)
project(aquaform VERSION 0.1.0 LANGUAGES CXX)

option(AQ_BUILD_GUI "Build the GLFW + Dear ImGui front end" ON)
option(AQ_BUILD_TESTS "Build the doctest suite" ON)
option(AQ_WERROR "Treat warnings as errors" OFF)
option(AQ_SANITIZE "Build with address,undefined sanitizers" OFF)
option(AQ_OPENMP "Parallelize kernels with OpenMP" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Warnings through an interface target (ARCHITECTURE.md "Build").
add_library(aq_warnings INTERFACE)
target_compile_options(aq_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(AQ_WERROR)
  target_compile_options(aq_warnings INTERFACE -Werror)
endif()
if(AQ_SANITIZE)
  target_compile_options(aq_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(aq_warnings INTERFACE -fsanitize=address,undefined)
endif()

# Dependencies: Debian packages only (STACK.md); nothing is downloaded.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
if(AQ_OPENMP)
  find_package(OpenMP REQUIRED)
else()
  target_compile_options(aq_warnings INTERFACE -Wno-unknown-pragmas)  # the omp pragmas stay, unused
endif()
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(TinyGLTF REQUIRED)
# OpenVDB ships only a find module (STACK.md), which needs Boost's iostreams too.
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)

add_subdirectory(src)
add_subdirectory(sim2d)
add_subdirectory(sim3d)
add_subdirectory(gui)
add_subdirectory(app)

if(AQ_BUILD_TESTS)
  find_package(doctest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
