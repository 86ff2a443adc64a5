// ldy train and ldy export: the libtorch side of training/.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "annotations/atomic_file.h"
#include "annotations/seed_json.h"
#include "tracker/network_input.h"
#include "tracker/yolo_decode.h"
#include "training/curriculum.h"
#include "training/lightdenseyolo.h"
#include "training/onnx_graph.h"
#include "training/train.h"
#include "training/yolo_loss.h"

namespace ldy::training {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Box = std::array<double, 4>;

void TrainOptions::check() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (data_dir.empty()) bad("--data is required");
  if (out_dir.empty()) bad("--out is required");
  if (threads < 1) bad("--threads must be at least 1");
  if (batch < 1) bad("--batch must be at least 1");
  if (images < 1) bad("--images must be positive");
  if (epoch_images < 1) bad("--epoch-images must be positive");
  if (max_steps < 0) bad("--max-steps must not be negative");
  if (hard_negatives_per_image < 1) bad("--hard-negatives must be at least 1");
  if (!(learning_rate > 0.0)) bad("--lr must be positive");
  if (!(momentum >= 0.0 && momentum < 1.0)) bad("--momentum must be in [0, 1)");
  if (!(weight_decay >= 0.0)) bad("--decay must not be negative");
  if (anchors != "kmeans" && anchors != "yolov2") bad("--anchors must be kmeans or yolov2");
  if (objectness != "mse" && objectness != "bce") bad("--objectness must be mse or bce");
  if (val_images < 1) bad("--val-images must be positive");
  if (val_size < 32 || val_size % 32 || val_crop_size < 32 || val_crop_size % 32)
    bad("--val-size and --val-crop-size must be positive multiples of 32");
  if (time_budget_s < 0.0 || checkpoint_interval_s <= 0.0) bad("--time-budget must be >= 0 and the interval > 0");
  parse_curriculum(curriculum);
  sampler.check();
  network.check();
}

namespace {

std::atomic<bool> g_stop_requested{false};
extern "C" void request_stop(int) { g_stop_requested = true; }

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// ---- The data loader: decodes and augments the next batches on its own
// thread while the current step runs. A batch is a pure function of its step.
struct Batch {
  int64_t step = 0;
  int input_size = 0;
  std::vector<float> pixels;  // batch x 3 x S x S
  std::vector<std::vector<Box>> boxes;
  std::string error;
};

class BatchLoader {
 public:
  BatchLoader(const TrainOptions& options, const std::vector<CurriculumPhase>& phases,
              const std::vector<LabeledImage>& images, int64_t first_step)
      : options_(options), phases_(phases), images_(images), next_step_(first_step) {
    thread_ = std::thread([this] { run(); });
  }
  ~BatchLoader() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    thread_.join();
  }
  Batch next() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return !queue_.empty(); });
    Batch batch = std::move(queue_.front());
    queue_.pop_front();
    changed_.notify_all();
    if (!batch.error.empty()) throw std::runtime_error(batch.error);
    return batch;
  }

 private:
  void run() {
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [this] { return stop_ || queue_.size() < 2; });
        if (stop_) return;
      }
      Batch batch = make(next_step_++);
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(std::move(batch));
      changed_.notify_all();
    }
  }
  Batch make(int64_t step) const {
    Batch batch;
    batch.step = step;
    try {
      const StepPlan plan = plan_step(options_, phases_, step);
      const Sampler sampler(images_, plan.sampler, options_.seed);
      const int s = plan.input_size;
      batch.input_size = s;
      batch.pixels.resize(static_cast<size_t>(options_.batch) * 3 * s * s);
      for (int slot = 0; slot < options_.batch; ++slot) {
        const SampleGeometry g = sampler.geometry(step, static_cast<uint32_t>(slot), s);
        sampler.render(g, s, options_.network.gray_input, batch.pixels.data() + static_cast<size_t>(slot) * 3 * s * s);
        batch.boxes.push_back(g.boxes);
      }
    } catch (const std::exception& e) {
      batch.error = e.what();
    }
    return batch;
  }

  const TrainOptions& options_;
  const std::vector<CurriculumPhase>& phases_;
  const std::vector<LabeledImage>& images_;
  int64_t next_step_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Batch> queue_;
  bool stop_ = false;
  std::thread thread_;
};

// ---- Validation: the best box per image, against the marker's box.
struct ValidationImage {
  const LabeledImage* image;
  cv::Rect window;
};

