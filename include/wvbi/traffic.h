/* wvbi traffic: traffic sources behind one interface (convoy, SUMO live
 * through libsumo or libtraci, replay of a recording) and the run loop that
 * feeds them to the engine. Per step a source reports the vehicles on the road
 * with their id, model, lane, direction, position and speed. */
#ifndef WVBI_TRAFFIC_H
#define WVBI_TRAFFIC_H

#include <stddef.h>

#include "wvbi/core.h"
#include "wvbi/engine.h"
#include "wvbi/scenario.h"
#include "wvbi/vehicle.h"

/* Its strings (any length) are the source's, valid until the source is freed. */
typedef struct wvbi_traffic_vehicle {
  long id;
  const char *name;   /* the source's id (SUMO id), or NULL */
  const char *model;  /* vehicle model: a built-in name or a file (the scenario's string) */
  const char *vclass; /* e.g. truck, passenger, bus */
  int direction;      /* +1 towards +x, -1 towards -x */
  int lane;           /* lane index in its direction (0 = kerb side) */
  double e;           /* lane centre eccentricity [m] */
  double x;           /* centroid [m] */
  double speed;       /* [m/s] */
} wvbi_traffic_vehicle;

/* A source: a const table of functions with private state. */
typedef struct wvbi_traffic_ops {
  const char *name;
  /* Vehicles on the road at time t (at most cap written to out). Returns the
   * count, or a negative status. */
  long (*at)(void *state, double t, wvbi_traffic_vehicle *out, size_t cap, wvbi_error *err);
  /* Time after which the source has no more vehicles [s]. */
  double (*end_time)(const void *state);
  /* Most vehicles it can report at once. */
  size_t (*max_vehicles)(const void *state);
  /* 1 when vehicle id left before the end of the road (removed, teleported). May be NULL. */
  int (*was_removed)(void *state, long id);
  /* What the source has to say at the end (vehicles served, travel time...). May be NULL. */
  void (*report)(void *state, char *buf, size_t n);
  void (*free)(void *state);
} wvbi_traffic_ops;

typedef struct wvbi_traffic_source {
  const wvbi_traffic_ops *ops;
  void *state;
} wvbi_traffic_source;

/* A convoy of N vehicles of one model at constant spacing and speed on one
 * lane: vehicle k (id k+1) enters the upstream platform end of its direction
 * at t = k spacing / V and leaves at the far end of the downstream platform. */
WVBI_API int wvbi_traffic_convoy_create(const wvbi_scenario *s, double speed_kmh, wvbi_traffic_source *out,
                                        wvbi_error *err);
WVBI_API void wvbi_traffic_source_free(wvbi_traffic_source *src);

/* SUMO traffic of traffic.sumocfg, mapped onto bridge.axis (src/traffic/map.c): live through libsumo (or
 * libtraci when traffic.sumo_port > 0), positions and speeds interpolated
 * linearly within a SUMO step. U is the mean wind speed (operator policy).
 * SUMO_HOME should point at SUMO's data (its XML schemas): the caller sets it. */
WVBI_API int wvbi_traffic_sumo_create(const wvbi_scenario *s, double U, wvbi_traffic_source *out, wvbi_error *err);
/* Runs the scenario's SUMO traffic at mean wind speed U through to its end and
 * records every SUMO step in csv (written atomically), for
 * wvbi_traffic_replay_create; report: what SUMO did (may be NULL). */
WVBI_API int wvbi_traffic_record(const wvbi_scenario *s, double U, const char *csv, char *report, size_t n,
                                 wvbi_error *err);
/* What a live SUMO run needs, checked before it (wvbi check): SUMO starts on
 * the scenario's configuration (its options, network and first routes read). */
WVBI_API int wvbi_traffic_sumo_check(const wvbi_scenario *s, wvbi_error *err);
/* The key of the recording wvbi_traffic_record(s, U, ...) makes, written on
 * its first line ("# wvbi traffic record, key HEX"): a hash of everything it
 * depends on: the scenario file and the values a caller may set beside it
 * (seed, duration, step, the deck), the policy applied or not at U, the
 * counts file and its candidate routes, the sumocfg and every file SUMO says
 * it names (net-file, route-files, additional-files, gzipped or not), SUMO's
 * version, the recording format and the physics version. Starts libsumo. */
WVBI_API int wvbi_traffic_recording_key_make(const wvbi_scenario *s, double U, char hex[33], wvbi_error *err);
/* The key on a recording's first line: 0, or -1 when it has none (an older
 * recording, or not one of wvbi traffic record). */
WVBI_API int wvbi_traffic_recording_key_read(const char *csv, char hex[33]);

/* Replays a recorded file: the same vehicles and interpolation as live. The
 * file is parsed once per process: replays of the same bytes (in any thread)
 * share it, and so does the recording wvbi_traffic_record just wrote. */
WVBI_API int wvbi_traffic_replay_create(const wvbi_scenario *s, const char *csv, wvbi_traffic_source *out,
                                        wvbi_error *err);
