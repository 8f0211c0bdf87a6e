/* SUMO traffic (live through the libsumo/libtraci shim, or replayed from a
 * recorded file) over the bridge network of sumo-net/. Both read SUMO's
 * vehicles at every SUMO step (snapshots) and interpolate positions and speeds
 * linearly between two snapshots for the dynamics' finer time step, so a
 * replay gives the same bytes as the live run it recorded. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "traffic/sumo_shim.h"
#include "wvbi/output.h"
#include "wvbi/rng.h"
#include "wvbi/traffic.h"

static const char *edges[6] = {"west_f", "deck_f", "east_f", "east_b", "deck_b", "west_b"};

int wvbi_traffic_sumo_position(const wvbi_scenario *s, const char *edge, double pos, double *x, int *dir) {
  const double P = s->deck.platform_upstream, L = s->deck.length, Q = s->deck.platform_downstream;
  const double x0[6] = {-P, 0.0, L, L + Q, L, 0.0};
  for (int k = 0; k < 6; k++)
    if (strcmp(edge, edges[k]) == 0) {
      *dir = k < 3 ? 1 : -1;
      *x = x0[k] + *dir * pos;
      return 0;
    }
  return -1;
}

typedef struct snap_vehicle {
  wvbi_sumo_state st;
  int edge;
  long id;
  int prev;  /* index in the previous snapshot, -1 when new */
} snap_vehicle;

typedef struct snapshot {
  double t;
  size_t n, cap;
  snap_vehicle *v;
} snapshot;

typedef struct known {
  char name[64];
  long id;
  const char *model; /* the scenario's (vehicles[i].model) */
  char vclass[16];
  double first, last;
  int removed, done, turned_away;
} known;

typedef struct sumo_src {
  const wvbi_scenario *s;
  const wvbi_sumo_api *api;  /* NULL when replaying */
  int started;
  wvbi_csv_writer *rec;      /* recording (wvbi_traffic_record) */
  /* replay */
  snapshot *all;
  size_t n_all, next;
  snapshot prev, cur;
  double t_end;
  size_t max_veh;
  known *ids;
  size_t n_ids, cap_ids;
  int closing;               /* the policy turns classes away */
  wvbi_sumo_state *buf;
  double sumo_seconds;       /* time spent in SUMO */
  double deck_sum;           /* vehicles on the deck, summed over snapshots */
  size_t deck_max, n_snaps;
} sumo_src;


static int snap_push(snapshot *s, const snap_vehicle *v) {
  if (s->n == s->cap) {
    size_t cap = s->cap ? 2 * s->cap : 64;
    snap_vehicle *nv = realloc(s->v, cap * sizeof *nv);
    if (!nv) return -1;
    s->v = nv;
    s->cap = cap;
  }
  s->v[s->n++] = *v;
  return 0;
}

static known *lookup(sumo_src *c, const char *name, int create) {
  for (size_t i = 0; i < c->n_ids; i++)
    if (strcmp(c->ids[i].name, name) == 0) return &c->ids[i];
  if (!create) return NULL;
  if (c->n_ids == c->cap_ids) {
    size_t cap = c->cap_ids ? 2 * c->cap_ids : 256;
    known *n = realloc(c->ids, cap * sizeof *n);
    if (!n) return NULL;
    c->ids = n;
    c->cap_ids = cap;
  }
  known *k = &c->ids[c->n_ids];
  memset(k, 0, sizeof *k);
  snprintf(k->name, sizeof k->name, "%s", name);
  k->id = (long)++c->n_ids;
  k->first = -1;
  return k;
}

