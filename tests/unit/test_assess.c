/* Assessment against analytic values: ISO 2631 weighted RMS of a sinusoid,
 * accident ratios from prescribed contact forces (wheels off the road
 * included), the ratios of a truck whose windward wheels lift, pedestrian RMS
 * at deck points from a modal vibration; and the fast paths against plain
 * ones: records in pairs against one at a time, the deck's band mean squares
 * against a triple loop over the band cross-spectrum, the comfort of trips
 * assessed in tasks against the same trips assessed at their exits. */
#ifdef _OPENMP
#include <omp.h>
#endif
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <cmocka.h>

#include "assess/assess_impl.h"
#include "test_util.h"
#include "wvbi/assess.h"
#include "wvbi/core.h"

/* Deterministic uniform numbers in [-0.5, 0.5) (xorshift64). */
static double uniform(uint64_t *s) {
  *s ^= *s << 13;
  *s ^= *s >> 7;
  *s ^= *s << 17;
  return (double)(*s >> 11) / 9007199254740992.0 - 0.5;
}

/* A sinusoid of 1.3 m/s^2 at 2.385 Hz: a_w = |W(f)| A / sqrt(2) within 2 %. */
static void test_weighted_sinusoid(void **state) {
  (void)state;
  const size_t n = 60000;
  const double dt = 0.01, A = 1.3, f = 2.385;
  double *a = malloc(n * sizeof *a);
  for (size_t i = 0; i < n; i++) a[i] = A * sin(2 * M_PI * f * (double)i * dt);
  const char kinds[2] = {'k', 'd'};
  for (int k = 0; k < 2; k++) {
    double aw;
    assert_int_equal(wvbi_assess_weighted_rms(a, n, dt, kinds[k], &aw, NULL), 0);
    assert_rel(aw, wvbi_assess_weighting(kinds[k], f) * A / sqrt(2.0), 0.02);
  }
  free(a);
}

/* A workspace reused for records of its length gives the bits of
 * wvbi_assess_weighted_rms (a Bluestein length: 11939 is prime). */
static void test_weighted_workspace(void **state) {
  (void)state;
  const size_t n = 11939;
  const double dt = 0.01;
  double *a = malloc(n * sizeof *a);
  assert_non_null(a);
  wvbi_assess_rms *w;
  assert_int_equal(wvbi_assess_rms_create(n, dt, &w, NULL), 0);
  assert_int_equal(wvbi_assess_rms_length(w), n);
  for (int r = 0; r < 4; r++) {
    for (size_t i = 0; i < n; i++) a[i] = sin(0.37 * (double)(i * (size_t)(r + 1))) + 0.1 * cos(0.0123 * (double)i);
    const char kind = r % 2 ? 'k' : 'd';
    double aw;
    assert_int_equal(wvbi_assess_weighted_rms(a, n, dt, kind, &aw, NULL), 0);
    const double b = wvbi_assess_rms_apply(w, a, kind);
    assert_memory_equal(&aw, &b, sizeof aw);
  }
  wvbi_assess_rms_free(w);
  free(a);
}

/* Two records in one transform (wvbi_assess_rms_apply_pair) give the values
 * of one record at a time within 1e-12 relative: lengths with small prime
 * factors (14000 = 2^4 5^3 7: FFTW directly, the same bits), with a large one
 * (14002 = 2 x 7001, 11939 prime: Bluestein, a + i b), short ones (31 prime,
 * 17, 16, 5) and the degenerate n < 4 (zeros). The records differ in mean and
 * scale up to 85 times (the pairs of the comfort path are of like size). */
