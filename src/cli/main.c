/* wvbi: wind-vehicle-bridge interaction on long-span bridges. */
#include <ctype.h>
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"
#include "wvbi/sweep.h"

typedef struct cli_command {
  const char *name;
  int (*run)(int argc, char **argv);
  const char *summary;
} cli_command;

static const cli_command commands[] = {
    {"check", cli_check, "validate a scenario and print what would run"},
    {"modes", cli_modes, "write the bridge modes (frequencies, shapes, plot)"},
    {"pavement", cli_pavement, "write one record of the random road surface"},
    {"wind", cli_wind, "write one record of the turbulent wind field"},
    {"run", cli_run, "run the analysis: safety and comfort ratios with record statistics"},
    {"assess-accel", cli_assess_accel, "ISO 2631 weighted RMS of a measured acceleration record"},
    {"traffic", cli_traffic, "SUMO traffic: record it for replay, inspect the deck in the network, build demand"},
    {"sweep", cli_sweep, "sweep scenarios over wind speeds, speeds, roads, ... (threads, MPI, resume)"},
};

static void usage(FILE *f) {
  fprintf(f, "usage: wvbi <command> [options]\n"
             "\n"
             "Wind-vehicle-bridge interaction with random road surfaces and real traffic.\n"
             "\n"
             "commands:\n");
  for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
    fprintf(f, "  %-13s %s\n", commands[i].name, commands[i].summary);
  fprintf(f, "\n"
             "options:\n"
             "  -h, --help     this help; 'wvbi <command> --help' for a command\n"
             "  --version      print the version\n"
             "\n"
             "exit codes: 0 success, 1 failure while running, 2 bad usage or bad input\n"
             "docs: README.md, docs/scenario.md, docs/model.md\n");
}

int cli_is_help(const char *arg) { return strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0; }

long cli_parse_long(const char *text, const char *option) {
  long long v = 0;
  if (wvbi_core_parse_integer(text, LONG_MIN, LONG_MAX, &v)) {
    fprintf(stderr, "wvbi: %s: expected an integer, found '%s'\n", option, text);
    exit(CLI_USAGE);
  }
  return (long)v;
}

uint64_t cli_parse_seed(const char *text, const char *option) {
  unsigned long long v = 0;
  if (wvbi_core_parse_unsigned(text, UINT64_MAX, &v)) {
    fprintf(stderr, "wvbi: %s: expected an integer in [0, %llu], found '%s'\n", option, (unsigned long long)UINT64_MAX,
            text);
    exit(CLI_USAGE);
  }
  return (uint64_t)v;
}

double cli_parse_double(const char *text, const char *option) {
  double v = 0;
  if (wvbi_core_parse_number(text, &v)) {
    fprintf(stderr, "wvbi: %s: expected a decimal number, found '%s'\n", option, text);
    exit(CLI_USAGE);
  }
  return v;
}

/* A mean wind speed U in [0, 100] m/s, the range of wind.mean_speed_ms. */
double cli_parse_wind_speed(const char *text, const char *option) {
  const double v = cli_parse_double(text, option);
  if (!(v >= 0 && v <= 100)) {
    fprintf(stderr, "wvbi: %s: expected a wind speed in [0, 100] m/s (as wind.mean_speed_ms), found '%s'\n", option,
            text);
    exit(CLI_USAGE);
  }
  return v;
}

