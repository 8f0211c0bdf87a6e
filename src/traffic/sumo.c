/* SUMO traffic on any network (live through the libsumo/libtraci shim, or
 * replayed from a recorded file). Live, every SUMO step's vehicles are mapped
 * onto the scenario's bridge axis (map.c) into a snapshot of the
 * network-independent state: deck x, eccentricity, direction, lane, speed.
 * Between two snapshots positions and speeds are interpolated linearly for
 * the dynamics' finer time step. A recording holds the snapshots themselves,
 * so a replay gives the same bytes as the live run it recorded, whatever the
 * network was. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "traffic/recording_impl.h"
#include "traffic/sumo_impl.h"
#include "traffic/sumo_shim.h"
#include "wvbi/io.h"
#include "wvbi/rng.h"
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

static size_t name_hash(const char *s) {
  uint64_t h = 1469598103934665603ull;
  for (; *s; s++) h = (h ^ (unsigned char)*s) * 1099511628211ull;
  return (size_t)h;
}

static int hash_grow(id_table *t) {
  size_t cap = t->hash_cap ? 2 * t->hash_cap : 1024;
  long *h = calloc(cap, sizeof *h);
  if (!h) return -1;
  for (size_t i = 0; i < t->n; i++) {
    size_t k = name_hash(t->v[i].name) & (cap - 1);
    while (h[k]) k = (k + 1) & (cap - 1);
    h[k] = t->v[i].id;
  }
  free(t->hash);
  t->hash = h;
  t->hash_cap = cap;
  return 0;
}

known *wvbi_traffic_ids_lookup(id_table *t, const char *name, int create) {
  if (t->hash_cap) {
    for (size_t k = name_hash(name) & (t->hash_cap - 1); t->hash[k]; k = (k + 1) & (t->hash_cap - 1))
      if (strcmp(t->v[t->hash[k] - 1].name, name) == 0) return &t->v[t->hash[k] - 1];
  }
  if (!create) return NULL;
  if (t->n == t->cap) {
    size_t cap = t->cap ? 2 * t->cap : 256;
    known *n = realloc(t->v, cap * sizeof *n);
    if (!n) return NULL;
    t->v = n;
    t->cap = cap;
  }
  if (2 * (t->n + 1) > t->hash_cap && hash_grow(t)) return NULL;
  known *k = &t->v[t->n];
  memset(k, 0, sizeof *k);
  if (!(k->name = wvbi_traffic_names_add(t->names, name))) return NULL;
  k->id = (long)++t->n;
  k->first = -1;
  k->seen = -1;
  size_t h = name_hash(name) & (t->hash_cap - 1);
  while (t->hash[h]) h = (h + 1) & (t->hash_cap - 1);
  t->hash[h] = k->id;
  return k;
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
        if (variant) snprintf(k->model, len, "%s@%s", name, variant);
        else snprintf(k->model, len, "%s", name);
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

/* ---- recordings (docs/formats.md, "Recorded traffic") ---------------------- */

/* What a recording holds and how it is made (its columns, the mapping of
 * SUMO's vehicles onto the axis): in its key beside the physics version. */
#define RECORDING_FORMAT 1

const char *const wvbi_traffic_record_cols[N_COLS] = {"t_s",  "id",  "type",     "vclass",   "direction", "lane",
                                                      "x_m",  "e_m", "speed_ms", "length_m", "lat_m"};

/* ---- recordings read ---------------------------------------------------------- */

/* 300 km/h, the bound of every vehicle speed in wvbi (docs/scenario.md), with room for 17-digit rounding */
#define REPLAY_MAX_SPEED (300.0 / 3.6 * (1.0 + 1e-12))
/* the slack of a vehicle's step from row to row (docs/formats.md, "Recorded traffic") */
#define REPLAY_SLACK_M 25.0
/* physical ranges of a row (docs/formats.md, "Recorded traffic"): a length below any vehicle's (SUMO's
   pedestrian is 0.215 m) or beyond the longest road train (53.5 m), a SUMO time beyond 10^6 s either side
   of 0 (11.6 days; an analysis lasts at most 86 400 s; the first row is at SUMO's begin minus its step) is
   an edit or a corrupt file */
#define REPLAY_MIN_LENGTH 0.1
#define REPLAY_MAX_LENGTH 60.0
#define REPLAY_MAX_T 1e6

/* The road a recording's rows are checked against: |e| <= half, x in [x0, x1] (1 m of slack at the ends). */
static void replay_bounds(const wvbi_scenario *s, double *half, double *x0, double *x1) {
  *half = 0.5 * s->deck.width;
  *x0 = -s->deck.platform_upstream - 1.0;
  *x1 = s->deck.length + s->deck.platform_downstream + 1.0;
}

/* The cache key of a recording's bytes as this scenario reads them (its
 * road): of the bytes in buf, or (buf NULL) of file csv read in pieces. */
int wvbi_traffic_replay_key(const wvbi_scenario *s, const char *csv, const char *buf, size_t len,
                            wvbi_recording_key *key, wvbi_error *err) {
  double half, x0, x1;
  replay_bounds(s, &half, &x0, &x1);
  if (buf) {
    wvbi_traffic_recording_key(buf, len, half, x0, x1, key);
    return WVBI_OK;
  }
  uint64_t h[2];
  const int rc = wvbi_core_digest_file(csv, h, &len, err);
  if (!rc) wvbi_traffic_recording_key_of(h, len, half, x0, x1, key);
  return rc;
}

