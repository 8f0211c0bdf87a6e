/* Coupled dynamics against closed forms (issue "Stage 2", validations 1-6):
 * moving force on a simply supported beam, quarter car on a sinusoidal road,
 * truck at rest, truck in a steady crosswind, energy of free vibration, truck
 * frequencies against the paper's Table 1; unilateral contact (issue 16,
 * item 4): lift-off of a quarter car and a truck corner on a harmonic road at
 * the threshold of the linear frequency response, a truck tipping over with
 * its windward wheels off the road. */
#include <complex.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "test_util.h"
#include "wvbi/engine.h"

#define LB 47.3
#define MB 2385.7
#define EIB 3.917e9

/* Mass-normalised vertical modes of a simply supported beam, as an FE export would give them. */
static wvbi_modes *ss_beam_modes(size_t nmodes, size_t nodes) {
  wvbi_modes *m = wvbi_bridge_modes_alloc(nodes, nmodes);
  for (size_t i = 0; i < nodes; i++) m->x[i] = LB * (double)i / (double)(nodes - 1);
  for (size_t j = 0; j < nmodes; j++) {
    const double k = (double)(j + 1) * M_PI / LB;
    m->freq_hz[j] = k * k * sqrt(EIB / MB) / (2 * M_PI);
    m->damping[j] = 0.0;
    m->kind[j] = WVBI_MODE_VERTICAL;
    for (size_t i = 0; i < nodes; i++) m->phi[(j * nodes + i) * 3 + 1] = sqrt(2.0 / (MB * LB)) * sin(k * m->x[i]);
  }
  return m;
}

static void test_moving_force_beam(void **state) {
  (void)state;
  wvbi_modes *m = ss_beam_modes(5, 401);
  wvbi_vehicle_model force;
  assert_int_equal(wvbi_vehicle_model_load("moving_force", &force, NULL), 0);
  const double P = force.contact[0].static_load, v = 25.3, dt = 0.002;
  wvbi_engine_config cfg = {.modes = m, .dt = dt};
  wvbi_engine *e = NULL;
  assert_int_equal(wvbi_engine_create(&cfg, &e, NULL), 0);
  wvbi_engine_init(e, 0.0, NULL, NULL);
  long slot = wvbi_engine_add_vehicle(e, &force, 1, 0.0, +1, 0.0, v, NULL);
  assert_true(slot >= 0);
  double peak = 0, worst = 0, hmid[5];
  const size_t steps = (size_t)(LB / v / dt);
  for (size_t s = 1; s <= steps; s++) {
    const double t = (double)s * dt;
    wvbi_engine_move_vehicle(e, slot, v * t, v, 0.0);
    assert_int_equal(wvbi_engine_step(e, NULL), 0);
    /* closed-form modal series: q_j'' + w_j^2 q_j = -P phi_j(v t), from rest */
    double exact = 0, sim = 0;
    wvbi_bridge_modes_shape_at(m, LB / 2, NULL, hmid, NULL);
    for (size_t j = 0; j < 5; j++) {
      const double w = 2 * M_PI * m->freq_hz[j], W = (double)(j + 1) * M_PI * v / LB, a = sqrt(2.0 / (MB * LB));
      const double qj = -P * a / (w * w - W * W) * (sin(W * t) - W / w * sin(w * t));
      exact += hmid[j] * qj;
      sim += hmid[j] * wvbi_engine_bridge_q(e)[j];
    }
    peak = fmax(peak, fabs(exact));
    worst = fmax(worst, fabs(sim - exact));
  }
  print_message("moving force: peak midspan deflection %.4g m, worst error %.3f %% of the peak\n", peak,
                100 * worst / peak);
  assert_true(worst < 0.01 * peak);
  wvbi_engine_free(e);
  wvbi_bridge_modes_free(m);
}

/* A one-line surface r = A sin(2 pi x / lambda) on [x0, x1]. */
static wvbi_surface *sine_road(double A, double lambda, double x0, double x1, wvbi_surface_spec *sp) {
  memset(sp, 0, sizeof *sp);
  sp->n_lines = 1;
  sp->lines = calloc(1, sizeof *sp->lines);
  wvbi_surface *s = calloc(1, sizeof *s);
  s->n_lines = 1;
  s->dr = 0.01;
  s->x0 = x0;
  s->n_points = (size_t)((x1 - x0) / s->dr) + 1;
  s->r = malloc(s->n_points * sizeof *s->r);
  for (size_t i = 0; i < s->n_points; i++) s->r[i] = (float)(A * sin(2 * M_PI * (x0 + (double)i * s->dr) / lambda));
  return s;
}