int cli_parse(int argc, char **argv, const char *cmd, const cli_option *opts, size_t n_opts, const char *help,
              const char **values, const char **pos, size_t max_pos, size_t *n_pos) {
  struct option lo[33];
  if (n_opts > 31) n_opts = 31;
  for (size_t i = 0; i < n_opts; i++) {
    lo[i] = (struct option){opts[i].name, opts[i].has_value ? required_argument : no_argument, NULL, (int)(256 + i)};
    values[i] = NULL;
  }
  lo[n_opts] = (struct option){"help", no_argument, NULL, 'h'};
  lo[n_opts + 1] = (struct option){NULL, 0, NULL, 0};
  optind = 1;
  opterr = 0;
  for (;;) {
    const int c = getopt_long(argc, argv, ":h", lo, NULL);
    if (c == -1) break;
    if (c == 'h') {
      fputs(help, stdout);
      return -1;
    }
    if (c == '?' || c == ':') {
      const char *a = argv[optind - 1];
      if (c == ':')
        fprintf(stderr, "wvbi %s: option '%s' needs a value\n\n%s", cmd, a, help);
      else
        fprintf(stderr, "wvbi %s: unknown or ambiguous option '%s'\n\n%s", cmd, a, help);
      return CLI_USAGE;
    }
    values[c - 256] = opts[c - 256].has_value ? optarg : "";
  }
  *n_pos = 0;
  for (int i = optind; i < argc; i++) {
    if (*n_pos == max_pos) {
      fprintf(stderr, "wvbi %s: unexpected argument '%s'\n\n%s", cmd, argv[i], help);
      return CLI_USAGE;
    }
    pos[(*n_pos)++] = argv[i];
  }
  return CLI_OK;
}

int cli_exit_code(int status) {
  if (status == WVBI_OK) return CLI_OK;
  return status == WVBI_EINPUT ? CLI_USAGE : CLI_FAIL;
}

void cli_warn_coupling(const char *cmd, const wvbi_sweep_report *rep) {
  if (rep && rep->steps_at_max_iter > 0)
    fprintf(stderr,
            "wvbi %s: warning: %ld step(s) in %zu analysis(es) stopped the coupling iteration at "
            "analysis.coupling_max_iter above analysis.coupling_tol: their bridge state is less accurate than the "
            "tolerance (manifest.yaml, coupling)\n",
            cmd, rep->steps_at_max_iter, rep->analyses_at_max_iter);
}

void cli_report(const char *cmd, const wvbi_error *err) {
  const char *m = err->msg;
  /* Multi-line messages (scenario errors) are printed one line each. */
  while (*m) {
    const char *nl = strchr(m, '\n');
    int n = nl ? (int)(nl - m) : (int)strlen(m);
    fprintf(stderr, "wvbi %s: %.*s\n", cmd, n, m);
    m += n + (nl ? 1 : 0);
  }
}

volatile int cli_stop = 0;
static volatile sig_atomic_t watched; /* the command watches cli_stop */
static volatile sig_atomic_t caught;  /* a signal stopped a program */

void cli_stop_on_signal(void) { watched = 1; }

static void on_signal(int sig) {
  const int n = wvbi_core_children_stop(sig);
  cli_stop = 1;
  if (n)
    caught = 1;
  else if (!watched) { /* nothing to stop: the signal's default action */
    signal(sig, SIG_DFL);
    raise(sig);
  }
}

static void catch_signals(void) {
  struct sigaction sa = {.sa_handler = on_signal, .sa_flags = SA_RESTART};
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
}

int main(int argc, char **argv) {
  /* SUMO finds its XML schemas (package sumo-tools) through SUMO_HOME. */
  if (!getenv("SUMO_HOME") && access("/usr/share/sumo/data", F_OK) == 0) setenv("SUMO_HOME", "/usr/share/sumo", 0);
  if (argc < 2) {
    usage(stderr);
    return CLI_USAGE;
  }
  if (cli_is_help(argv[1])) {
    usage(stdout);
    return CLI_OK;
  }
  if (strcmp(argv[1], "--version") == 0) {
    printf("wvbi %s (physics version %d)\n", WVBI_VERSION, WVBI_PHYSICS_VERSION);
    return CLI_OK;
  }
  for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
    if (strcmp(argv[1], commands[i].name) == 0) {
      catch_signals();
      const int rc = commands[i].run(argc - 1, argv + 1);
      /* a stopped program is a failure even where the command went on without it (a plot) */
      if (caught && rc == CLI_OK) {
        fprintf(stderr, "wvbi %s: interrupted\n", commands[i].name);
        return CLI_FAIL;
      }
      return rc;
    }
  fprintf(stderr, "wvbi: unknown command '%s'\n\n", argv[1]);
  usage(stderr);
  return CLI_USAGE;
}