/* err: where the rows' errors go (NULL: the recorder's build, which only gives up). */
replay_build *wvbi_traffic_replay_build_new(const wvbi_scenario *s, const char *csv, wvbi_error *err) {
  replay_build *b = calloc(1, sizeof *b);
  if (b && !(b->r = calloc(1, sizeof *b->r))) {
    free(b);
    b = NULL;
  }
  if (!b) return NULL;
  b->csv = csv;
  b->err = err;
  b->ids.names = &b->r->names;
  replay_bounds(s, &b->half, &b->x0, &b->x1);
  return b;
}

void wvbi_traffic_replay_build_free(replay_build *b) {
  if (!b) return;
  if (b->r) {
    b->r->ids = b->ids.v;
    b->r->n_ids = b->ids.n;
    wvbi_traffic_recording_free(b->r);
  }
  free(b->ids.hash);
  free(b);
}

static int replay_number(replay_build *b, const replay_row *row, int k, double *v, wvbi_error *err) {
  if (row->num) {
    *v = row->num[k];
    return WVBI_OK;
  }
  const char *s = row->f[k];
  if (b->memo[k][0] && strcmp(s, b->memo[k]) == 0) {
    *v = b->memo_v[k];
    return WVBI_OK;
  }
  if (wvbi_io_csv_parse_double(s, v))
    return wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: column '%s': expected a decimal number, found '%s'",
                          b->csv, row->line, wvbi_traffic_record_cols[k], s);
  if (strlen(s) < sizeof b->memo[k]) {
    strcpy(b->memo[k], s);
    b->memo_v[k] = *v;
  }
  return WVBI_OK;
}

/* A row of the road's lanes: no time, id "lane", before the first step. */
static int replay_lane(replay_build *b, const replay_row *row, wvbi_error *err) {
  wvbi_recording *r = b->r;
  double e;
  if (r->n_all || strcmp(row->f[1], "lane") != 0)
    return wvbi_error_set(err, WVBI_EINPUT,
                          "%s:%zu: t_s: expected a time (only the road's lanes, id \"lane\", come without one, before "
                          "the first step)",
                          b->csv, row->line);
  int rc = replay_number(b, row, 7, &e, err);
  if (rc) return rc;
  if (fabs(e) > b->half)
    return wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: e_m: expected an eccentricity within half the deck width, found %s",
                          b->csv, row->line, row->f[7]);
  if (r->n_road_lanes == WVBI_MAX_ROAD_LANES)
    return wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: more than %d road lanes", b->csv, row->line, WVBI_MAX_ROAD_LANES);
  r->road_e[r->n_road_lanes++] = e;
  return WVBI_OK;
}

/* The checks of a vehicle's row against the scenario's road and its previous row. */
static int replay_vehicle_check(replay_build *b, const replay_row *row, const known *k, double tt, const double *d,
                                wvbi_error *err) {
  const wvbi_recording *r = b->r;
  static const char *const expect[7] = {"1 (towards A2) or -1",
                                        "a lane index, an integer in [0, 999]",
                                        "a position on this scenario's road (platforms and deck)",
                                        "an eccentricity within half the deck width",
                                        "a speed in [0, 83.34] m/s (300 km/h)",
                                        "a vehicle length in [0.1, 60] m",
                                        "a lateral offset within half the deck width"};
  const int ok[7] = {d[0] == 1 || d[0] == -1,
                     d[1] >= 0 && d[1] == floor(d[1]) && d[1] < 1000,
                     d[2] >= b->x0 && d[2] <= b->x1,
                     fabs(d[3]) <= b->half,
                     d[4] >= 0 && d[4] <= REPLAY_MAX_SPEED,
                     d[5] >= REPLAY_MIN_LENGTH && d[5] <= REPLAY_MAX_LENGTH,
                     fabs(d[6]) <= b->half};
  for (int q = 0; q < 7; q++)
    if (!ok[q])
      return wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: %s: expected %s, found %s", b->csv, row->line, wvbi_traffic_record_cols[4 + q],
                            expect[q], row->f[4 + q]);
  if (r->n_road_lanes) {
    size_t q = 0;
    while (q < r->n_road_lanes && fabs(r->road_e[q] - d[3]) >= 1e-3) q++;
    if (q == r->n_road_lanes)
      return wvbi_error_set(err, WVBI_EINPUT,
                            "%s:%zu: e_m: expected the eccentricity of one of the road's lanes (the rows with id lane), "
                            "found %s",
                            b->csv, row->line, row->f[7]);
  }
  if (k->replayed) {
    /* the distance covered since its previous row: at most the faster of the two speeds over the time
       between, with 50 % (acceleration between SUMO steps) and REPLAY_SLACK_M of slack (the mapping onto
       the deck's x jumps where a lane joins the road: 8 m seen on the test network's on-ramp) */
    const double dt = tt - k->last_t, bound = fmax(k->last_v, d[4]) * dt * 1.5 + REPLAY_SLACK_M;
    if (fabs(d[2] - k->last_x) > bound)
      return wvbi_error_set(
          err, WVBI_EINPUT,
          "%s:%zu: x_m: expected a position consistent with the previous row of vehicle '%s' (x = %.17g m "
          "at t = %.17g s): at most %.6g m from it (1.5 x the faster of its speeds, %.6g and %.6g m/s, "
          "x the time between, + 25 m), found %s",
          b->csv, row->line, k->name, k->last_x, k->last_t, bound, k->last_v, d[4], row->f[6]);
  }
  return WVBI_OK;
}

