/* The assessment observer: running accident ratios and acceleration records
 * per vehicle while it is on the road (memory grows with the vehicles present
 * and their trip length only), and the modal accelerations of the deck from
 * which pedestrian comfort is computed over the whole deck (Eq. 15) as band
 * mean squares of the modal spectra projected on the shapes p, h, alpha of
 * every node: memory ~ modes x steps, not points x steps. */
#include <cblas.h>
#include <math.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "assess/assess_impl.h"
#include "wvbi/assess.h"

/* A vehicle's records: the acceleration at the centroid y, z and at the
 * driver's seat y, z, one float per step. */
typedef struct records {
  float *acc[4];
  size_t n, cap;
} records;

typedef struct track {
  int active;
  wvbi_vehicle_result r;
  records rec;
} track;

/* A finished trip whose comfort is assessed by an OpenMP task
 * (wvbi_assess_defer); its result is passed on in the order of the exits. */
typedef struct trip {
  wvbi_vehicle_result r;
  records rec;
  int rc;
  _Atomic int done;
  struct trip *next; /* the next trip to end */
} trip;

/* What a comfort assessment works in: the records' workspaces by length, most
 * recently used first (the trips of a convoy differ by a step or so), and a
 * pair of records in double. One per thread. */
typedef struct workspace {
  wvbi_assess_rms *rms[4];
  double *buf;
  size_t buf_cap;
} workspace;

#define N_WORKSPACES 2

struct wvbi_assess {
  wvbi_assess_config cfg;
  track *tracks;
  double *qdd; /* modal accelerations: qdd[k * max_steps + i] */
  size_t steps;
  workspace ws[N_WORKSPACES];
  int defer;
  trip *first, *last; /* the trips whose comfort is under way, in the order of their exits */
  records *spare;     /* records of passed-on trips, for the next vehicles */
  size_t n_spare, spare_cap;
  int failed; /* a task ran out of memory, or on_vehicle stopped the run */
};

static void records_free(records *r) {
  for (int c = 0; c < 4; c++) free(r->acc[c]);
  memset(r, 0, sizeof *r);
}

void wvbi_assess_free(wvbi_assess *a) {
  if (!a) return;
  for (size_t s = 0; a->tracks && s < a->cfg.max_vehicles; s++) records_free(&a->tracks[s].rec);
  free(a->tracks);
  free(a->qdd);
  for (int k = 0; k < N_WORKSPACES; k++) {
    for (size_t i = 0; i < sizeof a->ws[k].rms / sizeof a->ws[k].rms[0]; i++) wvbi_assess_rms_free(a->ws[k].rms[i]);
    free(a->ws[k].buf);
  }
  for (trip *j = a->first, *next; j; j = next) { /* after a failed run */
    next = j->next;
    records_free(&j->rec);
    free(j);
  }
  for (size_t i = 0; i < a->n_spare; i++) records_free(&a->spare[i]);
  free(a->spare);
  free(a);
}

int wvbi_assess_create(const wvbi_assess_config *cfg, wvbi_assess **out, wvbi_error *err) {
  *out = NULL;
  wvbi_assess *a = calloc(1, sizeof *a);
  if (!a) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  a->cfg = *cfg;
  a->tracks = calloc(cfg->max_vehicles, sizeof *a->tracks);
  if (cfg->modes && cfg->max_steps) a->qdd = malloc(cfg->modes->n_modes * cfg->max_steps * sizeof *a->qdd);
  if (!a->tracks || (cfg->modes && cfg->max_steps && !a->qdd)) {
    wvbi_assess_free(a);
    return wvbi_error_set(err, WVBI_ENOMEM, "out of memory for the assessment");
  }
  *out = a;
  return WVBI_OK;
}

void wvbi_assess_reset(wvbi_assess *a) {
  a->steps = 0;
  for (size_t s = 0; s < a->cfg.max_vehicles; s++) a->tracks[s].active = 0;
}

