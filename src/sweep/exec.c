/* The execution of a sweep plan. Work units are (scenario, record): a unit
 * makes the pavement surfaces of its scenario's options once, the wind record
 * and buffeting forces once per U, then runs every case of the scenario on
 * that record. Units are handed out dynamically to every OpenMP thread and
 * process sharing the output folder by a counter in that folder, incremented
 * under an fcntl lock (docs/design.md). Every finished analysis is files
 * written atomically, the peaks last, so a sweep killed at any moment resumes
 * without losing, duplicating or recomputing an analysis; results do not
 * depend on the thread or process count. */
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "sweep/sweep_impl.h"
#include "wvbi/io.h"
#include "wvbi/traffic.h"

/* ---- processes ---------------------------------------------------------- */

void sweep_barrier(const sweep_plan *p) {
  if (p->o->comm) p->o->comm->barrier(p->o->comm->ctx);
}

void sweep_bcast(const sweep_plan *p, int *v) {
  if (p->o->comm) p->o->comm->bcast_int(p->o->comm->ctx, v);
}

unsigned long long sweep_sum(const sweep_plan *p, unsigned long long v) {
  return p->o->comm ? p->o->comm->sum(p->o->comm->ctx, v) : v;
}

/* What the workers share. */
typedef struct exec_ctx {
  sweep_plan *p;
  size_t done, total; /* analyses, for the progress line */
  double t0;
  int tty;
  size_t failed;
  int abort;               /* stop_on_failure: the first failure stops every worker */
  wvbi_error first;        /* ... and is reported */
  struct unit_inputs *pre; /* the first unit's inputs, made while SUMO records */
  int analysis_threads;    /* threads of one analysis (wvbi_analysis_hooks) */
} exec_ctx;

static void progress(exec_ctx *c) {
  if (c->p->o->quiet || c->p->rank != 0) return;
  const double el = wvbi_core_now() - c->t0;
  const double rate = el > 0 ? (double)c->done / el : 0;
  const double eta = rate > 0 ? (double)(c->total - c->done) / rate : 0;
  if (c->tty)
    wvbi_core_fprintf(stderr, "\r  [%-30.*s] %zu/%zu analyses, %.2f/s, ETA %.0f s   ",
                      (int)(30 * c->done / (c->total ? c->total : 1)), "##############################", c->done,
                      c->total, rate, eta);
  else if (c->done % 10 == 0 || c->done == c->total)
    wvbi_core_fprintf(stderr, "  %zu/%zu analyses, %.2f/s, ETA %.0f s\n", c->done, c->total, rate, eta);
}

static void add_seconds(sweep_plan *p, int k, double s) {
#pragma omp atomic
  p->seconds[k] += s;
}

/* ---- one analysis ----------------------------------------------------------- */

const char *const sweep_vehicle_cols[SWEEP_VEHICLE_COLS] = {"vehicle_id",
                                                            "vehicle_model",
                                                            "vclass",
                                                            "lane",
                                                            "direction",
                                                            "speed_kmh",
                                                            "t_enter_s",
                                                            "t_exit_s",
                                                            "eta_overturning",
                                                            "eta_sideslip",
                                                            "eta_accident",
                                                            "eta_comfort_centroid",
                                                            "eta_comfort_driver",
                                                            "t_peak_accident_s",
                                                            "x_peak_accident_m",
                                                            "lost_contact",
                                                            "t_wheel_off_s",
                                                            "side_off",
                                                            "removed",
                                                            "mass_kg"};
const char *const sweep_deck_cols[6] = {"x_m",
                                        "line",
                                        "eta_ped_lateral_storm",
                                        "eta_ped_vertical_storm",
                                        "eta_ped_lateral_frequent",
                                        "eta_ped_vertical_frequent"};

/* The vehicles of an analysis, written when it is done: their strings
 * copied (a result's are valid only until the analysis ends). */
typedef struct vrow_buf {
  wvbi_vehicle_result *v;
  size_t n, cap;
} vrow_buf;

