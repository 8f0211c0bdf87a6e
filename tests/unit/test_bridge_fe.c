/* Built-in FE deck against closed-form beam solutions, mass normalisation,
 * orthogonality and the calibration targets of the queensferry-like deck; the
 * per-component eigen-solution against one dense solve, its merge order, zero
 * padding, ties and errors. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "test_util.h"

#include "bridge/fe_impl.h"

/* High-entropy section values. */
#define L_BEAM 47.3
#define M_BEAM 2385.7
#define EI_V 3.917e9
#define EI_L 9.13e10
#define GJ 2.771e9
#define IM 4120.3

static wvbi_restraint FX = {WVBI_RESTRAINT_FIXED, 0.0};

static wvbi_fe_deck beam(wvbi_support *sup, size_t ns, double el) {
  wvbi_fe_deck d = {.length = L_BEAM,
                    .element_length = el,
                    .mass = M_BEAM,
                    .mass_moment = IM,
                    .ei_vertical = EI_V,
                    .ei_lateral = EI_L,
                    .gj = GJ,
                    .n_supports = ns,
                    .supports = sup};
  return d;
}

/* The first n frequencies of modes of one kind. */
static size_t freqs_of(const wvbi_modes *m, wvbi_mode_kind k, double *f, size_t n) {
  size_t got = 0;
  for (size_t j = 0; j < m->n_modes && got < n; j++)
    if (m->kind[j] == k) f[got++] = m->freq_hz[j];
  return got;
}

static void test_simply_supported(void **state) {
  (void)state;
  wvbi_support sup[2] = {{"a", 0.0, {FX, {0}, FX, {0}, FX}}, {"b", L_BEAM, {FX, {0}, FX, {0}, FX}}};
  wvbi_fe_deck d = beam(sup, 2, L_BEAM / 20);
  wvbi_modes *m = NULL;
  wvbi_error err;
  assert_int_equal(wvbi_bridge_fe_solve(&d, 200.0, 0.005, &m, &err), 0);
  assert_int_equal(m->n_nodes, 21);
  double f[5];
  assert_int_equal(freqs_of(m, WVBI_MODE_VERTICAL, f, 5), 5);
  for (int n = 1; n <= 5; n++) {
    double exact = pow(n * M_PI / L_BEAM, 2) * sqrt(EI_V / M_BEAM) / (2 * M_PI);
    assert_rel(f[n - 1], exact, 0.005); /* 0.5 % */
  }
  assert_near(m->damping[0], 0.005, 0);
  wvbi_bridge_modes_free(m);
}

static void test_cantilever(void **state) {
  (void)state;
  wvbi_support sup[1] = {{"root", 0.0, {FX, FX, FX, FX, FX}}};
  wvbi_fe_deck d = beam(sup, 1, L_BEAM / 20);
  wvbi_modes *m = NULL;
  assert_int_equal(wvbi_bridge_fe_solve(&d, 200.0, 0.0, &m, NULL), 0);
  const double bl[3] = {1.875104069, 4.694091133, 7.854757438};
  double f[3];
  assert_int_equal(freqs_of(m, WVBI_MODE_VERTICAL, f, 3), 3);
  for (int n = 0; n < 3; n++) {
    double exact = bl[n] * bl[n] / (2 * M_PI * L_BEAM * L_BEAM) * sqrt(EI_V / M_BEAM);
    assert_rel(f[n], exact, 0.005);
  }
  /* Lateral cantilever with its own stiffness. */
  assert_int_equal(freqs_of(m, WVBI_MODE_LATERAL, f, 1), 1);
  assert_true(fabs(f[0] / (bl[0] * bl[0] / (2 * M_PI * L_BEAM * L_BEAM) * sqrt(EI_L / M_BEAM)) - 1) < 0.005);
  wvbi_bridge_modes_free(m);
}

static void test_torsion_fixed_fixed(void **state) {
  (void)state;
  wvbi_support sup[2] = {{"a", 0.0, {FX, FX, FX, FX, FX}}, {"b", L_BEAM, {FX, FX, FX, FX, FX}}};
  wvbi_fe_deck d = beam(sup, 2, L_BEAM / 40);
  wvbi_modes *m = NULL;
  assert_int_equal(wvbi_bridge_fe_solve(&d, 400.0, 0.0, &m, NULL), 0);
  double f[3];
  assert_int_equal(freqs_of(m, WVBI_MODE_TORSIONAL, f, 3), 3);
  for (int n = 1; n <= 3; n++) {
    double exact = n / (2 * L_BEAM) * sqrt(GJ / IM);
    assert_rel(f[n - 1], exact, 0.005);
  }
  wvbi_bridge_modes_free(m);
}

