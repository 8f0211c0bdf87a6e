/* wvbi sweep: several scenarios over wind speeds, driving speeds, roads,
 * correlations and wheel radii, with threads, MPI and resume. */
#include <math.h>
#include <mpi.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "wvbi/sweep.h"

static const char *sweep_help =
    "usage: wvbi sweep SCENARIO.yaml [SCENARIO.yaml ...] --wind-speeds A:B:STEP|U1,U2,... --records N --out DIR\n"
    "                  [--speeds-kmh A:B:STEP] [--roads perfect,A,B] [--correlations isotropic,full,none]\n"
    "                  [--wheel-radius 0,0.3] [--resume] [--threads T]\n"
    "\n"
    "Runs every case (scenario x wind speed x road x correlation x wheel radius x\n"
    "driving speed for convoy scenarios) on records 1..N, reusing the wind factors\n"
    "per U, the wind record and buffeting forces per (U, record), the pavement per\n"
    "(road, correlation, record) and one SUMO run per scenario (replayed). Writes in DIR:\n"
    "  cases.csv       one row per case and record with its peak ratios\n"
    "  summary.csv     per case and ratio: mean, std, bootstrap 95 % interval, W95\n"
    "  cwc.csv         critical driving speeds of convoy scenarios (paper §5.1 rules)\n"
    "  comparison.csv  per-vehicle ratios by scenario, U and class (convoy and stochastic swept)\n"
    "  cwc.png, ratios_options.png, comparison.png and their gnuplot scripts\n"
    "--records auto adds records in rounds until every case's ratios named in\n"
    "assessment.auto_ratios meet assessment.target_w95 (at most analysis.max_records).\n"
    "Every finished analysis is kept in DIR/cases/ as it completes: --resume skips\n"
    "them after an interruption. Failed analyses are recorded (r####.failed) and the\n"
    "sweep goes on; the exit code is 1 when some failed. Under mpirun the records are\n"
    "shared out over the ranks: mpirun -np 4 wvbi sweep ...\n";

static volatile int stop_flag = 0;
static void on_signal(int sig) {
  (void)sig;
  stop_flag = 1;
}

int cli_sweep(int argc, char **argv) {
  wvbi_sweep_options o;
  memset(&o, 0, sizeof o);
  const char *records = NULL;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    const char *val = i + 1 < argc ? argv[i + 1] : NULL;
    if (cli_is_help(a)) { fputs(sweep_help, stdout); return CLI_OK; }
    else if (!strcmp(a, "--wind-speeds") && val) { if (cli_parse_list(val, o.u, &o.n_u, 64)) goto bad_value; i++; }
    else if (!strcmp(a, "--speeds-kmh") && val) { if (cli_parse_list(val, o.v, &o.n_v, 64)) goto bad_value; i++; }
    else if (!strcmp(a, "--wheel-radius") && val) { if (cli_parse_list(val, o.rw, &o.n_rw, 8)) goto bad_value; i++; }
    else if (!strcmp(a, "--roads") && val) {
      char buf[256];
      snprintf(buf, sizeof buf, "%s", val);
      for (char *t = strtok(buf, ","); t && o.n_roads < 8; t = strtok(NULL, ",")) {
        if (!(strlen(t) == 1 && t[0] >= 'A' && t[0] <= 'H') && strcmp(t, "perfect")) goto bad_value;
        snprintf(o.roads[o.n_roads++], 16, "%s", t);
      }
      i++;
    } else if (!strcmp(a, "--correlations") && val) {
      char buf[256];
      snprintf(buf, sizeof buf, "%s", val);
      for (char *t = strtok(buf, ","); t && o.n_corr < 3; t = strtok(NULL, ",")) {
        if (!strcmp(t, "isotropic")) o.corr[o.n_corr++] = WVBI_CORR_ISOTROPIC;
        else if (!strcmp(t, "full")) o.corr[o.n_corr++] = WVBI_CORR_FULL;
        else if (!strcmp(t, "none")) o.corr[o.n_corr++] = WVBI_CORR_NONE;
        else goto bad_value;
      }
      i++;
    } else if (!strcmp(a, "--records") && val) { records = val; i++; }
    else if (!strcmp(a, "--out") && val) { o.out = val; i++; }
    else if (!strcmp(a, "--threads") && val) { o.threads = (int)cli_parse_long(val, "--threads"); i++; }
    else if (!strcmp(a, "--resume")) o.resume = 1;
    else if (a[0] != '-' && o.n_scenarios < 16) o.scenarios[o.n_scenarios++] = a;
    else { fprintf(stderr, "wvbi sweep: unexpected argument '%s'\n\n%s", a, sweep_help); return CLI_USAGE; }
    continue;
  bad_value:
    fprintf(stderr, "wvbi sweep: %s: bad value '%s'\n\n%s", a, val, sweep_help);
    return CLI_USAGE;
  }
  /* Axes not given on the command line come from the first scenario's sweep section. */
  if (o.n_scenarios) {
    wvbi_error e0 = {0};
    wvbi_scenario *s0 = NULL;
    if (wvbi_scenario_load(o.scenarios[0], &s0, &e0) == 0) {
      if (!o.n_u) { o.n_u = s0->sweep.n_u; memcpy(o.u, s0->sweep.u, sizeof o.u); }
      if (!o.n_v) { o.n_v = s0->sweep.n_v; memcpy(o.v, s0->sweep.v, sizeof o.v); }
      if (!o.n_rw) { o.n_rw = s0->sweep.n_rw; memcpy(o.rw, s0->sweep.rw, sizeof o.rw); }
      if (!o.n_roads) { o.n_roads = s0->sweep.n_roads; memcpy(o.roads, s0->sweep.roads, sizeof o.roads); }
      if (!o.n_corr) { o.n_corr = s0->sweep.n_corr; memcpy(o.corr, s0->sweep.corr, sizeof o.corr); }
    }
    wvbi_scenario_free(s0);
  }
  if (!o.n_scenarios || !o.n_u || !records || !o.out) {
    fprintf(stderr, "wvbi sweep: scenarios, --wind-speeds, --records and --out are required\n\n%s", sweep_help);
    return CLI_USAGE;
  }
  if (!strcmp(records, "auto")) {
    /* rounds of records until every case meets its scenario's W95 targets, at
     * most analysis.max_records of the first scenario */
    wvbi_error e0 = {0};
    wvbi_scenario *s0 = NULL;
    o.records_auto = 1;
    o.records = wvbi_scenario_load(o.scenarios[0], &s0, &e0) == 0 ? s0->analysis.max_records : 100;
    wvbi_scenario_free(s0);
  } else {
    long n = cli_parse_long(records, "--records");
    if (n < 1) { fprintf(stderr, "wvbi sweep: --records: expected N or auto, N >= 1\n"); return CLI_USAGE; }
    o.records = (size_t)n;
  }
  if (!o.n_corr) o.corr[o.n_corr++] = WVBI_CORR_ISOTROPIC;
  if (!o.n_rw) o.rw[o.n_rw++] = 0.0;
  if (o.threads < 1) o.threads = 1;
  o.stop = &stop_flag;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  wvbi_error err = {0};
  size_t failed = 0;
  int rc = wvbi_sweep_run(&o, &failed, &err);
  if (rank == 0) {
    if (rc) cli_report("sweep", &err);
    else printf("wrote %s: cases.csv, summary.csv, cwc.csv%s%s\n", o.out, failed ? "; failed analyses: " : "",
                failed ? "see cases/*/r*.failed" : "");
  }
  MPI_Finalize();
  if (rc) return cli_exit_code(rc);
  return failed ? CLI_FAIL : CLI_OK;
}
