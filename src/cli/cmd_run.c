/* wvbi run SCENARIO.yaml: the whole W-VBI analysis (paper Stages 1-3) of one
 * scenario at one mean wind speed, over its driving speeds and N_r records:
 * the one-scenario, one-U sweep that also keeps every vehicle's and every deck
 * point's ratios. */
#include <cblas.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "wvbi/sweep.h"

static const char *run_help =
    "usage: wvbi run SCENARIO.yaml [--out DIR] [--records N|auto] [--wind-speed U]\n"
    "                [--speed-kmh V | --speed-kmh A:B:STEP] [--seed S] [--max-memory SIZE] [--setup-only]\n"
    "\n"
    "Runs the analysis of the scenario: for each record (one wind and pavement\n"
    "realisation) and each driving speed (a case), the coupled dynamics and the\n"
    "assessment, then the record statistics. Writes in DIR (default: output.dir):\n"
    "  vehicles.csv   one row per vehicle per record: accident and comfort ratios\n"
    "                 (removed = 1: SUMO removed or teleported it before the end of the road)\n"
    "  deck.csv       pedestrian ratios at every deck node on the centre and edge lines\n"
    "  cases.csv      peak ratios per case and record\n"
    "  summary.csv    per case and ratio: mean, std, bootstrap 95 % interval, W95 (Eq. 20)\n"
    "  w95.csv        normalised interval width against the number of records\n"
    "  cwc.csv        critical driving speeds (convoy traffic)\n"
    "  manifest.yaml  resolved scenario, versions, seeds, timings\n"
    "  plots: ratios_vs_speed.png (Fig. 5), w95.png (Fig. 8), deck_profile.png (Fig. 12a)\n"
    "Finished analyses are kept in DIR/cases/; Ctrl-C stops after writing them.\n"
    "With a second core, a second thread assesses the comfort of the vehicles that\n"
    "left the road while the dynamics go on (the same results).\n"
    "Before it starts, it prints the memory and the order of the time it needs and\n"
    "refuses (exit 2) when the memory exceeds what the machine has, or --max-memory\n"
    "(bytes, or with K, M, G). --setup-only stops after the set-up (the checks,\n"
    "modes, wind factors and SUMO's recording), before the first analysis: exit 0\n"
    "when the run would start.\n"
    "Formats: docs/formats.md.\n";

enum { O_OUT, O_RECORDS, O_WIND_SPEED, O_SPEED, O_SEED, O_MEM, O_SETUP, N_OPT };
static const cli_option run_opts[N_OPT] = {{"out", 1},  {"records", 1},    {"wind-speed", 1}, {"speed-kmh", 1},
                                           {"seed", 1}, {"max-memory", 1}, {"setup-only", 0}};

static void print_summary(const wvbi_results_set *rs) {
  printf("mean peak ratios over %zu record(s) at U = %g m/s (>= 1: unsafe or uncomfortable):\n", rs->n_records,
         rs->u[0]);
  printf("  %8s %9s %9s %9s %9s %9s %9s %9s\n", "V [km/h]", "accident", "overturn", "sideslip", "comf_cen", "comf_drv",
         "ped_lat", "ped_vert");
  for (size_t i = 0; i < rs->n_cases; i++) {
    printf("  %8g", rs->cases[i].V);
    for (int k = 0; k < WVBI_N_RATIOS; k++) {
      wvbi_stats st;
      printf(" %9.3f", wvbi_results_stats(rs, i, k, rs->n_records, 0, &st) ? 0.0 : st.mean);
    }
    printf("\n");
  }
}

int cli_run(int argc, char **argv) {
  const char *val[N_OPT], *scenario = NULL;
  size_t n_pos = 0;
  int prc = cli_parse(argc, argv, "run", run_opts, N_OPT, run_help, val, &scenario, 1, &n_pos);
  if (prc) return prc < 0 ? CLI_OK : prc;
  if (!scenario) {
    fputs(run_help, stderr);
    return CLI_USAGE;
  }
  wvbi_error err = {0};
  wvbi_sweep_request *q = wvbi_sweep_request_create();
  if (!q) return CLI_FAIL;
  int rc = wvbi_sweep_request_set(q, "mode", "run", &err);
  if (!rc) rc = wvbi_sweep_request_set(q, "scenario", scenario, &err);
  static const char *const keys[N_OPT] = {"--out",  "--records",    "--wind-speed", "--speed-kmh",
                                          "--seed", "--max-memory", "--setup-only"};
  for (int k = 0; k < N_OPT && !rc; k++)
    if (val[k]) rc = wvbi_sweep_request_set(q, keys[k], val[k], &err);
  wvbi_sweep_options *o = wvbi_sweep_request_options(q);
  o->stop = &cli_stop;
  if (!rc) rc = wvbi_sweep_request_prepare(q, &err);
  if (!rc) {
    fprintf(stderr, "wvbi run: %s, U = %g m/s, %s records; preparing the wind field...\n", scenario, o->u[0],
            o->records_auto ? "auto" : "fixed");
    /* One BLAS thread, as in a sweep: the same bytes on any machine whatever
     * its core count, and the same as the sweep's case (docs/design.md). */
    openblas_set_num_threads(1);
    cli_stop_on_signal(); /* the analyses stop, the finished ones are kept */
    rc = wvbi_sweep_request_run(q, &err);
  }
  const wvbi_sweep_report *rep = wvbi_sweep_request_report(q);
  if (!rc && rep && o->setup_only) {
    printf("set up %s: %s\n", o->out, rep->stopped);
  } else if (!rc && rep) {
    printf("wrote %s: %zu record(s) x %zu case(s)%s%s\n", o->out, rep->n_records, rep->results.n_cases,
           rep->stopped[0] ? "; stopped: " : "", rep->stopped);
    print_summary(&rep->results);
    cli_warn_coupling("run", rep);
    if (rep->interrupted) rc = WVBI_EIO;
  } else if (rc) {
    cli_report("run", &err);
  }
  wvbi_sweep_request_free(q);
  return cli_exit_code(rc);
}
