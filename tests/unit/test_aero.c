/* Deck aerodynamics: the flat-plate indicial model against the closed-form
 * flutter derivatives of docs/reference.md §6, the rational fit of a flutter table,
 * and the modal mean and buffeting forces against hand sums. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "test_util.h"
#include "wvbi/aero.h"

static const wvbi_deck_section plate = {39.8, 0.12, 0.0, 0.0, 0.0, 2 * M_PI, M_PI / 2};

/* T(K) for Jones' Phi(s) = 1 - 0.165 e^-0.091s - 0.335 e^-0.6s (docs/reference.md §6). */
static void jones_T(double K, double *re, double *im) {
  const double a[2] = {0.165, 0.335}, b[2] = {0.091, 0.6};
  *re = 1.0;
  *im = 0.0;
  for (int i = 0; i < 2; i++) {
    *re -= a[i] * K * K / (K * K + b[i] * b[i]);
    *im -= a[i] * b[i] * K / (K * K + b[i] * b[i]);
  }
}

static void test_flat_plate_derivatives(void **state) {
  (void)state;
  wvbi_deck_rfa r;
  wvbi_aero_rfa_flat_plate(&plate, &r);
  const double Ks[4] = {0.1, 0.37, 1.0, 2.385};
  for (int k = 0; k < 4; k++) {
    const double K = Ks[k];
    double H[4], A[4], re, im;
    wvbi_aero_rfa_flutter_derivatives(&r, K, H, A);
    jones_T(K, &re, &im);
    const double CLp = plate.dC_L, CMp = plate.dC_M, CD = plate.C_D;
    /* docs/reference.md §6 (lift and h down): H1, H4, A2, A3 keep their sign in wvbi's
     * convention (lift and h up); H2, H3, A1, A4 change sign. */
    assert_near(H[0], -(CLp + CD) * re / K, 1e-12);
    assert_near(H[3], (CLp + CD) * im / K, 1e-12);
    assert_near(H[2], +CLp * re / (K * K), 1e-12);
    assert_near(H[1], +CLp * im / (K * K), 1e-12);
    assert_near(A[0], -CMp * re / K, 1e-12);
    assert_near(A[3], +CMp * im / K, 1e-12);
    assert_near(A[2], CMp * re / (K * K), 1e-12);
    assert_near(A[1], CMp * im / (K * K), 1e-12);
  }
}

/* Flutter derivatives of a known model (other poles) are fitted back within 1 %. */
static void test_rational_fit(void **state) {
  (void)state;
  wvbi_deck_rfa truth;
  wvbi_aero_rfa_flat_plate(&plate, &truth);
  truth.d[0] = 0.13;
  truth.d[1] = 0.85;
  wvbi_flutter_table t = {.n = 12};
  for (size_t j = 0; j < t.n; j++) {
    double H[4], A[4];
    t.K[j] = 0.05 * pow(60.0, (double)j / (double)(t.n - 1));
    wvbi_aero_rfa_flutter_derivatives(&truth, t.K[j], H, A);
    for (int k = 0; k < 4; k++) {
      t.H[k][j] = H[k];
      t.A[k][j] = A[k];
    }
  }
  wvbi_deck_rfa fit;
  double res;
  assert_int_equal(wvbi_aero_rfa_fit(&plate, &t, &fit, &res, NULL), 0);
  print_message("fit: poles %.3f %.3f, relative residual %.2e\n", fit.d[0], fit.d[1], sqrt(res));
  double worst = 0;
  for (double K = 0.06; K < 2.9; K *= 1.3) {
    double H0[4], A0[4], H1[4], A1[4];
    wvbi_aero_rfa_flutter_derivatives(&truth, K, H0, A0);
    wvbi_aero_rfa_flutter_derivatives(&fit, K, H1, A1);
    for (int k = 0; k < 4; k++) {
      const double sH = fmax(fabs(H0[0]), fabs(H0[2])), sA = fmax(fabs(A0[0]), fabs(A0[2]));
      worst = fmax(worst, fmax(fabs(H1[k] - H0[k]) / sH, fabs(A1[k] - A0[k]) / sA));
    }
  }
  print_message("fit: worst flutter-derivative error %.2e of the largest derivative\n", worst);
  assert_true(worst < 0.01);
}

/* Mean modal force of a uniform lift on one mode: sum over nodes of L l_i h_i. */
static void test_mean_and_buffeting(void **state) {
  (void)state;
  wvbi_modes *m = wvbi_bridge_modes_alloc(5, 1);
  for (size_t i = 0; i < 5; i++) {
    m->x[i] = 25.0 * (double)i;
    m->phi[i * 3 + 1] = 1e-3 * (double)(i * (4 - i));
  }
  m->freq_hz[0] = 0.8;
  wvbi_deck_section s = {20.0, 0.1, 0.3, 0.02, 0.0, 4.0, 1.0};
  wvbi_deck_rfa r;
  wvbi_aero_rfa_flat_plate(&s, &r);
  wvbi_deck_aero *a = NULL;
  assert_int_equal(wvbi_aero_deck_create(m, &s, &r, 1.25, 25.0, &a, NULL), 0);
  const double qd = 0.5 * 1.25 * 25.0 * 25.0;
  double want = 0;
  const double trib[5] = {12.5, 25, 25, 25, 12.5};
  for (size_t i = 0; i < 5; i++) want += trib[i] * qd * 20.0 * 0.3 * m->phi[i * 3 + 1];
  assert_near(a->Q_mean[0], want, 1e-9 * fabs(want));
  /* buffeting of a uniform w gust: 1/2 rho U B (C_L' + C_D) w per length */
  wvbi_wind_record w = {.U = 25.0, .dt = 0.1, .n_points = 5, .n_steps = 3};
  w.x = m->x;
  w.turb = calloc(3 * 5 * 3, sizeof(float));
  for (size_t i = 0; i < 5; i++) w.turb[(2 * 5 + i) * 3 + 1] = 2.0f; /* w = 2 m/s at step 1 */
  float *q = NULL;
  assert_int_equal(wvbi_aero_deck_buffeting(a, m, &w, &q, NULL), 0);
  double wb = 0;
  for (size_t i = 0; i < 5; i++) wb += trib[i] * 0.5 * 1.25 * 25.0 * 20.0 * (4.0 + 0.1) * 2.0 * m->phi[i * 3 + 1];
  /* coefficients at the static angle: the deck-average alpha_s shifts C_L by C_L' theta_s */
  const double th = -a->alpha_s_mean, CD = 0.1 + 0.0 * th;
  wb *= (4.0 + CD) / 4.1;
  assert_near(q[1], wb, 1e-4 * fabs(wb));
  assert_near(q[0], 0.0, 1e-9);
  free(q);
  free(w.turb);
  wvbi_aero_deck_free(a);
  wvbi_bridge_modes_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_flat_plate_derivatives), cmocka_unit_test(test_rational_fit),
                                     cmocka_unit_test(test_mean_and_buffeting)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