static void test_weighted_pair(void **state) {
  (void)state;
  const size_t lengths[] = {14000, 14002, 11939, 31, 17, 16, 5, 3};
  const double dt = 0.01;
  uint64_t seed = 0x2385u;
  for (size_t t = 0; t < sizeof lengths / sizeof lengths[0]; t++) {
    const size_t n = lengths[t];
    double *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b);
    assert_non_null(a);
    assert_non_null(b);
    wvbi_assess_rms *w;
    assert_int_equal(wvbi_assess_rms_create(n, dt, &w, NULL), 0);
    for (int r = 0; r < 3; r++) {
      const double sa = r == 2 ? 0.02 : 0.37, sb = 1.7;
      for (size_t i = 0; i < n; i++) {
        a[i] = 0.11 + sa * uniform(&seed) + 0.2 * sa * sin(0.0123 * (double)i);
        b[i] = -9.81 + sb * uniform(&seed);
      }
      const char ka = r == 1 ? 'k' : 'd', kb = r == 1 ? 'd' : 'k';
      double aw[2];
      wvbi_assess_rms_apply_pair(w, a, ka, b, kb, aw);
      const double ra = wvbi_assess_rms_apply(w, a, ka), rb = wvbi_assess_rms_apply(w, b, kb);
      if (n < 4) {
        assert_true(aw[0] == 0.0 && aw[1] == 0.0 && ra == 0.0 && rb == 0.0);
        continue;
      }
      assert_true(ra > 0 && rb > 0);
      assert_rel(aw[0], ra, 1e-12);
      assert_rel(aw[1], rb, 1e-12);
      if (n == 14000) { /* no Bluestein: the records go through FFTW one by one */
        assert_memory_equal(&aw[0], &ra, sizeof ra);
        assert_memory_equal(&aw[1], &rb, sizeof rb);
      }
    }
    wvbi_assess_rms_free(w);
    free(a);
    free(b);
  }
}

/* The filters reproduce the ISO 2631-1 band table (docs/reference.md §7). */
static void test_weighting_table(void **state) {
  (void)state;
  /* fc_exact, Wk, Wd from the table */
  const double rows[][3] = {{0.5012, 0.4188, 0.8540},  {1.0, 0.4825, 1.0110},    {1.9953, 0.5308, 0.8913},
                            {3.9811, 0.9648, 0.5143},  {7.9433, 1.0374, 0.2550}, {15.8489, 0.7743, 0.1266},
                            {31.6228, 0.4031, 0.0630}, {63.0957, 0.1857, 0.0295}};
  for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
    assert_rel(wvbi_assess_weighting('k', rows[i][0]), rows[i][1], 0.01);
    assert_rel(wvbi_assess_weighting('d', rows[i][0]), rows[i][2], 0.01);
  }
}

static void test_accident_ratios(void **state) {
  (void)state;
  const int lee[4] = {1, 0, 1, 0};
  double eo, es;
  /* Symmetric loads, no lateral force: both 0. */
  const double sym[4] = {20000, 20000, 15000, 15000}, none[4] = {0};
  wvbi_assess_accident(sym, none, lee, 4, 0.9, &eo, &es);
  assert_near(eo, 0.0, 1e-15);
  assert_near(es, 0.0, 1e-15);
  /* LTR (Eq. 12): leeward 50 kN, windward 20 kN -> 30/70. */
  const double fz[4] = {28000, 11000, 22000, 9000};
  const double fy[4] = {-4000, -4000, -3500, -3500};
  wvbi_assess_accident(fz, fy, lee, 4, 0.9, &eo, &es);
  assert_near(eo, 30.0 / 70.0, 1e-12);
  /* Side-slip (Eq. 13, docs/reference.md §10): (15000 - 0.9 * 20000) / (0.9 * 50000) < 0 -> 0 */
  assert_near(es, 0.0, 1e-15);
  const double fy2[4] = {-15000, -15000, -13000, -13000};
  wvbi_assess_accident(fz, fy2, lee, 4, 0.9, &eo, &es);
  assert_near(es, (56000 - 0.9 * 20000) / (0.9 * 50000), 1e-12);
  /* Exactly 1 when the lateral demand equals mu (F_ZW + F_ZL). */
  const double fy3[4] = {-0.9 * 70000 / 4, -0.9 * 70000 / 4, -0.9 * 70000 / 4, -0.9 * 70000 / 4};
  wvbi_assess_accident(fz, fy3, lee, 4, 0.9, &eo, &es);
  assert_near(es, 1.0, 1e-12);
  assert_int_equal(wvbi_assess_accident(fz, fy3, lee, 4, 0.9, &eo, &es), 0); /* every wheel on the road */
  /* The windward side off the road: LTR 1, side-slip Eq. 13 with F_ZW = 0. */
  const double lift[4] = {40000, 0, 30000, 0};
  assert_int_equal(wvbi_assess_accident(lift, none, lee, 4, 0.9, &eo, &es), 1);
  assert_near(eo, 1.0, 1e-15);
  assert_near(es, 0.0, 1e-15);
  const double fy4[4] = {-9000, 0, -7000, 0};
  assert_int_equal(wvbi_assess_accident(lift, fy4, lee, 4, 0.9, &eo, &es), 1);
  assert_near(es, 16000 / (0.9 * 70000), 1e-12);
  /* The leeward side off the road (zero capacity in Eq. 13's denominator):
   * LTR 1 and the demand over the windward wheels' capacity, finite. */
  const double llift[4] = {0, 23000, 0, 17000}, fy5[4] = {0, 11000, 0, 13000};
  assert_int_equal(wvbi_assess_accident(llift, fy5, lee, 4, 0.9, &eo, &es), 1);
  assert_near(eo, 1.0, 1e-15);
  assert_near(es, 24000 / (0.9 * 40000), 1e-12);
  /* A tensile input counts as a wheel off the road, its lateral force with it. */
  const double tens[4] = {28000, -500, 22000, 9000}, fy6[4] = {-4000, -300, -3500, -3500};
  assert_int_equal(wvbi_assess_accident(tens, fy6, lee, 4, 0.9, &eo, &es), 0);
  assert_near(eo, (50000.0 - 9000) / 59000, 1e-12);
  assert_near(es, fmax(0.0, (11000 - 0.9 * 9000) / (0.9 * 50000)), 1e-12);
  /* Every wheel off the road: both 1 (no capacity left), never NaN. */
  const double fy7[4] = {100, 100, 100, 100};
  assert_int_equal(wvbi_assess_accident(none, fy7, lee, 4, 0.9, &eo, &es), 1);
  assert_near(eo, 1.0, 0);
  assert_near(es, 1.0, 0);
}

