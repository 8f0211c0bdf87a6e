/* Modal container: interpolation, off-deck, selection, cut-off, CSV import
 * and export (round trip exact, every import error path). */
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

#include "wvbi/bridge.h"

static wvbi_modes *two_mode_model(void) {
  wvbi_modes *m = wvbi_bridge_modes_alloc(3, 2);
  const double x[3] = {0.0, 12.5, 31.7};
  for (size_t i = 0; i < 3; i++) {
    m->x[i] = x[i];
    for (size_t j = 0; j < 2; j++)
      for (size_t c = 0; c < 3; c++) m->phi[(j * 3 + i) * 3 + c] = 0.001 * (double)(1 + i + 7 * j) * (c + 1.3);
  }
  m->freq_hz[0] = 0.2385;
  m->freq_hz[1] = 1.7319;
  m->damping[0] = 0.005;
  m->damping[1] = 0.013;
  m->kind[0] = WVBI_MODE_VERTICAL;
  m->kind[1] = WVBI_MODE_TORSIONAL;
  return m;
}

static void test_shape_at(void **state) {
  (void)state;
  wvbi_modes *m = two_mode_model();
  double p[2], h[2], a[2];
  assert_int_equal(wvbi_bridge_modes_shape_at(m, 20.18, p, h, a), 1);
  double t = (20.18 - 12.5) / (31.7 - 12.5);
  for (size_t j = 0; j < 2; j++) {
    double h1 = m->phi[(j * 3 + 1) * 3 + 1], h2 = m->phi[(j * 3 + 2) * 3 + 1];
    assert_near(h[j], h1 + t * (h2 - h1), 1e-15);
  }
  assert_int_equal(wvbi_bridge_modes_shape_at(m, 31.7, p, h, a), 1);
  assert_near(a[1], m->phi[(1 * 3 + 2) * 3 + 2], 1e-15);
  /* Approach platforms: rigid ground. */
  assert_int_equal(wvbi_bridge_modes_shape_at(m, -3.0, p, h, a), 0);
  assert_near(h[0], 0.0, 0);
  assert_int_equal(wvbi_bridge_modes_shape_at(m, 40.0, p, h, a), 0);
  assert_near(p[1], 0.0, 0);
  wvbi_bridge_modes_free(m);
}

static void test_select_and_cutoff(void **state) {
  (void)state;
  wvbi_modes *m = two_mode_model();
  double phi2 = m->phi[(1 * 3 + 1) * 3 + 2];
  size_t sel[1] = {2};
  assert_int_equal(wvbi_bridge_modes_select(m, sel, 1, NULL), 0);
  assert_int_equal(m->n_modes, 1);
  assert_near(m->freq_hz[0], 1.7319, 0);
  assert_near(m->phi[(0 * 3 + 1) * 3 + 2], phi2, 0);
  wvbi_bridge_modes_free(m);
  m = two_mode_model();
  wvbi_error err;
  size_t bad[2] = {1, 1};
  assert_int_equal(wvbi_bridge_modes_select(m, bad, 2, &err), WVBI_EINPUT);
  assert_non_null(strstr(err.msg, "twice"));
  size_t missing[1] = {3};
  assert_int_equal(wvbi_bridge_modes_select(m, missing, 1, &err), WVBI_EINPUT);
  assert_int_equal(m->n_modes, 2); /* unchanged after a failure */
  wvbi_bridge_modes_cutoff(m, 1.0);
  assert_int_equal(m->n_modes, 1);
  assert_near(m->freq_hz[0], 0.2385, 0);
  wvbi_bridge_modes_free(m);
}

static void path_in(char *buf, size_t n, const char *name) { snprintf(buf, n, "%s/%s", test_tmpdir, name); }

static void test_round_trip(void **state) {
  (void)state;
  wvbi_modes *m = two_mode_model();
  char f[128], s[128];
  path_in(f, sizeof f, "f.csv");
  path_in(s, sizeof s, "s.csv");
  assert_int_equal(wvbi_bridge_modes_export(m, f, s, NULL), 0);
  wvbi_modes *r = NULL;
  assert_int_equal(wvbi_bridge_modes_import(f, s, 0.02, &r, NULL), 0);
  assert_int_equal(r->n_nodes, 3);
  assert_int_equal(r->n_modes, 2);
  assert_memory_equal(r->x, m->x, 3 * sizeof(double));
  assert_memory_equal(r->freq_hz, m->freq_hz, 2 * sizeof(double));
  assert_memory_equal(r->damping, m->damping, 2 * sizeof(double));
  assert_memory_equal(r->phi, m->phi, 18 * sizeof(double));
  assert_int_equal(r->kind[1], WVBI_MODE_TORSIONAL);
  wvbi_bridge_modes_free(r);
  wvbi_bridge_modes_free(m);
}

