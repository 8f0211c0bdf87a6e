/* The live SUMO source: SUMO traffic on any network through the
 * libsumo/libtraci shim, and its recording (wvbi_traffic_record); a replay
 * (replay.c) is the same source stepped through a recorded file. Live,
 * every SUMO step's vehicles are mapped onto the scenario's bridge axis
 * (map.c) into a snapshot of the network-independent state: deck x,
 * eccentricity, direction, lane, speed. Between two snapshots positions and
 * speeds are interpolated linearly for the dynamics' finer time step. A
 * recording holds the snapshots themselves, so a replay gives the same bytes
 * as the live run it recorded, whatever the network was. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "traffic/sumo_impl.h"
#include "wvbi/io.h"
#include "wvbi/traffic.h"
#include "wvbi/vehicle.h"

int wvbi_traffic_snapshot_push(snapshot *s, const snap_vehicle *v) {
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

static int name_push(sumo_src *c, size_t i, const wvbi_sumo_state *st) {
  if (i >= c->cap_names) {
    size_t cap = c->cap_names ? 2 * c->cap_names : 64;
    void *n = realloc(c->names, cap * sizeof *c->names);
    if (!n) return -1;
    c->names = n;
    c->cap_names = cap;
  }
  c->names[i].id = st->id;
  c->names[i].type = st->type;
  c->names[i].vclass = st->vclass;
  return 0;
}

/* The scenario's vehicles map: by type id first, then by vClass; a model
 * with variants gives each vehicle one, drawn from (seed, SUMO id). */
static int map_model(sumo_src *c, known *k, wvbi_error *err) {
  const wvbi_scenario *s = c->s;
  for (int pass = 0; pass < 2; pass++)
    for (size_t i = 0; i < s->n_vehicle_map; i++)
      if (strcmp(s->vehicle_map[i].match, pass == 0 ? k->type : k->vclass) == 0) {
        const char *name = s->vehicle_map[i].model;
        if (!c->reg && !(c->reg = calloc(1, sizeof *c->reg))) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
        const wvbi_vehicle_model *m = wvbi_vehicle_registry_get(c->reg, name, err);
        if (!m) return WVBI_EINPUT;
        const int v = wvbi_vehicle_variant_pick(m, wvbi_vehicle_variant_uniform(s->analysis.seed, k->name));
        const char *variant = v >= 0 ? m->variants[v].name : NULL;
        const size_t len = strlen(name) + (variant ? strlen(variant) + 1 : 0) + 1;
        if (!(k->model = malloc(len))) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
        if (variant)
          snprintf(k->model, len, "%s@%s", name, variant);
        else
          snprintf(k->model, len, "%s", name);
        return 0;
      }
  return wvbi_error_set(err, WVBI_EINPUT,
                        "%s: vehicles: SUMO vehicle type '%s' (vClass %s) is not mapped to a vehicle model: add "
                        "'- {match: %s, model: ...}'",
                        s->path, k->type, k->vclass, k->type);
}

static int is_closed(const sumo_src *c, const char *vclass) {
  for (size_t i = 0; i < c->s->traffic.policy.n_closed; i++)
    if (strcmp(c->s->traffic.policy.closed[i], vclass) == 0) return 1;
  return 0;
}

/* ---- recordings written ------------------------------------------------------ */

/* A string the file gives back as it was written: unquoted (none of ,"
 * CR LF) and without blanks at its ends (libcsv trims those of unquoted
 * fields). */
static int plain(const char *s) {
  size_t n = 0;
  for (; s[n]; n++)
    if ((unsigned char)s[n] < 0x20 || s[n] == ',' || s[n] == '"') return 0;
  return !n || (s[0] != ' ' && s[n - 1] != ' ');
}

/* A number as the file gives it back: field_double writes 17 significant
 * digits, which read back to the same double, and -0 as 0. */
static double written(double v) { return v == 0.0 ? 0.0 : v; }

/* The row just written, into the recording's build as a replay reads it:
 * the numbers written and the fields' strings ("#" stands for a number).
 * A string that might not come back the same, or a row the replay refuses,
 * gives the build up: the replay then reads the file (and reports the row). */