/* One row into the recording, checked (file:line, what was expected): the
 * one reading of a row, for the file's rows and for the recorder's. */
int wvbi_traffic_replay_row_add(replay_build *b, const replay_row *row, wvbi_error *err) {
  wvbi_recording *r = b->r;
  if (!row->f[0][0]) return replay_lane(b, row, err);
  double tt;
  int rc = replay_number(b, row, 0, &tt, err);
  if (rc) return rc;
  if (!(fabs(tt) <= REPLAY_MAX_T))
    return wvbi_error_set(err, WVBI_EINPUT,
                          "%s:%zu: t_s: expected a SUMO time in [-1e+06, 1e+06] s, found %s", b->csv,
                          row->line, row->f[0]);
  if (r->n_all && tt < r->all[r->n_all - 1].t)
    return wvbi_error_set(err, WVBI_EINPUT,
                          "%s:%zu: t_s: expected rows in the order of wvbi traffic record, time never going back; found "
                          "t = %.17g s after t = %.17g s",
                          b->csv, row->line, tt, r->all[r->n_all - 1].t);
  if (!r->n_all || r->all[r->n_all - 1].t != tt) {
    if (r->n_all == b->cap_all) {
      const size_t cap = b->cap_all ? 2 * b->cap_all : 1024;
      snapshot *na = realloc(r->all, cap * sizeof *na);
      if (!na) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
      r->all = na;
      b->cap_all = cap;
    }
    memset(&r->all[r->n_all], 0, sizeof *r->all);
    r->all[r->n_all++].t = tt;
    b->serial++;
  }
  const char *id = row->f[1];
  if (strcmp(id, "-") == 0) return WVBI_OK;
  if (!id[0])
    return wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: id: expected a vehicle id or -, found nothing", b->csv, row->line);
  known *k = wvbi_traffic_ids_lookup(&b->ids, id, 1);
  if (!k) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  if (k->seen == b->serial)
    return wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: id: vehicle '%s' is a second time in the step at t = %.17g s",
                          b->csv, row->line, id, tt);
  k->seen = b->serial;
  if (!k->type) {
    if (!(k->type = wvbi_traffic_names_add(b->ids.names, row->f[2])) ||
        !(k->vclass = wvbi_traffic_names_add(b->ids.names, row->f[3])))
      return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  } else if (strcmp(k->type, row->f[2]) != 0 || strcmp(k->vclass, row->f[3]) != 0) {
    /* a vehicle keeps its model from its first row: a change would be ignored */
    return wvbi_error_set(
        err, WVBI_EINPUT,
        "%s:%zu: type: vehicle '%s' is of type '%s' (vClass %s) in its earlier rows, found type '%s' "
        "(vClass %s): a vehicle keeps its type",
        b->csv, row->line, id, k->type, k->vclass, row->f[2], row->f[3]);
  }
  double d[7];
  for (int q = 0; q < 7; q++)
    if ((rc = replay_number(b, row, 4 + q, &d[q], err))) return rc;
  if ((rc = replay_vehicle_check(b, row, k, tt, d, err))) return rc;
  k->replayed = 1;
  k->last_t = tt;
  k->last_x = d[2];
  k->last_v = d[4];
  snap_vehicle v;
  memset(&v, 0, sizeof v);
  v.id = k->id;
  v.dir = (int)d[0];
  v.lane = (int)d[1];
  v.x = d[2];
  v.e = d[3];
  v.speed = d[4];
  v.length = d[5];
  v.lat = d[6];
  v.front = v.x + v.dir * 0.5 * v.length;
  if (wvbi_traffic_snapshot_push(&r->all[r->n_all - 1], &v)) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  return WVBI_OK;
}

/* The recording read, its memory trimmed to what it holds: b->r, or NULL
 * and an error. */
wvbi_recording *wvbi_traffic_replay_build_finish(replay_build *b, wvbi_error *err) {
  wvbi_recording *r = b->r;
  if (!r->n_all) {
    wvbi_error_set(err, WVBI_EINPUT, "%s: no SUMO steps", b->csv);
    return NULL;
  }
  snapshot *all = realloc(r->all, r->n_all * sizeof *all);
  if (all) r->all = all;
  size_t bytes = sizeof *r + r->n_all * sizeof *r->all;
  for (size_t i = 0; i < r->n_all; i++) {
    snapshot *s = &r->all[i];
    snap_vehicle *v = s->n ? realloc(s->v, s->n * sizeof *v) : NULL;
    if (v) s->v = v, s->cap = s->n;
    bytes += s->cap * sizeof *s->v;
  }
  /* the checks used the serials: a replay starts the snapshots afresh */
  for (size_t i = 0; i < b->ids.n; i++) b->ids.v[i].seen = -1;
  known *ids = b->ids.n ? realloc(b->ids.v, b->ids.n * sizeof *ids) : NULL;
  if (ids) b->ids.v = ids, b->ids.cap = b->ids.n;
  r->ids = b->ids.v;
  r->n_ids = b->ids.n;
  r->bytes = bytes + b->ids.cap * sizeof *r->ids;
  b->ids.v = NULL;
  b->ids.n = b->ids.cap = 0;
  b->r = NULL;
  return r;
}

