// Rendering throughput: frames per second for rendering (and writing) 1280x720
// frames of the default scene at 4 samples per pixel with sun shadows, and the
// raw Embree packet ray rate on the same scene as the floor.
//
//   build/bench/ldy_bench_render --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// BM_RenderCommand is the figure the renderer issue asks for (target 20 frames/s);
// BM_PacketRays is Embree's own packet rate on the same frame, the floor.
#include <filesystem>
#include <fstream>
#include <limits>

#include <xmmintrin.h>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "render/image_io.h"
#include "render/ray_scene.h"
#include "render/renderer.h"
#include "scenes/scene_loader.h"
#include "tools/render_command.h"

namespace {

using namespace ldy;

render::SceneDescription default_scene() {
  return scenes::load_scene_text(tools::builtin_default_scene(), "default").description;
}

// Frames spread over the descent (50 m to 1 m), as a full render visits them.
int frame_for(const render::SceneDescription& scene, int64_t iteration) {
  const int n = scene.trajectory.frame_count();
  return int((iteration * 37) % n);
}

void BM_RenderFrame(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
  const render::SceneDescription scene = default_scene();
  const render::RayScene ray_scene(scene);
  const render::FrameRenderer renderer(ray_scene);
  int64_t i = 0;
  render::LinearImage image;
  for (auto _ : state) {
    renderer.render(frame_for(scene, i++), image);
    benchmark::DoNotOptimize(image.rgb.data());
  }
  state.counters["frames/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderFrame)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(5.0);

void BM_RenderAndWriteFrame(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  render::SceneDescription scene = default_scene();
  scene.output.format = state.range(0) ? render::ImageFormat::kJpeg : render::ImageFormat::kPng;
  const render::RayScene ray_scene(scene);
  const render::FrameRenderer renderer(ray_scene);
  const auto dir = std::filesystem::temp_directory_path() / "ldy_bench_render";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / (std::string("frame") + render::image_extension(scene.output.format))).string();
  int64_t i = 0;
  render::LinearImage image;
  for (auto _ : state) {
    renderer.render(frame_for(scene, i++), image);
    render::write_image_rgb8(path, image.width, image.height, render::to_srgb8(image),
                             scene.output.jpeg_quality);
  }
  std::filesystem::remove_all(dir);
  state.SetLabel(state.range(0) ? "jpeg" : "png");
  state.counters["frames/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderAndWriteFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(5.0);

// The whole `ldy render` command on the default scene: render, ground truth,
// sRGB, encode and atomic write (pipelined), every 4th frame of the descent.
// Runs `ldy render --stride 4 --threads 2` on a scene (empty: the built-in
// default) into a scratch folder, counting frames per second.
void time_render_command(benchmark::State& state, const std::string& scene_path, const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / name;
  int64_t frames = 0;
  for (auto _ : state) {
    std::filesystem::remove_all(dir);
    tools::RenderOptions options;
    options.scene_path = scene_path;
    options.out_dir = dir.string();
    options.stride = 4;
    options.threads = 2;
    options.quiet = true;
    if (tools::run_render(options) != 0) state.SkipWithError("ldy render failed");
    frames += (default_scene().trajectory.frame_count() + 3) / 4;
  }
  std::filesystem::remove_all(dir);
  state.counters["frames/s"] = benchmark::Counter(double(frames), benchmark::Counter::kIsRate);
}

void BM_RenderCommand(benchmark::State& state) { time_render_command(state, "", "ldy_bench_command"); }
BENCHMARK(BM_RenderCommand)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// The same command with every camera effect on :
// motion blur (a 10 ms shutter, each of the 4 samples at its own time), a
// 20 ms rolling shutter, wind jitter, sensor noise, fog, lens distortion,
// distractors and the drone's shadow. 1/100 s at ISO 100 in the afternoon sun
// needs an ND64 filter (exposure_ev -6), or the frames would be white.
void BM_RenderCommandAllEffects(benchmark::State& state) {
  const auto scene_path = std::filesystem::temp_directory_path() / "ldy_bench_effects.yaml";
  // The default scene plus the effects; the lens goes into its camera section.
  std::string text = tools::builtin_default_scene();
  auto insert_after = [&](const std::string& line, const std::string& added) {
    text.replace(text.find(line), line.size(), line + "\n" + added);
  };
  insert_after("  fov_axis: diagonal", "  distortion: {k1: -0.08, k2: 0.01}");
  insert_after("  samples_per_pixel: 4", "  exposure_ev: -6");
  text += R"(wind: {mean_mps: 6.5, direction_deg: 30}
exposure: {mode: manual, shutter_s: 0.01, iso: 100, rolling_shutter_s: 0.02}
sensor: {noise: true}
atmosphere: {fog_visibility_m: 800}
distractors: {discs: 2, rings: 1, decoys: 1, poles: 2, paint_lines: 1, area_radius_m: 10}
)";
  std::ofstream(scene_path) << text;
  time_render_command(state, scene_path.string(), "ldy_bench_effects");
}
BENCHMARK(BM_RenderCommandAllEffects)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// Raw rtcIntersect16 rate on the same scene and camera, as the floor: the
// default frame's primary rays at 4 per pixel in coherent 4x4 packets, over
// rows with TBB on 2 threads, no shading. Ray set-up is in float, as in the
// renderer, and counted in the time. One iteration is one full frame.
// Flush-to-zero and denormals-are-zero are on, as in the renderer's tiles
// (Embree's advice).
void BM_PacketRays(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
  const render::SceneDescription scene = default_scene();
  const render::RayScene ray_scene(scene);
  const render::FrameRenderer renderer(ray_scene);
  const render::PinholeCamera cam = renderer.camera(0);
  const Eigen::Vector3f o = cam.pose().position_world.cast<float>();
  const Eigen::Matrix3f rot = cam.pose().world_from_cam.cast<float>();
  const float inv_f = float(1.0 / cam.focal_px());
  const float cx = float(scene.camera.cx()), cy = float(scene.camera.cy());
  const int rows = scene.camera.height / 4;
  int64_t rays = 0;
  for (auto _ : state) {
    tbb::parallel_for(0, rows, [&](int row) {
      const unsigned saved_csr = _mm_getcsr();
      _mm_setcsr(saved_csr | 0x8040u);  // FTZ | DAZ
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      alignas(64) RTCRayHit16 packet;
      alignas(64) int valid[16];
      for (int k = 0; k < 16; ++k) valid[k] = -1;
      for (int x = 0; x < scene.camera.width; x += 4)
        for (int s = 0; s < 4; ++s)
          {
            for (int k = 0; k < 16; ++k) {
              const float u = float(x + (k & 3)) + 0.25f * float(s), v = float(row * 4 + (k >> 2));
              const Eigen::Vector3f d = rot * Eigen::Vector3f((u - cx) * inv_f, (v - cy) * inv_f, 1.0f);
              packet.ray.org_x[k] = o.x();
              packet.ray.org_y[k] = o.y();
              packet.ray.org_z[k] = o.z();
              packet.ray.dir_x[k] = d.x();
              packet.ray.dir_y[k] = d.y();
              packet.ray.dir_z[k] = d.z();
              packet.ray.tnear[k] = 0.0f;
              packet.ray.tfar[k] = std::numeric_limits<float>::infinity();
              packet.ray.mask[k] = 0xFFFFFFFFu;
              packet.ray.time[k] = 0.0f;
              packet.ray.flags[k] = 0;
              packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
            }
            rtcIntersect16(valid, ray_scene.handle(), &context, &packet);
            benchmark::DoNotOptimize(packet.hit.geomID[0]);
          }
      _mm_setcsr(saved_csr);
    });
    rays += int64_t(rows) * (scene.camera.width / 4) * 4 * 16;
  }
  state.counters["Mrays/s"] = benchmark::Counter(double(rays) * 1e-6, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PacketRays)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
