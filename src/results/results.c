/* The statistics of a set of analyses (paper §4.1, Eq. 20; §5.1): one
 * bootstrap stream rule, the records: auto stop test and critical speeds. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "results/results_impl.h"

int wvbi_results_set_alloc(wvbi_results_set *rs, size_t n_records, wvbi_error *err) {
  rs->n_records = n_records;
  const size_t n = rs->n_cases * n_records * WVBI_N_RATIOS;
  rs->peak = malloc((n ? n : 1) * sizeof *rs->peak);
  if (!rs->peak) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory for %zu analyses", rs->n_cases * n_records);
  for (size_t i = 0; i < n; i++) rs->peak[i] = NAN;
  return WVBI_OK;
}

void wvbi_results_set_free(wvbi_results_set *rs) {
  free(rs->peak);
  rs->peak = NULL;
}

double *wvbi_results_peak(const wvbi_results_set *rs, size_t i, size_t r) {
  return rs->peak + (i * rs->n_records + r - 1) * WVBI_N_RATIOS;
}

static int analysed(const wvbi_results_set *rs, size_t i, size_t r) { return !isnan(wvbi_results_peak(rs, i, r)[0]); }

size_t wvbi_results_count(const wvbi_results_set *rs, size_t i, size_t n) {
  size_t c = 0;
  for (size_t r = 1; r <= n && r <= rs->n_records; r++) c += (size_t)analysed(rs, i, r);
  return c;
}

/* Ratio k of case i on the records analysed among the first n, in record order. */
static size_t values(const wvbi_results_set *rs, size_t i, int k, size_t n, double *x) {
  size_t m = 0;
  for (size_t r = 1; r <= n && r <= rs->n_records; r++)
    if (analysed(rs, i, r)) x[m++] = wvbi_results_peak(rs, i, r)[k];
  return m;
}

int wvbi_results_stats(const wvbi_results_set *rs, size_t i, int k, size_t n, size_t size, wvbi_stats *out) {
  double *x = malloc((n ? n : 1) * sizeof *x);
  if (!x) return WVBI_ENOMEM;
  const size_t m = values(rs, i, k, n, x);
  const int rc = wvbi_stats_bootstrap(x, m, size ? size : m, WVBI_RESULTS_BOOTSTRAP_REPS, rs->cases[i].seed,
                                      (uint64_t)(i * 16 + (size_t)k), out);
  free(x);
  return rc;
}

int wvbi_results_targets_met(const wvbi_results_set *rs, size_t n) {
  for (size_t i = 0; i < rs->n_cases; i++) {
    if (wvbi_results_count(rs, i, n) < 2) return 0;
    for (int k = 0; k < WVBI_N_RATIOS; k++) {
      if (!(rs->cases[i].auto_mask & (1u << k))) continue;
      wvbi_stats st;
      if (wvbi_results_stats(rs, i, k, n, 0, &st) || st.w95 > rs->cases[i].target_w95) return 0;
    }
  }
  return 1;
}

/* Mean of ratio k of case i over the records analysed among the first n
 * (summed in record order, as wvbi_stats_bootstrap does). */
static double mean_of(const wvbi_results_set *rs, size_t i, int k, size_t n) {
  double s = 0;
  size_t m = 0;
  for (size_t r = 1; r <= n && r <= rs->n_records; r++)
    if (analysed(rs, i, r)) {
      s += wvbi_results_peak(rs, i, r)[k];
      m++;
    }
  return m ? s / (double)m : NAN;
}

double wvbi_results_critical_speed(const wvbi_results_set *rs, size_t g, size_t iu, int k, size_t n, size_t *n_speeds) {
  double V[64], eta[64];
  size_t m = 0;
  for (size_t i = 0; i < rs->n_cases && m < 64; i++) {
    const wvbi_results_case *c = &rs->cases[i];
    if (c->group != g || c->iu != iu || !wvbi_results_count(rs, i, n)) continue;
    /* insertion by V: the speeds of a curve ascending */
    size_t at = m;
    while (at > 0 && V[at - 1] > c->V) {
      V[at] = V[at - 1];
      eta[at] = eta[at - 1];
      at--;
    }
    V[at] = c->V;
    eta[at] = mean_of(rs, i, k, n);
    m++;
  }
  *n_speeds = m;
  return m ? wvbi_stats_critical_speed(V, eta, m) : NAN;
}

