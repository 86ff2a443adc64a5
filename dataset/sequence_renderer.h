// One loop renders a scene's frames, for `ldy render` and `ldy generate`
// alike: each frame is rendered on `threads` threads into 8-bit sRGB, its
// ground truth computed, and its pixels handed to the caller's write, which
// runs on a second thread while the next frame renders.
#pragma once

#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "annotations/frame_record.h"
#include "dataset/frame_writer.h"
#include "render/ray_scene.h"
#include "render/renderer.h"

namespace ldy::dataset {

struct RenderedFrame {
  int frame = 0;      // the descent's frame number
  int width = 0, height = 0;
  annotations::FrameRecord record;  // its ground truth, the image named by image_name
};

struct SequenceCallbacks {
  std::function<std::string(int frame)> image_name;
  // On the rendering thread, once the frame's ground truth is known: returns
  // the write that stores its pixels (run on the writer thread). May
  // complete the record, which the caller keeps.
  std::function<PipelinedFrameWriter::Write(RenderedFrame& frame)> prepare_write;
  // After the i-th frame (0-based) was rendered and its write started.
  std::function<void(size_t i)> on_rendered;
  // After a frame's write finished, in order: how many have finished.
  std::function<void(int written)> on_written;
};

// Renders `frames` in the given order. A write's error is rethrown here;
// a write still running when an error leaves is waited for first.
void render_frames(const render::RayScene& scene, const render::FrameRenderer& renderer,
                   const std::vector<int>& frames, int threads, const SequenceCallbacks& callbacks);

// The text of an error that stopped rendering. std::bad_alloc says only its
// name, so it becomes "out of memory" with the frame size (camera.width x
// camera.height) that needed the memory.
std::string rendering_error_text(const std::exception& e, int width, int height);

}  // namespace ldy::dataset
