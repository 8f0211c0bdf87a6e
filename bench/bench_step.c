/* Benchmark of one step on the paper-scale vertical case (issue "close to the
 * flop bound"): a 2643 m simply supported beam with 82 vertical modes sampled
 * at 265 nodes, 9 quarter cars 70 m apart at 100 km/h, dt = 0.01 s, still air
 * (U = 0: no deck wind forces), a perfect road. Prints the time per step
 * (median and min-max of 5 runs of 4000 steps), the coupling iterations and
 * the arithmetic of one step counted from the engine's code (bench_flops.h),
 * next to each other. usage: bench_step [STEPS [REPS]] (REPS default
 * WVBI_BENCH_REPS, else 5); "#bench" lines are read by scripts/bench.sh. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench_flops.h"
#include "bench_util.h"

#include "wvbi/engine.h"
#include "wvbi/vehicle.h"

#define L 2643.0
#define NODES 265
#define MODES 82
#define MASS 28000.0
#define EI 1.25e16

static wvbi_modes *beam(void) {
  wvbi_modes *m = wvbi_bridge_modes_alloc(NODES, MODES);
  for (size_t i = 0; i < NODES; i++) m->x[i] = L * (double)i / (NODES - 1);
  for (size_t j = 0; j < MODES; j++) {
    const double k = (double)(j + 1) * M_PI / L;
    m->freq_hz[j] = k * k * sqrt(EI / MASS) / (2 * M_PI);
    m->damping[j] = 0.005;
    m->kind[j] = WVBI_MODE_VERTICAL;
    for (size_t i = 0; i < NODES; i++) m->phi[(j * NODES + i) * 3 + 1] = sqrt(2.0 / (MASS * L)) * sin(k * m->x[i]);
  }
  return m;
}

static double run(const wvbi_modes *m, const wvbi_vehicle_model *qc, int steps, double *iters, double *settled) {
  wvbi_engine_config cfg = {.modes = m, .dt = 0.01, .max_vehicles = 10};
  wvbi_engine *e = NULL;
  wvbi_error err;
  if (wvbi_engine_create(&cfg, &e, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    exit(1);
  }
  wvbi_engine_init(e, 0.0, NULL, NULL);
  const double V = 100 / 3.6;
  long slot[9];
  for (int i = 0; i < 9; i++) {
    slot[i] = wvbi_engine_add_vehicle(e, qc, i + 1, -11.3, +1, 200.0 + 70.0 * i, V, &err);
    if (slot[i] < 0) {
      fprintf(stderr, "%s\n", err.msg);
      exit(1);
    }
  }
  double it = 0, se = 0;
  const double t0 = bench_now();
  for (int s = 1; s <= steps; s++) {
    for (int i = 0; i < 9; i++) wvbi_engine_move_vehicle(e, slot[i], 200.0 + 70.0 * i + V * s * 0.01, V, -11.3);
    if (wvbi_engine_step(e, &err)) {
      fprintf(stderr, "%s\n", err.msg);
      exit(1);
    }
    it += wvbi_engine_last_iterations(e);
    se += wvbi_engine_last_settled(e);
  }
  const double t = (bench_now() - t0) / steps;
  *iters = it / steps;
  *settled = se / steps;
  wvbi_engine_free(e);
  return t;
}

int main(int argc, char **argv) {
  const int steps = argc > 1 ? atoi(argv[1]) : 4000, reps = argc > 2 ? atoi(argv[2]) : bench_reps(5);
  if (steps < 1 || reps < 1 || reps > 16) {
    fprintf(stderr, "usage: bench_step [STEPS [REPS <= 16]]\n");
    return 2;
  }
  wvbi_modes *m = beam();
  wvbi_vehicle_model qc;
  wvbi_error err;
  if (wvbi_vehicle_model_load("quarter_car", &qc, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  double t[16], it = 0, se = 0;
  for (int k = 0; k < reps; k++) t[k] = run(m, &qc, steps, &it, &se);
  qsort(t, (size_t)reps, sizeof *t, bench_cmp);
  /* the arithmetic of one step counted from the engine's code (bench_flops.h):
   * still air (no aeroelastic poles: the diagonal bridge), vertical modes only,
   * no wind record, no road surface; every car on the deck all along */
  const bench_flops f = bench_flops_step(&qc, 9, MODES, 0, 0, 0, 0, it, se);
  const double med = t[reps / 2];
  printf("paper-scale vertical case (%d modes, %d nodes, 9 quarter cars, U = 0, perfect road, dt 0.01 s)\n", MODES,
         NODES);
  printf("  %.2f us/step (median of %d x %d steps; min %.2f, max %.2f), %.2f iterations/step, %.0f %% settled\n",
         1e6 * med, reps, steps, 1e6 * t[0], 1e6 * t[reps - 1], it, 100 * se);
  printf("  %.1f kflop/step counted (vehicles' rhs %.1f, bridge rhs %.1f, coupled solve %.1f, final pass %.1f): "
         "%.2f Gflop/s\n",
         f.total / 1e3, f.vehicles_rhs / 1e3, f.bridge_rhs / 1e3, f.couple / 1e3, f.finish / 1e3, f.total / med / 1e9);
  bench_emit("step_us_median", 1e6 * med);
  bench_emit("step_us_min", 1e6 * t[0]);
  bench_emit("step_us_max", 1e6 * t[reps - 1]);
  bench_emit("step_runs", reps);
  bench_emit("step_steps", steps);
  bench_emit("step_iterations", it);
  bench_emit("step_vehicle_dof", (double)qc.n_dof);
  bench_emit("step_vehicle_contacts", (double)qc.n_contacts);
  bench_emit("step_flop", f.total);
  bench_emit("step_flop_vehicles_rhs", f.vehicles_rhs);
  bench_emit("step_flop_bridge_rhs", f.bridge_rhs);
  bench_emit("step_flop_couple", f.couple);
  bench_emit("step_flop_finish", f.finish);
  wvbi_bridge_modes_free(m);
  return 0;
}