/* scan: the header's columns, then every row until the first error */
static int replay_scan_row(void *ctx, size_t line, char **fields, size_t n) {
  replay_build *b = ctx;
  if (b->failed) return 0;
  if (!b->have_header) {
    b->have_header = 1;
    long edge = -1;
    for (int k = 0; k < N_COLS; k++) b->ci[k] = -1;
    for (size_t c = n; c-- > 0;) {
      if (strcmp(fields[c], "edge") == 0) edge = (long)c;
      for (int k = 0; k < N_COLS; k++)
        if (strcmp(fields[c], wvbi_traffic_record_cols[k]) == 0) b->ci[k] = (long)c;
    }
    if (edge >= 0 && b->ci[6] < 0)
      b->failed = wvbi_error_set(
          b->err, WVBI_EINPUT,
          "%s:%zu: a recording of the earlier format (edge, pos_m: tied to the shipped network's edge names): "
          "record it again with `wvbi traffic record`, or convert it with scripts/convert-recording.py "
          "(docs/formats.md, \"Recorded traffic\")",
          b->csv, line);
    for (int k = 0; k < N_COLS && !b->failed; k++)
      if (b->ci[k] < 0)
        b->failed = wvbi_error_set(b->err, WVBI_EINPUT,
                                   "%s:%zu: expected the columns of wvbi traffic record (missing %s)", b->csv,
                                   line, wvbi_traffic_record_cols[k]);
    return 0;
  }
  replay_row row = {.line = line};
  for (int k = 0; k < N_COLS; k++) row.f[k] = fields[b->ci[k]];
  b->failed = wvbi_traffic_replay_row_add(b, &row, b->err);
  return 0;
}

/* The recording in buf (the bytes of file csv) read and checked against the
 * scenario's road (file:line, what was expected). */
static int replay_parse(const wvbi_scenario *s, const char *csv, const char *buf, size_t len, wvbi_recording **out,
                        wvbi_error *err) {
  *out = NULL;
  replay_build *b = wvbi_traffic_replay_build_new(s, csv, err);
  if (!b) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  int rc = wvbi_io_csv_scan(csv, buf, len, replay_scan_row, b, err);
  if (!rc) rc = b->failed; /* the CSV's own errors first, as when it was read whole before its rows */
  if (!rc && !(*out = wvbi_traffic_replay_build_finish(b, err))) rc = err ? err->status : WVBI_EINPUT;
  wvbi_traffic_replay_build_free(b);
  return rc;
}

/* The recording in file csv as this scenario reads it: from the process's
 * cache when the same bytes were read (or recorded) before, else parsed
 * once for every thread. A reference for the caller (release it). */
int wvbi_traffic_replay_get(const wvbi_scenario *s, const char *csv, const wvbi_recording **out, wvbi_error *err) {
  *out = NULL;
  /* the file's digest first (read in pieces): a recording already parsed is
   * not read whole again (68 MB for a peak hour) */
  wvbi_recording_key key;
  int rc = wvbi_traffic_replay_key(s, csv, NULL, 0, &key, err);
  if (rc) return rc;
  const wvbi_recording *r = wvbi_traffic_recording_acquire(&key);
  if (r) {
    *out = r;
    return WVBI_OK;
  }
  size_t len = 0;
  char *buf = wvbi_core_read_file(csv, &len, err);
  wvbi_recording *parsed = NULL;
  if (!buf) rc = err && err->status ? err->status : WVBI_EINPUT;
  else rc = replay_parse(s, csv, buf, len, &parsed, err);
  wvbi_recording_key read_key;
  if (buf) wvbi_traffic_replay_key(s, csv, buf, len, &read_key, NULL);
  if (!rc && memcmp(&read_key, &key, sizeof key) != 0) {
    /* the file changed between its digest and its reading: what was parsed
     * is the recording of the bytes read, cached under their key */
    wvbi_traffic_recording_loaded(&key, NULL);
    r = wvbi_traffic_recording_loaded(&read_key, parsed);
  } else {
    r = wvbi_traffic_recording_loaded(&key, rc ? NULL : parsed);
  }
  if (!rc && !r) rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  free(buf);
  *out = r;
  return rc;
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
    const double num[N_COLS] = {written(s->t), 0, 0, 0, v->dir, v->lane, written(v->x), written(v->e),
                                written(v->speed), written(v->length), written(v->lat)};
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
  if (r && wvbi_traffic_replay_key(s, csv, NULL, 0, &key, NULL) == WVBI_OK) wvbi_traffic_recording_offer(&key, r);
  else wvbi_traffic_recording_free(r);
}

/* ---- live ------------------------------------------------------------------- */

/* SUMO's vehicles on the road into snapshot `out`. Vehicles new to the run
 * are numbered in the order of the snapshot, after those the policy turns
 * away in it. */
