#include "dataset/sequence_renderer.h"

#include <new>

#include <tbb/task_arena.h>

#include "render/ground_truth.h"
#include "render/image_io.h"

namespace ldy::dataset {

void render_frames(const render::RayScene& scene, const render::FrameRenderer& renderer,
                   const std::vector<int>& frames, int threads, const SequenceCallbacks& callbacks) {
  tbb::task_arena arena(threads);
  PipelinedFrameWriter writer;
  render::LinearImage image;  // reused frame to frame
  int written = 0;
  auto finish_previous = [&] {
    if (writer.wait() && callbacks.on_written) callbacks.on_written(++written);
  };
  for (size_t i = 0; i < frames.size(); ++i) {
    RenderedFrame f;
    f.frame = frames[i];
    std::vector<uint8_t>& pixels = writer.buffer();
    arena.execute([&] {
      renderer.render(f.frame, image);
      render::to_srgb8(image, pixels);
    });
    f.width = image.width;
    f.height = image.height;
    f.record = render::compute_ground_truth(scene, renderer, f.frame, callbacks.image_name(f.frame));
    PipelinedFrameWriter::Write write = callbacks.prepare_write(f);
    // Encode and write this frame while the next one renders.
    finish_previous();
    writer.start(std::move(write));
    if (callbacks.on_rendered) callbacks.on_rendered(i);
  }
  finish_previous();
}

std::string rendering_error_text(const std::exception& e, int width, int height) {
  if (!dynamic_cast<const std::bad_alloc*>(&e)) return e.what();
  // About 16 bytes a pixel: one 8192 x 8192 frame peaked at 1.16 GB
  // resident, a 1280 x 720 one at 151 MB (most of it the scene).
  return "out of memory for frames of " + std::to_string(width) + " x " + std::to_string(height) +
         " (camera.width x camera.height; rendering needs about " +
         std::to_string(static_cast<long long>(width) * height * 16 / (1 << 20)) +
         " MB a frame): use smaller frames, fewer --threads, or a machine with more memory";
}

}  // namespace ldy::dataset
