/* Recordings read (docs/formats.md, "Recorded traffic"): the rows of a
 * recorded file checked against the scenario's road (file:line, what was
 * expected) into the snapshots a replay steps through, parsed once per
 * process for every replay of the same bytes (recording.c), and the replay
 * source made of them. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "traffic/sumo_impl.h"
#include "wvbi/io.h"

const char *const wvbi_traffic_record_cols[N_COLS] = {"t_s", "id",  "type",     "vclass",   "direction", "lane",
                                                      "x_m", "e_m", "speed_ms", "length_m", "lat_m"};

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
    return wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: column '%s': expected a decimal number, found '%s'", b->csv,
                          row->line, wvbi_traffic_record_cols[k], s);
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
    return wvbi_error_set(err, WVBI_EINPUT,
                          "%s:%zu: e_m: expected an eccentricity within half the deck width, found %s", b->csv,
                          row->line, row->f[7]);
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
      return wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: %s: expected %s, found %s", b->csv, row->line,
                            wvbi_traffic_record_cols[4 + q], expect[q], row->f[4 + q]);
  if (r->n_road_lanes) {
    size_t q = 0;
    while (q < r->n_road_lanes && fabs(r->road_e[q] - d[3]) >= 1e-3) q++;
    if (q == r->n_road_lanes)
      return wvbi_error_set(
          err, WVBI_EINPUT,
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
    return wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: t_s: expected a SUMO time in [-1e+06, 1e+06] s, found %s", b->csv,
                          row->line, row->f[0]);
  if (r->n_all && tt < r->all[r->n_all - 1].t)
    return wvbi_error_set(
        err, WVBI_EINPUT,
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
    return wvbi_error_set(err, WVBI_EINPUT,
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
        b->failed =
            wvbi_error_set(b->err, WVBI_EINPUT, "%s:%zu: expected the columns of wvbi traffic record (missing %s)",
                           b->csv, line, wvbi_traffic_record_cols[k]);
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
  if (!buf)
    rc = err && err->status ? err->status : WVBI_EINPUT;
  else
    rc = replay_parse(s, csv, buf, len, &parsed, err);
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
    if (wvbi_traffic_snapshot_push(&c->cur, &r->all[0].v[i])) {
      rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
      goto fail;
    }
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