static int live_snapshot(sumo_src *c, snapshot *out, wvbi_error *err) {
  char msg[512] = "";
  out->n = 0;
  /* After a step to time t SUMO reports the positions of time t - dt (it
   * moves vehicles, then inserts new ones, then advances the clock). */
  out->t = c->api->time() - c->api->delta();
  const wvbi_traffic_map *m = c->map;
  for (size_t g = 0; g < m->n_edges; g++) {
    const double t0 = wvbi_core_now();
    int n = c->api->edge_vehicles(m->edges[g].id, c->buf, (int)c->max_veh, msg, sizeof msg);
    const double t1 = wvbi_core_now();
    c->sumo_seconds += t1 - t0;
    if (n < 0) return wvbi_error_set(err, WVBI_EINPUT, "SUMO: %s", msg);
    for (int i = 0; i < n; i++) {
      const wvbi_sumo_state *st = &c->buf[i];
      wvbi_traffic_mapped mv;
      if (!wvbi_traffic_map_vehicle(m, g, st->lane, st->xyz, st->angle, st->length, &mv)) continue;
      known *kn = wvbi_traffic_ids_lookup(&c->ids, st->id, 0);
      if (kn && kn->turned_away) continue;
      /* Operator policy: classes closed to the deck are turned away on the approach platform. */
      if (c->closing && (mv.direction > 0 ? mv.x < 0.0 : mv.x > m->road.length) && is_closed(c, st->vclass)) {
        if (!kn && !(kn = wvbi_traffic_ids_lookup(&c->ids, st->id, 1))) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
        kn->turned_away = 1;
        c->api->remove(st->id, msg, sizeof msg);
        continue;
      }
      snap_vehicle v = {kn ? kn->id : 0, -1, mv.direction, mv.lane, mv.x, mv.front, mv.e, st->speed, st->length, st->lat};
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
      return wvbi_error_set(err, WVBI_EINPUT, "traffic: vehicle '%s' is twice on the road at t = %.17g s", k->name, cur->t);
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
    if (k == cap) return wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.max_vehicles: more than %zu vehicles on the road", c->s->path, cap);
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
    if (k->turned_away) turned++;
    else if (k->done && !k->removed) { served++; tt += k->last - k->first; }
    else if (k->removed) removed++;
  }
  int w = wvbi_core_snprintf(
      buf, n, /* the C locale: the manifest's bytes in any host */
      "vehicles served %zu, mean travel time over the road %.1f s, removed by SUMO %zu, turned away by the "
      "policy %zu; on the deck %.1f on average, %zu at most",
      served, served ? tt / (double)served : 0.0, removed, turned,
      c->n_snaps ? c->deck_sum / (double)c->n_snaps : 0.0, c->deck_max);
  if (c->api && w >= 0 && (size_t)w < n)
    w += wvbi_core_snprintf(buf + w, n - (size_t)w, "; %.1f s in SUMO, %.2f s mapping", c->sumo_seconds,
                            c->map_seconds);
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

const wvbi_traffic_ops wvbi_traffic_sumo_src_ops = {"sumo", sumo_at, sumo_end, sumo_max, sumo_removed, sumo_report,
                                                    wvbi_traffic_sumo_src_free};

sumo_src *wvbi_traffic_sumo_src_new(const wvbi_scenario *s) {
  sumo_src *c = calloc(1, sizeof *c);
  if (!c) return NULL;
  c->s = s;
  c->ids.names = &c->pool;
  c->max_veh = s->traffic.max_vehicles;
  c->t_end = s->analysis.duration > 0 ? s->analysis.duration : s->wind.duration;
  c->buf = malloc(c->max_veh * sizeof *c->buf);
  if (!c->buf) { free(c); return NULL; }
  return c;
}

#ifdef WVBI_SUMO
static void add_lane(void *ctx, const char *id, const char *edge, double width, double length, const double *xyz,
                     int n_points, const char *next) {
  wvbi_traffic_net *net = ctx;
  if (net->n_lanes == SIZE_MAX) return;
  if (wvbi_traffic_net_add_lane(net, id, edge, width, length, xyz, (size_t)n_points, next)) {
    wvbi_traffic_net_free(net);
    net->n_lanes = SIZE_MAX; /* out of memory */
  }
}

int wvbi_traffic_net_read(const wvbi_sumo_api *api, wvbi_traffic_net *net, wvbi_error *err) {
  char msg[512] = "";
  memset(net, 0, sizeof *net);
  if (api->lanes(add_lane, net, msg, sizeof msg)) {
    wvbi_traffic_net_free(net);
    return wvbi_error_set(err, WVBI_EINPUT, "SUMO: %s", msg);
  }
  if (net->n_lanes == SIZE_MAX) {
    memset(net, 0, sizeof *net);
    return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  }
  if (api->option("net-file", net->net_file, sizeof net->net_file, msg, sizeof msg)) net->net_file[0] = '\0';
  return WVBI_OK;
}

/* routes: route files that replace the configuration's (NULL: its own).
 * all_routes: every route loaded at the start (--route-steps 0), so that a
 * route file SUMO would refuse later, as it reads ahead, is refused now. */
int wvbi_traffic_sumo_start(const wvbi_scenario *s, const wvbi_sumo_api *api, const char *routes, int all_routes,
                            wvbi_error *err) {
  char seed[32];
  snprintf(seed, sizeof seed, "%llu", (unsigned long long)(s->analysis.seed % 2147483647ull));
  const char *argv[15] = {"sumo", "-c", s->traffic.sumocfg, "--seed", seed, "--no-step-log", "true", "--no-warnings", "true",
                          "--duration-log.disable", "true"};
  int argc = 11;
  if (routes) {
    argv[argc++] = "--route-files";
    argv[argc++] = routes;
  }
  if (all_routes) {
    argv[argc++] = "--route-steps";
    argv[argc++] = "0";
  }
  char msg[1024] = "";
  if (wvbi_traffic_session_start(api, argv, argc, s->traffic.sumo_port, msg, sizeof msg))
    return wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.sumocfg: SUMO could not start %s: %s", s->path,
                          s->traffic.sumocfg, msg);
  return WVBI_OK;
}

/* SUMO in process on the scenario's configuration, whatever the scenario
 * attaches to (a sumo-gui over TraCI serves its run, not the checks). */
static int start_libsumo(const wvbi_scenario *s, int all_routes, wvbi_error *err) {
  wvbi_scenario tmp = *s;
  tmp.traffic.sumo_port = 0;
  return wvbi_traffic_sumo_start(&tmp, &wvbi_traffic_shim_libsumo, NULL, all_routes, err);
}

typedef struct type_list {
  char *text;
  size_t n, cap;
  int oom;
} type_list;

static void add_type(void *ctx, const char *id) {
  type_list *l = ctx;
  size_t k = strlen(id) + 1;
  if (l->oom) return;
  if (l->n + k + 1 > l->cap) {
    size_t cap = l->cap ? 2 * l->cap + k : 256 + k;
    char *t = realloc(l->text, cap);
    if (!t) { l->oom = 1; return; }
    l->text = t;
    l->cap = cap;
  }
  memcpy(l->text + l->n, id, k - 1);
  l->n += k;
  l->text[l->n - 1] = '\n';
  l->text[l->n] = '\0';
}
#endif

int wvbi_traffic_net_load(const wvbi_scenario *s, wvbi_traffic_net *net, char **types, wvbi_error *err) {
  memset(net, 0, sizeof *net);
  if (types) *types = NULL;
  if (!s->traffic.sumocfg) return wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.sumocfg is required", s->path);
#ifndef WVBI_SUMO
  return wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.sumocfg: this wvbi was built without SUMO (WVBI_SUMO=OFF)", s->path);
#else
  const wvbi_sumo_api *api = &wvbi_traffic_shim_libsumo;
  int rc = start_libsumo(s, 0, err);
  if (rc) return rc;
  rc = wvbi_traffic_net_read(api, net, err);
  if (!rc && types) {
    type_list l = {0};
    char msg[512] = "";
    if (api->vtypes(add_type, &l, msg, sizeof msg)) rc = wvbi_error_set(err, WVBI_EINPUT, "SUMO: %s", msg);
    else if (l.oom) rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    if (rc) free(l.text);
    else *types = l.text ? l.text : calloc(1, 1);
  }
  wvbi_traffic_session_close(api);
  if (rc) wvbi_traffic_net_free(net);
  return rc;
#endif
}

int wvbi_traffic_sumo_check(const wvbi_scenario *s, wvbi_error *err) {
#ifndef WVBI_SUMO
  (void)s;
  (void)err;
  return WVBI_OK; /* kind: sumo is refused where a source is made */
#else
  if (!s->traffic.sumocfg) return WVBI_OK;
  const wvbi_sumo_api *api = &wvbi_traffic_shim_libsumo;
  wvbi_error e2 = {0};
  if (start_libsumo(s, 1, &e2)) {
    /* SUMO's own words, after wvbi_traffic_sumo_start's "...: SUMO could not start CFG: " (its full text is on stderr) */
    const char *why = strstr(e2.msg, "SUMO could not start ");
    why = why ? why + strlen("SUMO could not start ") + strlen(s->traffic.sumocfg) + 2 : e2.msg;
    return wvbi_scenario_error(s, err, WVBI_EINPUT, "traffic.sumocfg",
                               "SUMO does not start on %s (its options, network or routes, all loaded: SUMO says why "
                               "above): %s",
                               s->traffic.sumocfg, why);
  }
  /* SUMO's step: wvbi interpolates its vehicles linearly between two steps
   * (what a step of a second or less makes of a vehicle's motion); a step of
   * 2^32 s kept SUMO busy for minutes in its first step (the fuzzer's) */
  const double step = api->delta();
  if (!(step > 0 && step <= 1.0)) {
    wvbi_traffic_session_close(api);
    return wvbi_scenario_error(s, err, WVBI_EINPUT, "traffic.sumocfg",
                               "%s: SUMO's step-length is %g s: expected (0, 1] s (wvbi interpolates the vehicles "
                               "linearly between SUMO's steps; the shipped configurations step 0.1 s)",
                               s->traffic.sumocfg, step);
  }
  /* Every route is loaded (--route-steps 0): a route file SUMO would refuse
   * as it reads ahead during a run is refused here. Which vehicle types the
   * routes use (through flows and distributions) is known only as SUMO
   * inserts them: an unmapped one is refused by the run when
   * its first vehicle appears (exit 2, nothing written). */
  wvbi_traffic_session_close(api);
  return WVBI_OK;
#endif
}

/* ---- the key of a recording ---------------------------------------------------- */

#ifdef WVBI_SUMO
/* The bytes of every file SUMO's option names (a comma-separated list), in
 * its order: SUMO gives the paths as it opens them (a name in the
 * configuration already joined to the configuration's folder). */
static int hash_named_files(wvbi_hash *h, const wvbi_scenario *s, const wvbi_sumo_api *api, const char *option,
                            wvbi_error *err) {
  char msg[512] = "";
  const size_t cap = 1 << 20;
  char *value = malloc(cap);
  if (!value) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  int rc = WVBI_OK;
  if (api->option(option, value, cap, msg, sizeof msg)) value[0] = '\0'; /* not an option of this SUMO: none */
  else if (strlen(value) + 1 >= cap) rc = wvbi_error_set(err, WVBI_EINPUT, "%s: SUMO's %s: more than 1 MB of names", s->path, option);
  wvbi_core_hash_str(h, option);
  for (char *item = value, *next; !rc && item && *item; item = next) {
    next = strchr(item, ',');
    if (next) *next++ = '\0';
    while (*item == ' ') item++;
    for (char *end = item + strlen(item); end > item && end[-1] == ' ';) *--end = '\0';
    if (*item && wvbi_core_hash_file(h, item, err))
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.sumocfg: SUMO's %s names %s, which cannot be read", s->path,
                          option, item);
  }
  free(value);
  return rc;
}

