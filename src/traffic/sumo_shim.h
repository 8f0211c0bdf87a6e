/* The extern "C" face of the SUMO shim (sumo_shim.cpp), compiled twice: against
 * libsumo (the table wvbi_traffic_shim_libsumo) and against libtraci
 * (wvbi_traffic_shim_libtraci), which attaches to a running sumo or sumo-gui
 * over TraCI; both are a wvbi_sumo_api. Private to the traffic module. */
#ifndef WVBI_SUMO_SHIM_H
#define WVBI_SUMO_SHIM_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A vehicle as SUMO reports it. Its strings (any length) are the shim's,
 * valid until the simulation closes. */
typedef struct wvbi_sumo_state {
  const char *id;
  const char *type;
  const char *vclass;
  int lane;      /* lane index on its edge */
  double speed;  /* [m/s] */
  double lat;    /* lateral offset from the lane centre [m] (0 unless the sublane model) */
  double length; /* [m] */
  double xyz[3]; /* front bumper in the network's coordinates (getPosition3D) [m] */
  double angle;  /* heading, degrees clockwise from north (getAngle) */
} wvbi_sumo_state;

/* One lane of the network with its shape and the edges its links lead to,
 * separated by spaces (called once per lane by lanes()). */
typedef void (*wvbi_sumo_lane_fn)(void *ctx, const char *id, const char *edge, double width, double length,
                                  const double *xyz, int n_points, const char *next_edges);

/* A backend: libsumo in process or libtraci over a port. All return 0 on
 * success, -1 with a message in err. */
typedef struct wvbi_sumo_api {
  const char *name;
  int (*start)(const char *const *argv, int argc, int port, char *err, size_t n);
  int (*step_to)(double t, char *err, size_t n);
  double (*time)(void);
  double (*delta)(void);
  /* vehicles on an edge (getLastStepVehicleIDs: exact membership) */
  int (*edge_vehicles)(const char *edge, wvbi_sumo_state *out, int cap, char *err, size_t n);
  int (*set_edge_speed)(const char *edge, double v, char *err, size_t n);
  /* a vehicle's front bumper and heading (bench_traffic: the cost of one query against all) */
  int (*pose)(const char *id, double xyz[3], double *angle, char *err, size_t n);
  /* every lane of the network, internal ones included */
  int (*lanes)(wvbi_sumo_lane_fn fn, void *ctx, char *err, size_t n);
  /* the value of one of SUMO's options (e.g. net-file) */
  int (*option)(const char *name, char *out, size_t n_out, char *err, size_t n);
  /* ids of the vehicle types SUMO knows */
  int (*vtypes)(void (*fn)(void *ctx, const char *id), void *ctx, char *err, size_t n);
  int (*remove)(const char *id, char *err, size_t n);
  void (*close)(void);
  /* SUMO's version, e.g. "SUMO 1.15.0" */
  int (*version)(char *out, size_t n_out, char *err, size_t n);
} wvbi_sumo_api;

extern const wvbi_sumo_api wvbi_traffic_shim_libsumo;
extern const wvbi_sumo_api wvbi_traffic_shim_libtraci;

/* A session (session.c): one simulation per process, whichever backend,
 * held from start to close; a second caller waits for the first to close.
 * Every other call of a backend is made between the two. start returns as
 * api->start does (a failed start holds nothing); close ends what start
 * began. */
int wvbi_traffic_session_start(const wvbi_sumo_api *api, const char *const *argv, int argc, int port, char *err,
                               size_t n);
void wvbi_traffic_session_close(const wvbi_sumo_api *api);

#ifdef __cplusplus
}
#endif

#endif