static void test_quarter_car_sine(void **state) {
  (void)state;
  wvbi_vehicle_model qc;
  assert_int_equal(wvbi_vehicle_model_load("quarter_car", &qc, NULL), 0);
  const double A = 0.005, lambda = 7.3, V = 15.0, dt = 0.01;
  wvbi_surface_spec sp;
  wvbi_surface *road = sine_road(A, lambda, -10, 700, &sp);
  wvbi_engine_config cfg = {.surface = road, .surface_spec = &sp, .dt = dt};
  wvbi_engine *e = NULL;
  assert_int_equal(wvbi_engine_create(&cfg, &e, NULL), 0);
  wvbi_engine_init(e, 0.0, NULL, NULL);
  long slot = wvbi_engine_add_vehicle(e, &qc, 7, 0.0, +1, 0.0, V, NULL);
  double amp = 0;
  for (int s = 1; s <= 4000; s++) {
    wvbi_engine_move_vehicle(e, slot, V * s * dt, V, 0.0);
    assert_int_equal(wvbi_engine_step(e, NULL), 0);
    if (s > 3000) amp = fmax(amp, fabs(wvbi_engine_vehicle_at(e, slot)->q[0]));
  }
  const double m = qc.M[0], k = qc.K[0], c = qc.C[0], w = 2 * M_PI * V / lambda;
  const double H = sqrt((k * k + c * c * w * w) / ((k - m * w * w) * (k - m * w * w) + c * c * w * w));
  print_message("quarter car: amplitude %.5g m, analytic %.5g m (%+.2f %%)\n", amp, A * H, 100 * (amp / (A * H) - 1));
  assert_rel(amp, A * H, 0.01);
  wvbi_engine_free(e);
  wvbi_pavement_surface_free(road);
  wvbi_pavement_spec_free(&sp);
}

/* ---- unilateral contact: a quarter car hopping on a harmonic road ---------- */

/* r = A w(x) sin(2 pi x / lambda) on [0, x1], w a cosine ramp from 0 to 1
 * over [0, ramp]: the vehicle enters from rest in static equilibrium and the
 * slow ramp leaves no transient worth the name (a transient could lift the
 * wheel below the steady-state threshold). */
static wvbi_surface *ramped_sine_road(double A, double lambda, double ramp, double x1, wvbi_surface_spec *sp) {
  memset(sp, 0, sizeof *sp);
  sp->n_lines = 1;
  sp->lines = calloc(1, sizeof *sp->lines);
  wvbi_surface *s = calloc(1, sizeof *s);
  s->n_lines = 1;
  s->dr = 0.01;
  s->x0 = -10.0;
  s->n_points = (size_t)((x1 - s->x0) / s->dr) + 1;
  s->r = malloc(s->n_points * sizeof *s->r);
  for (size_t i = 0; i < s->n_points; i++) {
    const double x = s->x0 + (double)i * s->dr;
    const double w = x <= 0 ? 0.0 : x >= ramp ? 1.0 : 0.5 - 0.5 * cos(M_PI * x / ramp);
    s->r[i] = (float)(A * w * sin(2 * M_PI * x / lambda));
  }
  return s;
}

/* The 2-DOF quarter car of the truck's rear windward corner (Table 2): body
 * 4480 kg x 3/8 / 2 = 840 kg on the rear suspension (399 kN/m, 5.18 kN s/m),
 * wheel 710 kg on the tyre (351 kN/m, 0.8 kN s/m). DOFs body z, wheel z. */
static void truck_corner(wvbi_vehicle_model *m) {
  memset(m, 0, sizeof *m);
  snprintf(m->name, sizeof m->name, "truck-corner");
  const double ms = 840, mu = 710, ks = 399e3, cs = 5.18e3, kt = 351e3, ct = 800;
  m->n_dof = 2;
  m->M[0] = ms;
  m->M[3] = mu;
  m->K[0] = ks;
  m->K[1] = m->K[2] = -ks;
  m->K[3] = ks + kt;
  m->C[0] = cs;
  m->C[1] = m->C[2] = -cs;
  m->C[3] = cs + ct;
  m->n_contacts = 1;
  m->contact[0] = (wvbi_contact_def){0.0, 0.0, 1, 1, kt, ct, -1, 0.0, 0.0, (ms + mu) * WVBI_G};
  m->mass = ms + mu;
  m->dof_y = m->dof_roll = m->dof_pitch = -1;
  m->dof_z = 0;
}

/* Linear steady state (closed form): [K - w^2 M + i w C] Z = (k_t + i w c_t) A e_wheel,
 * dynamic tyre load amplitude |(k_t + i w c_t)(1 - Z_w / A)| A. Returns it per
 * unit A [N/m]. */