void wvbi_results_case_label(const wvbi_results_set *rs, size_t i, char *buf, size_t n) {
  const wvbi_results_case *c = &rs->cases[i];
  const wvbi_results_group *g = &rs->groups[c->group];
  if (g->convoy)
    wvbi_core_snprintf(buf, n, "U%g_V%g", rs->u[c->iu], c->V);
  else
    wvbi_core_snprintf(buf, n, "U%g_%s", rs->u[c->iu], g->scenario);
}

/* ---- tables ---------------------------------------------------------------- */

static void case_columns(wvbi_csv_writer *w, const wvbi_results_set *rs, size_t i) {
  const wvbi_results_case *c = &rs->cases[i];
  const wvbi_results_group *g = &rs->groups[c->group];
  wvbi_io_csv_field_str(w, g->scenario);
  wvbi_io_csv_field_double_prec(w, rs->u[c->iu], 10);
  wvbi_io_csv_field_str(w, g->road);
  wvbi_io_csv_field_str(w, wvbi_scenario_correlation_name(g->corr));
  wvbi_io_csv_field_double_prec(w, g->wheel_radius, 10);
  wvbi_io_csv_field_double_prec(w, c->V, 10);
}

static void header(wvbi_csv_writer *w, const char *const *cols, size_t n, int ratios) {
  for (size_t i = 0; i < n; i++) wvbi_io_csv_field_str(w, cols[i]);
  for (int k = 0; ratios && k < WVBI_N_RATIOS; k++) wvbi_io_csv_field_str(w, wvbi_scenario_ratio_name((wvbi_ratio)k));
  wvbi_io_csv_end_row(w);
}

static int open_in(wvbi_csv_writer *w, const char *dir, const char *name, wvbi_error *err) {
  char path[4400];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return wvbi_io_csv_open(w, path, err);
}

/* cases.csv: one row per case and record analysed. */
static int write_cases(const wvbi_results_set *rs, size_t n, const char *dir, wvbi_error *err) {
  wvbi_csv_writer w;
  int rc = open_in(&w, dir, "cases.csv", err);
  if (rc) return rc;
  static const char *cols[] = {"scenario",       "wind_speed_ms", "road",  "correlation",
                               "wheel_radius_m", "speed_kmh",     "record"};
  header(&w, cols, 7, 1);
  for (size_t i = 0; i < rs->n_cases; i++)
    for (size_t r = 1; r <= n; r++) {
      if (!analysed(rs, i, r)) continue;
      case_columns(&w, rs, i);
      wvbi_io_csv_field_long(&w, (long)r);
      for (int k = 0; k < WVBI_N_RATIOS; k++) wvbi_io_csv_field_double_prec(&w, wvbi_results_peak(rs, i, r)[k], 10);
      wvbi_io_csv_end_row(&w);
    }
  return wvbi_io_csv_close(&w, err);
}

/* summary.csv: per case and ratio, the record statistics. */
static int write_summary(const wvbi_results_set *rs, size_t n, const char *dir, wvbi_error *err) {
  wvbi_csv_writer w;
  int rc = open_in(&w, dir, "summary.csv", err);
  if (rc) return rc;
  static const char *cols[] = {"scenario",  "wind_speed_ms", "road",          "correlation", "wheel_radius_m",
                               "speed_kmh", "ratio",         "n_records",     "mean",        "std",
                               "ci95_low",  "ci95_high",     "w95_normalised"};
  header(&w, cols, 13, 0);
  for (size_t i = 0; i < rs->n_cases && !rc; i++) {
    const size_t m = wvbi_results_count(rs, i, n);
    for (int k = 0; m && k < WVBI_N_RATIOS && !rc; k++) {
      wvbi_stats st;
      if ((rc = wvbi_results_stats(rs, i, k, n, 0, &st))) break;
      case_columns(&w, rs, i);
      wvbi_io_csv_field_str(&w, wvbi_scenario_ratio_name((wvbi_ratio)k));
      wvbi_io_csv_field_long(&w, (long)m);
      const double v[5] = {st.mean, st.std, st.ci_low, st.ci_high, st.w95};
      for (int q = 0; q < 5; q++) wvbi_io_csv_field_double_prec(&w, v[q], 10);
      wvbi_io_csv_end_row(&w);
    }
  }
  if (rc) {
    wvbi_io_csv_abort(&w);
    return wvbi_error_set(err, rc, "summary: out of memory");
  }
  return wvbi_io_csv_close(&w, err);
}

