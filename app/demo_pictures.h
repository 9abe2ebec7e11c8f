// The pictures `aquaform demo` adds to its output folder after a completed run (2D or 3D).
#pragma once
#include "types.h"

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace aq::app {

// Reads the run in dir (frames/NNNN.png or NNNN.obj, metrics.csv and, when present, scene.json
// for the frames' times and the domain, and target.obj) and writes
//   dir/strip.png: frames side by side, the first, those nearest `times` (by default 0.3 s, 1 s, 2.5 s), and
//                  the last (a frame picked twice on a short run is shown once), each about 256 px
//                  wide under a label "t = 1.0 s   IoU 0.81" (IoU from the metrics.csv row nearest
//                  the frame's time); 3D frames are drawn by sim3d/mesh_picture.h from a fixed
//                  camera, the target translucent over them;
//   dir/iou.png:   iou_target against t under `title`, with goal_iou as a dashed line (none when
//                  goal_iou <= 0); not written, and false returned, when the run had no target.
// Throws std::runtime_error naming the file that is missing, unreadable or cannot be written.
// A 3D run's surface (an OBJ frame or final_liquid.obj) drawn from the fixed camera of
// sim3d/mesh_picture.h in the domain [0, domain], with run_dir/target.obj translucent over it when
// the run has one; an OBJ without vertices (no liquid left) draws the box alone. Throws
// std::runtime_error naming a file that cannot be read as a mesh.
cv::Mat run_mesh_picture(const std::string& liquid_obj, const std::string& run_dir, const Vec<3>& domain);

bool write_demo_pictures(const std::string& dir, const std::string& title, double goal_iou,
                         const std::vector<double>& times = {0.3, 1.0, 2.5});

}  // namespace aq::app
