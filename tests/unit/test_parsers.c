/* The parsers on hostile input (issue 13, found by tests/fuzz): limits of the
 * YAML files, integers out of range, vehicle files, the CSV reader and the
 * modal import. Each error must be an input error that names the file, and
 * where there is one the line, column and key. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
/* cmocka needs the headers above */
#include <cmocka.h>

#include "test_util.h"

#include "wvbi/adapt.h"
#include "wvbi/assess.h"
#include "wvbi/bridge.h"
#include "wvbi/io.h"
#include "wvbi/scenario.h"
#include "wvbi/traffic.h"
#include "wvbi/vehicle.h"

static const char *tmp_path(const char *name) {
  static char path[4][256];
  static int k;
  k = (k + 1) % 4;
  snprintf(path[k], sizeof path[k], "%s/%s", test_tmpdir, name);
  return path[k];
}

static const char *write_bytes(const char *name, const char *data, size_t n) {
  const char *path = tmp_path(name);
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(data, 1, n, f), n);
  fclose(f);
  return path;
}

static const char *write_text(const char *name, const char *text) { return write_bytes(name, text, strlen(text)); }

/* "@" in a needle stands for path. */
static void expect_msg(const wvbi_error *err, const char *path, const char *needle) {
  char want[1024];
  const char *at = strchr(needle, '@');
  if (at)
    snprintf(want, sizeof want, "%.*s%s%s", (int)(at - needle), needle, path, at + 1);
  else
    snprintf(want, sizeof want, "%s", needle);
  if (!strstr(err->msg, want)) fail_msg("message:\n%s\nlacks: %s", err->msg, want);
}

static void expect_scenario_error(const char *text, size_t n, const char *needle) {
  const char *path = write_bytes("bad.yaml", text, n);
  wvbi_scenario *s = (wvbi_scenario *)0x1;
  wvbi_error err = {0};
  assert_int_equal(wvbi_scenario_load(path, &s, &err), WVBI_EINPUT);
  assert_null(s);
  expect_msg(&err, path, needle);
}

static void expect_vehicle_error(const char *text, size_t n, const char *needle) {
  const char *path = write_bytes("v.yaml", text, n);
  wvbi_vehicle_model m;
  wvbi_error err = {0};
  assert_int_equal(wvbi_vehicle_model_load(path, &m, &err), WVBI_EINPUT);
  expect_msg(&err, path, needle);
}

/* An empty vehicle file (or one of comments only) is an error, not a NULL
 * dereference (it crashed `wvbi run` with SIGSEGV). */
static void test_vehicle_empty_file(void **state) {
  (void)state;
  expect_vehicle_error("", 0, "@: empty vehicle file");
  expect_vehicle_error("# only a comment\n", 17, "@: empty vehicle file");
}

static const char head[] = "bridge:\n  model: queensferry-like\nwind:\n  mean_speed_ms: ";

/* head, then open nested d times (open has n_open bytes), "1", then close. */
static char *nested(const char *open, const char *close, size_t d, size_t *n) {
  const size_t no = strlen(open), nc = strlen(close), nh = strlen(head);
  char *t = malloc(nh + d * (no + nc) + 3);
  assert_non_null(t);
  memcpy(t, head, nh);
  size_t k = nh;
  for (size_t i = 0; i < d; i++, k += no) memcpy(t + k, open, no);
  t[k++] = '1';
  for (size_t i = 0; i < d; i++, k += nc) memcpy(t + k, close, nc);
  t[k++] = '\n';
  t[k] = '\0';
  *n = k;
  return t;
}

/* 100 000 nested flow sequences (200 kB) took 52 s in `wvbi check`,
 * quadratic in the depth (libyaml's simple keys): now an error at the first
 * level past 64, at once. The top mapping and wind are levels 1 and 2, so
 * level 65 is the 63rd '[' (column 18 + 62). */
