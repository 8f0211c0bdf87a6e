/* adapt: the scenario made into the physics modules' specs. ISO 8608's class
 * G_d(n0) (geometric means, 16e-6 m^3 for class A, x4 a class); a scenario's
 * wind spec (its points every element along the deck and the platforms, the
 * scenario's spectra); the wheel lines of lanes and tracks (e -+ b, a shared
 * line once) and the deck's edge refused; the FE deck of the scenario's
 * beam. */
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

static wvbi_scenario *load(const char *text) {
  char path[128];
  snprintf(path, sizeof path, "%s/s.yaml", test_tmpdir);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
  wvbi_scenario *s = NULL;
  wvbi_error err = {0};
  if (wvbi_scenario_load(path, &s, &err)) fail_msg("%s", err.msg);
  return s;
}

static const char *short_deck =
    "bridge:\n  model: fe\n  max_frequency_hz: 3.0\n  fe:\n    length_m: 300\n    element_length_m: 10\n"
    "    mass_kg_m: 18000\n    mass_moment_kgm2_m: 1.5e6\n    ei_vertical_nm2: 4.0e11\n    ei_lateral_nm2: 8.0e12\n"
    "    gj_nm2: 3.0e11\n    supports:\n      - {name: A1, x_m: 0, lateral: fixed, vertical: fixed, torsion: fixed}\n"
    "      - {name: A2, x_m: 300, lateral: fixed, vertical: fixed, torsion: fixed}\n"
    "  deck:\n    width_m: 30\n    platform_upstream_m: 50\n    platform_downstream_m: 50\n    lanes_per_direction: 2\n"
    "    sidewalk_eccentricities_m: [13.5, -13.5]\n"
    "wind:\n  mean_speed_ms: 15\n  duration_s: 150\n  intensity_u: 0.12\n  intensity_v: 0.09\n  intensity_w: 0.07\n"
    "traffic:\n  kind: convoy\n  convoy: {count: 2, spacing_m: 40, speed_kmh: 80, lane: 0, direction: backward}\n";

static void test_road_classes(void **state) {
  (void)state;
  /* ISO 8608: G_d(n0 = 0.1 cycles/m) of class A 16e-6 m^3, each class 4 times the one before */
  double want = 16e-6;
  for (char c = 'A'; c <= 'H'; c++, want *= 4) {
    const char road[2] = {c, '\0'};
    assert_rel(wvbi_adapt_road_gd0(road, 0.0), want, 1e-12);
  }
  assert_true(wvbi_adapt_road_gd0("perfect", 0.0) == 0.0);
  assert_true(wvbi_adapt_road_gd0("custom", 2.385e-5) == 2.385e-5);
  assert_true(wvbi_adapt_road_gd0("I", 0.0) == 0.0); /* no class I */
}

static void test_wind_spec(void **state) {
  (void)state;
  wvbi_scenario *s = load(short_deck);
  wvbi_modes *m = NULL;
  wvbi_error err = {0};
  if (wvbi_adapt_modes(s, &m, &err)) fail_msg("%s", err.msg);
  wvbi_wind_spec w;
  if (wvbi_adapt_wind_spec(s, m, 17.5, &w, &err)) fail_msg("%s", err.msg);
  assert_true(w.U == 17.5); /* the U asked for, not the scenario's 15 */
  assert_true(w.intensity[0] == 0.12 && w.intensity[1] == 0.09 && w.intensity[2] == 0.07);
  assert_true(w.duration == 150.0);
  /* the deck's 31 nodes and the platforms at the element length (10 m): -50 .. 350 m */
  assert_near(w.x[0], -50.0, 1e-9);
  assert_near(w.x[w.n_points - 1], 350.0, 1e-9);
  assert_int_equal(w.n_points, 41);
  for (size_t i = 1; i < w.n_points; i++) assert_near(w.x[i] - w.x[i - 1], 10.0, 1e-9);
  wvbi_wind_spec_free(&w);
  wvbi_bridge_modes_free(m);
  wvbi_scenario_free(s);
}

static void test_wheel_lines(void **state) {
  (void)state;
  wvbi_scenario *s = load(short_deck);
  s->deck.length = 300;
  wvbi_surface_spec sp;
  wvbi_error err = {0};
  /* two lanes 3.65 m apart and the truck's and the car's half tracks: e -+ b, each line once */
  const double e[2] = {4.825, 8.475}, b[2] = {1.0, 0.8};
  if (wvbi_adapt_surface_spec_lanes(s, "A", WVBI_CORR_ISOTROPIC, 0.0, e, 2, b, 2, &sp, &err)) fail_msg("%s", err.msg);
  const double want[8] = {3.825, 5.825, 4.025, 5.625, 7.475, 9.475, 7.675, 9.275};
  assert_int_equal(sp.n_lines, 8);
  for (size_t k = 0; k < 8; k++) {
    int found = 0;
    for (size_t i = 0; i < sp.n_lines; i++) found |= fabs(sp.lines[i].y - want[k]) < 1e-12;
    assert_true(found);
  }
  for (size_t i = 0; i < sp.n_lines; i++) {
    const wvbi_surface_line *l = &sp.lines[i], *p = &sp.lines[l->partner];
    assert_true(l->partner >= 0 && p->partner == (int)i && l->windward != p->windward);
    assert_near(fabs(l->y - p->y), 2.0 * (fabs(l->y - p->y) > 1.9 ? 1.0 : 0.8), 1e-12);
  }
  assert_rel(sp.gd0, 16e-6, 1e-12);
  wvbi_pavement_spec_free(&sp);
  /* a lane whose wheels leave the 30 m deck */
  const double off[1] = {14.5};
  assert_int_equal(wvbi_adapt_surface_spec_lanes(s, "A", WVBI_CORR_ISOTROPIC, 0.0, off, 1, b, 1, &sp, &err),
                   WVBI_EINPUT);
  assert_non_null(strstr(err.msg, "fall off the deck"));
  wvbi_scenario_free(s);
}

static void test_fe_deck(void **state) {
  (void)state;
  wvbi_scenario *s = load(short_deck);
  wvbi_fe_deck d;
  wvbi_error err = {0};
  if (wvbi_adapt_fe_deck(s, &d, &err)) fail_msg("%s", err.msg);
  assert_true(d.length == 300.0 && d.element_length == 10.0);
  assert_true(d.mass == 18000.0 && d.ei_vertical == 4.0e11 && d.gj == 3.0e11);
  assert_int_equal(d.n_supports, 2);
  assert_true(d.supports[0].x == 0.0 && d.supports[1].x == 300.0);
  wvbi_adapt_fe_deck_free(&d);
  wvbi_scenario_free(s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_road_classes),
      cmocka_unit_test(test_wind_spec),
      cmocka_unit_test(test_wheel_lines),
      cmocka_unit_test(test_fe_deck),
  };
  return cmocka_run_group_tests(tests, tmpdir_setup, tmpdir_teardown);
}
