/* io: the number formatter of the CSV writer against glibc's snprintf
 * ("%.*g", "%ld"), byte for byte, on random doubles in and out of its exact
 * integer range and on the cases where rounding is delicate (ties, a carry
 * into the next decade, the range's edges); the writer's files; and the
 * positioned YAML checker on a schema of its own (scenario and vehicle files
 * test it through their loaders). */
#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cyaml/cyaml.h>
#include <cmocka.h> /* after setjmp.h, stdarg.h and stddef.h */

#include "io/io_impl.h"
#include "test_util.h"
#include "wvbi/io.h"

/* The binades of the formatter's integer path, 2^-17 <= |v| < 2^50 (format.c). */
#define FAST_E_MIN (-17)
#define FAST_E_MAX 49

static uint64_t splitmix(uint64_t *s) {
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

static double from_bits(uint64_t b) {
  double v;
  memcpy(&v, &b, sizeof v);
  return v;
}

/* The formatter and snprintf on v; the first difference fails with both. */
static void check(double v, int digits) {
  char got[WVBI_IO_NUMBER_LEN], want[64];
  const size_t n = wvbi_io_format_double(got, v, digits);
  snprintf(want, sizeof want, "%.*g", digits, v);
  if (strcmp(got, want) != 0 || n != strlen(want))
    fail_msg("%a (%.17g) with %d digits: formatted '%s' (length %zu), snprintf '%s'", v, v, digits, got, n, want);
}

static void check_all_digits(double v) {
  for (int d = 1; d <= 17; d++) {
    check(v, d);
    check(-v, d);
  }
}

/* Known strings, so that the comparison with snprintf is not the only check. */
static void test_known(void **state) {
  (void)state;
  static const struct {
    double v;
    int digits;
    const char *s;
  } cases[] = {{0.0, 17, "0"},
               {-0.0, 17, "-0"},
               {2.5, 1, "2"},
               {3.5, 1, "4"},
               {0.125, 2, "0.12"},
               {0.375, 2, "0.38"},
               {9.5, 1, "1e+01"},
               {99.25, 3, "99.2"},
               {9.96, 2, "10"},
               {99.95, 3, "100"},
               {99.75, 3, "99.8"},
               {0.1, 17, "0.10000000000000001"},
               {123456, 3, "1.23e+05"},
               {1234.5, 17, "1234.5"},
               {1e-5, 17, "1.0000000000000001e-05"},
               {0.0001, 1, "0.0001"},
               {1e15, 17, "1000000000000000"},
               {-2700.25, 6, "-2700.25"},
               {40, 17, "40"},
               {1e16, 17, "10000000000000000"},
               {1e17, 17, "1e+17"},
               {5e-324, 17, "4.9406564584124654e-324"}};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char b[WVBI_IO_NUMBER_LEN];
    wvbi_io_format_double(b, cases[i].v, cases[i].digits);
    if (strcmp(b, cases[i].s) != 0)
      fail_msg("%a with %d digits: '%s', expected '%s'", cases[i].v, cases[i].digits, b, cases[i].s);
  }
}

/* 10^6 random bit patterns of the integer path's binades with 17 digits (the
 * writer's default), 10^5 more for each of 1..16 digits. */
static void test_fast_random(void **state) {
  (void)state;
  uint64_t s = 20240611;
  const int span = FAST_E_MAX - FAST_E_MIN + 1;
  for (int d = 1; d <= 17; d++) {
    const long n = d == 17 ? 1000000 : 100000;
    for (long i = 0; i < n; i++) {
      const uint64_t r = splitmix(&s);
      const uint64_t biased = (uint64_t)(1023 + FAST_E_MIN + (int)((r >> 52) % (uint64_t)span));
      check(from_bits((r & (1ull << 63)) | biased << 52 | (splitmix(&s) & ((1ull << 52) - 1))), d);
    }
  }
}

/* Random finite doubles of every binade, subnormals included (mostly snprintf). */
static void test_whole_range(void **state) {
  (void)state;
  uint64_t s = 77;
  for (long i = 0; i < 100000; i++) {
    const uint64_t b = splitmix(&s);
    if (((b >> 52) & 0x7ff) == 0x7ff) continue; /* inf, NaN */
    check(from_bits(b), 1 + (int)(splitmix(&s) % 17));
  }
  for (long i = 0; i < 2000; i++) check_all_digits(from_bits(splitmix(&s) & ((1ull << 52) - 1))); /* subnormal */
}

