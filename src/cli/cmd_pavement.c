/* wvbi pavement SCENARIO.yaml --record R: one record of the road surface. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "wvbi/io.h"
#include "wvbi/pavement.h"

static const char *pavement_help =
    "usage: wvbi pavement SCENARIO.yaml --record R [--lane L] [--direction forward|backward]\n"
    "                     [--correlation isotropic|full|none] [--lines all] [--out FILE.csv]\n"
    "\n"
    "Writes record R (1, 2, ...) of the random road surface of the scenario, over the\n"
    "upstream platform, the deck and the downstream platform (x from A1, 1 row per dr):\n"
    "  x_m,r_leeward_m,r_windward_m   the two wheel lines of the reference vehicle\n"
    "                                 (truck, half track b = 1.1 m) on lane L\n"
    "  + r_leeward_filtered_m,r_windward_filtered_m when pavement.wheel_radius_m > 0\n"
    "--lines all writes every surface line instead: one column r_y<offset>_m each.\n"
    "Lane L is the lane index in its direction (0 = kerb side); default: the\n"
    "scenario's convoy lane and direction. A gnuplot script beside the CSV draws the\n"
    "record with a zoom on joint A1 (pavement.gp, pavement.png).\n";

#define REFERENCE_HALF_TRACK 1.1 /* truck12, paper Table 2 */

static char *plot_script(const char *csv, int filtered, int all) {
  char *buf = malloc(4096);
  if (!buf) return NULL;
  const char *base = strrchr(csv, '/');
  base = base ? base + 1 : csv;
  char png[512];
  snprintf(png, sizeof png, "%.*s.png", (int)(strlen(base) > 4 ? strlen(base) - 4 : strlen(base)), base);
  int n = snprintf(
      buf, 4096,
      "# Road surface record: edit and rerun with `gnuplot %.*s.gp`.\n"
      "set terminal pngcairo size 1400,800 font ',10'\nset output '%s'\n"
      "set datafile separator ','\nset key top right\nset grid\n"
      "set xlabel 'x from A1 [m]'\nset ylabel 'r [mm]'\n"
      "set multiplot layout 2,1\n"
      "set title 'Whole length: upstream platform, deck, downstream platform'\n"
      "plot '%s' every 20::1 using 1:($2*1000) with lines lw 1 title '%s'%s\n"
      "set title 'Joint A1 (flat segment at x = 0)'\nset xrange [-6:6]\n"
      "plot '%s' every ::1 using 1:($2*1000) with lines lw 2 title '%s'%s%s\n"
      "unset multiplot\n",
      (int)(strlen(base) > 4 ? strlen(base) - 4 : strlen(base)), base, png, base, all ? "first line" : "leeward",
      all ? "" : ", '' every 20::1 using 1:($3*1000) with lines lw 1 title 'windward'", base,
      all ? "first line" : "leeward", all ? "" : ", '' every ::1 using 1:($3*1000) with lines lw 2 title 'windward'",
      filtered ? ", '' every ::1 using 1:($4*1000) with lines lw 2 dt 2 title 'leeward, disk filter', "
                 "'' every ::1 using 1:($5*1000) with lines lw 2 dt 2 title 'windward, disk filter'"
               : "");
  (void)n;
  return buf;
}

static int write_csv(const char *path, const wvbi_surface *s, const wvbi_surface_spec *sp, long lee, long win, int all,
                     wvbi_error *err) {
  wvbi_csv_writer w;
  int rc = wvbi_io_csv_open(&w, path, err);
  if (rc) return rc;
  wvbi_io_csv_field_str(&w, "x_m");
  if (all) {
    for (size_t l = 0; l < s->n_lines; l++) {
      char name[48];
      snprintf(name, sizeof name, "r_y%+.3f_m", sp->lines[l].y);
      wvbi_io_csv_field_str(&w, name);
    }
  } else {
    wvbi_io_csv_field_str(&w, "r_leeward_m");
    wvbi_io_csv_field_str(&w, "r_windward_m");
    if (s->n_radii) {
      wvbi_io_csv_field_str(&w, "r_leeward_filtered_m");
      wvbi_io_csv_field_str(&w, "r_windward_filtered_m");
    }
  }
  wvbi_io_csv_end_row(&w);
  for (size_t i = 0; i < s->n_points; i++) {
    wvbi_io_csv_field_double_prec(&w, s->x0 + (double)i * s->dr, 10);
    if (all) {
      for (size_t l = 0; l < s->n_lines; l++) wvbi_io_csv_field_double_prec(&w, s->r[l * s->n_points + i], 7);
    } else {
      wvbi_io_csv_field_double_prec(&w, s->r[(size_t)lee * s->n_points + i], 7);
      wvbi_io_csv_field_double_prec(&w, s->r[(size_t)win * s->n_points + i], 7);
      if (s->n_radii) {
        wvbi_io_csv_field_double_prec(&w, s->r_filtered[(size_t)lee * s->n_points + i], 7);
        wvbi_io_csv_field_double_prec(&w, s->r_filtered[(size_t)win * s->n_points + i], 7);
      }
    }
    wvbi_io_csv_end_row(&w);
  }
  return wvbi_io_csv_close(&w, err);
}