/* A truck whose windward wheels lift in a steady crosswind (U = 40 m/s, see
 * test_engine's test_truck_windward_lift) through the assessment observer:
 * overturning exactly 1, side-slip the demand over the leeward capacity
 * max_t |sum F_y| / (mu F_ZL) recomputed here from the contact forces, every
 * ratio finite, the vehicle flagged (lost_contact, side_off) and its time
 * with a wheel off the road the whole trip (it lifts in the first step). */
static int keep_result(void *ctx, const wvbi_vehicle_result *r) {
  *(wvbi_vehicle_result *)ctx = *r;
  return 0;
}

static void test_truck_windward_lift_ratios(void **state) {
  (void)state;
  wvbi_vehicle_model tr;
  assert_int_equal(wvbi_vehicle_model_load("truck12", &tr, NULL), 0);
  wvbi_wind_record w = {.U = 40.0, .dt = 0.01, .n_points = 2, .n_steps = 100};
  double xs[2] = {-1000, 5000};
  w.x = xs;
  w.turb = calloc(3 * 2 * 100, sizeof(float));
  const double V = 110 / 3.6, dt = 0.01;
  wvbi_engine_config cfg = {.wind = &w, .dt = dt, .rho = 1.25};
  wvbi_engine *e = NULL;
  assert_int_equal(wvbi_engine_create(&cfg, &e, NULL), 0);
  wvbi_engine_init(e, 0.0, NULL, NULL);
  wvbi_vehicle_result res;
  memset(&res, 0, sizeof res);
  wvbi_assess_config ac = {
      .friction = 0.9, .a_adm = 1.2, .dt = dt, .max_vehicles = 4, .on_vehicle = keep_result, .ctx = &res};
  wvbi_assess *as = NULL;
  assert_int_equal(wvbi_assess_create(&ac, &as, NULL), 0);
  wvbi_traffic_observer o = wvbi_assess_observer(as);
  long slot = wvbi_engine_add_vehicle(e, &tr, 1, 12.125, +1, 0.0, V, NULL);
  wvbi_traffic_vehicle tv = {.id = 1, .model = "truck12", .vclass = "truck", .direction = 1, .e = 12.125, .speed = V};
  assert_int_equal(o.on_enter(o.ctx, e, slot, &tv), 0);
  double es_max = 0;
  const int steps = 200;
  for (int s = 1; s <= steps; s++) {
    wvbi_engine_move_vehicle(e, slot, V * s * dt, V, 12.125);
    assert_int_equal(wvbi_engine_step(e, NULL), 0);
    assert_int_equal(o.on_step(o.ctx, e), 0);
    const wvbi_engine_vehicle *v = wvbi_engine_vehicle_at(e, slot);
    double fy = 0, zl = 0;
    for (int c = 0; c < 4; c++) {
      fy += v->Fy[c];
      if (tr.contact[c].leeward) zl += v->Fz[c];
    }
    es_max = fmax(es_max, fabs(fy) / (0.9 * zl));
  }
  assert_int_equal(o.on_exit(o.ctx, e, slot, 0), 0);
  print_message("windward lift: overturning %.17g, side-slip %.6f (demand over the leeward capacity %.6f), "
                "accident %.6f, lost_contact %d, side_off %d, %.2f s of %.2f s with a wheel off the road\n",
                res.eta_overturning, res.eta_sideslip, es_max, res.eta_accident, res.lost_contact, res.side_off,
                res.t_wheel_off, steps * dt);
  const double vals[] = {res.eta_overturning,    res.eta_sideslip, res.eta_accident, res.eta_comfort_centroid,
                         res.eta_comfort_driver, res.t_peak,       res.x_peak,       res.t_wheel_off};
  for (size_t k = 0; k < sizeof vals / sizeof vals[0]; k++) assert_true(isfinite(vals[k]));
  assert_true(res.eta_overturning == 1.0);
  assert_rel(res.eta_sideslip, es_max, 1e-12);
  assert_near(res.eta_accident, fmax(1.0, es_max), 1e-12);
  assert_int_equal(res.lost_contact, 1);
  assert_int_equal(res.side_off, 1);
  assert_near(res.t_wheel_off, steps * dt, 1e-9);
  wvbi_assess_free(as);
  wvbi_engine_free(e);
  free(w.turb);
}

