// A test program: `ldy generate` that sends itself SIGKILL once K frames are
// on disk, the way a crash or a pre-empted job ends a run. The kill point is
// exact, which a kill from outside cannot be on a fast run.
//
//   generate_until_killed K SCENE SEQUENCES FRAMES SEED OUT
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include <unistd.h>

#include "dataset/generate.h"

int main(int argc, char** argv) {
  if (argc != 7) {
    std::fprintf(stderr, "usage: %s K SCENE SEQUENCES FRAMES SEED OUT\n", argv[0]);
    return 2;
  }
  const int kill_after = std::atoi(argv[1]);
  ldy::dataset::GenerateOptions o;
  o.scene_path = argv[2];
  o.sequences = std::atoi(argv[3]);
  o.frames = std::atoi(argv[4]);
  o.seed = std::strtoull(argv[5], nullptr, 10);
  o.out_dir = argv[6];
  o.on_frame_written = [kill_after](int written) {
    if (written >= kill_after) ::kill(::getpid(), SIGKILL);
  };
  try {
    ldy::dataset::generate(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "generate_until_killed: %s\n", e.what());
    return 1;
  }
  return 0;  // finished before K frames: the caller's test fails on it
}
