// Counter-based random numbers (Random123 Philox4x32-10): every draw is a pure
// function of (seed, stream, a, b, c), so results never depend on thread
// scheduling or on the order in which pixels are visited.
#pragma once

#include <array>
#include <cstdint>

#include <Random123/philox.h>

namespace ldy::render {

// Named streams keep unrelated uses of one seed independent.
enum class RandomStream : uint32_t {
  kPixelSample = 1,
  kSunDisc = 2,
  kSceneDistribution = 3,
  kGroundTexture = 4,
  kHeightField = 5,
  kSequenceSeed = 6,
  kDatasetSplit = 7,
  kSensorNoise = 8,
  kWind = 9,
  kShutterTime = 10,
  kTrainingSample = 11,   // training crops and augmentation (training/)
  kTrainingOrder = 12,    // which image a training sample uses
  kLandingSensors = 13,   // the landing drone's height, velocity and compass errors (landing/)
  kLandingStart = 14,     // a landing run's start offset (landing/)
};

// Four raw 32-bit words for the counter (a, b, c) under (seed, stream).
inline std::array<uint32_t, 4> philox_words(uint64_t seed, RandomStream stream, uint32_t a,
                                            uint32_t b, uint32_t c) {
  using Philox = r123::Philox4x32;
  const Philox::key_type key = {{uint32_t(seed), uint32_t(seed >> 32) ^ (uint32_t(stream) << 24)}};
  const Philox::ctr_type ctr = {{a, b, c, uint32_t(stream)}};
  const Philox::ctr_type r = Philox()(ctr, key);
  return {r[0], r[1], r[2], r[3]};
}

// Four uniform numbers in [0, 1) for the counter (a, b, c) under (seed, stream).
inline std::array<double, 4> philox_uniform4(uint64_t seed, RandomStream stream, uint32_t a,
                                             uint32_t b, uint32_t c) {
  const auto w = philox_words(seed, stream, a, b, c);
  constexpr double kScale = 1.0 / 4294967296.0;
  return {w[0] * kScale, w[1] * kScale, w[2] * kScale, w[3] * kScale};
}

// The seed of member `index` of a family of sequences (ldy generate's
// sequences, ldy land's runs) drawn from a base seed.
inline uint64_t sequence_seed(uint64_t base, int index) {
  const auto w = philox_words(base, RandomStream::kSequenceSeed, uint32_t(index), 0, 0);
  return (uint64_t(w[0]) << 32) | w[1];
}

// philox_words for n counters at once: lane k's counter is (a, b[k], c[k])
// and its four words go to out0[k] .. out3[k]. The same numbers; with AVX-512,
// 16 lanes per vector on 32-bit multiplies (the compiler's own vectorisation of
// philox_words uses slow 64-bit ones).
void philox_words_lanes(uint64_t seed, RandomStream stream, uint32_t a, const uint32_t* b, const uint32_t* c,
                        int n, uint32_t* out0, uint32_t* out1, uint32_t* out2, uint32_t* out3);

inline uint32_t philox_u32(uint64_t seed, RandomStream stream, uint32_t a, uint32_t b, uint32_t c) {
  return philox_words(seed, stream, a, b, c)[0];
}

}  // namespace ldy::render