/* The key of the recording a session of api makes: everything above read
 * from the running SUMO (its options, its version). With counts, the
 * routes are the demand built from them (the counts, the candidate routes,
 * the network, the seed and SUMO's tools are in the key): SUMO's route-files
 * are not. */
int wvbi_traffic_recording_key_of_session(const wvbi_scenario *s, double U, const wvbi_sumo_api *api, char hex[33],
                                          wvbi_error *err) {
  wvbi_hash h;
  wvbi_core_hash_init(&h);
  wvbi_core_hash_str(&h, "wvbi recording");
  const int versions[2] = {RECORDING_FORMAT, WVBI_PHYSICS_VERSION};
  wvbi_core_hash_bytes(&h, versions, sizeof versions);
  /* the scenario: its file, and what a caller may set beside it (a sweep's seed, the deck from the modes) */
  int rc = wvbi_core_hash_file(&h, s->path, err);
  const double values[7] = {s->analysis.duration, s->analysis.dt, (double)s->traffic.max_vehicles, s->deck.length,
                            s->deck.width, s->deck.platform_upstream, s->deck.platform_downstream};
  wvbi_core_hash_bytes(&h, values, sizeof values);
  wvbi_core_hash_bytes(&h, &s->analysis.seed, sizeof s->analysis.seed);
  const int applied = s->traffic.policy.active && U >= s->traffic.policy.wind_threshold;
  wvbi_core_hash_bytes(&h, &applied, sizeof applied);
  /* the demand from counts: the counts and the candidate routes given (else they come from the network) */
  if (!rc && s->counts.file) rc = wvbi_core_hash_file(&h, s->counts.file, err);
  if (!rc && s->counts.routes) rc = wvbi_core_hash_file(&h, s->counts.routes, err);
  /* SUMO's configuration, the files it names as SUMO reads them, and SUMO's version (its tools' too) */
  if (!rc) rc = wvbi_core_hash_file(&h, s->traffic.sumocfg, err);
  char version[256] = "", msg[512] = "";
  if (!rc && api->version(version, sizeof version, msg, sizeof msg)) rc = wvbi_error_set(err, WVBI_EINPUT, "SUMO: %s", msg);
  wvbi_core_hash_str(&h, version);
  static const char *const named[3] = {"net-file", "additional-files", "route-files"};
  for (int k = 0; k < (s->counts.file ? 2 : 3) && !rc; k++) rc = hash_named_files(&h, s, api, named[k], err);
  /* later issues add the begin, the warm-up and the hour of the day here */
  if (!rc) wvbi_core_hash_hex(&h, hex);
  return rc;
}
#endif

