/* Philox4x32-10 counter-based generator (Salmon, Moraes, Dror, Shaw, SC 2011):
 * ten rounds of multiply-xor with the published constants; the key is derived
 * from (seed, purpose, record, extra) by SplitMix64 mixing. */
#include "wvbi/rng.h"

#include <stddef.h>

#define PHILOX_M0 0xD2511F53u
#define PHILOX_M1 0xCD9E8D57u
#define PHILOX_W0 0x9E3779B9u
#define PHILOX_W1 0xBB67AE85u

static uint64_t splitmix64(uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

wvbi_rng_key wvbi_core_rng_key_make(uint64_t seed, uint32_t purpose, uint64_t record, uint64_t extra) {
  uint64_t h = splitmix64(seed);
  h = splitmix64(h ^ (uint64_t)purpose);
  h = splitmix64(h ^ record);
  h = splitmix64(h ^ extra);
  wvbi_rng_key key = {{(uint32_t)h, (uint32_t)(h >> 32)}};
  return key;
}

void wvbi_core_rng_philox(wvbi_rng_key key, const uint32_t ctr[4], uint32_t out[4]) {
  uint32_t c0 = ctr[0], c1 = ctr[1], c2 = ctr[2], c3 = ctr[3];
  uint32_t k0 = key.k[0], k1 = key.k[1];
  for (int round = 0; round < 10; round++) {
    uint64_t p0 = (uint64_t)PHILOX_M0 * c0, p1 = (uint64_t)PHILOX_M1 * c2;
    uint32_t n0 = (uint32_t)(p1 >> 32) ^ c1 ^ k0;
    uint32_t n2 = (uint32_t)(p0 >> 32) ^ c3 ^ k1;
    c1 = (uint32_t)p1;
    c3 = (uint32_t)p0;
    c0 = n0;
    c2 = n2;
    k0 += PHILOX_W0;
    k1 += PHILOX_W1;
  }
  out[0] = c0;
  out[1] = c1;
  out[2] = c2;
  out[3] = c3;
}

/* 53 random bits of a Philox output. */
static double uniform_of(uint32_t c0, uint32_t c1) {
  const uint64_t bits = (((uint64_t)c0 << 32) | c1) >> 11;
  return (double)bits * (1.0 / 9007199254740992.0);
}

double wvbi_core_rng_uniform(wvbi_rng_key key, uint64_t a, uint64_t b) {
  const uint32_t ctr[4] = {(uint32_t)a, (uint32_t)(a >> 32), (uint32_t)b, (uint32_t)(b >> 32)};
  uint32_t out[4];
  wvbi_core_rng_philox(key, ctr, out);
  return uniform_of(out[0], out[1]);
}

uint64_t wvbi_core_rng_hash_str(const char *s) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (; *s; s++) {
    h ^= (unsigned char)*s;
    h *= 0x100000001b3ull;
  }
  return h;
}

static void uniform_run_scalar(wvbi_rng_key key, uint64_t a, uint64_t b0, size_t n, double *u) {
  for (size_t j = 0; j < n; j++) u[j] = wvbi_core_rng_uniform(key, a, b0 + j);
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(WVBI_NO_CLONES)
#include <immintrin.h>
#define RUN_AVX2 1
/* Four counters a vector, each 32-bit word in a 64-bit lane (the products
 * of _mm256_mul_epu32 are the 64-bit M c of the scalar rounds), two vectors
 * at a time; 53-bit integers made doubles exactly as two 32-bit halves
 * (2^52 + x as bits, less 2^52). Integer arithmetic and exact conversions:
 * the same bits as the scalar path. */
__attribute__((target("avx2"))) static void uniform_run_avx2(wvbi_rng_key key, uint64_t a, uint64_t b0, size_t n,
                                                             double *u) {
  const __m256i lo32 = _mm256_set1_epi64x(0xffffffffll), m0 = _mm256_set1_epi64x(PHILOX_M0),
                m1 = _mm256_set1_epi64x(PHILOX_M1), magic = _mm256_set1_epi64x(0x4330000000000000ll);
  const __m256d two52 = _mm256_set1_pd(4503599627370496.0), two32 = _mm256_set1_pd(4294967296.0),
                scale = _mm256_set1_pd(1.0 / 9007199254740992.0);
  size_t j = 0;
  for (; j + 8 <= n; j += 8) {
    __m256i c0[2], c1[2], c2[2], c3[2];
    for (int v = 0; v < 2; v++) {
      const uint64_t b = b0 + j + 4 * (uint64_t)v;
      c0[v] = _mm256_set1_epi64x((long long)(uint32_t)a);
      c1[v] = _mm256_set1_epi64x((long long)(a >> 32));
      const __m256i bb = _mm256_add_epi64(_mm256_set1_epi64x((long long)b), _mm256_set_epi64x(3, 2, 1, 0));
      c2[v] = _mm256_and_si256(bb, lo32);
      c3[v] = _mm256_srli_epi64(bb, 32);
    }
    uint32_t k0 = key.k[0], k1 = key.k[1];
    for (int round = 0; round < 10; round++) {
      const __m256i vk0 = _mm256_set1_epi64x(k0), vk1 = _mm256_set1_epi64x(k1);
      for (int v = 0; v < 2; v++) {
        const __m256i p0 = _mm256_mul_epu32(m0, c0[v]), p1 = _mm256_mul_epu32(m1, c2[v]);
        const __m256i n0 = _mm256_xor_si256(_mm256_xor_si256(_mm256_srli_epi64(p1, 32), c1[v]), vk0);
        const __m256i n2 = _mm256_xor_si256(_mm256_xor_si256(_mm256_srli_epi64(p0, 32), c3[v]), vk1);
        c1[v] = _mm256_and_si256(p1, lo32);
        c3[v] = _mm256_and_si256(p0, lo32);
        c0[v] = n0;
        c2[v] = n2;
      }
      k0 += PHILOX_W0;
      k1 += PHILOX_W1;
    }
    for (int v = 0; v < 2; v++) {
      /* bits = (c0 << 32 | c1) >> 11 = c0 << 21 | c1 >> 11: hi = its top 21 bits (c0 >> 11), lo its low 32 */
      const __m256i hi = _mm256_srli_epi64(c0[v], 11);
      const __m256i lo =
          _mm256_and_si256(_mm256_or_si256(_mm256_slli_epi64(c0[v], 21), _mm256_srli_epi64(c1[v], 11)), lo32);
      const __m256d dh = _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(hi, magic)), two52);
      const __m256d dl = _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(lo, magic)), two52);
      _mm256_storeu_pd(u + j + 4 * (size_t)v, _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(dh, two32), dl), scale));
    }
  }
  uniform_run_scalar(key, a, b0 + j, n - j, u + j);
}
#endif

void wvbi_core_rng_uniform_run(wvbi_rng_key key, uint64_t a, uint64_t b0, size_t n, double *u) {
#ifdef RUN_AVX2
  if (__builtin_cpu_supports("avx2")) {
    uniform_run_avx2(key, a, b0, n, u);
    return;
  }
#endif
  uniform_run_scalar(key, a, b0, n, u);
}
