// Detector and tracker throughput.
//
//   build/bench/ldy_bench_tracker --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//
// BM_DetectorForward/S: the full Table 3 network (random weights) in OpenCV
//   DNN at S x S, 2 threads: ms per frame (320 is the paper's input).
// BM_TrainStep/S: one libtorch SGD step of the full network on a batch of 8
//   at S x S, 2 threads: images per second (160: the crops, 320: the full frame).
// BM_Track/full_frame: ldy track end to end on a 1280 x 720 MP4 of the whole
//   default descent (246 frames, 50 m to 1 m; decode, track, JSON): frames
//   per second, with crops
//   around the Kalman prediction (0) or the full network on every frame (1).
//   Uses the shipped model; skipped when models/lightdenseyolo.onnx is absent.
// BM_RingProposals: the acquisition's native-resolution proposal stage on the
//   descent's first frame (1280 x 720, 50 m): ms per frame.
// BM_MarkerFit/width: the pattern fit (tracker/marker_fit.h) on the descent's
//   frame whose marker is nearest that width (px), from its true box: ms.
// BM_WedgeProfile/width: the wedge evidence (wedge_profile and
//   wedge_strength) on the same frames: ms.
#include <array>
#include <filesystem>
#include <optional>

#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <torch/torch.h>

#include "tools/render_command.h"
#include "tools/track_command.h"
#include "annotations/frame_record.h"
#include "tracker/detector.h"
#include "tracker/marker_fit.h"
#include "tracker/ring_proposals.h"
#include "training/lightdenseyolo.h"
#include "training/onnx_graph.h"
#include "training/yolo_loss.h"

