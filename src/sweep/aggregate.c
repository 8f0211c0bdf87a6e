/* The analyses of a sweep into its results: the peaks of every analysis
 * (r####.csv) into a results set, the per-vehicle rows into comparison.csv,
 * and for wvbi run the per-vehicle and deck tables merged into vehicles.csv
 * and deck.csv; all read with the io module's CSV reader (wvbi_io_csv_*).
 * Rank 0 only. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sweep/sweep_impl.h"
#include "wvbi/io.h"

/* The peaks of case i on record r: 0, 1 when it was not analysed, or an error status. */
static int read_peaks(const sweep_plan *p, size_t i, size_t r, double *pk, long *at_max_iter, wvbi_error *err) {
  char path[SWEEP_PATH + 64];
  sweep_path(p, i, r, ".csv", path, sizeof path);
  if (!sweep_exists(path)) return 1;
  wvbi_csv_table t;
  int rc = wvbi_io_csv_read(path, &t, err);
  if (!rc && t.n_rows != 1) rc = wvbi_error_set(err, WVBI_EIO, "%s: expected one row of peak ratios", path);
  for (int k = 0; k < WVBI_N_RATIOS && !rc; k++) {
    const long c = wvbi_io_csv_column(&t, wvbi_scenario_ratio_name((wvbi_ratio)k));
    rc = c < 0 ? wvbi_error_set(err, WVBI_EIO, "%s:1: no column %s", path, wvbi_scenario_ratio_name((wvbi_ratio)k))
               : wvbi_io_csv_get_double(&t, 0, (size_t)c, &pk[k], err);
  }
  *at_max_iter = 0;
  const long c = rc ? -1 : wvbi_io_csv_column(&t, "steps_at_max_iter");
  double v = 0;
  if (c >= 0 && !(rc = wvbi_io_csv_get_double(&t, 0, (size_t)c, &v, err))) {
    if (!(v >= 0 && v < 1e15 && v == floor(v)))
      rc = wvbi_error_set(err, WVBI_EIO, "%s:2: steps_at_max_iter: expected a count", path);
    else
      *at_max_iter = (long)v;
  }
  if (t.header) wvbi_io_csv_table_free(&t);
  return rc;
}

int sweep_load_peaks(const sweep_plan *p, size_t n, wvbi_results_set *rs, long *at_max_iter,
                     size_t *analyses_at_max_iter, wvbi_error *err) {
  int rc = wvbi_results_set_alloc(rs, n, err);
  long steps = 0;
  size_t analyses = 0;
  for (size_t i = 0; i < p->n_cases && !rc; i++)
    for (size_t r = 1; r <= n && !rc; r++) {
      double pk[WVBI_N_RATIOS];
      long m = 0;
      const int got = read_peaks(p, i, r, pk, &m, err);
      if (got < 0)
        rc = got;
      else if (got == 0) {
        memcpy(wvbi_results_peak(rs, i, r), pk, sizeof pk);
        steps += m;
        analyses += m > 0;
      }
    }
  if (at_max_iter) *at_max_iter = steps;
  if (analyses_at_max_iter) *analyses_at_max_iter = analyses;
  return rc;
}

size_t sweep_complete_records(const sweep_plan *p, size_t n) {
  char a[SWEEP_PATH + 64], b[SWEEP_PATH + 64];
  for (size_t r = 1; r <= n; r++)
    for (size_t i = 0; i < p->n_cases; i++) {
      sweep_path(p, i, r, ".csv", a, sizeof a);
      sweep_path(p, i, r, ".failed", b, sizeof b);
      if (!sweep_exists(a) && !sweep_exists(b)) return r - 1;
    }
  return n;
}

/* ---- per-vehicle rows --------------------------------------------------------- */

/* A growing list of values. */
typedef struct vals {
  double *v;
  size_t n, cap;
} vals;

static int vals_push(vals *s, double x) {
  if (s->n == s->cap) {
    const size_t cap = s->cap ? 2 * s->cap : 256;
    double *v = realloc(s->v, cap * sizeof *v);
    if (!v) return WVBI_ENOMEM;
    s->v = v;
    s->cap = cap;
  }
  s->v[s->n++] = x;
  return WVBI_OK;
}

typedef struct vclass_vals {
  char name[32];
  vals acc, comf;
} vclass_vals;