/* The sample sizes of w95.csv: every N up to 100, then N growing by 5 % (and
 * the largest): each costs a bootstrap of N draws, so all N of 1000 records
 * would cost 1000 times those of 30. */
static void w95_sizes(size_t n, unsigned char *use) {
  for (size_t q = 1; q <= n; q++) use[q] = q <= 100 || q == n;
  for (double g = 100; g < (double)n; g = ceil(g * 1.05)) use[(size_t)g] = 1;
}

/* w95.csv (every case, ratio and sample size N of w95_sizes: bootstrap means
 * of N draws from all its records) and w95_max.csv (the largest over the
 * cases, paper Fig. 8). */
static int write_w95(const wvbi_results_set *rs, size_t n, const char *dir, wvbi_error *err) {
  wvbi_csv_writer w;
  double *wmax = calloc((n + 1) * WVBI_N_RATIOS, sizeof *wmax);
  /* every case's and ratio's normalised widths first, w95[(i R + k) (n + 1) + q]:
   * the bootstraps in threads over the cases (each case and ratio has its own
   * random stream: the same numbers with any number of threads; 6 s of one
   * core for the 20-record Fig. 13 sweep), then the files in order */
  const size_t per = (n + 1) * WVBI_N_RATIOS;
  double *w95 = malloc((rs->n_cases * per + 1) * sizeof *w95);
  unsigned char *use = calloc(n + 1, 1), *seen = calloc(n + 1, 1);
  int rc = !wmax || !w95 || !use || !seen ? WVBI_ENOMEM : WVBI_OK;
  if (!rc) w95_sizes(n, use);
#pragma omp parallel for schedule(dynamic, 1)
  for (size_t i = 0; i < (rc ? 0 : rs->n_cases); i++) {
    const size_t m = wvbi_results_count(rs, i, n);
    for (int k = 0; k < WVBI_N_RATIOS; k++)
      for (size_t q = 1; q <= m; q++) {
        if (!use[q] && q != m) continue;
        wvbi_stats st;
        const int r = wvbi_results_stats(rs, i, k, n, q, &st);
        if (r) {
#pragma omp atomic write
          rc = r;
        }
        w95[i * per + (size_t)k * (n + 1) + q] = r ? 0.0 : st.w95;
      }
  }
  if (!rc)
    rc = open_in(&w, dir, "w95.csv", err);
  else
    rc = wvbi_error_set(err, rc, "w95: out of memory");
  if (rc) {
    free(wmax);
    free(w95);
    free(use);
    free(seen);
    return rc;
  }
  static const char *cols[] = {"scenario",  "wind_speed_ms", "road",      "correlation",   "wheel_radius_m",
                               "speed_kmh", "ratio",         "n_records", "w95_normalised"};
  header(&w, cols, 9, 0);
  for (size_t i = 0; i < rs->n_cases; i++) {
    const size_t m = wvbi_results_count(rs, i, n);
    for (int k = 0; k < WVBI_N_RATIOS; k++)
      for (size_t q = 1; q <= m; q++) {
        if (!use[q] && q != m) continue;
        seen[q] = 1;
        const double v = w95[i * per + (size_t)k * (n + 1) + q];
        case_columns(&w, rs, i);
        wvbi_io_csv_field_str(&w, wvbi_scenario_ratio_name((wvbi_ratio)k));
        wvbi_io_csv_field_long(&w, (long)q);
        wvbi_io_csv_field_double_prec(&w, v, 10);
        wvbi_io_csv_end_row(&w);
        wmax[q * WVBI_N_RATIOS + (size_t)k] = fmax(wmax[q * WVBI_N_RATIOS + (size_t)k], v);
      }
  }
  free(w95);
  if (!(rc = wvbi_io_csv_close(&w, err)) && !(rc = open_in(&w, dir, "w95_max.csv", err))) {
    static const char *c1[] = {"n_records"};
    header(&w, c1, 1, 1);
    for (size_t q = 1; q <= n; q++) {
      if (!seen[q]) continue; /* a size no case has */
      wvbi_io_csv_field_long(&w, (long)q);
      for (int k = 0; k < WVBI_N_RATIOS; k++)
        wvbi_io_csv_field_double_prec(&w, fmax(wmax[q * WVBI_N_RATIOS + (size_t)k], 1e-6), 8);
      wvbi_io_csv_end_row(&w);
    }
    rc = wvbi_io_csv_close(&w, err);
  }
  free(wmax);
  free(use);
  free(seen);
  return rc;
}

