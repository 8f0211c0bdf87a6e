/* CalculiX import: a simply supported beam (tests/data/ccx-beam.inp) run by
 * ccx against closed-form frequencies and modal masses, the .dat and the .frd
 * of the same run giving the same shapes, the axis mapping, and every error
 * path. ccx (Debian package calculix-ccx) must be installed: without it the
 * tests fail, they do not skip. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h> /* after setjmp.h, stdarg.h, stddef.h */

#include "test_util.h"

#include "wvbi/bridge.h"

/* The beam of tests/data/ccx-beam.inp. */
#define L_SPAN 24.37
#define B_SEC 0.41   /* along y */
#define D_SEC 0.29   /* along z */
#define E_MOD 2.1e11 /* nu = 0: G = E/2 */
#define RHO 7850.0
#define D_EDGE 1.7
#define M_EDGE 35.0 /* per interior edge node, 40 intervals */
#define N_INT 40

static const double DX = L_SPAN / N_INT;
static char run_dir[128];

static double mass(void) { return RHO * B_SEC * D_SEC + 2 * M_EDGE / DX; }
/* About the spine: the section's polar moment and the edge masses. */
static double mass_moment(void) {
  return RHO * B_SEC * D_SEC * (B_SEC * B_SEC + D_SEC * D_SEC) / 12 + 2 * M_EDGE * D_EDGE * D_EDGE / DX;
}

/* Runs ccx once on a copy of the test model; fails (never skips) without it. */
static const char *ccx_run(void) {
  if (run_dir[0]) return run_dir;
  if (system("command -v ccx > /dev/null 2>&1") != 0)
    fail_msg("ccx not found on PATH: install the Debian package calculix-ccx (scripts/install-deps.sh)");
  snprintf(run_dir, sizeof run_dir, "%s/run", test_tmpdir);
  char cmd[1024];
  snprintf(cmd, sizeof cmd,
           "mkdir -p '%s' && cp '%s/tests/data/ccx-beam.inp' '%s/beam.inp' && cd '%s' && "
           "OMP_NUM_THREADS=1 ccx -i beam > ccx.log 2>&1",
           run_dir, WVBI_SOURCE_DIR, run_dir, run_dir);
  if (system(cmd) != 0) {
    run_dir[0] = '\0';
    fail_msg("ccx failed on tests/data/ccx-beam.inp (see %s/run/ccx.log)", test_tmpdir);
  }
  return run_dir;
}

/* dir/name in one of 32 buffers used in turn (a test uses a few at a time). */
static char *path_in(const char *dir, const char *name) {
  static char buf[32][256];
  static int k;
  k = (k + 1) % 32;
  snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
  return buf[k];
}

static wvbi_bridge_ccx_spec beam_spec(void) {
  static char inp[256], dat[256];
  const char *d = ccx_run();
  snprintf(inp, sizeof inp, "%s/beam.inp", d);
  snprintf(dat, sizeof dat, "%s/beam.dat", d);
  wvbi_bridge_ccx_spec s;
  wvbi_bridge_ccx_spec_init(&s);
  s.inp = inp;
  s.dat = dat;
  s.deck_mass = mass();
  s.deck_mass_moment = mass_moment();
  return s;
}

static wvbi_modes *import_ok(const wvbi_bridge_ccx_spec *s) {
  wvbi_error err = {0};
  wvbi_modes *m = NULL;
  int rc = wvbi_bridge_ccx_import(s, &m, &err);
  if (rc) fail_msg("import failed: %s", err.msg);
  return m;
}

/* The n-th mode (1-based) of a kind, or -1. */
static long nth(const wvbi_modes *m, wvbi_mode_kind kind, int n) {
  for (size_t j = 0; j < m->n_modes; j++)
    if (m->kind[j] == kind && --n == 0) return (long)j;
  return -1;
}

static double max_abs(const wvbi_modes *m, size_t j, int c) {
  double v = 0;
  for (size_t i = 0; i < m->n_nodes; i++) v = fmax(v, fabs(m->phi[(j * m->n_nodes + i) * 3 + c]));
  return v;
}

/* Bending with rotary inertia J per length (Rayleigh beam, simply supported):
 * f_n = (n pi/L)^2 sqrt(EI/m) / (2 pi) / sqrt(1 + (n pi/L)^2 J/m). The edge
 * masses at +-d give the lateral bending its rotary inertia 2 m_e d^2/dx. */
