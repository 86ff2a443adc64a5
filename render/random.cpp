#include "render/intrinsics.h"
#include "render/random.h"

namespace ldy::render {

namespace {

constexpr uint32_t kMultiplier0 = 0xD2511F53u, kMultiplier1 = 0xCD9E8D57u;  // Random123's
constexpr uint32_t kWeyl0 = 0x9E3779B9u, kWeyl1 = 0xBB67AE85u;

#if defined(__AVX512F__)
// P independent vectors of 16 counters through the ten rounds together, so
// that one vector's multiply latency hides behind the others'.
template <int P>
void philox_vectors(uint32_t key0, uint32_t key1, __m512i (&c0)[P], __m512i (&c1)[P], __m512i (&c2)[P],
                    __m512i (&c3)[P]) {
  const __m512i m0 = _mm512_set1_epi32(int(kMultiplier0)), m1 = _mm512_set1_epi32(int(kMultiplier1));
  constexpr __mmask16 kOdd = 0xAAAA;
  for (int round = 0; round < 10; ++round) {
    const __m512i k0 = _mm512_set1_epi32(int(key0)), k1 = _mm512_set1_epi32(int(key1));
    for (int p = 0; p < P; ++p) {
      // 32 x 32 -> 64-bit products of the even lanes, then of the odd ones.
      const __m512i even0 = _mm512_mul_epu32(c0[p], m0);
      const __m512i odd0 = _mm512_mul_epu32(_mm512_srli_epi64(c0[p], 32), m0);
      const __m512i even1 = _mm512_mul_epu32(c2[p], m1);
      const __m512i odd1 = _mm512_mul_epu32(_mm512_srli_epi64(c2[p], 32), m1);
      const __m512i hi0 = _mm512_mask_blend_epi32(kOdd, _mm512_srli_epi64(even0, 32), odd0);
      const __m512i lo0 = _mm512_mask_blend_epi32(kOdd, even0, _mm512_slli_epi64(odd0, 32));
      const __m512i hi1 = _mm512_mask_blend_epi32(kOdd, _mm512_srli_epi64(even1, 32), odd1);
      const __m512i lo1 = _mm512_mask_blend_epi32(kOdd, even1, _mm512_slli_epi64(odd1, 32));
      c0[p] = _mm512_ternarylogic_epi32(hi1, c1[p], k0, 0x96);  // three-way xor
      c2[p] = _mm512_ternarylogic_epi32(hi0, c3[p], k1, 0x96);
      c1[p] = lo1;
      c3[p] = lo0;
    }
    key0 += kWeyl0;
    key1 += kWeyl1;
  }
}

template <int P>
void philox_block(uint32_t key0, uint32_t key1, uint32_t a, uint32_t d, const uint32_t* b, const uint32_t* c,
                  uint32_t* const out[4]) {
  __m512i c0[P], c1[P], c2[P], c3[P];
  for (int p = 0; p < P; ++p) {
    c0[p] = _mm512_set1_epi32(int(a));
    c1[p] = _mm512_loadu_si512(b + 16 * p);
    c2[p] = _mm512_loadu_si512(c + 16 * p);
    c3[p] = _mm512_set1_epi32(int(d));
  }
  philox_vectors<P>(key0, key1, c0, c1, c2, c3);
  for (int p = 0; p < P; ++p) {
    _mm512_storeu_si512(out[0] + 16 * p, c0[p]);
    _mm512_storeu_si512(out[1] + 16 * p, c1[p]);
    _mm512_storeu_si512(out[2] + 16 * p, c2[p]);
    _mm512_storeu_si512(out[3] + 16 * p, c3[p]);
  }
}
#endif

}  // namespace

void philox_words_lanes(uint64_t seed, RandomStream stream, uint32_t a, const uint32_t* b, const uint32_t* c,
                        int n, uint32_t* out0, uint32_t* out1, uint32_t* out2, uint32_t* out3) {
  int k = 0;
#if defined(__AVX512F__)
  const uint32_t key0 = uint32_t(seed), key1 = uint32_t(seed >> 32) ^ (uint32_t(stream) << 24);
  const uint32_t d = uint32_t(stream);
  for (; k + 64 <= n; k += 64) {
    uint32_t* const out[4] = {out0 + k, out1 + k, out2 + k, out3 + k};
    philox_block<4>(key0, key1, a, d, b + k, c + k, out);
  }
  // Two vectors at a time: a packet's draws at 4 samples per pixel.
  for (; k + 32 <= n; k += 32) {
    uint32_t* const out[4] = {out0 + k, out1 + k, out2 + k, out3 + k};
    philox_block<2>(key0, key1, a, d, b + k, c + k, out);
  }
  for (; k + 16 <= n; k += 16) {
    uint32_t* const out[4] = {out0 + k, out1 + k, out2 + k, out3 + k};
    philox_block<1>(key0, key1, a, d, b + k, c + k, out);
  }
#endif
  for (; k < n; ++k) {
    const auto w = philox_words(seed, stream, a, b[k], c[k]);
    out0[k] = w[0];
    out1[k] = w[1];
    out2[k] = w[2];
    out3[k] = w[3];
  }
}

}  // namespace ldy::render