static void build_row(sumo_src *c, const char *const *f, const double *num) {
  replay_build *b = c->build;
  c->build_line++;
  if (!b || b->failed) return;
  if (!plain(f[1]) || !plain(f[2]) || !plain(f[3])) {
    b->failed = WVBI_EINPUT;
    return;
  }
  replay_row row = {.line = c->build_line, .num = num};
  memcpy(row.f, f, sizeof row.f);
  b->failed = wvbi_traffic_replay_row_add(b, &row, NULL);
}

/* One SUMO step of a recording: a row per vehicle, or a row with id "-" when
 * the road is empty. */
static void record_snapshot(sumo_src *c, const snapshot *s) {
  wvbi_csv_writer *w = c->rec;
  if (s->n == 0) {
    wvbi_io_csv_field_double(w, s->t);
    wvbi_io_csv_field_str(w, "-");
    for (int k = 2; k < N_COLS; k++) wvbi_io_csv_field_str(w, "");
    wvbi_io_csv_end_row(w);
    const char *f[N_COLS] = {"#", "-", "", "", "", "", "", "", "", "", ""};
    const double num[N_COLS] = {written(s->t)};
    build_row(c, f, num);
  }
  for (size_t i = 0; i < s->n; i++) {
    const snap_vehicle *v = &s->v[i];
    const known *k = &c->ids.v[v->id - 1];
    wvbi_io_csv_field_double(w, s->t);
    wvbi_io_csv_field_str(w, k->name);
    wvbi_io_csv_field_str(w, k->type);
    wvbi_io_csv_field_str(w, k->vclass);
    wvbi_io_csv_field_long(w, v->dir);
    wvbi_io_csv_field_long(w, v->lane);
    const double x[5] = {v->x, v->e, v->speed, v->length, v->lat};
    for (int q = 0; q < 5; q++) wvbi_io_csv_field_double(w, x[q]);
    wvbi_io_csv_end_row(w);
    const char *f[N_COLS] = {"#", k->name, k->type, k->vclass, "#", "#", "#", "#", "#", "#", "#"};
    const double num[N_COLS] = {
        written(s->t),  0, 0, 0, v->dir, v->lane, written(v->x), written(v->e), written(v->speed), written(v->length),
        written(v->lat)};
    build_row(c, f, num);
  }
}

/* The recording just written, into the process's cache as its replays would
 * read it, keyed by the bytes read back from the file (one read of a file in
 * the page cache: tens of ms for a peak hour, against seconds to parse it). */
static void build_offer(const wvbi_scenario *s, const char *csv, replay_build *b) {
  if (!b || b->failed) return;
  wvbi_recording *r = wvbi_traffic_replay_build_finish(b, NULL);
  wvbi_recording_key key;
  if (r && wvbi_traffic_replay_key(s, csv, NULL, 0, &key, NULL) == WVBI_OK)
    wvbi_traffic_recording_offer(&key, r);
  else
    wvbi_traffic_recording_free(r);
}

/* ---- live ------------------------------------------------------------------- */

/* Operator policy: classes closed to the deck are turned away on the approach
 * platform. 1 when st (mapped as mv, known as *kn or not yet) was, 0 when
 * not, -1 out of memory. */
static int turn_away(sumo_src *c, const wvbi_sumo_state *st, const wvbi_traffic_mapped *mv, known **kn) {
  if (!c->closing || !(mv->direction > 0 ? mv->x < 0.0 : mv->x > c->map->road.length) || !is_closed(c, st->vclass))
    return 0;
  if (!*kn && !(*kn = wvbi_traffic_ids_lookup(&c->ids, st->id, 1))) return -1;
  (*kn)->turned_away = 1;
  char msg[512] = "";
  c->api->remove(st->id, msg, sizeof msg);
  return 1;
}

/* SUMO's vehicles on edge g of the map into c->buf: their number, or
 * WVBI_EINPUT with err set (SUMO's words). */
static int edge_vehicles(sumo_src *c, size_t g, int *n, wvbi_error *err) {
  char msg[512] = "";
  const double t0 = wvbi_core_now();
  *n = c->api->edge_vehicles(c->map->edges[g].id, c->buf, (int)c->max_veh, msg, sizeof msg);
  c->sumo_seconds += wvbi_core_now() - t0;
  return *n < 0 ? wvbi_error_set(err, WVBI_EINPUT, "SUMO: %s", msg) : WVBI_OK;
}