static void vrow_free(vrow_buf *b) {
  for (size_t i = 0; i < b->n; i++) {
    free((char *)b->v[i].name);
    free((char *)b->v[i].model);
    free((char *)b->v[i].vclass);
  }
  free(b->v);
}

static int keep_vehicle(void *ctx, const wvbi_vehicle_result *r) {
  vrow_buf *b = ctx;
  if (b->n == b->cap) {
    const size_t cap = b->cap ? 2 * b->cap : 64;
    wvbi_vehicle_result *n = realloc(b->v, cap * sizeof *n);
    if (!n) return 1;
    b->v = n;
    b->cap = cap;
  }
  wvbi_vehicle_result *v = &b->v[b->n];
  *v = *r;
  v->name = r->name ? strdup(r->name) : NULL;
  v->model = strdup(r->model ? r->model : "");
  v->vclass = strdup(r->vclass ? r->vclass : "");
  b->n++;
  return (r->name && !v->name) || !v->model || !v->vclass;
}

static void header(wvbi_csv_writer *w, const char *const *cols, size_t n) {
  for (size_t i = 0; i < n; i++) wvbi_io_csv_field_str(w, cols[i]);
  wvbi_io_csv_end_row(w);
}

static int write_vehicles(const char *path, const vrow_buf *vb, const wvbi_study *st, wvbi_error *err) {
  wvbi_csv_writer w;
  int rc = wvbi_io_csv_open(&w, path, err);
  if (rc) return rc;
  header(&w, sweep_vehicle_cols, SWEEP_VEHICLE_COLS);
  for (size_t i = 0; i < vb->n; i++) {
    const wvbi_vehicle_result *v = &vb->v[i];
    if (v->name && v->name[0])
      wvbi_io_csv_field_str(&w, v->name);
    else
      wvbi_io_csv_field_long(&w, v->id);
    wvbi_io_csv_field_str(&w, v->model);
    wvbi_io_csv_field_str(&w, v->vclass);
    wvbi_io_csv_field_long(&w, v->lane);
    wvbi_io_csv_field_str(&w, v->direction > 0 ? "forward" : "backward");
    const double x[10] = {v->speed_kmh,
                          v->t_enter,
                          v->t_exit,
                          v->eta_overturning,
                          v->eta_sideslip,
                          v->eta_accident,
                          v->eta_comfort_centroid,
                          v->eta_comfort_driver,
                          v->t_peak,
                          v->x_peak};
    for (int k = 0; k < 10; k++) wvbi_io_csv_field_double(&w, x[k]);
    wvbi_io_csv_field_long(&w, v->lost_contact);
    wvbi_io_csv_field_double(&w, v->t_wheel_off);
    wvbi_io_csv_field_long(&w, v->side_off);
    wvbi_io_csv_field_long(&w, v->removed);
    /* the vehicle's mass as its model (and variant: its drawn payload) has it */
    double mass = 0;
    for (size_t k = 0; k < st->reg.n; k++)
      if (strcmp(st->reg.models[k].name, v->model) == 0) mass = st->reg.models[k].mass;
    wvbi_io_csv_field_double(&w, mass);
    wvbi_io_csv_end_row(&w);
  }
  return wvbi_io_csv_close(&w, err);
}

static int write_deck(const char *path, const wvbi_study *st, const double *deck, wvbi_error *err) {
  wvbi_csv_writer w;
  int rc = wvbi_io_csv_open(&w, path, err);
  if (rc) return rc;
  header(&w, sweep_deck_cols, 6);
  const wvbi_modes *m = st->m;
  for (size_t l = 0; l < st->n_lines; l++)
    for (size_t i = 0; i < m->n_nodes; i++) {
      wvbi_io_csv_field_double(&w, m->x[i]);
      wvbi_io_csv_field_str(&w, st->line_name[l]);
      for (int k = 0; k < 4; k++) wvbi_io_csv_field_double(&w, deck[(l * m->n_nodes + i) * 4 + (size_t)k]);
      wvbi_io_csv_end_row(&w);
    }
  return wvbi_io_csv_close(&w, err);
}