/* The ends of every binade, the ends of the integer path, powers of ten. */
static void test_edges(void **state) {
  (void)state;
  for (uint64_t e = 1; e < 0x7ff; e++) {
    check_all_digits(from_bits(e << 52));
    check_all_digits(from_bits(e << 52 | ((1ull << 52) - 1)));
  }
  const double special[] = {0.0,
                            DBL_MIN,
                            DBL_MAX,
                            DBL_TRUE_MIN,
                            DBL_EPSILON,
                            ldexp(1, FAST_E_MIN),
                            ldexp(1, FAST_E_MAX + 1),
                            1e-5,
                            1e-4,
                            1e15,
                            1e16,
                            1e17,
                            2700,
                            40,
                            0.5,
                            1.5,
                            2.5,
                            0.125};
  for (size_t i = 0; i < sizeof special / sizeof special[0]; i++) {
    check_all_digits(special[i]);
    check_all_digits(nextafter(special[i], 0));
    check_all_digits(nextafter(special[i], INFINITY));
  }
  for (int x = -310; x <= 308; x++) {
    char lit[16];
    snprintf(lit, sizeof lit, "1e%d", x);
    const double p = strtod(lit, NULL);
    check_all_digits(p);
    check_all_digits(nextafter(p, 0));
    check_all_digits(nextafter(p, INFINITY));
  }
}

/* 9.99..95 10^x with P nines: rounds up to the next decade at P digits (or
 * not, as the nearest double is above or below), and its neighbours. */
static void test_decade_carry(void **state) {
  (void)state;
  for (int p = 1; p <= 17; p++)
    for (int x = -8; x <= 17; x++) {
      char lit[40] = "9.";
      for (int i = 1; i < p; i++) strcat(lit, "9");
      char tail[8];
      snprintf(tail, sizeof tail, "5e%d", x);
      strcat(lit, tail);
      const double v = strtod(lit, NULL);
      check_all_digits(v);
      check_all_digits(nextafter(v, 0));
      check_all_digits(nextafter(v, INFINITY));
    }
}

/* Exact decimal ties: odd multiples of 2^-j have a last digit 5, so at some
 * number of digits they lie halfway (half to even decides); also integers. */
static void test_ties(void **state) {
  (void)state;
  for (int j = 1; j <= 20; j++)
    for (long m = 1; m < 512; m += 2) check_all_digits(ldexp((double)m, -j));
  for (long m = 1; m < 100000; m += 37) check_all_digits((double)m * 5);
  check_all_digits(0.5);
  check_all_digits(2.5);
  check_all_digits(0.125);
}

static void test_long(void **state) {
  (void)state;
  const long special[] = {0, 1, -1, 9, 10, -10, 99, 100, LONG_MAX, LONG_MIN, LONG_MIN + 1, INT_MAX, INT_MIN};
  uint64_t s = 5;
  for (size_t i = 0; i < sizeof special / sizeof special[0] + 10000; i++) {
    const long v = i < sizeof special / sizeof special[0] ? special[i] : (long)(splitmix(&s) >> (splitmix(&s) % 64));
    char got[WVBI_IO_NUMBER_LEN], want[32];
    const size_t n = wvbi_io_format_long(got, v);
    snprintf(want, sizeof want, "%ld", v);
    if (strcmp(got, want) != 0 || n != strlen(want)) fail_msg("%ld: formatted '%s', snprintf '%s'", v, got, want);
  }
}

/* A file of the writer holds what fprintf would have written, -0 as 0; a
 * non-finite number refuses the file. */