static void test_yaml_nesting_limit(void **state) {
  (void)state;
  size_t n;
  char *t = nested("[", "]", 100000, &n);
  const double t0 = wvbi_core_now();
  expect_scenario_error(t, n, "@:4:80: nested deeper than 64 levels, the limit of a scenario file");
  const double seconds = wvbi_core_now() - t0;
  if (seconds > 2.0) fail_msg("100000 nested lists took %.1f s", seconds);
  free(t);
  t = nested("{a: ", "}", 100000, &n);
  expect_scenario_error(t, n, "@:4:266: nested deeper than 64 levels");
  free(t);
  /* 64 levels are read (and the value is then the wrong type) */
  t = nested("[", "]", 62, &n);
  expect_scenario_error(t, n, "@:4:18: wind.mean_speed_ms: expected a single value, found a list");
  free(t);
  /* block nesting in a vehicle file: line 66 opens the 65th mapping */
  char *v = malloc(70 * 160);
  size_t k = 0;
  for (int i = 0; i < 70; i++) k += (size_t)sprintf(v + k, "%*sk%d:\n", 2 * i, "", i);
  k += (size_t)sprintf(v + k, "%*s1\n", 140, "");
  expect_vehicle_error(v, k, "@:65:129: nested deeper than 64 levels, the limit of a vehicle file");
  free(v);
}

/* A scenario of 1 MiB is read, one byte more is refused (before it is parsed). */
static void test_yaml_size_limit(void **state) {
  (void)state;
  const size_t limit = 1048576; /* docs/scenario.md, "Limits" */
  char *t = malloc(limit + 2);
  assert_non_null(t);
  static const char body[] = "bridge:\n  model: queensferry-like\n#";
  memcpy(t, body, sizeof body - 1);
  memset(t + sizeof body - 1, 'x', limit - sizeof body);
  t[limit - 1] = '\n';
  const char *path = write_bytes("big.yaml", t, limit);
  wvbi_scenario *s = NULL;
  wvbi_error err = {0};
  if (wvbi_scenario_load(path, &s, &err)) fail_msg("%s", err.msg);
  wvbi_scenario_free(s);
  t[limit] = '\n';
  expect_scenario_error(t, limit + 1, "@: larger than 1048576 bytes, the limit of a scenario file");
  expect_vehicle_error(t, limit + 1, "@: larger than 1048576 bytes, the limit of a vehicle file");
  free(t);
}

static void expect_text_error(const char *text, const char *needle) {
  expect_scenario_error(text, strlen(text), needle);
}

static void expect_loads(const char *text) {
  const char *path = write_bytes("ok.yaml", text, strlen(text));
  wvbi_scenario *s = NULL;
  wvbi_error err = {0};
  if (wvbi_scenario_load(path, &s, &err)) fail_msg("%s", err.msg);
  wvbi_scenario_free(s);
}

/* Integers beyond the range of their field were refused by libcyaml as
 * "Invalid value" with no line, column or key; 010 was read as octal 8. */
static void test_integer_range(void **state) {
  (void)state;
  expect_text_error("bridge:\n  model: queensferry-like\nanalysis:\n  seed: 18446744073709551616\n",
                    "@:4:9: analysis.seed: expected a non-negative integer up to 18446744073709551615, found "
                    "'18446744073709551616'");
  expect_text_error(
      "bridge:\n  model: queensferry-like\nanalysis:\n  max_records: 4294967296\n",
      "@:4:16: analysis.max_records: expected a non-negative integer up to 4294967295, found '4294967296'");
  expect_text_error("bridge:\n  model: queensferry-like\noutput:\n  vehicle_history: [3, 9223372036854775808]\n",
                    "@:4:24: output.vehicle_history[1]: expected an integer from -9223372036854775808 to "
                    "9223372036854775807, found '9223372036854775808'");
  expect_text_error("bridge:\n  model: queensferry-like\nanalysis:\n  seed: 010\n",
                    "@:4:9: analysis.seed: expected a decimal integer, found '010' (with a leading zero YAML "
                    "reads it as octal)");
  expect_loads("bridge:\n  model: queensferry-like\nanalysis:\n  seed: 18446744073709551615\n"
               "output:\n  vehicle_history: [-9223372036854775808, 9223372036854775807, 0, +7]\n");
}

/* A NUL in a quoted value cut it short silently ("f.csv\0x" named f.csv). */
static void test_nul_in_text(void **state) {
  (void)state;
  expect_text_error("name: \"a\\0b\"\nbridge:\n  model: queensferry-like\n",
                    "@:1:7: name: expected a text without NUL characters, found 'a'");
}