static double tyre_load_per_amplitude(const wvbi_vehicle_model *m, double w) {
  const size_t n = m->n_dof;
  const int d = m->contact[0].dof_z;
  const double complex b = m->contact[0].k_z + I * w * m->contact[0].c_z;
  double complex Zw;
  if (n == 1) {
    Zw = b / (m->K[0] - w * w * m->M[0] + I * w * m->C[0]);
  } else { /* 2 x 2 by Cramer */
    const double complex a11 = m->K[0] - w * w * m->M[0] + I * w * m->C[0], a12 = m->K[2] + I * w * m->C[2];
    const double complex a22 = m->K[3] - w * w * m->M[3] + I * w * m->C[3];
    Zw = a11 * b / (a11 * a22 - a12 * a12);
    assert_int_equal(d, 1);
  }
  return cabs(b * (1.0 - Zw));
}

typedef struct hop_stats {
  double amp;              /* steady state: (max - min) / 2 of F_z [N] */
  double fz_min;           /* smallest F_z of the whole run [N] */
  int lost;                /* the engine's lost_contact */
  int landings;            /* in the window */
  double gap_min, gap_max; /* shortest and longest time between landings in the window [s] */
  double flight_err;       /* worst |sum_i (M qdd)_i + W| / W at the end of a step off the road */
  double t_off;            /* time off the road in the window [s] */
  double f_landing;        /* largest F_z at the end of a landing step [N] */
} hop_stats;

/* Drives m at V over the ramped road; the window is 40 forcing periods after
 * the ramp (10 wavelengths) and 6 s of settling. */
static void hop_run(const wvbi_vehicle_model *m, double A, double lambda, double V, double dt, hop_stats *h) {
  const double ramp = 10 * lambda, T = lambda / V, t0 = ramp / V + 6.0, t1 = t0 + 40 * T;
  wvbi_surface_spec sp;
  wvbi_surface *road = ramped_sine_road(A, lambda, ramp, V * (t1 + 1.0), &sp);
  wvbi_engine_config cfg = {.surface = road, .surface_spec = &sp, .dt = dt};
  wvbi_engine *e = NULL;
  assert_int_equal(wvbi_engine_create(&cfg, &e, NULL), 0);
  wvbi_engine_init(e, 0.0, NULL, NULL);
  long slot = wvbi_engine_add_vehicle(e, m, 7, 0.0, +1, 0.0, V, NULL);
  assert_true(slot >= 0);
  const double W = m->contact[0].static_load;
  double fz_hi = -1e300, fz_lo = 1e300, last_landing = -1.0;
  memset(h, 0, sizeof *h);
  h->fz_min = 1e300;
  h->gap_min = 1e300;
  unsigned was = 0;
  for (long s = 1; (double)s * dt <= t1; s++) {
    const double t = (double)s * dt;
    wvbi_engine_move_vehicle(e, slot, V * t, V, 0.0);
    assert_int_equal(wvbi_engine_step(e, NULL), 0);
    const wvbi_engine_vehicle *v = wvbi_engine_vehicle_at(e, slot);
    const double fz = v->Fz[0];
    h->fz_min = fmin(h->fz_min, fz);
    if (v->lifted) {
      assert_true(fz == 0.0);
      double sum = W;
      for (size_t i = 0; i < m->n_dof; i++) sum += m->M[i + i * m->n_dof] * v->qdd[i];
      h->flight_err = fmax(h->flight_err, fabs(sum) / W);
    }
    if (t >= t0) {
      fz_hi = fmax(fz_hi, fz);
      fz_lo = fmin(fz_lo, fz);
      if (v->lifted) h->t_off += dt;
      if (was && !v->lifted) {
        h->f_landing = fmax(h->f_landing, fz);
        if (last_landing >= 0) {
          h->gap_min = fmin(h->gap_min, t - last_landing);
          h->gap_max = fmax(h->gap_max, t - last_landing);
        }
        last_landing = t;
        h->landings++;
      }
    }
    was = v->lifted;
    h->lost = v->lost_contact;
  }
  h->amp = 0.5 * (fz_hi - fz_lo);
  wvbi_engine_free(e);
  wvbi_pavement_surface_free(road);
  wvbi_pavement_spec_free(&sp);
}

/* Lift-off threshold of the linear steady state: A* = W / |(k_t + i w c_t)(1 - Z_w/A)|.
 * At 0.97 A* the wheel stays on the road and the tyre load amplitude is the
 * closed form's; at 1.03 A* it lifts, F_z never goes below 0, off the road
 * the vehicle falls freely (sum M qdd = -W) and it lands once per period.
 * dt = 2 ms: Newmark's period error (w dt)^2 / 12 is below 5e-4 for the
 * forcing and the wheel hop. */
