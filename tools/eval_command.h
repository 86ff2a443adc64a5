// ldy eval: the paper's metrics for one or more prediction files against a
// folder's ground truth, side by side (docs/evaluation.md).
#pragma once

#include <string>
#include <vector>

namespace ldy::tools {

struct EvalOptions {
  std::string data_dir;              // folder with groundtruth.jsonl
  std::vector<std::string> predictions;
  std::vector<std::string> names;    // optional, one per prediction file
  std::string out_dir;
  bool missing_as_miss = false;      // a frame without a prediction line counts as a miss
  bool quiet = false;

  // Throws std::invalid_argument naming the first bad option.
  void check() const;
};

int run_eval(const EvalOptions& options);

}  // namespace ldy::tools
