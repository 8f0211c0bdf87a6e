/* Private to the traffic module: the SUMO source (sumo_src), live (live.c)
 * or replayed (replay.c), with what its files share: the vehicles by name
 * (ids.c), the rows of a recording (docs/formats.md, "Recorded traffic") and
 * SUMO started on the scenario's configuration (network.c). */
#ifndef WVBI_TRAFFIC_SUMO_IMPL_H
#define WVBI_TRAFFIC_SUMO_IMPL_H

#include <stddef.h>

#include "traffic/recording_impl.h"
#include "traffic/sumo_shim.h"
#include "wvbi/io.h"
#include "wvbi/traffic.h"
#include "wvbi/vehicle.h"

/* The vehicles seen so far, by name: open addressing on the names gives the known id or 0. */
typedef struct id_table {
  known *v; /* v[id - 1] */
  size_t n, cap;
  long *hash;
  size_t hash_cap;
  name_pool *names; /* where the names of new vehicles are copied */
} id_table;

/* The vehicle of that name, or NULL when it is not known (create: a new
 * one, its name copied, with the next id; NULL when out of memory). */
known *wvbi_traffic_ids_lookup(id_table *t, const char *name, int create);

/* ---- recordings (docs/formats.md, "Recorded traffic") ---------------------- */

/* its first line: "# " KEY_PREFIX and the key's 32 hex digits */
#define KEY_PREFIX "wvbi traffic record, key "

#define N_COLS 11
/* the columns of a recording, in their order (replay.c) */
extern const char *const wvbi_traffic_record_cols[N_COLS];

/* One row of a recording: its fields in the order of wvbi_traffic_record_cols,
 * as the file gives them back, and from the recorder the numbers it wrote
 * (by column; NULL: parsed from the fields). */
typedef struct replay_row {
  size_t line;
  const char *f[N_COLS];
  const double *num;
} replay_row;

typedef struct replay_build replay_build;

/* A recording read row by row into r, with what the checks of its rows follow. */
struct replay_build {
  const char *csv;     /* the file, for the messages */
  double half, x0, x1; /* the scenario's road (replay_bounds) */
  wvbi_recording *r;
  size_t cap_all;
  id_table ids;    /* r's vehicles while they are read, by name */
  long serial;     /* of the last snapshot */
  long ci[N_COLS]; /* scan: the file's column of each of wvbi_traffic_record_cols */
  int have_header;
  int failed; /* the status of the first error in a row (in *err): no more rows */
  wvbi_error *err;
  /* scan: the last text of each number column and its value (a step's rows share t_s, most rows
     lat_m, many direction, lane, e_m and length_m: one strtod each saved) */
  char memo[N_COLS][24];
  double memo_v[N_COLS];
};

typedef struct sumo_src {
  const wvbi_scenario *s;
  const wvbi_sumo_api *api; /* NULL when replaying */
  int started;
  wvbi_traffic_map *map;           /* live */
  wvbi_csv_writer *rec;            /* recording (wvbi_traffic_record) */
  replay_build *build;             /* recording: the rows written, read as a replay reads them */
  size_t build_line;               /* the line of the file they are on */
  const wvbi_recording *recording; /* replay: shared, read only (recording.c) */
  size_t next;                     /* replay: the next of its snapshots */
  snapshot prev, cur;
  long serial; /* of cur */
  double t_end;
  double t0; /* live: SUMO's time at the analysis's 0 (its begin + traffic.warmup_s) */
  size_t max_veh;
  id_table ids; /* live: as SUMO's vehicles appear; replay: a copy of the recording's */
  int closing;  /* the policy turns classes away */
  wvbi_sumo_state *buf;
  wvbi_vehicle_registry *reg; /* the mapped models, for their variants */
  name_pool pool;             /* live: the names of its vehicles */
  struct {
    const char *id, *type, *vclass;
  } * names; /* of the live snapshot's new vehicles (the shim's) */
  size_t cap_names;
  char demand_dir[4200]; /* the counts' demand, removed with the source */
  char demand_report[512];
  double sumo_seconds; /* time spent in SUMO */
  double map_seconds;  /* time spent mapping vehicles onto the road */
  double deck_sum;     /* vehicles on the deck, summed over snapshots */
  size_t deck_max, n_snaps;
} sumo_src;

/* ---- recordings read (replay.c) ---- */

int wvbi_traffic_replay_key(const wvbi_scenario *s, const char *csv, const char *buf, size_t len,
                            wvbi_recording_key *key, wvbi_error *err);
replay_build *wvbi_traffic_replay_build_new(const wvbi_scenario *s, const char *csv, wvbi_error *err);
void wvbi_traffic_replay_build_free(replay_build *b);
int wvbi_traffic_replay_row_add(replay_build *b, const replay_row *row, wvbi_error *err);
wvbi_recording *wvbi_traffic_replay_build_finish(replay_build *b, wvbi_error *err);
int wvbi_traffic_replay_get(const wvbi_scenario *s, const char *csv, const wvbi_recording **out, wvbi_error *err);

/* ---- the source (live.c) ---- */

int wvbi_traffic_snapshot_push(snapshot *s, const snap_vehicle *v);
int wvbi_traffic_snapshot_index(sumo_src *c, snapshot *cur, const snapshot *prev, wvbi_error *err);
sumo_src *wvbi_traffic_sumo_src_new(const wvbi_scenario *s);
void wvbi_traffic_sumo_src_free(void *state);
extern const wvbi_traffic_ops wvbi_traffic_sumo_src_ops;

/* ---- SUMO started (network.c) ---- */

#ifdef WVBI_SUMO
int wvbi_traffic_net_read(const wvbi_sumo_api *api, wvbi_traffic_net *net, wvbi_error *err);
int wvbi_traffic_sumo_start(const wvbi_scenario *s, const wvbi_sumo_api *api, const char *routes, int all_routes,
                            wvbi_error *err);
int wvbi_traffic_recording_key_of_session(const wvbi_scenario *s, double U, const wvbi_sumo_api *api, char hex[33],
                                          wvbi_error *err);
#endif

#endif