static void hop_check(const wvbi_vehicle_model *m, double f, double lambda, double tol, const char *what) {
  const double V = f * lambda, w = 2 * M_PI * f, dt = 0.002, W = m->contact[0].static_load;
  const double Astar = W / tyre_load_per_amplitude(m, w);
  hop_stats below, above;
  hop_run(m, 0.97 * Astar, lambda, V, dt, &below);
  hop_run(m, 1.03 * Astar, lambda, V, dt, &above);
  print_message("%s at %.3f Hz: threshold A* = %.5f m; 0.97 A*: load amplitude %.1f N, closed form %.1f N "
                "(%+.3f %%), min F_z %.1f N, no lift-off %d; 1.03 A*: min F_z %.3g N, %d landings in 40 "
                "periods (%.4f-%.4f s, period %.4f s), %.1f %% of the time off the road, landing force up to "
                "%.1f N, free fall to %.1e\n",
                what, f, Astar, below.amp, 0.97 * W, 100 * (below.amp / (0.97 * W) - 1), below.fz_min, !below.lost,
                above.fz_min, above.landings, above.gap_min, above.gap_max, 1 / f, 100 * above.t_off / (40 / f),
                above.f_landing, above.flight_err);
  /* just below: on the road throughout, the linear response */
  assert_false(below.lost);
  assert_true(below.fz_min > 0);
  assert_rel(below.amp, 0.97 * W, tol);
  /* just above: lifts, never pulls, lands again every period */
  assert_true(above.lost);
  assert_true(above.fz_min >= 0.0);
  assert_true(above.landings >= 39 && above.landings <= 41);
  assert_true(fabs(above.gap_min - 1 / f) <= 2 * dt && fabs(above.gap_max - 1 / f) <= 2 * dt);
  assert_true(above.flight_err < 1e-9);
  /* a landing starts the tyre from (nearly) no deflection: k_t delta + c_t delta'
   * with delta below one step's approach, no impact from a stretched spring */
  assert_true(above.f_landing < 0.1 * W);
}

static void test_quarter_car_liftoff(void **state) {
  (void)state;
  wvbi_vehicle_model qc;
  assert_int_equal(wvbi_vehicle_model_load("quarter_car", &qc, NULL), 0);
  hop_check(&qc, 2.385, 7.3, 0.005, "quarter car (1 DOF)");
}

static void test_truck_corner_liftoff(void **state) {
  (void)state;
  wvbi_vehicle_model m;
  truck_corner(&m);
  hop_check(&m, 6.385, 4.1, 0.005, "truck corner (2 DOF)");
}

static void test_truck_at_rest(void **state) {
  (void)state;
  wvbi_vehicle_model tr;
  assert_int_equal(wvbi_vehicle_model_load("truck12", &tr, NULL), 0);
  double sum = 0, front = 0;
  for (int c = 0; c < 4; c++) {
    sum += tr.contact[c].static_load;
    if (tr.contact[c].xi > 0) front += tr.contact[c].static_load;
  }
  assert_near(sum, 7500 * WVBI_G, 1e-9);
  assert_near(front, (4480.0 * 5 / 8 + 2 * 800) * WVBI_G, 1e-9); /* lever arms 3 m / 5 m */
  wvbi_engine_config cfg = {.dt = 0.01};
  wvbi_engine *e = NULL;
  assert_int_equal(wvbi_engine_create(&cfg, &e, NULL), 0);
  wvbi_engine_init(e, 0.0, NULL, NULL);
  long slot = wvbi_engine_add_vehicle(e, &tr, 1, -12.125, -1, 100.0, 0.0, NULL);
  for (int s = 0; s < 200; s++) assert_int_equal(wvbi_engine_step(e, NULL), 0);
  const wvbi_engine_vehicle *v = wvbi_engine_vehicle_at(e, slot);
  for (int c = 0; c < 4; c++) assert_near(v->Fz[c], tr.contact[c].static_load, 1e-6);
  wvbi_engine_free(e);
}