/* "expected a readable file ... (Success)": strerror was evaluated before
 * access(); and a folder passed access(R_OK) to fail later as "cannot read". */
static void test_named_files(void **state) {
  (void)state;
  char dir[300];
  snprintf(dir, sizeof dir, "%s", tmp_path("shapes-folder"));
  assert_int_equal(mkdir(dir, 0777), 0);
  write_bytes("f1.csv", "mode,frequency_hz\n1,0.5\n", 24);
  char want[700];
  snprintf(want, sizeof want, "found none at %s (No such file or directory)", tmp_path("nothere.csv"));
  expect_text_error("bridge:\n  model: import\n  import:\n    frequencies: nothere.csv\n    shapes: f1.csv\n", want);
  snprintf(want, sizeof want, "@:5:13: bridge.import.shapes: expected a readable file, found a folder at %s", dir);
  expect_text_error("bridge:\n  model: import\n  import:\n    frequencies: f1.csv\n    shapes: shapes-folder\n", want);
}

/* The modal pair given as bytes (NULs allowed); returns the import's status. */
static int import_pair(const char *f, size_t nf, const char *sh, size_t ns, wvbi_modes **m, wvbi_error *err) {
  const char *fp = write_bytes("bf.csv", f, nf), *sp = write_bytes("bs.csv", sh, ns);
  char fpath[300], spath[300];
  snprintf(fpath, sizeof fpath, "%s", fp);
  snprintf(spath, sizeof spath, "%s", sp);
  *m = NULL;
  return wvbi_bridge_modes_import(fpath, spath, 0.005, m, err);
}

#define PAIR(f, s) f, sizeof f - 1, s, sizeof s - 1
static const char shapes1[] = "x_m,p_1,h_1,alpha_1\n0,0,0,0\n10,0.001,0.002,0.00003\n";

/* The CSV reader: a NUL cut a field short ("0.15\0garbage" read as 0.15), a
 * UTF-8 byte-order mark was taken as part of the first column's name, a
 * lone CR ended a row but not a line (every row of a CR file was line 1), and
 * a folder "could not be read" with no reason (exit 1). */
static void test_csv_reader(void **state) {
  (void)state;
  wvbi_modes *m = NULL;
  wvbi_error err = {0};
  assert_int_equal(import_pair(PAIR("mode,frequency_hz\n1,0.15\0garbage\n", shapes1), &m, &err), WVBI_EINPUT);
  expect_msg(&err, tmp_path("bf.csv"), "@:2:7: a NUL byte, expected text");
  assert_null(m);
  /* a byte-order mark is skipped, in either file */
  if (import_pair(PAIR("\xef\xbb\xbfmode,frequency_hz,kind\n1,0.5,vertical\n",
                       "\xef\xbb\xbfx_m,p_1,h_1,alpha_1\n0,0,0,0\n10,0,0.002,0\n"),
                  &m, &err))
    fail_msg("%s", err.msg);
  assert_int_equal(m->kind[0], WVBI_MODE_VERTICAL);
  assert_near(m->x[1], 10.0, 0);
  wvbi_bridge_modes_free(m);
  /* CR, CRLF and LF line ends count lines alike */
  assert_int_equal(import_pair(PAIR("mode,frequency_hz\r1,0.5\r", "x_m,p_1,h_1,alpha_1\r0,0,0,0\r0,1,1,1\r"), &m, &err),
                   WVBI_EINPUT);
  expect_msg(&err, tmp_path("bs.csv"), "@:3: x_m must be strictly increasing");
  assert_int_equal(
      import_pair(PAIR("mode,frequency_hz\r\n1,0.5\r\n", "x_m,p_1,h_1,alpha_1\r\n0,0,0,0\r\n\r\n0,1,1,1\r\n"), &m,
                  &err),
      WVBI_EINPUT);
  expect_msg(&err, tmp_path("bs.csv"), "@:4: x_m must be strictly increasing");
  /* a folder */
  const char *f = write_bytes("f2.csv", "mode,frequency_hz\n1,0.5\n", 24);
  char fpath[300];
  snprintf(fpath, sizeof fpath, "%s", f);
  assert_int_equal(mkdir(tmp_path("shapes.csv"), 0777), 0);
  assert_int_equal(wvbi_bridge_modes_import(fpath, tmp_path("shapes.csv"), 0.005, &m, &err), WVBI_EINPUT);
  expect_msg(&err, tmp_path("shapes.csv"), "@: a folder, expected a file");
}

