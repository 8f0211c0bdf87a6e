/* wvbi wind SCENARIO.yaml --wind-speed U --record R: one wind record at points. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "wvbi/io.h"
#include "wvbi/wind.h"

static const char *wind_help =
    "usage: wvbi wind SCENARIO.yaml --record R [--wind-speed U] [--points x1,x2,...] [--out FILE.csv]\n"
    "\n"
    "Generates record R (1, 2, ...) of the turbulent wind field of the scenario at\n"
    "mean speed U (m/s; default wind.mean_speed_ms) over the deck nodes and both\n"
    "approach platforms, and writes it at the requested points (x from A1 in m,\n"
    "interpolated; default: both platform ends and mid-deck) in long format:\n"
    "  t_s,x_m,u_ms,v_ms,w_ms      (u along the mean wind, v along the deck, w up)\n"
    "A gnuplot script beside the CSV draws u, v, w at the points.\n";

static int parse_points(const char *text, double **out, size_t *n, wvbi_error *err) {
  *n = 0;
  *out = malloc((strlen(text) / 2 + 2) * sizeof **out);
  if (!*out) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  const char *p = text;
  while (*p) {
    const char *end = p;
    double v = 0;
    if (wvbi_core_parse_number_prefix(p, &v, &end) || (*end != ',' && *end != '\0'))
      return wvbi_error_set(err, WVBI_EINPUT, "--points: expected numbers separated by commas, found '%s'", text);
    (*out)[(*n)++] = v;
    p = *end == ',' ? end + 1 : end;
  }
  if (*n == 0) return wvbi_error_set(err, WVBI_EINPUT, "--points: expected at least one point");
  return WVBI_OK;
}

static char *plot_script(const char *csv_base, const char *png, size_t np, const double *x) {
  char *buf = malloc(4096 + 128 * np);
  if (!buf) return NULL;
  size_t n = (size_t)sprintf(buf,
                             "# Wind record: edit and rerun with gnuplot.\n"
                             "set terminal pngcairo size 1400,900 font ',10'\nset output '%s'\n"
                             "set datafile separator ','\nset grid\nset key outside right\nset xlabel 't [s]'\n"
                             "set multiplot layout 3,1\n",
                             png);
  const char *lab[3] = {"u (along the mean wind) [m/s]", "v (along the deck) [m/s]", "w (vertical) [m/s]"};
  for (int c = 0; c < 3; c++) {
    n += (size_t)sprintf(buf + n, "set ylabel '%s'\nplot ", lab[c]);
    for (size_t i = 0; i < np; i++)
      n += (size_t)sprintf(buf + n, "%s'%s' every %zu::%zu using 1:%d with lines title 'x = %.0f m'", i ? ", " : "",
                           csv_base, np, i + 1, 3 + c, x[i]);
    n += (size_t)sprintf(buf + n, "\n");
  }
  sprintf(buf + n, "unset multiplot\n");
  return buf;
}

int cli_wind(int argc, char **argv) {
  enum { O_RECORD, O_U, O_POINTS, O_OUT, N_OPT };
  static const cli_option opts[N_OPT] = {{"record", 1}, {"wind-speed", 1}, {"points", 1}, {"out", 1}};
  const char *val[N_OPT], *scenario = NULL;
  size_t n_pos = 0;
  int prc = cli_parse(argc, argv, "wind", opts, N_OPT, wind_help, val, &scenario, 1, &n_pos);
  if (prc) return prc < 0 ? CLI_OK : prc;
  const char *out = val[O_OUT], *pts = val[O_POINTS];
  const long record = val[O_RECORD] ? cli_parse_long(val[O_RECORD], "--record") : -1;
  const int have_u = val[O_U] != NULL;
  double U = have_u ? cli_parse_wind_speed(val[O_U], "--wind-speed") : -1;
  if (!scenario || record < 1) {
    fprintf(stderr, "wvbi wind: %s\n\n%s", !scenario ? "a scenario is required" : "--record R (>= 1) is required",
            wind_help);
    return CLI_USAGE;
  }
  wvbi_error err = {0};
  wvbi_scenario *s = NULL;
  wvbi_modes *m = NULL;
  wvbi_wind_spec sp = {0};
  wvbi_wind_factors *f = NULL;
  wvbi_wind_record *rec = NULL;
  double *px = NULL;
  size_t np = 0;
  char *path = NULL, *dir = NULL;
  wvbi_csv_writer w = {0};
  int rc = wvbi_scenario_load(scenario, &s, &err);
  if (!rc) rc = wvbi_adapt_modes(s, &m, &err);
  if (rc) goto done;
  if (!have_u) U = s->wind.mean_speed;
  if (pts) {
    if ((rc = parse_points(pts, &px, &np, &err))) goto done;
  } else {
    np = 3;
    px = malloc(3 * sizeof *px);
    px[0] = -s->deck.platform_upstream;
    px[1] = s->deck.length / 2;
    px[2] = s->deck.length + s->deck.platform_downstream;
  }
  for (size_t i = 0; i < np; i++)
    if (px[i] < -s->deck.platform_upstream - 1e-9 || px[i] > s->deck.length + s->deck.platform_downstream + 1e-9) {
      rc = wvbi_error_set(&err, WVBI_EINPUT, "--points: x = %g m is outside the road [%g, %g] m", px[i],
                          -s->deck.platform_upstream, s->deck.length + s->deck.platform_downstream);
      goto done;
    }
  if ((rc = wvbi_adapt_wind_spec(s, m, U, &sp, &err))) goto done;
  fprintf(stderr, "wvbi wind: factorising %zu points x %.0f frequencies at U = %g m/s ...\n", sp.n_points,
          floor(sp.cutoff_hz * sp.duration), U);
  if ((rc = wvbi_wind_factors_create(&sp, &f, &err))) goto done;
  if ((rc = wvbi_wind_record_generate(f, (uint64_t)record, &rec, &err))) goto done;
  if (out) {
    path = strdup(out);
    dir = wvbi_core_dirname(out);
  } else {
    dir = strdup(s->output.dir);
    char name[96];
    snprintf(name, sizeof name, "wind_U%g_r%ld.csv", U, record);
    path = wvbi_core_path_join(dir, name);
  }
  if ((rc = wvbi_core_mkdir_p(dir, &err))) goto done;
  if ((rc = wvbi_io_csv_open(&w, path, &err))) goto done;
  static const char *cols[5] = {"t_s", "x_m", "u_ms", "v_ms", "w_ms"};
  for (int c = 0; c < 5; c++) wvbi_io_csv_field_str(&w, cols[c]);
  wvbi_io_csv_end_row(&w);
  for (size_t i = 0; i < rec->n_steps; i++)
    for (size_t p = 0; p < np; p++) {
      double v[3];
      const double t = (double)i * rec->dt;
      wvbi_wind_sample(rec, px[p], t, v);
      wvbi_io_csv_field_double_prec(&w, t, 10);
      wvbi_io_csv_field_double_prec(&w, px[p], 10);
      for (int c = 0; c < 3; c++) wvbi_io_csv_field_double_prec(&w, v[c], 7);
      wvbi_io_csv_end_row(&w);
    }
  if ((rc = wvbi_io_csv_close(&w, &err))) goto done;
  printf("wrote %s: record %ld, U = %g m/s, %zu points x %zu steps of %g s\n", path, record, U, np, rec->n_steps,
         rec->dt);
  const char *base = strrchr(path, '/');
  base = base ? base + 1 : path;
  char png[600], gpn[600];
  snprintf(png, sizeof png, "%.*s.png", (int)strlen(base) - 4, base);
  snprintf(gpn, sizeof gpn, "%.*s.gp", (int)strlen(base) - 4, base);
  char *gp = plot_script(base, png, np, px);
  char *gp_path = wvbi_core_path_join(dir, gpn);
  wvbi_error perr = {0};
  if (gp && gp_path && !wvbi_io_write_text(gp_path, gp, &perr) && wvbi_io_run_gnuplot(dir, gpn, &perr))
    cli_report("wind", &perr);
  free(gp);
  free(gp_path);
done:
  if (w.f) wvbi_io_csv_abort(&w);
  if (rc) cli_report("wind", &err);
  free(px);
  free(path);
  free(dir);
  wvbi_wind_record_free(rec);
  wvbi_wind_factors_free(f);
  wvbi_wind_spec_free(&sp);
  wvbi_bridge_modes_free(m);
  wvbi_scenario_free(s);
  return cli_exit_code(rc);
}
