// ldy track: the integrated tracker on a video, an image folder or a
// rendered sequence / dataset; JSON lines out, an optional overlay, and a
// summary against the ground truth when the input has one.
#pragma once

#include <string>

#include "evaluation/metrics.h"

namespace ldy::tools {

struct TrackOptions {
  std::string model;            // ONNX; empty: the shipped models/lightdenseyolo.onnx
  std::string input;            // video, image folder, or folder with groundtruth.jsonl
  std::string out = "results.jsonl";
  std::string overlay;          // .mp4/.avi video, or a folder of images; empty: none
  std::string method = "ldy";   // ldy (Profile Checker v2), ldy-pc1, ldy-nopc
  bool full_frame = false;      // run the full 320 x 320 network on every frame (the paper's plain flow)
  double fps = 30.0;            // frame rate of an image folder
  int tag_id = 0;               // apriltag and aruco: the tag to find
  int threads = 2;
  // Real time (tracker/realtime_clock.h): frames arrive on their time stamps
  // and the tracker skips those it has no time for; `slowdown` multiplies its
  // measured time per frame (a computer that many times slower).
  bool realtime = false;
  double slowdown = 1.0;
  // What a frame costs in real time: "clock", the measured time; "model",
  // the cost model of tracker/cost_model.h (deterministic: the same frames
  // are skipped on any machine, at any load).
  std::string latency = "clock";
  bool quiet = false;

  // Throws std::invalid_argument naming the first bad option.
  void check() const;
};

// The model file the tracker uses when none is given.
std::string default_model_path();

// The summary line against the ground truth: recall, centre error, direction
// error (or that no frame had a direction), false outputs.
std::string truth_summary_text(const evaluation::TrackSummary& summary);

// Returns the exit status; prints errors naming the file. `summary` (if not
// null) receives the figures against the ground truth.
int run_track(const TrackOptions& options, evaluation::TrackSummary* summary = nullptr);

}  // namespace ldy::tools