ValidationFigures validate(LightDenseYolo& model, const std::vector<ValidationImage>& set, int input_size,
                           double min_confidence) {
  torch::NoGradGuard no_grad;
  model->eval();
  ValidationFigures figures;
  std::vector<double> center_errors;
  double iou_sum = 0.0;
  int found = 0;
  const int s = input_size;
  std::vector<float> pixels(3 * static_cast<size_t>(s) * s);
  for (const ValidationImage& v : set) {
    const cv::Mat bgr = read_image_bgr(v.image->image_path);
    tracker::fill_network_input(bgr, v.window, s, model->spec.gray_input, pixels.data());
    const torch::Tensor output = model->forward(torch::from_blob(pixels.data(), {1, 3, s, s})).contiguous();
    const auto detections = tracker::decode_yolo(output.data_ptr<float>(), s / tracker::NetworkSpec::kStride,
                                                 s / tracker::NetworkSpec::kStride, model->spec, 0.0);
    const Box& truth = v.image->boxes[0];
    ++figures.images;
    if (detections.empty()) continue;
    // The top box, whatever its confidence: IoU and centre error say how
    // well the network localises; recall also needs the confidence.
    const Box box = tracker::image_box_from_input(detections[0].box, v.window, s);
    const double iou = tracker::box_iou(box, truth);
    iou_sum += iou;
    figures.mean_confidence += detections[0].confidence;
    if (iou >= 0.5 && detections[0].confidence >= min_confidence) ++found;
    center_errors.push_back(std::hypot((box[0] + box[2] - truth[0] - truth[2]) / 2,
                                       (box[1] + box[3] - truth[1] - truth[3]) / 2));
  }
  model->train();
  if (figures.images) {
    figures.recall = static_cast<double>(found) / figures.images;
    figures.mean_iou = iou_sum / figures.images;
    figures.mean_confidence /= figures.images;
  }
  if (!center_errors.empty()) {
    double sum = 0.0;
    for (double e : center_errors) sum += e;
    figures.mean_center_error_px = sum / center_errors.size();
    std::sort(center_errors.begin(), center_errors.end());
    figures.median_center_error_px = center_errors[center_errors.size() / 2];
  } else {
    figures.mean_center_error_px = figures.median_center_error_px = std::nan("");
  }
  return figures;
}

json figures_json(const ValidationFigures& f) {
  return {{"images", f.images},
          {"recall_iou50", f.recall},
          {"mean_iou", f.mean_iou},
          {"mean_top_confidence", f.mean_confidence},
          {"median_center_error_px", std::isnan(f.median_center_error_px) ? json(nullptr) : json(f.median_center_error_px)},
          {"mean_center_error_px", std::isnan(f.mean_center_error_px) ? json(nullptr) : json(f.mean_center_error_px)}};
}

// Validation images: positives spread evenly over the split; frame windows
// are the whole image, crop windows a square around the marker (the marker
// spanning about a sixth of it, shifted off centre), as the tracker crops.
std::vector<ValidationImage> validation_set(const std::vector<LabeledImage>& split, int count, bool crop) {
  std::vector<const LabeledImage*> positives;
  for (const LabeledImage& image : split)
    if (!image.boxes.empty()) positives.push_back(&image);
  if (positives.empty()) throw std::runtime_error("validation split has no image with a marker");
  std::vector<ValidationImage> set;
  const int n = std::min<int>(count, static_cast<int>(positives.size()));
  for (int k = 0; k < n; ++k) {
    const LabeledImage* image = positives[static_cast<size_t>((k + 0.5) * positives.size() / n)];
    cv::Rect window(0, 0, image->width, image->height);
    if (crop) {
      const Box& b = image->boxes[0];
      const double side = std::max(b[2] - b[0], b[3] - b[1]);
      const int length = static_cast<int>(std::clamp(side * 6.0, 64.0, static_cast<double>(image->height)));
      const double cx = (b[0] + b[2]) / 2 + 0.5 + 0.15 * length * ((k % 3) - 1);
      const double cy = (b[1] + b[3]) / 2 + 0.5 + 0.15 * length * (((k / 3) % 3) - 1);
      window = cv::Rect(static_cast<int>(std::lround(cx - length / 2.0)), static_cast<int>(std::lround(cy - length / 2.0)),
                        length, length);
    }
    set.push_back({image, window});
  }
  return set;
}