static int on_enter(void *ctx, const wvbi_engine *e, long slot, const wvbi_traffic_vehicle *tv) {
  wvbi_assess *a = ctx;
  track *t = &a->tracks[slot];
  t->active = 1;
  memset(&t->r, 0, sizeof t->r);
  t->r.id = tv->id;
  t->r.name = tv->name;
  t->r.model = wvbi_engine_vehicle_at(e, slot)->model->name;
  t->r.vclass = tv->vclass ? tv->vclass : "";
  t->r.lane = tv->lane;
  t->r.direction = tv->direction;
  t->r.speed_kmh = tv->speed * 3.6;
  t->r.t_enter = wvbi_engine_time(e);
  t->r.eta_overturning = t->r.eta_sideslip = t->r.eta_accident = -1.0;
  if (!t->rec.cap && a->n_spare) t->rec = a->spare[--a->n_spare]; /* a passed-on trip's records */
  t->rec.n = 0;
  return 0;
}

static int pass_on(wvbi_assess *a);

static int grow(records *r) {
  size_t cap = r->cap ? 2 * r->cap : 8192;
  for (int c = 0; c < 4; c++) {
    float *p = realloc(r->acc[c], cap * sizeof *p);
    if (!p) return -1;
    r->acc[c] = p;
  }
  r->cap = cap;
  return 0;
}

void wvbi_assess_deck_record(wvbi_assess *a, const double *qdd) {
  if (!a->qdd || a->steps >= a->cfg.max_steps) return;
  for (size_t k = 0; k < a->cfg.modes->n_modes; k++) a->qdd[k * a->cfg.max_steps + a->steps] = qdd[k];
  a->steps++;
}

static int on_step(void *ctx, const wvbi_engine *e) {
  wvbi_assess *a = ctx;
  for (size_t s = 0; s < a->cfg.max_vehicles; s++) {
    track *t = &a->tracks[s];
    if (!t->active) continue;
    const wvbi_engine_vehicle *v = wvbi_engine_vehicle_at(e, (long)s);
    const wvbi_vehicle_model *m = v->model;
    int lee[WVBI_VEHICLE_MAX_CONTACTS];
    for (size_t c = 0; c < m->n_contacts; c++) lee[c] = m->contact[c].leeward;
    if (m->n_contacts >= 2) {
      double eo, es;
      const int side_off = wvbi_assess_accident(v->Fz, v->Fy, lee, m->n_contacts, a->cfg.friction, &eo, &es);
      if (side_off) t->r.side_off = 1;
      if (eo > t->r.eta_overturning) t->r.eta_overturning = eo;
      if (es > t->r.eta_sideslip) t->r.eta_sideslip = es;
      const double g = fmax(eo, es);
      if (g > t->r.eta_accident) {
        t->r.eta_accident = g;
        t->r.t_peak = wvbi_engine_time(e);
        t->r.x_peak = v->x;
      }
    }
    if (v->lost_contact) t->r.lost_contact = 1;
    if (v->lifted) t->r.t_wheel_off += wvbi_engine_dt(e);
    records *rc = &t->rec;
    if (rc->n == rc->cap && grow(rc)) return 1;
    rc->acc[0][rc->n] = (float)v->a_centroid[0];
    rc->acc[1][rc->n] = (float)v->a_centroid[1];
    rc->acc[2][rc->n] = (float)v->a_driver[0];
    rc->acc[3][rc->n] = (float)v->a_driver[1];
    rc->n++;
  }
  wvbi_assess_deck_record(a, wvbi_engine_bridge_qdd(e));
  return a->defer ? pass_on(a) : 0;
}

/* The workspace of records of n steps: made on its length's first use. */
static wvbi_assess_rms *rms_for(workspace *ws, size_t n, double dt) {
  const size_t nc = sizeof ws->rms / sizeof ws->rms[0];
  size_t i = 0;
  while (i < nc && ws->rms[i] && !(wvbi_assess_rms_length(ws->rms[i]) == n && wvbi_assess_rms_dt(ws->rms[i]) == dt))
    i++;
  if (i == nc || !ws->rms[i]) { /* not there: the least recently used goes */
    if (i == nc) wvbi_assess_rms_free(ws->rms[--i]);
    ws->rms[i] = NULL;
    if (wvbi_assess_rms_create(n, dt, &ws->rms[i], NULL)) return NULL;
  }
  wvbi_assess_rms *w = ws->rms[i];
  memmove(ws->rms + 1, ws->rms, i * sizeof ws->rms[0]);
  ws->rms[0] = w;
  return w;
}