/* The scenario's vehicles map: by type id first, then by vClass. */
static int map_model(const wvbi_scenario *s, const wvbi_sumo_state *st, known *k, wvbi_error *err) {
  for (int pass = 0; pass < 2; pass++)
    for (size_t i = 0; i < s->n_vehicle_map; i++)
      if (strcmp(s->vehicle_map[i].match, pass == 0 ? st->type : st->vclass) == 0) {
        k->model = s->vehicle_map[i].model;
        snprintf(k->vclass, sizeof k->vclass, "%.15s", st->vclass);
        return 0;
      }
  return wvbi_error_set(err, WVBI_EINPUT,
                        "%s: vehicles: SUMO vehicle type '%s' (vClass %s) is not mapped to a vehicle model: add "
                        "'- {match: %s, model: ...}'",
                        s->path, st->type, st->vclass, st->type);
}

static int is_closed(const sumo_src *c, const char *vclass) {
  for (size_t i = 0; i < c->s->traffic.policy.n_closed; i++)
    if (strcmp(c->s->traffic.policy.closed[i], vclass) == 0) return 1;
  return 0;
}

/* One SUMO step of a recording: a row per vehicle, or a row with id "-" when
 * the road is empty (docs/formats.md, "Recorded traffic"). */
static void record_snapshot(wvbi_csv_writer *w, const snapshot *s) {
  if (s->n == 0) {
    wvbi_output_csv_field_double(w, s->t);
    wvbi_output_csv_field_str(w, "-");
    for (int k = 0; k < 8; k++) wvbi_output_csv_field_str(w, "");
    wvbi_output_csv_end_row(w);
  }
  for (size_t i = 0; i < s->n; i++) {
    const wvbi_sumo_state *st = &s->v[i].st;
    wvbi_output_csv_field_double(w, s->t);
    wvbi_output_csv_field_str(w, st->id);
    wvbi_output_csv_field_str(w, st->type);
    wvbi_output_csv_field_str(w, st->vclass);
    wvbi_output_csv_field_str(w, edges[s->v[i].edge]);
    wvbi_output_csv_field_long(w, st->lane);
    const double x[4] = {st->pos, st->speed, st->lat, st->length};
    for (int k = 0; k < 4; k++) wvbi_output_csv_field_double(w, x[k]);
    wvbi_output_csv_end_row(w);
  }
}

static const char *const record_cols[10] = {"t_s", "id", "type", "vclass", "edge", "lane", "pos_m", "speed_ms", "lat_m", "length_m"};

/* Reads SUMO's vehicles on the six edges into snapshot `out` (live). */
static int live_snapshot(sumo_src *c, snapshot *out, wvbi_error *err) {
  char msg[512] = "";
  out->n = 0;
  /* After a step to time t SUMO reports the positions of time t - dt (it
   * moves vehicles, then inserts new ones, then advances the clock). */
  out->t = c->api->time() - c->api->delta();
  for (int k = 0; k < 6; k++) {
    int n = c->api->edge_vehicles(edges[k], c->buf, (int)c->max_veh, msg, sizeof msg);
    if (n < 0) return wvbi_error_set(err, WVBI_EINPUT, "%s", msg);
    for (int i = 0; i < n; i++) {
      /* Operator policy: classes closed to the deck are turned away on the approach platform. */
      if (c->closing && (k == 0 || k == 3) && is_closed(c, c->buf[i].vclass)) {
        known *kn = lookup(c, c->buf[i].id, 1);
        if (kn && !kn->turned_away) {
          kn->turned_away = 1;
          c->api->remove(c->buf[i].id, msg, sizeof msg);
        }
        continue;
      }
      snap_vehicle v = {c->buf[i], k, 0, -1};
      if (snap_push(out, &v)) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    }
  }
  if (c->rec) record_snapshot(c->rec, out);
  return WVBI_OK;
}

