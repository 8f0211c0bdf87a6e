/* sweep: the request parser that the wvbi command and the Python layer share
 * (every value checked as it is set: lists A:B:STEP or x1,x2,..., ranges,
 * each value once, records N or auto, the output folder never the root nor a
 * file, unknown keys named), and the plan it makes: a sweep set up only
 * (--setup-only) makes one folder per case, U x road x V, each under its own
 * content key, the same keys for the same inputs and another for another
 * seed. */
#include <dirent.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "test_util.h"
#include "wvbi/sweep.h"

static int set(wvbi_sweep_request *q, const char *key, const char *value, wvbi_error *err) {
  memset(err, 0, sizeof *err);
  return wvbi_sweep_request_set(q, key, value, err);
}

static void test_lists_and_ranges(void **state) {
  (void)state;
  wvbi_sweep_request *q = wvbi_sweep_request_create();
  assert_non_null(q);
  const wvbi_sweep_options *o = wvbi_sweep_request_options(q);
  wvbi_error err;
  assert_int_equal(set(q, "--wind-speeds", "0:25:5", &err), WVBI_OK);
  assert_int_equal(o->n_u, 6);
  for (size_t i = 0; i < 6; i++) assert_near(o->u[i], 5.0 * (double)i, 1e-12);
  assert_int_equal(set(q, "speeds_kmh", "60,80,100", &err), WVBI_OK);
  assert_int_equal(o->n_v, 3);
  assert_true(o->v[0] == 60 && o->v[2] == 100);
  assert_int_equal(set(q, "roads", "perfect,A,B", &err), WVBI_OK);
  assert_int_equal(o->n_roads, 3);
  assert_string_equal(o->roads[0], "perfect");
  assert_int_equal(set(q, "correlations", "full,none", &err), WVBI_OK);
  assert_true(o->n_corr == 2 && o->corr[0] == WVBI_CORR_FULL && o->corr[1] == WVBI_CORR_NONE);
  assert_int_equal(set(q, "records", "auto", &err), WVBI_OK);
  assert_true(o->records_auto);
  assert_int_equal(set(q, "records", "12", &err), WVBI_OK);
  assert_true(!o->records_auto && o->records == 12);
  assert_int_equal(set(q, "setup_only", "true", &err), WVBI_OK);
  assert_true(o->setup_only);
  /* refused, naming the key and the value */
  static const char *const bad[][3] = {
      {"wind_speeds", "101", "wind_speeds"},
      {"wind_speeds", "10,10", "wind_speeds"},
      {"speeds_kmh", "0", "speeds_kmh"},
      {"records", "0", "records"},
      {"threads", "0", "threads"},
      {"roads", "A,Z", "roads"},
      {"correlations", "full,full", "full"},
      {"resume", "maybe", "maybe"},
      {"out", "/", "root"},
      {"no_such_key", "1", "unknown option 'no_such_key'"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    if (set(q, bad[i][0], bad[i][1], &err) != WVBI_EINPUT) fail_msg("%s = %s accepted", bad[i][0], bad[i][1]);
    if (!strstr(err.msg, bad[i][2]))
      fail_msg("%s = %s: '%s' does not name %s", bad[i][0], bad[i][1], err.msg, bad[i][2]);
  }
  char file[128];
  snprintf(file, sizeof file, "%s/a-file", test_tmpdir);
  FILE *f = fopen(file, "w");
  assert_non_null(f);
  fclose(f);
  assert_int_equal(set(q, "out", file, &err), WVBI_EINPUT);
  assert_non_null(strstr(err.msg, "an existing file"));
  wvbi_sweep_request_free(q);
}

/* The case folders of a sweep set up into out. */
static size_t case_folders(const char *out, char names[][256], size_t cap) {
  char dir[256];
  snprintf(dir, sizeof dir, "%s/cases", out);
  DIR *d = opendir(dir);
  assert_non_null(d);
  size_t n = 0;
  for (struct dirent *e; (e = readdir(d));)
    if (e->d_name[0] != '.' && n < cap) snprintf(names[n++], 256, "%s", e->d_name);
  closedir(d);
  qsort(names, n, 256, (int (*)(const void *, const void *))strcmp);
  return n;
}

static void setup_sweep(const char *out, const char *seed) {
  wvbi_sweep_request *q = wvbi_sweep_request_create();
  wvbi_error err = {0};
  const char *kv[][2] = {{"scenario", WVBI_SOURCE_DIR "/tests/data/short-deck.yaml"},
                         {"wind_speeds", "10,20"},
                         {"speeds_kmh", "60,80"},
                         {"roads", "A,B"},
                         {"records", "1"},
                         {"out", out},
                         {"seed", seed},
                         {"setup_only", "true"},
                         {"quiet", "true"}};
  for (size_t i = 0; i < sizeof kv / sizeof kv[0]; i++)
    if (wvbi_sweep_request_set(q, kv[i][0], kv[i][1], &err)) fail_msg("%s: %s", kv[i][0], err.msg);
  if (wvbi_sweep_request_run(q, &err)) fail_msg("%s", err.msg);
  const wvbi_sweep_report *rep = wvbi_sweep_request_report(q);
  assert_non_null(strstr(rep->stopped, "set up only"));
  wvbi_sweep_request_free(q);
}

static void test_plan_of_cases(void **state) {
  (void)state;
  static char a[16][256], b[16][256], c[16][256];
  char out[3][160];
  for (int k = 0; k < 3; k++) snprintf(out[k], sizeof out[k], "%s/sweep%d", test_tmpdir, k);
  setup_sweep(out[0], "1");
  setup_sweep(out[1], "1");
  setup_sweep(out[2], "2");
  const size_t n = case_folders(out[0], a, 16);
  /* 2 U x 2 roads x 2 V, each a folder <label>_<32 hex digits> */
  assert_int_equal(n, 8);
  for (size_t i = 0; i < n; i++) {
    const char *key = strrchr(a[i], '_');
    assert_true(key && strlen(key + 1) == 32 && strspn(key + 1, "0123456789abcdef") == 32);
    assert_true(strncmp(a[i], "short-deck_U", 12) == 0);
  }
  assert_non_null(strstr(a[0], "_U10_roadA_isotropic_rw0_V60_"));
  /* the same inputs, the same keys; another seed, other keys for every case */
  assert_int_equal(case_folders(out[1], b, 16), 8);
  for (size_t i = 0; i < n; i++) assert_string_equal(a[i], b[i]);
  assert_int_equal(case_folders(out[2], c, 16), 8);
  for (size_t i = 0; i < n; i++) {
    assert_true(strcmp(a[i], c[i]) != 0);
    assert_int_equal(strrchr(a[i], '_') - a[i], strrchr(c[i], '_') - c[i]); /* the same label */
    assert_memory_equal(a[i], c[i], (size_t)(strrchr(a[i], '_') - a[i]));
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_lists_and_ranges),
      cmocka_unit_test(test_plan_of_cases),
  };
  return cmocka_run_group_tests(tests, tmpdir_setup, tmpdir_teardown);
}