static const int cwc_ratios[3] = {WVBI_RATIO_ACCIDENT, WVBI_RATIO_COMFORT_CENTROID, WVBI_RATIO_COMFORT_DRIVER};

int wvbi_results_cwc_has_point(const wvbi_results_set *rs, size_t g, int q, size_t n) {
  for (size_t iu = 0; iu < rs->n_u; iu++) {
    size_t ns = 0;
    if (!isnan(wvbi_results_critical_speed(rs, g, iu, cwc_ratios[q], n, &ns))) return 1;
  }
  return 0;
}

/* cwc.csv: the critical driving speed of every convoy group at every U (Fig. 13). */
static int write_cwc(const wvbi_results_set *rs, size_t n, const char *dir, wvbi_error *err) {
  wvbi_csv_writer w;
  int rc = open_in(&w, dir, "cwc.csv", err);
  if (rc) return rc;
  static const char *cols[] = {"scenario",      "road",           "correlation",   "ratio",
                               "wind_speed_ms", "v_critical_kmh", "wheel_radius_m"};
  header(&w, cols, 7, 0);
  for (size_t g = 0; g < rs->n_groups; g++) {
    const wvbi_results_group *gr = &rs->groups[g];
    if (!gr->convoy) continue;
    for (int q = 0; q < 3; q++)
      for (size_t iu = 0; iu < rs->n_u; iu++) {
        size_t ns = 0;
        const double vc = wvbi_results_critical_speed(rs, g, iu, cwc_ratios[q], n, &ns);
        if (!ns) continue;
        wvbi_io_csv_field_str(&w, gr->scenario);
        wvbi_io_csv_field_str(&w, gr->road);
        wvbi_io_csv_field_str(&w, wvbi_scenario_correlation_name(gr->corr));
        wvbi_io_csv_field_str(&w, wvbi_scenario_ratio_name((wvbi_ratio)cwc_ratios[q]));
        wvbi_io_csv_field_double_prec(&w, rs->u[iu], 10);
        if (isnan(vc))
          wvbi_io_csv_field_str(&w, "");
        else
          wvbi_io_csv_field_double_prec(&w, vc, 10);
        wvbi_io_csv_field_double_prec(&w, gr->wheel_radius, 10);
        wvbi_io_csv_end_row(&w);
      }
  }
  return wvbi_io_csv_close(&w, err);
}

/* ---- plot data ------------------------------------------------------------- */

/* A growing text (plot data written atomically once complete). */
typedef struct text {
  char *s;
  size_t n, cap;
  int bad;
} text;

