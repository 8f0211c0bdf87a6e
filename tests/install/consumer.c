/* A program of a wvbi user, built against an installed prefix with pkg-config:
 * a moving force crossing a simply supported deck modelled with wvbi's
 * built-in FE generator, its midspan deflection against the closed-form modal
 * series of the Euler-Bernoulli beam (Fryba, Vibration of solids and
 * structures under moving loads, 1972, ch. 1).  Exit 0 when within 1 % of
 * the peak (the FE frequencies are within 0.5 %: 2 m elements). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <wvbi/bridge.h>
#include <wvbi/engine.h>
#include <wvbi/vehicle.h>

#define L 60.0 /* span [m] */
#define PI 3.14159265358979323846
#define MASS 9000.0 /* [kg/m] */
#define EI 2.5e10   /* [N m^2] */

int main(void) {
  printf("wvbi %s\n", wvbi_version());
  wvbi_support sup[2] = {
      {"A1", 0.0, {{WVBI_RESTRAINT_FIXED, 0}, {0}, {WVBI_RESTRAINT_FIXED, 0}, {0}, {WVBI_RESTRAINT_FIXED, 0}}},
      {"A2", L, {{WVBI_RESTRAINT_FIXED, 0}, {0}, {WVBI_RESTRAINT_FIXED, 0}, {0}, {WVBI_RESTRAINT_FIXED, 0}}}};
  wvbi_fe_deck deck = {.length = L,
                       .element_length = 2.0,
                       .mass = MASS,
                       .mass_moment = 1e6,
                       .ei_vertical = EI,
                       .ei_lateral = 50 * EI,
                       .gj = 1e11,
                       .n_supports = 2,
                       .supports = sup};
  wvbi_error err = {0};
  wvbi_modes *m = NULL;
  if (wvbi_bridge_fe_solve(&deck, 30.0, 0.0, &m, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  wvbi_vehicle_model force;
  if (wvbi_vehicle_model_load("moving_force", &force, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  const double P = force.contact[0].static_load, v = 22.1, dt = 0.002;
  wvbi_engine_config cfg = {.modes = m, .dt = dt};
  wvbi_engine *e = NULL;
  if (wvbi_engine_create(&cfg, &e, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  wvbi_engine_init(e, 0.0, NULL, NULL);
  const long slot = wvbi_engine_add_vehicle(e, &force, 1, 0.0, +1, 0.0, v, &err);
  if (slot < 0) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  double *p = malloc(3 * m->n_modes * sizeof *p);
  double peak = 0, worst = 0;
  for (size_t s = 1; s <= (size_t)(L / v / dt); s++) {
    const double t = (double)s * dt;
    wvbi_engine_move_vehicle(e, slot, v * t, v, 0.0);
    if (wvbi_engine_step(e, &err)) {
      fprintf(stderr, "%s\n", err.msg);
      return 1;
    }
    double d[3], a[2];
    wvbi_engine_deck_response(e, L / 2, 0.0, d, a, p);
    double exact = 0; /* the first 5 vertical modes of the beam, from rest */
    for (int j = 1; j <= 9; j += 2) {
      const double w = j * j * PI * PI / (L * L) * sqrt(EI / MASS), W = j * PI * v / L;
      exact += -2 * P / (MASS * L) / (w * w - W * W) * (sin(W * t) - W / w * sin(w * t)) * sin(j * PI / 2);
    }
    peak = fmax(peak, fabs(exact));
    worst = fmax(worst, fabs(d[1] - exact));
  }
  printf(
      "moving force %.0f N at %.1f m/s over %.0f m: peak midspan deflection %.5g m, worst difference %.3f %% of it\n",
      P, v, L, peak, 100 * worst / peak);
  free(p);
  wvbi_engine_free(e);
  wvbi_bridge_modes_free(m);
  return worst < 0.01 * peak ? 0 : 1;
}
