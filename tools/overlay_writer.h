// The overlay output of ldy track and ldy land: a video (renamed into place
// when complete) or a folder of PNG images.
#pragma once

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "annotations/atomic_file.h"

namespace ldy::tools {

// Writes overlay frames to a video (renamed into place when complete) or
// to a folder of PNG images.
class OverlayWriter {
 public:
  OverlayWriter(const std::string& path, double fps) : path_(path), fps_(fps) {
    const std::string ext = std::filesystem::path(path).extension().string();
    is_video_ = ext == ".mp4" || ext == ".avi";
    if (is_video_) {
      tmp_ = (std::filesystem::path(path).parent_path() / ("." + std::filesystem::path(path).filename().string() + ".tmp" + ext)).string();
    } else {
      std::filesystem::create_directories(path);
    }
  }
  ~OverlayWriter() {
    if (writer_) {
      writer_->release();
      std::error_code ignored;
      if (!finished_) std::filesystem::remove(tmp_, ignored);
    }
  }
  void write(const cv::Mat& frame, const std::string& name) {
    if (!is_video_) {
      const std::string file = (std::filesystem::path(path_) / (std::filesystem::path(name).stem().string() + ".png")).string();
      annotations::write_atomically(file, [&](const std::string& tmp) {
        if (!cv::imwrite(tmp + ".png", frame)) throw std::runtime_error(file + ": cannot write");
        std::filesystem::rename(tmp + ".png", tmp);
      });
      return;
    }
    if (!writer_) {
      const int fourcc = std::filesystem::path(path_).extension() == ".avi" ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G')
                                                               : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
      writer_ = std::make_unique<cv::VideoWriter>(tmp_, fourcc, fps_, frame.size());
      if (!writer_->isOpened()) throw std::runtime_error(path_ + ": cannot open a video writer");
      size_ = frame.size();
    }
    if (frame.size() != size_) return;  // a dataset's sequences share one size; the source checks it
    writer_->write(frame);
  }
  void finish() {
    if (!writer_) return;
    writer_->release();
    std::error_code ec;
    std::filesystem::rename(tmp_, path_, ec);
    if (ec) throw std::runtime_error(path_ + ": cannot rename the video into place: " + ec.message());
    finished_ = true;
  }

 private:
  std::string path_, tmp_;
  double fps_;
  bool is_video_ = false, finished_ = false;
  std::unique_ptr<cv::VideoWriter> writer_;
  cv::Size size_;
};

}  // namespace ldy::tools