/* Shapes scaled by 1e300 (finite, but products overflow in the dynamics) or
 * all zero (a mode that nothing excites or feels) were imported. */
static void test_shapes_plausible(void **state) {
  (void)state;
  wvbi_modes *m = NULL;
  wvbi_error err = {0};
  static const char f2[] = "mode,frequency_hz\n1,0.5\n2,0.9\n";
  assert_int_equal(import_pair(PAIR(f2, "x_m,p_1,h_1,alpha_1,p_2,h_2,alpha_2\n0,0,0,0,0,0,0\n"
                                        "10,0.001,2e297,0,0,0.002,0.00001\n"),
                               &m, &err),
                   WVBI_EINPUT);
  expect_msg(&err, tmp_path("bs.csv"), "@:3: column 'h_1': 2e+297 is not a mass-normalised shape value");
  assert_null(m);
  assert_int_equal(import_pair(PAIR(f2, "x_m,p_1,h_1,alpha_1,p_2,h_2,alpha_2\n0,0,0,0,0,0,0\n"
                                        "10,0.001,0.002,0,0,0,0\n20,0,0,0,0,-0,0\n"),
                               &m, &err),
                   WVBI_EINPUT);
  expect_msg(&err, tmp_path("bs.csv"), "@: mode 2 (p_2, h_2, alpha_2) is zero at every node");
  /* the largest values a real deck gives are far below the bound */
  if (import_pair(PAIR(f2, "x_m,p_1,h_1,alpha_1,p_2,h_2,alpha_2\n0,0,0,0,0,0,0\n10,-0.999,0.5,0.3,0,0,1e-9\n"), &m,
                  &err))
    fail_msg("%s", err.msg);
  wvbi_bridge_modes_free(m);
}

/* A recorded lane of 1e300 was converted to int: undefined behaviour (UBSan). */
static void test_replay_lane(void **state) {
  (void)state;
  static const char head_r[] = "t_s,id,type,vclass,direction,lane,x_m,e_m,speed_ms,length_m,lat_m\n"
                               ",lane,,,,,,-8.475,,,\n,lane,,,,,,-4.825,,,\n,lane,,,,,,4.825,,,\n,lane,,,,,,8.475,,,\n";
  char text[1024];
  snprintf(text, sizeof text,
           "%s0,a,car,passenger,1,0,4.7,8.475,32.5,4.6,0\n1,a,car,passenger,1,1e300,37.2,8.475,32.5,4.6,0\n", head_r);
  const char *r = write_bytes("r.csv", text, strlen(text));
  char rpath[300];
  snprintf(rpath, sizeof rpath, "%s", r);
  const char *sp = write_text("replay.yaml", "bridge:\n  model: queensferry-like\n  deck: {lanes_per_direction: 2}\n"
                                             "traffic: {kind: replay, replay: r.csv}\n"
                                             "vehicles:\n  - {match: passenger, model: car}\n");
  wvbi_scenario *s = NULL;
  wvbi_error err = {0};
  if (wvbi_scenario_load(sp, &s, &err)) fail_msg("%s", err.msg);
  wvbi_traffic_source src;
  assert_int_equal(wvbi_traffic_replay_create(s, rpath, &src, &err), WVBI_EINPUT);
  expect_msg(&err, rpath, "@:7: lane: expected a lane index, an integer in [0, 999], found 1e300");
  snprintf(text, sizeof text, "%s0,a,car,passenger,1,0.5,4.7,8.475,32.5,4.6,0\n", head_r);
  write_bytes("r.csv", text, strlen(text));
  assert_int_equal(wvbi_traffic_replay_create(s, rpath, &src, &err), WVBI_EINPUT);
  expect_msg(&err, rpath, "@:6: lane: expected a lane index, an integer in [0, 999], found 0.5");
  wvbi_scenario_free(s);
}

