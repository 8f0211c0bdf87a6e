/* wvbi traffic record SCENARIO.yaml --out FILE: records the mapped state of a
 * SUMO run for traffic.kind: replay. wvbi traffic inspect SCENARIO.yaml: what
 * the mapping of the SUMO network onto the scenario's bridge found. wvbi
 * traffic demand SCENARIO.yaml --out DIR: the SUMO demand built from the
 * scenario's hourly counts, kept. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "wvbi/io.h"
#include "wvbi/study.h"
#include "wvbi/traffic.h"

static const char *traffic_help =
    "usage: wvbi traffic record SCENARIO.yaml --out FILE.csv [--wind-speed U] [--seed S]\n"
    "       wvbi traffic inspect SCENARIO.yaml [--plot DIR]\n"
    "       wvbi traffic demand SCENARIO.yaml --out DIR\n"
    "\n"
    "record: runs the scenario's SUMO traffic (traffic.kind: sumo) for\n"
    "analysis.duration_s (default: wind.duration_s) and records every SUMO step's\n"
    "vehicles on the road as wvbi mapped them (the road's lanes, then\n"
    "t_s,id,type,vclass,direction,lane,x_m,e_m,speed_ms,length_m,lat_m). A scenario\n"
    "with traffic.kind: replay and traffic.replay: FILE.csv then gives the same\n"
    "results as live coupling with the same seed, for every wind speed and record,\n"
    "with any network. U (default wind.mean_speed_ms) decides whether the\n"
    "traffic.policy applies.\n"
    "\n"
    "inspect: maps the SUMO network of traffic.sumocfg onto the scenario's\n"
    "bridge.axis and prints the axis, every lane on the deck and the platforms\n"
    "with its x range and eccentricity against the deck cross-section\n"
    "(bridge.deck), its road lane, and warnings: lanes beyond the deck's width,\n"
    "gaps along the axis, lanes that cross or merge, lanes whose eccentricity\n"
    "matches no wheel line of the road surface. --plot DIR draws the network with\n"
    "the deck highlighted (DIR/network.png, with network.dat and network.gp).\n"
    "\n"
    "demand: builds the SUMO demand of the scenario's traffic.counts hour into DIR\n"
    "with SUMO's tools (findAllRoutes.py, routeSampler.py once per class), as a\n"
    "run does before it starts SUMO, and keeps it (demand_<class>.rou.xml, or\n"
    "demand_line<N>.rou.xml for a class whose id is no plain file name: N its\n"
    "first line in the counts file).\n";

static int cli_traffic_inspect(int argc, char **argv);
static int cli_traffic_demand(int argc, char **argv);

int cli_traffic(int argc, char **argv) {
  if (argc >= 2 && cli_is_help(argv[1])) {
    fputs(traffic_help, stdout);
    return CLI_OK;
  }
  if (argc >= 2 && strcmp(argv[1], "inspect") == 0) return cli_traffic_inspect(argc - 1, argv + 1);
  if (argc >= 2 && strcmp(argv[1], "demand") == 0) return cli_traffic_demand(argc - 1, argv + 1);
  if (argc < 2 || strcmp(argv[1], "record") != 0) {
    fprintf(stderr, "wvbi traffic: expected the subcommand 'record', 'inspect' or 'demand'\n\n%s", traffic_help);
    return CLI_USAGE;
  }
  static const cli_option opts[3] = {{"out", 1}, {"wind-speed", 1}, {"seed", 1}};
  const char *val[3], *scenario = NULL;
  size_t n_pos = 0;
  int prc = cli_parse(argc - 1, argv + 1, "traffic record", opts, 3, traffic_help, val, &scenario, 1, &n_pos);
  if (prc) return prc < 0 ? CLI_OK : prc;
  const char *out = val[0];
  double U = val[1] ? cli_parse_wind_speed(val[1], "--wind-speed") : -1;
  const int seed_given = val[2] != NULL;
  const uint64_t seed = seed_given ? cli_parse_seed(val[2], "--seed") : 0;
  if (!scenario || !out) {
    fputs(traffic_help, stderr);
    return CLI_USAGE;
  }
  wvbi_error err = {0};
  wvbi_scenario *s = NULL;
  wvbi_modes *m = NULL;
  int rc = wvbi_scenario_load(scenario, &s, &err);
  if (!rc) rc = wvbi_adapt_modes(s, &m, &err); /* the deck length */
  if (rc) goto done;
  if (s->traffic.kind != WVBI_TRAFFIC_SUMO) {
    rc = wvbi_error_set(&err, WVBI_EINPUT, "%s: traffic.kind: expected sumo to record SUMO traffic", s->path);
    goto done;
  }
  if (seed_given) s->analysis.seed = seed;
  if (U < 0) U = s->wind.mean_speed;
  char report[256] = "";
  if ((rc = wvbi_traffic_record(s, U, out, report, sizeof report, &err))) goto done;
  printf("wrote %s: %.0f s of SUMO traffic; %s\n", out,
         s->analysis.duration > 0 ? s->analysis.duration : s->wind.duration, report);
done:
  if (rc) cli_report("traffic", &err);
  wvbi_bridge_modes_free(m);
  wvbi_scenario_free(s);
  return cli_exit_code(rc);
}

/* ---- inspect ------------------------------------------------------------------ */

static int cli_traffic_inspect(int argc, char **argv) {
  static const cli_option opts[1] = {{"plot", 1}};
  const char *val[1], *scenario = NULL;
  size_t n_pos = 0;
  int prc = cli_parse(argc, argv, "traffic inspect", opts, 1, traffic_help, val, &scenario, 1, &n_pos);
  if (prc) return prc < 0 ? CLI_OK : prc;
  if (!scenario) {
    fputs(traffic_help, stderr);
    return CLI_USAGE;
  }
  wvbi_error err = {0};
  wvbi_scenario *s = NULL;
  int rc = wvbi_scenario_load(scenario, &s, &err);
  if (!rc) rc = wvbi_study_inspect(s, stdout, val[0], NULL, &err);
  if (rc) cli_report("traffic inspect", &err);
  wvbi_scenario_free(s);
  return cli_exit_code(rc);
}

/* ---- demand ------------------------------------------------------------------- */

static int cli_traffic_demand(int argc, char **argv) {
  static const cli_option opts[1] = {{"out", 1}};
  const char *val[1], *scenario = NULL;
  size_t n_pos = 0;
  int prc = cli_parse(argc, argv, "traffic demand", opts, 1, traffic_help, val, &scenario, 1, &n_pos);
  if (prc) return prc < 0 ? CLI_OK : prc;
  if (!scenario || !val[0]) {
    fputs(traffic_help, stderr);
    return CLI_USAGE;
  }
  wvbi_error err = {0};
  wvbi_scenario *s = NULL;
  char routes[16384], report[512];
  int rc = wvbi_scenario_load(scenario, &s, &err);
  if (!rc && !s->counts.file)
    rc = wvbi_error_set(&err, WVBI_EINPUT, "%s: traffic.counts: the scenario gives no counts", s->path);
  if (!rc) rc = wvbi_core_mkdir_p(val[0], &err);
  if (!rc) rc = wvbi_traffic_demand_build(s, val[0], routes, sizeof routes, report, sizeof report, &err);
  if (!rc)
    printf("%s\nroute files: %s\n", report, routes);
  else
    cli_report("traffic demand", &err);
  wvbi_scenario_free(s);
  return cli_exit_code(rc);
}