/* The accident and driver's comfort ratios of every vehicle of (scenario k, U iu) by class. */
static int class_values(const sweep_plan *p, size_t k, size_t iu, size_t n, vclass_vals *cl, size_t *ncl,
                        wvbi_error *err) {
  int rc = WVBI_OK;
  for (size_t i = 0; i < p->n_cases && !rc; i++) {
    if (p->cases[i].scn != k || p->cases[i].iu != iu) continue;
    for (size_t r = 1; r <= n && !rc; r++) {
      char path[SWEEP_PATH + 64];
      sweep_path(p, i, r, ".vehicles.csv", path, sizeof path);
      if (!sweep_exists(path)) continue;
      wvbi_csv_table t;
      if ((rc = wvbi_io_csv_read(path, &t, err))) break;
      const long cc = wvbi_io_csv_column(&t, "vclass"), ca = wvbi_io_csv_column(&t, "eta_accident"),
                 cd = wvbi_io_csv_column(&t, "eta_comfort_driver");
      if (cc < 0 || ca < 0 || cd < 0) rc = wvbi_error_set(err, WVBI_EIO, "%s:1: not a table of vehicle ratios", path);
      for (size_t q = 0; q < t.n_rows && !rc; q++) {
        size_t j = 0;
        while (j < *ncl && strcmp(cl[j].name, t.rows[q][cc])) j++;
        if (j == *ncl) {
          if (*ncl == 16) continue; /* at most 16 classes are compared */
          snprintf(cl[(*ncl)++].name, sizeof cl[0].name, "%.31s", t.rows[q][cc]);
        }
        double a, d;
        if (!(rc = wvbi_io_csv_get_double(&t, q, (size_t)ca, &a, err)) &&
            !(rc = wvbi_io_csv_get_double(&t, q, (size_t)cd, &d, err)) &&
            (vals_push(&cl[j].acc, a) || vals_push(&cl[j].comf, d)))
          rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
      }
      wvbi_io_csv_table_free(&t);
    }
  }
  return rc;
}

/* comparison.csv: when convoy and stochastic scenarios are swept together. */
static int write_comparison(const sweep_plan *p, size_t n, int *written, wvbi_error *err) {
  int convoy = 0, stoch = 0;
  for (size_t k = 0; k < p->n_scn; k++) {
    convoy |= p->scns[k].convoy;
    stoch |= !p->scns[k].convoy;
  }
  *written = 0;
  if (!convoy || !stoch) return WVBI_OK;
  wvbi_csv_writer w;
  int rc = wvbi_results_comparison_open(&w, p->o->out, err);
  for (size_t k = 0; k < p->n_scn && !rc; k++)
    for (size_t iu = 0; iu < p->o->n_u && !rc; iu++) {
      vclass_vals cl[16];
      size_t ncl = 0;
      memset(cl, 0, sizeof cl);
      rc = class_values(p, k, iu, n, cl, &ncl, err);
      for (size_t j = 0; j < ncl && !rc; j++) {
        wvbi_results_comparison_row(&w, p->scns[k].s->name, p->o->u[iu], cl[j].name, "accident", cl[j].acc.v,
                                    cl[j].acc.n);
        wvbi_results_comparison_row(&w, p->scns[k].s->name, p->o->u[iu], cl[j].name, "comfort_driver", cl[j].comf.v,
                                    cl[j].comf.n);
      }
      for (size_t j = 0; j < 16; j++) {
        free(cl[j].acc.v);
        free(cl[j].comf.v);
      }
    }
  if (rc) {
    wvbi_io_csv_abort(&w);
    return rc;
  }
  *written = 1;
  return wvbi_io_csv_close(&w, err);
}

/* ---- wvbi run: every vehicle and deck point -------------------------------- */

/* Appends the rows of one per-analysis table to w, prefixed by the case, the
 * record and U; precision[c] digits for column c (0: copied as text). */
static int merge_one(wvbi_csv_writer *w, const char *path, const char *label, size_t r, double U, const int *precision,
                     wvbi_error *err) {
  wvbi_csv_table t;
  int rc = wvbi_io_csv_read(path, &t, err);
  for (size_t q = 0; q < t.n_rows && !rc; q++) {
    wvbi_io_csv_field_str(w, label);
    wvbi_io_csv_field_long(w, (long)r);
    wvbi_io_csv_field_double_prec(w, U, 10);
    for (size_t c = 0; c < t.n_cols && !rc; c++) {
      double x;
      if (!precision[c])
        wvbi_io_csv_field_str(w, t.rows[q][c]);
      else if (!(rc = wvbi_io_csv_get_double(&t, q, c, &x, err)))
        wvbi_io_csv_field_double_prec(w, x, precision[c]);
    }
    wvbi_io_csv_end_row(w);
  }
  if (t.header) wvbi_io_csv_table_free(&t);
  return rc;
}

