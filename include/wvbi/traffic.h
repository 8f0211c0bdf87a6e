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

typedef struct wvbi_traffic_vehicle {
  long id;
  char name[64];      /* the source's id (SUMO id), or empty */
  const char *model;  /* vehicle model: a built-in name or a file (the scenario's string) */
  char vclass[16];    /* e.g. truck, passenger, bus */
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
WVBI_API int wvbi_traffic_convoy_create(const wvbi_scenario *s, double speed_kmh, wvbi_traffic_source *out, wvbi_error *err);
WVBI_API void wvbi_traffic_source_free(wvbi_traffic_source *src);

/* SUMO traffic over the bridge network (sumo-net/): live through libsumo (or
 * libtraci when traffic.sumo_port > 0), positions and speeds interpolated
 * linearly within a SUMO step. U is the mean wind speed (operator policy).
 * SUMO_HOME should point at SUMO's data (its XML schemas): the caller sets it. */
WVBI_API int wvbi_traffic_sumo_create(const wvbi_scenario *s, double U, wvbi_traffic_source *out, wvbi_error *err);
/* Runs the scenario's SUMO traffic at mean wind speed U through to its end and
 * records every SUMO step in csv (written atomically), for
 * wvbi_traffic_replay_create; report: what SUMO did (may be NULL). */
WVBI_API int wvbi_traffic_record(const wvbi_scenario *s, double U, const char *csv, char *report, size_t n,
                                 wvbi_error *err);
/* Replays a recorded file: the same vehicles and interpolation as live. */
WVBI_API int wvbi_traffic_replay_create(const wvbi_scenario *s, const char *csv, wvbi_traffic_source *out, wvbi_error *err);

/* Deck x [m] of a SUMO lane position on one of the network's edges, and the
 * direction of travel; returns 0, or -1 for an edge of no interest. */
WVBI_API int wvbi_traffic_sumo_position(const wvbi_scenario *s, const char *edge, double lane_pos, double *x, int *dir);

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
