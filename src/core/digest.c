/* A 2 x 64-bit digest of bytes for keys held in memory (the recordings'
 * cache) and for large inputs folded into the case keys: the XXH64 rounds of
 * Y. Collet's xxHash with two seeds over the same 32-byte stripes, about
 * 2 GB/s, against ~0.2 GB/s for wvbi_core_hash_bytes, whose byte-wise lanes
 * name the case folders and stay as they are. Streaming gives the digest of
 * all the pieces (a file in 1 MiB pieces, wvbi_core_digest_file in util.c). */
#include <string.h>

#include "wvbi/core.h"

#define P1 11400714785074694791ull
#define P2 14029467366897019727ull
#define P3 1609587929392839161ull
#define P4 9650029242287828579ull
#define P5 2870177450012600261ull

static const uint64_t seed[2] = {0, 0x9e3779b97f4a7c15ull};

static uint64_t rotl(uint64_t x, int r) { return (x << r) | (x >> (64 - r)); }
static uint64_t round64(uint64_t acc, uint64_t in) { return rotl(acc + in * P2, 31) * P1; }
static uint64_t merge64(uint64_t h, uint64_t v) { return (h ^ round64(0, v)) * P1 + P4; }

static uint64_t read64(const unsigned char *p) {
  uint64_t v;
  memcpy(&v, p, sizeof v);
  return v;
}

static uint64_t read32(const unsigned char *p) {
  uint32_t v;
  memcpy(&v, p, sizeof v);
  return v;
}

void wvbi_core_digest_init(wvbi_digest *d) {
  memset(d, 0, sizeof *d);
  for (int s = 0; s < 2; s++) {
    d->v[s][0] = seed[s] + P1 + P2;
    d->v[s][1] = seed[s] + P2;
    d->v[s][2] = seed[s];
    d->v[s][3] = seed[s] - P1;
  }
}

static void stripes(wvbi_digest *d, const unsigned char *p, size_t n) {
  for (size_t o = 0; o + 32 <= n; o += 32)
    for (int i = 0; i < 4; i++) {
      const uint64_t w = read64(p + o + 8 * (size_t)i);
      d->v[0][i] = round64(d->v[0][i], w);
      d->v[1][i] = round64(d->v[1][i], w);
    }
}

void wvbi_core_digest_add(wvbi_digest *d, const void *data, size_t n) {
  const unsigned char *p = data;
  d->len += n;
  if (d->n_tail) { /* complete the stripe begun before */
    const size_t take = n < 32 - d->n_tail ? n : 32 - d->n_tail;
    memcpy(d->tail + d->n_tail, p, take);
    d->n_tail += take;
    p += take;
    n -= take;
    if (d->n_tail < 32) return;
    stripes(d, d->tail, 32);
    d->n_tail = 0;
  }
  const size_t whole = n / 32 * 32;
  stripes(d, p, whole);
  memcpy(d->tail, p + whole, n - whole);
  d->n_tail = n - whole;
}

/* XXH64's end: the lanes merged (from 32 bytes on), then the last < 32 bytes. */
static uint64_t finish(const uint64_t *v, uint64_t sd, const unsigned char *p, size_t n_tail, uint64_t len) {
  uint64_t h;
  if (len >= 32) {
    h = rotl(v[0], 1) + rotl(v[1], 7) + rotl(v[2], 12) + rotl(v[3], 18);
    for (int i = 0; i < 4; i++) h = merge64(h, v[i]);
  } else {
    h = sd + P5;
  }
  h += len;
  const unsigned char *end = p + n_tail;
  for (; p + 8 <= end; p += 8) h = rotl(h ^ round64(0, read64(p)), 27) * P1 + P4;
  if (p + 4 <= end) {
    h = rotl(h ^ read32(p) * P1, 23) * P2 + P3;
    p += 4;
  }
  for (; p < end; p++) h = rotl(h ^ *p * P5, 11) * P1;
  h ^= h >> 33;
  h *= P2;
  h ^= h >> 29;
  h *= P3;
  return h ^ (h >> 32);
}

void wvbi_core_digest_final(const wvbi_digest *d, uint64_t out[2]) {
  for (int s = 0; s < 2; s++) out[s] = finish(d->v[s], seed[s], d->tail, d->n_tail, d->len);
}

void wvbi_core_digest(const void *p, size_t n, uint64_t out[2]) {
  wvbi_digest d;
  wvbi_core_digest_init(&d);
  wvbi_core_digest_add(&d, p, n);
  wvbi_core_digest_final(&d, out);
}