/* Identity, model and bookkeeping of the vehicles of a new snapshot. */
static int index_snapshot(sumo_src *c, snapshot *cur, const snapshot *prev, wvbi_error *err) {
  for (size_t i = 0; i < cur->n; i++) {
    snap_vehicle *v = &cur->v[i];
    known *k = lookup(c, v->st.id, 1);
    if (!k) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    if (!k->model) {
      int rc = map_model(c->s, &v->st, k, err);
      if (rc) return rc;
    }
    if (k->first < 0) k->first = cur->t;
    k->last = cur->t;
    v->id = k->id;
    v->prev = -1;
    for (size_t j = 0; j < prev->n; j++)
      if (prev->v[j].id == v->id) { v->prev = (int)j; break; }
  }
  /* Vehicles that disappeared: finished at the end of the road, or removed. */
  for (size_t j = 0; j < prev->n; j++) {
    int found = 0;
    for (size_t i = 0; i < cur->n && !found; i++) found = cur->v[i].id == prev->v[j].id;
    if (found) continue;
    known *k = lookup(c, prev->v[j].st.id, 0);
    if (!k) continue;
    double x = 0.0;
    int dir = 1;
    wvbi_traffic_sumo_position(c->s, edges[prev->v[j].edge], prev->v[j].st.pos, &x, &dir);
    const double end = dir > 0 ? c->s->deck.length + c->s->deck.platform_downstream : -c->s->deck.platform_upstream;
    const double left = fabs(end - x);
    k->done = 1;
    /* within the distance of one SUMO step at its speed (plus 1 m) of the end: finished */
    k->removed = left > prev->v[j].st.speed * (cur->t - prev->t) + 1.0 + 2.0;
  }
  return WVBI_OK;
}

static int advance(sumo_src *c, wvbi_error *err) {
  snapshot tmp = c->prev;
  c->prev = c->cur;
  c->cur = tmp;
  c->cur.n = 0;
  if (c->api) {
    char msg[512] = "";
    const double t0 = wvbi_core_now();
    if (c->api->step_to(0.0, msg, sizeof msg)) return wvbi_error_set(err, WVBI_EINPUT, "SUMO: %s", msg);
    int rc = live_snapshot(c, &c->cur, err);
    c->sumo_seconds += wvbi_core_now() - t0;
    if (rc) return rc;
  } else {
    if (c->next >= c->n_all) {
      c->cur.t = c->prev.t + 1e9; /* no more traffic */
      return WVBI_OK;
    }
    const snapshot *s = &c->all[c->next++];
    c->cur.t = s->t;
    for (size_t i = 0; i < s->n; i++)
      if (snap_push(&c->cur, &s->v[i])) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  }
  size_t on_deck = 0;
  for (size_t i = 0; i < c->cur.n; i++) on_deck += c->cur.v[i].edge == 1 || c->cur.v[i].edge == 4;
  c->deck_sum += (double)on_deck;
  c->n_snaps++;
  if (on_deck > c->deck_max) c->deck_max = on_deck;
  return index_snapshot(c, &c->cur, &c->prev, err);
}