/* Frees the parsed recordings no replay is using (they are otherwise kept
 * until the process ends): for a long-lived caller done with a scenario. */
WVBI_API void wvbi_traffic_recording_cache_clear(void);

/* ---- the bridge in the SUMO network (src/traffic/map.c) ----
 * The scenario's bridge.axis declares where the deck lies in the network;
 * every SUMO lane and vehicle is mapped onto it from SUMO's own geometry. */

/* A lane of the network with its shape, as SUMO gives it. */
typedef struct wvbi_traffic_net_lane {
  char *id;   /* (owned; any length) */
  char *edge; /* (owned) */
  int index;  /* SUMO lane index on its edge (0 = kerb side) */
  double width, length;
  size_t n;    /* shape points */
  double *xyz; /* x, y, z of each point [m] (owned) */
  char *next;  /* the edges its links lead to, separated by spaces (owned; "" for none) */
} wvbi_traffic_net_lane;

typedef struct wvbi_traffic_net {
  size_t n_lanes, cap_lanes;
  wvbi_traffic_net_lane *lanes;
  char net_file[4096]; /* SUMO's net-file (wvbi_traffic_net_load), or empty */
} wvbi_traffic_net;

/* Adds a lane (copies the shape and next, which may be NULL): the lane index
 * is the id's suffix. */
WVBI_API int wvbi_traffic_net_add_lane(wvbi_traffic_net *net, const char *id, const char *edge, double width,
                                       double length, const double *xyz, size_t n, const char *next);
WVBI_API void wvbi_traffic_net_free(wvbi_traffic_net *net);
/* Starts SUMO on the scenario's traffic.sumocfg (libsumo), reads every lane
 * and closes it. types: when not NULL, also the ids of SUMO's vehicle types,
 * one per line (caller frees). */
WVBI_API int wvbi_traffic_net_load(const wvbi_scenario *s, wvbi_traffic_net *net, char **types, wvbi_error *err);

typedef struct wvbi_traffic_segment {
  double ux, uy, len; /* unit direction, length in the network [m] */
  double scale;       /* dx / network metre (the deck's arc length scaled to the deck length) */
  int ref_end;        /* measured from its end (the upstream platform, from A1) */
} wvbi_traffic_segment;

/* The road: upstream platform, deck axis A1 -> A2, downstream platform. */
typedef struct wvbi_traffic_road {
  size_t n;       /* points */
  double (*p)[2]; /* network x, y [m] */
  double *x;      /* deck x of each point [m] */
  wvbi_traffic_segment *seg;
  size_t i_a1, i_a2;             /* the abutments' points */
  double x_start, x_end, length; /* -platform_upstream, L + platform_downstream, L */
  double axis_length;            /* A1 -> A2 along the axis in the network [m] */
  double half_width;             /* half the deck width: farther is off the road [m] */
  int has_z;
  double z, z_tolerance;
} wvbi_traffic_road;

/* Deck x, offset e (+y: left of A1 -> A2) and the road's direction at the
 * nearest point of the road to (px, py). */
WVBI_API void wvbi_traffic_road_project(const wvbi_traffic_road *r, double px, double py, double *x, double *e,
                                        double *ux, double *uy);

/* A SUMO lane on the road. */
typedef struct wvbi_traffic_lane {
  char *id, *edge;        /* (owned by the map; any length) */
  int index;              /* SUMO lane index */
  int direction;          /* +1 towards A2, -1 towards A1, 0: no length along the road */
  int internal;           /* a junction's internal lane */
  int on_deck;            /* some of it on the deck */
  int deck_member;        /* may carry vehicles on the deck (a listed edge or a junction's; any when none is listed) */
  int parallel;           /* its offset varies by at most 0.5 m along the road */
  int road_lane;          /* its road lane (wheel lines), -1 when not parallel */
  double x0, x1;          /* x range on the road [m] */
  double e, e_min, e_max; /* mean, least and largest offset from the axis on the road [m] */
  double width;           /* [m] */
  double mapped_length;   /* of it on the road [m] */
  double oblique_length;  /* of that, more than 30 degrees off the axis [m] */
} wvbi_traffic_lane;

typedef struct wvbi_traffic_map_edge {
  const char *id;  /* its lanes' edge */
  size_t first, n; /* its lanes in wvbi_traffic_map.lanes */
  int internal, on_deck;
  int direction; /* of its lanes */
  double at;     /* where it starts in its direction: x (towards A2) or -x */
} wvbi_traffic_map_edge;

#define WVBI_MAX_ROAD_LANES 32

typedef struct wvbi_traffic_map {
  wvbi_traffic_road road;
  size_t n_lanes;
  wvbi_traffic_lane *lanes; /* the lanes on the road, by edge and index */
  size_t n_edges;
  wvbi_traffic_map_edge *edges;
  size_t n_road_lanes;                /* road lanes: parallel lanes within 0.1 m share one */
  double road_e[WVBI_MAX_ROAD_LANES]; /* their eccentricities, ascending [m] */
} wvbi_traffic_map;

