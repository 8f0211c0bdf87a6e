/* The wvbi command: shared helpers of the subcommands. */
#ifndef WVBI_CLI_H
#define WVBI_CLI_H

#include <stdint.h>

#include "wvbi/adapt.h"
#include "wvbi/core.h"
#include "wvbi/scenario.h"

/* Exit codes: 0 success, 1 failure while running, 2 bad usage or bad input. */
enum { CLI_OK = 0, CLI_FAIL = 1, CLI_USAGE = 2 };

int cli_check(int argc, char **argv);
int cli_modes(int argc, char **argv);
int cli_pavement(int argc, char **argv);
int cli_wind(int argc, char **argv);
int cli_run(int argc, char **argv);
int cli_assess_accel(int argc, char **argv);
int cli_traffic(int argc, char **argv);
int cli_sweep(int argc, char **argv);

/* SIGINT and SIGTERM (main.c, for every command) stop the programs wvbi
 * started (ccx, gnuplot, SUMO's tools: each in its own process group, so a
 * Ctrl-C reaches them only through wvbi), whose waits then fail as
 * interrupted, and set cli_stop. A command that watches cli_stop (run and
 * sweep: their analyses stop) says so with cli_stop_on_signal(); in any other
 * command a signal that found no program to stop ends the process as it
 * would have without a handler. */
extern volatile int cli_stop;
void cli_stop_on_signal(void);

/* Exit code of a library status. */
int cli_exit_code(int status);
/* Prints err to stderr prefixed with "wvbi <cmd>: " (multi-line messages kept). */
void cli_report(const char *cmd, const wvbi_error *err);
struct wvbi_sweep_report;
/* A warning on stderr when steps stopped the coupling iteration at max_iter. */
void cli_warn_coupling(const char *cmd, const struct wvbi_sweep_report *rep);
/* Parses an integer option value; exits 2 with a message when it is not one. */
long cli_parse_long(const char *text, const char *option);
double cli_parse_double(const char *text, const char *option);
/* A mean wind speed in [0, 100] m/s, else exit 2 with a message. */
double cli_parse_wind_speed(const char *text, const char *option);
/* A master seed: every digit of an integer in [0, 2^64 - 1]; exits 2 otherwise. */
uint64_t cli_parse_seed(const char *text, const char *option);
/* One option of a command: its long name and whether it takes a value. */
typedef struct cli_option {
  const char *name;
  int has_value;
} cli_option;

/* Parses argv (argv[0]: the command) with getopt_long against the command's
 * table of options (--opt value, --opt=value, unambiguous abbreviations, -h or
 * --help): values[i] is option i's value ("" for a flag given, NULL when
 * absent; the last one given wins); the other arguments go to pos, at most
 * max_pos. Returns CLI_OK, CLI_USAGE after printing the problem and the help
 * on stderr, or -1 after printing the help on stdout. */
int cli_parse(int argc, char **argv, const char *cmd, const cli_option *opts, size_t n_opts, const char *help,
              const char **values, const char **pos, size_t max_pos, size_t *n_pos);
/* 1 when argv[i] is -h or --help. */
int cli_is_help(const char *arg);

#endif
