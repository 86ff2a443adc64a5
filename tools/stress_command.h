// ldy stress: the far-distance stress test. Renders sweeps with fixed seeds
// (altitude 10-120 m, fog visibility, wind, sun elevation, shutter time,
// distractor count), runs every method on the same frames, and reports
// recall and centre error along each sweep and the breaking points in
// altitude (docs/evaluation.md).
#pragma once

#include <string>
#include <vector>

#include "tracker/methods.h"

namespace ldy::tools {

struct StressOptions {
  std::string model;        // ONNX for the ldy methods (default: the shipped one)
  std::string out_dir;
  std::vector<std::string> methods = tracker::stress_default_methods();  // names of tracker/methods.h
  std::vector<std::string> sweeps = {"altitude", "fog", "wind", "sun", "shutter", "distractors"};
  int frames = 13;          // frames per sweep point (a 0.4 s stretch of descent at 30 fps)
  unsigned seed = 1;
  std::string ground = "concrete";  // the ground texture of every scene: concrete, grass, asphalt, ...
  bool quick = false;       // two points per sweep (tests)
  bool realtime = false;    // also run each method in real time (ldy track --realtime), reported as <method>-rt
  bool quiet = false;

  // Throws std::invalid_argument naming the first bad option.
  void check() const;
};

int run_stress(const StressOptions& options);

}  // namespace ldy::tools