static double f_bending(int n, double ei, double j) {
  double k = n * M_PI / L_SPAN;
  return k * k * sqrt(ei / mass()) / (2 * M_PI) / sqrt(1 + k * k * j / mass());
}

static void test_beam_frequencies(void **state) {
  (void)state;
  wvbi_bridge_ccx_spec s = beam_spec();
  wvbi_modes *m = import_ok(&s);
  assert_int_equal(m->n_modes, 12);
  assert_int_equal(m->n_nodes, N_INT + 1);
  assert_near(m->x[0], 0.0, 0);
  assert_near(m->x[N_INT], L_SPAN, 1e-9);
  double ei_v = E_MOD * B_SEC * pow(D_SEC, 3) / 12, ei_l = E_MOD * D_SEC * pow(B_SEC, 3) / 12;
  double j_v = RHO * ei_v / E_MOD, j_l = RHO * ei_l / E_MOD + 2 * M_EDGE * D_EDGE * D_EDGE / DX;
  for (int n = 1; n <= 3; n++) {
    long v = nth(m, WVBI_MODE_VERTICAL, n), l = nth(m, WVBI_MODE_LATERAL, n);
    assert_true(v >= 0 && l >= 0);
    /* 20 quadratic elements, solid expansion (shear deformation): 0.3 % */
    assert_rel(m->freq_hz[v], f_bending(n, ei_v, j_v), 3e-3);
    assert_rel(m->freq_hz[l], f_bending(n, ei_l, j_l), 3e-3);
  }
  /* Uniform torsion of the knotted section (plane sections, no warping):
   * GJ = G (Iy + Iz); f_n = n/(2L) sqrt(GJ/I_m). */
  double gj = E_MOD / 2 * (B_SEC * pow(D_SEC, 3) + D_SEC * pow(B_SEC, 3)) / 12;
  for (int n = 1; n <= 2; n++) {
    long t = nth(m, WVBI_MODE_TORSIONAL, n);
    assert_true(t >= 0);
    assert_rel(m->freq_hz[t], n / (2 * L_SPAN) * sqrt(gj / mass_moment()), 1e-3);
  }
  for (size_t j = 0; j < m->n_modes; j++) assert_near(m->damping[j], 0.005, 0);
  wvbi_bridge_modes_free(m);
}

/* ccx writes eigenvectors with phi^T M phi = 1: a sinusoidal mode of a
 * uniform simply supported beam then has the amplitude sqrt(2/(m L)) (h) or
 * sqrt(2/(I_m L)) (alpha), and its deck kinetic energy int m h^2 dx is 1. */
static void test_beam_mass_normalisation(void **state) {
  (void)state;
  wvbi_bridge_ccx_spec s = beam_spec();
  wvbi_modes *m = import_ok(&s);
  long v1 = nth(m, WVBI_MODE_VERTICAL, 1), t1 = nth(m, WVBI_MODE_TORSIONAL, 1);
  assert_rel(max_abs(m, (size_t)v1, 1), sqrt(2 / (mass() * L_SPAN)), 1e-3);
  assert_rel(max_abs(m, (size_t)t1, 2), sqrt(2 / (mass_moment() * L_SPAN)), 1e-3);
  for (int n = 1; n <= 3; n++) {
    long v = nth(m, WVBI_MODE_VERTICAL, n);
    assert_rel(wvbi_bridge_ccx_deck_share(m, (size_t)v, mass(), mass_moment()), 1.0, 3e-3);
  }
  assert_rel(wvbi_bridge_ccx_deck_share(m, (size_t)t1, mass(), mass_moment()), 1.0, 3e-3);
  /* Mass-orthogonal: vertical against vertical, vertical against torsion. */
  long v2 = nth(m, WVBI_MODE_VERTICAL, 2);
  double o_vv = 0, o_vt = 0;
  for (size_t i = 0; i < m->n_nodes; i++) {
    double w = (i == 0 || i == m->n_nodes - 1) ? DX / 2 : DX;
    const double *a = m->phi + ((size_t)v1 * m->n_nodes + i) * 3, *b = m->phi + ((size_t)v2 * m->n_nodes + i) * 3,
                 *c = m->phi + ((size_t)t1 * m->n_nodes + i) * 3;
    o_vv += w * mass() * a[1] * b[1];
    o_vt += w * (mass() * a[1] * c[1] + mass_moment() * a[2] * c[2]);
  }
  assert_near(o_vv, 0.0, 1e-3);
  assert_near(o_vt, 0.0, 1e-3);
  wvbi_bridge_modes_free(m);
}

