/* Private to the scenario module: the raw libcyaml structures and the schema
 * (checked with positions by the io module's YAML checker, wvbi/io.h). */
#ifndef WVBI_SCENARIO_IMPL_H
#define WVBI_SCENARIO_IMPL_H

#include <cyaml/cyaml.h>
#include <stdint.h>

#include "wvbi/scenario.h"

/* ---- raw structures loaded by libcyaml (pointers: optional values) ---- */
typedef struct raw_support {
  char *name;
  double x_m;
  char *lateral, *vertical, *torsion, *rotation_lateral, *rotation_vertical;
} raw_support;

typedef struct raw_cable {
  double from_m, to_m, spacing_m;
  double *stiffness_n_m, *ea_n, *tower_x_m, *tower_height_m;
} raw_cable;

typedef struct raw_fe {
  double length_m;
  double *element_length_m;
  double mass_kg_m, mass_moment_kgm2_m, ei_vertical_nm2, ei_lateral_nm2, gj_nm2;
  raw_support *supports;
  unsigned supports_count;
  raw_cable *cables;
  unsigned cables_count;
} raw_fe;

typedef struct raw_import {
  char *frequencies;
  char *shapes;
} raw_import;

typedef struct raw_ccx {
  char *inp, *dat, *frd, *deck_set, *axes;
  double *x_a1_m, *deck_mass_kg_m, *deck_mass_moment_kgm2_m, *min_deck_share;
} raw_ccx;

typedef struct raw_deck {
  double *width_m, *platform_upstream_m, *platform_downstream_m, *joint_length_m;
  int traffic_side;
  unsigned *lanes_per_direction;
  double *lane_width_m, *median_width_m;
  double *lane_eccentricities_m;
  unsigned lane_eccentricities_m_count;
  double *sidewalk_eccentricities_m;
  unsigned sidewalk_eccentricities_m_count;
} raw_deck;

typedef struct raw_aero {
  double *drag, *lift, *moment, *drag_slope, *lift_slope, *moment_slope;
  char *flutter;
} raw_aero;

/* bridge.axis: the bridge in the SUMO network (resolve_axis) */
typedef struct raw_axis {
  double (*points_m)[2];
  unsigned points_m_count;
  double (*upstream_m)[2];
  unsigned upstream_m_count;
  double (*downstream_m)[2];
  unsigned downstream_m_count;
  char **edges;
  unsigned edges_count;
  char **reverse_edges;
  unsigned reverse_edges_count;
  double *z_m, *z_tolerance_m, *scale_tolerance, *half_width_m;
} raw_axis;

typedef struct raw_bridge {
  int model;
  double *damping_ratio, *max_frequency_hz;
  unsigned *modes;
  unsigned modes_count;
  raw_import *import;
  raw_ccx *ccx;
  raw_fe *fe;
  raw_deck *deck;
  raw_aero *aero;
  raw_axis *axis;
} raw_bridge;

typedef struct raw_wind {
  double *mean_speed_ms;
  double *intensity_u, *intensity_v, *intensity_w;
  double *length_u_m, *length_v_m, *length_w_m;
  double *coherence_u, *coherence_v, *coherence_w;
  double *duration_s, *air_density_kg_m3, *point_spacing_m, *cutoff_hz;
} raw_wind;

typedef struct raw_pavement {
  char *road;
  double *gd0_m3, *waviness, *n0_cycles_m, *n1_cycles_m, *nN_cycles_m, *dr_m;
  int correlation;
  double *misalignment_m;
  double *wheel_radius_m;
} raw_pavement;

typedef struct raw_convoy {
  unsigned *count;
  double *spacing_m, *speed_kmh;
  unsigned *lane;
  int direction;
  char *model;
} raw_convoy;

typedef struct raw_policy {
  double *wind_threshold_ms, *deck_speed_limit_kmh;
  char **close_to;
  unsigned close_to_count;
} raw_policy;

/* traffic.counts: demand from traffic counts (resolve_counts) */
typedef struct raw_counts {
  char *file;
  unsigned *hour;
  char *routes;
} raw_counts;

typedef struct raw_traffic {
  int kind;
  raw_convoy *convoy;
  char *sumocfg;
  char *replay;
  unsigned *max_vehicles;
  unsigned *sumo_port;
  double *warmup_s;
  raw_policy *policy;
  raw_counts *counts;
} raw_traffic;

typedef struct raw_vehicle_map {
  char *match;
  char *model;
} raw_vehicle_map;

typedef struct raw_analysis {
  double *dt_s, *duration_s;
  char *records;
  unsigned *max_records;
  uint64_t *seed;
  double *newmark_beta, *newmark_gamma;
  double *coupling_tol;
  unsigned *coupling_max_iter;
  double *speeds_kmh;
  unsigned speeds_kmh_count;
} raw_analysis;

typedef struct raw_assessment {
  double *friction, *a_adm_vehicle_ms2, *target_w95;
  char *pedestrian_curves;
  double *pedestrian_factor_frequent, *pedestrian_factor_storm;
  char **auto_ratios;
  unsigned auto_ratios_count;
} raw_assessment;

typedef struct raw_output {
  char *dir;
  long *vehicle_history;
  unsigned vehicle_history_count;
  double *deck_history_m;
  unsigned deck_history_m_count;
  unsigned *history_every;
} raw_output;

typedef struct raw_sweep {
  double *wind_speeds_ms;
  unsigned wind_speeds_ms_count;
  double *speeds_kmh;
  unsigned speeds_kmh_count;
  char **roads;
  unsigned roads_count;
  char **correlations;
  unsigned correlations_count;
  double *wheel_radius_m;
  unsigned wheel_radius_m_count;
} raw_sweep;

typedef struct raw_scenario {
  char *name;
  raw_bridge *bridge;
  raw_wind *wind;
  raw_pavement *pavement;
  raw_traffic *traffic;
  raw_vehicle_map *vehicles;
  unsigned vehicles_count;
  raw_analysis *analysis;
  raw_assessment *assessment;
  raw_output *output;
  raw_sweep *sweep;
} raw_scenario;

extern const cyaml_schema_value_t wvbi_scenario_schema;
extern const cyaml_config_t wvbi_scenario_cyaml_config;

#endif
