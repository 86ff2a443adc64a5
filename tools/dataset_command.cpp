#include "tools/dataset_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include <unistd.h>

#include "dataset/convert.h"
#include "dataset/merge.h"
#include "dataset/reader_rules.h"
#include "dataset/validate.h"
#include "tools/limits.h"

namespace ldy::tools {

namespace {

// A bar on a terminal; a line every ten seconds in a log.
class Progress {
 public:
  Progress(int total, bool quiet) : total_(total), quiet_(quiet), tty_(::isatty(2) == 1) {}
  void add(int n) {
    done_ += n;
    if (quiet_) return;
    const double elapsed = seconds();
    const double rate = done_ / std::max(elapsed, 1e-9);
    const double eta = (total_ - done_) / std::max(rate, 1e-9);
    if (tty_) {
      const int width = 30, filled = total_ > 0 ? width * done_ / total_ : width;
      std::fprintf(stderr, "\r[%s%s] %d/%d frames  %.1f frames/s  ETA %d:%02d ",
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done_,
                   total_, rate, int(eta) / 60, int(eta) % 60);
      if (done_ >= total_) std::fprintf(stderr, "\n");
    } else if (elapsed - last_line_ >= 10.0 || done_ >= total_) {
      last_line_ = elapsed;
      std::fprintf(stderr, "ldy generate: %d/%d frames, %.1f frames/s, ETA %d s\n", done_, total_, rate, int(eta));
    }
  }

 private:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  int total_, done_ = 0;
  bool quiet_, tty_;
  double last_line_ = 0.0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace

bool parse_shard(const std::string& text, int& index, int& count) {
  int i, n;
  char tail;
  if (std::sscanf(text.c_str(), "%d/%d%c", &i, &n, &tail) != 2 || n < 1 || i < 0 || i >= n) return false;
  index = i;
  count = n;
  return true;
}

int run_generate(const GenerateOptions& options) {
  if (options.threads < 0 || options.threads > kMaxThreads) {
    std::fprintf(stderr, "ldy generate: --threads must be from 0 (all cores) to %d\n", kMaxThreads);
    return 2;
  }
  dataset::GenerateOptions o = options;
  std::optional<Progress> progress;
  o.on_progress = [&](int, int total) {
    if (!progress) progress.emplace(total, options.quiet);
    progress->add(1);
  };
  try {
    if (dataset::generate(o) == dataset::GenerateOutcome::kAlreadyComplete)
      std::fprintf(stderr, "ldy generate: %s is already complete\n", options.out_dir.c_str());
  } catch (const dataset::RefusedRequest& e) {
    std::fprintf(stderr, "ldy generate: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ldy generate: %s\n", e.what());
    return 1;
  }
  return 0;
}

int run_merge(const std::string& out_dir, const std::vector<std::string>& shard_dirs, bool quiet) {
  try {
    const dataset::MergeSummary merged = dataset::merge(out_dir, shard_dirs);
    if (!quiet)
      std::fprintf(stderr, "ldy merge: %d sequences, %d images into %s\n", merged.sequences, merged.images,
                   out_dir.c_str());
  } catch (const dataset::RefusedRequest& e) {
    std::fprintf(stderr, "ldy merge: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ldy merge: %s\n", e.what());
    return 1;
  }
  return 0;
}

int run_validate(const std::string& dir) {
  const dataset::ValidationReport report = dataset::validate(dir);
  std::printf("%s: %zu images, %zu annotations\n", dir.c_str(), report.images, report.annotations);
  for (const auto& [name, n] : report.objects_per_class) std::printf("  objects '%s': %d\n", name.c_str(), n);
  for (const auto& [name, n] : report.images_per_list) std::printf("  list %s: %zu images\n", name.c_str(), n);
  for (const auto& [name, n] : report.images_per_condition)
    std::printf("  condition %s: %d images\n", name.c_str(), n);
  for (const auto& d : report.defects) std::printf("DEFECT %s\n", d.text().c_str());
  std::printf("%zu defects\n", report.defects.size());
  return report.defects.empty() ? 0 : 1;
}

int run_convert(const std::string& dir, const std::string& format, const std::string& out_dir, bool keep_difficult) {
  try {
    dataset::ConvertOptions o;
    o.dataset_dir = dir;
    o.out_dir = out_dir;
    o.keep_difficult = keep_difficult;
    if (format == "yolo")
      o.format = dataset::ExportFormat::kYolo;
    else if (format == "coco")
      o.format = dataset::ExportFormat::kCoco;
    else
      throw dataset::RefusedRequest("--to must be yolo or coco, not '" + format + "'");
    dataset::convert(o);
  } catch (const dataset::RefusedRequest& e) {
    std::fprintf(stderr, "ldy convert: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ldy convert: %s\n", e.what());
    return 1;
  }
  return 0;
}

int run_validate_for_reader(const std::string& dir, const std::string& reader) {
  dataset::Reader r;
  if (reader == "voc") r = dataset::Reader::kVoc;
  else if (reader == "coco") r = dataset::Reader::kCoco;
  else if (reader == "yolo") r = dataset::Reader::kYolo;
  else {
    std::fprintf(stderr, "ldy validate: --for must be voc, coco or yolo, not '%s'\n", reader.c_str());
    return 2;
  }
  const auto defects = dataset::check_for_reader(dir, r);
  for (const auto& d : defects) std::printf("DEFECT %s\n", d.text().c_str());
  std::printf("%zu defects for %s readers\n", defects.size(), reader.c_str());
  return defects.empty() ? 0 : 1;
}

}  // namespace ldy::tools