/* One mode at 1.0 Hz vibrating freely: the deck RMS acceleration at a point is
 * |phi(x)| w q0' / sqrt(2), all in the 1 Hz one-third-octave band. */
static void test_deck_from_modes(void **state) {
  (void)state;
  wvbi_modes *m = wvbi_bridge_modes_alloc(11, 1);
  for (size_t i = 0; i < 11; i++) {
    m->x[i] = 10.0 * (double)i;
    m->phi[i * 3 + 0] = 1e-4 * sin(M_PI * (double)i / 10); /* p */
    m->phi[i * 3 + 1] = 3e-4 * sin(M_PI * (double)i / 10); /* h */
    m->phi[i * 3 + 2] = 2e-5 * sin(M_PI * (double)i / 10); /* alpha */
  }
  m->freq_hz[0] = 1.0;
  m->damping[0] = 0.0;
  const double qd0 = 0.37, w = 2 * M_PI;
  wvbi_engine_config cfg = {.modes = m, .dt = 0.01};
  wvbi_engine *e = NULL;
  assert_int_equal(wvbi_engine_create(&cfg, &e, NULL), 0);
  wvbi_engine_init(e, 0.0, NULL, &qd0);
  wvbi_ped_curves cv = {.n = 1, .fc = {1.0}, .vertical = {0.02}, .lateral = {0.01}};
  wvbi_assess_config ac = {.friction = 0.9,
                           .a_adm = 1.2,
                           .dt = 0.01,
                           .max_vehicles = 1,
                           .max_steps = 20000,
                           .modes = m,
                           .curves = &cv,
                           .factor = {2.0, 5.0},
                           .n_lines = 2,
                           .line_e = {0.0, 18.5}};
  wvbi_assess *as = NULL;
  assert_int_equal(wvbi_assess_create(&ac, &as, NULL), 0);
  wvbi_traffic_observer o = wvbi_assess_observer(as);
  for (int s = 0; s < 20000; s++) {
    assert_int_equal(wvbi_engine_step(e, NULL), 0);
    o.on_step(o.ctx, e);
  }
  double out[2 * 11 * 4];
  assert_int_equal(wvbi_assess_deck(as, out, NULL), 0);
  const size_t i = 5; /* midspan */
  const double lat = 1e-4 * w * qd0 / sqrt(2.0), ver_c = 3e-4 * w * qd0 / sqrt(2.0),
               ver_e = (3e-4 + 18.5 * 2e-5) * w * qd0 / sqrt(2.0);
  assert_rel(out[(0 * 11 + i) * 4 + 0], lat / (5.0 * 0.01), 0.02);   /* lateral, storm */
  assert_rel(out[(0 * 11 + i) * 4 + 1], ver_c / (5.0 * 0.02), 0.02); /* vertical centre, storm */
  assert_rel(out[(1 * 11 + i) * 4 + 3], ver_e / (2.0 * 0.02), 0.02); /* vertical edge, frequent */
  assert_near(out[(1 * 11 + 0) * 4 + 1], 0.0, 1e-12);                /* at a support */
  wvbi_assess_free(as);
  wvbi_engine_free(e);
  wvbi_bridge_modes_free(m);
}