static long sumo_at(void *state, double t, wvbi_traffic_vehicle *out, size_t cap, wvbi_error *err) {
  sumo_src *c = state;
  while (t > c->cur.t + 1e-9) {
    int rc = advance(c, err);
    if (rc) return rc;
  }
  const double span = c->cur.t - c->prev.t;
  const double f = span > 0 ? (t - c->prev.t) / span : 1.0;
  size_t k = 0;
  for (size_t i = 0; i < c->cur.n; i++) {
    const snap_vehicle *b = &c->cur.v[i];
    const snap_vehicle *a = b->prev >= 0 ? &c->prev.v[b->prev] : NULL;
    if (!a && t < c->cur.t - 1e-9) continue; /* appears at the snapshot's time */
    if (k == cap) return wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.max_vehicles: more than %zu vehicles on the road", c->s->path, cap);
    const known *kn = &c->ids[b->id - 1];
    double xb = 0.0, xa;
    int dir = 1;
    wvbi_traffic_sumo_position(c->s, edges[b->edge], b->st.pos, &xb, &dir);
    xb -= dir * 0.5 * b->st.length; /* centroid: half the length behind the front bumper */
    xa = xb;
    double va = b->st.speed;
    const snap_vehicle *lane_src = b;
    if (a) {
      int da = dir;
      wvbi_traffic_sumo_position(c->s, edges[a->edge], a->st.pos, &xa, &da);
      xa -= da * 0.5 * a->st.length;
      va = a->st.speed;
      if (t < c->cur.t - 1e-9) lane_src = a; /* lane changes take effect at the snapshot */
    }
    wvbi_traffic_vehicle *v = &out[k++];
    memset(v, 0, sizeof *v);
    v->id = b->id;
    snprintf(v->name, sizeof v->name, "%s", kn->name);
    v->model = kn->model;
    snprintf(v->vclass, sizeof v->vclass, "%s", kn->vclass);
    v->direction = dir;
    v->lane = lane_src->st.lane;
    const size_t lanes = c->s->deck.lanes_per_direction;
    const size_t li = (size_t)(lane_src->st.lane < 0 ? 0 : lane_src->st.lane) < lanes ? (size_t)lane_src->st.lane : lanes - 1;
    /* the lane centre: the road lines are those of the lanes (a sublane offset is not used) */
    v->e = c->s->deck.lanes[(dir > 0 ? 0 : lanes) + li].e;
    v->x = xa + f * (xb - xa);
    v->speed = va + f * (b->st.speed - va);
  }
  return (long)k;
}

static double sumo_end(const void *state) { return ((const sumo_src *)state)->t_end; }
static size_t sumo_max(const void *state) { return ((const sumo_src *)state)->max_veh; }

static int sumo_removed(void *state, long id) {
  sumo_src *c = state;
  return (id >= 1 && (size_t)id <= c->n_ids) ? c->ids[id - 1].removed : 0;
}

static void sumo_report(void *state, char *buf, size_t n) {
  sumo_src *c = state;
  size_t served = 0, removed = 0, turned = 0;
  double tt = 0;
  for (size_t i = 0; i < c->n_ids; i++) {
    const known *k = &c->ids[i];
    if (k->turned_away) turned++;
    else if (k->done && !k->removed) { served++; tt += k->last - k->first; }
    else if (k->removed) removed++;
  }
  snprintf(buf, n,
           "vehicles served %zu, mean travel time over the road %.1f s, removed by SUMO %zu, turned away by the policy %zu; "
           "on the deck %.1f on average, %zu at most; %.1f s in SUMO",
           served, served ? tt / (double)served : 0.0, removed, turned, c->n_snaps ? c->deck_sum / (double)c->n_snaps : 0.0,
           c->deck_max, c->sumo_seconds);
}

static void sumo_free(void *state) {
  sumo_src *c = state;
  if (!c) return;
  if (c->api && c->started) c->api->close();
  if (c->rec) wvbi_output_csv_abort(c->rec); /* a recording not finished leaves no file */
  for (size_t i = 0; i < c->n_all; i++) free(c->all[i].v);
  free(c->all);
  free(c->prev.v);
  free(c->cur.v);
  free(c->ids);
  free(c->buf);
  free(c);
}

static const wvbi_traffic_ops sumo_ops = {"sumo", sumo_at, sumo_end, sumo_max, sumo_removed, sumo_report, sumo_free};

static sumo_src *src_new(const wvbi_scenario *s) {
  sumo_src *c = calloc(1, sizeof *c);
  if (!c) return NULL;
  c->s = s;
  c->max_veh = s->traffic.max_vehicles;
  c->t_end = s->analysis.duration > 0 ? s->analysis.duration : s->wind.duration;
  c->buf = malloc(c->max_veh * sizeof *c->buf);
  if (!c->buf) { free(c); return NULL; }
  return c;
}