/* Maps the network onto the scenario's bridge.axis. Errors name the key and
 * the SUMO object: an edge that does not exist, an axis that misses the network. */
WVBI_API int wvbi_traffic_map_build(const wvbi_scenario *s, const wvbi_traffic_net *net, wvbi_traffic_map **out,
                                    wvbi_error *err);
WVBI_API void wvbi_traffic_map_free(wvbi_traffic_map *m);
/* The mapped lane with SUMO index `index` of edge `edge` (index in m->edges), or NULL. */
WVBI_API const wvbi_traffic_lane *wvbi_traffic_map_lane(const wvbi_traffic_map *m, size_t edge, int index);
/* Index of the road lane nearest eccentricity e. */
WVBI_API int wvbi_traffic_map_road_lane(const wvbi_traffic_map *m, double e);

/* A SUMO vehicle mapped onto the road. */
typedef struct wvbi_traffic_mapped {
  double x;     /* centroid [m] */
  double front; /* front bumper [m] */
  int direction, lane;
  double e;     /* eccentricity of its road lane [m] */
  double e_raw; /* its centroid's offset from the axis [m] */
} wvbi_traffic_mapped;

/* Maps a vehicle on lane `lane` of mapped edge `edge` from its front bumper
 * (getPosition3D), heading (getAngle) and length. Returns 1 when it is on the
 * road (centroid past the start, front before the end, within the deck's
 * width and level), else 0. */
WVBI_API int wvbi_traffic_map_vehicle(const wvbi_traffic_map *m, size_t edge, int lane, const double xyz[3],
                                      double angle_deg, double length, wvbi_traffic_mapped *out);

/* The lane eccentricities the scenario's vehicles will drive on (the road
 * surface's wheel lines follow them): the deck lanes for a convoy, the road
 * lanes of the mapped network for SUMO, those of the recording for a replay. */
WVBI_API int wvbi_traffic_lanes(const wvbi_scenario *s, double *e, size_t cap, size_t *n, wvbi_error *err);

/* ---- demand from counts (src/traffic/demand.c) ---- */

typedef struct wvbi_traffic_count {
  int hour;      /* 0..23 */
  int direction; /* +1 forward (towards A2), -1 backward */
  char *cls;     /* a SUMO vehicle type id (owned; any length) */
  long vehicles; /* counted in that hour */
  size_t line;   /* in the file */
} wvbi_traffic_count;

typedef struct wvbi_traffic_counts {
  size_t n;
  wvbi_traffic_count *rows; /* owned */
} wvbi_traffic_counts;

/* Reads a counts file (hour,direction,class,vehicles); errors name file:line. */
WVBI_API int wvbi_traffic_counts_read(const char *csv, wvbi_traffic_counts *out, wvbi_error *err);
/* What a demand from the scenario's counts needs, checked as the demand
 * checks it (wvbi check): the counts file read, its classes vehicle types of
 * the SUMO configuration, counts in its hour. Starts libsumo. */
WVBI_API int wvbi_traffic_counts_check(const wvbi_scenario *s, wvbi_error *err);
WVBI_API void wvbi_traffic_counts_free(wvbi_traffic_counts *c);
/* Builds the SUMO demand of the scenario's traffic.counts hour in folder dir
 * (which must exist) with SUMO's findAllRoutes.py (candidates, unless
 * counts.routes) and routeSampler.py once per class; routes: the route files
 * written, comma separated. Errors name the key: a class without a SUMO
 * vehicle type, an hour without counts, the deck's edges not given. */
WVBI_API int wvbi_traffic_demand_build(const wvbi_scenario *s, const char *dir, char *routes, size_t n_routes,
                                       char *report, size_t n_report, wvbi_error *err);
/* Removes a folder of demand files (not its subfolders). */
WVBI_API void wvbi_traffic_demand_remove(const char *dir);

/* Called by wvbi_traffic_run: when a vehicle enters, after every step, and
 * when a vehicle leaves (removed = 1 when the source lost it before the end
 * of the road, e.g. SUMO teleported it). Any may be NULL; non-zero stops. */
typedef struct wvbi_traffic_observer {
  void *ctx;
  int (*on_enter)(void *ctx, const wvbi_engine *e, long slot, const wvbi_traffic_vehicle *tv);
  int (*on_step)(void *ctx, const wvbi_engine *e);
  int (*on_exit)(void *ctx, const wvbi_engine *e, long slot, int removed);
} wvbi_traffic_observer;

/* Steps the engine from its current time until t_end (or the source's end),
 * syncing the vehicles with the source before every step; models are looked up
 * (and loaded) in reg by the names the source reports. */
WVBI_API int wvbi_traffic_run(wvbi_engine *e, const wvbi_traffic_source *src, wvbi_vehicle_registry *reg, double t_end,
                              const wvbi_traffic_observer *obs, size_t n_obs, wvbi_error *err);

#endif