static void test_truck_steady_crosswind(void **state) {
  (void)state;
  wvbi_vehicle_model tr;
  assert_int_equal(wvbi_vehicle_model_load("truck12", &tr, NULL), 0);
  /* Steady wind U = 20 m/s, no turbulence, over a long rigid road. */
  wvbi_wind_record w = {.U = 20.0, .dt = 0.01, .n_points = 2, .n_steps = 100};
  double xs[2] = {-1000, 5000};
  w.x = xs;
  w.turb = calloc(3 * 2 * 100, sizeof(float));
  const double V = 110 / 3.6;
  wvbi_engine_config cfg = {.wind = &w, .dt = 0.01, .rho = 1.25};
  wvbi_engine *e = NULL;
  assert_int_equal(wvbi_engine_create(&cfg, &e, NULL), 0);
  wvbi_engine_init(e, 0.0, NULL, NULL);
  long slot = wvbi_engine_add_vehicle(e, &tr, 1, 12.125, +1, 0.0, V, NULL);
  for (int s = 1; s <= 500; s++) {
    wvbi_engine_move_vehicle(e, slot, V * s * 0.01, V, 12.125);
    assert_int_equal(wvbi_engine_step(e, NULL), 0);
  }
  const wvbi_engine_vehicle *v = wvbi_engine_vehicle_at(e, slot);
  /* By hand: F_S, lift F_L, overturning moment about the centroid
   * M = h1 F_S + q A h_ref C_R shared by the wheel lines at +-b. */
  const double head = V, vr2 = 20.0 * 20.0 + head * head, psi = atan2(20.0, head);
  double cf[6];
  wvbi_vehicle_aero_coefficients(&tr.aero, psi, cf);
  const double q = 0.5 * 1.25 * vr2 * tr.area;
  const double FS = q * cf[WVBI_AERO_S], FL = q * cf[WVBI_AERO_L], MR = q * tr.ref_height * cf[WVBI_AERO_R];
  assert_rel(v->side_force, 36.9e3, 0.005); /* the paper's datum */
  const double h1 = 0.75, b = 1.1, W = 7500 * WVBI_G;
  const double Mover = h1 * FS + MR;
  double fy = 0, lee = 0, win = 0;
  for (int c = 0; c < 4; c++) {
    fy += v->Fy[c];
    assert_rel(v->Fy[c], -FS / 4, 0.005);
    if (tr.contact[c].leeward)
      lee += v->Fz[c];
    else
      win += v->Fz[c];
  }
  assert_rel(fy, -FS, 0.005);
  assert_rel(lee, W / 2 - FL / 2 + Mover / (2 * b), 0.005);
  assert_rel(win, W / 2 - FL / 2 - Mover / (2 * b), 0.005);
  print_message("steady crosswind: side force %.1f N, leeward %.1f N, windward %.1f N, LTR %.4f\n", v->side_force, lee,
                win, (lee - win) / (lee + win));
  wvbi_engine_free(e);
  free(w.turb);
}

/* A steady crosswind that lifts the windward wheels (U = 40 m/s, V = 110
 * km/h, rigid flat road; the bilateral model's windward line load would be
 * tensile). With a whole side off the road the linear vehicle has no
 * restoring roll stiffness about the other side: the wind's moment exceeds
 * what the windward static loads restore and the truck keeps rolling over
 * (docs/model.md, "Wheel contact"). Checked at every step: the windward
 * wheels stay off the road with F_z = F_y = 0, no F_z is negative, the roll
 * towards leeward grows (after the entry transient), and Newton's law for the whole vehicle holds (the
 * suspension forces are internal): sum m z'' = sum F_z - W + F_L and
 * sum m y'' = sum F_y + F_S, to round-off. */
static void test_truck_windward_lift(void **state) {
  (void)state;
  wvbi_vehicle_model tr;
  assert_int_equal(wvbi_vehicle_model_load("truck12", &tr, NULL), 0);
  wvbi_wind_record w = {.U = 40.0, .dt = 0.01, .n_points = 2, .n_steps = 100};
  double xs[2] = {-1000, 5000};
  w.x = xs;
  w.turb = calloc(3 * 2 * 100, sizeof(float));
  const double V = 110 / 3.6, W = 7500 * WVBI_G;
  double cf[6];
  wvbi_vehicle_aero_coefficients(&tr.aero, atan2(40.0, V), cf);
  const double q = 0.5 * 1.25 * (40.0 * 40.0 + V * V) * tr.area;
  const double FS = q * cf[WVBI_AERO_S], FL = q * cf[WVBI_AERO_L], MR = q * tr.ref_height * cf[WVBI_AERO_R];
  /* the bilateral windward line load (test_truck_steady_crosswind) would be tensile */
  assert_true(W / 2 - FL / 2 - (0.75 * FS + MR) / (2 * 1.1) < 0);
  wvbi_engine_config cfg = {.wind = &w, .dt = 0.01, .rho = 1.25};
  wvbi_engine *e = NULL;
  assert_int_equal(wvbi_engine_create(&cfg, &e, NULL), 0);
  wvbi_engine_init(e, 0.0, NULL, NULL);
  long slot = wvbi_engine_add_vehicle(e, &tr, 1, 12.125, +1, 0.0, V, NULL);
  unsigned windward = 0;
  for (int c = 0; c < 4; c++)
    if (!tr.contact[c].leeward) windward |= 1u << c;
  double worst_z = 0, worst_y = 0, roll_prev = 0, fz_min = 1e300;
  int rolls_on = 1;
  const size_t n = tr.n_dof;
  for (int s = 1; s <= 300; s++) {
    wvbi_engine_move_vehicle(e, slot, V * s * 0.01, V, 12.125);
    assert_int_equal(wvbi_engine_step(e, NULL), 0);
    const wvbi_engine_vehicle *v = wvbi_engine_vehicle_at(e, slot);
    double mz = 0, my = 0, fz = 0, fy = 0;
    for (int c = 0; c < 4; c++) {
      const wvbi_contact_def *cd = &tr.contact[c];
      fz += v->Fz[c];
      fy += v->Fy[c];
      fz_min = fmin(fz_min, v->Fz[c]);
      mz += tr.M[cd->dof_z + cd->dof_z * n] * v->qdd[cd->dof_z];
      my += tr.M[cd->dof_y + cd->dof_y * n] * v->qdd[cd->dof_y];
      if (windward >> c & 1u) assert_true(v->Fz[c] == 0.0 && v->Fy[c] == 0.0);
    }
    mz += tr.M[tr.dof_z + tr.dof_z * n] * v->qdd[tr.dof_z];
    my += tr.M[tr.dof_y + tr.dof_y * n] * v->qdd[tr.dof_y];
    worst_z = fmax(worst_z, fabs(mz - (fz - W + FL)) / W);
    worst_y = fmax(worst_y, fabs(my - (fy + FS)) / W);
    assert_int_equal(v->lifted, windward);
    const double roll = v->q[tr.dof_roll];            /* leeward side down: roll < 0 */
    if (s > 100 && !(roll < roll_prev)) rolls_on = 0; /* after the entry transient: rolling over */
    roll_prev = roll;
  }
  const wvbi_engine_vehicle *v = wvbi_engine_vehicle_at(e, slot);
  print_message("windward lift: U = 40 m/s, wheels off the road 0x%x (windward 0x%x) from the first step, "
                "roll %.3f rad after 3 s and growing, smallest F_z %.3g N, Newton's law to %.1e (vertical), "
                "%.1e (lateral) of W\n",
                v->lifted, windward, roll_prev, fz_min, worst_z, worst_y);
  assert_true(v->lost_contact);
  assert_true(fz_min >= 0.0);
  assert_true(rolls_on && roll_prev < -1.0);
  assert_true(worst_z < 1e-9 && worst_y < 1e-9);
  wvbi_engine_free(e);
  free(w.turb);
}