/* Z^T M Z = I to 1e-10 and Z^T K Z = diag(w^2) (orthogonality). */
static void test_mass_normalisation(void **state) {
  (void)state;
  wvbi_fe_system sys;
  assert_int_equal(wvbi_bridge_fe_system_build(wvbi_bridge_queensferry(), &sys, NULL), 0);
  double *w2 = NULL, *Z = NULL;
  size_t n = 0;
  assert_int_equal(wvbi_bridge_fe_system_eigen(&sys, 1.0, &w2, &Z, &n, NULL), 0);
  assert_true(n >= 10);
  const size_t nf = sys.nf;
  double *y = malloc(nf * sizeof *y), *yk = malloc(nf * sizeof *yk);
  double worst_m = 0, worst_k = 0;
  for (size_t a = 0; a < n; a++) {
    for (size_t i = 0; i < nf; i++) {
      double s = 0, sk = 0;
      for (size_t k = 0; k < nf; k++) {
        s += sys.M[i + k * nf] * Z[k + a * nf];
        sk += sys.K[i + k * nf] * Z[k + a * nf];
      }
      y[i] = s;
      yk[i] = sk;
    }
    for (size_t b = 0; b < n; b++) {
      double mab = 0, kab = 0;
      for (size_t i = 0; i < nf; i++) {
        mab += Z[i + b * nf] * y[i];
        kab += Z[i + b * nf] * yk[i];
      }
      worst_m = fmax(worst_m, fabs(mab - (a == b ? 1.0 : 0.0)));
      worst_k = fmax(worst_k, fabs(kab - (a == b ? w2[a] : 0.0)) / w2[n - 1]);
    }
  }
  /* worst_k measured 3.3e-10 (8.0e-11 with one dense solve): both are at
   * eps * lambda_max(M^-1 K) = 6e-8 rad^2/s^2 of the stiff rotations. */
  assert_true(worst_m < 1e-10);
  assert_true(worst_k < 1e-9);
  free(y);
  free(yk);
  free(w2);
  free(Z);
  wvbi_bridge_fe_system_free(&sys);
}

/* A hand-made system of nf dofs (K, M column-major, copied). */
static wvbi_fe_system small_system(size_t nf, const double *K, const double *M) {
  wvbi_fe_system sys = {.nf = nf, .K = malloc(nf * nf * sizeof(double)), .M = malloc(nf * nf * sizeof(double))};
  memcpy(sys.K, K, nf * nf * sizeof(double));
  memcpy(sys.M, M, nf * nf * sizeof(double));
  return sys;
}

/* Largest |b - D D^T M b| / max|b| over the block vectors of each cluster of
 * dense eigenvalues (consecutive ones within 1e-6 relative): the block basis
 * spans the dense one; for a single mode, their difference after the sign. */
static double subspace_residual(const wvbi_fe_system *sys, const double *w2, const double *Zd, const double *Zb,
                                size_t n) {
  const size_t nf = sys->nf;
  double *y = malloc(nf * sizeof *y), *r = malloc(nf * sizeof *r), worst = 0;
  for (size_t c0 = 0, c1; c0 < n; c0 = c1) {
    for (c1 = c0 + 1; c1 < n && w2[c1] - w2[c1 - 1] <= 1e-6 * w2[c1];) c1++;
    for (size_t b = c0; b < c1; b++) {
      const double *zb = Zb + b * nf;
      double big = 0, e = 0;
      for (size_t i = 0; i < nf; i++) {
        double s = 0;
        for (size_t k = 0; k < nf; k++) s += sys->M[i + k * nf] * zb[k];
        y[i] = s;
        r[i] = zb[i];
        big = fmax(big, fabs(zb[i]));
      }
      for (size_t d = c0; d < c1; d++) {
        double p = 0;
        for (size_t i = 0; i < nf; i++) p += Zd[i + d * nf] * y[i];
        for (size_t i = 0; i < nf; i++) r[i] -= p * Zd[i + d * nf];
      }
      for (size_t i = 0; i < nf; i++) e = fmax(e, fabs(r[i]));
      worst = fmax(worst, e / big);
    }
  }
  free(y);
  free(r);
  return worst;
}

