/* Vehicle variants (payload and body, docs/vehicles.md "Variants"): the drawn
 * masses of 2000 vehicles against the distribution (mean and standard
 * deviation within 3 %), the draw a function of (seed, id) only, the payload
 * model (mass, static loads, centroid, inertias by the parallel axes, the
 * wind's roll moment about the raised centroid), and every error path. */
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

#include "wvbi/vehicle.h"

static void test_distribution(void **state) {
  (void)state;
  wvbi_vehicle_model base, v[WVBI_VEHICLE_MAX_VARIANTS];
  wvbi_error err = {0};
  if (wvbi_vehicle_model_load("truck12-payload", &base, &err)) fail_msg("%s", err.msg);
  assert_int_equal(base.n_variants, 4);
  assert_int_equal(base.variant, -1);
  double mean = 0, m2 = 0;
  for (size_t k = 0; k < base.n_variants; k++) {
    char name[64];
    snprintf(name, sizeof name, "truck12-payload@%s", base.variants[k].name);
    if (wvbi_vehicle_model_load(name, &v[k], &err)) fail_msg("%s", err.msg);
    assert_string_equal(v[k].name, name);
    mean += base.variants[k].probability * v[k].mass;
    m2 += base.variants[k].probability * v[k].mass * v[k].mass;
  }
  const double sd = sqrt(m2 - mean * mean);
  const size_t n = 2000;
  double s = 0, s2 = 0;
  size_t count[WVBI_VEHICLE_MAX_VARIANTS] = {0};
  for (size_t i = 0; i < n; i++) {
    char id[32];
    snprintf(id, sizeof id, "truck.%zu", i);
    const double u = wvbi_vehicle_variant_uniform(1, id);
    assert_true(u >= 0 && u < 1);
    assert_true(u == wvbi_vehicle_variant_uniform(1, id)); /* (seed, id) only */
    const int k = wvbi_vehicle_variant_pick(&base, u);
    count[k]++;
    s += v[k].mass;
    s2 += v[k].mass * v[k].mass;
  }
  const double sm = s / (double)n, ssd = sqrt((s2 - s * s / (double)n) / (double)(n - 1));
  print_message("drawn masses of %zu trucks: mean %.0f kg (distribution %.0f), sd %.0f kg (%.0f)\n", n, sm, mean, ssd,
                sd);
  assert_rel(sm, mean, 0.03);
  assert_rel(ssd, sd, 0.03);
  for (size_t k = 0; k < base.n_variants; k++)
    assert_near((double)count[k] / (double)n, base.variants[k].probability, 0.03);
  /* another seed, other draws */
  size_t same = 0;
  for (size_t i = 0; i < 200; i++) {
    char id[32];
    snprintf(id, sizeof id, "truck.%zu", i);
    same += wvbi_vehicle_variant_uniform(1, id) == wvbi_vehicle_variant_uniform(2, id);
  }
  assert_int_equal(same, 0);
  /* a model without variants: none drawn */
  wvbi_vehicle_model plain;
  if (wvbi_vehicle_model_load("truck12", &plain, &err)) fail_msg("%s", err.msg);
  assert_int_equal(wvbi_vehicle_variant_pick(&plain, 0.5), -1);
}

/* The full truck against the unladen one: mass, loads, centroid, inertias, wind. */
static void test_payload_model(void **state) {
  (void)state;
  wvbi_vehicle_model e, f;
  wvbi_error err = {0};
  if (wvbi_vehicle_model_load("truck12-payload@empty", &e, &err) ||
      wvbi_vehicle_model_load("truck12-payload@full", &f, &err))
    fail_msg("%s", err.msg);
  const double mb = 4480, mp = 10500, hp = 1.0, D = mp * hp / (mb + mp);
  assert_near(f.mass - e.mass, mp, 1e-9);
  assert_near(f.cg_shift, D, 1e-12);
  assert_near(e.cg_shift, 0.0, 0);
  double loads = 0;
  for (size_t c = 0; c < f.n_contacts; c++) loads += f.contact[c].static_load;
  assert_rel(loads, f.mass * WVBI_G, 1e-12);
  const size_t n = f.n_dof;
  assert_near(f.M[1 + n], mb + mp, 1e-9);
  const double ir = 337.25 + mb * D * D + mp * ((2.4 * 2.4 + 2.2 * 2.2) / 12 + (hp - D) * (hp - D));
  const double ip = 5516 + mb * D * D + mp * ((6.5 * 6.5 + 2.2 * 2.2) / 12 + (hp - D) * (hp - D));
  assert_rel(f.M[2 + 2 * n], ir, 1e-12);
  assert_rel(f.M[3 + 3 * n], ip, 1e-12);
  /* the lateral suspension D further below the centroid: K(y, roll) = sum k_uy h1 */
  assert_rel(f.K[0 + 2 * n], 4 * 299.0e3 * (0.75 + D), 1e-12);
  assert_rel(e.K[0 + 2 * n], 4 * 299.0e3 * 0.75, 1e-12);
  double fe[12], ff[12];
  assert_int_equal(wvbi_vehicle_frequencies(&f, ff, &err), 0);
  assert_int_equal(wvbi_vehicle_frequencies(&e, fe, &err), 0);
  assert_true(ff[0] > 0 && ff[0] < fe[0]); /* a heavier body, lower first mode */
  /* the wind's roll moment about the raised centroid: D x the side force more; its
   * moment about the lateral springs' level, where the body meets the axles, the same */
  double we[12] = {0}, wf[12] = {0};
  const double se = wvbi_vehicle_wind_load(&e, 1.25, 20.0, 0.0, 25.0, 1, we);
  const double sf = wvbi_vehicle_wind_load(&f, 1.25, 20.0, 0.0, 25.0, 1, wf);
  assert_near(sf, se, 0);
  assert_near(wf[2] - we[2], D * sf, 1e-9 * fabs(sf));
  assert_near(wf[2] - (0.75 + D) * wf[0], we[2] - 0.75 * we[0], 1e-9 * fabs(sf));
  /* another body: the flatbed's side area */
  wvbi_vehicle_model b;
  if (wvbi_vehicle_model_load("truck12-payload@flatbed", &b, &err)) fail_msg("%s", err.msg);
  assert_near(b.area, 4.5, 0);
  assert_near(b.mass, e.mass, 0);
}