/* Eq. 17-18 at the centroid and at the driver's seat, into r's comfort
 * ratios: the SRSS of the lateral (Wd) and vertical (Wk) weighted
 * accelerations over a_adm. The two lateral records share one transform, the
 * two vertical ones another (records of like size: the rounding of a + i b
 * goes with the larger). Returns -1 when out of memory. */
static int comfort_ratios(const wvbi_assess *a, workspace *ws, const records *rec, wvbi_vehicle_result *r) {
  const size_t n = rec->n;
  r->eta_comfort_centroid = r->eta_comfort_driver = 0.0;
  if (n < 16) return 0;
  if (2 * n > ws->buf_cap) {
    double *p = realloc(ws->buf, 2 * n * sizeof *p);
    if (!p) return -1;
    ws->buf = p;
    ws->buf_cap = 2 * n;
  }
  wvbi_assess_rms *w = rms_for(ws, n, a->cfg.dt);
  if (!w) return -1;
  double *buf = ws->buf, aw[2][2]; /* [lateral, vertical][centroid, driver] */
  for (int d = 0; d < 2; d++) {
    for (size_t i = 0; i < n; i++) {
      buf[i] = rec->acc[d][i];
      buf[n + i] = rec->acc[2 + d][i];
    }
    const char kind = d ? 'k' : 'd';
    wvbi_assess_rms_apply_pair(w, buf, kind, buf + n, kind, aw[d]);
  }
  r->eta_comfort_centroid = sqrt(aw[0][0] * aw[0][0] + aw[1][0] * aw[1][0]) / a->cfg.a_adm;
  r->eta_comfort_driver = sqrt(aw[0][1] * aw[0][1] + aw[1][1] * aw[1][1]) / a->cfg.a_adm;
  return 0;
}

/* The trip's result complete but its comfort ratios. */
static void trip_close(const wvbi_engine *e, wvbi_vehicle_result *r, int removed) {
  r->t_exit = wvbi_engine_time(e);
  r->removed = removed;
  if (r->eta_accident < 0) r->eta_overturning = r->eta_sideslip = r->eta_accident = 0.0;
}

/* The assessed trip to on_vehicle (rc: its comfort's status). */
static int deliver(wvbi_assess *a, const wvbi_vehicle_result *r, int rc) {
  if (rc) return 1; /* out of memory: stop the run */
  return a->cfg.on_vehicle ? a->cfg.on_vehicle(a->cfg.ctx, r) : 0;
}

/* The deferred trips whose comfort is done, passed on from the oldest until
 * one is still under way; their records are kept for the next vehicles.
 * Returns 1 when a trip failed or on_vehicle stopped. */
static int pass_on(wvbi_assess *a) {
  while (!a->failed && a->first && atomic_load_explicit(&a->first->done, memory_order_acquire)) {
    trip *j = a->first;
    if (!(a->first = j->next)) a->last = NULL;
    a->failed = deliver(a, &j->r, j->rc);
    if (a->n_spare < a->spare_cap)
      a->spare[a->n_spare++] = j->rec;
    else
      records_free(&j->rec);
    free(j);
  }
  return a->failed;
}

static void trip_comfort(wvbi_assess *a, trip *j) {
  int k = 0;
#ifdef _OPENMP
  k = omp_get_thread_num() % N_WORKSPACES;
#endif
  j->rc = comfort_ratios(a, &a->ws[k], &j->rec, &j->r);
  atomic_store_explicit(&j->done, 1, memory_order_release);
}

/* Deferred: the trip and its records go to a task (the slot's next vehicle
 * gets other records), and its result is passed on once it and every trip
 * before it are done. */
static int defer_exit(wvbi_assess *a, track *t) {
  trip *j = calloc(1, sizeof *j);
  if (!j) return 1;
  j->r = t->r;
  j->rec = t->rec;
  memset(&t->rec, 0, sizeof t->rec);
  if (a->last)
    a->last->next = j;
  else
    a->first = j;
  a->last = j;
#ifdef _OPENMP
#pragma omp task firstprivate(j, a)
#endif
  trip_comfort(a, j);
  return pass_on(a);
}

