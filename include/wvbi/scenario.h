/* wvbi scenario: YAML scenario files (libcyaml) -> validated, resolved structs.
 * Every key, its unit and default: docs/scenario.md. Errors name
 * file:line:column and the key path. */
#ifndef WVBI_SCENARIO_H
#define WVBI_SCENARIO_H

#include <stddef.h>
#include <stdint.h>

#include "wvbi/core.h"
#include "wvbi/io.h"

#define WVBI_MAX_LANES 16
#define WVBI_MAX_SIDEWALKS 8

typedef enum wvbi_bridge_model {
  WVBI_BRIDGE_QUEENSFERRY = 0, /* built-in queensferry-like deck */
  WVBI_BRIDGE_FE,              /* built-in FE generator with user properties */
  WVBI_BRIDGE_IMPORT,          /* modes imported from CSV */
  WVBI_BRIDGE_CCX              /* modes of a CalculiX model (run by wvbi, or its output given) */
} wvbi_bridge_model;

typedef enum wvbi_traffic_kind {
  WVBI_TRAFFIC_CONVOY = 0,
  WVBI_TRAFFIC_SUMO,
  WVBI_TRAFFIC_REPLAY,
  WVBI_TRAFFIC_NONE
} wvbi_traffic_kind;

/* Direction of travel along the deck. */
typedef enum wvbi_direction { WVBI_FORWARD = 1, WVBI_BACKWARD = -1 } wvbi_direction;

typedef enum wvbi_correlation { WVBI_CORR_ISOTROPIC = 0, WVBI_CORR_FULL, WVBI_CORR_NONE } wvbi_correlation;

/* bridge.fe as the scenario gives it (model: fe); the adapter (wvbi/adapt.h)
 * turns it into the bridge module's wvbi_fe_deck. */
typedef enum wvbi_scenario_restraint {
  WVBI_SCENARIO_FREE = 0,
  WVBI_SCENARIO_FIXED,
  WVBI_SCENARIO_SPRING
} wvbi_scenario_restraint;

typedef struct wvbi_scenario_support {
  char name[16];
  double x;                        /* From A1 [m]. */
  wvbi_scenario_restraint type[5]; /* p, dp/dx, h, dh/dx, alpha. Default: free. */
  double k[5];                     /* Spring stiffness when type is SPRING [N/m, N m/rad]. */
} wvbi_scenario_support;

typedef struct wvbi_scenario_cables {
  double from, to, spacing;         /* Anchorage range and spacing along the deck [m]. */
  double k_vertical;                /* Vertical stiffness of one stay [N/m] (0: from ea). */
  double ea, tower_x, tower_height; /* Axial stiffness [N], tower position and anchorage height [m]. */
} wvbi_scenario_cables;

typedef struct wvbi_scenario_fe {
  double length;                      /* Deck length [m]. */
  double element_length;              /* [m]. Default: 10. */
  double mass, mass_moment;           /* [kg/m], [kg m^2/m]. */
  double ei_vertical, ei_lateral, gj; /* [N m^2]. */
  size_t n_supports;
  wvbi_scenario_support *supports; /* owned */
  size_t n_cables;
  wvbi_scenario_cables *cables; /* owned */
} wvbi_scenario_fe;

typedef struct wvbi_lane {
  wvbi_direction direction; /* FORWARD drives towards +x (A1 -> A2). */
  int index;                /* 0 = kerb-side lane (SUMO lane index). */
  double e;                 /* Eccentricity of the lane centre from the deck centreline, +y [m]. */
} wvbi_lane;

typedef struct wvbi_deck_geometry {
  double length;                   /* Deck length A1-A2 [m]: set when the modes are built (wvbi_adapt_modes). */
  double width;                    /* Deck width B [m]. Default: 39.8. */
  double platform_upstream;        /* Approach platform before A1 [m]. Default: 340. */
  double platform_downstream;      /* Approach platform after A2 [m]. Default: 340. */
  double joint_length;             /* Flat joint segments at A1, A2 [m]. Default: 1.92. */
  int left_hand;                   /* 1 when traffic keeps left. Default: 1. */
  size_t lanes_per_direction;      /* Default: 3. */
  double lane_width;               /* [m]. Default: 3.65. */
  size_t n_lanes;                  /* 2 * lanes_per_direction */
  wvbi_lane lanes[WVBI_MAX_LANES]; /* forward lanes 0..n-1, then backward 0..n-1 */
  size_t n_sidewalks;
  double sidewalk_e[WVBI_MAX_SIDEWALKS]; /* Sidewalk lines, +y [m]. Default: +18.5, -18.5. */
} wvbi_deck_geometry;

#define WVBI_MAX_AXIS_POINTS 512
#define WVBI_MAX_AXIS_EDGES 64

/* bridge.axis: where the bridge lies in the SUMO network (docs/scenario.md,
 * docs/traffic.md). The traffic module maps every SUMO vehicle onto it. */