static void test_dat_and_frd_agree(void **state) {
  (void)state;
  wvbi_bridge_ccx_spec s = beam_spec();
  wvbi_modes *a = import_ok(&s);
  s.frd = path_in(ccx_run(), "beam.frd");
  wvbi_modes *b = import_ok(&s);
  assert_int_equal(a->n_modes, b->n_modes);
  assert_int_equal(a->n_nodes, b->n_nodes);
  for (size_t j = 0; j < a->n_modes; j++) {
    assert_near(a->freq_hz[j], b->freq_hz[j], 0);
    assert_int_equal(a->kind[j], b->kind[j]);
    for (int c = 0; c < 3; c++) {
      double scale = max_abs(a, j, c) + max_abs(a, j, 0) + max_abs(a, j, 1) + D_EDGE * max_abs(a, j, 2);
      for (size_t i = 0; i < a->n_nodes; i++) {
        size_t k = (j * a->n_nodes + i) * 3 + (size_t)c;
        /* .frd values have 6 significant digits (E12.5), the .dat 7 */
        assert_near(a->phi[k], b->phi[k], 2e-5 * scale);
      }
    }
  }
  wvbi_bridge_modes_free(a);
  wvbi_bridge_modes_free(b);
}

/* wvbi y = -ccx y, z = -ccx z (a half turn about x): p and h change sign,
 * the torsion about x does not. */
static void test_axes(void **state) {
  (void)state;
  wvbi_bridge_ccx_spec s = beam_spec();
  wvbi_modes *a = import_ok(&s);
  s.axes = "x,-y,-z";
  wvbi_modes *b = import_ok(&s);
  for (size_t k = 0; k < a->n_modes * a->n_nodes; k++) {
    assert_near(b->phi[3 * k + 0], -a->phi[3 * k + 0], 1e-15);
    assert_near(b->phi[3 * k + 1], -a->phi[3 * k + 1], 1e-15);
    assert_near(b->phi[3 * k + 2], a->phi[3 * k + 2], 1e-15);
  }
  wvbi_bridge_modes_free(a);
  wvbi_bridge_modes_free(b);
  static const char *bad[] = {"y,x,z", "x,x,z", "x,y", "x,y,w", "x,-y,z"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    wvbi_error err = {0};
    wvbi_modes *m = (wvbi_modes *)1;
    s.axes = bad[i];
    assert_int_equal(wvbi_bridge_ccx_import(&s, &m, &err), WVBI_EINPUT);
    assert_null(m);
    assert_non_null(strstr(err.msg, bad[i]));
  }
}

static void test_selection(void **state) {
  (void)state;
  wvbi_bridge_ccx_spec s = beam_spec();
  s.fmax_hz = 10.0;
  wvbi_modes *m = import_ok(&s);
  assert_int_equal(m->n_modes, 5); /* 1.08 1.52 4.32 6.04 9.71 Hz */
  assert_true(m->freq_hz[4] < 10.0);
  wvbi_bridge_modes_free(m);
  s.fmax_hz = 0;
  s.min_deck_share = 0.99; /* the lateral modes' rotary inertia is not deck p, h or alpha */
  m = import_ok(&s);
  for (size_t j = 0; j < m->n_modes; j++) assert_true(wvbi_bridge_ccx_deck_share(m, j, mass(), mass_moment()) >= 0.99);
  assert_int_equal(m->n_modes, 8); /* 5 vertical, 2 torsional, the 1st lateral (0.995) */
  wvbi_bridge_modes_free(m);
}

static void write_file(const char *path, const char *text);
static void copy_lines(const char *src, const char *dst, size_t lines, const char *from, const char *to);
static size_t line_of(const char *path, const char *text);

/* *INCLUDE and *NSET, GENERATE give the same model as the plain .inp: the
 * nodes of beam.inp included from a file of their own, the deck set made by
 * GENERATE. */
