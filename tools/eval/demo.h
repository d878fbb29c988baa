// `hakobu demo` / `make demo`: the robot models the box, approaches its
// back without touching it and pushes it 40 cm forward, headless.  Writes
// into out_dir: summary.txt, trajectory.png, frames/frame_NNN.png
// (annotated top-down frames), demo.hlog (a hakobu log: every message,
// ground truth and annotations).  This is the plan-level world
// (`hakobu demo --world plan`); the default, `--world sim`, runs the MuJoCo
// closed loop (tools/simdemo/sim_demo.h).  The summary says which world ran.
#pragma once

#include <string>

namespace hakobu::eval {

struct DemoResult {
  bool goto_ok = false, push_ok = false;
  double goto_error_mm = 0.0, goto_error_deg = 0.0;
  double pushed_mm = 0.0, push_heading_deg = 0.0;
  int contacts_during_approach = 0;
  double sim_s = 0.0;
  std::string summary;   // the text of summary.txt
};

// false (and *error) when the output cannot be written.
bool runDemo(const std::string& out_dir, DemoResult* result, std::string* error);

}  // namespace hakobu::eval