namespace {

namespace fs = std::filesystem;
using namespace ldy;

const std::string& random_model_path() {
  static const std::string path = [] {
    const std::string p = (fs::temp_directory_path() / "ldy_bench_table3.onnx").string();
    torch::manual_seed(1);
    training::LightDenseYolo model{tracker::NetworkSpec{}};
    model->eval();
    training::OnnxGraphBuilder graph(320, 11);
    const std::string output = model->export_to(graph);
    graph.write(p, output, model->spec.output_channels(), model->spec.to_metadata());
    return p;
  }();
  return path;
}

void BM_DetectorForward(benchmark::State& state) {
  cv::setNumThreads(2);
  tracker::Detector detector(random_model_path());
  const int size = static_cast<int>(state.range(0));
  const int shape[4] = {1, 3, size, size};
  cv::Mat blob(4, shape, CV_32F);
  cv::randu(blob, 0.0f, 1.0f);
  detector.forward(blob);  // warm-up: OpenCV allocates on the first call
  for (auto _ : state) benchmark::DoNotOptimize(detector.forward(blob));
}
BENCHMARK(BM_DetectorForward)->Arg(320)->Arg(160)->Arg(128)->Arg(96)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_TrainStep(benchmark::State& state) {
  at::set_num_threads(2);
  torch::manual_seed(1);
  tracker::NetworkSpec spec;
  training::LightDenseYolo model(spec);
  model->train();
  torch::optim::SGD optimizer(model->parameters(), torch::optim::SGDOptions(1e-3).momentum(0.9).weight_decay(5e-4));
  const int size = static_cast<int>(state.range(0)), batch = 8;
  const torch::Tensor input = torch::rand({batch, 3, size, size});
  std::vector<std::vector<std::array<double, 4>>> boxes(batch, {{size * 0.4, size * 0.4, size * 0.55, size * 0.55}});
  for (auto _ : state) {
    optimizer.zero_grad();
    const auto loss = training::yolo_v2_loss(model->forward(input), boxes, spec, {}, 1 << 20);
    loss.total.backward();
    optimizer.step();
  }
  state.SetItemsProcessed(state.iterations() * batch);
}
BENCHMARK(BM_TrainStep)->Arg(160)->Arg(320)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(20.0);

const std::string& descent_video() {
  static const std::string path = [] {
    const fs::path dir = fs::temp_directory_path() / "ldy_bench_descent";
    fs::remove_all(dir);
    tools::RenderOptions render;
    render.out_dir = (dir / "frames").string();
    render.video_path = (dir / "descent.mp4").string();
    render.quiet = true;
    if (tools::run_render(render) != 0) throw std::runtime_error("cannot render the benchmark descent");
    return render.video_path;
  }();
  return path;
}

void BM_Track(benchmark::State& state) {
  tools::TrackOptions options;
  options.model = tools::default_model_path();
  if (!fs::exists(options.model)) {
    state.SkipWithError("no shipped model");
    return;
  }
  options.input = descent_video();
  options.out = (fs::temp_directory_path() / "ldy_bench_track.jsonl").string();
  options.full_frame = state.range(0) != 0;
  options.quiet = true;
  int frames = 0;
  for (auto _ : state) {
    evaluation::TrackSummary summary;
    if (tools::run_track(options, &summary) != 0) state.SkipWithError("ldy track failed");
    frames = summary.frames;
  }
  state.counters["frames_per_s"] = benchmark::Counter(frames, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Track)->ArgName("full_frame")->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

void BM_RingProposals(benchmark::State& state) {
  descent_video();
  const cv::Mat bgr = cv::imread((fs::temp_directory_path() / "ldy_bench_descent" / "frames" / "frame_00000.jpg").string());
  cv::Mat gray;
  cv::transform(bgr, gray, cv::Matx13f(1.0f / 3, 1.0f / 3, 1.0f / 3));
  cv::setNumThreads(2);
  size_t n = 0;
  tracker::RingProposer proposer;
  for (auto _ : state) n += proposer.find(gray).size();
  benchmark::DoNotOptimize(n);
}
BENCHMARK(BM_RingProposals)->Unit(benchmark::kMillisecond)->UseRealTime();

// The descent's frame whose marker is nearest `width` px, as the tracker's gray.
struct NearestFrame {
  cv::Mat gray;
  std::array<double, 4> box{};
  double width_px = 0.0;
};
std::optional<NearestFrame> frame_nearest(double width) {
  descent_video();
  const fs::path frames = fs::temp_directory_path() / "ldy_bench_descent" / "frames";
  const auto truth = annotations::read_records((frames / "groundtruth.jsonl").string());
  const annotations::FrameRecord* nearest = nullptr;
  for (const auto& t : truth)
    if (t.marker_width_px && t.bbox_px &&
        (!nearest || std::abs(*t.marker_width_px - width) < std::abs(*nearest->marker_width_px - width)))
      nearest = &t;
  if (!nearest) return std::nullopt;
  NearestFrame f;
  cv::transform(cv::imread((frames / nearest->image).string()), f.gray, cv::Matx13f(1.0f / 3, 1.0f / 3, 1.0f / 3));
  f.box = *nearest->bbox_px;
  f.width_px = *nearest->marker_width_px;
  return f;
}

void BM_WedgeProfile(benchmark::State& state) {
  const auto f = frame_nearest(static_cast<double>(state.range(0)));
  if (!f) return state.SkipWithError("no frame with a marker");
  cv::setNumThreads(2);
  double z = 0.0;
  for (auto _ : state) z += tracker::wedge_strength(tracker::wedge_profile(f->gray, f->box)).z;
  state.counters["z"] = benchmark::Counter(z, benchmark::Counter::kAvgIterations);
  state.counters["width_px"] = f->width_px;
}
BENCHMARK(BM_WedgeProfile)->ArgName("width")->Arg(8)->Arg(14)->Arg(20)->Arg(40)
    ->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_MarkerFit(benchmark::State& state) {
  const auto f = frame_nearest(static_cast<double>(state.range(0)));
  if (!f) return state.SkipWithError("no frame with a marker");
  cv::setNumThreads(2);
  int found = 0;
  for (auto _ : state) found += tracker::fit_marker(f->gray, f->box).found;
  state.counters["found"] = benchmark::Counter(found, benchmark::Counter::kAvgIterations);
  state.counters["width_px"] = f->width_px;
}
BENCHMARK(BM_MarkerFit)->ArgName("width")->Arg(14)->Arg(20)->Arg(40)->Arg(80)->Arg(140)->Arg(200)
    ->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