/* vehicles.csv or deck.csv: every analysis of records 1..n, record by record. */
static int merge(const sweep_plan *p, const wvbi_results_set *rs, size_t n, const char *name, const char *suffix,
                 const char *const *cols, size_t ncols, const int *precision, wvbi_error *err) {
  char path[SWEEP_PATH + 64];
  snprintf(path, sizeof path, "%s/%s", p->o->out, name);
  wvbi_csv_writer w;
  int rc = wvbi_io_csv_open(&w, path, err);
  if (rc) return rc;
  static const char *const pre[3] = {"case", "record", "wind_speed_ms"};
  for (int c = 0; c < 3; c++) wvbi_io_csv_field_str(&w, pre[c]);
  for (size_t c = 0; c < ncols; c++) wvbi_io_csv_field_str(&w, cols[c]);
  wvbi_io_csv_end_row(&w);
  for (size_t r = 1; r <= n && !rc; r++)
    for (size_t i = 0; i < p->n_cases && !rc; i++) {
      sweep_path(p, i, r, suffix, path, sizeof path);
      if (!sweep_exists(path)) continue;
      char label[128];
      wvbi_results_case_label(rs, i, label, sizeof label);
      rc = merge_one(&w, path, label, r, p->o->u[p->cases[i].iu], precision, err);
    }
  if (rc) {
    wvbi_io_csv_abort(&w);
    return rc;
  }
  return wvbi_io_csv_close(&w, err);
}

/* deck_profile.csv (Fig. 12a): the deck of the analysis with the largest
 * vertical pedestrian ratio (the first such in record, then case order). */
static int deck_profile(const sweep_plan *p, const wvbi_results_set *rs, size_t n, size_t *n_lines, wvbi_error *err) {
  size_t bi = 0, br = 0;
  double best = -1.0;
  for (size_t r = 1; r <= n; r++)
    for (size_t i = 0; i < p->n_cases; i++) {
      const double *pk = wvbi_results_peak(rs, i, r);
      if (!isnan(pk[0]) && pk[WVBI_RATIO_PED_VERTICAL] > best) {
        best = pk[WVBI_RATIO_PED_VERTICAL];
        bi = i;
        br = r;
      }
    }
  *n_lines = 0;
  if (!br) return WVBI_OK;
  const wvbi_study *st = p->scns[p->cases[bi].scn].study[p->cases[bi].iu];
  const wvbi_modes *m = st->m;
  char path[SWEEP_PATH + 64];
  sweep_path(p, bi, br, ".deck.csv", path, sizeof path);
  wvbi_csv_table t;
  int rc = wvbi_io_csv_read(path, &t, err);
  if (rc) return rc;
  double *deck = calloc(st->n_lines * m->n_nodes * 4 + 1, sizeof *deck);
  if (!deck) rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  if (!rc && t.n_rows != st->n_lines * m->n_nodes)
    rc = wvbi_error_set(err, WVBI_EIO, "%s: expected a row per deck node and line", path);
  for (size_t q = 0; q < t.n_rows && !rc; q++)
    for (size_t k = 0; k < 4 && !rc; k++) rc = wvbi_io_csv_get_double(&t, q, 2 + k, &deck[q * 4 + k], err);
  wvbi_io_csv_table_free(&t);
  if (!rc)
    rc = wvbi_results_write_deck_profile(p->o->out, m->x, m->n_nodes, st->n_lines, (char(*)[16])st->line_name, deck,
                                         err);
  if (!rc) *n_lines = st->n_lines;
  free(deck);
  return rc;
}

static int write_details(const sweep_plan *p, const wvbi_results_set *rs, size_t n, size_t *n_lines, wvbi_error *err) {
  /* precision of the per-vehicle columns: ratios %.8g, times and speeds %.10g, the rest as text */
  static const int vp[SWEEP_VEHICLE_COLS] = {0, 0, 0, 0, 0, 10, 10, 10, 8, 8, 8, 8, 8, 10, 10, 0, 10, 0, 0, 10};
  static const int dp[6] = {10, 0, 8, 8, 8, 8};
  int rc = merge(p, rs, n, "vehicles.csv", ".vehicles.csv", sweep_vehicle_cols, SWEEP_VEHICLE_COLS, vp, err);
  if (!rc) rc = merge(p, rs, n, "deck.csv", ".deck.csv", sweep_deck_cols, 6, dp, err);
  if (!rc) rc = deck_profile(p, rs, n, n_lines, err);
  return rc;
}

