/* Statistics: bootstrap interval of the mean against the normal theory,
 * reproducibility, and the critical wind curve rules of paper §5.1. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "test_util.h"
#include "wvbi/io.h"
#include "wvbi/results.h"
#include "wvbi/rng.h"
#include "wvbi/stats.h"

static void test_bootstrap_normal(void **state) {
  (void)state;
  /* 400 normal samples (Box-Muller on Philox), mean 1.23, sigma 0.17 */
  const size_t n = 400;
  double x[400];
  wvbi_rng_key key = wvbi_core_rng_key_make(99, 7, 0, 0);
  for (size_t i = 0; i < n; i++) {
    const double u1 = wvbi_core_rng_uniform(key, i, 0), u2 = wvbi_core_rng_uniform(key, i, 1);
    x[i] = 1.23 + 0.17 * sqrt(-2 * log(1 - u1)) * cos(2 * M_PI * u2);
  }
  wvbi_stats s;
  assert_int_equal(wvbi_stats_bootstrap(x, n, n, 1000, 5, 0, &s), 0);
  const double half = 1.959964 * s.std / sqrt((double)n);
  assert_rel(s.ci_high - s.ci_low, 2 * half, 0.10);
  assert_near(0.5 * (s.ci_low + s.ci_high), s.mean, 0.1 * half);
  assert_near(s.w95, (s.ci_high - s.ci_low) / s.mean, 0.01 * s.w95);
  wvbi_stats s2;
  assert_int_equal(wvbi_stats_bootstrap(x, n, n, 1000, 5, 0, &s2), 0);
  assert_memory_equal(&s, &s2, sizeof s); /* same seed, same interval */
  /* Smaller samples: wider interval (Fig. 7b). */
  wvbi_stats s10;
  wvbi_stats_bootstrap(x, n, 10, 1000, 5, 0, &s10);
  assert_true(s10.w95 > 4 * s.w95);
}

static void test_critical_speed(void **state) {
  (void)state;
  const double V[9] = {60, 70, 80, 90, 100, 110, 120, 130, 140};
  const double a[9] = {0.5, 0.6, 0.7, 0.8, 0.9, 1.1, 1.2, 1.3, 1.4};
  assert_near(wvbi_stats_critical_speed(V, a, 9), 105.0, 1e-12); /* interpolation */
  const double b[9] = {1.01, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8};
  assert_near(wvbi_stats_critical_speed(V, b, 9), 0.0, 0); /* unsafe at 60 km/h */
  const double c[9] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.99};
  assert_true(isnan(wvbi_stats_critical_speed(V, c, 9))); /* safe at 140 km/h: none */
  const double d[9] = {0.5, 0.8, 1.2, 0.9, 0.7, 1.1, 1.3, 1.4, 1.5};
  assert_near(wvbi_stats_critical_speed(V, d, 9), 75.0, 1e-12); /* the lowest of several crossings */
}

/* w95.csv of 1030 records: every sample size up to 100, then sizes growing by
 * 5 % and the last (all 1030 cost 441 s, as many bootstraps of N draws as N);
 * w95_max.csv has the same sizes and no row for a size without data. */
static void test_w95_sizes(void **state) {
  (void)state;
  const size_t n = 1030;
  wvbi_results_group g = {.scenario = "s", .convoy = 1, .road = "A", .wheel_radius = 0};
  wvbi_results_case c = {.group = 0, .iu = 0, .V = 80, .seed = 1};
  const double u = 20;
  wvbi_results_set rs = {.n_groups = 1, .groups = &g, .n_u = 1, .u = &u, .n_cases = 1, .cases = &c};
  assert_int_equal(wvbi_results_set_alloc(&rs, n, NULL), 0);
  wvbi_rng_key key = wvbi_core_rng_key_make(5, 7, 0, 0);
  for (size_t r = 1; r <= n; r++)
    for (int k = 0; k < WVBI_N_RATIOS; k++)
      wvbi_results_peak(&rs, 0, r)[k] = 0.5 + 0.1 * wvbi_core_rng_uniform(key, r, (uint64_t)k);
  wvbi_error err = {0};
  assert_int_equal(wvbi_results_write_tables(&rs, n, test_tmpdir, &err), 0);
  char path[128];
  snprintf(path, sizeof path, "%s/w95.csv", test_tmpdir);
  wvbi_csv_table t;
  assert_int_equal(wvbi_io_csv_read(path, &t, &err), 0);
  const long cn = wvbi_io_csv_column(&t, "n_records"), cr = wvbi_io_csv_column(&t, "ratio");
  assert_true(cn >= 0 && cr >= 0);
  size_t rows = 0, last = 0, prev = 0, below = 0;
  for (size_t r = 0; r < t.n_rows; r++) {
    if (strcmp(t.rows[r][cr], t.rows[0][cr]) != 0) continue; /* one ratio */
    const size_t q = (size_t)strtoul(t.rows[r][cn], NULL, 10);
    assert_true(q > prev);
    if (q <= 100)
      below++;
    else
      assert_true((double)q <= ceil(1.05 * (double)prev) || q == n);
    prev = last = q;
    rows++;
  }
  print_message("w95.csv: %zu sample sizes of 1..%zu for each ratio\n", rows, n);
  assert_int_equal(below, 100);
  assert_int_equal(last, n);
  assert_true(rows < 160);
  wvbi_io_csv_table_free(&t);
  snprintf(path, sizeof path, "%s/w95_max.csv", test_tmpdir);
  assert_int_equal(wvbi_io_csv_read(path, &t, &err), 0);
  assert_int_equal(t.n_rows, rows);
  wvbi_io_csv_table_free(&t);
  wvbi_results_set_free(&rs);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_bootstrap_normal), cmocka_unit_test(test_critical_speed),
                                     cmocka_unit_test(test_w95_sizes)};
  return cmocka_run_group_tests(tests, tmpdir_setup, tmpdir_teardown);
}