/* The admissible base value at a band centre as the assessment takes it:
 * the table's value at the nearest centre on a log scale. */
static void ref_curve_at(const wvbi_ped_curves *c, double f, double *vert, double *lat) {
  size_t best = 0;
  for (size_t i = 1; i < c->n; i++)
    if (fabs(log(c->fc[i] / f)) < fabs(log(c->fc[best] / f))) best = i;
  *vert = c->vertical[best];
  *lat = c->lateral[best];
}

/* Eq. 15 the plain way: per band the cross-spectrum S_jk = sum 2 Re(X_j conj X_k) / N^2
 * over its bins, then v S v^T for the shape v of every point (p; h + e alpha per
 * line), each by loops; the ratios as wvbi_assess_deck defines them. */
static void ref_deck(const wvbi_modes *m, const double *qdd, size_t N, double dt, const wvbi_ped_curves *cv,
                     const double factor[2], size_t nl, const double *line_e, double *out) {
  const size_t nm = m->n_modes, nn = m->n_nodes, nh = N / 2 + 1;
  double *X = malloc(nm * 2 * nh * sizeof *X), *S = malloc(nm * nm * sizeof *S), *v = malloc(nm * sizeof *v);
  assert_non_null(X);
  assert_non_null(S);
  assert_non_null(v);
  assert_int_equal(wvbi_core_dft_r2c(N, nm, qdd, N, X, 2 * nh, NULL), 0);
  memset(out, 0, nl * nn * 4 * sizeof *out);
  const double df = 1.0 / ((double)N * dt);
  for (int band = -10; band <= 19; band++) {
    const double fc = pow(10.0, band / 10.0), lo = fc * pow(2.0, -1.0 / 6.0), hi = fc * pow(2.0, 1.0 / 6.0);
    if (lo >= 0.5 / dt) break;
    size_t f0 = (size_t)ceil(lo / df), f1 = f0;
    if (f0 == 0) f0 = f1 = 1;
    while (f1 < nh && (double)f1 * df < hi) f1++;
    if (f1 <= f0) continue;
    for (size_t j = 0; j < nm; j++)
      for (size_t k = 0; k < nm; k++) {
        double s = 0.0;
        for (size_t f = f0; f < f1; f++) {
          const double *xj = X + j * 2 * nh + 2 * f, *xk = X + k * 2 * nh + 2 * f;
          s += xj[0] * xk[0] + xj[1] * xk[1];
        }
        S[j + k * nm] = 2.0 * s / ((double)N * (double)N);
      }
    double bv, bl;
    ref_curve_at(cv, fc, &bv, &bl);
    for (size_t l = 0; l < nl; l++)
      for (size_t i = 0; i < nn; i++) {
        double ms[2]; /* lateral, vertical */
        for (int c = 0; c < 2; c++) {
          for (size_t j = 0; j < nm; j++) {
            const double *ph = m->phi + (j * nn + i) * 3;
            v[j] = c == 0 ? ph[0] : ph[1] + line_e[l] * ph[2];
          }
          double s = 0.0;
          for (size_t j = 0; j < nm; j++)
            for (size_t k = 0; k < nm; k++) s += v[j] * S[j + k * nm] * v[k];
          ms[c] = sqrt(fmax(s, 0.0));
        }
        const double r[4] = {ms[0] / (factor[1] * bl), ms[1] / (factor[1] * bv), ms[0] / (factor[0] * bl),
                             ms[1] / (factor[0] * bv)};
        double *o = out + (l * nn + i) * 4;
        for (int k = 0; k < 4; k++) o[k] = fmax(o[k], r[k]);
      }
  }
  free(X);
  free(S);
  free(v);
}

