/* wvbi engine: the coupled wind-vehicle-bridge system (paper Eq. 5) solved
 * with Newmark-beta. The bridge is modal; each vehicle is coupled to it only
 * through its wheel contacts, and the two are solved by a partitioned
 * (Gauss-Seidel) iteration per step whose cost is linear in the number of
 * vehicles (docs/design.md, "Coupled solve"). The contacts are unilateral: a
 * tyre whose vertical force would be tensile leaves the road and carries no
 * force until its wheel meets the road again (docs/model.md, "Wheel
 * contact"). No allocation in the step loop. */
#ifndef WVBI_ENGINE_H
#define WVBI_ENGINE_H

#include <stddef.h>

#include "wvbi/aero.h"
#include "wvbi/bridge.h"
#include "wvbi/core.h"
#include "wvbi/pavement.h"
#include "wvbi/vehicle.h"
#include "wvbi/wind.h"

typedef struct wvbi_engine_config {
  const wvbi_modes *modes;    /* NULL: rigid ground everywhere. */
  const wvbi_deck_aero *aero; /* Deck wind forces (NULL: none). */
  const float *buffeting;     /* n_modes x buffeting_steps modal buffeting forces (NULL: none). */
  size_t buffeting_steps;
  const wvbi_wind_record *wind;          /* Wind on the vehicles (NULL: still air; a moving vehicle still
                                            feels the air of its own motion). */
  const wvbi_surface *surface;           /* Road surface (NULL: flat). */
  const wvbi_surface_spec *surface_spec; /* Its lines (for the wheel lines of each vehicle). */
  double dt;                             /* [s]. Default: 0.01. */
  double beta, gamma;                    /* Newmark. Default: 0.25, 0.5. */
  double rho;                            /* Air density [kg/m^3]. Default: 1.25. */
  size_t max_vehicles;                   /* Slots. Default: 64. */
  double tol;                            /* Coupling iteration tolerance: the a-posteriori estimate of the error
                                            of the bridge's modal state, |q - q*|_inf / |q|_inf, at each step's end
                                            (docs/model.md, "Coupled system (Eq. 5) and time integration"). Default: 1e-10. */
  double lane_change_s;                  /* A lane change moves the wheels across over this time [s]. Default: 3. */
  int max_iter;                          /* Default: 20. */
} wvbi_engine_config;

#define WVBI_ENGINE_TOL 1e-10   /* default tol */
#define WVBI_ENGINE_MAX_ITER 20 /* default max_iter */

/* A vehicle in the engine and what the observers read after each step. */
typedef struct wvbi_engine_vehicle {
  int active;
  long id;
  const wvbi_vehicle_model *model;
  int dir;     /* +1 towards +x, -1 towards -x */
  double e;    /* lane centre eccentricity [m] */
  double x, V; /* centroid position [m] and speed [m/s] at the current time */
  double q[WVBI_VEHICLE_MAX_DOF], qd[WVBI_VEHICLE_MAX_DOF], qdd[WVBI_VEHICLE_MAX_DOF]; /* from static equilibrium */
  double Fz[WVBI_VEHICLE_MAX_CONTACTS];   /* vertical contact force, compression > 0, never < 0 [N] */
  double Fy[WVBI_VEHICLE_MAX_CONTACTS];   /* lateral contact force on the wheel, +y [N] (0 when lifted) */
  double road[WVBI_VEHICLE_MAX_CONTACTS]; /* road elevation under each wheel [m] */
  double side_force;                      /* wind side force on the body [N] */
  double a_centroid[2];                   /* lateral, vertical acceleration at the centroid [m/s^2] */
  double a_driver[2];                     /* ... at the driver's seat */
  unsigned lifted;                        /* bit c set: wheel c is off the road now (Fz = Fy = 0) */
  int lost_contact;                       /* 1: a wheel has left the road since the vehicle entered */
} wvbi_engine_vehicle;

typedef struct wvbi_engine wvbi_engine;

WVBI_API int wvbi_engine_create(const wvbi_engine_config *cfg, wvbi_engine **out, wvbi_error *err);
WVBI_API void wvbi_engine_free(wvbi_engine *e);

/* Starts at time t0 with the bridge at rest in its static equilibrium under the
 * mean wind (q0, qd0 NULL) or at the given modal state. */
WVBI_API int wvbi_engine_init(wvbi_engine *e, double t0, const double *q0, const double *qd0);

/* Adds a vehicle at x, driving at V in direction dir on the lane centred at e,
 * in static equilibrium under its weight and the wind at (x, t). Returns its
 * slot (>= 0) or a negative status. */
WVBI_API long wvbi_engine_add_vehicle(wvbi_engine *e, const wvbi_vehicle_model *m, long id, double lane_e, int dir,
                                      double x, double V, wvbi_error *err);
WVBI_API void wvbi_engine_remove_vehicle(wvbi_engine *e, long slot);
/* Moves a vehicle to where it is at the end of the next step (traffic sync). */
WVBI_API void wvbi_engine_move_vehicle(wvbi_engine *e, long slot, double x, double V, double lane_e);

/* The deck acceleration beyond which an analysis stops as unstable
 * (wvbi_engine_step): 100 m/s^2, 10 g, at a node laterally or vertically,
 * or 10 rad/s^2 in torsion (100 m/s^2 at 10 m from the axis). */
#define WVBI_ENGINE_MAX_DECK_ACC 100.0

/* One step t -> t + dt: forces, coupled solve, observers' values. */
WVBI_API int wvbi_engine_step(wvbi_engine *e, wvbi_error *err);

WVBI_API double wvbi_engine_time(const wvbi_engine *e);
WVBI_API double wvbi_engine_dt(const wvbi_engine *e); /* the time step [s] */
WVBI_API size_t wvbi_engine_capacity(const wvbi_engine *e);
WVBI_API const wvbi_engine_vehicle *wvbi_engine_vehicle_at(const wvbi_engine *e, long slot);
/* Bridge modal state (n_modes each). */
WVBI_API const double *wvbi_engine_bridge_q(const wvbi_engine *e);
WVBI_API const double *wvbi_engine_bridge_qd(const wvbi_engine *e);
WVBI_API const double *wvbi_engine_bridge_qdd(const wvbi_engine *e);
/* Iterations of the coupled solve in the last step. */
WVBI_API int wvbi_engine_last_iterations(const wvbi_engine *e);
/* 1 when the last step's final iteration settled (changed the bridge state by
 * at most tol |q|): the vehicles on the deck kept its solves, the final pass
 * did not solve them again (docs/model.md, "Coupled system (Eq. 5) and time integration"). */
WVBI_API int wvbi_engine_last_settled(const wvbi_engine *e);
/* Steps whose coupling iteration stopped at max_iter with its error estimate
 * above tol, and (worst, may be NULL) the largest such estimate relative to
 * |q|_inf (INFINITY when the iteration did not contract). */
WVBI_API long wvbi_engine_unconverged_steps(const wvbi_engine *e, double *worst);

/* Deck displacement (p, h, alpha) and acceleration (lateral, vertical at
 * eccentricity ecc) at x from the modal state. */
WVBI_API void wvbi_engine_deck_response(const wvbi_engine *e, double x, double ecc, double out_disp[3],
                                        double out_acc[2], double *work);

#endif
