/* wvbi: wind-vehicle-bridge interaction on long-span bridges. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"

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
    {"traffic", cli_traffic, "record the trajectories of a SUMO run for replay"},
    {"sweep", cli_sweep, "sweep scenarios over wind speeds, speeds, roads, ... (threads, MPI, resume)"},
};

static void usage(FILE *f) {
  fprintf(f,
          "usage: wvbi <command> [options]\n"
          "\n"
          "Wind-vehicle-bridge interaction with random road surfaces and real traffic.\n"
          "\n"
          "commands:\n");
  for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
    fprintf(f, "  %-13s %s\n", commands[i].name, commands[i].summary);
  fprintf(f,
          "\n"
          "options:\n"
          "  -h, --help     this help; 'wvbi <command> --help' for a command\n"
          "  --version      print the version\n"
          "\n"
          "exit codes: 0 success, 1 failure while running, 2 bad usage or bad input\n"
          "docs: README.md, docs/scenario.md, docs/model.md\n");
}

int cli_is_help(const char *arg) { return strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0; }

long cli_parse_long(const char *text, const char *option) {
  char *end = NULL;
  long v = strtol(text, &end, 10);
  if (end == text || *end != '\0') {
    fprintf(stderr, "wvbi: %s: expected an integer, found '%s'\n", option, text);
    exit(CLI_USAGE);
  }
  return v;
}

double cli_parse_double(const char *text, const char *option) {
  char *end = NULL;
  double v = strtod(text, &end);
  if (end == text || *end != '\0' || !isfinite(v)) {
    fprintf(stderr, "wvbi: %s: expected a number, found '%s'\n", option, text);
    exit(CLI_USAGE);
  }
  return v;
}

int cli_parse_list(const char *t, double *v, size_t *n, size_t max) {
  double a, b, c;
  *n = 0;
  if (strchr(t, ':') && sscanf(t, "%lf:%lf:%lf", &a, &b, &c) == 3) {
    if (!(c > 0) || b < a) return -1;
    for (double x = a; x <= b + 1e-9 && *n < max; x += c) v[(*n)++] = x;
    return *n ? 0 : -1;
  }
  const char *p = t;
  while (*p && *n < max) {
    char *end;
    double x = strtod(p, &end);
    if (end == p || !isfinite(x) || x < 0) return -1;
    v[(*n)++] = x;
    if (*end == ',') p = end + 1;
    else if (*end == '\0') break;
    else return -1;
  }
  return *n ? 0 : -1;
}

int cli_exit_code(int status) {
  if (status == WVBI_OK) return CLI_OK;
  return status == WVBI_EINPUT ? CLI_USAGE : CLI_FAIL;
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

int main(int argc, char **argv) {
  if (argc < 2) {
    usage(stderr);
    return CLI_USAGE;
  }
  if (cli_is_help(argv[1])) {
    usage(stdout);
    return CLI_OK;
  }
  if (strcmp(argv[1], "--version") == 0) {
    printf("wvbi %s\n", WVBI_VERSION);
    return CLI_OK;
  }
  for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
    if (strcmp(argv[1], commands[i].name) == 0) return commands[i].run(argc - 1, argv + 1);
  fprintf(stderr, "wvbi: unknown command '%s'\n\n", argv[1]);
  usage(stderr);
  return CLI_USAGE;
}