/* A speed of 1e6 m/s and a vehicle jumping 500 m in one step were replayed, exit 0 and absurd ratios. */
static void test_replay_speed_position(void **state) {
  (void)state;
  static const char head_r[] = "t_s,id,type,vclass,direction,lane,x_m,e_m,speed_ms,length_m,lat_m\n"
                               ",lane,,,,,,-8.475,,,\n,lane,,,,,,-4.825,,,\n,lane,,,,,,4.825,,,\n,lane,,,,,,8.475,,,\n";
  const char *sp = write_text("replay.yaml", "bridge:\n  model: queensferry-like\n  deck: {lanes_per_direction: 2}\n"
                                             "traffic: {kind: replay, replay: r.csv}\n"
                                             "vehicles:\n  - {match: passenger, model: car}\n");
  wvbi_scenario *s = NULL;
  wvbi_error err = {0};
  if (wvbi_scenario_load(sp, &s, &err)) fail_msg("%s", err.msg);
  static const struct {
    const char *rows, *msg;
    int rc;
  } cases[] = {
      {"0,a,car,passenger,1,0,4.7,8.475,1e6,4.6,0\n",
       "@:6: speed_ms: expected a speed in [0, 83.34] m/s (300 km/h), found 1e6", WVBI_EINPUT},
      {"0,a,car,passenger,1,0,4.7,8.475,83.4,4.6,0\n", "@:6: speed_ms: expected a speed in [0, 83.34] m/s",
       WVBI_EINPUT},
      {"0,a,car,passenger,1,0,4.7,8.475,32.5,4.6,0\n1,a,car,passenger,1,0,104.7,8.475,32.5,4.6,0\n",
       "@:7: x_m: expected a position consistent with the previous row of vehicle 'a' (x = 4.7", WVBI_EINPUT},
      /* 1.5 x 32.5 m/s x 1 s + 25 m: 49.7 m is within, a gap of 2 s gives 122.5 m */
      {"0,a,car,passenger,1,0,4.7,8.475,32.5,4.6,0\n1,a,car,passenger,1,0,54.4,8.475,32.5,4.6,0\n"
       "3,a,car,passenger,1,0,176.8,8.475,32.5,4.6,0\n",
       NULL, 0},
  };
  for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
    char text[1024];
    snprintf(text, sizeof text, "%s%s", head_r, cases[i].rows);
    const char *r = write_bytes("r.csv", text, strlen(text));
    char rpath[300];
    snprintf(rpath, sizeof rpath, "%s", r);
    wvbi_traffic_source src;
    const int rc = wvbi_traffic_replay_create(s, rpath, &src, &err);
    if (rc != cases[i].rc) fail_msg("case %zu: %d: %s", i, rc, err.msg);
    if (cases[i].msg)
      expect_msg(&err, rpath, cases[i].msg);
    else
      wvbi_traffic_source_free(&src);
  }
  wvbi_scenario_free(s);
}

/* 38 000 supports off the deck (1 MB): each error looked up its position in
 * the index of 114 000 keys, also past the 11 shown, 10 s in all. */
static void test_many_errors(void **state) {
  (void)state;
  static const char fe[] =
      "bridge:\n  model: fe\n  fe:\n    length_m: 100\n    mass_kg_m: 5\n    mass_moment_kgm2_m: 1\n"
      "    ei_vertical_nm2: 1\n    ei_lateral_nm2: 1\n    gj_nm2: 1\n    supports:\n";
  static const char entry[] = "      - {name: A, x_m: -1}\n";
  const size_t k0 = sizeof fe - 1, ke = sizeof entry - 1;
#if defined(__SANITIZE_ADDRESS__)
  /* libcyaml grows a list one entry at a time: quadratic under ASan's realloc
   * (38 000 entries: 6 minutes), so the time is judged in the plain build */
  const size_t n = 3000;
  const double limit = 1e9;
#else
  const size_t n = 38000;
  const double limit = 3.0;
#endif
  char *t = malloc(k0 + n * ke + 1);
  assert_non_null(t);
  memcpy(t, fe, k0);
  for (size_t i = 0; i < n; i++) memcpy(t + k0 + i * ke, entry, ke);
  const double t0 = wvbi_core_now();
  expect_scenario_error(t, k0 + n * ke,
                        "@:11:24: bridge.fe.supports[0].x_m: expected a position on the deck [0, 100] m");
  const double seconds = wvbi_core_now() - t0;
  if (seconds > limit) fail_msg("%zu errors took %.1f s", n, seconds);
  free(t);
}