typedef struct wvbi_scenario_axis {
  size_t n_points; /* Deck axis A1 -> A2 in the network's x, y [m]. 0: from edges, else (0, 0) -> (L, 0). */
  double points[WVBI_MAX_AXIS_POINTS][2];
  size_t n_upstream; /* Upstream platform's axis, ending at A1. 0: straight, continuing the deck axis. */
  double upstream[WVBI_MAX_AXIS_POINTS][2];
  size_t n_downstream; /* Downstream platform's axis, from A2. 0: straight. */
  double downstream[WVBI_MAX_AXIS_POINTS][2];
  size_t n_edges; /* Edges that carry the deck towards A2 (A1 -> A2 order); on the deck only these count. */
  char *edges[WVBI_MAX_AXIS_EDGES]; /* (owned; SUMO ids, any length) */
  size_t n_reverse_edges;           /* Edges that carry the deck towards A1. */
  char *reverse_edges[WVBI_MAX_AXIS_EDGES];
  int has_z;              /* 1: z_m given */
  double z;               /* Deck and platform level in the network's z [m]. */
  double z_tolerance;     /* Vehicles farther from it are on another road [m]. Default: 2.5. */
  double scale_tolerance; /* |deck length / axis length - 1| accepted (x along the axis is scaled). Default: 0.02. */
  double half_width;      /* A network lane is on the road within this of the axis [m]. 0 (default): half the deck's
                             width; the deck's width itself is its aerodynamic one. */
} wvbi_scenario_axis;

/* traffic.counts: the SUMO demand built from hourly counts per direction and
 * vehicle class with SUMO's routeSampler (docs/traffic.md, "Demand from counts"). */
typedef struct wvbi_scenario_counts {
  char *file;   /* hour,direction,class,vehicles (resolved); NULL: no counts */
  int hour;     /* The hour of the day the analysis runs, 0..23. Default: 8. */
  char *routes; /* Candidate routes (resolved); NULL: every route from the network's entries to its exits. */
} wvbi_scenario_counts;

