// Frames are encoded and written on another thread while the next one
// renders. Two 8-bit buffers alternate, so that none is reallocated (and its
// pages faulted in again) frame to frame.
#pragma once

#include <cstdint>
#include <functional>
#include <future>
#include <vector>

namespace ldy::dataset {

class PipelinedFrameWriter {
 public:
  using Write = std::function<void(const std::vector<uint8_t>& pixels)>;

  // The buffer for this frame's pixels. Free: the write that used it last,
  // two frames ago, was finished by wait() on the previous frame.
  std::vector<uint8_t>& buffer() { return buffers_[current_]; }
  // Finishes the previous frame's write (rethrowing its error); true if there was one.
  bool wait() {
    if (!pending_.valid()) return false;
    pending_.get();
    return true;
  }
  // Starts writing this frame's buffer (call wait() first); the next frame gets the other one.
  void start(Write write) {
    const std::vector<uint8_t>* pixels = &buffers_[current_];
    pending_ = std::async(std::launch::async, [write = std::move(write), pixels] { write(*pixels); });
    current_ ^= 1;
  }
  // A write still running when the writer goes (after an error) is waited for, not detached.
  ~PipelinedFrameWriter() {
    if (pending_.valid()) pending_.wait();
  }

 private:
  std::vector<uint8_t> buffers_[2];
  int current_ = 0;
  std::future<void> pending_;
};

}  // namespace ldy::dataset