/* The queensferry-like system (1272 free dofs; 16 components: lateral,
 * vertical, the torsion of each of 14 spans) per component against one dense
 * dsygvx, its 59 modes up to 2.7 Hz. Measured: eigenvalues within 3.0e-9
 * relative (a lateral mode, 0.262 Hz), eigenvectors within 6.1e-9 of max|z|
 * after the sign, the clusters of (near-)equal torsional frequencies of equal
 * spans (which a dense solve mixes at will) 5.4e-8 as subspaces (2.329 Hz, four
 * spans, 5.8e-4 from the next mode). The 1e-12 and 1e-9 hoped for are out of
 * reach: the dense solve's own eigenvalues are 1.1e-9 relative from their
 * vectors' Rayleigh quotients (long double; the blocks' 3.4e-9), eps *
 * lambda_max(M^-1 K) = 6e-8 rad^2/s^2 against w^2 = 0.89 for the first mode. */
static void test_components_match_dense(void **state) {
  (void)state;
  wvbi_fe_system sys;
  assert_int_equal(wvbi_bridge_fe_system_build(wvbi_bridge_queensferry(), &sys, NULL), 0);
  double *wd = NULL, *Zd = NULL, *wb = NULL, *Zb = NULL;
  size_t nd = 0, nb = 0;
  const size_t nf = sys.nf;
  assert_int_equal(wvbi_bridge_fe_system_eigen_dense(&sys, 2.7, &wd, &Zd, &nd, NULL), 0);
  assert_int_equal(wvbi_bridge_fe_system_eigen(&sys, 2.7, &wb, &Zb, &nb, NULL), 0);
  assert_int_equal(nb, nd);
  assert_true(nb >= 40);
  for (size_t j = 0; j < nb; j++) {
    assert_rel(wb[j], wd[j], 1e-8);
    /* Each vector moves one of the lateral, vertical, torsional groups only. */
    int groups = 0;
    for (size_t g = 0; g < sys.nd; g++) {
      const int c = (int)(g % WVBI_FE_NDOF);
      if (sys.map[g] >= 0 && Zb[(size_t)sys.map[g] + j * nf] != 0.0)
        groups |= c == WVBI_DOF_ALPHA ? 4 : (c == WVBI_DOF_H || c == WVBI_DOF_RY) ? 2 : 1;
    }
    assert_true(groups == 1 || groups == 2 || groups == 4);
  }
  assert_true(subspace_residual(&sys, wd, Zd, Zb, nb) < 2e-7);
  free(wd);
  free(Zd);
  free(wb);
  free(Zb);
  wvbi_bridge_fe_system_free(&sys);
}

/* Dofs 0 and 2 coupled (through K and M), dof 1 alone: the merged order is by
 * w^2, the isolated mode sits between the coupled ones, each vector is exactly
 * zero on the other component; values against the closed forms and against
 * one dense solve (a well-conditioned system: 1e-12 and 1e-9 hold here). */