int cli_pavement(int argc, char **argv) {
  enum { O_RECORD, O_LANE, O_DIRECTION, O_CORR, O_LINES, O_OUT, N_OPT };
  static const cli_option opts[N_OPT] = {{"record", 1},      {"lane", 1},  {"direction", 1},
                                         {"correlation", 1}, {"lines", 1}, {"out", 1}};
  const char *val[N_OPT], *scenario = NULL;
  size_t n_pos = 0;
  int prc = cli_parse(argc, argv, "pavement", opts, N_OPT, pavement_help, val, &scenario, 1, &n_pos);
  if (prc) return prc < 0 ? CLI_OK : prc;
  const char *out = val[O_OUT], *corr = val[O_CORR], *dir_arg = val[O_DIRECTION];
  const long record = val[O_RECORD] ? cli_parse_long(val[O_RECORD], "--record") : -1;
  long lane = val[O_LANE] ? cli_parse_long(val[O_LANE], "--lane") : -1;
  if (val[O_LINES] && strcmp(val[O_LINES], "all")) {
    fprintf(stderr, "wvbi pavement: --lines: expected all, found '%s'\n\n%s", val[O_LINES], pavement_help);
    return CLI_USAGE;
  }
  const int all = val[O_LINES] != NULL;
  if (!scenario || record < 1) {
    fprintf(stderr, "wvbi pavement: %s\n\n%s", !scenario ? "a scenario is required" : "--record R (>= 1) is required",
            pavement_help);
    return CLI_USAGE;
  }
  wvbi_error err = {0};
  wvbi_scenario *s = NULL;
  wvbi_modes *m = NULL;
  wvbi_surface_spec sp = {0};
  wvbi_surface *surf = NULL;
  char *path = NULL, *dir = NULL;
  int rc = wvbi_scenario_load(scenario, &s, &err);
  if (!rc) rc = wvbi_adapt_modes(s, &m, &err); /* deck length of imported models */
  if (rc) goto done;
  if (corr) {
    if (strcmp(corr, "isotropic") == 0)
      s->pavement.correlation = WVBI_CORR_ISOTROPIC;
    else if (strcmp(corr, "full") == 0)
      s->pavement.correlation = WVBI_CORR_FULL;
    else if (strcmp(corr, "none") == 0)
      s->pavement.correlation = WVBI_CORR_NONE;
    else {
      rc = wvbi_error_set(&err, WVBI_EINPUT, "--correlation: expected isotropic, full or none, found '%s'", corr);
      goto done;
    }
  }
  wvbi_direction dir_v = s->traffic.convoy.direction;
  if (dir_arg) {
    if (strcmp(dir_arg, "forward") == 0)
      dir_v = WVBI_FORWARD;
    else if (strcmp(dir_arg, "backward") == 0)
      dir_v = WVBI_BACKWARD;
    else {
      rc = wvbi_error_set(&err, WVBI_EINPUT, "--direction: expected forward or backward, found '%s'", dir_arg);
      goto done;
    }
  }
  if (lane < 0) lane = (long)s->traffic.convoy.lane;
  if ((size_t)lane >= s->deck.lanes_per_direction) {
    rc = wvbi_error_set(&err, WVBI_EINPUT,
                        "--lane: lane %ld does not exist: the deck has lanes 0..%zu in each direction", lane,
                        s->deck.lanes_per_direction - 1);
    goto done;
  }
  const double b = REFERENCE_HALF_TRACK, radius = s->pavement.wheel_radius;
  if ((rc = wvbi_adapt_surface_spec(s, s->pavement.road, s->pavement.correlation, radius, &b, 1, &sp, &err))) goto done;
  const wvbi_lane *ln = &s->deck.lanes[(dir_v == WVBI_FORWARD ? 0 : s->deck.lanes_per_direction) + (size_t)lane];
  const long lee = wvbi_pavement_spec_find_line(&sp, ln->e + b), win = wvbi_pavement_spec_find_line(&sp, ln->e - b);
  if ((rc = wvbi_pavement_surface_generate(&sp, (uint64_t)record, &surf, &err))) goto done;
  if (out) {
    path = strdup(out);
    dir = wvbi_core_dirname(out);
  } else {
    dir = strdup(s->output.dir);
    char name[64];
    snprintf(name, sizeof name, "pavement_r%ld.csv", record);
    path = wvbi_core_path_join(dir, name);
  }
  if ((rc = wvbi_core_mkdir_p(dir, &err))) goto done;
  if ((rc = write_csv(path, surf, &sp, lee, win, all, &err))) goto done;
  printf("wrote %s: record %ld, road %s, %s correlation, %zu points from x = %g to %g m%s\n", path, record,
         s->pavement.road,
         corr ? corr
              : (s->pavement.correlation == WVBI_CORR_ISOTROPIC ? "isotropic"
                 : s->pavement.correlation == WVBI_CORR_FULL    ? "full"
                                                                : "no"),
         surf->n_points, sp.x_start, sp.x_end, all ? "" : "");
  if (!all)
    printf("  lane %s %ld: leeward line y = %+.3f m, windward y = %+.3f m\n",
           dir_v == WVBI_FORWARD ? "forward" : "backward", lane, ln->e + b, ln->e - b);
  char *gp = plot_script(path, surf->n_radii > 0 && !all, all);
  char gp_path[4096];
  snprintf(gp_path, sizeof gp_path, "%.*s.gp", (int)(strlen(path) > 4 ? strlen(path) - 4 : strlen(path)), path);
  if (gp && !wvbi_io_write_text(gp_path, gp, &err)) {
    const char *gb = strrchr(gp_path, '/');
    wvbi_error perr = {0};
    if (wvbi_io_run_gnuplot(dir, gb ? gb + 1 : gp_path, &perr)) cli_report("pavement", &perr);
  }
  free(gp);
done:
  if (rc) cli_report("pavement", &err);
  free(path);
  free(dir);
  wvbi_pavement_surface_free(surf);
  wvbi_pavement_spec_free(&sp);
  wvbi_bridge_modes_free(m);
  wvbi_scenario_free(s);
  return cli_exit_code(rc);
}