static void test_writer(void **state) {
  (void)state;
  char path[128];
  snprintf(path, sizeof path, "%s/w.csv", test_tmpdir);
  wvbi_csv_writer w;
  assert_int_equal(wvbi_io_csv_open(&w, path, NULL), 0);
  wvbi_io_csv_field_str(&w, "x");
  wvbi_io_csv_field_str(&w, "a,b");
  wvbi_io_csv_end_row(&w);
  wvbi_io_csv_field_double(&w, 2699.9812345678);
  wvbi_io_csv_field_double(&w, -0.0);
  wvbi_io_csv_field_double_prec(&w, 1.0 / 3, 10);
  wvbi_io_csv_field_double_prec(&w, 1.0 / 3, 20); /* beyond 17 digits: printf */
  wvbi_io_csv_field_long(&w, -42);
  wvbi_io_csv_end_row(&w);
  assert_int_equal(wvbi_io_csv_close(&w, NULL), 0);
  char want[256];
  snprintf(want, sizeof want, "x,\"a,b\"\n%.17g,0,%.10g,%.20g,-42\n", 2699.9812345678, 1.0 / 3, 1.0 / 3);
  size_t len = 0;
  char *got = wvbi_core_read_file(path, &len, NULL);
  assert_non_null(got);
  assert_string_equal(got, want);
  free(got);

  assert_int_equal(wvbi_io_csv_open(&w, path, NULL), 0);
  wvbi_io_csv_field_double(&w, 1);
  wvbi_io_csv_end_row(&w);
  wvbi_io_csv_field_double(&w, NAN);
  wvbi_io_csv_end_row(&w);
  wvbi_error err = {0};
  assert_int_equal(wvbi_io_csv_close(&w, &err), WVBI_ENUMERIC);
  assert_non_null(strstr(err.msg, "non-finite number in data row 1, column 1"));
  char tmp[140];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  assert_null(fopen(tmp, "r"));
  assert_int_equal(errno, ENOENT);
}

/* A CSV field's number: decimal (wvbi_core_parse_number), blanks around it as strtod allowed them. */
static void test_parse_field(void **state) {
  (void)state;
  static const struct {
    const char *s;
    double v;
  } ok[] = {{"1.5", 1.5}, {" 1.5", 1.5}, {"\t-2e3 ", -2e3}, {"1.5\r", 1.5}, {"+.25", 0.25}};
  for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
    double v = 0;
    assert_int_equal(wvbi_io_csv_parse_double(ok[i].s, &v), 0);
    assert_true(v == ok[i].v);
  }
  static const char *const bad[] = {"0x10", "0x1p-3", "inf", "nan", "1,5", "1e999", "", " ", "1.5 x", "1.5\r2"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    double v = 7;
    if (wvbi_io_csv_parse_double(bad[i], &v) != -1 || v != 7) fail_msg("'%s' read as %.17g", bad[i], v);
  }
}

/* The checker's schema: a name, an optional speed, a list of one to three numbers. */
typedef struct doc {
  char *name;
  double *speed_ms;
  double *list;
  unsigned list_count;
} doc;
static const cyaml_schema_value_t doc_float = {CYAML_VALUE_FLOAT(CYAML_FLAG_DEFAULT, double)};
static const cyaml_schema_field_t doc_fields[] = {
    CYAML_FIELD_STRING_PTR("name", CYAML_FLAG_POINTER, doc, name, 1, 15),
    CYAML_FIELD_FLOAT_PTR("speed_ms", CYAML_FLAG_OPTIONAL | CYAML_FLAG_POINTER, doc, speed_ms),
    CYAML_FIELD_SEQUENCE("list", CYAML_FLAG_OPTIONAL | CYAML_FLAG_POINTER, doc, list, &doc_float, 1, 3),
    CYAML_FIELD_END};
static const cyaml_schema_value_t doc_schema = {CYAML_VALUE_MAPPING(CYAML_FLAG_POINTER, doc, doc_fields)};
static const cyaml_config_t doc_config = {.mem_fn = cyaml_mem, .log_level = CYAML_LOG_ERROR};

static const char doc_text[] = "name: deck\nspeed_ms: 12.5\nlist:\n  - 1\n  - 2.5\n";

/* Every key path's place, a parent's for a key not written, 1:1 for none;
 * the file's name is the keys' own copy. */
