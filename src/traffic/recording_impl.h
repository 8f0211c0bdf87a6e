/* Private to the traffic module: the snapshots of SUMO traffic (live.c) and
 * recordings parsed once per process, shared by every replay of the same
 * bytes (recording.c; docs/design.md, "Recordings parsed once per process"). */
#ifndef WVBI_TRAFFIC_RECORDING_IMPL_H
#define WVBI_TRAFFIC_RECORDING_IMPL_H

#include <stddef.h>
#include <stdint.h>

#include "wvbi/traffic.h"

typedef struct snap_vehicle {
  long id;  /* known id (1-based) */
  int prev; /* index in the previous snapshot, -1 when new */
  int dir, lane;
  double x, front, e, speed, length, lat;
} snap_vehicle;

typedef struct snapshot {
  double t;
  size_t n, cap;
  snap_vehicle *v;
} snapshot;

/* Names of any length (vehicle ids, types, classes), copied once into
 * blocks that never move: the vehicles keep pointers to them for their
 * whole run (names.c). */
typedef struct name_block name_block;
typedef struct name_pool {
  name_block *head;
  size_t bytes;
} name_pool;
/* A copy of s in the pool, or NULL when out of memory. */
const char *wvbi_traffic_names_add(name_pool *p, const char *s);
void wvbi_traffic_names_free(name_pool *p);

typedef struct known {
  const char *name;          /* in a name pool: the recording's, or the live source's */
  const char *type, *vclass; /* NULL until its first row (replay) or step (live) */
  long id;
  char *model; /* "<model>[@<variant>]" (owned); NULL until mapped */
  double first, last;
  int removed, done, turned_away;
  long seen;    /* serial of the last snapshot it was in */
  int pos;      /* its index there */
  int replayed; /* replay: read before; its last row's time, x and speed follow */
  double last_t, last_x, last_v;
} known;

/* A recording as read: immutable once in the cache, read by any number of
 * replays (threads) at once. */
typedef struct wvbi_recording {
  snapshot *all; /* the SUMO steps in time order */
  size_t n_all;
  known *ids;          /* the vehicles in the order of the file (id k + 1), as a replay starts them: */
  size_t n_ids;        /* names, type and vClass; nothing mapped or seen */
  name_pool names;     /* of ids */
  size_t n_road_lanes; /* the road's lanes (rows with id "lane"), 0 when the file lists none */
  double road_e[WVBI_MAX_ROAD_LANES];
  size_t bytes; /* of memory held */
} wvbi_recording;

/* What a parsed recording depends on: the file's bytes (a 2 x 64-bit hash
 * and the length) and the scenario's road that its rows are checked against. */
typedef struct wvbi_recording_key {
  uint64_t h[2];
  size_t len;
  double half_width, x0, x1;
} wvbi_recording_key;

void wvbi_traffic_recording_key(const char *buf, size_t len, double half_width, double x0, double x1,
                                wvbi_recording_key *k);
/* The same from the bytes' digest (wvbi_core_digest) and length. */
void wvbi_traffic_recording_key_of(const uint64_t h[2], size_t len, double half_width, double x0, double x1,
                                   wvbi_recording_key *k);
/* The cached recording of k, with a reference for the caller; NULL when it is
 * not cached: the caller then parses it and must pass the result (or NULL
 * when the parse failed) to wvbi_traffic_recording_loaded. Callers asking for
 * the same key meanwhile wait for it. */
const wvbi_recording *wvbi_traffic_recording_acquire(const wvbi_recording_key *k);
/* Ends a load that acquire handed out: r (owned by the cache from now on,
 * with a reference for the caller) or NULL when the parse failed. Returns r. */
const wvbi_recording *wvbi_traffic_recording_loaded(const wvbi_recording_key *k, wvbi_recording *r);
/* A recording parsed from the values written to the file of key k (by
 * wvbi_traffic_record): cached without a reference, freed when k is already
 * cached or being loaded. */
void wvbi_traffic_recording_offer(const wvbi_recording_key *k, wvbi_recording *r);
void wvbi_traffic_recording_release(const wvbi_recording *r);
/* The cached recordings, their memory, and the parses acquire handed out since the process started. */
void wvbi_traffic_recording_cache_info(size_t *entries, size_t *bytes, size_t *loads);
void wvbi_traffic_recording_free(wvbi_recording *r);

#endif