/* The files of one analysis: its vehicles, its deck (details), then its peaks,
 * whose file marks the analysis as done. */
static int write_analysis(const sweep_plan *p, size_t i, size_t r, const wvbi_study *st,
                          const wvbi_analysis_result *res, const vrow_buf *vb, wvbi_error *err) {
  char path[SWEEP_PATH + 64];
  sweep_path(p, i, r, ".vehicles.csv", path, sizeof path);
  int rc = write_vehicles(path, vb, st, err);
  if (!rc && p->o->details) {
    sweep_path(p, i, r, ".deck.csv", path, sizeof path);
    rc = write_deck(path, st, res->deck, err);
  }
  if (rc) return rc;
  sweep_path(p, i, r, ".csv", path, sizeof path);
  wvbi_csv_writer w;
  if ((rc = wvbi_io_csv_open(&w, path, err))) return rc;
  for (int k = 0; k < WVBI_N_RATIOS; k++) wvbi_io_csv_field_str(&w, wvbi_scenario_ratio_name((wvbi_ratio)k));
  wvbi_io_csv_field_str(&w, "n_vehicles");
  wvbi_io_csv_field_str(&w, "lost_contact");
  wvbi_io_csv_field_str(&w, "steps_at_max_iter");
  wvbi_io_csv_end_row(&w);
  for (int k = 0; k < WVBI_N_RATIOS; k++) wvbi_io_csv_field_double(&w, res->peak[k]);
  wvbi_io_csv_field_long(&w, (long)res->n_vehicles);
  wvbi_io_csv_field_long(&w, res->lost_contact);
  wvbi_io_csv_field_long(&w, res->steps_at_max_iter);
  wvbi_io_csv_end_row(&w);
  return wvbi_io_csv_close(&w, err);
}

/* A failed analysis: recorded with its reason and the sweep goes on, or (run)
 * the first failure stops every worker and is reported. */
static void failed(exec_ctx *c, size_t i, size_t r, const wvbi_error *e) {
  if (c->p->o->stop_on_failure) {
#pragma omp critical(wvbi_sweep_abort)
    if (!c->abort) {
      c->abort = 1;
      c->first = *e;
    }
    return;
  }
  char path[SWEEP_PATH + 64];
  sweep_path(c->p, i, r, ".failed", path, sizeof path);
  wvbi_error ignore;
  wvbi_io_write_text(path, e->msg, &ignore);
#pragma omp atomic
  c->failed++;
}

static int stopping(const exec_ctx *c) {
  int a;
#pragma omp atomic read
  a = c->abort;
  return a || (c->p->o->stop && *c->p->o->stop);
}

/* Case i on record rec. */
static void analyse(exec_ctx *c, size_t i, size_t r, wvbi_study *st, const wvbi_record *rec) {
  sweep_plan *p = c->p;
  char prefix[SWEEP_PATH + 300] = "";
  if (p->o->details) {
    wvbi_results_set view = sweep_plan_results(p);
    char label[128];
    wvbi_results_case_label(&view, i, label, sizeof label);
    snprintf(prefix, sizeof prefix, "%s/histories/%s_r%zu_", p->o->out, label, r);
  }
  vrow_buf vb = {0};
  wvbi_analysis_hooks hooks = {keep_vehicle, &vb, prefix[0] ? prefix : NULL, p->o->stop, c->analysis_threads};
  wvbi_analysis_result res;
  wvbi_error e = {0};
  int rc = wvbi_study_analyse(st, rec, p->cases[i].V, &hooks, &res, &e);
  if (p->o->stop && *p->o->stop) {
    if (!rc) wvbi_study_result_free(&res);
    vrow_free(&vb);
    return; /* interrupted: this analysis is not done */
  }
  if (!rc) {
    add_seconds(p, 4, res.seconds[0]);
    add_seconds(p, 5, res.seconds[1]);
    rc = write_analysis(p, i, r, st, &res, &vb, &e);
    if (!rc && p->o->details && res.traffic_report[0] && !p->o->quiet)
      fprintf(stderr, "%s  record %zu: %s\n", c->tty ? "\n" : "", r, res.traffic_report);
    wvbi_study_result_free(&res);
  }
  if (rc) failed(c, i, r, &e);
  vrow_free(&vb);
#pragma omp critical(wvbi_sweep_progress)
  {
    c->done++;
    progress(c);
  }
}

