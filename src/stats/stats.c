/* Bootstrap confidence of the mean performance ratio (paper §4.1, Efron &
 * Tibshirani 1993) and critical wind curves (paper §5.1). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wvbi/core.h"
#include "wvbi/rng.h"
#include "wvbi/stats.h"

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

double wvbi_stats_percentile(const double *v, size_t n, double p) {
  const double h = p * (double)(n - 1);
  const size_t i = (size_t)floor(h);
  if (i + 1 >= n) return v[n - 1];
  return v[i] + (h - (double)i) * (v[i + 1] - v[i]);
}

int wvbi_stats_bootstrap(const double *x, size_t n, size_t size, size_t reps, uint64_t seed, uint64_t stream,
                         wvbi_stats *out) {
  memset(out, 0, sizeof *out);
  out->n = n;
  if (n == 0) return WVBI_EINPUT;
  double s = 0, s2 = 0;
  for (size_t i = 0; i < n; i++) s += x[i];
  out->mean = s / (double)n;
  for (size_t i = 0; i < n; i++) s2 += (x[i] - out->mean) * (x[i] - out->mean);
  out->std = n > 1 ? sqrt(s2 / (double)(n - 1)) : 0.0;
  if (!size) size = n;
  double *means = malloc(reps * sizeof *means), *u = malloc(size * sizeof *u);
  if (!means || !u) {
    free(means);
    free(u);
    return WVBI_ENOMEM;
  }
  const wvbi_rng_key key = wvbi_core_rng_key_make(seed, WVBI_RNG_BOOTSTRAP, stream, size);
  double mm = 0;
  for (size_t b = 0; b < reps; b++) {
    double acc = 0;
    wvbi_core_rng_uniform_run(key, b, 0, size, u); /* draw k: uniform (b, k) */
    for (size_t k = 0; k < size; k++) {
      size_t i = (size_t)(u[k] * (double)n);
      if (i >= n) i = n - 1;
      acc += x[i];
    }
    means[b] = acc / (double)size;
    mm += means[b];
  }
  mm /= (double)reps;
  qsort(means, reps, sizeof *means, cmp);
  out->ci_low = wvbi_stats_percentile(means, reps, 0.025);
  out->ci_high = wvbi_stats_percentile(means, reps, 0.975);
  out->w95 = mm != 0 ? (out->ci_high - out->ci_low) / fabs(mm) : 0.0;
  free(means);
  free(u);
  return WVBI_OK;
}

double wvbi_stats_critical_speed(const double *V, const double *eta, size_t n) {
  if (n == 0) return NAN;
  if (eta[0] > 1.0) return 0.0;
  for (size_t i = 0; i + 1 < n; i++)
    if (eta[i] < 1.0 && eta[i + 1] >= 1.0) return V[i] + (1.0 - eta[i]) * (V[i + 1] - V[i]) / (eta[i + 1] - eta[i]);
  return NAN;
}
