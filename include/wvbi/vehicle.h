/* wvbi vehicle: vehicle models behind one interface (paper Fig. 1b, Table 2,
 * Eq. 6-8). Every model is a linear spring-mass system whose wheels touch the
 * road through contacts (tyre springs and dampers); parameters come from files
 * in data/vehicles/ so users add vehicle types without code. */
#ifndef WVBI_VEHICLE_H
#define WVBI_VEHICLE_H

#include <stddef.h>
#include <stdint.h>

#include "wvbi/core.h"

#define WVBI_VEHICLE_MAX_DOF 16
#define WVBI_VEHICLE_MAX_CONTACTS 4
#define WVBI_G 9.81 /* gravity [m/s^2] */
#define WVBI_VEHICLE_MAX_VARIANTS 8

/* Aerodynamic coefficients of a vehicle against the incidence angle psi
 * (Eq. 6-8): table psi_deg,C_D,C_S,C_L,C_R,C_P,C_Y for psi in [0, 90] deg. */
typedef struct wvbi_vehicle_aero {
  size_t n;
  double psi_deg[64];
  double c[6][64]; /* C_D, C_S, C_L, C_R, C_P, C_Y */
} wvbi_vehicle_aero;

enum { WVBI_AERO_D = 0, WVBI_AERO_S, WVBI_AERO_L, WVBI_AERO_R, WVBI_AERO_P, WVBI_AERO_Y };

WVBI_API int wvbi_vehicle_aero_load(const char *csv, wvbi_vehicle_aero *a, wvbi_error *err);
/* Coefficients at psi (rad), linear in the table; psi beyond 90 deg mirrors. */
WVBI_API void wvbi_vehicle_aero_coefficients(const wvbi_vehicle_aero *a, double psi, double c[6]);

/* A wheel contact: where it is on the vehicle and how it touches the road. */
typedef struct wvbi_contact_def {
  double xi;       /* Ahead of the centroid along the driving direction [m]. */
  double eta;      /* Across, + towards leeward (+y) [m]. */
  int leeward;     /* 1 on the leeward wheel line, 0 windward. */
  int dof_z;       /* Wheel vertical DOF (-1: a force only). */
  double k_z, c_z; /* Tyre vertical stiffness [N/m] and damping [N s/m]. */
  int dof_y;       /* Wheel lateral DOF (-1: no lateral contact). */
  double k_y, c_y;
  double static_load; /* Vertical contact force at rest [N]. */
} wvbi_contact_def;

/* A model's name: a file name without .yaml (a file system's file names
 * have at most 255 bytes) and "@" and a variant's name (at most 15). */
#define WVBI_VEHICLE_NAME_MAX (255 + 1 + 15)

/* A variant of a vehicle file: a payload on the body and, for another body
 * type, another aerodynamic area (docs/vehicles.md, "Variants"). */
typedef struct wvbi_vehicle_variant {
  char name[16];
  double probability;     /* of a vehicle of this model being this variant */
  double payload;         /* [kg] on the body. Default: 0. */
  double payload_height;  /* its centroid above the body's centroid [m]. Default: 0. */
  double payload_size[3]; /* length, width, depth of the load as a uniform block [m] (its own inertia). Default: 0. */
  double area;            /* reference area A_v [m^2]; <= 0: the file's */
} wvbi_vehicle_variant;

/* A built vehicle model: matrices of the vehicle with its tyres held on a
 * rigid, fixed road (K includes the tyre springs), and its contacts. */