/* The cases of scenario k and wind speed iu still to analyse on record r. */
static int pending(const sweep_plan *p, size_t k, size_t iu, size_t r, size_t i) {
  const sweep_case *cs = &p->cases[i];
  if (cs->scn != k || (iu != (size_t)-1 && cs->iu != iu)) return 0;
  char path[SWEEP_PATH + 64];
  sweep_path(p, i, r, ".csv", path, sizeof path);
  return !sweep_exists(path);
}

/* A unit's inputs that do not depend on the traffic: the pavement surfaces of
 * its scenario's options and the wind record (with its buffeting forces) of
 * one U; made ahead for the first unit while SUMO records (sweep_exec). */
typedef struct unit_inputs {
  size_t k, r, n_opt;
  wvbi_surface_spec *specs;
  wvbi_surface **surf;
  size_t iu;        /* the U of wind (n_u: none made) */
  wvbi_record wind; /* its wind and buffeting */
  int made;
} unit_inputs;

static void inputs_free(unit_inputs *in) {
  for (size_t q = 0; q < in->n_opt; q++) {
    if (in->surf) wvbi_pavement_surface_free(in->surf[q]);
    if (in->specs) wvbi_pavement_spec_free(&in->specs[q]);
  }
  free(in->surf);
  free(in->specs);
  wvbi_study_record_free(&in->wind);
  memset(in, 0, sizeof *in);
}

/* The surfaces of scenario k's options on record r. */
static int inputs_surfaces(sweep_plan *p, size_t k, size_t r, unit_inputs *in, wvbi_error *err) {
  sweep_scn *sc = &p->scns[k];
  memset(in, 0, sizeof *in);
  in->k = k;
  in->r = r;
  in->iu = p->o->n_u;
  in->n_opt = sc->n_opt;
  in->specs = calloc(sc->n_opt, sizeof *in->specs);
  in->surf = calloc(sc->n_opt, sizeof *in->surf);
  int rc = (!in->specs || !in->surf) ? wvbi_error_set(err, WVBI_ENOMEM, "out of memory") : WVBI_OK;
  const double t0 = wvbi_core_now();
  for (size_t q = 0; q < sc->n_opt && !rc; q++) {
    rc = wvbi_study_surface_spec(sc->study[0], sc->opt[q].road, sc->opt[q].corr, sc->opt[q].rw, &in->specs[q], err);
    /* a flat road (perfect, no joint step) needs no surface at all */
    const int flat = in->specs[q].gd0 == 0 && in->specs[q].misalignment == 0;
    if (!rc && !flat) rc = wvbi_pavement_surface_generate(&in->specs[q], r, &in->surf[q], err);
  }
  add_seconds(p, 3, wvbi_core_now() - t0);
  return rc;
}

/* The wind record and buffeting forces of (U iu, record r) into rec: once per
 * (U, record); none in still air. */
static int inputs_wind(sweep_plan *p, const wvbi_study *st, size_t r, wvbi_record *rec, wvbi_error *err) {
  const double t1 = wvbi_core_now();
  int rc = wvbi_wind_record_generate(st->wind_factors, r, &rec->wind, err);
  if (!rc) rc = wvbi_aero_deck_buffeting(st->aero, st->m, rec->wind, &rec->buffeting, err);
  add_seconds(p, 2, wvbi_core_now() - t1);
  return rc;
}

/* One unit: scenario k, record r, every case of that scenario; its inputs
 * from `pre` when they were made ahead. */
