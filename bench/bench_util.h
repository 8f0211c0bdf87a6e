/* Helpers shared by the benchmark programs. */
#ifndef WVBI_BENCH_UTIL_H
#define WVBI_BENCH_UTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static inline double bench_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static inline int bench_cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Repetitions: WVBI_BENCH_REPS if set (scripts/bench.sh, quick mode 1), else def. */
static inline int bench_reps(int def) {
  const char *s = getenv("WVBI_BENCH_REPS");
  const int n = s ? atoi(s) : def;
  return n < 1 ? 1 : n > 16 ? 16 : n;
}

/* A machine-readable figure for scripts/bench.sh: "#bench KEY VALUE". */
static inline void bench_emit(const char *key, double value) { printf("#bench %s %.9g\n", key, value); }

#endif