/* wvbi_assess_deck on random modal histories (modes of amplitudes over four
 * decades, random shapes with e alpha ~ h, four lines) against ref_deck within
 * 1e-10 relative at every point and ratio: with flat admissible values (the
 * many-bin bands dominate: the path through S), and with the admissible value
 * of one band made tiny so that it decides every maximum: the 0.1 Hz band of
 * one bin, the 0.40 Hz band of 5 bins (w = 10 < 12 modes: Y = V Xb^T) and the
 * 0.50 Hz band of 7 (w = 14: through S), either side of the crossover. */
static void test_deck_against_reference(void **state) {
  (void)state;
  const size_t nn = 15, nm = 12, N = 6000, nl = 4;
  const double dt = 0.01, line_e[4] = {0.0, 18.5, -18.5, 7.3}, factor[2] = {60.0, 180.0};
  wvbi_modes *m = wvbi_bridge_modes_alloc(nn, nm);
  uint64_t seed = 0x9e3779b97f4a7c15u;
  for (size_t i = 0; i < nn; i++) m->x[i] = 12.5 * (double)i;
  for (size_t j = 0; j < nm; j++) {
    m->freq_hz[j] = 0.2 * (double)(j + 1);
    for (size_t i = 0; i < nn; i++) {
      double *ph = m->phi + (j * nn + i) * 3;
      ph[0] = 1e-4 * uniform(&seed);
      ph[1] = 3e-4 * uniform(&seed);
      ph[2] = 2e-5 * uniform(&seed);
    }
  }
  double *qdd = malloc(nm * N * sizeof *qdd), *step = malloc(nm * sizeof *step);
  assert_non_null(qdd);
  assert_non_null(step);
  double amp[12];
  for (size_t j = 0; j < nm; j++) amp[j] = pow(10.0, 4.0 * (uniform(&seed) + 0.5));
  for (size_t i = 0; i < N; i++)
    for (size_t j = 0; j < nm; j++) /* noise and a modal tone */
      qdd[j * N + i] = amp[j] * (uniform(&seed) + 0.3 * sin(2 * M_PI * m->freq_hz[j] * (double)i * dt));
  wvbi_ped_curves flat = {.n = 1, .fc = {1.0}, .vertical = {0.02}, .lateral = {0.01}};
  wvbi_assess_config ac = {.friction = 0.9,
                           .a_adm = 1.2,
                           .dt = dt,
                           .max_vehicles = 1,
                           .max_steps = N,
                           .modes = m,
                           .curves = &flat,
                           .factor = {factor[0], factor[1]},
                           .n_lines = nl};
  memcpy(ac.line_e, line_e, sizeof line_e);
  wvbi_assess *as = NULL;
  assert_int_equal(wvbi_assess_create(&ac, &as, NULL), 0);
  for (size_t i = 0; i < N; i++) {
    for (size_t j = 0; j < nm; j++) step[j] = qdd[j * N + i];
    wvbi_assess_deck_record(as, step);
  }
  wvbi_assess_deck_record(as, step); /* the record is full: ignored */
  const int isolated[] = {99, -10, -4, -3};
  double *out = malloc(nl * nn * 4 * sizeof *out), *ref = malloc(nl * nn * 4 * sizeof *ref);
  assert_non_null(out);
  assert_non_null(ref);
  for (size_t t = 0; t < sizeof isolated / sizeof isolated[0]; t++) {
    wvbi_ped_curves cv = flat;
    if (isolated[t] != 99) { /* every band centre, the isolated band 10^6 times stricter */
      cv.n = 30;
      for (int b = -10; b < 20; b++) {
        cv.fc[b + 10] = pow(10.0, b / 10.0);
        cv.vertical[b + 10] = b == isolated[t] ? 2e-8 : 0.02;
        cv.lateral[b + 10] = b == isolated[t] ? 1e-8 : 0.01;
      }
    }
    wvbi_assess_free(as); /* a fresh assessment with these curves, the same record */
    ac.curves = &cv;
    assert_int_equal(wvbi_assess_create(&ac, &as, NULL), 0);
    for (size_t i = 0; i < N; i++) {
      for (size_t j = 0; j < nm; j++) step[j] = qdd[j * N + i];
      wvbi_assess_deck_record(as, step);
    }
    assert_int_equal(wvbi_assess_deck(as, out, NULL), 0);
    ref_deck(m, qdd, N, dt, &cv, factor, nl, line_e, ref);
    size_t worst = 0;
    for (size_t k = 0; k < nl * nn * 4; k++) {
      assert_true(ref[k] > 0);
      if (fabs(out[k] / ref[k] - 1.0) > fabs(out[worst] / ref[worst] - 1.0)) worst = k;
    }
    print_message("deck, isolated band %d: largest relative difference %.2e\n", isolated[t],
                  fabs(out[worst] / ref[worst] - 1.0));
    assert_rel(out[worst], ref[worst], 1e-10);
  }
  wvbi_assess_free(as);
  wvbi_bridge_modes_free(m);
  free(qdd);
  free(step);
  free(out);
  free(ref);
}