/* The report keeps the results for the caller (copies: the plan is freed). */
static int keep_results(const sweep_plan *p, wvbi_results_set *rs, wvbi_sweep_report *rep, wvbi_error *err) {
  rep->groups = malloc((p->n_groups + 1) * sizeof *rep->groups);
  rep->cases = malloc((p->n_cases + 1) * sizeof *rep->cases);
  rep->u = malloc((p->o->n_u + 1) * sizeof *rep->u);
  rep->scenario_names = calloc(p->n_groups + 1, sizeof *rep->scenario_names);
  if (!rep->groups || !rep->cases || !rep->u || !rep->scenario_names)
    return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  memcpy(rep->cases, p->rcases, p->n_cases * sizeof *rep->cases);
  memcpy(rep->u, p->o->u, p->o->n_u * sizeof *rep->u);
  for (size_t g = 0; g < p->n_groups; g++) {
    rep->groups[g] = p->groups[g];
    snprintf(rep->scenario_names[g], sizeof rep->scenario_names[g], "%s", p->groups[g].scenario);
    rep->groups[g].scenario = rep->scenario_names[g];
  }
  rep->results = *rs;
  rep->results.groups = rep->groups;
  rep->results.cases = rep->cases;
  rep->results.u = rep->u;
  rs->peak = NULL;
  return WVBI_OK;
}

/* The folder's results (docs/formats.md), removed before they are written
 * anew: an aggregation that fails leaves none of an earlier one standing as
 * if it were this one's (the analyses stay for --resume). */
static void remove_results(const char *dir) {
  static const char *const names[] = {"cases.csv",
                                      "summary.csv",
                                      "w95.csv",
                                      "w95_max.csv",
                                      "cwc.csv",
                                      "comparison.csv",
                                      "vehicles.csv",
                                      "deck.csv",
                                      "deck_profile.csv",
                                      "records_by_speed.csv",
                                      "summary_by_speed.csv",
                                      "manifest.yaml",
                                      "plot_cwc.dat",
                                      "plot_options.dat",
                                      "cwc.gp",
                                      "cwc.png",
                                      "w95.gp",
                                      "w95.png",
                                      "comparison.gp",
                                      "comparison.png",
                                      "ratios_options.gp",
                                      "ratios_options.png",
                                      "ratios_vs_speed.gp",
                                      "ratios_vs_speed.png",
                                      "deck_profile.gp",
                                      "deck_profile.png"};
  char path[SWEEP_PATH + 64];
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
    snprintf(path, sizeof path, "%s/%s", dir, names[i]);
    unlink(path);
  }
}

int sweep_write_results(sweep_plan *p, wvbi_sweep_report *rep, wvbi_error *err) {
  const size_t n = rep->interrupted ? sweep_complete_records(p, rep->n_records) : rep->n_records;
  if (n == 0) return wvbi_error_set(err, WVBI_EIO, "stopped before the first record finished: nothing written");
  remove_results(p->o->out);
  rep->n_records = n;
  wvbi_results_set rs = sweep_plan_results(p);
  size_t n_lines = 0;
  int comparison = 0;
  int rc = sweep_load_peaks(p, n, &rs, &rep->steps_at_max_iter, &rep->analyses_at_max_iter, err);
  if (!rc && p->o->details) rc = write_details(p, &rs, n, &n_lines, err);
  if (!rc) rc = wvbi_results_write_tables(&rs, n, p->o->out, err);
  if (!rc) rc = write_comparison(p, n, &comparison, err);
  if (!rc) {
    const wvbi_scenario *scns[16];
    size_t modes[16];
    const char *reports[16];
    for (size_t k = 0; k < p->n_scn && k < 16; k++) {
      scns[k] = p->scns[k].s;
      modes[k] = p->scns[k].m->n_modes;
      reports[k] = p->scns[k].report;
    }
    p->seconds[0] = wvbi_core_now() - p->t_start;
    wvbi_results_manifest m = {.command = p->o->command ? p->o->command : "sweep",
                               .n_scenarios = p->n_scn,
                               .scenarios = scns,
                               .n_modes = modes,
                               .traffic_reports = reports,
                               .n_records = n,
                               .stopped = rep->stopped[0] ? rep->stopped : NULL,
                               .n_failed = rep->n_failed,
                               .steps_at_max_iter = rep->steps_at_max_iter,
                               .analyses_at_max_iter = rep->analyses_at_max_iter};
    memcpy(m.seconds, p->seconds, sizeof m.seconds);
    rc = wvbi_results_write_manifest(&rs, &m, p->o->out, err);
  }
  if (!rc) rc = wvbi_results_plots(&rs, p->o->out, n_lines, comparison, err);
  if (!rc || rc == WVBI_EIO) {
    /* the tables are complete even when a plot is not: keep what the caller reports */
    wvbi_error e2 = {0};
    const int krc = keep_results(p, &rs, rep, rc ? &e2 : err);
    if (!rc) rc = krc;
  }
  wvbi_results_set_free(&rs);
  return rc;
}
