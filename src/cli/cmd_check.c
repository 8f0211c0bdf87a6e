/* wvbi check SCENARIO.yaml: validate and print what would run. */
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "wvbi/study.h"
#include "wvbi/vehicle.h"

static const char *check_help = "usage: wvbi check SCENARIO.yaml\n"
                                "\n"
                                "Validates the scenario (keys, types, values, files) and builds the bridge\n"
                                "modes, then prints what would run: bridge, modes, lengths, traffic (for a\n"
                                "convoy, the natural frequencies of its vehicle on a rigid road), records.\n"
                                "Errors are printed as file:line:column: key: message; exit code 2.\n";

static const char *model_name(wvbi_bridge_model m) {
  switch (m) {
  case WVBI_BRIDGE_QUEENSFERRY: return "queensferry-like (built-in)";
  case WVBI_BRIDGE_FE: return "fe (built-in beam generator)";
  case WVBI_BRIDGE_CCX: return "ccx (CalculiX model)";
  default: return "import (CSV)";
  }
}

/* The convoy vehicle's undamped frequencies on a rigid road (paper Table 1). The
 * study check has loaded the same model, so a failure here is only reported. */
static void print_vehicle_frequencies(const char *model) {
  wvbi_vehicle_model vm;
  wvbi_error e = {0};
  double f[WVBI_VEHICLE_MAX_DOF];
  if (wvbi_vehicle_model_load(model, &vm, &e) || wvbi_vehicle_frequencies(&vm, f, &e)) {
    printf("\n  vehicle  %s: frequencies not available (%s)", model, e.msg);
    return;
  }
  if (vm.n_dof == 0) return;
  printf("\n  vehicle  %s: %zu modes on a rigid road [Hz]:", model, vm.n_dof);
  for (size_t i = 0; i < vm.n_dof; i++) printf(" %.2f", f[i]);
}

static void describe(const wvbi_scenario *s, const wvbi_modes *m) {
  const wvbi_deck_geometry *g = &s->deck;
  printf("scenario   %s (%s)\n", s->name, s->path);
  printf("bridge     %s\n", model_name(s->bridge.model));
  printf("  deck     %.1f m long, %.1f m wide, %zu nodes; platforms %.0f m + %.0f m; joints %.2f m\n", g->length,
         g->width, m->n_nodes, g->platform_upstream, g->platform_downstream, g->joint_length);
  printf("  modes    %zu up to %.2f Hz (%.3f .. %.3f Hz)\n", m->n_modes, s->bridge.max_frequency_hz, m->freq_hz[0],
         m->freq_hz[m->n_modes - 1]);
  size_t count[4] = {0};
  for (size_t j = 0; j < m->n_modes; j++) count[m->kind[j]]++;
  printf("           %zu vertical, %zu lateral, %zu torsional, %zu coupled\n", count[0], count[1], count[2], count[3]);
  printf("  lanes    %zu per direction, %.2f m wide, %s-hand traffic; centres at", g->lanes_per_direction,
         g->lane_width, g->left_hand ? "left" : "right");
  for (size_t l = 0; l < g->n_lanes; l++) printf(" %+.2f", g->lanes[l].e);
  printf(" m\n  sidewalks");
  for (size_t k = 0; k < g->n_sidewalks; k++) printf(" %+.2f", g->sidewalk_e[k]);
  printf(" m\n");
  printf("wind       U = %.1f m/s, I = %.0f/%.0f/%.0f %%, L = %.0f/%.0f/%.0f m, %.0f s\n", s->wind.mean_speed,
         100 * s->wind.intensity[0], 100 * s->wind.intensity[1], 100 * s->wind.intensity[2], s->wind.length[0],
         s->wind.length[1], s->wind.length[2], s->wind.duration);
  printf("pavement   road %s (G_d(n0) = %.3g m^3), %s correlation, n in [%g, %g] cycles/m, dr = %g m\n",
         s->pavement.road, wvbi_adapt_road_gd0(s->pavement.road, s->pavement.gd0),
         s->pavement.correlation == WVBI_CORR_NONE ? "no" : wvbi_scenario_correlation_name(s->pavement.correlation),
         s->pavement.n1, s->pavement.nN, s->pavement.dr);
  printf("traffic    %s", wvbi_scenario_traffic_name(s->traffic.kind));
  if (s->traffic.kind == WVBI_TRAFFIC_CONVOY)
    printf(": %zu x %s at %.0f m, %.0f km/h, %s lane %zu (e = %+.2f m)", s->traffic.convoy.count,
           s->traffic.convoy.model, s->traffic.convoy.spacing, s->traffic.convoy.speed_kmh,
           s->traffic.convoy.direction == WVBI_FORWARD ? "forward" : "backward", s->traffic.convoy.lane,
           g->lanes[(s->traffic.convoy.direction == WVBI_FORWARD ? 0 : g->lanes_per_direction) + s->traffic.convoy.lane]
               .e);
  else if (s->traffic.kind == WVBI_TRAFFIC_SUMO)
    printf(": %s", s->traffic.sumocfg);
  if (s->traffic.kind == WVBI_TRAFFIC_CONVOY) print_vehicle_frequencies(s->traffic.convoy.model);
  printf("\nanalysis   dt = %g s, ", s->analysis.dt);
  if (s->analysis.records_auto)
    printf("records auto (target W95 %.2f, at most %zu)", s->assessment.target_w95, s->analysis.max_records);
  else
    printf("%zu records", s->analysis.records);
  printf(", seed %llu, Newmark beta %.3g gamma %.3g\n", (unsigned long long)s->analysis.seed, s->analysis.newmark_beta,
         s->analysis.newmark_gamma);
  printf("output     %s\n", s->output.dir);
}

int cli_check(int argc, char **argv) {
  const char *scenario = NULL;
  size_t n_pos = 0;
  int prc = cli_parse(argc, argv, "check", NULL, 0, check_help, NULL, &scenario, 1, &n_pos);
  if (prc) return prc < 0 ? CLI_OK : prc;
  if (!scenario) {
    fputs(check_help, stderr);
    return CLI_USAGE;
  }
  wvbi_error err = {0};
  wvbi_scenario *s = NULL;
  wvbi_modes *m = NULL;
  int rc = wvbi_scenario_load(scenario, &s, &err);
  if (!rc) rc = wvbi_adapt_modes(s, &m, &err);
  if (!rc) {
    double v[128];
    rc = wvbi_study_check(s, m, v, wvbi_study_check_speeds(s, v, 128), &err);
  }
  if (rc) {
    cli_report("check", &err);
    wvbi_bridge_modes_free(m); /* the modes built before a failing study check (LeakSanitizer, tests/fuzz) */
    wvbi_scenario_free(s);
    return cli_exit_code(rc);
  }
  describe(s, m);
  printf("ok\n");
  wvbi_bridge_modes_free(m);
  wvbi_scenario_free(s);
  return CLI_OK;
}
