/* wvbi sweep: several scenarios over wind speeds, driving speeds, roads,
 * correlations and wheel radii, with threads, MPI ranks and resume. */
#include <cblas.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "wvbi/sweep.h"
#ifdef WVBI_MPI
#include "wvbi/sweep_mpi.h"
#endif

static const char *sweep_help =
    "usage: wvbi sweep SCENARIO.yaml [SCENARIO.yaml ...] --wind-speeds A:B:STEP|U1,U2,... --records N --out DIR\n"
    "                  [--speeds-kmh A:B:STEP] [--roads perfect,A,B] [--correlations isotropic,full,none]\n"
    "                  [--wheel-radius 0,0.3] [--resume] [--threads T] [--max-memory SIZE]\n"
    "\n"
    "Runs every case (scenario x wind speed x road x correlation x wheel radius x\n"
    "driving speed for convoy scenarios) on records 1..N, reusing the wind factors\n"
    "per U, the wind record and buffeting forces per (U, record), the pavement per\n"
    "(road, correlation, wheel radius, record) and one SUMO run per scenario\n"
    "(replayed). Axes not\n"
    "given come from the first scenario's sweep section, else each scenario's own\n"
    "values. Writes in DIR:\n"
    "  cases.csv       one row per case and record with its peak ratios\n"
    "  summary.csv     per case and ratio: mean, std, bootstrap 95 % interval, W95\n"
    "  w95.csv         normalised interval width against the number of records\n"
    "  cwc.csv         critical driving speeds of convoy scenarios (paper §5.1 rules)\n"
    "  comparison.csv  per-vehicle ratios by scenario, U and class (convoy and stochastic swept)\n"
    "  manifest.yaml, cwc.png, ratios_options.png, w95.png, comparison.png and their gnuplot scripts\n"
    "--records auto adds records in rounds until every case's ratios named in\n"
    "assessment.auto_ratios meet assessment.target_w95 (at most analysis.max_records).\n"
    "Every finished analysis is kept in DIR/cases/ as it completes: --resume skips\n"
    "them after an interruption. Failed analyses are recorded (r####.failed) and the\n"
    "sweep goes on; the exit code is 1 when some failed. Under mpirun the records are\n"
    "shared out over the ranks: mpirun -np 4 wvbi sweep ...\n"
    "Before it starts, it prints the memory and the order of the time it needs and\n"
    "refuses (exit 2) when the memory exceeds what the machine has, or --max-memory.\n"
    "A folder that holds the analyses of an earlier sweep needs --resume (the\n"
    "analyses are reused only where their content key matches) or another --out.\n";

enum { O_U, O_V, O_RW, O_ROADS, O_CORR, O_RECORDS, O_OUT, O_THREADS, O_RESUME, O_MEM, N_OPT };
static const cli_option sweep_opts[N_OPT] = {
    {"wind-speeds", 1}, {"speeds-kmh", 1}, {"wheel-radius", 1}, {"roads", 1},  {"correlations", 1},
    {"records", 1},     {"out", 1},        {"threads", 1},      {"resume", 0}, {"max-memory", 1}};

static int sweep_main(wvbi_sweep_request *q, int *argc, char ***argv) {
  wvbi_sweep_options *o = wvbi_sweep_request_options(q);
  int rank = 0;
#ifdef WVBI_MPI
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided);
  MPI_Comm world = MPI_COMM_WORLD;
  const wvbi_sweep_comm comm = wvbi_sweep_mpi_comm(&world);
  o->comm = &comm;
  rank = comm.rank;
#else
  (void)argc;
  (void)argv;
#endif
  /* One BLAS thread: the same summation order, hence the same bytes, for any
   * thread or rank count (parallelism is over analyses). */
  openblas_set_num_threads(1);
  o->quiet = rank != 0;
  cli_stop_on_signal(); /* the analyses stop, the finished ones are kept */
  wvbi_error err = {0};
  int rc = wvbi_sweep_request_run(q, &err);
  const wvbi_sweep_report *rep = wvbi_sweep_request_report(q);
  if (rank == 0) {
    if (rc)
      cli_report("sweep", &err);
    else if (rep->interrupted)
      fprintf(stderr,
              "wvbi sweep: interrupted: the finished analyses are kept (results of %zu complete record(s) written); "
              "rerun with --resume\n",
              rep->n_records);
    else {
      printf("wrote %s: cases.csv, summary.csv, cwc.csv%s%s\n", o->out, rep->n_failed ? "; failed analyses: " : "",
             rep->n_failed ? "see cases/*/r*.failed" : "");
      cli_warn_coupling("sweep", rep);
    }
  }
  const int failed = !rc && (rep->n_failed > 0 || rep->interrupted);
#ifdef WVBI_MPI
  MPI_Finalize();
#endif
  if (rc) return cli_exit_code(rc);
  return failed ? CLI_FAIL : CLI_OK;
}

int cli_sweep(int argc, char **argv) {
  const char *val[N_OPT], *pos[16];
  size_t n_pos = 0;
  int prc = cli_parse(argc, argv, "sweep", sweep_opts, N_OPT, sweep_help, val, pos, 16, &n_pos);
  if (prc) return prc < 0 ? CLI_OK : prc;
  if (!n_pos || !val[O_RECORDS] || !val[O_OUT]) {
    fprintf(stderr,
            "wvbi sweep: scenarios, --records and --out are required (and --wind-speeds, unless each scenario has "
            "sweep.wind_speeds_ms)\n\n%s",
            sweep_help);
    return CLI_USAGE;
  }
  wvbi_error err = {0};
  wvbi_sweep_request *q = wvbi_sweep_request_create();
  if (!q) return CLI_FAIL;
  int rc = WVBI_OK;
  for (size_t i = 0; i < n_pos && !rc; i++) rc = wvbi_sweep_request_set(q, "scenario", pos[i], &err);
  static const char *const keys[N_OPT] = {"--wind-speeds",  "--speeds-kmh", "--wheel-radius", "--roads",
                                          "--correlations", "--records",    "--out",          "--threads",
                                          "--resume",       "--max-memory"};
  for (int k = 0; k < N_OPT && !rc; k++)
    if (val[k]) rc = wvbi_sweep_request_set(q, keys[k], val[k], &err);
  wvbi_sweep_request_options(q)->stop = &cli_stop;
  if (!rc) rc = wvbi_sweep_request_prepare(q, &err);
  if (rc) {
    cli_report("sweep", &err);
    wvbi_sweep_request_free(q);
    return cli_exit_code(rc);
  }
  rc = sweep_main(q, &argc, &argv);
  wvbi_sweep_request_free(q);
  return rc;
}