/* One line per error: a value or key holding a newline was echoed raw, so a
 * message ran over several lines; and a message longer than its 1 kB buffer
 * (a long path and a long key) was copied past the buffer's end. */
static void test_messages_one_line(void **state) {
  (void)state;
  expect_text_error("bridge:\n  model: queensferry-like\nwind:\n  mean_speed_ms: \"2\\n\\t3\"\n",
                    "@:4:18: wind.mean_speed_ms: expected a decimal number, found '2\\n\\t3'\n");
  expect_text_error("bridge:\n  model: queensferry-like\n? \"a\\nb\"\n: 1\n",
                    "@:3:3: a\\nb: unknown key (expected one of: name, bridge,");
  char dir[400], key[700], text[1000];
  snprintf(dir, sizeof dir, "%s/%0150d", test_tmpdir, 0);
  assert_int_equal(mkdir(dir, 0777), 0);
  snprintf(dir + strlen(dir), sizeof dir - strlen(dir), "/%0150d", 1);
  assert_int_equal(mkdir(dir, 0777), 0);
  memset(key, 'k', 600);
  key[600] = '\0';
  snprintf(text, sizeof text, "bridge:\n  model: queensferry-like\nwind:\n  %s: 1\n", key);
  char path[800];
  snprintf(path, sizeof path, "%s/long.yaml", dir);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
  wvbi_scenario *s = NULL;
  wvbi_error err = {0};
  assert_int_equal(wvbi_scenario_load(path, &s, &err), WVBI_EINPUT);
  expect_msg(&err, path, "@:4:3: wind.kkkk");
  const char *nl = strchr(err.msg, '\n');
  assert_non_null(nl);
  assert_true(nl[1] == '\0');
  assert_true(strlen(err.msg) < 1024);
}

/* assess-accel takes dt from a t_s column: t_s of 1e300 gave a first band
 * bin of 9e300 made a size_t (undefined behaviour, clang's UBSan), and an
 * infinite dt (t_s overflowing) was taken. */
static void test_weighted_rms_time_step(void **state) {
  (void)state;
  double a[20], aw = -1.0;
  for (int i = 0; i < 20; i++) a[i] = 0.1 * (i % 5);
  assert_int_equal(wvbi_assess_weighted_rms(a, 20, 1e300, 'k', &aw, NULL), WVBI_OK);
  assert_near(aw, 0.0, 0); /* no band below its Nyquist frequency */
  wvbi_error err = {0};
  assert_int_equal(wvbi_assess_weighted_rms(a, 20, INFINITY, 'k', &aw, &err), WVBI_EINPUT);
  expect_msg(&err, "", "expected a time step > 0 s, found inf");
  assert_int_equal(wvbi_assess_weighted_rms(a, 20, 0.0, 'd', &aw, &err), WVBI_EINPUT);
}

/* A second document was ignored without a word. */
static void test_second_document(void **state) {
  (void)state;
  expect_text_error("bridge:\n  model: queensferry-like\n---\nwind:\n  mean_speed_ms: 30\n",
                    "@:3:1: a second YAML document, expected one in a scenario file");
  expect_loads("---\nbridge:\n  model: queensferry-like\n...\n");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_vehicle_empty_file),
      cmocka_unit_test(test_yaml_nesting_limit),
      cmocka_unit_test(test_yaml_size_limit),
      cmocka_unit_test(test_integer_range),
      cmocka_unit_test(test_nul_in_text),
      cmocka_unit_test(test_named_files),
      cmocka_unit_test(test_csv_reader),
      cmocka_unit_test(test_shapes_plausible),
      cmocka_unit_test(test_replay_lane),
      cmocka_unit_test(test_replay_speed_position),
      cmocka_unit_test(test_many_errors),
      cmocka_unit_test(test_messages_one_line),
      cmocka_unit_test(test_weighted_rms_time_step),
      cmocka_unit_test(test_second_document),
  };
  return cmocka_run_group_tests(tests, tmpdir_setup, tmpdir_teardown);
}
