/* wvbi modes SCENARIO.yaml --out DIR: frequencies.csv, shapes.csv, modes.gp, modes.png. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "wvbi/io.h"

static const char *modes_help = "usage: wvbi modes SCENARIO.yaml [--out DIR] [--no-plot]\n"
                                "\n"
                                "Builds the bridge modes of the scenario and writes in DIR (default: the\n"
                                "scenario's output folder + /modes):\n"
                                "  frequencies.csv  mode,frequency_hz,damping_ratio,kind\n"
                                "  shapes.csv       x_m then p_<mode>,h_<mode>,alpha_<mode> (mass-normalised)\n"
                                "  modes.gp         gnuplot script of the first six modes, and modes.png\n"
                                "Both CSV files can be re-imported with bridge.model: import.\n";

static char *plot_script(const wvbi_scenario *s, const wvbi_modes *m) {
  size_t cap = 16384, n = 0;
  char *buf = malloc(cap);
  if (!buf) return NULL;
#define P(...) n += (size_t)snprintf(buf + n, cap - n, __VA_ARGS__)
  P("# Mode shapes of %s: edit and rerun with `gnuplot modes.gp`.\n", s->name);
  P("set terminal pngcairo size 1400,900 font ',10'\nset output 'modes.png'\n");
  P("set datafile separator ','\nset key off\nset grid\nset xlabel 'x from A1 [m]'\n");
  P("set xrange [%g:%g]\n", m->x[0], m->x[m->n_nodes - 1]);
  P("set multiplot layout 3,2 title 'First modes of %s'\n", s->name);
  wvbi_fe_deck d;
  if (s->bridge.model != WVBI_BRIDGE_IMPORT && wvbi_adapt_fe_deck(s, &d, NULL) == 0) {
    for (size_t k = 0; k < d.n_supports && n + 256 < cap; k++)
      P("set arrow %zu from %g, graph 0 to %g, graph 1 nohead dt 3 lc rgb '#999999'\n", k + 1, d.supports[k].x,
        d.supports[k].x);
    wvbi_adapt_fe_deck_free(&d);
  }
  const size_t shown = m->n_modes < 6 ? m->n_modes : 6;
  for (size_t j = 0; j < shown; j++) {
    int comp = m->kind[j] == WVBI_MODE_LATERAL ? 0 : m->kind[j] == WVBI_MODE_TORSIONAL ? 2 : 1;
    size_t col = 2 + 3 * j + (size_t)comp;
    P("set title 'Mode %zu: %.3f Hz, %s'\n", j + 1, m->freq_hz[j], wvbi_bridge_mode_kind_str(m->kind[j]));
    P("set ylabel '%s_%zu'\n", comp == 0 ? "p" : comp == 1 ? "h" : "alpha", j + 1);
    P("plot 'shapes.csv' every ::1 using 1:%zu with lines lw 2 lc rgb '#1f77b4'\n", col);
  }
  P("unset multiplot\n");
#undef P
  return buf;
}

int cli_modes(int argc, char **argv) {
  static const cli_option opts[2] = {{"out", 1}, {"no-plot", 0}};
  const char *val[2], *scenario = NULL;
  size_t n_pos = 0;
  int prc = cli_parse(argc, argv, "modes", opts, 2, modes_help, val, &scenario, 1, &n_pos);
  if (prc) return prc < 0 ? CLI_OK : prc;
  const char *out = val[0];
  const int plot = val[1] == NULL;
  if (!scenario) {
    fputs(modes_help, stderr);
    return CLI_USAGE;
  }
  wvbi_error err = {0};
  wvbi_scenario *s = NULL;
  wvbi_modes *m = NULL;
  char *dir = NULL, *fcsv = NULL, *scsv = NULL, *gp = NULL;
  int rc = wvbi_scenario_load(scenario, &s, &err);
  if (!rc) rc = wvbi_adapt_modes(s, &m, &err);
  if (rc) goto done;
  dir = out ? strdup(out) : wvbi_core_path_join(s->output.dir, "modes");
  if ((rc = wvbi_core_mkdir_p(dir, &err))) goto done;
  fcsv = wvbi_core_path_join(dir, "frequencies.csv");
  scsv = wvbi_core_path_join(dir, "shapes.csv");
  if ((rc = wvbi_bridge_modes_export(m, fcsv, scsv, &err))) goto done;
  printf("wrote %s (%zu modes) and %s (%zu nodes)\n", fcsv, m->n_modes, scsv, m->n_nodes);
  for (size_t j = 0; j < m->n_modes && j < 12; j++)
    printf("  mode %2zu  %7.4f Hz  %s\n", j + 1, m->freq_hz[j], wvbi_bridge_mode_kind_str(m->kind[j]));
  if (m->n_modes > 12) printf("  ... %zu more up to %.3f Hz\n", m->n_modes - 12, m->freq_hz[m->n_modes - 1]);
  gp = plot_script(s, m);
  char *gp_path = wvbi_core_path_join(dir, "modes.gp");
  if (gp && gp_path && !(rc = wvbi_io_write_text(gp_path, gp, &err)) && plot) {
    wvbi_error perr = {0};
    if (wvbi_io_run_gnuplot(dir, "modes.gp", &perr))
      cli_report("modes", &perr);
    else
      printf("wrote %s/modes.png\n", dir);
  }
  free(gp_path);
done:
  if (rc) cli_report("modes", &err);
  free(dir);
  free(fcsv);
  free(scsv);
  free(gp);
  wvbi_bridge_modes_free(m);
  wvbi_scenario_free(s);
  return cli_exit_code(rc);
}