typedef struct wvbi_scenario {
  char *path;              /* Scenario file as given. */
  char *dir;               /* Its folder: relative paths resolve against it. */
  char *name;              /* Default: file name. */
  wvbi_io_yaml_keys *keys; /* The file's key positions, for wvbi_scenario_error (opaque). */

  struct {
    wvbi_bridge_model model;
    double damping;          /* Modal damping ratio for every mode. Default: 0.005. */
    int damping_given;       /* 1 when the scenario sets damping (overrides imported values). */
    double max_frequency_hz; /* Modes kept up to this frequency. Default: 2.7. */
    size_t n_select;         /* When > 0: only these modes (1-based, after the cut-off). */
    size_t *select;
    char *frequencies_csv;   /* import: resolved path */
    char *shapes_csv;        /* import: resolved path */
    struct {                 /* model: ccx (docs/scenario.md, "bridge.ccx") */
      char *inp, *dat, *frd; /* resolved paths; dat NULL: wvbi runs ccx on inp (cached by content) */
      char deck_set[64], axes[32];
      double x_a1, deck_mass, deck_mass_moment, min_deck_share;
    } ccx;
    wvbi_scenario_fe fe; /* model: fe: the deck's properties */
    double aero[6];      /* C_D, C_L, C_M (by B, B^2) and slopes per rad. Default: 0.12, 0, 0, 0, 2 pi, pi/2. */
    char flutter[4096];  /* flat-plate (default) */
  } bridge;

  wvbi_deck_geometry deck;
  wvbi_scenario_axis axis;     /* bridge.axis */
  wvbi_scenario_counts counts; /* traffic.counts */

  struct {
    double mean_speed;    /* U [m/s]. Default: 20. */
    double intensity[3];  /* I_u, I_v, I_w. Default: 0.11, 0.08, 0.06. */
    double length[3];     /* L_u, L_v, L_w [m]. Default: 108, 54, 30. */
    double coherence[3];  /* C_u, C_v, C_w decay. Default: 10, 6.5, 6.5. */
    double duration;      /* [s]. Default: 600. */
    double air_density;   /* rho [kg/m^3]. Default: 1.25. */
    double point_spacing; /* Along the platforms [m]. Default: 10. */
    double cutoff_hz;     /* Highest frequency synthesised [Hz]. Default: 5. */
  } wind;

  struct {
    char road[16];                /* A..H, perfect or custom. Default: A. */
    double gd0;                   /* G_d(n0) [m^3] of road: custom (classes: wvbi_adapt_road_gd0). */
    double waviness;              /* w. Default: 2. */
    double n0, n1, nN;            /* [cycles/m]. Defaults: 0.1, 0.01, 30. */
    double dr;                    /* Spacing [m]. Default: 0.01. */
    wvbi_correlation correlation; /* Default: isotropic. */
    double misalignment;          /* Step at the joints [m]. Default: 0. */
    double wheel_radius;          /* Disk-model wheel radius R_W [m]; 0 = no filter. Default: 0. */
  } pavement;

  struct {
    wvbi_traffic_kind kind;
    struct {
      size_t count;             /* Default: 9. */
      double spacing;           /* [m]. Default: 70. */
      double speed_kmh;         /* Default: 100. */
      size_t lane;              /* Lane index in its direction. Default: 0 (kerb side). */
      wvbi_direction direction; /* Default: backward (its kerb lane is nearest the upwind parapet). */
      char *model; /* Vehicle model: a built-in name, or a file (resolved against the scenario's folder). Default:
                      truck12. */
    } convoy;
    char *sumocfg;       /* sumo: resolved path */
    char *replay;        /* replay: resolved path */
    size_t max_vehicles; /* Most vehicles on the road at once (sumo, replay). Default: 512. */
    int sumo_port;       /* 0: libsumo in process; > 0: attach to sumo(-gui) on this port (libtraci). */
    double warmup;       /* sumo: SUMO runs this long from its begin before the analysis starts [s]. Default: 0. */
    struct {
      int active;             /* a policy is given */
      double wind_threshold;  /* applies when the mean wind U >= this [m/s]. Default: 0 */
      double speed_limit_kmh; /* deck speed limit (0: none) */
      size_t n_closed;        /* vClasses turned away from the deck */
      char closed[8][32];
    } policy;
  } traffic;

  struct { /* axes of wvbi sweep (command-line values win); 0 = not given */
    size_t n_u, n_v, n_roads, n_corr, n_rw;
    double u[64], v[64], rw[8];
    char roads[8][16];
    wvbi_correlation corr[3];
  } sweep;

  size_t n_vehicle_map; /* SUMO vehicle type (type id or vClass) -> vehicle model */
  struct {
    char *match; /* a SUMO vehicle type id or vClass (owned; any length) */
    char *model; /* a built-in name, or a file (resolved against the scenario's folder) */
  } vehicle_map[32];

  struct {
    double dt;             /* [s]. Default: 0.01. */
    double duration;       /* [s]; 0 = until the last vehicle leaves. Default: 0. */
    size_t records;        /* N_r. Default: 10. */
    int records_auto;      /* 1 when records: auto. */
    size_t max_records;    /* Cap for auto. Default: 100. */
    uint64_t seed;         /* Master seed. Default: 1. */
    double newmark_beta;   /* Default: 0.25. */
    double newmark_gamma;  /* Default: 0.5. */
    double coupling_tol;   /* Coupling iteration's tolerance (wvbi_engine_config.tol). Default: 1e-10. */
    int coupling_max_iter; /* Its iteration limit. Default: 20. */
    size_t n_speeds;       /* Driving speeds of the cases. Default: the convoy's speed. */
    double speeds_kmh[64];
  } analysis;

  struct {
    double friction;              /* mu_c. Default: 0.9. */
    double a_adm_vehicle;         /* [m/s^2]. Default: 1.2. */
    double target_w95;            /* Default: 0.1. */
    char pedestrian_curves[4096]; /* Admissible curves table (resolved). Default: data/comfort/pedestrian.csv. */
    double ped_factor[2];         /* Multipliers of the base curves: frequent, storm. Default: 60, 180. */
    unsigned auto_mask; /* Ratios that stop records: auto (bit per wvbi_ratio). Default: accident, comfort_driver. */
  } assessment;

  struct {
    char *dir;                /* Results folder (resolved). Default: results/<name>. */
    size_t n_vehicle_history; /* Vehicle ids whose time histories are written. */
    long vehicle_history[64];
    size_t n_deck_history; /* Deck points whose time histories are written [m]. */
    double deck_history[64];
    size_t history_every; /* Write every n-th step. Default: 1. */
  } output;
} wvbi_scenario;

/* The performance ratios of the assessment (paper Stage 3). */
typedef enum wvbi_ratio {
  WVBI_RATIO_ACCIDENT = 0,
  WVBI_RATIO_OVERTURNING,
  WVBI_RATIO_SIDESLIP,
  WVBI_RATIO_COMFORT_CENTROID,
  WVBI_RATIO_COMFORT_DRIVER,
  WVBI_RATIO_PED_LATERAL,
  WVBI_RATIO_PED_VERTICAL,
  WVBI_N_RATIOS
} wvbi_ratio;
WVBI_API const char *wvbi_scenario_ratio_name(wvbi_ratio r);
/* The scenario file's names of the enums (queensferry-like, convoy, isotropic, ...). */
WVBI_API const char *wvbi_scenario_model_name(wvbi_bridge_model m);
WVBI_API const char *wvbi_scenario_traffic_name(wvbi_traffic_kind k);
WVBI_API const char *wvbi_scenario_correlation_name(wvbi_correlation c);

/* Loads and validates a scenario. On bad input returns WVBI_EINPUT with every
 * problem found in err->msg, one per line, as `file:line:col: key: message`. */
WVBI_API int wvbi_scenario_load(const char *path, wvbi_scenario **out, wvbi_error *err);
WVBI_API void wvbi_scenario_free(wvbi_scenario *s);

/* Sets err to "file:line:col: key: message" at the key's place in the
 * scenario file (or its nearest parent written), for the checks that need
 * more than the file (the modes, the speeds of a sweep). Returns status. */
WVBI_API int wvbi_scenario_error(const wvbi_scenario *s, wvbi_error *err, int status, const char *key, const char *fmt,
                                 ...) __attribute__((format(printf, 5, 6)));

#endif
