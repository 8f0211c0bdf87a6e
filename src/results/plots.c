/* The figures of a set of analyses: gnuplot templates from data/gnuplot with
 * their @NAME@ fields filled in, written next to their data (users edit and
 * rerun them), and drawn at once by gnuplot processes started without a
 * shell. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "results/results_impl.h"

/* A PNG that gnuplot finished: it ends with the IEND chunk. */
static int png_complete(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  unsigned char tail[12] = {0};
  const int ok = fseek(f, -12, SEEK_END) == 0 && fread(tail, 1, 12, f) == 12 && memcmp(tail + 4, "IEND", 4) == 0;
  fclose(f);
  return ok;
}

#define MAX_PLOTS 8

/* The plots being drawn (gnuplot started, not yet waited for), and what
 * could not be written, for the error of the run. */
typedef struct plot_log {
  const char *dir;
  size_t n_drawing;
  struct {
    long pid;
    char name[32];
  } drawing[MAX_PLOTS];
  char failed[1024];
  int n;
} plot_log;

static void plot_failed(plot_log *log, const char *name, const char *why) {
  fprintf(stderr, "wvbi: plot %s: %s\n", name, why);
  const size_t n = strlen(log->failed);
  snprintf(log->failed + n, sizeof log->failed - n, "%s%s.png", log->n++ ? ", " : "", name);
}

/* Waits for the plots being drawn, in the order they were started; a plot
 * not drawn completely is removed and logged. */
static void plots_finish(plot_log *log) {
  for (size_t i = 0; i < log->n_drawing; i++) {
    const char *name = log->drawing[i].name;
    char script[64], png[4400];
    snprintf(script, sizeof script, "%s.gp", name);
    snprintf(png, sizeof png, "%s/%s.png", log->dir, name);
    wvbi_error e = {0};
    if (wvbi_io_wait_gnuplot(log->drawing[i].pid, log->dir, script, &e)) {
      remove(png);
      plot_failed(log, name, e.msg);
    } else if (!png_complete(png)) {
      remove(png);
      plot_failed(log, name, "the PNG was not written completely (is the disk full?)");
    }
  }
  log->n_drawing = 0;
}

/* Reads template NAME.gp, replaces each @KEY@ by its value, writes it into the log's dir
 * and starts gnuplot on it (plots_finish waits for it). */
static void plot(plot_log *log, const char *name, size_t n_vars, const char *const *keys, const char *const *vals) {
  const char *dir = log->dir;
  char path[4400];
  wvbi_error e = {0};
  snprintf(path, sizeof path, "%s/gnuplot/%s.gp", wvbi_core_data_dir(), name);
  size_t len = 0;
  char *tpl = wvbi_core_read_file(path, &len, &e);
  if (!tpl) {
    plot_failed(log, name, e.msg);
    return;
  }
  size_t cap = len + 1;
  for (size_t k = 0; k < n_vars; k++) cap += 4 * strlen(vals[k]) + 16;
  char *out = malloc(cap), *o = out;
  for (const char *p = tpl; out && *p;) {
    size_t k = n_vars;
    if (*p == '@')
      for (k = 0; k < n_vars; k++) {
        const size_t kl = strlen(keys[k]);
        if (strncmp(p + 1, keys[k], kl) == 0 && p[1 + kl] == '@') break;
      }
    if (k < n_vars) {
      const size_t vl = strlen(vals[k]);
      if ((size_t)(o - out) + vl + 1 >= cap) break; /* cannot happen: cap counts every value */
      memcpy(o, vals[k], vl);
      o += vl;
      p += strlen(keys[k]) + 2;
    } else {
      *o++ = *p++;
    }
  }
  if (out) *o = '\0';
  free(tpl);
  char script[512];
  snprintf(script, sizeof script, "%s.gp", name);
  snprintf(path, sizeof path, "%s/%s", dir, script);
  if (!out) wvbi_error_set(&e, WVBI_ENOMEM, "out of memory");
  char png[4400];
  snprintf(png, sizeof png, "%s/%s.png", dir, name);
  if (log->n_drawing == MAX_PLOTS) plots_finish(log);
  long pid = 0;
  if (!out || wvbi_io_write_text(path, out, &e) || wvbi_io_start_gnuplot(dir, script, &pid, &e)) {
    remove(png);
    plot_failed(log, name, e.msg);
  } else {
    log->drawing[log->n_drawing].pid = pid;
    snprintf(log->drawing[log->n_drawing].name, sizeof log->drawing[0].name, "%s", name);
    log->n_drawing++;
  }
  free(out);
}

/* v as gnuplot reads it back: %g when that is v, else every digit (an axis
 * end rounded inwards would clip the last point). */
static void axis_number(double v, char *buf, size_t n) {
  double back = 0;
  wvbi_core_snprintf(buf, n, "%g", v);
  if (wvbi_core_parse_number(buf, &back) || back != v) wvbi_core_snprintf(buf, n, "%.17g", v);
}

/* The x range of an axis whose values run from lo to hi. Values closer than
 * `narrow` (10 and 10.00001 m/s, which the axis checks allow: gnuplot
 * refused [10:10], and an autoscaled axis labelled every tick "10") get the
 * range of a single value, `half` either side of their middle; others
 * [lo:hi] when exact, else no range (gnuplot's autoscale). */
