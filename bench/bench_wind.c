/* Benchmark: wind field of the default bridge (deck nodes + both platforms,
 * 3 components, 600 s at 0.01 s): factors per U and synthesis per record
 * reported separately (median of 3 records), with memory. The default
 * points lie on one line, so the factors are the closed form of the Markov
 * structure; with --dense the dense LAPACK path (spec.dense, what every
 * factorisation used before) is timed on the same points too, with the
 * ratios of the two and the largest difference of one record between them.
 *   bench_wind [scenario] [U] [--dense]
 * "#bench" lines are read by scripts/bench.sh. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "bench_util.h"

#include "wvbi/adapt.h"
#include "wvbi/wind.h"

typedef struct timing {
  double factors, record[3]; /* [s]; record sorted */
  size_t bytes;
  double jitter;
} timing;

static int time_path(const wvbi_wind_spec *sp, timing *t, wvbi_wind_record **keep, wvbi_error *err) {
  double t0 = bench_now();
  wvbi_wind_factors *f = NULL;
  if (wvbi_wind_factors_create(sp, &f, err)) return 1;
  t->factors = bench_now() - t0;
  t->bytes = wvbi_wind_factors_bytes(f);
  t->jitter = wvbi_wind_factors_jitter(f);
  for (int r = 0; r < 3; r++) {
    wvbi_wind_record *rec = NULL;
    t0 = bench_now();
    if (wvbi_wind_record_generate(f, (uint64_t)(r + 1), &rec, err)) {
      wvbi_wind_factors_free(f);
      return 1;
    }
    t->record[r] = bench_now() - t0;
    if (r == 0 && keep)
      *keep = rec;
    else
      wvbi_wind_record_free(rec);
  }
  qsort(t->record, 3, sizeof t->record[0], bench_cmp);
  wvbi_wind_factors_free(f);
  return 0;
}

/* Largest |a - b| relative to a's standard deviation, worst component. */
static double record_diff(const wvbi_wind_record *a, const wvbi_wind_record *b) {
  const size_t n = a->n_points * a->n_steps;
  double worst = 0;
  for (int c = 0; c < 3; c++) {
    const float *p = a->turb + (size_t)c * n, *q = b->turb + (size_t)c * n;
    double s2 = 0, dmax = 0;
    for (size_t i = 0; i < n; i++) {
      s2 += (double)p[i] * p[i];
      dmax = fmax(dmax, fabs((double)p[i] - q[i]));
    }
    worst = fmax(worst, dmax / sqrt(s2 / (double)n));
  }
  return worst;
}

int main(int argc, char **argv) {
  const char *path = "scenarios/queensferry-convoy.yaml";
  double U = 20.0;
  int dense = 0, pos = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--dense"))
      dense = 1;
    else if (pos++ == 0)
      path = argv[i];
    else
      U = atof(argv[i]);
  }
  wvbi_error err;
  wvbi_scenario *s = NULL;
  wvbi_modes *m = NULL;
  if (wvbi_scenario_load(path, &s, &err) || wvbi_adapt_modes(s, &m, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    return 2;
  }
  wvbi_wind_spec sp;
  if (wvbi_adapt_wind_spec(s, m, U, &sp, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    return 2;
  }
  const size_t K = (size_t)floor(sp.cutoff_hz * sp.duration + 1e-9);
  timing tc, td;
  wvbi_wind_record *rc = NULL, *rd = NULL;
  if (time_path(&sp, &tc, dense ? &rc : NULL, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  printf("wind, U = %g m/s: %zu points, %g s at %g s, cut-off %g Hz (%zu frequencies)\n", U, sp.n_points, sp.duration,
         sp.dt, sp.cutoff_hz, K);
  printf("  closed form: factors %.3f s, %.1f MB, jitter %g\n", tc.factors, tc.bytes / 1e6, tc.jitter);
  printf("  record: median %.2f s (min %.2f, max %.2f), %.1f MB as float; factors / record %.3f\n", tc.record[1],
         tc.record[0], tc.record[2], wvbi_wind_record_bytes(&sp) / 1e6, tc.factors / tc.record[1]);
  bench_emit("wind_points", (double)sp.n_points);
  bench_emit("wind_frequencies", (double)K);
  bench_emit("wind_factors_s", tc.factors);
  bench_emit("wind_factors_mb", tc.bytes / 1e6);
  bench_emit("wind_record_s_median", tc.record[1]);
  bench_emit("wind_record_s_min", tc.record[0]);
  bench_emit("wind_record_s_max", tc.record[2]);
  printf("  peak resident memory: %.0f MB%s\n", ru.ru_maxrss / 1024.0,
         dense ? " (with record 1 kept for --dense)" : "");
  if (dense) {
    sp.dense = 1;
    if (time_path(&sp, &td, &rd, &err)) {
      fprintf(stderr, "%s\n", err.msg);
      return 1;
    }
    printf("  dense LAPACK: factors %.2f s, %.1f MB, jitter %g; record median %.2f s\n", td.factors, td.bytes / 1e6,
           td.jitter, td.record[1]);
    printf("  dense / closed form: factors time %.0f, factors memory %.2f, record time %.2f\n", td.factors / tc.factors,
           (double)td.bytes / (double)tc.bytes, td.record[1] / tc.record[1]);
    printf("  record 1, dense against closed form: largest difference %.2g sigma\n", record_diff(rc, rd));
    wvbi_wind_record_free(rc);
    wvbi_wind_record_free(rd);
  }
  wvbi_wind_spec_free(&sp);
  wvbi_bridge_modes_free(m);
  wvbi_scenario_free(s);
  return 0;
}
