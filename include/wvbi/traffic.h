/* wvbi traffic: traffic sources behind one interface (convoy here; SUMO live
 * and replay later). Per step a source reports the vehicles on the road with
 * their id, model, lane, direction, position and speed. */
#ifndef WVBI_TRAFFIC_H
#define WVBI_TRAFFIC_H

#include <stddef.h>

#include "wvbi/core.h"
#include "wvbi/scenario.h"

typedef struct wvbi_traffic_vehicle {
  long id;
  char model[32];     /* vehicle model name (data/vehicles/<model>.yaml) */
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
  void (*free)(void *state);
} wvbi_traffic_ops;

typedef struct wvbi_traffic_source {
  const wvbi_traffic_ops *ops;
  void *state;
} wvbi_traffic_source;

/* A convoy of N vehicles of one model at constant spacing and speed on one
 * lane: vehicle k (id k+1) enters the upstream platform end of its direction
 * at t = k spacing / V and leaves at the far end of the downstream platform. */
int wvbi_traffic_convoy_create(const wvbi_scenario *s, double speed_kmh, wvbi_traffic_source *out, wvbi_error *err);
void wvbi_traffic_source_free(wvbi_traffic_source *src);

#endif