static void run_unit(exec_ctx *c, size_t k, size_t r, unit_inputs *pre) {
  sweep_plan *p = c->p;
  sweep_scn *sc = &p->scns[k];
  size_t todo = 0;
  for (size_t i = 0; i < p->n_cases; i++) {
    if (p->cases[i].scn != k) continue;
    if (pending(p, k, (size_t)-1, r, i))
      todo++;
    else {
#pragma omp atomic
      c->done++;
    }
  }
  unit_inputs in = {0};
#pragma omp critical(wvbi_sweep_pre)
  if (pre && pre->made && pre->k == k && pre->r == r) {
    in = *pre;
    memset(pre, 0, sizeof *pre);
  }
  if (!todo) { /* resumed: done before */
    inputs_free(&in);
    return;
  }
  wvbi_error err = {0};
  int rc = WVBI_OK;
  if (!in.made) rc = inputs_surfaces(p, k, r, &in, &err);
  for (size_t iu = 0; iu < p->o->n_u && !rc && !stopping(c); iu++) {
    wvbi_study *st = sc->study[iu];
    wvbi_record rec = {.r = r};
    if (in.iu == iu) { /* made ahead */
      rec.wind = in.wind.wind;
      rec.buffeting = in.wind.buffeting;
      memset(&in.wind, 0, sizeof in.wind);
    }
    for (size_t i = 0; i < p->n_cases && !rc && !stopping(c); i++) {
      if (!pending(p, k, iu, r, i)) continue;
      if (!rec.wind && st->wind_factors && (rc = inputs_wind(p, st, r, &rec, &err))) break;
      rec.surface = in.surf[p->cases[i].opt];
      rec.surface_spec = &in.specs[p->cases[i].opt];
      analyse(c, i, r, st, &rec);
    }
    rec.surface = NULL; /* owned by in.surf[] */
    wvbi_study_record_free(&rec);
  }
  inputs_free(&in);
  if (rc) {
    /* the unit's inputs failed: every pending case of the unit fails */
    for (size_t i = 0; i < p->n_cases; i++)
      if (pending(p, k, (size_t)-1, r, i)) failed(c, i, r, &err);
    if (!p->o->stop_on_failure && !p->o->quiet)
      fprintf(stderr, "\nwvbi sweep: scenario %s, record %zu: %s\n", sc->s->name, r, err.msg);
  }
}

#ifdef _OPENMP
/* The first unit's inputs (scenario 0, record `first`): its surfaces and the
 * wind of its first U in moving air. A failure leaves nothing made: the unit
 * then makes them itself and reports the error. */
static void inputs_ahead(sweep_plan *p, size_t first, unit_inputs *pre) {
  wvbi_error e = {0};
  if (inputs_surfaces(p, 0, first, pre, &e)) {
    inputs_free(pre);
    return;
  }
  for (size_t iu = 0; iu < p->o->n_u; iu++) {
    const wvbi_study *st = p->scns[0].study[iu];
    if (!st->wind_factors) continue;
    if (inputs_wind(p, st, first, &pre->wind, &e)) {
      inputs_free(pre);
      return;
    }
    pre->iu = iu;
    break;
  }
  pre->made = 1;
}
#endif

/* The next unit from the counter file, or -1. */
static long next_unit(const char *path) {
  int fd = open(path, O_RDWR);
  if (fd < 0) return -1;
  struct flock lk = {.l_type = F_WRLCK, .l_whence = SEEK_SET, .l_start = 0, .l_len = 0};
  long u = -1;
  if (fcntl(fd, F_SETLKW, &lk) == 0) {
    char buf[32] = {0};
    if (pread(fd, buf, sizeof buf - 1, 0) > 0) u = strtol(buf, NULL, 10);
    char out[32];
    const int n = snprintf(out, sizeof out, "%ld\n", u + 1);
    if (u < 0 || pwrite(fd, out, (size_t)n, 0) != n) u = -1;
    lk.l_type = F_UNLCK;
    fcntl(fd, F_SETLK, &lk);
  }
  close(fd);
  return u;
}