/* A live source; with rec, every SUMO step is also recorded there. */
static int sumo_create(const wvbi_scenario *s, double U, wvbi_csv_writer *rec, wvbi_traffic_source *out, wvbi_error *err) {
  out->ops = NULL;
  out->state = NULL;
  if (!s->traffic.sumocfg) return wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.sumocfg is required", s->path);
#ifndef WVBI_SUMO
  (void)U;
  (void)rec;
  return wvbi_error_set(err, WVBI_EINPUT,
                        "%s: traffic.kind: sumo: this wvbi was built without SUMO (WVBI_SUMO=OFF); record the traffic with "
                        "`wvbi traffic record` on a build with SUMO and use traffic.kind: replay",
                        s->path);
#else
  sumo_src *c = src_new(s);
  if (!c) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  c->api = s->traffic.sumo_port > 0 ? &wvbi_traffic_shim_libtraci : &wvbi_traffic_shim_libsumo;
  char seed[32];
  snprintf(seed, sizeof seed, "%llu", (unsigned long long)(s->analysis.seed % 2147483647ull));
  const char *argv[] = {"sumo", "-c", s->traffic.sumocfg, "--seed", seed, "--no-step-log", "true", "--no-warnings", "true",
                        "--duration-log.disable", "true"};
  char msg[1024] = "";
  if (c->api->start(argv, (int)(sizeof argv / sizeof argv[0]), s->traffic.sumo_port, msg, sizeof msg)) {
    sumo_free(c);
    return wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.sumocfg: SUMO could not start %s: %s", s->path, s->traffic.sumocfg, msg);
  }
  c->started = 1;
  int rc = WVBI_OK;
  if (s->traffic.policy.active && U >= s->traffic.policy.wind_threshold) {
    if (s->traffic.policy.speed_limit_kmh > 0)
      for (int k = 1; k < 6; k += 3)
        if (c->api->set_edge_speed(edges[k], s->traffic.policy.speed_limit_kmh / 3.6, msg, sizeof msg)) {
          rc = wvbi_error_set(err, WVBI_EINPUT, "SUMO: %s", msg);
          break;
        }
    c->closing = s->traffic.policy.n_closed > 0;
  }
  if (!rc && rec) {
    c->rec = rec;
    for (int k = 0; k < 10; k++) wvbi_output_csv_field_str(rec, record_cols[k]);
    wvbi_output_csv_end_row(rec);
  }
  if (!rc) rc = live_snapshot(c, &c->cur, err);
  if (!rc) rc = index_snapshot(c, &c->cur, &c->prev, err);
  if (rc) {
    sumo_free(c);
    return rc;
  }
  c->prev.t = c->cur.t;
  out->ops = &sumo_ops;
  out->state = c;
  return WVBI_OK;
#endif
}

int wvbi_traffic_sumo_create(const wvbi_scenario *s, double U, wvbi_traffic_source *out, wvbi_error *err) {
  return sumo_create(s, U, NULL, out, err);
}

int wvbi_traffic_record(const wvbi_scenario *s, double U, const char *csv, char *report, size_t n, wvbi_error *err) {
  wvbi_csv_writer *w = calloc(1, sizeof *w);
  if (!w) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  int rc = wvbi_output_csv_open(w, csv, err);
  if (rc) {
    free(w);
    return rc;
  }
  wvbi_traffic_source src;
  if ((rc = sumo_create(s, U, w, &src, err))) {
    wvbi_output_csv_abort(w);
    free(w);
    return rc;
  }
  sumo_src *c = src.state;
  wvbi_traffic_vehicle *buf = malloc(c->max_veh * sizeof *buf);
  if (!buf) rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  /* step through the whole run at the dynamics' time step, as an analysis does */
  for (double t = 0; !rc && t <= c->t_end + 1e-9; t += s->analysis.dt) {
    long k = sumo_at(c, t, buf, c->max_veh, err);
    if (k < 0) rc = (int)k;
  }
  free(buf);
  if (report && n) sumo_report(c, report, n);
  c->rec = NULL;
  if (!rc) rc = wvbi_output_csv_close(w, err);
  else wvbi_output_csv_abort(w);
  free(w);
  wvbi_traffic_source_free(&src);
  return rc;
}