int wvbi_traffic_recording_key_make(const wvbi_scenario *s, double U, char hex[33], wvbi_error *err) {
  hex[0] = '\0';
  if (!s->traffic.sumocfg) return wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.sumocfg is required", s->path);
#ifndef WVBI_SUMO
  (void)U;
  return wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.sumocfg: this wvbi was built without SUMO (WVBI_SUMO=OFF)", s->path);
#else
  const wvbi_sumo_api *api = &wvbi_traffic_shim_libsumo;
  int rc = start_libsumo(s, 0, err);
  if (!rc) {
    rc = wvbi_traffic_recording_key_of_session(s, U, api, hex, err);
    wvbi_traffic_session_close(api);
  }
  return rc;
#endif
}

/* A live source; with rec, every SUMO step is also recorded there, after
 * the line of its key (read from this SUMO: no second start). */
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
    if (!routes) rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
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
    c->build_line = 2; /* the key's line and the header */
    /* the road's lanes first (the wheel lines of a replay): no time, id "lane" */
    for (size_t i = 0; i < c->map->n_road_lanes; i++) {
      for (int k = 0; k < N_COLS; k++)
        if (k == 1) wvbi_io_csv_field_str(rec, "lane");
        else if (k == 7) wvbi_io_csv_field_double(rec, c->map->road_e[i]);
        else wvbi_io_csv_field_str(rec, "");
      wvbi_io_csv_end_row(rec);
      const char *f[N_COLS] = {"", "lane", "", "", "", "", "", "#", "", "", ""};
      const double num[N_COLS] = {[7] = written(c->map->road_e[i])};
      build_row(c, f, num);
    }
  }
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