/* ---- set-up --------------------------------------------------------------- */

/* Wind factors per (scenario, U), threads over U. The lanes the traffic
 * drives on do not depend on U: they are found once per scenario, here in
 * the calling thread (a SUMO scenario's from its network through libsumo,
 * one simulation per process), before the threads. */
static int make_studies(sweep_plan *p, int threads, wvbi_error *err) {
  (void)threads; /* without OpenMP */
  const double t0 = wvbi_core_now();
  for (size_t k = 0; k < p->n_scn; k++) {
    sweep_scn *sc = &p->scns[k];
    double lane_e[WVBI_MAX_ROAD_LANES];
    size_t n_lanes = 0;
    if (sc->s->traffic.kind != WVBI_TRAFFIC_NONE) {
      const int lrc = wvbi_traffic_lanes(sc->s, lane_e, WVBI_MAX_ROAD_LANES, &n_lanes, err);
      if (lrc) return lrc;
    }
    sc->study = calloc(p->o->n_u, sizeof *sc->study);
    int frc = sc->study ? WVBI_OK : wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
    for (size_t iu = 0; iu < p->o->n_u; iu++) {
      wvbi_error e2 = {0};
      int skip;
#pragma omp atomic read
      skip = frc;
      if (skip) continue;
      int r2 = wvbi_study_create_on_lanes(sc->s, sc->m, p->o->u[iu], lane_e, n_lanes, &sc->study[iu], &e2);
      if (r2) {
#pragma omp critical(wvbi_sweep_err)
        if (!frc) {
          frc = r2;
          *err = e2;
        }
      }
    }
    if (frc) return frc;
  }
  p->seconds[1] = wvbi_core_now() - t0;
  return WVBI_OK;
}

/* A resumed sweep's recording of policy state pol, when it is the one these
 * inputs make: its key (wvbi_traffic_recording_key_make) on its first line. */
static int recording_current(const sweep_scn *sc, int pol, int *current, wvbi_error *err) {
  *current = 0;
  char stored[33], now[33];
  if (!sweep_exists(sc->replay[pol]) || wvbi_traffic_recording_key_read(sc->replay[pol], stored)) return WVBI_OK;
  const int rc = wvbi_traffic_recording_key_make(sc->s, pol ? 1e9 : -1.0, now, err);
  *current = !rc && strcmp(stored, now) == 0;
  return rc;
}

/* SUMO once per scenario and policy state, recorded by rank 0 and shared as
 * files; every analysis replays it (the same bytes as live coupling). A
 * resumed sweep keeps a recording only when its key is what the inputs give
 * now (an edited route file, network or sumocfg records again). */
static int record_traffic(sweep_plan *p, wvbi_error *err) {
  const wvbi_sweep_options *o = p->o;
  int rc = WVBI_OK;
  for (size_t k = 0; k < p->n_scn && !rc; k++) {
    sweep_scn *sc = &p->scns[k];
    if (sc->s->traffic.kind != WVBI_TRAFFIC_SUMO) continue;
    for (int pol = 0; pol < 2 && !rc; pol++) {
      snprintf(sc->replay[pol], sizeof sc->replay[pol], "%s/traffic/%s_policy%d.csv", o->out, sc->s->name, pol);
      int need = 0;
      for (size_t iu = 0; iu < o->n_u; iu++)
        need |= (sc->s->traffic.policy.active && o->u[iu] >= sc->s->traffic.policy.wind_threshold) == pol;
      if (!need || p->rank != 0) continue;
      int current = 0;
      if (o->resume && !o->fresh && (rc = recording_current(sc, pol, &current, err))) break;
      if (current) continue;
      if (!o->quiet)
        fprintf(stderr, "wvbi: recording the SUMO traffic of %s%s%s...\n", sc->s->name, pol ? " (policy applied)" : "",
                o->resume && !o->fresh && sweep_exists(sc->replay[pol]) ? " again: its inputs changed" : "");
      rc = wvbi_traffic_record(sc->s, pol ? 1e9 : -1.0, sc->replay[pol], sc->report, sizeof sc->report, err);
      if (!rc && !o->quiet) fprintf(stderr, "  %s\n", sc->report);
    }
  }
  int all = rc;
  sweep_bcast(p, &all);
  if (!rc && all) rc = wvbi_error_set(err, all, "sweep: rank 0 could not record the SUMO traffic");
  return rc;
}