typedef struct wvbi_vehicle_model {
  char name[WVBI_VEHICLE_NAME_MAX + 1]; /* the file name without .yaml, and @variant */
  char file[4096];                      /* the vehicle file read */
  char aero_file[4096];                 /* its coefficient table ("" when none) */
  char topology[16];                    /* twelve-dof, quarter-car, moving-force */
  size_t n_dof;
  double M[WVBI_VEHICLE_MAX_DOF * WVBI_VEHICLE_MAX_DOF]; /* column-major n x n */
  double C[WVBI_VEHICLE_MAX_DOF * WVBI_VEHICLE_MAX_DOF];
  double K[WVBI_VEHICLE_MAX_DOF * WVBI_VEHICLE_MAX_DOF];
  size_t n_contacts;
  wvbi_contact_def contact[WVBI_VEHICLE_MAX_CONTACTS];
  double mass;         /* Total mass [kg]. */
  double half_track;   /* b [m] (0: one wheel line). */
  double wheel_radius; /* [m] informative: the disk filter takes pavement.wheel_radius_m. */
  double length;       /* Overall length [m]. */
  /* Body DOFs for wind loads and observers (-1 when absent). */
  int dof_y, dof_z, dof_roll, dof_pitch;
  double area;          /* Reference area A_v [m^2]. */
  double ref_height;    /* Reference length of the moment coefficients [m]. */
  double driver_ahead;  /* L_c [m]. */
  double driver_across; /* b_d [m], on the vehicle's right (left-hand traffic). */
  int has_aero;
  wvbi_vehicle_aero aero;
  size_t n_variants; /* the file's variants (each vehicle is one of them, drawn) */
  wvbi_vehicle_variant variants[WVBI_VEHICLE_MAX_VARIANTS];
  int variant;     /* the variant this model is built as (name "<file>@<variant>"), -1: none */
  double cg_shift; /* rise of the body's centroid by the payload [m] (the wind's roll moment is about it) */
} wvbi_vehicle_model;

/* Loads data/vehicles/<name>.yaml (or a path ending in .yaml) and builds it;
 * "<name>@<variant>" builds one of its variants. */
WVBI_API int wvbi_vehicle_model_load(const char *name_or_path, wvbi_vehicle_model *m, wvbi_error *err);

/* Undamped natural frequencies [Hz] of the vehicle on a rigid road, ascending. */
WVBI_API int wvbi_vehicle_frequencies(const wvbi_vehicle_model *m, double *f, wvbi_error *err);

/* Wind loads on the vehicle body (Eq. 6-8) as generalised forces (added to
 * out[n_dof]). u: wind along +y, v: along +x, at the vehicle; V: driving
 * speed [m/s]; dir: +1 or -1. Returns the side force [N]. */
WVBI_API double wvbi_vehicle_wind_load(const wvbi_vehicle_model *m, double rho, double u, double v, double V, int dir,
                                       double *out);
/* The same, the coefficient table's segment looked for first at *seg (that of
 * the last call: the incidence moves little between steps), updated. */
WVBI_API double wvbi_vehicle_wind_load_near(const wvbi_vehicle_model *m, double rho, double u, double v, double V,
                                            int dir, double *out, size_t *seg);

/* The variant of model m (built without one) a vehicle is: drawn from the
 * variants' probabilities by the uniform number u in [0, 1). */
WVBI_API int wvbi_vehicle_variant_pick(const wvbi_vehicle_model *m, double u);
/* The uniform number of vehicle `id` (the traffic source's id) for its
 * variant: keyed by (seed, id) only, so that a vehicle is the same variant in
 * every record, thread and replay. */
WVBI_API double wvbi_vehicle_variant_uniform(uint64_t seed, const char *id);

/* Vehicle models loaded once and looked up by name. */
#define WVBI_VEHICLE_MAX_MODELS 16
typedef struct wvbi_vehicle_registry {
  size_t n;
  wvbi_vehicle_model models[WVBI_VEHICLE_MAX_MODELS];
  char ref[WVBI_VEHICLE_MAX_MODELS][4096]; /* the name or file each was asked by */
} wvbi_vehicle_registry;

/* The model called name, loaded with wvbi_vehicle_model_load on first use. */
WVBI_API const wvbi_vehicle_model *wvbi_vehicle_registry_get(wvbi_vehicle_registry *r, const char *name,
                                                             wvbi_error *err);

/* The half tracks b [m] the road surface's wheel lines are laid for (e -+ b
 * about each lane): each model's once, in the order they were loaded (0: a
 * single track on the lane's centre); 1.1 m (the truck's, Table 2) when
 * there is no model. Returns their number, 1 to WVBI_VEHICLE_MAX_MODELS. */
WVBI_API size_t wvbi_vehicle_registry_half_tracks(const wvbi_vehicle_registry *r, double b[WVBI_VEHICLE_MAX_MODELS]);

/* A topology: a const table of functions that build a model from its file. */
typedef struct wvbi_vehicle_topology {
  const char *name;
  int (*build)(const void *params, const char *path, wvbi_vehicle_model *m, wvbi_error *err);
} wvbi_vehicle_topology;

#endif