/* Vehicle st of edge g on the road: mapped into *mv, known as *kn (NULL for
 * a new one). 1 when it is on the road, 0 when not (off it, or turned away
 * by the policy now or before), -1 out of memory. */
static int on_road(sumo_src *c, size_t g, const wvbi_sumo_state *st, wvbi_traffic_mapped *mv, known **kn) {
  if (!wvbi_traffic_map_vehicle(c->map, g, st->lane, st->xyz, st->angle, st->length, mv)) return 0;
  *kn = wvbi_traffic_ids_lookup(&c->ids, st->id, 0);
  if (*kn && (*kn)->turned_away) return 0;
  const int away = turn_away(c, st, mv, kn);
  return away < 0 ? -1 : !away;
}

#ifdef WVBI_SUMO
/* SUMO run from its begin for traffic.warmup_s, one step at a time with the
 * policy in force, before the analysis's first snapshot; c->t0, the SUMO
 * time of the analysis's 0, is then its begin + the warm-up. */
static int warm_up(sumo_src *c, wvbi_error *err) {
  const double until = c->api->time() + c->s->traffic.warmup;
  char msg[512] = "";
  while (c->api->time() < until - 1e-9) {
    const double t0 = wvbi_core_now();
    const int step = c->api->step_to(0.0, msg, sizeof msg);
    c->sumo_seconds += wvbi_core_now() - t0;
    if (step) return wvbi_error_set(err, WVBI_EINPUT, "SUMO: %s", msg);
    for (size_t g = 0; c->closing && g < c->map->n_edges; g++) {
      int n, rc = edge_vehicles(c, g, &n, err);
      for (int i = 0; !rc && i < n; i++) {
        wvbi_traffic_mapped mv;
        known *kn;
        if (on_road(c, g, &c->buf[i], &mv, &kn) < 0) rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
      }
      if (rc) return rc;
    }
  }
  c->t0 = c->api->time();
  return WVBI_OK;
}
#endif

/* SUMO's vehicles on the road into snapshot `out`. Vehicles new to the run
 * are numbered in the order of the snapshot, after those the policy turns
 * away in it. */
static int live_snapshot(sumo_src *c, snapshot *out, wvbi_error *err) {
  out->n = 0;
  /* After a step to time t SUMO reports the positions of time t - dt (it
   * moves vehicles, then inserts new ones, then advances the clock). */
  out->t = c->api->time() - c->api->delta() - c->t0; /* the analysis's clock: 0 at SUMO's begin + warm-up */
  for (size_t g = 0; g < c->map->n_edges; g++) {
    int n, rc = edge_vehicles(c, g, &n, err);
    if (rc) return rc;
    const double t1 = wvbi_core_now();
    for (int i = 0; i < n; i++) {
      const wvbi_sumo_state *st = &c->buf[i];
      wvbi_traffic_mapped mv;
      known *kn;
      const int on = on_road(c, g, st, &mv, &kn);
      if (on < 0) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
      if (!on) continue;
      snap_vehicle v = {kn ? kn->id : 0, -1,   mv.direction, mv.lane,    mv.x,
                        mv.front,        mv.e, st->speed,    st->length, st->lat};
      /* a new vehicle's names for its entry below (the others' are known) */
      if (wvbi_traffic_snapshot_push(out, &v) || (!kn && name_push(c, out->n - 1, st)))
        return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    }
    c->map_seconds += wvbi_core_now() - t1;
  }
  for (size_t i = 0; i < out->n; i++) {
    if (out->v[i].id) continue;
    known *kn = wvbi_traffic_ids_lookup(&c->ids, c->names[i].id, 1);
    if (!kn || !(kn->type = wvbi_traffic_names_add(&c->pool, c->names[i].type)) ||
        !(kn->vclass = wvbi_traffic_names_add(&c->pool, c->names[i].vclass)))
      return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    out->v[i].id = kn->id;
  }
  if (c->rec) record_snapshot(c, out);
  return WVBI_OK;
}