static void axis_range(double lo, double hi, double narrow, double half, int exact, char *buf, size_t n) {
  char a[40], b[40];
  buf[0] = '\0';
  if (hi - lo < narrow) {
    wvbi_core_snprintf(buf, n, "set xrange [%g:%g]", 0.5 * (lo + hi) - half, 0.5 * (lo + hi) + half);
  } else if (exact) {
    axis_number(lo, a, sizeof a);
    axis_number(hi, b, sizeof b);
    wvbi_core_snprintf(buf, n, "set xrange [%s:%s]", a, b);
  }
}

/* The wind speeds' and the driving speeds' smallest and largest values. */
static void extents(const wvbi_results_set *rs, double u[2], double v[2]) {
  u[0] = u[1] = rs->n_u ? rs->u[0] : 0;
  for (size_t i = 1; i < rs->n_u; i++) u[0] = fmin(u[0], rs->u[i]), u[1] = fmax(u[1], rs->u[i]);
  v[0] = v[1] = rs->n_cases ? rs->cases[0].V : 0;
  for (size_t i = 1; i < rs->n_cases; i++) v[0] = fmin(v[0], rs->cases[i].V), v[1] = fmax(v[1], rs->cases[i].V);
}

/* For each panel of the critical wind curves, the indices among the convoy
 * groups (the curves' order in plot_cwc.dat) of the curves with a point:
 * "0 2 3". */
static void cwc_curves(const wvbi_results_set *rs, char lists[3][512]) {
  for (int q = 0; q < 3; q++) {
    lists[q][0] = '\0';
    for (size_t g = 0, i = 0; g < rs->n_groups; g++) {
      if (!rs->groups[g].convoy) continue;
      const size_t len = strlen(lists[q]);
      if (wvbi_results_cwc_has_point(rs, g, q, rs->n_records) && len + 24 < sizeof lists[q])
        snprintf(lists[q] + len, 24, "%s%zu", len ? " " : "", i);
      i++;
    }
  }
}

/* The curve titles of the groups, in the order of the blocks of the plot data. */
static void titles(const wvbi_results_set *rs, int convoy_only, char *buf, size_t n, size_t *count) {
  buf[0] = '\0';
  *count = 0;
  for (size_t g = 0; g < rs->n_groups; g++) {
    const wvbi_results_group *gr = &rs->groups[g];
    if (convoy_only && !gr->convoy) continue;
    char one[200];
    wvbi_core_snprintf(one, sizeof one, "%s%s/road-%s/%s/RW%g", buf[0] ? " " : "", gr->scenario, gr->road,
                       wvbi_scenario_correlation_name(gr->corr), gr->wheel_radius);
    if (strlen(buf) + strlen(one) < n) strcat(buf, one);
    (*count)++;
  }
}

int wvbi_results_plots(const wvbi_results_set *rs, const char *dir, size_t deck_lines, int comparison,
                       wvbi_error *err) {
  plot_log log = {.dir = dir, .failed = ""};
  char nbuf[32], tbuf[8192];
  size_t count = 0;
  /* the axes: U in m/s, V in km/h (one value gets +-2.5 m/s, +-10 km/h) */
  double u[2], v[2];
  extents(rs, u, v);
  char xr[128];
  axis_range(v[0], v[1], 1.0, 10.0, 0, xr, sizeof xr);
  if (rs->n_groups == 1 && rs->n_u == 1) {
    /* one curve: the ratios against V (Fig. 5) */
    const char *k1[1] = {"XRANGE"}, *v1[1] = {xr};
    plot(&log, "ratios_vs_speed", 1, k1, v1);
  } else {
    titles(rs, 0, tbuf, sizeof tbuf, &count);
    snprintf(nbuf, sizeof nbuf, "%zu", count);
    const char *k3[3] = {"N", "TITLES", "XRANGE"}, *v3[3] = {nbuf, tbuf, xr};
    plot(&log, "ratios_options", 3, k3, v3);
  }
  titles(rs, 1, tbuf, sizeof tbuf, &count);
  if (count && rs->n_u >= 2) {
    /* the U axis given, so that a panel without any crossing still draws */
    axis_range(u[0], u[1], 1.0, 2.5, 1, xr, sizeof xr);
    snprintf(nbuf, sizeof nbuf, "%zu", count);
    char curves[3][512];
    cwc_curves(rs, curves);
    const char *k6[6] = {"N", "TITLES", "XRANGE", "C0", "C1", "C2"},
               *v6[6] = {nbuf, tbuf, xr, curves[0], curves[1], curves[2]};
    plot(&log, "cwc", 6, k6, v6);
  }
  /* W95 against N_r needs two records at least: one gives a zero-width
   * interval, a single point at 0 on the plot's log scale */
  if (rs->n_records >= 2) plot(&log, "w95", 0, NULL, NULL);
  if (deck_lines) {
    snprintf(nbuf, sizeof nbuf, "%zu", deck_lines + 1);
    const char *k1[1] = {"COLUMNS"}, *v1[1] = {nbuf};
    plot(&log, "deck_profile", 1, k1, v1);
  }
  if (comparison) {
    /* one wind speed, or close ones: the U axis given (autoscaling a single U warned of an empty x range) */
    axis_range(u[0], u[1], 1.0, 2.5, 0, xr, sizeof xr);
    const char *k1[1] = {"XRANGE"}, *v1[1] = {xr};
    plot(&log, "comparison", 1, k1, v1);
  }
  plots_finish(&log);
  if (log.n) return wvbi_error_set(err, WVBI_EIO, "%s: incomplete: %s not drawn", dir, log.failed);
  return WVBI_OK;
}
