// ldy eval's report: metrics.json, report.md (the paper's tables) and PNG
// plots, for any number of methods side by side.
#pragma once

#include <string>
#include <vector>

#include "evaluation/metrics.h"

namespace ldy::evaluation {

// Writes into out_dir (created): metrics.json, report.md, precision_iou.png,
// recall_iou.png, cle_cdf.png, cle_altitude.png, recall_altitude.png,
// pde_cdf.png. Returns the Markdown text.
std::string write_report(const std::string& out_dir, const std::string& data_dir,
                         const std::vector<MethodMetrics>& methods);

}  // namespace ldy::evaluation