/* Identity, model and bookkeeping of the vehicles of a new snapshot. */
int wvbi_traffic_snapshot_index(sumo_src *c, snapshot *cur, const snapshot *prev, wvbi_error *err) {
  const long serial = ++c->serial;
  for (size_t i = 0; i < cur->n; i++) {
    snap_vehicle *v = &cur->v[i];
    known *k = &c->ids.v[v->id - 1];
    if (k->seen == serial)
      return wvbi_error_set(err, WVBI_EINPUT, "traffic: vehicle '%s' is twice on the road at t = %.17g s", k->name,
                            cur->t);
    if (!k->model) {
      int rc = map_model(c, k, err);
      if (rc) return rc;
    }
    if (k->first < 0) k->first = cur->t;
    k->last = cur->t;
    v->prev = k->seen == serial - 1 ? k->pos : -1;
    k->seen = serial;
    k->pos = (int)i;
  }
  /* Vehicles that disappeared: finished at the end of the road, or removed. */
  const double x_start = -c->s->deck.platform_upstream, x_end = c->s->deck.length + c->s->deck.platform_downstream;
  for (size_t j = 0; j < prev->n; j++) {
    known *k = &c->ids.v[prev->v[j].id - 1];
    if (k->seen == serial) continue;
    const snap_vehicle *p = &prev->v[j];
    const double left = p->dir > 0 ? x_end - p->front : p->front - x_start;
    k->done = 1;
    /* within the distance of one SUMO step at its speed (plus 3 m) of the end: finished */
    k->removed = left > p->speed * (cur->t - prev->t) + 3.0;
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
    int step = c->api->step_to(0.0, msg, sizeof msg);
    c->sumo_seconds += wvbi_core_now() - t0;
    if (step) return wvbi_error_set(err, WVBI_EINPUT, "SUMO: %s", msg);
    int rc = live_snapshot(c, &c->cur, err);
    if (rc) return rc;
  } else {
    if (c->next >= c->recording->n_all) {
      c->cur.t = c->prev.t + 1e9; /* no more traffic */
      return WVBI_OK;
    }
    const snapshot *s = &c->recording->all[c->next++];
    c->cur.t = s->t;
    for (size_t i = 0; i < s->n; i++)
      if (wvbi_traffic_snapshot_push(&c->cur, &s->v[i])) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  }
  size_t on_deck = 0;
  for (size_t i = 0; i < c->cur.n; i++) on_deck += c->cur.v[i].x >= 0.0 && c->cur.v[i].x <= c->s->deck.length;
  c->deck_sum += (double)on_deck;
  c->n_snaps++;
  if (on_deck > c->deck_max) c->deck_max = on_deck;
  return wvbi_traffic_snapshot_index(c, &c->cur, &c->prev, err);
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
    if (k == cap)
      return wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.max_vehicles: more than %zu vehicles on the road",
                            c->s->path, cap);
    const known *kn = &c->ids.v[b->id - 1];
    const double xa = a ? a->x : b->x, va = a ? a->speed : b->speed;
    /* lane changes take effect at the snapshot */
    const snap_vehicle *lane_src = a && t < c->cur.t - 1e-9 ? a : b;
    wvbi_traffic_vehicle *v = &out[k++];
    memset(v, 0, sizeof *v);
    v->id = b->id;
    v->name = kn->name; /* the source's, for its whole run */
    v->model = kn->model;
    v->vclass = kn->vclass;
    v->direction = b->dir;
    v->lane = lane_src->lane;
    v->e = lane_src->e;
    v->x = xa + f * (b->x - xa);
    v->speed = va + f * (b->speed - va);
  }
  return (long)k;
}

static double sumo_end(const void *state) { return ((const sumo_src *)state)->t_end; }
static size_t sumo_max(const void *state) { return ((const sumo_src *)state)->max_veh; }

static int sumo_removed(void *state, long id) {
  sumo_src *c = state;
  return (id >= 1 && (size_t)id <= c->ids.n) ? c->ids.v[id - 1].removed : 0;
}

