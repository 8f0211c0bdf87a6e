/* Benchmark of the coupled solve: the default bridge with all its modes,
 * U = 20 m/s, road A, one record. Reports the time per step with 9 trucks and
 * with 200 mixed vehicles on the deck, a whole convoy record, the coupling
 * iterations, and the ratio against one dense LU solve of the full coupled
 * matrix per step, with flop estimates (median of 3 runs, or WVBI_BENCH_REPS).
 * The 9-truck step's arithmetic is counted from the engine's code
 * (bench_flops.h); "#bench" lines are read by scripts/bench.sh. */
#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_flops.h"
#include "bench_util.h"

#include "wvbi/adapt.h"
#include "wvbi/study.h"

/* Time per step with n vehicles placed on the deck, all lanes. */
static double per_step(wvbi_study *st, const wvbi_record *rec, size_t nveh, int steps, double *iters, double *settled) {
  const char *models[3] = {"car", "truck12", "bus"};
  wvbi_engine_config cfg = {.modes = st->m,
                            .aero = st->aero,
                            .buffeting = rec->buffeting,
                            .buffeting_steps = rec->wind->n_steps,
                            .wind = rec->wind,
                            .surface = rec->surface,
                            .surface_spec = &st->surface_spec,
                            .dt = 0.01,
                            .max_vehicles = nveh + 1};
  wvbi_engine *e = NULL;
  wvbi_error err;
  if (wvbi_engine_create(&cfg, &e, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    exit(1);
  }
  wvbi_engine_init(e, 0.0, NULL, NULL);
  const wvbi_deck_geometry *g = &st->s->deck;
  long slots[256];
  double x[256], V[256];
  int dir[256];
  for (size_t i = 0; i < nveh; i++) {
    const wvbi_vehicle_model *m = wvbi_vehicle_registry_get(&st->reg, nveh <= 9 ? "truck12" : models[i % 3], &err);
    if (!m) {
      fprintf(stderr, "%s\n", err.msg);
      exit(1);
    }
    const size_t lane = nveh <= 9 ? g->lanes_per_direction : i % g->n_lanes;
    dir[i] = g->lanes[lane].direction;
    x[i] = 100.0 + (double)(i / g->n_lanes) * 2400.0 / (double)(nveh / g->n_lanes + 1);
    if (nveh <= 9) x[i] = 1000.0 + 70.0 * (double)i;
    V[i] = (80.0 + 10.0 * (double)(i % 5)) / 3.6;
    slots[i] = wvbi_engine_add_vehicle(e, m, (long)i, g->lanes[lane].e, dir[i], x[i], V[i], &err);
    if (slots[i] < 0) {
      fprintf(stderr, "%s\n", err.msg);
      exit(1);
    }
  }
  double it = 0, se = 0, t0 = bench_now();
  for (int s = 1; s <= steps; s++) {
    for (size_t i = 0; i < nveh; i++)
      wvbi_engine_move_vehicle(e, slots[i], x[i] + dir[i] * V[i] * s * 0.01, V[i],
                               g->lanes[0].e * 0 + wvbi_engine_vehicle_at(e, slots[i])->e);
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
  const char *path = argc > 1 ? argv[1] : "scenarios/queensferry-convoy.yaml";
  /* one BLAS thread, as wvbi run and sweep have: the engine's products are
   * small, and threads only spin (and the sweep's workers take the cores) */
  openblas_set_num_threads(1);
  wvbi_error err;
  wvbi_scenario *s = NULL;
  wvbi_modes *m = NULL;
  wvbi_study *st = NULL;
  if (wvbi_scenario_load(path, &s, &err) || wvbi_adapt_modes(s, &m, &err) || wvbi_study_create(s, m, 20.0, &st, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    return 2;
  }
  /* car and bus lines too */
  wvbi_vehicle_registry_get(&st->reg, "car", &err);
  wvbi_vehicle_registry_get(&st->reg, "bus", &err);
  double b[3] = {1.1, 0.75, 1.05}, r0 = 0;
  wvbi_pavement_spec_free(&st->surface_spec);
  wvbi_adapt_surface_spec(s, s->pavement.road, s->pavement.correlation, r0, b, 3, &st->surface_spec, &err);
  wvbi_record rec;
  if (wvbi_study_record_make(st, 1, &rec, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  const size_t nm = m->n_modes;
  const int reps = bench_reps(3);
  double t9[16], t200[16], it9 = 0, it200 = 0, se9 = 0, se200 = 0, trec[16];
  for (int k = 0; k < reps; k++) {
    t9[k] = per_step(st, &rec, 9, 2000, &it9, &se9);
    t200[k] = per_step(st, &rec, 198, 300, &it200, &se200);
    wvbi_analysis_result res;
    double t0 = bench_now();
    if (wvbi_study_analyse(st, &rec, 100.0, NULL, &res, &err)) {
      fprintf(stderr, "%s\n", err.msg);
      return 1;
    }
    trec[k] = bench_now() - t0;
    wvbi_study_result_free(&res);
  }
  qsort(t9, (size_t)reps, sizeof *t9, bench_cmp);
  qsort(t200, (size_t)reps, sizeof *t200, bench_cmp);
  qsort(trec, (size_t)reps, sizeof *trec, bench_cmp);
  const int mid = reps / 2;
  /* Dense reference: one LU solve of the full coupled matrix (modes + 12 DOF per vehicle). */
  double tdense[2];
  const size_t nv[2] = {9, 198};
  for (int k = 0; k < 2; k++) {
    const size_t n = nm + 12 * nv[k];
    double *A = malloc(n * n * sizeof *A), *x = malloc(n * sizeof *x);
    lapack_int *piv = malloc(n * sizeof *piv);
    for (size_t i = 0; i < n * n; i++)
      A[i] = (i % (n + 1) == 0) ? 4.0 + (double)(i % 7) : 1e-3 * (double)((i * 7919) % 13);
    for (size_t i = 0; i < n; i++) x[i] = 1.0;
    double t0 = bench_now();
    LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)n, 1, A, (lapack_int)n, piv, x, (lapack_int)n);
    tdense[k] = bench_now() - t0;
    free(A);
    free(x);
    free(piv);
  }
  /* flop per step: the 9 trucks counted (bench_flops.h); the 198 mixed vehicles roughly, each coupling
   * iteration ~ (contacts x 2 x 2 n_m) + 12^2 per vehicle + 2 n_m^2 for the bridge */
  int lateral = 0;
  for (size_t i = 0; i < m->n_nodes * nm; i++) lateral |= m->phi[3 * i] != 0.0;
  const wvbi_vehicle_model *truck = wvbi_vehicle_registry_get(&st->reg, "truck12", &err);
  const bench_flops fl = bench_flops_step(truck, 9, nm, st->aero ? st->aero->n_poles : 0, lateral, 1, 1, it9, se9);
  const double f9 = fl.total;
  const double f200 = it200 * (198 * (8 * 2 * 2.0 * nm + 144) + 2.0 * nm * nm) + 6.0 * nm * nm;
  const double fd9 = 2.0 / 3.0 * pow((double)(nm + 108), 3), fd200 = 2.0 / 3.0 * pow((double)(nm + 12 * 198), 3);
  printf("coupled solve, default bridge (%zu modes), U = 20 m/s, road A, record 1, dt 0.01 s\n", nm);
  printf("  9 trucks on the deck:   %7.1f us/step (median of %d), %.2f iterations/step (%.0f %% settled), %.1f "
         "kflop/step counted "
         "(vehicles' rhs %.1f, bridge rhs %.1f, coupled solve %.1f, final pass %.1f), %.2f Gflop/s\n",
         1e6 * t9[mid], reps, it9, 100 * se9, f9 / 1e3, fl.vehicles_rhs / 1e3, fl.bridge_rhs / 1e3, fl.couple / 1e3,
         fl.finish / 1e3, f9 / t9[mid] / 1e9);
  printf("  198 mixed on the deck:  %7.1f us/step, %.2f iterations/step, ~%.0f kflop/step\n", 1e6 * t200[mid], it200,
         f200 / 1e3);
  printf("  dense LU of the full coupled matrix, one solve: 9 vehicles %.1f us (%.0f x), 198 vehicles %.1f "
         "ms (%.0f x); ~%.0f / %.0f Mflop\n",
         1e6 * tdense[0], tdense[0] / t9[mid], 1e3 * tdense[1], tdense[1] / t200[mid], fd9 / 1e6, fd200 / 1e6);
  printf("  whole convoy record (9 trucks, 100 km/h, %.0f s of traffic): %.2f s (median of %d)\n", 3883.0 / (100 / 3.6),
         trec[mid], reps);
  bench_emit("convoy_modes", (double)nm);
  bench_emit("convoy_poles", st->aero ? (double)st->aero->n_poles : 0);
  bench_emit("convoy_step_us_median", 1e6 * t9[mid]);
  bench_emit("convoy_step_us_min", 1e6 * t9[0]);
  bench_emit("convoy_step_us_max", 1e6 * t9[reps - 1]);
  bench_emit("convoy_iterations", it9);
  bench_emit("convoy_vehicle_dof", (double)truck->n_dof);
  bench_emit("convoy_vehicle_contacts", (double)truck->n_contacts);
  bench_emit("convoy_flop", f9);
  bench_emit("convoy_flop_vehicles_rhs", fl.vehicles_rhs);
  bench_emit("convoy_flop_bridge_rhs", fl.bridge_rhs);
  bench_emit("convoy_flop_couple", fl.couple);
  bench_emit("convoy_flop_finish", fl.finish);
  bench_emit("convoy_analysis_s_median", trec[mid]);
  bench_emit("convoy_analysis_s_min", trec[0]);
  bench_emit("convoy_analysis_s_max", trec[reps - 1]);
  bench_emit("runs", reps);
  wvbi_study_record_free(&rec);
  wvbi_study_free(st);
  wvbi_bridge_modes_free(m);
  wvbi_scenario_free(s);
  return 0;
}
