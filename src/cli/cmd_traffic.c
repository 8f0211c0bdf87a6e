/* wvbi traffic record SCENARIO.yaml --out FILE: records the trajectories of a
 * SUMO run for traffic.kind: replay. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "wvbi/traffic.h"

static const char *traffic_help =
    "usage: wvbi traffic record SCENARIO.yaml --out FILE.csv [--wind-speed U] [--seed S]\n"
    "\n"
    "Runs the scenario's SUMO traffic (traffic.kind: sumo) for analysis.duration_s\n"
    "(default: wind.duration_s) and records every SUMO step's vehicles on the bridge\n"
    "network: t_s,id,type,vclass,edge,lane,pos_m,speed_ms,lat_m,length_m. A scenario\n"
    "with traffic.kind: replay and traffic.replay: FILE.csv then gives the same\n"
    "results as live coupling with the same seed, for every wind speed and record.\n"
    "U (default wind.mean_speed_ms) decides whether the traffic.policy applies.\n";

int cli_traffic(int argc, char **argv) {
  if (argc >= 2 && cli_is_help(argv[1])) { fputs(traffic_help, stdout); return CLI_OK; }
  if (argc < 2 || strcmp(argv[1], "record") != 0) {
    fprintf(stderr, "wvbi traffic: expected the subcommand 'record'\n\n%s", traffic_help);
    return CLI_USAGE;
  }
  const char *scenario = NULL, *out = NULL;
  double U = -1;
  long seed = -1;
  for (int i = 2; i < argc; i++) {
    if (cli_is_help(argv[i])) { fputs(traffic_help, stdout); return CLI_OK; }
    else if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) out = argv[++i];
    else if (strcmp(argv[i], "--wind-speed") == 0 && i + 1 < argc) U = cli_parse_double(argv[++i], "--wind-speed");
    else if (strcmp(argv[i], "--seed") == 0 && i + 1 < argc) seed = cli_parse_long(argv[++i], "--seed");
    else if (argv[i][0] != '-' && !scenario) scenario = argv[i];
    else { fprintf(stderr, "wvbi traffic: unexpected argument '%s'\n\n%s", argv[i], traffic_help); return CLI_USAGE; }
  }
  if (!scenario || !out) { fputs(traffic_help, stderr); return CLI_USAGE; }
  wvbi_error err = {0};
  wvbi_scenario *s = NULL;
  wvbi_traffic_source src = {0};
  wvbi_traffic_vehicle *buf = NULL;
  char tmp[4200];
  snprintf(tmp, sizeof tmp, "%s.tmp", out);
  int rc = wvbi_scenario_load(scenario, &s, &err);
  if (rc) goto done;
  if (s->traffic.kind != WVBI_TRAFFIC_SUMO) {
    rc = wvbi_error_set(&err, WVBI_EINPUT, "%s: traffic.kind: expected sumo to record SUMO traffic", s->path);
    goto done;
  }
  if (seed >= 0) s->analysis.seed = (uint64_t)seed;
  if (U < 0) U = s->wind.mean_speed;
  if ((rc = wvbi_traffic_sumo_create(s, U, tmp, &src, &err))) goto done;
  const double t_end = src.ops->end_time(src.state);
  const size_t cap = src.ops->max_vehicles(src.state);
  buf = malloc(cap * sizeof *buf);
  if (!buf) { rc = wvbi_error_set(&err, WVBI_ENOMEM, "out of memory"); goto done; }
  size_t peak = 0;
  for (double t = 0.0; t <= t_end + 1e-9; t += s->analysis.dt) {
    long n = src.ops->at(src.state, t, buf, cap, &err);
    if (n < 0) { rc = (int)n; goto done; }
    if ((size_t)n > peak) peak = (size_t)n;
  }
  char report[256] = "";
  if (src.ops->report) src.ops->report(src.state, report, sizeof report);
  wvbi_traffic_source_free(&src); /* closes SUMO and the file */
  if (rename(tmp, out) != 0) { rc = wvbi_error_set(&err, WVBI_EIO, "%s: cannot write", out); goto done; }
  printf("wrote %s: %.0f s of SUMO traffic, at most %zu vehicles on the road; %s\n", out, t_end, peak, report);
done:
  if (rc) {
    cli_report("traffic", &err);
    remove(tmp);
  }
  free(buf);
  wvbi_traffic_source_free(&src);
  wvbi_scenario_free(s);
  return cli_exit_code(rc);
}