static void sumo_report(void *state, char *buf, size_t n) {
  sumo_src *c = state;
  size_t served = 0, removed = 0, turned = 0;
  double tt = 0;
  for (size_t i = 0; i < c->ids.n; i++) {
    const known *k = &c->ids.v[i];
    if (k->turned_away)
      turned++;
    else if (k->done && !k->removed) {
      served++;
      tt += k->last - k->first;
    } else if (k->removed)
      removed++;
  }
  int w = wvbi_core_snprintf(
      buf, n, /* the C locale: the manifest's bytes in any host */
      "vehicles served %zu, mean travel time over the road %.1f s, removed by SUMO %zu, turned away by the "
      "policy %zu; on the deck %.1f on average, %zu at most",
      served, served ? tt / (double)served : 0.0, removed, turned, c->n_snaps ? c->deck_sum / (double)c->n_snaps : 0.0,
      c->deck_max);
  if (c->api && w >= 0 && (size_t)w < n)
    w +=
        wvbi_core_snprintf(buf + w, n - (size_t)w, "; %.1f s in SUMO, %.2f s mapping", c->sumo_seconds, c->map_seconds);
  if (c->demand_report[0] && w >= 0 && (size_t)w < n) snprintf(buf + w, n - (size_t)w, "; %s", c->demand_report);
}

void wvbi_traffic_sumo_src_free(void *state) {
  sumo_src *c = state;
  if (!c) return;
  if (c->api && c->started) wvbi_traffic_session_close(c->api);
  if (c->rec) wvbi_io_csv_abort(c->rec); /* a recording not finished leaves no file */
  wvbi_traffic_replay_build_free(c->build);
  wvbi_traffic_recording_release(c->recording);
  free(c->prev.v);
  free(c->cur.v);
  for (size_t i = 0; i < c->ids.n; i++) free(c->ids.v[i].model);
  free(c->ids.v);
  free(c->ids.hash);
  free(c->buf);
  free(c->names);
  wvbi_traffic_names_free(&c->pool);
  free(c->reg);
  if (c->demand_dir[0]) wvbi_traffic_demand_remove(c->demand_dir);
  wvbi_traffic_map_free(c->map);
  free(c);
}

const wvbi_traffic_ops wvbi_traffic_sumo_src_ops = {
    "sumo", sumo_at, sumo_end, sumo_max, sumo_removed, sumo_report, wvbi_traffic_sumo_src_free};

sumo_src *wvbi_traffic_sumo_src_new(const wvbi_scenario *s) {
  sumo_src *c = calloc(1, sizeof *c);
  if (!c) return NULL;
  c->s = s;
  c->ids.names = &c->pool;
  c->max_veh = s->traffic.max_vehicles;
  c->t_end = s->analysis.duration > 0 ? s->analysis.duration : s->wind.duration;
  c->buf = malloc(c->max_veh * sizeof *c->buf);
  if (!c->buf) {
    free(c);
    return NULL;
  }
  return c;
}

/* A live source; with rec, every SUMO step is also recorded there, after
 * the line of its key (read from this SUMO: no second start). */