/* Undamped bridge, no wind, no vehicles: average-acceleration Newmark conserves energy. */
static void test_energy_conservation(void **state) {
  (void)state;
  wvbi_modes *m = ss_beam_modes(6, 51);
  wvbi_engine_config cfg = {.modes = m, .dt = 0.01};
  wvbi_engine *e = NULL;
  assert_int_equal(wvbi_engine_create(&cfg, &e, NULL), 0);
  double qd0[6] = {0.013, -0.0071, 0.0029, 0.0011, -0.0017, 0.0023};
  wvbi_engine_init(e, 0.0, NULL, qd0);
  double E0 = 0;
  for (int j = 0; j < 6; j++) E0 += 0.5 * qd0[j] * qd0[j];
  double worst = 0;
  for (int s = 0; s < 5000; s++) {
    assert_int_equal(wvbi_engine_step(e, NULL), 0);
    double E = 0;
    for (int j = 0; j < 6; j++) {
      const double w = 2 * M_PI * m->freq_hz[j], q = wvbi_engine_bridge_q(e)[j], qd = wvbi_engine_bridge_qd(e)[j];
      E += 0.5 * (qd * qd + w * w * q * q);
    }
    worst = fmax(worst, fabs(E / E0 - 1));
  }
  print_message("energy drift over 5000 steps: %.2e\n", worst);
  assert_true(worst < 1e-9);
  wvbi_engine_free(e);
  wvbi_bridge_modes_free(m);
}

/* truck12 over a light simply supported beam (5 modes, the truck 7 % of the
 * beam's mass, the beam set swinging): what the coupling tolerance bounds.
 * tol bounds the a-posteriori estimate of each step's error of the bridge's
 * modal state, |q - q*|_inf <= tol |q|_inf; over N steps of the
 * non-dissipative Newmark scheme these local errors add up to at most about
 * N tol. Against a solve converged to tol 1e-14 (max_iter 200) the default
 * tol 1e-10 must keep the bridge's modal state and the truck's tyre forces
 * within 1e-9 relative to their largest values over the 1700 steps of the
 * crossing (measured 5.9e-11 and 3.2e-11; N tol = 1.7e-7), and tol 1e-6 within
 * 1e-5 (measured 2.2e-7: one iteration a step is then enough). The stop rule
 * before this test underestimated the contraction (measured from the first
 * two iterations) and gave 2.2e-7 at tol 1e-10. No step may stop at max_iter;
 * with max_iter 1 steps do, and they are counted. */
typedef struct crossing {
  double *q, *fz;   /* per step: bridge modal state (5), tyre loads (4) */
  double iters;     /* mean iterations per step */
  long unconverged; /* steps stopped at max_iter above tol */
} crossing;