static void test_components_merge(void **state) {
  (void)state;
  const double k00 = 2.385e4, k02 = -0.913e4, k22 = 1.647e4, k11 = 1.272e4;
  const double m00 = 2.71, m02 = 0.37, m22 = 1.93, m11 = 1.49;
  const double K[9] = {k00, 0, k02, 0, k11, 0, k02, 0, k22}, M[9] = {m00, 0, m02, 0, m11, 0, m02, 0, m22};
  wvbi_fe_system sys = small_system(3, K, M);
  double *w2 = NULL, *Z = NULL, *wd = NULL, *Zd = NULL;
  size_t n = 0, nd = 0;
  assert_int_equal(wvbi_bridge_fe_system_eigen(&sys, 100.0, &w2, &Z, &n, NULL), 0);
  assert_int_equal(n, 3);
  /* det(K - l M) = 0 of the coupled pair: a l^2 + b l + c = 0. */
  const double a = m00 * m22 - m02 * m02, b = -(k00 * m22 + k22 * m00 - 2 * k02 * m02), c = k00 * k22 - k02 * k02;
  const double lo = (-b - sqrt(b * b - 4 * a * c)) / (2 * a), hi = c / (a * lo);
  assert_true(lo < k11 / m11 && k11 / m11 < hi);
  assert_rel(w2[0], lo, 1e-12);
  assert_rel(w2[1], k11 / m11, 1e-12);
  assert_rel(w2[2], hi, 1e-12);
  assert_true(Z[1] == 0.0 && Z[3] == 0.0 && Z[5] == 0.0 && Z[7] == 0.0);
  assert_rel(fabs(Z[4]), 1 / sqrt(m11), 1e-12);
  assert_int_equal(wvbi_bridge_fe_system_eigen_dense(&sys, 100.0, &wd, &Zd, &nd, NULL), 0);
  assert_int_equal(nd, 3);
  for (size_t j = 0; j < 3; j++) {
    assert_rel(w2[j], wd[j], 1e-12);
    const double *z = Z + j * 3, *zd = Zd + j * 3;
    const double s = z[0] * zd[0] + z[1] * zd[1] + z[2] * zd[2] < 0 ? -1 : 1;
    for (size_t i = 0; i < 3; i++) assert_near(Z[i + j * 3], s * Zd[i + j * 3], 1e-9 * fabs(Z[4]));
  }
  free(w2);
  free(Z);
  free(wd);
  free(Zd);
  /* The cut-off applies per component: below hi, two modes. */
  const double fcut = sqrt(0.5 * (k11 / m11 + hi)) / (2 * M_PI);
  assert_int_equal(wvbi_bridge_fe_system_eigen(&sys, fcut, &w2, &Z, &n, NULL), 0);
  assert_int_equal(n, 2);
  assert_rel(w2[1], k11 / m11, 1e-12);
  free(w2);
  free(Z);
  /* A block's failure is the solve's: an indefinite mass on dof 1. */
  sys.M[4] = -m11;
  wvbi_error err;
  assert_int_equal(wvbi_bridge_fe_system_eigen(&sys, 100.0, &w2, &Z, &n, &err), WVBI_ENUMERIC);
  assert_non_null(strstr(err.msg, "dsygvx info"));
  assert_null(w2);
  assert_null(Z);
  assert_int_equal(n, 0);
  wvbi_bridge_fe_system_free(&sys);
}

/* Two components with the same 2x2 matrices, A on dofs 0, 3 and B on dofs 1, 2,
 * tie on both eigenvalues to the bit: A, the component of the lower first dof,
 * comes first in each tie. A third one (dof 4) ties with nothing. */
static void test_components_ties(void **state) {
  (void)state;
  const double k = 3.917e3, k2 = 5.113e3, kc = -1.203e3, m = 2.385, m2 = 1.771, mc = 0.412;
  const double K[25] = {k, 0, 0, kc, 0, 0, k, kc, 0, 0, 0, kc, k2, 0, 0, kc, 0, 0, k2, 0, 0, 0, 0, 0, 7.77e3};
  const double M[25] = {m, 0, 0, mc, 0, 0, m, mc, 0, 0, 0, mc, m2, 0, 0, mc, 0, 0, m2, 0, 0, 0, 0, 0, 1.0};
  wvbi_fe_system sys = small_system(5, K, M);
  double *w2 = NULL, *Z = NULL, *w2b = NULL, *Zb = NULL;
  size_t n = 0, nb = 0;
  assert_int_equal(wvbi_bridge_fe_system_eigen(&sys, 100.0, &w2, &Z, &n, NULL), 0);
  assert_int_equal(n, 5);
  assert_true(w2[0] == w2[1] && w2[2] == w2[3]);
  assert_true(w2[1] < w2[2] && w2[3] < w2[4]);
  for (size_t j = 0; j < 4; j += 2) {
    const double *za = Z + j * 5, *zb = Z + (j + 1) * 5;
    assert_true(za[1] == 0.0 && za[2] == 0.0 && za[4] == 0.0 && za[0] != 0.0); /* A */
    assert_true(zb[0] == 0.0 && zb[3] == 0.0 && zb[4] == 0.0 && zb[1] != 0.0); /* B */
    assert_true(za[0] == zb[1] && za[3] == zb[2]);
  }
  assert_true(Z[4 + 4 * 5] != 0.0 && Z[0 + 4 * 5] == 0.0 && Z[3 + 4 * 5] == 0.0);
  /* The same again: the same bits. */
  assert_int_equal(wvbi_bridge_fe_system_eigen(&sys, 100.0, &w2b, &Zb, &nb, NULL), 0);
  assert_int_equal(nb, n);
  assert_memory_equal(w2b, w2, n * sizeof *w2);
  assert_memory_equal(Zb, Z, 5 * n * sizeof *Z);
  free(w2);
  free(Z);
  free(w2b);
  free(Zb);
  wvbi_bridge_fe_system_free(&sys);
}