static int on_exit(void *ctx, const wvbi_engine *e, long slot, int removed) {
  wvbi_assess *a = ctx;
  track *t = &a->tracks[slot];
  if (!t->active) return 0;
  t->active = 0;
  trip_close(e, &t->r, removed);
  if (a->defer) return defer_exit(a, t);
  const int rc = comfort_ratios(a, &a->ws[0], &t->rec, &t->r);
  return deliver(a, &t->r, rc);
}

int wvbi_assess_defer(wvbi_assess *a) {
#ifdef _OPENMP
  if (!a->spare) {
    a->spare_cap = a->cfg.max_vehicles;
    a->spare = calloc(a->spare_cap, sizeof *a->spare);
    if (!a->spare) return WVBI_ENOMEM;
  }
  a->defer = 1;
#else
  (void)a; /* without OpenMP the trips are assessed at their exits */
#endif
  return WVBI_OK;
}

int wvbi_assess_flush(wvbi_assess *a) {
  if (!a->defer) return 0;
#ifdef _OPENMP
#pragma omp taskwait
#endif
  const int rc = pass_on(a); /* every trip is done now */
  a->defer = 0;
  return rc;
}

wvbi_traffic_observer wvbi_assess_observer(wvbi_assess *a) {
  wvbi_traffic_observer o = {a, on_enter, on_step, on_exit};
  return o;
}

/* Admissible base acceleration at a band centre: the table's value at the
 * nearest centre (log scale), constant beyond its ends. */
static void curve_at(const wvbi_ped_curves *c, double f, double *vert, double *lat) {
  size_t best = 0;
  for (size_t i = 1; i < c->n; i++)
    if (fabs(log(c->fc[i] / f)) < fabs(log(c->fc[best] / f))) best = i;
  *vert = c->vertical[best];
  *lat = c->lateral[best];
}

/* The band's quadratic forms at every node i (Eq. 15): q[i] = p S p^T,
 * q[nn + i] = h S h^T, q[2 nn + i] = a S a^T, q[3 nn + i] = h S a^T, with p, h,
 * a the rows i, nn + i, 2 nn + i of the shapes V (nv = 3 nn rows, nm columns)
 * and S = c Xb^T Xb the band cross-spectrum of the modal accelerations (Xb:
 * the w = 2 x bins re and im parts of each mode's band, a column per mode,
 * leading dimension ldX). Two exact evaluations: directly, Y = V Xb^T
 * (nv x w) and the sums over its rows, nv nm w products; or through S
 * (nm^2 w / 2) and T = V L, L the lower triangle of S with its diagonal
 * halved (nv nm^2 / 2), as v S v^T = 2 t_v.v and v S u^T = t_v.u + t_u.v.
 * The first is faster while w < nm (measured with 263 nodes and 20 to 120
 * modes, and with 21 nodes and 59 modes). */
static void band_forms(size_t nn, size_t nm, const double *V, const double *Xb, size_t ldX, size_t w, double c,
                       double *S, double *T, double *q) {
  const size_t nv = 3 * nn;
  memset(q, 0, 4 * nn * sizeof *q);
  if (w < nm) { /* Y in T (nv x nm) */
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasTrans, (int)nv, (int)w, (int)nm, 1.0, V, (int)nv, Xb, (int)ldX, 0.0,
                T, (int)nv);
    for (size_t j = 0; j < w; j++) {
      const double *y = T + j * nv;
      for (size_t r = 0; r < nv; r++) q[r] += y[r] * y[r];
      for (size_t i = 0; i < nn; i++) q[nv + i] += y[nn + i] * y[2 * nn + i];
    }
    for (size_t r = 0; r < 4 * nn; r++) q[r] *= c;
    return;
  }
  cblas_dsyrk(CblasColMajor, CblasLower, CblasTrans, (int)nm, (int)w, c, Xb, (int)ldX, 0.0, S, (int)nm);
  for (size_t k = 0; k < nm; k++) S[k + k * nm] *= 0.5;
  memcpy(T, V, nv * nm * sizeof *T);
  cblas_dtrmm(CblasColMajor, CblasRight, CblasLower, CblasNoTrans, CblasNonUnit, (int)nv, (int)nm, 1.0, S, (int)nm, T,
              (int)nv);
  for (size_t j = 0; j < nm; j++) {
    const double *v = V + j * nv, *t = T + j * nv;
    for (size_t r = 0; r < nv; r++) q[r] += v[r] * t[r];
    for (size_t i = 0; i < nn; i++) q[nv + i] += v[nn + i] * t[2 * nn + i] + v[2 * nn + i] * t[nn + i];
  }
  for (size_t r = 0; r < nv; r++) q[r] *= 2.0;
}

