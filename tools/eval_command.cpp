#include "tools/eval_command.h"

#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "evaluation/report.h"

namespace ldy::tools {

namespace fs = std::filesystem;

void EvalOptions::check() const {
  if (predictions.empty()) throw std::invalid_argument("give at least one --pred file");
  if (!names.empty() && names.size() != predictions.size())
    throw std::invalid_argument("give one --name per --pred file, or none");
}

int run_eval(const EvalOptions& options) {
  try {
    options.check();
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "ldy eval: error: %s\n", e.what());
    return 2;
  }
  try {
    const fs::path truth_path = fs::path(options.data_dir) / "groundtruth.jsonl";
    if (!fs::exists(truth_path)) throw std::runtime_error(truth_path.string() + ": not found (no ground truth)");
    const auto truth = annotations::read_records(truth_path.string());
    if (truth.empty()) throw std::runtime_error(truth_path.string() + ": no frames");
    std::vector<evaluation::MethodMetrics> methods;
    std::set<std::string> used;
    for (size_t i = 0; i < options.predictions.size(); ++i) {
      const auto predictions = evaluation::read_predictions(options.predictions[i]);
      std::string name = !options.names.empty() ? options.names[i]
                         : !predictions.empty() && !predictions[0].method.empty()
                             ? predictions[0].method
                             : fs::path(options.predictions[i]).stem().string();
      for (int k = 2; used.count(name); ++k) name += "-" + std::to_string(k);
      used.insert(name);
      methods.push_back(
          evaluation::evaluate(name, truth, predictions, options.missing_as_miss, options.predictions[i]));
    }
    const std::string md = evaluation::write_report(options.out_dir, options.data_dir, methods);
    if (!options.quiet) std::printf("%s\nldy eval: wrote %s\n", md.c_str(), options.out_dir.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ldy eval: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace ldy::tools