static void truck_crossing(double tol, int max_iter, size_t steps, crossing *out) {
  wvbi_modes *m = ss_beam_modes(5, 201);
  wvbi_vehicle_model tr;
  assert_int_equal(wvbi_vehicle_model_load("truck12", &tr, NULL), 0);
  const double V = 20.0, dt = 0.002;
  wvbi_engine_config cfg = {.modes = m, .dt = dt, .tol = tol, .max_iter = max_iter};
  wvbi_engine *e = NULL;
  assert_int_equal(wvbi_engine_create(&cfg, &e, NULL), 0);
  const double qd0[5] = {2e-3, -1e-3, 5e-4, 2e-4, -1e-4};
  wvbi_engine_init(e, 0.0, NULL, qd0);
  long slot = wvbi_engine_add_vehicle(e, &tr, 1, 0.0, +1, -10.0, V, NULL);
  assert_true(slot >= 0);
  out->q = calloc(steps * 5, sizeof *out->q);
  out->fz = calloc(steps * 4, sizeof *out->fz);
  long it = 0;
  for (size_t s = 0; s < steps; s++) {
    wvbi_engine_move_vehicle(e, slot, -10.0 + V * (double)(s + 1) * dt, V, 0.0);
    assert_int_equal(wvbi_engine_step(e, NULL), 0);
    it += wvbi_engine_last_iterations(e);
    memcpy(out->q + s * 5, wvbi_engine_bridge_q(e), 5 * sizeof *out->q);
    memcpy(out->fz + s * 4, wvbi_engine_vehicle_at(e, slot)->Fz, 4 * sizeof *out->fz);
  }
  out->iters = (double)it / (double)steps;
  out->unconverged = wvbi_engine_unconverged_steps(e, NULL);
  wvbi_engine_free(e);
  wvbi_bridge_modes_free(m);
}

/* Largest difference over the crossing relative to the largest value of a. */
static double crossing_diff(const double *a, const double *b, size_t n) {
  double d = 0, amax = 0;
  for (size_t i = 0; i < n; i++) {
    d = fmax(d, fabs(a[i] - b[i]));
    amax = fmax(amax, fabs(a[i]));
  }
  return d / amax;
}

static void test_coupling_tolerance(void **state) {
  (void)state;
  const size_t steps = 1700; /* 3.4 s: on, over and off the beam */
  crossing ref, def, loose, one;
  truck_crossing(1e-14, 200, steps, &ref);
  truck_crossing(0.0, 0, steps, &def); /* the defaults: WVBI_ENGINE_TOL, WVBI_ENGINE_MAX_ITER */
  truck_crossing(1e-6, 0, steps, &loose);
  truck_crossing(0.0, 1, steps, &one);
  const double dq_def = crossing_diff(ref.q, def.q, steps * 5), df_def = crossing_diff(ref.fz, def.fz, steps * 4);
  const double dq_loose = crossing_diff(ref.q, loose.q, steps * 5),
               df_loose = crossing_diff(ref.fz, loose.fz, steps * 4);
  print_message("coupling: tol 1e-14 %.2f iterations/step; tol 1e-10 %.2f, bridge %.2e, tyres %.2e; tol 1e-6 %.2f, "
                "bridge %.2e, tyres %.2e; max_iter 1: %ld of %zu steps at max_iter\n",
                ref.iters, def.iters, dq_def, df_def, loose.iters, dq_loose, df_loose, one.unconverged, steps);
  assert_int_equal(ref.unconverged, 0);
  assert_int_equal(def.unconverged, 0);
  assert_int_equal(loose.unconverged, 0);
  assert_true(dq_def < 1e-9 && df_def < 1e-9);
  assert_true(dq_loose < 1e-5 && df_loose < 1e-5);
  assert_true(ref.iters > def.iters); /* the reference is converged further */
  assert_true(one.unconverged > 0 && one.unconverged <= (long)steps);
  crossing *all[4] = {&ref, &def, &loose, &one};
  for (int k = 0; k < 4; k++) {
    free(all[k]->q);
    free(all[k]->fz);
  }
}

/* A bridge whose shapes are absurd (10^4 times mass-normalised) throws the
 * truck beyond 1000 g: the analysis stops naming the vehicle and the likely
 * cause, before any non-finite number (the comfort assessment's squares
 * overflowed, and the writer refused a NaN without saying why). */
static void test_absurd_acceleration(void **state) {
  (void)state;
  wvbi_modes *m = ss_beam_modes(5, 201);
  for (size_t i = 0; i < 5 * 201 * 3; i++) m->phi[i] *= 1e4;
  wvbi_vehicle_model tr;
  assert_int_equal(wvbi_vehicle_model_load("truck12", &tr, NULL), 0);
  wvbi_engine_config cfg = {.modes = m, .dt = 0.002};
  wvbi_engine *e = NULL;
  assert_int_equal(wvbi_engine_create(&cfg, &e, NULL), 0);
  wvbi_engine_init(e, 0.0, NULL, NULL);
  long slot = wvbi_engine_add_vehicle(e, &tr, 1, 0.0, +1, 1.0, 20.0, NULL);
  wvbi_error err = {0};
  int rc = 0;
  for (int s = 1; s <= 2000 && !rc; s++) {
    wvbi_engine_move_vehicle(e, slot, 1.0 + 20.0 * s * 0.002, 20.0, 0.0);
    rc = wvbi_engine_step(e, &err);
  }
  print_message("absurd shapes: %s\n", err.msg);
  assert_int_equal(rc, WVBI_ENUMERIC);
  assert_non_null(strstr(err.msg, "vehicle 1 (model truck12) accelerates at"));
  assert_non_null(strstr(err.msg, "beyond 1000 g"));
  wvbi_engine_free(e);
  wvbi_bridge_modes_free(m);
}