static void test_yaml_positions(void **state) {
  (void)state;
  char file[16] = "d.yaml";
  wvbi_io_yaml_keys *k = wvbi_io_yaml_index(file, doc_text, strlen(doc_text), &doc_schema);
  assert_non_null(k);
  memset(file, 0, sizeof file);
  assert_int_equal(wvbi_io_yaml_errors(k), 0);
  assert_null(wvbi_io_yaml_messages(k));
  int line = 0, col = 0;
  assert_int_equal(wvbi_io_yaml_find(k, "speed_ms: ignored", 8, &line, &col), 1);
  assert_int_equal(line, 2);
  assert_int_equal(col, 11);
  assert_int_equal(wvbi_io_yaml_find(k, "list[1]", 7, &line, &col), 1);
  assert_int_equal(line, 5);
  assert_int_equal(col, 5);
  assert_int_equal(wvbi_io_yaml_find(k, "list[2]", 7, &line, &col), 0);
  wvbi_io_yaml_pos(k, "list[2]", &line, &col); /* its parent, the list */
  assert_int_equal(line, 4);
  assert_int_equal(col, 3);
  wvbi_io_yaml_pos(k, "bridge.deck", &line, &col);
  assert_int_equal(line, 1);
  assert_int_equal(col, 1);
  wvbi_io_yaml_error(k, "list[1]", "expected at most %d, found %s", 2, "2.5");
  wvbi_io_yaml_error(k, "wind", "required here");
  assert_int_equal(wvbi_io_yaml_errors(k), 2);
  assert_string_equal(wvbi_io_yaml_messages(k), "d.yaml:5:5: list[1]: expected at most 2, found 2.5\n"
                                                "d.yaml:1:1: wind: required here\n");
  wvbi_io_yaml_keys_free(k);
  wvbi_io_yaml_keys_free(NULL);
}

/* The schema's errors at their places, at most 11 shown; as a status, one a
 * line without the last line break, and no keys. */
static void test_yaml_errors(void **state) {
  (void)state;
  static const char bad[] = "name: deck\nspeedms: 1\nlist: [1, x, 3, 4]\n";
  wvbi_io_yaml_keys *k = NULL;
  wvbi_error err = {0};
  assert_int_equal(wvbi_io_yaml_check("b.yaml", bad, strlen(bad), &doc_schema, &k, &err), WVBI_EINPUT);
  assert_null(k);
  assert_string_equal(err.msg, "b.yaml:2:1: speedms: unknown key (expected one of: name, speed_ms, list)\n"
                               "b.yaml:3:7: list: expected a list of 1 to 3 entries, found 4\n"
                               "b.yaml:3:11: list[1]: expected a decimal number, found 'x'");
  assert_int_equal(wvbi_io_yaml_check("d.yaml", doc_text, strlen(doc_text), &doc_schema, &k, &err), WVBI_OK);
  assert_non_null(k);
  wvbi_io_yaml_keys_free(k);

  k = wvbi_io_yaml_index("d.yaml", doc_text, strlen(doc_text), &doc_schema);
  assert_non_null(k);
  for (int i = 0; i < 20; i++) wvbi_io_yaml_error(k, "name", "error %d", i);
  assert_int_equal(wvbi_io_yaml_errors(k), 20);
  const char *m = wvbi_io_yaml_messages(k);
  size_t lines = 0;
  for (const char *p = m; (p = strchr(p, '\n')); p++) lines++;
  assert_int_equal(lines, 12);
  assert_non_null(strstr(m, "d.yaml:1:7: name: error 10\nd.yaml: more errors not shown\n"));
  wvbi_io_yaml_keys_free(k);
}

/* libcyaml's load through wvbi_io_yaml_load: the values, in the C locale. */
static void test_yaml_load(void **state) {
  (void)state;
  doc *d = NULL;
  const int rc = wvbi_io_yaml_load(doc_text, strlen(doc_text), &doc_config, &doc_schema, (void **)&d);
  assert_int_equal(rc, CYAML_OK);
  assert_non_null(d);
  assert_string_equal(d->name, "deck");
  assert_true(d->speed_ms && *d->speed_ms == 12.5);
  assert_int_equal(d->list_count, 2);
  assert_true(d->list[1] == 2.5);
  cyaml_free(&doc_config, &doc_schema, d, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_known),          cmocka_unit_test(test_fast_random),  cmocka_unit_test(test_whole_range),
      cmocka_unit_test(test_edges),          cmocka_unit_test(test_decade_carry), cmocka_unit_test(test_ties),
      cmocka_unit_test(test_long),           cmocka_unit_test(test_writer),       cmocka_unit_test(test_parse_field),
      cmocka_unit_test(test_yaml_positions), cmocka_unit_test(test_yaml_errors),  cmocka_unit_test(test_yaml_load)};
  return cmocka_run_group_tests(tests, tmpdir_setup, tmpdir_teardown);
}