static void test_include_and_generate(void **state) {
  (void)state;
  wvbi_bridge_ccx_spec s = beam_spec();
  wvbi_modes *a = import_ok(&s);
  copy_lines(s.inp, path_in(test_tmpdir, "nodes.inp"), line_of(s.inp, "*ELEMENT") - 1, NULL, NULL);
  s.inp = path_in(test_tmpdir, "top.inp");
  write_file(s.inp, "*HEADING\n*INCLUDE, INPUT=nodes.inp\n*NSET, NSET=DECK, GENERATE\n1, 41\n101, 141, 1\n"
                    "*NSET, NSET=DECK, GENERATE\n201, 241\n");
  wvbi_modes *b = import_ok(&s);
  assert_int_equal(a->n_modes, b->n_modes);
  assert_int_equal(a->n_nodes, b->n_nodes);
  assert_memory_equal(a->phi, b->phi, a->n_modes * a->n_nodes * 3 * sizeof *a->phi);
  wvbi_bridge_modes_free(a);
  wvbi_bridge_modes_free(b);
}

/* ---- Error paths --------------------------------------------------------- */

static void write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

/* Copy of the first `lines` lines of src (all when 0), with `from` replaced
 * by `to` once when given. */
static void copy_lines(const char *src, const char *dst, size_t lines, const char *from, const char *to) {
  size_t len;
  char *text = wvbi_core_read_file(src, &len, NULL);
  assert_non_null(text);
  FILE *f = fopen(dst, "w");
  assert_non_null(f);
  char *p = text;
  for (size_t n = 0; *p && (lines == 0 || n < lines); n++) {
    char *e = strchr(p, '\n');
    size_t k = e ? (size_t)(e - p + 1) : strlen(p);
    char *hit = from ? strstr(p, from) : NULL;
    if (hit && hit < p + k) {
      fwrite(p, 1, (size_t)(hit - p), f);
      fputs(to, f);
      fwrite(hit + strlen(from), 1, k - (size_t)(hit - p) - strlen(from), f);
      from = NULL;
    } else {
      fwrite(p, 1, k, f);
    }
    p += k;
  }
  fclose(f);
  free(text);
}

static void expect_error(const wvbi_bridge_ccx_spec *s, const char *a, const char *b) {
  wvbi_error err = {0};
  wvbi_modes *m = (wvbi_modes *)1;
  int rc = wvbi_bridge_ccx_import(s, &m, &err);
  assert_int_equal(rc, WVBI_EINPUT);
  assert_null(m);
  if (!strstr(err.msg, a) || (b && !strstr(err.msg, b)))
    fail_msg("error '%s' lacks '%s'%s%s", err.msg, a, b ? " or " : "", b ? b : "");
}

/* The line number of the first line of `path` holding `text`. */
static size_t line_of(const char *path, const char *text) {
  char *buf = wvbi_core_read_file(path, NULL, NULL);
  assert_non_null(buf);
  char *hit = strstr(buf, text);
  assert_non_null(hit);
  size_t n = 1;
  for (char *p = buf; p < hit; p++) n += *p == '\n';
  free(buf);
  return n;
}

static void test_missing_files(void **state) {
  (void)state;
  wvbi_bridge_ccx_spec s = beam_spec();
  s.inp = path_in(test_tmpdir, "none.inp");
  expect_error(&s, "none.inp", "cannot open");
  s = beam_spec();
  s.dat = path_in(test_tmpdir, "none.dat");
  expect_error(&s, "none.dat", "cannot open");
  s = beam_spec();
  s.frd = path_in(test_tmpdir, "none.frd");
  expect_error(&s, "none.frd", "cannot open");
  s = beam_spec();
  s.deck_mass = 0;
  expect_error(&s, "deck_mass", NULL);
}