int wvbi_assess_deck(wvbi_assess *a, double *out, wvbi_error *err) {
  const wvbi_modes *m = a->cfg.modes;
  const size_t nm = m->n_modes, nn = m->n_nodes, N = a->steps, nl = a->cfg.n_lines;
  memset(out, 0, nl * nn * 4 * sizeof *out);
  if (N < 16) return WVBI_OK;
  const size_t nh = N / 2 + 1, nv = 3 * nn;    /* rows: p, h, alpha at each node */
  double *X = malloc(nm * 2 * nh * sizeof *X); /* the modes' spectra, re and im pairs */
  double *S = malloc(nm * nm * sizeof *S), *V = malloc(nv * nm * sizeof *V), *T = malloc(nv * nm * sizeof *T);
  double *q = malloc(4 * nn * sizeof *q);
  int rc = WVBI_OK;
  if (!X || !S || !V || !T || !q) {
    rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    goto done;
  }
  if ((rc = wvbi_core_dft_r2c(N, nm, a->qdd, a->cfg.max_steps, X, 2 * nh, err))) goto done;
  /* The shape families, V[r + j nv]: the vertical shape of line l is h + e_l alpha,
   * so its mean square is hSh + 2 e_l hSa + e_l^2 aSa (Eq. 15) and the lines
   * need no rows of their own. */
  for (size_t j = 0; j < nm; j++)
    for (size_t i = 0; i < nn; i++)
      for (size_t k = 0; k < 3; k++) V[k * nn + i + j * nv] = m->phi[(j * nn + i) * 3 + k];
  const double df = 1.0 / ((double)N * a->cfg.dt), fnyq = 0.5 / a->cfg.dt;
  for (int band = -10; band <= 19; band++) { /* one-third octaves 0.1 .. 80 Hz */
    const double fc = wvbi_assess_band_centre(band), lo = fc * pow(2.0, -1.0 / 6.0), hi = fc * pow(2.0, 1.0 / 6.0);
    if (lo >= fnyq) break;
    size_t f0 = (size_t)ceil(lo / df), f1 = f0;
    if (f0 == 0) f0 = f1 = 1;
    while (f1 < nh && (double)f1 * df < hi) f1++;
    if (f1 <= f0) continue;
    /* S_jk = sum_f 2 Re(X_jf conj X_kf) / N^2 over the band's bins: the re and
     * im parts of the bins of mode j are the 2 (f1 - f0) contiguous doubles of
     * row j (leading dimension 2 nh) */
    band_forms(nn, nm, V, X + 2 * f0, 2 * nh, 2 * (f1 - f0), 2.0 / ((double)N * (double)N), S, T, q);
    double bv, bl;
    curve_at(a->cfg.curves, fc, &bv, &bl);
    for (size_t l = 0; l < nl; l++) {
      const double e = a->cfg.line_e[l];
      for (size_t i = 0; i < nn; i++) {
        const double ml = sqrt(fmax(q[i], 0.0));
        const double mv = sqrt(fmax(q[nn + i] + 2.0 * e * q[3 * nn + i] + e * e * q[2 * nn + i], 0.0));
        double *o = out + (l * nn + i) * 4;
        const double r[4] = {ml / (a->cfg.factor[1] * bl), mv / (a->cfg.factor[1] * bv), ml / (a->cfg.factor[0] * bl),
                             mv / (a->cfg.factor[0] * bv)};
        for (int k = 0; k < 4; k++) o[k] = fmax(o[k], r[k]);
      }
    }
  }
done:
  free(X);
  free(S);
  free(V);
  free(T);
  free(q);
  return rc;
}