static int sumo_create(const wvbi_scenario *s, double U, wvbi_csv_writer *rec, wvbi_traffic_source *out,
                       wvbi_error *err) {
  out->ops = NULL;
  out->state = NULL;
  if (!s->traffic.sumocfg) return wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.sumocfg is required", s->path);
#ifndef WVBI_SUMO
  (void)U;
  (void)rec;
  return wvbi_error_set(
      err, WVBI_EINPUT,
      "%s: traffic.kind: sumo: this wvbi was built without SUMO (WVBI_SUMO=OFF); record the traffic with "
      "`wvbi traffic record` on a build with SUMO and use traffic.kind: replay",
      s->path);
#else
  sumo_src *c = wvbi_traffic_sumo_src_new(s);
  if (!c) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  c->api = s->traffic.sumo_port > 0 ? &wvbi_traffic_shim_libtraci : &wvbi_traffic_shim_libsumo;
  int rc = WVBI_OK;
  char *routes = NULL;
  if (s->counts.file) {
    /* the demand of the counted hour, built by SUMO's tools into a folder of its own */
    const char *tmp = getenv("TMPDIR");
    snprintf(c->demand_dir, sizeof c->demand_dir, "%s/wvbi-demand-XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
    routes = malloc(16384);
    if (!routes)
      rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    else if (!mkdtemp(c->demand_dir)) {
      rc = wvbi_error_set(err, WVBI_EIO, "%s: cannot make a folder for the demand", c->demand_dir);
      c->demand_dir[0] = '\0';
    } else {
      rc = wvbi_traffic_demand_build(s, c->demand_dir, routes, 16384, c->demand_report, sizeof c->demand_report, err);
    }
  }
  if (!rc) rc = wvbi_traffic_sumo_start(s, c->api, routes, 0, err);
  free(routes);
  if (rc) {
    wvbi_traffic_sumo_src_free(c);
    return rc;
  }
  c->started = 1;
  /* the network onto the bridge axis, once */
  wvbi_traffic_net net;
  const double t0 = wvbi_core_now();
  rc = wvbi_traffic_net_read(c->api, &net, err);
  if (!rc) {
    rc = wvbi_traffic_map_build(s, &net, &c->map, err);
    wvbi_traffic_net_free(&net);
  }
  c->map_seconds += wvbi_core_now() - t0;
  char msg[512] = "";
  if (!rc && s->traffic.policy.active && U >= s->traffic.policy.wind_threshold) {
    if (s->traffic.policy.speed_limit_kmh > 0)
      for (size_t g = 0; g < c->map->n_edges; g++)
        if (c->map->edges[g].on_deck && !c->map->edges[g].internal &&
            c->api->set_edge_speed(c->map->edges[g].id, s->traffic.policy.speed_limit_kmh / 3.6, msg, sizeof msg)) {
          rc = wvbi_error_set(err, WVBI_EINPUT, "SUMO: %s", msg);
          break;
        }
    c->closing = s->traffic.policy.n_closed > 0;
  }
  char key[33] = "";
  if (!rc && rec) rc = wvbi_traffic_recording_key_of_session(s, U, c->api, key, err);
  if (!rc && rec) {
    c->rec = rec;
    char line[sizeof KEY_PREFIX + 33];
    snprintf(line, sizeof line, KEY_PREFIX "%s", key);
    wvbi_io_csv_comment(rec, line);
    for (int k = 0; k < N_COLS; k++) wvbi_io_csv_field_str(rec, wvbi_traffic_record_cols[k]);
    wvbi_io_csv_end_row(rec);
    c->build = wvbi_traffic_replay_build_new(s, rec->path, NULL); /* none without memory: the replay reads the file */
    c->build_line = 2;                                            /* the key's line and the header */
    /* the road's lanes first (the wheel lines of a replay): no time, id "lane" */
    for (size_t i = 0; i < c->map->n_road_lanes; i++) {
      for (int k = 0; k < N_COLS; k++)
        if (k == 1)
          wvbi_io_csv_field_str(rec, "lane");
        else if (k == 7)
          wvbi_io_csv_field_double(rec, c->map->road_e[i]);
        else
          wvbi_io_csv_field_str(rec, "");
      wvbi_io_csv_end_row(rec);
      const char *f[N_COLS] = {"", "lane", "", "", "", "", "", "#", "", "", ""};
      const double num[N_COLS] = {[7] = written(c->map->road_e[i])};
      build_row(c, f, num);
    }
  }
  if (!rc) rc = warm_up(c, err);
  if (!rc) rc = live_snapshot(c, &c->cur, err);
  if (!rc) rc = wvbi_traffic_snapshot_index(c, &c->cur, &c->prev, err);
  if (rc) {
    wvbi_traffic_sumo_src_free(c);
    return rc;
  }
  c->prev.t = c->cur.t;
  out->ops = &wvbi_traffic_sumo_src_ops;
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
  int rc = wvbi_io_csv_open(w, csv, err);
  if (rc) {
    free(w);
    return rc;
  }
  wvbi_traffic_source src;
  if ((rc = sumo_create(s, U, w, &src, err))) {
    wvbi_io_csv_abort(w);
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
  replay_build *b = c->build;
  c->build = NULL;
  if (!rc)
    rc = wvbi_io_csv_close(w, err);
  else
    wvbi_io_csv_abort(w);
  free(w);
  /* its replays (a run's, a sweep's) then read no file */
  if (!rc) build_offer(s, csv, b);
  wvbi_traffic_replay_build_free(b);
  wvbi_traffic_source_free(&src);
  return rc;
}