// ---- Checkpoints: model and optimizer in one archive, written atomically.
// The archive is built in memory and written by the checked atomic write:
// libtorch's own file writer throws from a destructor on a full disk, which
// ended `ldy train` in std::terminate with the temporary file left behind.
void save_checkpoint(const std::string& path, LightDenseYolo& model, torch::optim::SGD& optimizer, int64_t step) {
  torch::serialize::OutputArchive archive;
  torch::serialize::OutputArchive model_archive, optimizer_archive;
  model->save(model_archive);
  optimizer.save(optimizer_archive);
  archive.write("model", model_archive);
  archive.write("optimizer", optimizer_archive);
  archive.write("step", torch::tensor(step));
  std::ostringstream bytes;
  archive.save_to(bytes);
  const std::string data = bytes.str();
  annotations::write_bytes_atomically(path, data.data(), data.size());
}

int64_t load_checkpoint(const std::string& path, LightDenseYolo& model, torch::optim::SGD* optimizer) {
  if (!fs::exists(path)) throw std::runtime_error(path + ": checkpoint not found");
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(path);
    torch::serialize::InputArchive model_archive;
    archive.read("model", model_archive);
    model->load(model_archive);
    if (optimizer) {
      torch::serialize::InputArchive optimizer_archive;
      archive.read("optimizer", optimizer_archive);
      optimizer->load(optimizer_archive);
    }
    torch::Tensor step;
    archive.read("step", step);
    return step.item<int64_t>();
  } catch (const c10::Error& e) {
    std::string what = e.what_without_backtrace();
    throw std::runtime_error(path + ": corrupt, truncated or not a checkpoint of this network: " +
                             what.substr(0, what.find('\n')));
  }
}

json spec_json(const tracker::NetworkSpec& spec) {
  json j = json::object();
  for (const auto& [k, v] : spec.to_metadata()) j[k] = v;
  return j;
}

tracker::NetworkSpec spec_from_json(const json& j, const std::string& source) {
  std::vector<std::pair<std::string, std::string>> metadata;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!it->is_string()) throw std::runtime_error(source + ": field 'network." + it.key() + "' is not a string");
    metadata.emplace_back(it.key(), it->get<std::string>());
  }
  return tracker::NetworkSpec::from_metadata(metadata, source);
}

std::string absolute_path(const std::string& path) {
  return path.empty() ? std::string() : fs::absolute(path).lexically_normal().string();
}

// The options that define a run: a resumed run must repeat them.
json run_identity(const TrainOptions& o) {
  return {{"data_dir", absolute_path(o.data_dir)},
          {"train_split", o.train_split},
          {"val_split", o.val_split},
          {"seed", annotations::seed_to_json(o.seed)},
          {"batch", o.batch},
          {"images", o.images},
          {"epoch_images", o.epoch_images},
          {"learning_rate", o.learning_rate},
          {"momentum", o.momentum},
          {"weight_decay", o.weight_decay},
          {"burn_in_steps", o.burn_in_steps},
          {"anchors", o.anchors},
          {"objectness", o.objectness},
          {"curriculum", o.curriculum},
          {"gray_input", o.network.gray_input},
          {"stem_channels", o.network.stem_channels},
          {"growth", o.network.growth},
          {"bottleneck_width", o.network.bottleneck_width},
          {"block1_layers", o.network.block1_layers},
          {"block2_layers", o.network.block2_layers},
          {"transition1_channels", o.network.transition1_channels},
          {"transition2_channels", o.network.transition2_channels},
          {"lateral_channels", o.network.lateral_channels},
          {"head_channels", o.network.head_channels},
          {"val_images", o.val_images},
          {"val_size", o.val_size},
          {"val_crop_size", o.val_crop_size},
          {"frame_share", o.sampler.frame_share},
          {"zoom_share", o.sampler.zoom_share},
          {"native_share", o.sampler.native_share},
          {"hard_negative_share", o.sampler.hard_negative_share},
          {"hard_negatives_per_image", o.hard_negatives_per_image},
          {"init_from", absolute_path(o.init_from)}};
}

// What a run written before an identity field existed implicitly had: a
// resumed old run matches when this run keeps the field at that value.
json identity_default(const std::string& key) {
  const TrainOptions defaults;
  const json d = run_identity(defaults);
  static const char* const kLater[] = {"frame_share",         "zoom_share", "native_share", "hard_negative_share",
                                       "hard_negatives_per_image", "init_from"};
  for (const char* k : kLater)
    if (key == k) return d[key];
  return json();
}