/* Trips kept in the order on_vehicle gets them, and whether each came
 * during its own exit (on_exit of its vehicle running). */
typedef struct trips {
  wvbi_vehicle_result r[16]; /* their strings copied into model[] and vclass[], the pointers cleared */
  char model[16][32], vclass[16][16];
  size_t n;
  long exiting; /* the id of the vehicle whose on_exit runs, or -1 */
  int at_own_exit[16];
} trips;

static int keep_trip(void *ctx, const wvbi_vehicle_result *r) {
  trips *t = ctx;
  if (t->n == 16) return 1;
  t->at_own_exit[t->n] = t->exiting == r->id;
  snprintf(t->model[t->n], sizeof t->model[0], "%s", r->model);
  snprintf(t->vclass[t->n], sizeof t->vclass[0], "%s", r->vclass);
  t->r[t->n] = *r;
  t->r[t->n].name = t->r[t->n].model = t->r[t->n].vclass = NULL; /* the engine's and the test's, gone after it */
  t->n++;
  return 0;
}

/* Ten trucks of different trip lengths through three slots, on a wind record
 * with turbulence: the slots' records go from trip to trip. */
static void drive_trips(wvbi_assess *as, trips *out) {
  static wvbi_vehicle_model tr; /* outlives the call: the deferred trips name it at the flush */
  assert_int_equal(wvbi_vehicle_model_load("truck12", &tr, NULL), 0);
  wvbi_wind_record w = {.U = 25.0, .dt = 0.01, .n_points = 2, .n_steps = 4000};
  double xs[2] = {-1000, 5000};
  w.x = xs;
  w.turb = malloc(3 * 2 * 4000 * sizeof(float));
  uint64_t seed = 7;
  for (size_t i = 0; i < 3 * 2 * 4000; i++) w.turb[i] = (float)(3.0 * uniform(&seed));
  wvbi_engine_config cfg = {.wind = &w, .dt = 0.01, .rho = 1.25, .max_vehicles = 3};
  wvbi_engine *e = NULL;
  assert_int_equal(wvbi_engine_create(&cfg, &e, NULL), 0);
  wvbi_engine_init(e, 0.0, NULL, NULL);
  wvbi_traffic_observer o = wvbi_assess_observer(as);
  long slot[3] = {-1, -1, -1};
  int left[3] = {0};
  const double V = 90 / 3.6;
  int next = 0;
  for (int s = 1; s <= 3000 && (next < 10 || slot[0] >= 0 || slot[1] >= 0 || slot[2] >= 0); s++) {
    for (int k = 0; k < 3; k++) {
      if (slot[k] < 0 && next < 10 && s % 37 == 0) { /* a new trip of 150 + 40 next steps */
        slot[k] = wvbi_engine_add_vehicle(e, &tr, next, 12.125, +1, 0.0, V, NULL);
        assert_true(slot[k] >= 0);
        wvbi_traffic_vehicle tv = {
            .id = next, .model = "truck12", .vclass = "truck", .direction = 1, .e = 12.125, .speed = V};
        assert_int_equal(o.on_enter(o.ctx, e, slot[k], &tv), 0);
        left[k] = 150 + 40 * next++;
      } else if (slot[k] >= 0 && --left[k] == 0) {
        out->exiting = wvbi_engine_vehicle_at(e, slot[k])->id;
        assert_int_equal(o.on_exit(o.ctx, e, slot[k], 0), 0);
        /* every other exit, time for its task to finish: its records pass to
         * the slot's next truck (the others' are still in their tasks then) */
        if (out->exiting % 2 == 0) nanosleep(&(struct timespec){0, 30000000}, NULL);
        out->exiting = -1;
        wvbi_engine_remove_vehicle(e, slot[k]);
        slot[k] = -1;
      } else if (slot[k] >= 0) {
        const wvbi_engine_vehicle *v = wvbi_engine_vehicle_at(e, slot[k]);
        wvbi_engine_move_vehicle(e, slot[k], v->x + V * 0.01, V, 12.125);
      }
    }
    assert_int_equal(wvbi_engine_step(e, NULL), 0);
    assert_int_equal(o.on_step(o.ctx, e), 0);
  }
  wvbi_engine_free(e);
  free(w.turb);
}

