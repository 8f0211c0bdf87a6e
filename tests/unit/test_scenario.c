/* Scenario files: the default scenario, defaults, and every error path
 * (message file:line:column: key.path: expected ..., found ...). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "test_util.h"

#include "wvbi/adapt.h"
#include "wvbi/scenario.h"

static const char *write_scenario(const char *name, const char *text) {
  static char path[256];
  snprintf(path, sizeof path, "%s/%s", test_tmpdir, name);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
  return path;
}

/* Loads text and expects an input error whose message contains needle
 * (written relative to the file: "@" stands for the file path). */
static void expect_error(const char *text, const char *needle) {
  const char *path = write_scenario("bad.yaml", text);
  char want[512];
  const char *at = strchr(needle, '@');
  if (at)
    snprintf(want, sizeof want, "%.*s%s%s", (int)(at - needle), needle, path, at + 1);
  else
    snprintf(want, sizeof want, "%s", needle);
  wvbi_scenario *s = (wvbi_scenario *)0x1;
  wvbi_error err = {0};
  assert_int_equal(wvbi_scenario_load(path, &s, &err), WVBI_EINPUT);
  assert_null(s);
  if (!strstr(err.msg, want)) fail_msg("message:\n%s\nlacks: %s", err.msg, want);
}

static void test_default_scenario(void **state) {
  (void)state;
  wvbi_scenario *s = NULL;
  wvbi_error err = {0};
  int rc = wvbi_scenario_load(WVBI_SOURCE_DIR "/scenarios/queensferry-convoy.yaml", &s, &err);
  if (rc) fail_msg("%s", err.msg);
  assert_int_equal(s->bridge.model, WVBI_BRIDGE_QUEENSFERRY);
  assert_int_equal(s->deck.n_lanes, 6);
  /* Left-hand traffic: backward kerb lane nearest the upwind (-y) parapet. */
  assert_near(s->deck.lanes[3].e, -(3.0 + 2.5 * 3.65), 1e-12);
  assert_near(s->deck.lanes[0].e, +(3.0 + 2.5 * 3.65), 1e-12);
  assert_int_equal(s->traffic.convoy.count, 9);
  assert_near(wvbi_adapt_road_gd0(s->pavement.road, s->pavement.gd0), 16e-6, 1e-18); /* ISO 8608 class A */
  assert_near(s->wind.intensity[0], 0.11, 0);
  assert_int_equal(s->analysis.records, 2);
  wvbi_modes *m = NULL;
  assert_int_equal(wvbi_adapt_modes(s, &m, &err), 0);
  assert_true(m->n_modes > 40);
  assert_near(s->deck.length, 2643.0, 0); /* set from the modes */
  wvbi_bridge_modes_free(m);
  wvbi_scenario_free(s);
}

static void test_defaults(void **state) {
  (void)state;
  const char *path = write_scenario("min.yaml", "bridge:\n  model: queensferry-like\n");
  wvbi_scenario *s = NULL;
  assert_int_equal(wvbi_scenario_load(path, &s, NULL), 0);
  assert_string_equal(s->name, "min");
  assert_near(s->analysis.dt, 0.01, 0);
  assert_near(s->bridge.damping, 0.005, 0);
  assert_near(s->deck.platform_upstream, 340.0, 0);
  assert_near(s->pavement.nN, 30.0, 0);
  assert_string_equal(s->pavement.road, "A");
  assert_int_equal(s->traffic.kind, WVBI_TRAFFIC_NONE);
  assert_near(s->assessment.friction, 0.9, 0);
  assert_int_equal(s->deck.n_sidewalks, 2);
  wvbi_scenario_free(s);
}

static void test_import_relative_paths(void **state) {
  (void)state;
  write_scenario("f.csv", "mode,frequency_hz\n1,0.75\n");
  write_scenario("s.csv", "x_m,p_1,h_1,alpha_1\n0,0,0,0\n100,0,0.01,0\n200,0,0,0\n");
  const char *path =
      write_scenario("imp.yaml", "bridge:\n  model: import\n  import:\n    frequencies: f.csv\n    shapes: s.csv\n");
  wvbi_scenario *s = NULL;
  wvbi_error err = {0};
  if (wvbi_scenario_load(path, &s, &err)) fail_msg("%s", err.msg);
  wvbi_modes *m = NULL;
  assert_int_equal(wvbi_adapt_modes(s, &m, &err), 0);
  assert_int_equal(m->n_modes, 1);
  assert_near(m->damping[0], 0.005, 0);
  assert_near(s->deck.length, 200.0, 0);
  wvbi_bridge_modes_free(m);
  wvbi_scenario_free(s);
}

static void test_syntax_and_schema_errors(void **state) {
  (void)state;
  expect_error("bridge:\n  model: [fe\n", "@:3:1: malformed YAML");
  expect_error("bridge:\n  model: queensferry-like\n  colour: red\n",
               "@:3:3: bridge.colour: unknown key (expected one of: model,");
  expect_error("bridge:\n  model: queensferry-like\n  damping_ratio: abc\n",
               "@:3:18: bridge.damping_ratio: expected a decimal number, found 'abc'");
  expect_error("bridge:\n  model: suspension\n",
               "@:2:10: bridge.model: expected one of queensferry-like, fe, import, ccx, found 'suspension'");
  expect_error("wind:\n  mean_speed_ms: 20\n", "@:1:1: bridge: required key is missing");
  expect_error("bridge: 3\n", "@:1:9: bridge: expected a mapping of keys, found '3'");
  expect_error("bridge:\n  model: queensferry-like\n  deck:\n    lanes_per_direction: -2\n",
               "@:4:26: bridge.deck.lanes_per_direction: expected a non-negative integer, found '-2'");
  expect_error("bridge:\n  model: queensferry-like\n  deck:\n    sidewalk_eccentricities_m: 18.5\n",
               "bridge.deck.sidewalk_eccentricities_m: expected a list, found '18.5'");
  expect_error("bridge:\n  model: queensferry-like\n  model: fe\n", "@:3:3: bridge.model: key given twice");
  expect_error("", "empty scenario file");
}