int wvbi_traffic_replay_create(const wvbi_scenario *s, const char *csv, wvbi_traffic_source *out, wvbi_error *err) {
  out->ops = NULL;
  out->state = NULL;
  wvbi_csv_table t;
  int rc = wvbi_output_csv_read(csv, &t, err);
  if (rc) return rc;
  sumo_src *c = src_new(s);
  if (!c) { wvbi_output_csv_table_free(&t); return wvbi_error_set(err, WVBI_ENOMEM, "out of memory"); }
  long ci[10];
  for (int k = 0; k < 10; k++)
    if ((ci[k] = wvbi_output_csv_column(&t, record_cols[k])) < 0) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s:1: expected the columns of wvbi traffic record (missing %s)", csv, record_cols[k]);
      goto fail;
    }
  for (size_t r = 0; r < t.n_rows; r++) {
    double tt;
    if ((rc = wvbi_output_csv_get_double(&t, r, (size_t)ci[0], &tt, err))) goto fail;
    if (!c->n_all || c->all[c->n_all - 1].t != tt) {
      snapshot *na = realloc(c->all, (c->n_all + 1) * sizeof *na);
      if (!na) { rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory"); goto fail; }
      c->all = na;
      memset(&c->all[c->n_all], 0, sizeof *c->all);
      c->all[c->n_all++].t = tt;
    }
    const char *id = t.rows[r][ci[1]];
    if (strcmp(id, "-") == 0) continue;
    snap_vehicle v;
    memset(&v, 0, sizeof v);
    snprintf(v.st.id, sizeof v.st.id, "%s", id);
    snprintf(v.st.type, sizeof v.st.type, "%s", t.rows[r][ci[2]]);
    snprintf(v.st.vclass, sizeof v.st.vclass, "%s", t.rows[r][ci[3]]);
    v.edge = -1;
    for (int k = 0; k < 6; k++)
      if (strcmp(t.rows[r][ci[4]], edges[k]) == 0) v.edge = k;
    double lane;
    if (v.edge < 0 || (rc = wvbi_output_csv_get_double(&t, r, (size_t)ci[5], &lane, err)) ||
        (rc = wvbi_output_csv_get_double(&t, r, (size_t)ci[6], &v.st.pos, err)) ||
        (rc = wvbi_output_csv_get_double(&t, r, (size_t)ci[7], &v.st.speed, err)) ||
        (rc = wvbi_output_csv_get_double(&t, r, (size_t)ci[8], &v.st.lat, err)) ||
        (rc = wvbi_output_csv_get_double(&t, r, (size_t)ci[9], &v.st.length, err))) {
      if (!rc) rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: unknown edge '%s'", csv, t.line[r], t.rows[r][ci[4]]);
      goto fail;
    }
    /* a lane index (an int in the shim): 1e300 converted to int is undefined */
    if (!(lane == floor(lane) && fabs(lane) <= 1e6)) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: lane: expected a lane index (an integer), found '%s'",
                          csv, t.line[r], t.rows[r][ci[5]]);
      goto fail;
    }
    v.st.lane = (int)lane;
    if (snap_push(&c->all[c->n_all - 1], &v)) { rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory"); goto fail; }
  }
  wvbi_output_csv_table_free(&t);
  if (!c->n_all) { rc = wvbi_error_set(err, WVBI_EINPUT, "%s: no SUMO steps", csv); goto fail2; }
  c->cur.t = c->all[0].t;
  for (size_t i = 0; i < c->all[0].n; i++) snap_push(&c->cur, &c->all[0].v[i]);
  c->next = 1;
  if ((rc = index_snapshot(c, &c->cur, &c->prev, err))) goto fail2;
  c->prev.t = c->cur.t;
  out->ops = &sumo_ops;
  out->state = c;
  return WVBI_OK;
fail:
  wvbi_output_csv_table_free(&t);
fail2:
  sumo_free(c);
  return rc;
}