static void test_truncated(void **state) {
  (void)state;
  wvbi_bridge_ccx_spec s = beam_spec();
  const char *dat = s.dat;
  char where[64];
  /* cut inside the eigenvalue table (after the row of mode 3) */
  size_t row3 = line_of(dat, "      3   0.");
  s.dat = path_in(test_tmpdir, "cut-table.dat");
  copy_lines(dat, s.dat, row3, NULL, NULL);
  snprintf(where, sizeof where, "cut-table.dat:%zu:", row3);
  expect_error(&s, where, "end of the file");
  /* a row cut short */
  s.dat = path_in(test_tmpdir, "cut-row.dat");
  copy_lines(dat, s.dat, 0, "   0.1725062E+02   0.0000000E+00", "   0.17");
  snprintf(where, sizeof where, "cut-row.dat:%zu:", line_of(dat, "      7   0."));
  expect_error(&s, where, "expected 'mode 7");
  /* cut inside the displacements of mode 5 */
  size_t block5 = line_of(dat, "E I G E N V A L U E    N U M B E R     5");
  s.dat = path_in(test_tmpdir, "cut-shapes.dat");
  copy_lines(dat, s.dat, block5 + 40, NULL, NULL);
  expect_error(&s, "mode 5: node", "truncated");
  /* and of the .frd */
  s = beam_spec();
  s.frd = path_in(test_tmpdir, "cut.frd");
  copy_lines(path_in(ccx_run(), "beam.frd"), s.frd,
             line_of(path_in(ccx_run(), "beam.frd"), "    1PMODE                         4") + 20, NULL, NULL);
  expect_error(&s, "cut.frd", "mode 4: node");
}

static void test_wrong_sets(void **state) {
  (void)state;
  wvbi_bridge_ccx_spec s = beam_spec();
  /* the spine without the rigid-link end nodes */
  s.deck_set = "spine";
  expect_error(&s, "station at x = 0 m (node 1) has 1 node;", "rigid-link end nodes");
  s.deck_set = "EDGES";
  expect_error(&s, "has 2 nodes", NULL);
  s.deck_set = "BRIDGE";
  expect_error(&s, "no node set BRIDGE", NULL);
  /* a set the .dat does not print */
  s = beam_spec();
  const char *inp = s.inp;
  s.inp = path_in(test_tmpdir, "deck2.inp");
  copy_lines(inp, s.inp, 0, "*MATERIAL, NAME=STEEL", "*NSET, NSET=DECK2\nDECK\n*MATERIAL, NAME=STEEL");
  s.deck_set = "DECK2";
  expect_error(&s, "mode 1 has no displacements of the deck set", "NSET=DECK2");
  /* side nodes that do not move with the spine: swap two edge nodes' x */
  s = beam_spec();
  s.inp = path_in(test_tmpdir, "swapped.inp");
  copy_lines(inp, s.inp, 0, "\n121,", "\n999121,");
  copy_lines(s.inp, path_in(test_tmpdir, "swapped2.inp"), 0, "\n122,", "\n121,");
  copy_lines(path_in(test_tmpdir, "swapped2.inp"), s.inp, 0, "\n999121,", "\n122,");
  expect_error(&s, "do not move rigidly", NULL);
}

static void test_bad_inputs(void **state) {
  (void)state;
  wvbi_bridge_ccx_spec s = beam_spec();
  s.inp = path_in(test_tmpdir, "bad.inp");
  write_file(s.inp, "** a comment\n*NODE, NSET=DECK\n1, 0, 0, 0\n2, 2.385, zero, 0\n");
  expect_error(&s, "bad.inp:4: *NODE: expected 'node, x, y, z', found '2, 2.385, zero, 0'", NULL);
  write_file(s.inp, "*NODE\n1, 0, 0, 0\n*NSET, NSET=DECK\n1, NOSUCH\n");
  expect_error(&s, "bad.inp:4:", "NOSUCH");
  /* not the .dat of a frequency step */
  s = beam_spec();
  s.dat = path_in(test_tmpdir, "static.dat");
  write_file(s.dat, "\n displacements (vx,vy,vz) for set DECK and time  0.1000000E+01\n\n 1 0 0 0\n");
  expect_error(&s, "static.dat", "no eigenvalue table");
  /* an .frd of another run */
  s = beam_spec();
  s.frd = path_in(test_tmpdir, "other.frd");
  copy_lines(path_in(ccx_run(), "beam.frd"), s.frd, 0, "    1PGK                ", "    1PGK                9");
  expect_error(&s, "other.frd", "not the same run");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_beam_frequencies),  cmocka_unit_test(test_beam_mass_normalisation),
      cmocka_unit_test(test_dat_and_frd_agree), cmocka_unit_test(test_axes),
      cmocka_unit_test(test_selection),         cmocka_unit_test(test_include_and_generate),
      cmocka_unit_test(test_missing_files),     cmocka_unit_test(test_truncated),
      cmocka_unit_test(test_wrong_sets),        cmocka_unit_test(test_bad_inputs),
  };
  return cmocka_run_group_tests(tests, tmpdir_setup, tmpdir_teardown);
}