int wvbi_traffic_recording_key_read(const char *csv, char hex[33]) {
  hex[0] = '\0';
  FILE *f = fopen(csv, "r");
  if (!f) return -1;
  char line[128];
  const int got = fgets(line, sizeof line, f) != NULL;
  fclose(f);
  const size_t np = strlen("# " KEY_PREFIX);
  if (!got || strncmp(line, "# " KEY_PREFIX, np) != 0 || strspn(line + np, "0123456789abcdef") != 32) return -1;
  memcpy(hex, line + np, 32);
  hex[32] = '\0';
  return 0;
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
  if (!rc) rc = wvbi_io_csv_close(w, err);
  else wvbi_io_csv_abort(w);
  free(w);
  /* its replays (a run's, a sweep's) then read no file */
  if (!rc) build_offer(s, csv, b);
  wvbi_traffic_replay_build_free(b);
  wvbi_traffic_source_free(&src);
  return rc;
}

/* ---- replay ----------------------------------------------------------------- */

int wvbi_traffic_replay_create(const wvbi_scenario *s, const char *csv, wvbi_traffic_source *out, wvbi_error *err) {
  out->ops = NULL;
  out->state = NULL;
  sumo_src *c = wvbi_traffic_sumo_src_new(s);
  if (!c) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  int rc = wvbi_traffic_replay_get(s, csv, &c->recording, err);
  if (rc) goto fail;
  const wvbi_recording *r = c->recording;
  /* the vehicles as the replay starts them, this analysis's to map and follow */
  if (!(c->ids.v = calloc(r->n_ids ? r->n_ids : 1, sizeof *c->ids.v))) {
    rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    goto fail;
  }
  if (r->n_ids) memcpy(c->ids.v, r->ids, r->n_ids * sizeof *c->ids.v);
  c->ids.n = c->ids.cap = r->n_ids;
  c->cur.t = r->all[0].t;
  for (size_t i = 0; i < r->all[0].n; i++)
    if (wvbi_traffic_snapshot_push(&c->cur, &r->all[0].v[i])) { rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory"); goto fail; }
  c->next = 1;
  if ((rc = wvbi_traffic_snapshot_index(c, &c->cur, &c->prev, err))) goto fail;
  c->prev.t = c->cur.t;
  out->ops = &wvbi_traffic_sumo_src_ops;
  out->state = c;
  return WVBI_OK;
fail:
  wvbi_traffic_sumo_src_free(c);
  return rc;
}

/* ---- the lanes the vehicles drive on ---------------------------------------- */

static int add_unique(double *e, size_t cap, size_t *n, double v, const char *what, wvbi_error *err) {
  for (size_t i = 0; i < *n; i++)
    if (e[i] == v) return WVBI_OK;
  if (*n == cap) return wvbi_error_set(err, WVBI_EINPUT, "%s: more than %zu lane positions", what, cap);
  e[(*n)++] = v;
  return WVBI_OK;
}

/* The road lanes in a canonical order (the order of the surface's lines):
 * those on the scenario's deck lanes in its order, then the others. */
static int canonical(const wvbi_scenario *s, const double *road, size_t n_road, double *e, size_t cap, size_t *n,
                     const char *what, wvbi_error *err) {
  int rc = WVBI_OK;
  for (size_t l = 0; l < s->deck.n_lanes && !rc; l++)
    for (size_t i = 0; i < n_road && !rc; i++)
      if (fabs(road[i] - s->deck.lanes[l].e) < 1e-3) rc = add_unique(e, cap, n, road[i], what, err);
  for (size_t i = 0; i < n_road && !rc; i++) rc = add_unique(e, cap, n, road[i], what, err);
  return rc;
}

int wvbi_traffic_lanes(const wvbi_scenario *s, double *e, size_t cap, size_t *n, wvbi_error *err) {
  *n = 0;
  int rc = WVBI_OK;
  switch (s->traffic.kind) {
  case WVBI_TRAFFIC_SUMO: {
    wvbi_traffic_net net;
    wvbi_traffic_map *m = NULL;
    if ((rc = wvbi_traffic_net_load(s, &net, NULL, err))) return rc;
    rc = wvbi_traffic_map_build(s, &net, &m, err);
    wvbi_traffic_net_free(&net);
    if (!rc) rc = canonical(s, m->road_e, m->n_road_lanes, e, cap, n, s->path, err);
    wvbi_traffic_map_free(m);
    return rc;
  }
  case WVBI_TRAFFIC_REPLAY: {
    const wvbi_recording *r = NULL;
    if ((rc = wvbi_traffic_replay_get(s, s->traffic.replay, &r, err))) return rc;
    double road[WVBI_MAX_ROAD_LANES];
    size_t n_road = r->n_road_lanes;
    memcpy(road, r->road_e, sizeof road);
    if (!n_road) /* a recording that does not list them: the lanes its vehicles use */
      for (size_t a = 0; !rc && a < r->n_all; a++)
        for (size_t i = 0; !rc && i < r->all[a].n; i++) {
          size_t k = 0;
          while (k < n_road && road[k] != r->all[a].v[i].e) k++;
          if (k < n_road) continue;
          if (k == WVBI_MAX_ROAD_LANES) rc = wvbi_error_set(err, WVBI_EINPUT, "%s: more than %d lane positions", s->traffic.replay, WVBI_MAX_ROAD_LANES);
          else road[n_road++] = r->all[a].v[i].e;
        }
    if (!rc) rc = canonical(s, road, n_road, e, cap, n, s->traffic.replay, err);
    wvbi_traffic_recording_release(r);
    return rc;
  }
  default:
    for (size_t l = 0; l < s->deck.n_lanes && !rc; l++) rc = add_unique(e, cap, n, s->deck.lanes[l].e, s->path, err);
    return rc;
  }
}
