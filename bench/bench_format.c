/* Benchmark: the doubles of a peak-hour traffic recording (561k rows of time,
 * position 0-2700 m, eccentricity, speed 0-40 m/s, length, lateral offset:
 * 3.4 million) as %.17g text, by snprintf and by wvbi_io_format_double.
 * Prints the median of 5 runs (or WVBI_BENCH_REPS) of each, and their ratio
 * (machine-independent); checks that both wrote the same bytes. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_util.h"

#include "io/io_impl.h"

#define ROWS 561000
#define COLS 6

static uint64_t splitmix(uint64_t *s) {
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

static double uniform(uint64_t *s) { return (double)(splitmix(s) >> 11) * 0x1p-53; }

/* Rows as live.c records them: t_s, x_m, e_m, speed_ms, length_m, lat_m. */
static void fill(double *v) {
  static const double lanes[6] = {-9.25, -5.75, -2.25, 2.25, 5.75, 9.25}, lengths[4] = {4.5, 5.0, 12.0, 16.5};
  uint64_t s = 2385;
  for (size_t r = 0; r < ROWS; r++) {
    double *row = v + r * COLS;
    const double lat = uniform(&s) < 0.7 ? 0.0 : 0.4 * (uniform(&s) - 0.5);
    row[0] = 0.1 * (double)(r / 94); /* ~94 vehicles a step of 0.1 s */
    row[1] = 2700 * uniform(&s);
    row[2] = lanes[splitmix(&s) % 6] + lat;
    row[3] = 40 * uniform(&s);
    row[4] = lengths[splitmix(&s) % 4];
    row[5] = lat;
  }
}

static double run(const double *v, char *out, int ours, size_t *len) {
  const double t0 = bench_now();
  char *o = out;
  for (size_t i = 0; i < (size_t)ROWS * COLS; i++) {
    o += ours ? wvbi_io_format_double(o, v[i], 17) : (size_t)snprintf(o, WVBI_IO_NUMBER_LEN, "%.*g", 17, v[i]);
    *o++ = i % COLS == COLS - 1 ? '\n' : ',';
  }
  *len = (size_t)(o - out);
  return bench_now() - t0;
}

int main(void) {
  double *v = malloc(sizeof *v * ROWS * COLS);
  char *a = malloc((size_t)ROWS * COLS * WVBI_IO_NUMBER_LEN), *b = malloc((size_t)ROWS * COLS * WVBI_IO_NUMBER_LEN);
  if (!v || !a || !b) return 2;
  fill(v);
  const int reps = bench_reps(5);
  double ts[16], tw[16];
  size_t na = 0, nb = 0;
  for (int i = 0; i < reps; i++) {
    ts[i] = run(v, a, 0, &na);
    tw[i] = run(v, b, 1, &nb);
  }
  if (na != nb || memcmp(a, b, na) != 0) {
    fprintf(stderr, "bench_format: the two texts differ\n");
    return 1;
  }
  qsort(ts, (size_t)reps, sizeof ts[0], bench_cmp);
  qsort(tw, (size_t)reps, sizeof tw[0], bench_cmp);
  const double ms = ts[reps / 2], mw = tw[reps / 2];
  printf("%d doubles (%zu bytes of CSV), median of %d:\n", ROWS * COLS, na, reps);
  printf("  snprintf %%.17g            %8.3f s  %6.1f ns/double\n", ms, 1e9 * ms / (ROWS * COLS));
  printf("  wvbi_io_format_double %8.3f s  %6.1f ns/double  (%.1f x faster)\n", mw, 1e9 * mw / (ROWS * COLS), ms / mw);
  bench_emit("format_snprintf_s", ms);
  bench_emit("format_wvbi_s", mw);
  bench_emit("format_speedup", ms / mw);
  free(v);
  free(a);
  free(b);
  return 0;
}
