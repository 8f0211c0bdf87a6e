/* Benchmark: one record of the road surface for the whole carriageway of the
 * default bridge (6 lanes, truck wheel lines, both platforms, dr = 1 cm).
 * Prints the median of 5 runs (or WVBI_BENCH_REPS), and the time per line-
 * frequency (machine-independent ratio against one FFT of the same length);
 * "#bench" lines are read by scripts/bench.sh. */
#include <fftw3.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench_util.h"

#include "wvbi/adapt.h"
#include "wvbi/pavement.h"

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : "scenarios/queensferry-convoy.yaml";
  wvbi_error err;
  wvbi_scenario *s = NULL;
  wvbi_modes *m = NULL;
  if (wvbi_scenario_load(path, &s, &err) || wvbi_adapt_modes(s, &m, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    return 2;
  }
  const double b = 1.1, radius = argc > 2 ? atof(argv[2]) : 0.0;
  wvbi_surface_spec sp;
  if (wvbi_adapt_surface_spec(s, s->pavement.road, s->pavement.correlation, radius, &b, 1, &sp, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    return 2;
  }
  const int reps = bench_reps(5);
  double t[16];
  for (int i = 0; i < reps; i++) {
    wvbi_surface *surf = NULL;
    double t0 = bench_now();
    if (wvbi_pavement_surface_generate(&sp, (uint64_t)(i + 1), &surf, &err)) {
      fprintf(stderr, "%s\n", err.msg);
      return 1;
    }
    t[i] = bench_now() - t0;
    wvbi_pavement_surface_free(surf);
  }
  qsort(t, (size_t)reps, sizeof t[0], bench_cmp);
  /* Reference: one complex-to-real FFT of the same length. */
  const size_t np = (size_t)((sp.x_end - sp.x_start) / sp.dr + 1.5);
  double *buf = fftw_malloc(np * sizeof *buf);
  fftw_complex *in = fftw_malloc((np / 2 + 1) * sizeof *in);
  for (size_t i = 0; i < np / 2 + 1; i++) in[i][0] = in[i][1] = 1e-3 * (double)(i % 7);
  fftw_plan p = fftw_plan_dft_c2r_1d((int)np, in, buf, FFTW_ESTIMATE);
  double f0 = bench_now();
  for (int i = 0; i < 10; i++) fftw_execute(p);
  const double tfft = (bench_now() - f0) / 10;
  printf("pavement record: %zu lines x %zu points (%.1f MB as float), R_W = %g m\n", sp.n_lines, np,
         wvbi_pavement_surface_bytes(&sp) / 1e6, radius);
  printf("  median of %d: %.3f s (min %.3f, max %.3f); one FFT of that length: %.4f s; ratio %.0f FFTs\n", reps,
         t[reps / 2], t[0], t[reps - 1], tfft, t[reps / 2] / tfft);
  bench_emit("pavement_s_median", t[reps / 2]);
  bench_emit("pavement_s_min", t[0]);
  bench_emit("pavement_s_max", t[reps - 1]);
  bench_emit("pavement_runs", reps);
  bench_emit("pavement_lines", (double)sp.n_lines);
  bench_emit("pavement_points", (double)np);
  fftw_destroy_plan(p);
  fftw_free(buf);
  fftw_free(in);
  wvbi_pavement_spec_free(&sp);
  wvbi_scenario_free(s);
  return 0;
}