json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw std::runtime_error(path + ": not valid JSON (byte " + std::to_string(e.byte) + ")");
  }
}

// The paper's schedule (Table 6, section 4.2.1): the base rate for the first
// 20 of 60 epochs, halved each further 20; Darknet's burn-in before it.
double learning_rate_at(const TrainOptions& o, int64_t step) {
  const double progress = static_cast<double>(step) / std::max<int64_t>(1, total_steps(o));
  double rate = o.learning_rate * (progress < 1.0 / 3 ? 1.0 : progress < 2.0 / 3 ? 0.5 : 0.25);
  if (step < o.burn_in_steps) rate *= std::pow(static_cast<double>(step + 1) / o.burn_in_steps, 4.0);
  return rate;
}

}  // namespace

TrainResult run_train(const TrainOptions& options_in) {
  const auto start = std::chrono::steady_clock::now();
  TrainOptions options = options_in;
  options.check();
  const auto phases = parse_curriculum(options.curriculum);
  const fs::path out(options.out_dir);
  const std::string state_path = (out / "state.json").string(), checkpoint_path = (out / "checkpoint.pt").string(),
                    log_path = (out / "log.jsonl").string();

  auto train_images = load_voc_split(options.data_dir, options.train_split);
  if (options.sampler.hard_negative_share > 0.0) {
    const auto t = std::chrono::steady_clock::now();
    find_hard_negatives(train_images, options.hard_negatives_per_image);
    size_t count = 0;
    for (const LabeledImage& image : train_images) count += image.hard_negatives.size();
    if (!options.quiet)
      std::printf("ldy train: %zu hard negatives (ring proposals off the marker) in %zu images, %.0f s\n", count,
                  train_images.size(), seconds_since(t));
  }
  const auto val_images = load_voc_split(options.data_dir, options.val_split);

  if (!options.init_from.empty()) {
    // The network, anchors included, is the one whose weights are loaded.
    const std::string init_state = (fs::path(options.init_from) / "state.json").string();
    const json from = read_json_file(init_state);
    if (!from.contains("network")) throw std::runtime_error(init_state + ": missing field 'network'");
    const tracker::NetworkSpec spec = spec_from_json(from["network"], init_state);
    if (spec.gray_input != options.network.gray_input)
      throw std::runtime_error(init_state + ": field 'network' has " +
                               (spec.gray_input ? "gray" : "colour") + " input but this run asks for " +
                               (options.network.gray_input ? "gray (--gray)" : "colour (no --gray)"));
    options.network = spec;
  }
  json state;
  // --resume of a run that never saved its state (stopped before its first
  // checkpoint: a full disk, a kill) starts it from step 0.
  bool resume = options.resume;
  if (resume && !fs::exists(state_path)) {
    if (fs::exists(checkpoint_path))
      throw std::runtime_error(state_path + ": missing beside " + checkpoint_path + "; cannot resume");
    if (!options.quiet) std::printf("ldy train: %s holds no saved state: starting the run\n", options.out_dir.c_str());
    std::error_code ec;
    fs::remove(log_path, ec);
    resume = false;
  }
  if (resume) {
    state = read_json_file(state_path);
    if (!state.contains("identity") || !state.contains("network") || !state.contains("step"))
      throw std::runtime_error(state_path + ": missing field 'identity', 'network' or 'step'");
    const json identity = run_identity(options);
    // A run written before seeds became strings holds its seed as a number.
    if (state["identity"].contains("seed") && state["identity"]["seed"].is_number_unsigned())
      state["identity"]["seed"] = annotations::seed_to_json(state["identity"]["seed"].get<uint64_t>());
    for (auto it = identity.begin(); it != identity.end(); ++it) {
      const json saved = state["identity"].value(it.key(), identity_default(it.key()));
      if (saved != *it)
        throw std::runtime_error(state_path + ": field 'identity." + it.key() + "' is " + saved.dump() +
                                 " but this run has " + it->dump() + "; resume with the same options");
    }
    options.network = spec_from_json(state["network"], state_path);
  } else {
    if (!options.resume && fs::exists(out) && !fs::is_empty(out))
      throw std::runtime_error(options.out_dir + ": run folder is not empty (use --resume to continue it)");
    fs::create_directories(out);
    if (!options.init_from.empty()) {
      if (!options.quiet) std::printf("ldy train: network and anchors of %s\n", options.init_from.c_str());
    } else if (options.anchors == "kmeans") {
      double mean_iou = 0.0;
      options.network.anchors = compute_kmeans_anchors(options, 4000, &mean_iou);
      if (!options.quiet) std::printf("ldy train: k-means anchors (mean IoU %.3f)\n", mean_iou);
    } else {
      options.network.anchors = tracker::yolo_v2_voc_anchors();
    }
    state = {{"identity", run_identity(options)}, {"network", spec_json(options.network)}, {"step", 0},
             {"images_seen", 0}, {"wall_s", 0.0}, {"finished", false}, {"threads", options.threads}};
  }
  if (state.value("threads", options.threads) != options.threads && !options.quiet)
    std::printf("ldy train: warning: this run used %d threads; with %d the result is not bit-identical\n",
                state.value("threads", 0), options.threads);

  at::set_num_threads(options.threads);
  torch::manual_seed(options.seed);
  LightDenseYolo model(options.network);
  torch::optim::SGD optimizer(model->parameters(), torch::optim::SGDOptions(options.learning_rate)
                                                       .momentum(options.momentum)
                                                       .weight_decay(options.weight_decay));
  int64_t step = state["step"].get<int64_t>();
  if (step == 0 && !options.init_from.empty()) {
    const int64_t from_step = load_checkpoint((fs::path(options.init_from) / "checkpoint.pt").string(), model, nullptr);
    state["init_from_step"] = from_step;
    if (!options.quiet)
      std::printf("ldy train: weights of %s at its step %lld\n", options.init_from.c_str(),
                  static_cast<long long>(from_step));
  }
  if (resume && step > 0) {
    const int64_t saved = load_checkpoint(checkpoint_path, model, &optimizer);
    if (saved != step)
      throw std::runtime_error(checkpoint_path + ": holds step " + std::to_string(saved) + " but " + state_path +
                               " says " + std::to_string(step));
  }
  model->train();
  const int64_t first_step = step;

  const auto val_frames = validation_set(val_images, options.val_images, false);
  const auto val_crops = validation_set(val_images, options.val_images, true);
  const int64_t steps = total_steps(options);
  const int64_t steps_per_epoch = std::max<int64_t>(1, options.epoch_images / options.batch);
  if (!options.quiet)
    std::printf("ldy train: %s, %lld parameters, %zu train / %zu val images, step %lld of %lld\n",
                options.out_dir.c_str(), static_cast<long long>(parameter_count(*model)), train_images.size(),
                val_images.size(), static_cast<long long>(step), static_cast<long long>(steps));

  g_stop_requested = false;
  auto previous_int = std::signal(SIGINT, request_stop);
  auto previous_term = std::signal(SIGTERM, request_stop);
  struct RestoreSignals {
    decltype(previous_int) i, t;
    ~RestoreSignals() { std::signal(SIGINT, i), std::signal(SIGTERM, t); }
  } restore{previous_int, previous_term};

  TrainResult result;
  const double wall_before = state.value("wall_s", 0.0);
  auto last_checkpoint = std::chrono::steady_clock::now();
  auto write_state = [&](bool finished) {
    save_checkpoint(checkpoint_path, model, optimizer, step);
    state["step"] = step;
    state["images_seen"] = step * options.batch;
    state["wall_s"] = wall_before + seconds_since(start);
    state["finished"] = finished;
    state["threads"] = options.threads;
    annotations::write_text_atomically(state_path, state.dump(2) + "\n");
    last_checkpoint = std::chrono::steady_clock::now();
  };
  auto append_log = [&](const json& line) {
    std::ofstream log(log_path, std::ios::app);
    log << line.dump() << "\n";
    log.flush();
    if (!log) throw std::runtime_error(log_path + ": cannot append the epoch's line (disk full?)");
  };

  double epoch_loss = 0.0;
  int epoch_batches = 0;
  auto epoch_start = std::chrono::steady_clock::now();
  int64_t epoch_images = 0;
  bool first_epoch = true;
  {
    BatchLoader loader(options, phases, train_images, step);
    while (step < steps) {
      if (g_stop_requested || (options.time_budget_s > 0 && seconds_since(start) >= options.time_budget_s) ||
          (options.max_steps > 0 && step - first_step >= options.max_steps))
        break;
      Batch batch = loader.next();
      const double rate = learning_rate_at(options, step);
      for (auto& group : optimizer.param_groups())
        static_cast<torch::optim::SGDOptions&>(group.options()).lr(rate);
      const int s = batch.input_size;
      const torch::Tensor input = torch::from_blob(batch.pixels.data(), {options.batch, 3, s, s});
      optimizer.zero_grad();
      const torch::Tensor output = model->forward(input);
      YoloLossOptions loss_options;
      loss_options.objectness_bce = options.objectness == "bce";
      YoloLoss loss = yolo_v2_loss(output, batch.boxes, options.network, loss_options, step * options.batch);
      loss.total.backward();
      optimizer.step();
      const double value = loss.total.item<double>();
      if (!std::isfinite(value))
        throw std::runtime_error("training diverged at step " + std::to_string(step) + " (loss " +
                                 std::to_string(value) + "); lower --lr");
      epoch_loss += value;
      ++epoch_batches;
      epoch_images += options.batch;
      ++step;
      if (step % steps_per_epoch == 0 || step == steps) {
        const double epoch_s = seconds_since(epoch_start);
        const ValidationFigures frame = validate(model, val_frames, options.val_size, 0.1);
        const ValidationFigures crop = validate(model, val_crops, options.val_crop_size, 0.1);
        const double mean_loss = epoch_loss / epoch_batches;
        if (first_epoch) result.first_loss = mean_loss, first_epoch = false;
        result.last_loss = mean_loss;
        result.frame = frame;
        result.crop = crop;
        const json line = {{"step", step},
                           {"images", step * options.batch},
                           {"loss", mean_loss},
                           {"learning_rate", rate},
                           {"input_size_last", s},
                           {"train_images_per_s", epoch_images / epoch_s},
                           {"wall_s", wall_before + seconds_since(start)},
                           {"val_frame", figures_json(frame)},
                           {"val_crop", figures_json(crop)}};
        append_log(line);
        if (!options.quiet)
          std::printf("ldy train: step %lld/%lld  loss %.3f  lr %.2g  %.1f img/s | val frame@%d R %.2f IoU %.2f "
                      "CE %.1f px conf %.2f | crop@%d R %.2f IoU %.2f CE %.1f px conf %.2f\n",
                      static_cast<long long>(step), static_cast<long long>(steps), mean_loss, rate,
                      epoch_images / epoch_s, options.val_size, frame.recall, frame.mean_iou,
                      frame.median_center_error_px, frame.mean_confidence, options.val_crop_size, crop.recall,
                      crop.mean_iou, crop.median_center_error_px, crop.mean_confidence);
        std::fflush(stdout);
        epoch_loss = 0.0;
        epoch_batches = 0;
        epoch_images = 0;
        write_state(step == steps);
        epoch_start = std::chrono::steady_clock::now();
      } else if (seconds_since(last_checkpoint) >= options.checkpoint_interval_s) {
        write_state(false);
      }
    }
  }
  result.finished = step >= steps;
  write_state(result.finished);
  result.steps = step;
  result.images_seen = step * options.batch;
  result.wall_s = seconds_since(start);
  if (!options.quiet)
    std::printf("ldy train: %s at step %lld (%lld images) after %.0f s; %s\n",
                result.finished ? "finished" : "stopped", static_cast<long long>(step),
                static_cast<long long>(result.images_seen), result.wall_s,
                result.finished ? "export with ldy export" : "continue with --resume");
  return result;
}

void run_export(const ExportOptions& options) {
  const fs::path run(options.run_dir);
  const std::string state_path = (run / "state.json").string();
  const json state = read_json_file(state_path);
  if (!state.contains("network")) throw std::runtime_error(state_path + ": missing field 'network'");
  const tracker::NetworkSpec spec = spec_from_json(state["network"], state_path);
  LightDenseYolo model(spec);
  load_checkpoint((run / "checkpoint.pt").string(), model, nullptr);
  model->eval();
  OnnxGraphBuilder graph(options.input_size, options.opset);
  const std::string output = model->export_to(graph);
  auto metadata = spec.to_metadata();
  for (const auto& entry : spec.io_metadata()) metadata.push_back(entry);
  metadata.emplace_back("ldy.trained_images", std::to_string(state.value("images_seen", 0LL)));
  graph.write(options.out_path, output, spec.output_channels(), metadata);
}

}  // namespace ldy::training