static void test_value_errors(void **state) {
  (void)state;
  /* the study's pedestrian lines are the deck's centre and at most 7 sidewalks: an 8th refused, not dropped */
  expect_error("bridge:\n  model: queensferry-like\n  deck:\n    sidewalk_eccentricities_m: [1, 2, 3, 4, 5, 6, 7, 8]\n",
               "bridge.deck.sidewalk_eccentricities_m: expected a list of 0 to 7 entries, found 8");
  expect_error("bridge:\n  model: queensferry-like\n  damping_ratio: 1.5\n",
               "@:3:18: bridge.damping_ratio: expected a damping ratio in [0, 1), found 1.5");
  expect_error("bridge:\n  model: queensferry-like\nanalysis:\n  dt_s: 0\n",
               "@:4:9: analysis.dt_s: expected a value in [0.0001, 0.1] s (a physical range), found 0");
  expect_error("bridge:\n  model: fe\n  fe:\n    length_m: 100\n    mass_kg_m: -5\n    mass_moment_kgm2_m: 1\n"
               "    ei_vertical_nm2: 1\n    ei_lateral_nm2: 1\n    gj_nm2: 1\n    supports: []\n",
               "bridge.fe.supports: expected a list of at least 1 entries, found 0");
  expect_error("bridge:\n  model: fe\n  fe:\n    length_m: 100\n    mass_kg_m: -5\n    mass_moment_kgm2_m: 1\n"
               "    ei_vertical_nm2: 1\n    ei_lateral_nm2: 1\n    gj_nm2: 1\n    supports:\n      - {name: A1, x_m: "
               "0, vertical: fixed}\n"
               "      - {name: A2, x_m: 120, vertical: stiff}\n",
               "@:5:16: bridge.fe.mass_kg_m: expected a value in [1, 1e+06] kg/m (a physical range), found -5");
  expect_error("bridge:\n  model: fe\n  fe:\n    length_m: 100\n    mass_kg_m: 5\n    mass_moment_kgm2_m: 1\n"
               "    ei_vertical_nm2: 1\n    ei_lateral_nm2: 1\n    gj_nm2: 1\n    supports:\n      - {name: A1, x_m: "
               "0, vertical: fixed}\n"
               "      - {name: A2, x_m: 120, vertical: stiff}\n",
               "@:12:25: bridge.fe.supports[1].x_m: expected a position on the deck [0, 100] m, found 120");
  expect_error(
      "bridge:\n  model: fe\n  fe:\n    length_m: 100\n    mass_kg_m: 5\n    mass_moment_kgm2_m: 1\n"
      "    ei_vertical_nm2: 1\n    ei_lateral_nm2: 1\n    gj_nm2: 1\n    supports:\n      - {name: A1, x_m: 0, "
      "vertical: stiff}\n",
      "@:11:38: bridge.fe.supports[0].vertical: expected fixed, free or a spring stiffness > 0, found 'stiff'");
  expect_error("bridge:\n  model: queensferry-like\npavement:\n  dr_m: 0.05\n",
               "@:4:9: pavement.dr_m: expected a spacing <= 1/(2 nN) = 0.0166667 m");
  expect_error("bridge:\n  model: queensferry-like\npavement:\n  n1_cycles_m: 40\n",
               "pavement.n1_cycles_m: expected 0 < n1 < nN (30), found 40");
  expect_error("bridge:\n  model: queensferry-like\npavement:\n  road: custom\n  gd0_m3: -1e-6\n",
               "@:5:11: pavement.gd0_m3: expected a value in (0, 1] m^3 (a physical range), found");
  expect_error("bridge:\n  model: queensferry-like\ntraffic:\n  kind: convoy\n  convoy:\n    lane: 3\n",
               "@:6:11: traffic.convoy.lane: expected a lane index 0..2 (the deck has 3 lanes per direction), found 3");
  expect_error("bridge:\n  model: queensferry-like\nwind:\n  mean_speed_ms: -3\n",
               "wind.mean_speed_ms: expected a value in [0, 100] m/s (a physical range), found -3");
  expect_error("bridge:\n  model: queensferry-like\nanalysis:\n  records: many\n",
               "@:4:12: analysis.records: expected a number of records in [1, 100000] or auto, found 'many'");
  expect_error("bridge:\n  model: import\n  import:\n    frequencies: nothere.csv\n    shapes: s.csv\n",
               "@:4:18: bridge.import.frequencies: expected a readable file, found none at");
  expect_error("bridge:\n  model: fe\n", "@:2:10: bridge.model: model: fe needs a bridge.fe section");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_default_scenario),      cmocka_unit_test(test_defaults),
      cmocka_unit_test(test_import_relative_paths), cmocka_unit_test(test_syntax_and_schema_errors),
      cmocka_unit_test(test_value_errors),
  };
  return cmocka_run_group_tests(tests, tmpdir_setup, tmpdir_teardown);
}
