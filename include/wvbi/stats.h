/* wvbi stats: record-to-record statistics (paper §4.1, Eq. 20) and critical
 * wind curves (paper §5.1). */
#ifndef WVBI_STATS_H
#define WVBI_STATS_H

#include <stddef.h>
#include <stdint.h>

#include "wvbi/core.h"

typedef struct wvbi_stats {
  size_t n;               /* records */
  double mean, std;       /* of the sample (std with n - 1) */
  double ci_low, ci_high; /* bootstrap 95 % interval of the mean: 2.5th, 97.5th percentiles */
  double w95;             /* normalised width (ci_high - ci_low) / mean of the replications (Eq. 20) */
} wvbi_stats;

/* Bootstrap of the mean of `size` draws with replacement from x[0..n-1],
 * `reps` replications (paper: 1000), reproducible from (seed, stream). */
WVBI_API int wvbi_stats_bootstrap(const double *x, size_t n, size_t size, size_t reps, uint64_t seed, uint64_t stream,
                                  wvbi_stats *out);

/* Percentile p in [0, 1] of the sorted values v[0..n-1], linear between
 * order statistics. */
WVBI_API double wvbi_stats_percentile(const double *v, size_t n, double p);

/* Critical driving speed (§5.1): V ascending. Returns V_C by linear
 * interpolation at the lowest crossing of eta = 1; 0 when eta > 1 already at
 * the lowest speed; NAN when eta < 1 at every speed (no crossing). */
WVBI_API double wvbi_stats_critical_speed(const double *V, const double *eta, size_t n);

#endif