static void write_file(const char *path, const char *text) {
  FILE *fp = fopen(path, "w");
  assert_non_null(fp);
  fputs(text, fp);
  fclose(fp);
}

/* Each bad file gives WVBI_EINPUT with the file, line and what was expected. */
static void expect_import_error(const char *freq, const char *shapes, const char *needle) {
  char f[128], s[128];
  path_in(f, sizeof f, "bf.csv");
  path_in(s, sizeof s, "bs.csv");
  write_file(f, freq);
  write_file(s, shapes);
  wvbi_modes *r = NULL;
  wvbi_error err = {0};
  assert_int_equal(wvbi_bridge_modes_import(f, s, 0.005, &r, &err), WVBI_EINPUT);
  assert_null(r);
  if (!strstr(err.msg, needle)) fail_msg("message '%s' lacks '%s'", err.msg, needle);
}

static void test_import_errors(void **state) {
  (void)state;
  const char *freq1 = "mode,frequency_hz\n1,0.5\n";
  /* Missing damping column: default used. */
  char f[128], s[128];
  path_in(f, sizeof f, "ok_f.csv");
  path_in(s, sizeof s, "ok_s.csv");
  write_file(f, freq1);
  write_file(s, "x_m,p_1,h_1,alpha_1\n0,0,0,0\n10,0.1,0.2,0.3\n");
  wvbi_modes *r = NULL;
  assert_int_equal(wvbi_bridge_modes_import(f, s, 0.0075, &r, NULL), 0);
  assert_near(r->damping[0], 0.0075, 0);
  assert_int_equal(r->kind[0], WVBI_MODE_COUPLED);
  wvbi_bridge_modes_free(r);

  expect_import_error(freq1, "x_m,p_1,h_1,alpha_1\n0,0,0,0\n0,1,1,1\n", "bs.csv:3: x_m must be strictly increasing");
  expect_import_error(freq1, "x_m,p_1,h_1\n0,0,0\n1,1,1\n", "expected 4 columns");
  expect_import_error(freq1, "x_m,p_1,h_1,alpha_1\n0,0,0,0\n1,nan,1,1\n",
                      "bs.csv:3: column 'p_1': expected a decimal number, found 'nan'");
  expect_import_error(freq1, "x_m,p_1,h_1,alpha_1\n0,0,0,0\n1,1,1\n", "bs.csv:3: expected 4 fields");
  expect_import_error("mode,frequency_hz\n1,-0.5\n", "x_m,p_1,h_1,alpha_1\n0,0,0,0\n1,1,1,1\n",
                      "bf.csv:2: frequency_hz must be > 0");
  expect_import_error("mode,frequency_hz,damping_ratio\n1,0.5,1.2\n", "x_m,p_1,h_1,alpha_1\n0,0,0,0\n1,1,1,1\n",
                      "damping_ratio must be in [0, 1)");
  expect_import_error("mode,freq\n1,0.5\n", "x_m,p_1,h_1,alpha_1\n0,0,0,0\n1,1,1,1\n",
                      "bf.csv:1: expected columns mode,frequency_hz");
  expect_import_error(freq1, "x_m,h_1,p_1,alpha_1\n0,0,0,0\n1,1,1,1\n", "column 2 must be p_1");
  expect_import_error(freq1, "x_m,p_1,h_1,alpha_1\n0,0,0,0\n", "at least 2 deck nodes");
  wvbi_error err;
  assert_int_equal(wvbi_bridge_modes_import("/nonexistent/f.csv", s, 0.0, &r, &err), WVBI_EINPUT);
  assert_non_null(strstr(err.msg, "/nonexistent/f.csv: cannot open"));
}

static void test_classify(void **state) {
  (void)state;
  assert_int_equal(wvbi_bridge_modes_classify(0.05, 0.9, 0.05), WVBI_MODE_VERTICAL);
  assert_int_equal(wvbi_bridge_modes_classify(0.85, 0.1, 0.05), WVBI_MODE_LATERAL);
  assert_int_equal(wvbi_bridge_modes_classify(0.1, 0.0, 0.9), WVBI_MODE_TORSIONAL);
  assert_int_equal(wvbi_bridge_modes_classify(0.5, 0.0, 0.5), WVBI_MODE_COUPLED);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_shape_at),      cmocka_unit_test(test_select_and_cutoff), cmocka_unit_test(test_round_trip),
      cmocka_unit_test(test_import_errors), cmocka_unit_test(test_classify),
  };
  return cmocka_run_group_tests(tests, tmpdir_setup, tmpdir_teardown);
}