static void tprintf(text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void tprintf(text *t, const char *fmt, ...) {
  for (int pass = 0; pass < 2 && !t->bad; pass++) {
    va_list ap;
    va_start(ap, fmt);
    const int m = wvbi_core_vsnprintf(t->s ? t->s + t->n : NULL, t->s ? t->cap - t->n : 0, fmt, ap);
    va_end(ap);
    if (m < 0) {
      t->bad = 1;
      return;
    }
    if (t->s && t->n + (size_t)m < t->cap) {
      t->n += (size_t)m;
      return;
    }
    size_t cap = t->cap ? t->cap : 4096;
    while (cap <= t->n + (size_t)m) cap *= 2;
    char *s = realloc(t->s, cap);
    if (!s) {
      t->bad = 1;
      return;
    }
    t->s = s;
    t->cap = cap;
  }
}

static int text_write(text *t, const char *dir, const char *name, wvbi_error *err) {
  char path[4400];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  int rc = t->bad ? wvbi_error_set(err, WVBI_ENOMEM, "%s: out of memory", path)
                  : wvbi_io_write_text(path, t->s ? t->s : "", err);
  free(t->s);
  memset(t, 0, sizeof *t);
  return rc;
}

static void group_title(text *t, const wvbi_results_set *rs, size_t g, int ratio) {
  const wvbi_results_group *gr = &rs->groups[g];
  tprintf(t, "# %s %s road %s, %s, R_W %g\n", wvbi_scenario_ratio_name((wvbi_ratio)ratio), gr->scenario, gr->road,
          wvbi_scenario_correlation_name(gr->corr), gr->wheel_radius);
}

/* plot_options.dat (Figs. 14-15, at the highest U) and plot_cwc.dat (Fig. 13):
 * one block per curve, separated by two blank lines. */
static int write_curve_data(const wvbi_results_set *rs, size_t n, const char *dir, wvbi_error *err) {
  text t = {0};
  double umax = 0;
  for (size_t i = 0; i < rs->n_u; i++) umax = fmax(umax, rs->u[i]);
  static const int pr[3] = {WVBI_RATIO_ACCIDENT, WVBI_RATIO_COMFORT_DRIVER, WVBI_RATIO_PED_VERTICAL};
  int rc = WVBI_OK;
  for (int q = 0; q < 3 && !rc; q++)
    for (size_t g = 0; g < rs->n_groups && !rc; g++) {
      group_title(&t, rs, g, pr[q]);
      size_t points = 0;
      for (size_t i = 0; i < rs->n_cases && !rc; i++) {
        const wvbi_results_case *c = &rs->cases[i];
        if (c->group != g || rs->u[c->iu] != umax || !wvbi_results_count(rs, i, n)) continue;
        wvbi_stats st;
        if ((rc = wvbi_results_stats(rs, i, pr[q], n, 0, &st))) break;
        tprintf(&t, "%g %.10g %.10g\n", c->V, st.mean, st.std);
        points++;
      }
      /* gnuplot does not count a block without a record (see plot_cwc.dat below) */
      if (!points) tprintf(&t, "# no case with finished records (? is gnuplot's missing value)\n? ? ?\n");
      tprintf(&t, "\n\n");
    }
  if (rc) {
    free(t.s);
    return wvbi_error_set(err, rc, "plot data: out of memory");
  }
  if ((rc = text_write(&t, dir, "plot_options.dat", err))) return rc;
  for (int q = 0; q < 3; q++)
    for (size_t g = 0; g < rs->n_groups; g++) {
      if (!rs->groups[g].convoy) continue;
      group_title(&t, rs, g, cwc_ratios[q]);
      size_t points = 0;
      for (size_t iu = 0; iu < rs->n_u; iu++) {
        size_t ns = 0;
        const double vc = wvbi_results_critical_speed(rs, g, iu, cwc_ratios[q], n, &ns);
        if (!isnan(vc)) {
          tprintf(&t, "%g %.10g\n", rs->u[iu], vc);
          points++;
        }
      }
      /* gnuplot does not count a block without a record: an empty curve
       * would shift every later one onto the wrong title (the plot leaves it
       * out: wvbi_results_cwc_has_point) */
      if (!points)
        tprintf(&t, "# no critical speed at these wind speeds (? is gnuplot's missing value)\n%g ?\n", rs->u[0]);
      tprintf(&t, "\n\n");
    }
  return text_write(&t, dir, "plot_cwc.dat", err);
}

/* records_by_speed.csv and summary_by_speed.csv (Fig. 5) of a one-group,
 * one-U set: the peaks per record against V, and their means. */
static int write_speed_data(const wvbi_results_set *rs, size_t n, const char *dir, wvbi_error *err) {
  text t = {0};
  for (size_t r = 1; r <= n; r++) {
    for (size_t i = 0; i < rs->n_cases; i++) {
      if (!analysed(rs, i, r)) continue;
      tprintf(&t, "%.10g,%zu", rs->cases[i].V, r);
      for (int k = 0; k < WVBI_N_RATIOS; k++) tprintf(&t, ",%.8g", wvbi_results_peak(rs, i, r)[k]);
      tprintf(&t, "\n");
    }
    tprintf(&t, "\n");
  }
  int rc = text_write(&t, dir, "records_by_speed.csv", err);
  if (rc) return rc;
  for (size_t i = 0; i < rs->n_cases; i++) {
    if (!wvbi_results_count(rs, i, n)) continue;
    tprintf(&t, "%.10g", rs->cases[i].V);
    for (int k = 0; k < WVBI_N_RATIOS; k++) tprintf(&t, ",%.8g", mean_of(rs, i, k, n));
    tprintf(&t, "\n");
  }
  return text_write(&t, dir, "summary_by_speed.csv", err);
}

int wvbi_results_write_deck_profile(const char *dir, const double *x, size_t n_nodes, size_t n_lines,
                                    char (*line_names)[16], const double *deck, wvbi_error *err) {
  wvbi_csv_writer w;
  int rc = open_in(&w, dir, "deck_profile.csv", err);
  if (rc) return rc;
  wvbi_io_csv_field_str(&w, "x_m");
  for (size_t l = 0; l < n_lines; l++) wvbi_io_csv_field_str(&w, line_names[l]);
  wvbi_io_csv_end_row(&w);
  for (size_t i = 0; i < n_nodes; i++) {
    wvbi_io_csv_field_double_prec(&w, x[i], 10);
    for (size_t l = 0; l < n_lines; l++)
      wvbi_io_csv_field_double_prec(&w, deck ? deck[(l * n_nodes + i) * 4 + 1] : 0.0, 8);
    wvbi_io_csv_end_row(&w);
  }
  return wvbi_io_csv_close(&w, err);
}

int wvbi_results_write_tables(const wvbi_results_set *rs, size_t n, const char *dir, wvbi_error *err) {
  int rc = write_cases(rs, n, dir, err);
  if (!rc) rc = write_summary(rs, n, dir, err);
  if (!rc) rc = write_w95(rs, n, dir, err);
  int convoy = 0;
  for (size_t g = 0; g < rs->n_groups; g++) convoy |= rs->groups[g].convoy;
  if (!rc && convoy) rc = write_cwc(rs, n, dir, err);
  /* one curve (wvbi run): the ratios against V; several: the curves' data */
  if (!rc)
    rc = rs->n_groups == 1 && rs->n_u == 1 ? write_speed_data(rs, n, dir, err) : write_curve_data(rs, n, dir, err);
  return rc;
}

/* ---- comparison: convoy against stochastic traffic ------------------------ */

static int cmpd(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int wvbi_results_comparison_open(wvbi_csv_writer *w, const char *dir, wvbi_error *err) {
  int rc = open_in(w, dir, "comparison.csv", err);
  if (rc) return rc;
  static const char *cols[] = {"scenario", "wind_speed_ms", "vclass", "ratio", "n_vehicles",
                               "mean",     "p50",           "p95",    "max",   "fraction_above_1"};
  header(w, cols, 10, 0);
  return WVBI_OK;
}

void wvbi_results_comparison_row(wvbi_csv_writer *w, const char *scenario, double U, const char *vclass,
                                 const char *ratio, double *v, size_t n) {
  qsort(v, n, sizeof *v, cmpd);
  double s = 0, above = 0;
  for (size_t t = 0; t < n; t++) {
    s += v[t];
    above += v[t] > 1.0;
  }
  wvbi_io_csv_field_str(w, scenario);
  wvbi_io_csv_field_double_prec(w, U, 10);
  wvbi_io_csv_field_str(w, vclass);
  wvbi_io_csv_field_str(w, ratio);
  wvbi_io_csv_field_long(w, (long)n);
  const double x[5] = {s / (double)n, wvbi_stats_percentile(v, n, 0.5), wvbi_stats_percentile(v, n, 0.95), v[n - 1],
                       above / (double)n};
  for (int z = 0; z < 5; z++) wvbi_io_csv_field_double_prec(w, x[z], 10);
  wvbi_io_csv_end_row(w);
}