static void test_deferred_trips(void **state) {
  (void)state;
  trips inline_t = {.exiting = -1}, task_t = {.exiting = -1};
  wvbi_assess_config ac = {.friction = 0.9, .a_adm = 1.2, .dt = 0.01, .max_vehicles = 3, .on_vehicle = keep_trip};
  wvbi_assess *as = NULL;
  ac.ctx = &inline_t;
  assert_int_equal(wvbi_assess_create(&ac, &as, NULL), 0);
  drive_trips(as, &inline_t);
  wvbi_assess_free(as);
  ac.ctx = &task_t;
  assert_int_equal(wvbi_assess_create(&ac, &as, NULL), 0);
  int team = 1;
#ifdef _OPENMP
#pragma omp parallel num_threads(2)
#pragma omp master
  {
    team = omp_get_num_threads();
    assert_int_equal(wvbi_assess_defer(as), 0);
    drive_trips(as, &task_t);
    assert_int_equal(wvbi_assess_flush(as), 0);
  }
#else
  drive_trips(as, &task_t);
#endif
  wvbi_assess_free(as);
  assert_int_equal(inline_t.n, 10);
  assert_int_equal(task_t.n, 10);
  size_t own = 0;
  for (size_t i = 0; i < 10; i++) {
    /* inline at its exit; deferred in exit order, bit for bit */
    assert_true(inline_t.at_own_exit[i]);
    own += (size_t)task_t.at_own_exit[i];
    assert_true(inline_t.r[i].eta_comfort_driver > 0);
    assert_memory_equal(&inline_t.r[i], &task_t.r[i], sizeof inline_t.r[i]);
    assert_string_equal(inline_t.model[i], "truck12");
    assert_string_equal(task_t.model[i], "truck12");
    assert_string_equal(task_t.vclass[i], "truck");
  }
  print_message("deferred comfort: %d threads, %zu of 10 trips passed on during their own exit\n", team, own);
  /* with a second thread a trip's task is queued at its exit and done by the
   * time a later step or exit passes it on: a trip passed on during its own
   * exit would have been assessed there (whatever the speed of either thread) */
  if (team == 2) assert_true(own < 10);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_weighted_sinusoid),  cmocka_unit_test(test_weighting_table),
      cmocka_unit_test(test_weighted_workspace), cmocka_unit_test(test_weighted_pair),
      cmocka_unit_test(test_accident_ratios),    cmocka_unit_test(test_truck_windward_lift_ratios),
      cmocka_unit_test(test_deck_from_modes),    cmocka_unit_test(test_deck_against_reference),
      cmocka_unit_test(test_deferred_trips),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
