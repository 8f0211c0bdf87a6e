/* Counter-based random numbers (Philox4x32-10, Salmon et al., "Parallel random
 * numbers: as easy as 1, 2, 3", SC 2011). A number is a pure function of a key
 * (master seed, purpose, record) and a counter (e.g. line, frequency index):
 * records are independent of each other and of the order they are made in,
 * for any thread or MPI rank count. */
#ifndef WVBI_RNG_H
#define WVBI_RNG_H

#include <stddef.h>
#include <stdint.h>

#include "wvbi/core.h"

/* Purposes: one independent family of streams each. */
enum wvbi_rng_purpose { WVBI_RNG_PAVEMENT = 1, WVBI_RNG_WIND = 2, WVBI_RNG_BOOTSTRAP = 3, WVBI_RNG_TRAFFIC = 4 };

typedef struct wvbi_rng_key {
  uint32_t k[2];
} wvbi_rng_key;

/* Key of (master seed, purpose, record, extra) where extra tells streams of the
 * same purpose apart (e.g. a hash of the road class, or the wind speed). */
WVBI_API wvbi_rng_key wvbi_core_rng_key_make(uint64_t seed, uint32_t purpose, uint64_t record, uint64_t extra);

/* Four 32-bit outputs for counter (c0, c1, c2, c3). */
WVBI_API void wvbi_core_rng_philox(wvbi_rng_key key, const uint32_t ctr[4], uint32_t out[4]);

/* Uniform double in [0, 1) for counter (a, b): 53 random bits. */
WVBI_API double wvbi_core_rng_uniform(wvbi_rng_key key, uint64_t a, uint64_t b);
/* u[j] = wvbi_core_rng_uniform(key, a, b0 + j) for j < n, bit for bit, several
 * counters at a time (about 4 x faster than one by one with AVX2). */
WVBI_API void wvbi_core_rng_uniform_run(wvbi_rng_key key, uint64_t a, uint64_t b0, size_t n, double *u);

/* 64-bit FNV-1a hash of a text (stable stream ids from names). */
WVBI_API uint64_t wvbi_core_rng_hash_str(const char *s);

#endif
