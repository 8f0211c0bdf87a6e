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
  static const cli_option opts[3] = {{"out", 1}, {"wind-speed", 1}, {"seed", 1}};
  const char *val[3], *scenario = NULL;
  size_t n_pos = 0;
  int prc = cli_parse(argc - 1, argv + 1, "traffic record", opts, 3, traffic_help, val, &scenario, 1, &n_pos);
  if (prc) return prc < 0 ? CLI_OK : prc;
  const char *out = val[0];
  double U = val[1] ? cli_parse_double(val[1], "--wind-speed") : -1;
  const int seed_given = val[2] != NULL;
  const uint64_t seed = seed_given ? cli_parse_seed(val[2], "--seed") : 0;
  if (!scenario || !out) { fputs(traffic_help, stderr); return CLI_USAGE; }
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
  printf("wrote %s: %.0f s of SUMO traffic; %s\n", out, s->analysis.duration > 0 ? s->analysis.duration : s->wind.duration,
         report);
done:
  if (rc) cli_report("traffic", &err);
  wvbi_bridge_modes_free(m);
  wvbi_scenario_free(s);
  return cli_exit_code(rc);
}