/* SUMO scenarios: every study replays the recording of its policy state. */
static int replaying_studies(sweep_plan *p, wvbi_error *err) {
  for (size_t k = 0; k < p->n_scn; k++) {
    sweep_scn *sc = &p->scns[k];
    if (sc->s->traffic.kind != WVBI_TRAFFIC_SUMO) continue;
    for (size_t iu = 0; iu < p->o->n_u; iu++) {
      wvbi_scenario *cp = malloc(sizeof *cp);
      if (!cp) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
      *cp = *sc->s; /* shallow: owned by sc->s; only the traffic source differs */
      cp->traffic.kind = WVBI_TRAFFIC_REPLAY;
      cp->traffic.replay =
          sc->replay[sc->s->traffic.policy.active && p->o->u[iu] >= sc->s->traffic.policy.wind_threshold];
      sc->study[iu]->s = cp;
    }
  }
  return WVBI_OK;
}

/* ---- rounds of records ------------------------------------------------------ */

/* Records 1..n_rec, units handed out from `first`. */
static int run_round(exec_ctx *c, size_t first, size_t n_rec, int threads, wvbi_error *err) {
  (void)threads; /* without OpenMP */
  sweep_plan *p = c->p;
  char counter[SWEEP_PATH + 32];
  snprintf(counter, sizeof counter, "%s/.next-unit", p->o->out);
  int rc = WVBI_OK;
  if (p->rank == 0) {
    FILE *f = fopen(counter, "w");
    if (!f || fprintf(f, "%zu\n", (first - 1) * p->n_scn) < 0 || fclose(f))
      rc = wvbi_error_set(err, WVBI_EIO, "%s: cannot write", counter);
  }
  int all = rc;
  sweep_bcast(p, &all);
  if (all) return rc ? rc : wvbi_error_set(err, all, "%s: rank 0 cannot write", counter);
  sweep_barrier(p);
  const size_t n_units = p->n_scn * n_rec;
  c->total = p->n_cases * n_rec;
#pragma omp parallel num_threads(threads)
  for (;;) {
    long u = 0;
#pragma omp critical(wvbi_sweep_next)
    u = next_unit(counter);
    if (u < 0 || (size_t)u >= n_units || stopping(c)) break;
    /* records outermost, so that every process and thread works on low records first */
    run_unit(c, (size_t)u % p->n_scn, (size_t)u / p->n_scn + 1, c->pre);
  }
  sweep_barrier(p);
  return WVBI_OK;
}

/* records: auto: rank 0 checks every case's targets on the records done. */
static int targets_met(const sweep_plan *p, size_t n_rec, wvbi_error *err) {
  int met = 0;
  if (p->rank == 0) {
    wvbi_results_set rs = sweep_plan_results(p);
    if (sweep_load_peaks(p, n_rec, &rs, NULL, NULL, err) == WVBI_OK) met = wvbi_results_targets_met(&rs, n_rec);
    wvbi_results_set_free(&rs);
  }
  sweep_bcast(p, &met);
  return met;
}

/* SUMO's recording overlaps the set-up where it is worth it and safe: a
 * scenario records, one process (no MPI calls from a second thread), OpenMP
 * and a second core (whatever the analyses' thread count: the recording is
 * one thread). */
static int overlap_recording(const sweep_plan *p) {
#ifdef _OPENMP
  if (p->o->comm || sysconf(_SC_NPROCESSORS_ONLN) < 2) return 0;
  for (size_t k = 0; k < p->n_scn; k++)
    if (p->scns[k].s->traffic.kind == WVBI_TRAFFIC_SUMO) return 1;
#else
  (void)p;
#endif
  return 0;
}

