#include "tracker/frame_source.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "annotations/image_file.h"

namespace ldy::tracker {

namespace fs = std::filesystem;

namespace {

constexpr int kMinSide = 64;

// Every frame of one input must have the size of its first.
class SizeCheck {
 public:
  void check(const cv::Mat& image, const std::string& where) {
    if (image.cols < kMinSide || image.rows < kMinSide)
      throw std::runtime_error(where + ": frame is " + std::to_string(image.cols) + "x" +
                               std::to_string(image.rows) + ", smaller than " + std::to_string(kMinSide) + " px");
    if (size_.area() == 0) {
      size_ = image.size();
    } else if (image.size() != size_) {
      throw std::runtime_error(where + ": frame is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                               " but the input's frames are " + std::to_string(size_.width) + "x" +
                               std::to_string(size_.height));
    }
  }

 private:
  cv::Size size_;
};

class VideoSource : public FrameSource {
 public:
  VideoSource(const std::string& path, double fps) : path_(path) {
    // FFmpeg only: the same decoder on every machine, and no fall-back to
    // GStreamer, which takes seconds to reject a file that is not a video.
    if (!capture_.open(path, cv::CAP_FFMPEG))
      throw std::runtime_error(path + ": cannot open the video (unreadable or not a video)");
    const double container_fps = capture_.get(cv::CAP_PROP_FPS);
    fps_ = container_fps > 0.0 && container_fps < 1000.0 ? container_fps : fps;
  }
  bool next(Frame& frame) override {
    cv::Mat image;
    if (!capture_.read(image) || image.empty()) {
      if (index_ == 0) throw std::runtime_error(path_ + ": the video has no frame (empty or corrupt)");
      return false;
    }
    if (image.type() != CV_8UC3) throw std::runtime_error(path_ + ": frame " + std::to_string(index_) + " is not 8-bit colour");
    sizes_.check(image, path_ + ": frame " + std::to_string(index_));
    frame = Frame{};
    frame.bgr = image;
    frame.image = fs::path(path_).filename().string() + ":" + std::to_string(index_);
    frame.frame = index_;
    frame.time_s = index_ / fps_;
    frame.starts_sequence = index_ == 0;
    ++index_;
    return true;
  }
  std::string description() const override { return path_ + " (video, " + std::to_string(fps_) + " fps)"; }

 private:
  std::string path_;
  cv::VideoCapture capture_;
  double fps_ = 30.0;
  int index_ = 0;
  SizeCheck sizes_;
};

bool is_image_file(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".bmp" || ext == ".tif" || ext == ".tiff";
}

cv::Mat read_frame(const std::string& path) {
  if (const auto why = annotations::image_truncation(path)) throw std::runtime_error(path + ": " + *why);
  cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  if (image.empty()) throw std::runtime_error(path + ": cannot read the image (missing or corrupt)");
  return image;
}

class FolderSource : public FrameSource {
 public:
  FolderSource(const fs::path& dir, double fps) : dir_(dir), fps_(fps) {
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_regular_file() && is_image_file(entry.path())) files_.push_back(entry.path());
    std::sort(files_.begin(), files_.end());
    if (files_.empty()) throw std::runtime_error(dir.string() + ": no image files (jpg, png, bmp, tif) in the folder");
  }
  bool next(Frame& frame) override {
    if (index_ >= files_.size()) return false;
    const fs::path& path = files_[index_];
    frame = Frame{};
    frame.bgr = read_frame(path.string());
    sizes_.check(frame.bgr, path.string());
    frame.image = path.filename().string();
    frame.frame = static_cast<int>(index_);
    frame.time_s = index_ / fps_;
    frame.starts_sequence = index_ == 0;
    ++index_;
    return true;
  }
  std::string description() const override {
    return dir_.string() + " (" + std::to_string(files_.size()) + " images)";
  }

 private:
  fs::path dir_;
  double fps_;
  std::vector<fs::path> files_;
  size_t index_ = 0;
  SizeCheck sizes_;
};

class GroundTruthSource : public FrameSource {
 public:
  explicit GroundTruthSource(const fs::path& dir) : dir_(dir) {
    records_ = annotations::read_records((dir / "groundtruth.jsonl").string());
    if (records_.empty()) throw std::runtime_error((dir / "groundtruth.jsonl").string() + ": no frames");
  }
  bool next(Frame& frame) override {
    if (index_ >= records_.size()) return false;
    const annotations::FrameRecord& record = records_[index_];
    frame = Frame{};
    const fs::path path = dir_ / record.image;
    frame.bgr = read_frame(path.string());
    sizes_.check(frame.bgr, path.string());
    if (record.image_width && record.image_height &&
        (frame.bgr.cols != *record.image_width || frame.bgr.rows != *record.image_height))
      throw std::runtime_error(path.string() + ": image is " + std::to_string(frame.bgr.cols) + "x" +
                               std::to_string(frame.bgr.rows) + " but its ground truth says " +
                               std::to_string(*record.image_width) + "x" + std::to_string(*record.image_height));
    frame.image = record.image;
    frame.frame = record.frame;
    frame.sequence = record.sequence.value_or("");
    frame.time_s = record.time_s;
    frame.starts_sequence = index_ == 0 || frame.sequence != records_[index_ - 1].sequence.value_or("") ||
                            record.frame <= records_[index_ - 1].frame;
    frame.truth = &record;
    ++index_;
    return true;
  }
  std::string description() const override {
    return dir_.string() + " (" + std::to_string(records_.size()) + " frames with ground truth)";
  }
  bool has_truth() const override { return true; }

 private:
  fs::path dir_;
  std::vector<annotations::FrameRecord> records_;
  size_t index_ = 0;
  SizeCheck sizes_;
};

}  // namespace

std::unique_ptr<FrameSource> open_frame_source(const std::string& path, double fps) {
  if (!(fps > 0.0)) throw std::invalid_argument("frame rate must be positive");
  const fs::path p(path);
  if (!fs::exists(p)) throw std::runtime_error(path + ": input not found");
  if (fs::is_directory(p)) {
    if (fs::exists(p / "groundtruth.jsonl")) return std::make_unique<GroundTruthSource>(p);
    if (fs::is_directory(p / "JPEGImages")) return std::make_unique<FolderSource>(p / "JPEGImages", fps);
    return std::make_unique<FolderSource>(p, fps);
  }
  return std::make_unique<VideoSource>(path, fps);
}

}  // namespace ldy::tracker

