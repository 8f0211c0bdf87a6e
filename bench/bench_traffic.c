/* Benchmark of the mapping of SUMO's vehicles onto the bridge axis
 * (src/traffic/map.c) against the cost of one record of the scenario
 * (default scenarios/peak-hour.yaml, its analysis duration):
 *   - the live source over the record at the dynamics' step: SUMO's stepping
 *     and queries, and the time outside SUMO in the snapshots (projection,
 *     membership and the bookkeeping around them), with the network's lanes
 *     read and mapped once;
 *   - the queries the mapping adds per vehicle and SUMO step
 *     (getPosition3D, getAngle), timed against all the per-vehicle queries;
 *   - one record of the same traffic replayed: wind and buffeting, pavement,
 *     dynamics and assessment.
 * Prints the mapping's share of a live record and of a replayed one.
 * usage: bench_traffic [SCENARIO.yaml [DURATION_S]] (run from the source folder) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bench_util.h"

#include "traffic/sumo_shim.h"
#include "wvbi/adapt.h"
#include "wvbi/study.h"
#include "wvbi/traffic.h"

static void die(const wvbi_error *err) {
  fprintf(stderr, "bench_traffic: %s\n", err->msg);
  exit(1);
}

static void add_lane(void *ctx, const char *id, const char *edge, double width, double length, const double *xyz,
                     int n_points, const char *next) {
  wvbi_traffic_net_add_lane(ctx, id, edge, width, length, xyz, (size_t)n_points, next);
}

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : "scenarios/peak-hour.yaml";
  if (!getenv("SUMO_HOME")) setenv("SUMO_HOME", "/usr/share/sumo", 1);
  wvbi_error err = {0};
  wvbi_scenario *s = NULL;
  wvbi_modes *m = NULL;
  if (wvbi_scenario_load(path, &s, &err) || wvbi_adapt_modes(s, &m, &err)) die(&err);
  if (argc > 2) s->analysis.duration = atof(argv[2]);
  const double T = s->analysis.duration > 0 ? s->analysis.duration : s->wind.duration, dt = s->analysis.dt;

  /* 1. the live source through the record */
  wvbi_traffic_source src;
  double t0 = bench_now();
  if (wvbi_traffic_sumo_create(s, s->wind.mean_speed, &src, &err)) die(&err);
  const double t_create = bench_now() - t0;
  wvbi_traffic_vehicle *buf = malloc(s->traffic.max_vehicles * sizeof *buf);
  double veh_steps = 0;
  size_t steps = 0;
  t0 = bench_now();
  for (double t = dt; t <= T + 1e-9; t += dt, steps++) {
    long n = src.ops->at(src.state, t, buf, s->traffic.max_vehicles, &err);
    if (n < 0) die(&err);
    veh_steps += (double)n;
  }
  const double t_live = bench_now() - t0 + t_create;
  char report[512] = "";
  src.ops->report(src.state, report, sizeof report);
  double in_sumo = 0, mapping = 0;
  const char *q = strstr(report, " s in SUMO");
  if (q) {
    while (q > report && q[-1] != ' ') q--;
    in_sumo = atof(q);
  }
  q = strstr(report, "s in SUMO, ");
  if (q) mapping = atof(q + strlen("s in SUMO, "));
  const double sumo_step = 0.1; /* the shipped configurations' step-length */
  const double veh_snapshots = veh_steps * dt / sumo_step;

  /* 2. the queries the mapping adds: pose against all of them, on the vehicles
   * on the road at the end of the record (SUMO still running) */
  const wvbi_sumo_api *api = &wvbi_traffic_shim_libsumo;
  wvbi_traffic_net net = {0};
  wvbi_traffic_map *map = NULL;
  char msg[512] = "";
  t0 = bench_now();
  if (api->lanes(add_lane, &net, msg, sizeof msg)) {
    fprintf(stderr, "%s\n", msg);
    return 1;
  }
  if (wvbi_traffic_map_build(s, &net, &map, &err)) die(&err);
  const double t_map_build = bench_now() - t0;
  wvbi_sumo_state *st = malloc(s->traffic.max_vehicles * sizeof *st);
  const char **ids = malloc(100000 * sizeof *ids); /* the shim's, valid while SUMO runs */
  size_t n_ids = 0;
  const int reps = 200;
  t0 = bench_now();
  for (int r = 0; r < reps; r++)
    for (size_t g = 0; g < map->n_edges; g++) {
      int n = api->edge_vehicles(map->edges[g].id, st, (int)s->traffic.max_vehicles, msg, sizeof msg);
      for (int i = 0; r == 0 && i < n && n_ids < 100000; i++) ids[n_ids++] = st[i].id;
    }
  const double t_all = (bench_now() - t0) / reps;
  t0 = bench_now();
  double xyz[3], ang;
  for (int r = 0; r < reps; r++)
    for (size_t i = 0; i < n_ids; i++) api->pose(ids[i], xyz, &ang, msg, sizeof msg);
  const double t_pose = (bench_now() - t0) / reps;
  const double per_vehicle_all = n_ids ? t_all / (double)n_ids : 0,
               per_vehicle_pose = n_ids ? t_pose / (double)n_ids : 0;
  wvbi_traffic_map_free(map);
  wvbi_traffic_net_free(&net);
  wvbi_traffic_source_free(&src);

  /* 3. one record of the same traffic, replayed */
  char rec_csv[4200];
  const char *tmpdir = getenv("TMPDIR");
  snprintf(rec_csv, sizeof rec_csv, "%s/bench_traffic_%d.csv", tmpdir && tmpdir[0] ? tmpdir : P_tmpdir, (int)getpid());
  if (wvbi_traffic_record(s, s->wind.mean_speed, rec_csv, NULL, 0, &err)) die(&err);
  wvbi_scenario cp = *s;
  cp.traffic.kind = WVBI_TRAFFIC_REPLAY;
  cp.traffic.replay = rec_csv;
  wvbi_study *study = NULL;
  t0 = bench_now();
  if (wvbi_study_create(&cp, m, s->wind.mean_speed, &study, &err)) die(&err);
  const double t_study = bench_now() - t0;
  wvbi_record rec;
  if (wvbi_study_record_make(study, 0, &rec, &err)) die(&err);
  wvbi_analysis_result res;
  if (wvbi_study_analyse(study, &rec, 0, NULL, &res, &err)) die(&err);
  const double t_record = rec.seconds[0] + rec.seconds[1] + res.seconds[0] + res.seconds[1];
  unlink(rec_csv);

  const double added_queries = per_vehicle_pose * veh_snapshots;
  const double map_total = mapping + added_queries;
  printf("%s, %.0f s, %zu steps of %.3g s: %.0f vehicles on the road on average\n", s->name, T, steps, dt,
         steps ? veh_steps / (double)steps : 0.0);
  printf("live source: %.2f s (SUMO stepping and queries %.2f s; outside SUMO in the snapshots %.3f s, with the\n"
         "  network read and mapped once: %.2f ms)\n",
         t_live, in_sumo, mapping, 1e3 * t_map_build);
  printf("per vehicle and SUMO step: all queries %.2f us, of which the mapping's getPosition3D + getAngle %.2f us "
         "(%.0f %%);\n"
         "  over the record's %.0f vehicle-snapshots: %.3f s\n",
         1e6 * per_vehicle_all, 1e6 * per_vehicle_pose,
         per_vehicle_all > 0 ? 100 * per_vehicle_pose / per_vehicle_all : 0.0, veh_snapshots, added_queries);
  printf("one record replayed: %.2f s (wind and buffeting %.2f, pavement %.2f, dynamics %.2f, assessment %.2f; study "
         "%.2f s)\n",
         t_record, rec.seconds[0], rec.seconds[1], res.seconds[0], res.seconds[1], t_study);
  printf(
      "the mapping (outside SUMO + the queries it adds): %.3f s = %.2f %% of a live record (%.2f s), %.2f %% of the\n"
      "  replayed record alone; a replay maps nothing (the recording holds the mapped state)\n",
      map_total, 100 * map_total / (t_live + t_record), t_live + t_record, 100 * map_total / t_record);
  wvbi_study_record_free(&rec);
  wvbi_study_result_free(&res);
  wvbi_study_free(study);
  wvbi_bridge_modes_free(m);
  free(buf);
  free(st);
  free(ids);
  wvbi_scenario_free(s);
  return 0;
}
