/* results: a set of analyses' statistics (paper §4.1, Eq. 20) and critical
 * driving speeds (§5.1) from peaks made by hand: the record mean and its
 * sample standard deviation against the closed form, records not analysed
 * (NAN) left out, the auto stop rule on W95, the critical speed where the
 * mean ratio crosses 1 (linear between the speeds) and none where it does
 * not, and the labels of the per-vehicle tables. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "test_util.h"
#include "wvbi/results.h"

/* One convoy group at U = 20 m/s, three cases at 60, 80 and 100 km/h, four
 * records; the accident ratio of case i on record r is base[i] + dev[r]
 * (the deviations sum to 0: the record mean is base[i]). */
static const double base[3] = {0.6, 0.9, 1.3}, dev[4] = {-0.05, 0.02, 0.07, -0.04};
static const double U[1] = {20.0};
static const wvbi_results_group group = {.scenario = "conv", .convoy = 1, .road = "A", .corr = WVBI_CORR_ISOTROPIC};
static wvbi_results_case cases[3];

static void make_set(wvbi_results_set *rs) {
  for (size_t i = 0; i < 3; i++)
    cases[i] = (wvbi_results_case){.group = 0,
                                   .iu = 0,
                                   .V = 60.0 + 20.0 * (double)i,
                                   .seed = 7,
                                   .auto_mask = 1u << WVBI_RATIO_ACCIDENT,
                                   .target_w95 = 0.1};
  *rs = (wvbi_results_set){.n_groups = 1, .groups = &group, .n_u = 1, .u = U, .n_cases = 3, .cases = cases};
  assert_int_equal(wvbi_results_set_alloc(rs, 4, NULL), WVBI_OK);
  for (size_t i = 0; i < 3; i++)
    for (size_t r = 1; r <= 4; r++)
      for (int k = 0; k < WVBI_N_RATIOS; k++) wvbi_results_peak(rs, i, r)[k] = base[i] + dev[r - 1];
}

static void test_stats_of_records(void **state) {
  (void)state;
  wvbi_results_set rs;
  make_set(&rs);
  wvbi_stats st;
  assert_int_equal(wvbi_results_stats(&rs, 1, WVBI_RATIO_ACCIDENT, 4, 0, &st), WVBI_OK);
  double ss = 0;
  for (int r = 0; r < 4; r++) ss += dev[r] * dev[r];
  assert_int_equal(st.n, 4);
  assert_near(st.mean, 0.9, 1e-15);
  assert_near(st.std, sqrt(ss / 3.0), 1e-15); /* n - 1 */
  assert_true(st.ci_low <= st.mean && st.mean <= st.ci_high && st.w95 > 0);
  /* a record not analysed is left out: the first three */
  for (int k = 0; k < WVBI_N_RATIOS; k++) wvbi_results_peak(&rs, 1, 4)[k] = NAN;
  assert_int_equal(wvbi_results_count(&rs, 1, 4), 3);
  assert_int_equal(wvbi_results_stats(&rs, 1, WVBI_RATIO_ACCIDENT, 4, 0, &st), WVBI_OK);
  assert_int_equal(st.n, 3);
  assert_near(st.mean, 0.9 + (dev[0] + dev[1] + dev[2]) / 3.0, 1e-15);
  wvbi_results_set_free(&rs);
}

static void test_auto_stop(void **state) {
  (void)state;
  wvbi_results_set rs;
  make_set(&rs);
  /* W95 of the accident ratio: about 4 sigma / (sqrt(n) mean), 0.06 to 0.13 here */
  wvbi_stats st;
  double w95[3];
  for (size_t i = 0; i < 3; i++) {
    assert_int_equal(wvbi_results_stats(&rs, i, WVBI_RATIO_ACCIDENT, 4, 0, &st), WVBI_OK);
    w95[i] = st.w95;
  }
  for (size_t i = 0; i < 3; i++) cases[i].target_w95 = w95[i] * 1.001;
  assert_true(wvbi_results_targets_met(&rs, 4));
  cases[2].target_w95 = w95[2] * 0.999; /* one case just short of its target: not met */
  assert_false(wvbi_results_targets_met(&rs, 4));
  cases[2].target_w95 = 1e9;
  assert_false(wvbi_results_targets_met(&rs, 1)); /* one record is not enough */
  wvbi_results_set_free(&rs);
}

static void test_critical_speed(void **state) {
  (void)state;
  wvbi_results_set rs;
  make_set(&rs);
  size_t n = 0;
  /* mean 0.9 at 80 km/h, 1.3 at 100: crosses 1 at 80 + 20 (1 - 0.9) / (1.3 - 0.9) = 85 km/h */
  assert_near(wvbi_results_critical_speed(&rs, 0, 0, WVBI_RATIO_ACCIDENT, 4, &n), 85.0, 1e-12);
  assert_int_equal(n, 3);
  /* below 1 at every speed: no critical speed */
  for (size_t r = 1; r <= 4; r++) wvbi_results_peak(&rs, 2, r)[WVBI_RATIO_ACCIDENT] = 0.95;
  assert_true(isnan(wvbi_results_critical_speed(&rs, 0, 0, WVBI_RATIO_ACCIDENT, 4, &n)));
  /* above 1 at the lowest speed already: 0 km/h */
  for (size_t r = 1; r <= 4; r++) wvbi_results_peak(&rs, 0, r)[WVBI_RATIO_ACCIDENT] = 1.2;
  assert_true(wvbi_results_critical_speed(&rs, 0, 0, WVBI_RATIO_ACCIDENT, 4, &n) == 0.0);
  wvbi_results_set_free(&rs);
}

static void test_labels(void **state) {
  (void)state;
  wvbi_results_set rs;
  make_set(&rs);
  char label[64];
  wvbi_results_case_label(&rs, 2, label, sizeof label);
  assert_string_equal(label, "U20_V100");
  wvbi_results_group traffic = group;
  traffic.convoy = 0;
  rs.groups = &traffic;
  cases[0].V = 0;
  wvbi_results_case_label(&rs, 0, label, sizeof label);
  assert_string_equal(label, "U20_conv");
  wvbi_results_set_free(&rs);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_stats_of_records),
      cmocka_unit_test(test_auto_stop),
      cmocka_unit_test(test_critical_speed),
      cmocka_unit_test(test_labels),
  };
  return cmocka_run_group_tests(tests, tmpdir_setup, tmpdir_teardown);
}