/* A second thread inside each analysis where asked for and a core is there
 * for it: one process (ranks may share a machine's cores), OpenMP, and 2
 * cores per worker. */
static int analysis_threads(const sweep_plan *p, int threads) {
#ifdef _OPENMP
  if (p->o->analysis_threads > 1 && !p->o->comm && sysconf(_SC_NPROCESSORS_ONLN) >= 2L * threads) return 2;
#else
  (void)p;
  (void)threads;
#endif
  return 1;
}

int sweep_exec(sweep_plan *p, wvbi_sweep_report *rep, wvbi_error *err) {
  const wvbi_sweep_options *o = p->o;
  int threads = o->threads > 0 ? o->threads : 1;
#ifndef _OPENMP
  if (threads > 1 && !o->quiet && p->rank == 0)
    fprintf(stderr, "wvbi: built without OpenMP (WVBI_OPENMP=OFF): 1 thread\n");
  threads = 1;
#endif
  unit_inputs pre = {0};
  exec_ctx c = {.p = p,
                .t0 = wvbi_core_now(),
                .tty = p->rank == 0 && isatty(STDERR_FILENO),
                .pre = &pre,
                .analysis_threads = analysis_threads(p, threads)};
  /* the studies first: a SUMO scenario's lanes come from its network through
   * libsumo, which serves one simulation at a time (make_studies) */
  int rc = make_studies(p, threads, err);
  if (!rc && overlap_recording(p) && !o->setup_only) {
    /* SUMO records in this thread; meanwhile another makes the first unit's
     * surfaces and wind record (1.9 s of a peak hour) */
#ifdef _OPENMP
#pragma omp parallel num_threads(2)
    {
      if (omp_get_thread_num() == 0)
        rc = record_traffic(p, err); /* the calling thread, as the lanes */
      else
        inputs_ahead(p, 1, &pre);
    }
#endif
  } else if (!rc) {
    rc = record_traffic(p, err);
  }
  if (!rc) rc = replaying_studies(p, err);
  if (!rc) rc = sweep_case_keys(p, err);
  if (rc || o->setup_only) {
    inputs_free(&pre);
    if (!rc) snprintf(rep->stopped, sizeof rep->stopped, "set up only (--setup-only): no analysis run");
    return rc;
  }
  /* records: auto in rounds of one record per worker (at least 2 to start) */
  const size_t workers = (size_t)threads * (size_t)p->size;
  size_t n_rec = o->records_auto ? (workers > 2 ? workers : 2) : o->records;
  if (n_rec > o->records) n_rec = o->records;
  for (size_t first = 1;;) {
    if ((rc = run_round(&c, first, n_rec, threads, err))) break;
    int stop = stopping(&c);
    sweep_bcast(p, &stop);
    if (stop || !o->records_auto) break;
    if (targets_met(p, n_rec, err)) {
      snprintf(rep->stopped, sizeof rep->stopped, "every requested ratio met its W95 target");
      break;
    }
    if (n_rec >= o->records) {
      snprintf(rep->stopped, sizeof rep->stopped, "the maximum number of records was reached");
      break;
    }
    first = n_rec + 1;
    n_rec = n_rec + workers > o->records ? o->records : n_rec + workers;
  }
  inputs_free(&pre);         /* made ahead for a unit that had nothing left to do */
  wvbi_core_large_release(); /* the wind records' blocks kept for reuse */
  if (rc) return rc;
  if (c.tty && !o->quiet) fprintf(stderr, "\n");
  rep->n_failed = (size_t)sweep_sum(p, c.failed);
  rep->n_records = n_rec;
  if (c.abort) {
    *err = c.first;
    return c.first.status ? c.first.status : WVBI_EINTERNAL;
  }
  int interrupted = o->stop && *o->stop;
  sweep_bcast(p, &interrupted);
  if (interrupted) {
    rep->interrupted = 1;
    snprintf(rep->stopped, sizeof rep->stopped, "interrupted");
  }
  return WVBI_OK;
}