static const char *write_file(const char *name, const char *text) {
  static char path[256];
  snprintf(path, sizeof path, "%s/%s", test_tmpdir, name);
  FILE *fp = fopen(path, "w");
  assert_non_null(fp);
  fputs(text, fp);
  fclose(fp);
  return path;
}

static void expect_error(const char *variants, const char *topology, const char *suffix, const char *needle) {
  char text[4096];
  snprintf(
      text, sizeof text,
      "topology: %s\nbody_mass_kg: 4480\npitch_inertia_kgm2: 5516\nroll_inertia_kgm2: 337.25\nfront_wheel_mass_kg: "
      "800\n"
      "rear_wheel_mass_kg: 710\nfront_axle_m: 3.0\nrear_axle_m: 5.0\nhalf_track_m: 1.1\nsuspension_height_m: 0.75\n"
      "upper_vertical_stiffness_n_m: 399.0e3\nupper_lateral_stiffness_n_m: 299.0e3\nfront_upper_damping_ns_m: 23.21e3\n"
      "rear_upper_damping_ns_m: 5.18e3\ntyre_vertical_stiffness_n_m: 351.0e3\ntyre_lateral_stiffness_n_m: 121.0e3\n"
      "tyre_damping_ns_m: 0.8e3\nmass_kg: 500\nstiffness_n_m: 2e5\ndamping_ns_m: 1e3\nvariants:\n%s",
      topology, variants);
  char name[320];
  snprintf(name, sizeof name, "%s%s", write_file("v.yaml", text), suffix);
  wvbi_vehicle_model m;
  wvbi_error err = {0};
  assert_int_equal(wvbi_vehicle_model_load(name, &m, &err), WVBI_EINPUT);
  if (!strstr(err.msg, needle)) fail_msg("message:\n%s\nlacks: %s", err.msg, needle);
}

static void test_variant_errors(void **state) {
  (void)state;
  const char *two = "  - {name: a, probability: 0.5}\n  - {name: b, probability: 0.5, payload_kg: 100}\n";
  expect_error("  - {name: a, probability: 0.5}\n  - {name: b, probability: 0.4}\n", "twelve-dof", "",
               "variants: expected probabilities summing to 1, found 0.9");
  expect_error("  - {name: a, probability: 0.5}\n  - {name: a, probability: 0.5}\n", "twelve-dof", "",
               "variants[1]: the name a is taken by variants[0]");
  expect_error("  - {name: a, probability: 0}\n  - {name: b, probability: 1}\n", "twelve-dof", "",
               "variants[0] (a): probability: expected a value in (0, 1]");
  expect_error("  - {name: a, probability: 1, payload_kg: -5}\n", "twelve-dof", "",
               "variants[0] (a): payload_kg: expected");
  expect_error("  - {name: a, probability: 1, payload_depth_m: 9}\n", "twelve-dof", "",
               "payload_depth_m: expected values");
  expect_error("  - {name: a, probability: 1, reference_area_m2: 0}\n", "twelve-dof", "",
               "reference_area_m2: expected a value in (0, 200]");
  expect_error(two, "twelve-dof", "@heavy", "no variant 'heavy'");
  expect_error(two, "quarter-car", "", "variants: only twelve-dof vehicles carry a payload");
}

/* The half tracks the road surface is laid for, one selection for the study
 * and traffic inspect: each model's once, in load order (truck12 and its
 * payload variant share 1.1 m), 0 for a single-track model, 1.1 m without
 * models. */
static void test_half_tracks(void **state) {
  (void)state;
  wvbi_vehicle_registry *reg = calloc(1, sizeof *reg);
  assert_non_null(reg);
  double b[WVBI_VEHICLE_MAX_MODELS];
  assert_int_equal(wvbi_vehicle_registry_half_tracks(reg, b), 1);
  assert_true(b[0] == 1.1);
  const char *names[] = {"car", "truck12", "truck12-payload", "moving_force", "bus", "car"};
  wvbi_error err = {0};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
    if (!wvbi_vehicle_registry_get(reg, names[i], &err)) fail_msg("%s: %s", names[i], err.msg);
  assert_int_equal(reg->n, 5);
  const size_t n = wvbi_vehicle_registry_half_tracks(reg, b);
  const double want[4] = {0.75, 1.1, 0.0, 1.05};
  assert_int_equal(n, 4);
  for (size_t k = 0; k < n; k++) assert_true(b[k] == want[k]);
  free(reg);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_distribution),
      cmocka_unit_test(test_payload_model),
      cmocka_unit_test(test_variant_errors),
      cmocka_unit_test(test_half_tracks),
  };
  return cmocka_run_group_tests(tests, tmpdir_setup, tmpdir_teardown);
}