/* One component (every dof coupled to the next): exactly the dense solve. */
static void test_one_component_is_dense(void **state) {
  (void)state;
  const double K[9] = {5.31e3, -2.07e3, 0, -2.07e3, 4.12e3, -1.19e3, 0, -1.19e3, 3.38e3};
  const double M[9] = {1.73, 0, 0, 0, 2.41, 0.29, 0, 0.29, 1.17};
  wvbi_fe_system sys = small_system(3, K, M);
  double *w2 = NULL, *Z = NULL, *wd = NULL, *Zd = NULL;
  size_t n = 0, nd = 0;
  assert_int_equal(wvbi_bridge_fe_system_eigen(&sys, 100.0, &w2, &Z, &n, NULL), 0);
  assert_int_equal(wvbi_bridge_fe_system_eigen_dense(&sys, 100.0, &wd, &Zd, &nd, NULL), 0);
  assert_int_equal(n, 3);
  assert_int_equal(nd, 3);
  assert_memory_equal(w2, wd, n * sizeof *w2);
  assert_memory_equal(Z, Zd, 3 * n * sizeof *Z);
  free(w2);
  free(Z);
  free(wd);
  free(Zd);
  wvbi_bridge_fe_system_free(&sys);
}

/* Calibration of the built-in deck (docs/model.md): within 10 % of the paper's
 * Table 1. The "second vertical" is the next vertical family above the first
 * pair of near-twin modes (one per main span), see docs/model.md. */
static void test_queensferry_targets(void **state) {
  (void)state;
  wvbi_modes *m = NULL;
  assert_int_equal(wvbi_bridge_fe_solve(wvbi_bridge_queensferry(), 2.7, 0.005, &m, NULL), 0);
  double fv[8] = {0}, fl[1] = {0}, ft[1] = {0};
  size_t nv = freqs_of(m, WVBI_MODE_VERTICAL, fv, 8);
  assert_true(nv >= 3);
  assert_int_equal(freqs_of(m, WVBI_MODE_LATERAL, fl, 1), 1);
  assert_int_equal(freqs_of(m, WVBI_MODE_TORSIONAL, ft, 1), 1);
  assert_rel(fv[0], 0.15, 0.10);
  assert_rel(fl[0], 0.18, 0.10);
  assert_rel(ft[0], 0.40, 0.10);
  double second = 0;
  for (size_t k = 1; k < nv; k++)
    if (fv[k] > 1.3 * fv[0]) {
      second = fv[k];
      break;
    }
  assert_rel(second, 0.25, 0.10);
  assert_true(m->n_modes >= 40);
  assert_true(m->freq_hz[m->n_modes - 1] <= 2.7);
  wvbi_bridge_modes_free(m);
}

static void test_bad_deck(void **state) {
  (void)state;
  wvbi_support sup[1] = {{"off", 60.0, {FX, FX, FX, FX, FX}}};
  wvbi_fe_deck d = beam(sup, 1, 2.0);
  wvbi_modes *m = (wvbi_modes *)0x1;
  wvbi_error err;
  assert_int_equal(wvbi_bridge_fe_solve(&d, 10.0, 0.0, &m, &err), WVBI_EINPUT);
  assert_null(m);
  assert_non_null(strstr(err.msg, "off the deck"));
  d = beam(sup, 0, 2.0);
  d.mass = -1;
  assert_int_equal(wvbi_bridge_fe_solve(&d, 10.0, 0.0, &m, &err), WVBI_EINPUT);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_simply_supported),       cmocka_unit_test(test_cantilever),
      cmocka_unit_test(test_torsion_fixed_fixed),    cmocka_unit_test(test_mass_normalisation),
      cmocka_unit_test(test_components_match_dense), cmocka_unit_test(test_components_merge),
      cmocka_unit_test(test_components_ties),        cmocka_unit_test(test_one_component_is_dense),
      cmocka_unit_test(test_queensferry_targets),    cmocka_unit_test(test_bad_deck),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
