/* study: one scenario at one U. The speeds a check checks (the analysis's,
 * the sweep section's, else the convoy's); the lanes a study is given are
 * the ones its surface follows (a sweep finds them once per scenario), and
 * without them it finds the deck's; too many lanes refused; a record is a
 * function of its number (the same bytes twice, others for another); a
 * convoy's analysis reports each of its vehicles with finite ratios. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "test_util.h"
#include "wvbi/adapt.h"
#include "wvbi/study.h"

static wvbi_scenario *load_short(const char *extra) {
  char path[128];
  snprintf(path, sizeof path, "%s/s.yaml", test_tmpdir);
  char *text = NULL;
  size_t len = 0;
  FILE *in = fopen(WVBI_SOURCE_DIR "/tests/data/short-deck.yaml", "r");
  assert_non_null(in);
  fseek(in, 0, SEEK_END);
  len = (size_t)ftell(in);
  fseek(in, 0, SEEK_SET);
  text = calloc(len + 1, 1);
  assert_true(fread(text, 1, len, in) == len);
  fclose(in);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fputs(extra, f);
  fclose(f);
  free(text);
  wvbi_scenario *s = NULL;
  wvbi_error err = {0};
  if (wvbi_scenario_load(path, &s, &err)) fail_msg("%s", err.msg);
  return s;
}

static void test_check_speeds(void **state) {
  (void)state;
  double v[8];
  wvbi_scenario *s = load_short("");
  assert_int_equal(wvbi_study_check_speeds(s, v, 8), 1);
  assert_true(v[0] == 80.0); /* the convoy's own */
  wvbi_scenario_free(s);
  /* short-deck.yaml's analysis section is its last: its speeds follow it */
  s = load_short("  speeds_kmh: [60, 70]\nsweep:\n  speeds_kmh: [90]\n");
  assert_int_equal(wvbi_study_check_speeds(s, v, 8), 3);
  assert_true(v[0] == 60.0 && v[1] == 70.0 && v[2] == 90.0);
  assert_int_equal(wvbi_study_check_speeds(s, v, 2), 2); /* at most cap */
  wvbi_scenario_free(s);
}

static void test_lanes_given(void **state) {
  (void)state;
  wvbi_scenario *s = load_short("");
  wvbi_modes *m = NULL;
  wvbi_error err = {0};
  if (wvbi_adapt_modes(s, &m, &err)) fail_msg("%s", err.msg);
  wvbi_study *own = NULL, *given = NULL;
  if (wvbi_study_create(s, m, 0.0, &own, &err)) fail_msg("%s", err.msg);
  /* the deck's four lanes, two a direction */
  assert_int_equal(own->n_lanes, 4);
  for (size_t l = 0; l < 4; l++) assert_true(own->lane_e[l] == s->deck.lanes[l].e);
  const double lanes[2] = {-2.385, 6.125};
  if (wvbi_study_create_on_lanes(s, m, 0.0, lanes, 2, &given, &err)) fail_msg("%s", err.msg);
  assert_int_equal(given->n_lanes, 2);
  assert_true(given->lane_e[0] == -2.385 && given->lane_e[1] == 6.125);
  /* the surface's wheel lines follow the lanes given: e -+ the truck's half track */
  int at_lane = 0;
  for (size_t i = 0; i < given->surface_spec.n_lines; i++)
    at_lane |= fabs(given->surface_spec.lines[i].y - (-2.385 - given->reg.models[0].half_track)) < 1e-12;
  assert_true(at_lane);
  wvbi_study_free(own);
  wvbi_study_free(given);
  double many[WVBI_MAX_ROAD_LANES + 1] = {0};
  wvbi_study *none = NULL;
  assert_int_equal(wvbi_study_create_on_lanes(s, m, 0.0, many, WVBI_MAX_ROAD_LANES + 1, &none, &err), WVBI_EINPUT);
  assert_null(none);
  wvbi_bridge_modes_free(m);
  wvbi_scenario_free(s);
}

static void test_records_and_analysis(void **state) {
  (void)state;
  wvbi_scenario *s = load_short("");
  wvbi_modes *m = NULL;
  wvbi_error err = {0};
  if (wvbi_adapt_modes(s, &m, &err)) fail_msg("%s", err.msg);
  wvbi_study *st = NULL;
  if (wvbi_study_create(s, m, 15.0, &st, &err)) fail_msg("%s", err.msg);
  wvbi_record a, b, c;
  assert_int_equal(wvbi_study_record_make(st, 3, &a, &err), WVBI_OK);
  assert_int_equal(wvbi_study_record_make(st, 3, &b, &err), WVBI_OK);
  assert_int_equal(wvbi_study_record_make(st, 4, &c, &err), WVBI_OK);
  const size_t nw = 3 * a.wind->n_points * a.wind->n_steps;
  assert_memory_equal(a.wind->turb, b.wind->turb, nw * sizeof *a.wind->turb);
  assert_true(memcmp(a.wind->turb, c.wind->turb, nw * sizeof *a.wind->turb) != 0);
  wvbi_analysis_result res;
  assert_int_equal(wvbi_study_analyse(st, &a, 80.0, NULL, &res, &err), WVBI_OK);
  assert_int_equal(res.n_vehicles, 2); /* the convoy's two trucks */
  for (int k = 0; k < WVBI_N_RATIOS; k++) assert_true(isfinite(res.peak[k]) && res.peak[k] >= 0);
  assert_true(res.peak[WVBI_RATIO_ACCIDENT] > 0);
  wvbi_study_result_free(&res);
  wvbi_study_record_free(&a);
  wvbi_study_record_free(&b);
  wvbi_study_record_free(&c);
  wvbi_study_free(st);
  wvbi_bridge_modes_free(m);
  wvbi_scenario_free(s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_check_speeds),
      cmocka_unit_test(test_lanes_given),
      cmocka_unit_test(test_records_and_analysis),
  };
  return cmocka_run_group_tests(tests, tmpdir_setup, tmpdir_teardown);
}