/* A deck that runs away (negative damping, -0.2 of critical on its first
 * mode: q grows as exp(0.2 omega t)) stops the analysis when it accelerates
 * beyond WVBI_ENGINE_MAX_DECK_ACC, naming where and when, instead of writing
 * numbers on the way to 6e31. The first mode's midspan acceleration crosses
 * 100 m/s^2 at t* = ln(100 / a0) / (0.2 omega); the stop comes within a
 * step of it (the other modes stay at rest). */
static void test_unstable_deck(void **state) {
  (void)state;
  wvbi_modes *m = ss_beam_modes(3, 51);
  m->damping[0] = -0.2;
  wvbi_engine_config cfg = {.modes = m, .dt = 0.01};
  wvbi_engine *e = NULL;
  assert_int_equal(wvbi_engine_create(&cfg, &e, NULL), 0);
  const double qd0[3] = {0.01, 0, 0};
  wvbi_engine_init(e, 0.0, NULL, qd0);
  wvbi_error err = {0};
  int rc = 0;
  double t = 0;
  for (int s = 1; s <= 20000 && !rc; s++) {
    rc = wvbi_engine_step(e, &err);
    t = wvbi_engine_time(e);
  }
  print_message("unstable deck: %s\n", err.msg);
  assert_int_equal(rc, WVBI_ENUMERIC);
  assert_non_null(strstr(err.msg, "the deck accelerates vertically at"));
  assert_non_null(strstr(err.msg, "x = 23.6 m")); /* the midspan node (25 of 51 over 47.3 m: 23.65) */
  /* the envelope: |a| = omega qd0 exp(0.2 omega t) sqrt(2 / (M L)) at midspan, 1 % of slack for the phase */
  const double w = 2 * M_PI * m->freq_hz[0] * sqrt(1 - 0.04), amp = sqrt(2.0 / (MB * LB));
  const double t_star = log(100.0 / (w * 0.01 * amp)) / (0.2 * 2 * M_PI * m->freq_hz[0]);
  print_message("stopped at t = %.3f s, the envelope crosses 100 m/s^2 at %.3f s\n", t, t_star);
  assert_true(t >= t_star - 1.0 / m->freq_hz[0] && t <= t_star + 1.0 / m->freq_hz[0]);
  wvbi_engine_free(e);
  wvbi_bridge_modes_free(m);
}

static void test_truck_frequencies(void **state) {
  (void)state;
  wvbi_vehicle_model tr;
  double f[12];
  assert_int_equal(wvbi_vehicle_model_load("truck12", &tr, NULL), 0);
  assert_int_equal(wvbi_vehicle_frequencies(&tr, f, NULL), 0);
  /* Table 1: lateral 1.12, heave 1.80, roll 2.86, wheel+body pitch 3.29, six wheel
   * modes 3.64-5.45, body pitch 11.85, body roll 14.51 Hz. */
  const double table1[6] = {1.12, 1.80, 2.86, 3.29, 11.85, 14.51};
  const int idx[6] = {0, 1, 2, 3, 10, 11};
  for (int k = 0; k < 6; k++) assert_rel(f[idx[k]], table1[k], 0.01);
  for (int k = 4; k < 10; k++) assert_true(f[k] >= 3.60 && f[k] <= 5.50);
  /* Table 2 read literally: the roll modes at 2.56 and 8.20 Hz (docs/reference.md §2). */
  assert_int_equal(wvbi_vehicle_model_load("truck12-table2", &tr, NULL), 0);
  assert_int_equal(wvbi_vehicle_frequencies(&tr, f, NULL), 0);
  assert_near(f[2], 2.56, 0.01);
  assert_near(f[10], 8.20, 0.01);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_moving_force_beam),   cmocka_unit_test(test_quarter_car_sine),
      cmocka_unit_test(test_quarter_car_liftoff), cmocka_unit_test(test_truck_corner_liftoff),
      cmocka_unit_test(test_truck_at_rest),       cmocka_unit_test(test_truck_steady_crosswind),
      cmocka_unit_test(test_truck_windward_lift), cmocka_unit_test(test_energy_conservation),
      cmocka_unit_test(test_truck_frequencies),   cmocka_unit_test(test_coupling_tolerance),
      cmocka_unit_test(test_absurd_acceleration), cmocka_unit_test(test_unstable_deck),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
