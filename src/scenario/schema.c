/* The libcyaml schema of scenario files: the single source of truth for keys
 * and types (docs/scenario.md documents each key; keep both in step). */
#include "scenario/scenario_impl.h"

#define OPT CYAML_FLAG_OPTIONAL
#define OPTP (CYAML_FLAG_OPTIONAL | CYAML_FLAG_POINTER)
#define REQ CYAML_FLAG_DEFAULT

static const cyaml_schema_value_t float_entry = {CYAML_VALUE_FLOAT(CYAML_FLAG_DEFAULT, double)};
static const cyaml_schema_value_t long_entry = {CYAML_VALUE_INT(CYAML_FLAG_DEFAULT, long)};
static const cyaml_schema_value_t uint_entry = {CYAML_VALUE_UINT(CYAML_FLAG_DEFAULT, unsigned)};

static const cyaml_schema_field_t support_fields[] = {
    CYAML_FIELD_STRING_PTR("name", REQ, raw_support, name, 1, 15),
    CYAML_FIELD_FLOAT("x_m", REQ, raw_support, x_m),
    CYAML_FIELD_STRING_PTR("lateral", OPT, raw_support, lateral, 1, 64),
    CYAML_FIELD_STRING_PTR("vertical", OPT, raw_support, vertical, 1, 64),
    CYAML_FIELD_STRING_PTR("torsion", OPT, raw_support, torsion, 1, 64),
    CYAML_FIELD_STRING_PTR("rotation_lateral", OPT, raw_support, rotation_lateral, 1, 64),
    CYAML_FIELD_STRING_PTR("rotation_vertical", OPT, raw_support, rotation_vertical, 1, 64),
    CYAML_FIELD_END};
static const cyaml_schema_value_t support_entry = {
    CYAML_VALUE_MAPPING(CYAML_FLAG_DEFAULT, raw_support, support_fields)};

static const cyaml_schema_field_t cable_fields[] = {
    CYAML_FIELD_FLOAT("from_m", REQ, raw_cable, from_m),
    CYAML_FIELD_FLOAT("to_m", REQ, raw_cable, to_m),
    CYAML_FIELD_FLOAT("spacing_m", REQ, raw_cable, spacing_m),
    CYAML_FIELD_FLOAT_PTR("stiffness_n_m", OPTP, raw_cable, stiffness_n_m),
    CYAML_FIELD_FLOAT_PTR("ea_n", OPTP, raw_cable, ea_n),
    CYAML_FIELD_FLOAT_PTR("tower_x_m", OPTP, raw_cable, tower_x_m),
    CYAML_FIELD_FLOAT_PTR("tower_height_m", OPTP, raw_cable, tower_height_m),
    CYAML_FIELD_END};
static const cyaml_schema_value_t cable_entry = {CYAML_VALUE_MAPPING(CYAML_FLAG_DEFAULT, raw_cable, cable_fields)};

static const cyaml_schema_field_t fe_fields[] = {
    CYAML_FIELD_FLOAT("length_m", REQ, raw_fe, length_m),
    CYAML_FIELD_FLOAT_PTR("element_length_m", OPTP, raw_fe, element_length_m),
    CYAML_FIELD_FLOAT("mass_kg_m", REQ, raw_fe, mass_kg_m),
    CYAML_FIELD_FLOAT("mass_moment_kgm2_m", REQ, raw_fe, mass_moment_kgm2_m),
    CYAML_FIELD_FLOAT("ei_vertical_nm2", REQ, raw_fe, ei_vertical_nm2),
    CYAML_FIELD_FLOAT("ei_lateral_nm2", REQ, raw_fe, ei_lateral_nm2),
    CYAML_FIELD_FLOAT("gj_nm2", REQ, raw_fe, gj_nm2),
    CYAML_FIELD_SEQUENCE("supports", CYAML_FLAG_POINTER, raw_fe, supports, &support_entry, 1, CYAML_UNLIMITED),
    CYAML_FIELD_SEQUENCE("cables", OPTP, raw_fe, cables, &cable_entry, 0, CYAML_UNLIMITED),
    CYAML_FIELD_END};

static const cyaml_schema_field_t import_fields[] = {
    CYAML_FIELD_STRING_PTR("frequencies", REQ, raw_import, frequencies, 1, 4096),
    CYAML_FIELD_STRING_PTR("shapes", REQ, raw_import, shapes, 1, 4096), CYAML_FIELD_END};

static const cyaml_strval_t side_strings[] = {{"left", 0}, {"right", 1}};

static const cyaml_schema_field_t deck_fields[] = {
    CYAML_FIELD_FLOAT_PTR("width_m", OPTP, raw_deck, width_m),
    CYAML_FIELD_FLOAT_PTR("platform_upstream_m", OPTP, raw_deck, platform_upstream_m),
    CYAML_FIELD_FLOAT_PTR("platform_downstream_m", OPTP, raw_deck, platform_downstream_m),
    CYAML_FIELD_FLOAT_PTR("joint_length_m", OPTP, raw_deck, joint_length_m),
    CYAML_FIELD_ENUM("traffic_side", OPT, raw_deck, traffic_side, side_strings, 2),
    CYAML_FIELD_UINT_PTR("lanes_per_direction", OPTP, raw_deck, lanes_per_direction),
    CYAML_FIELD_FLOAT_PTR("lane_width_m", OPTP, raw_deck, lane_width_m),
    CYAML_FIELD_FLOAT_PTR("median_width_m", OPTP, raw_deck, median_width_m),
    CYAML_FIELD_SEQUENCE("lane_eccentricities_m", OPTP, raw_deck, lane_eccentricities_m, &float_entry, 2,
                         WVBI_MAX_LANES),
    CYAML_FIELD_SEQUENCE("sidewalk_eccentricities_m", OPTP, raw_deck, sidewalk_eccentricities_m, &float_entry, 0,
                         WVBI_MAX_SIDEWALKS - 1), /* the deck's centre is the eighth pedestrian line */
    CYAML_FIELD_END};

static const cyaml_schema_field_t aero_fields[] = {
    CYAML_FIELD_FLOAT_PTR("drag_coefficient", OPTP, raw_aero, drag),
    CYAML_FIELD_FLOAT_PTR("lift_coefficient", OPTP, raw_aero, lift),
    CYAML_FIELD_FLOAT_PTR("moment_coefficient", OPTP, raw_aero, moment),
    CYAML_FIELD_FLOAT_PTR("drag_slope_per_rad", OPTP, raw_aero, drag_slope),
    CYAML_FIELD_FLOAT_PTR("lift_slope_per_rad", OPTP, raw_aero, lift_slope),
    CYAML_FIELD_FLOAT_PTR("moment_slope_per_rad", OPTP, raw_aero, moment_slope),
    CYAML_FIELD_STRING_PTR("flutter", OPT, raw_aero, flutter, 1, 4096),
    CYAML_FIELD_END};

static const cyaml_schema_field_t ccx_fields[] = {
    CYAML_FIELD_STRING_PTR("inp", REQ, raw_ccx, inp, 1, 4096),
    CYAML_FIELD_STRING_PTR("dat", OPT, raw_ccx, dat, 1, 4096),
    CYAML_FIELD_STRING_PTR("frd", OPT, raw_ccx, frd, 1, 4096),
    CYAML_FIELD_STRING_PTR("deck_set", OPT, raw_ccx, deck_set, 1, 64),
    CYAML_FIELD_STRING_PTR("axes", OPT, raw_ccx, axes, 1, 32),
    CYAML_FIELD_FLOAT_PTR("x_a1_m", OPTP, raw_ccx, x_a1_m),
    CYAML_FIELD_FLOAT_PTR("deck_mass_kg_m", CYAML_FLAG_POINTER, raw_ccx, deck_mass_kg_m),
    CYAML_FIELD_FLOAT_PTR("deck_mass_moment_kgm2_m", CYAML_FLAG_POINTER, raw_ccx, deck_mass_moment_kgm2_m),
    CYAML_FIELD_FLOAT_PTR("min_deck_share", OPTP, raw_ccx, min_deck_share),
    CYAML_FIELD_END};

/* bridge.axis: points are [x, y] pairs in the SUMO network's coordinates. */
static const cyaml_schema_value_t point_entry = {
    CYAML_VALUE_SEQUENCE_FIXED(CYAML_FLAG_DEFAULT, double, &float_entry, 2)};
static const cyaml_schema_value_t edge_entry = {CYAML_VALUE_STRING(CYAML_FLAG_POINTER, char, 1, CYAML_UNLIMITED)};

static const cyaml_schema_field_t axis_fields[] = {
    CYAML_FIELD_SEQUENCE("points_m", OPTP, raw_axis, points_m, &point_entry, 2, WVBI_MAX_AXIS_POINTS),
    CYAML_FIELD_SEQUENCE("upstream_m", OPTP, raw_axis, upstream_m, &point_entry, 2, WVBI_MAX_AXIS_POINTS),
    CYAML_FIELD_SEQUENCE("downstream_m", OPTP, raw_axis, downstream_m, &point_entry, 2, WVBI_MAX_AXIS_POINTS),
    CYAML_FIELD_SEQUENCE("edges", OPTP, raw_axis, edges, &edge_entry, 1, WVBI_MAX_AXIS_EDGES),
    CYAML_FIELD_SEQUENCE("reverse_edges", OPTP, raw_axis, reverse_edges, &edge_entry, 1, WVBI_MAX_AXIS_EDGES),
    CYAML_FIELD_FLOAT_PTR("z_m", OPTP, raw_axis, z_m),
    CYAML_FIELD_FLOAT_PTR("z_tolerance_m", OPTP, raw_axis, z_tolerance_m),
    CYAML_FIELD_FLOAT_PTR("scale_tolerance", OPTP, raw_axis, scale_tolerance),
    CYAML_FIELD_FLOAT_PTR("half_width_m", OPTP, raw_axis, half_width_m),
    CYAML_FIELD_END};

static const cyaml_strval_t model_strings[] = {{"queensferry-like", WVBI_BRIDGE_QUEENSFERRY},
                                               {"fe", WVBI_BRIDGE_FE},
                                               {"import", WVBI_BRIDGE_IMPORT},
                                               {"ccx", WVBI_BRIDGE_CCX}};

static const cyaml_schema_field_t bridge_fields[] = {
    CYAML_FIELD_ENUM("model", REQ, raw_bridge, model, model_strings, 4),
    CYAML_FIELD_FLOAT_PTR("damping_ratio", OPTP, raw_bridge, damping_ratio),
    CYAML_FIELD_FLOAT_PTR("max_frequency_hz", OPTP, raw_bridge, max_frequency_hz),
    CYAML_FIELD_SEQUENCE("modes", OPTP, raw_bridge, modes, &uint_entry, 1, CYAML_UNLIMITED),
    CYAML_FIELD_MAPPING_PTR("import", OPTP, raw_bridge, import, import_fields),
    CYAML_FIELD_MAPPING_PTR("ccx", OPTP, raw_bridge, ccx, ccx_fields),
    CYAML_FIELD_MAPPING_PTR("fe", OPTP, raw_bridge, fe, fe_fields),
    CYAML_FIELD_MAPPING_PTR("deck", OPTP, raw_bridge, deck, deck_fields),
    CYAML_FIELD_MAPPING_PTR("aero", OPTP, raw_bridge, aero, aero_fields),
    CYAML_FIELD_MAPPING_PTR("axis", OPTP, raw_bridge, axis, axis_fields),
    CYAML_FIELD_END};

static const cyaml_schema_field_t wind_fields[] = {
    CYAML_FIELD_FLOAT_PTR("mean_speed_ms", OPTP, raw_wind, mean_speed_ms),
    CYAML_FIELD_FLOAT_PTR("intensity_u", OPTP, raw_wind, intensity_u),
    CYAML_FIELD_FLOAT_PTR("intensity_v", OPTP, raw_wind, intensity_v),
    CYAML_FIELD_FLOAT_PTR("intensity_w", OPTP, raw_wind, intensity_w),
    CYAML_FIELD_FLOAT_PTR("length_u_m", OPTP, raw_wind, length_u_m),
    CYAML_FIELD_FLOAT_PTR("length_v_m", OPTP, raw_wind, length_v_m),
    CYAML_FIELD_FLOAT_PTR("length_w_m", OPTP, raw_wind, length_w_m),
    CYAML_FIELD_FLOAT_PTR("coherence_u", OPTP, raw_wind, coherence_u),
    CYAML_FIELD_FLOAT_PTR("coherence_v", OPTP, raw_wind, coherence_v),
    CYAML_FIELD_FLOAT_PTR("coherence_w", OPTP, raw_wind, coherence_w),
    CYAML_FIELD_FLOAT_PTR("duration_s", OPTP, raw_wind, duration_s),
    CYAML_FIELD_FLOAT_PTR("air_density_kg_m3", OPTP, raw_wind, air_density_kg_m3),
    CYAML_FIELD_FLOAT_PTR("point_spacing_m", OPTP, raw_wind, point_spacing_m),
    CYAML_FIELD_FLOAT_PTR("cutoff_hz", OPTP, raw_wind, cutoff_hz),
    CYAML_FIELD_END};

static const cyaml_strval_t corr_strings[] = {
    {"isotropic", WVBI_CORR_ISOTROPIC}, {"full", WVBI_CORR_FULL}, {"none", WVBI_CORR_NONE}};

static const cyaml_schema_field_t pavement_fields[] = {
    CYAML_FIELD_STRING_PTR("road", OPT, raw_pavement, road, 1, 15),
    CYAML_FIELD_FLOAT_PTR("gd0_m3", OPTP, raw_pavement, gd0_m3),
    CYAML_FIELD_FLOAT_PTR("waviness", OPTP, raw_pavement, waviness),
    CYAML_FIELD_FLOAT_PTR("n0_cycles_m", OPTP, raw_pavement, n0_cycles_m),
    CYAML_FIELD_FLOAT_PTR("n1_cycles_m", OPTP, raw_pavement, n1_cycles_m),
    CYAML_FIELD_FLOAT_PTR("nN_cycles_m", OPTP, raw_pavement, nN_cycles_m),
    CYAML_FIELD_FLOAT_PTR("dr_m", OPTP, raw_pavement, dr_m),
    CYAML_FIELD_ENUM("correlation", OPT, raw_pavement, correlation, corr_strings, 3),
    CYAML_FIELD_FLOAT_PTR("misalignment_m", OPTP, raw_pavement, misalignment_m),
    CYAML_FIELD_FLOAT_PTR("wheel_radius_m", OPTP, raw_pavement, wheel_radius_m),
    CYAML_FIELD_END};

static const cyaml_strval_t dir_strings[] = {{"backward", WVBI_BACKWARD}, {"forward", WVBI_FORWARD}};

static const cyaml_schema_field_t convoy_fields[] = {
    CYAML_FIELD_UINT_PTR("count", OPTP, raw_convoy, count),
    CYAML_FIELD_FLOAT_PTR("spacing_m", OPTP, raw_convoy, spacing_m),
    CYAML_FIELD_FLOAT_PTR("speed_kmh", OPTP, raw_convoy, speed_kmh),
    CYAML_FIELD_UINT_PTR("lane", OPTP, raw_convoy, lane),
    CYAML_FIELD_ENUM("direction", OPT, raw_convoy, direction, dir_strings, 2),
    CYAML_FIELD_STRING_PTR("model", OPT, raw_convoy, model, 1, 4095),
    CYAML_FIELD_END};

static const cyaml_schema_value_t class_entry = {CYAML_VALUE_STRING(CYAML_FLAG_POINTER, char, 1, 31)};

static const cyaml_schema_field_t policy_fields[] = {
    CYAML_FIELD_FLOAT_PTR("wind_threshold_ms", OPTP, raw_policy, wind_threshold_ms),
    CYAML_FIELD_FLOAT_PTR("deck_speed_limit_kmh", OPTP, raw_policy, deck_speed_limit_kmh),
    CYAML_FIELD_SEQUENCE("close_to", OPTP, raw_policy, close_to, &class_entry, 1, 8), CYAML_FIELD_END};

static const cyaml_schema_field_t counts_fields[] = {CYAML_FIELD_STRING_PTR("file", REQ, raw_counts, file, 1, 4096),
                                                     CYAML_FIELD_UINT_PTR("hour", OPTP, raw_counts, hour),
                                                     CYAML_FIELD_STRING_PTR("routes", OPT, raw_counts, routes, 1, 4096),
                                                     CYAML_FIELD_END};

static const cyaml_strval_t kind_strings[] = {{"convoy", WVBI_TRAFFIC_CONVOY},
                                              {"sumo", WVBI_TRAFFIC_SUMO},
                                              {"replay", WVBI_TRAFFIC_REPLAY},
                                              {"none", WVBI_TRAFFIC_NONE}};

static const cyaml_schema_field_t traffic_fields[] = {
    CYAML_FIELD_ENUM("kind", REQ, raw_traffic, kind, kind_strings, 4),
    CYAML_FIELD_MAPPING_PTR("convoy", OPTP, raw_traffic, convoy, convoy_fields),
    CYAML_FIELD_STRING_PTR("sumocfg", OPT, raw_traffic, sumocfg, 1, 4096),
    CYAML_FIELD_STRING_PTR("replay", OPT, raw_traffic, replay, 1, 4096),
    CYAML_FIELD_UINT_PTR("max_vehicles", OPTP, raw_traffic, max_vehicles),
    CYAML_FIELD_UINT_PTR("sumo_port", OPTP, raw_traffic, sumo_port),
    CYAML_FIELD_FLOAT_PTR("warmup_s", OPTP, raw_traffic, warmup_s),
    CYAML_FIELD_MAPPING_PTR("policy", OPTP, raw_traffic, policy, policy_fields),
    CYAML_FIELD_MAPPING_PTR("counts", OPTP, raw_traffic, counts, counts_fields),
    CYAML_FIELD_END};

static const cyaml_schema_field_t vehicle_map_fields[] = {
    CYAML_FIELD_STRING_PTR("match", REQ, raw_vehicle_map, match, 1, CYAML_UNLIMITED),
    CYAML_FIELD_STRING_PTR("model", REQ, raw_vehicle_map, model, 1, 4095), CYAML_FIELD_END};
static const cyaml_schema_value_t vehicle_map_entry = {
    CYAML_VALUE_MAPPING(CYAML_FLAG_DEFAULT, raw_vehicle_map, vehicle_map_fields)};

static const cyaml_schema_field_t analysis_fields[] = {
    CYAML_FIELD_FLOAT_PTR("dt_s", OPTP, raw_analysis, dt_s),
    CYAML_FIELD_FLOAT_PTR("duration_s", OPTP, raw_analysis, duration_s),
    CYAML_FIELD_STRING_PTR("records", OPT, raw_analysis, records, 0, 4096), /* a number or auto: checked at resolve */
    CYAML_FIELD_UINT_PTR("max_records", OPTP, raw_analysis, max_records),
    CYAML_FIELD_UINT_PTR("seed", OPTP, raw_analysis, seed),
    CYAML_FIELD_FLOAT_PTR("newmark_beta", OPTP, raw_analysis, newmark_beta),
    CYAML_FIELD_FLOAT_PTR("newmark_gamma", OPTP, raw_analysis, newmark_gamma),
    CYAML_FIELD_FLOAT_PTR("coupling_tol", OPTP, raw_analysis, coupling_tol),
    CYAML_FIELD_UINT_PTR("coupling_max_iter", OPTP, raw_analysis, coupling_max_iter),
    CYAML_FIELD_SEQUENCE("speeds_kmh", OPTP, raw_analysis, speeds_kmh, &float_entry, 1, 64),
    CYAML_FIELD_END};

static const cyaml_schema_value_t ratio_entry = {CYAML_VALUE_STRING(CYAML_FLAG_POINTER, char, 1, 32)};

static const cyaml_schema_field_t assessment_fields[] = {
    CYAML_FIELD_FLOAT_PTR("friction", OPTP, raw_assessment, friction),
    CYAML_FIELD_FLOAT_PTR("a_adm_vehicle_ms2", OPTP, raw_assessment, a_adm_vehicle_ms2),
    CYAML_FIELD_FLOAT_PTR("target_w95", OPTP, raw_assessment, target_w95),
    CYAML_FIELD_STRING_PTR("pedestrian_curves", OPT, raw_assessment, pedestrian_curves, 1, 4096),
    CYAML_FIELD_FLOAT_PTR("pedestrian_factor_frequent", OPTP, raw_assessment, pedestrian_factor_frequent),
    CYAML_FIELD_FLOAT_PTR("pedestrian_factor_storm", OPTP, raw_assessment, pedestrian_factor_storm),
    CYAML_FIELD_SEQUENCE("auto_ratios", OPTP, raw_assessment, auto_ratios, &ratio_entry, 1, 7),
    CYAML_FIELD_END};

static const cyaml_schema_field_t output_fields[] = {
    CYAML_FIELD_STRING_PTR("dir", OPT, raw_output, dir, 1, 4096),
    CYAML_FIELD_SEQUENCE("vehicle_history", OPTP, raw_output, vehicle_history, &long_entry, 0, 64),
    CYAML_FIELD_SEQUENCE("deck_history_m", OPTP, raw_output, deck_history_m, &float_entry, 0, 64),
    CYAML_FIELD_UINT_PTR("history_every", OPTP, raw_output, history_every), CYAML_FIELD_END};

static const cyaml_schema_value_t name_entry = {CYAML_VALUE_STRING(CYAML_FLAG_POINTER, char, 1, 15)};

static const cyaml_schema_field_t sweep_fields[] = {
    CYAML_FIELD_SEQUENCE("wind_speeds_ms", OPTP, raw_sweep, wind_speeds_ms, &float_entry, 1, 64),
    CYAML_FIELD_SEQUENCE("speeds_kmh", OPTP, raw_sweep, speeds_kmh, &float_entry, 1, 64),
    CYAML_FIELD_SEQUENCE("roads", OPTP, raw_sweep, roads, &name_entry, 1, 8),
    CYAML_FIELD_SEQUENCE("correlations", OPTP, raw_sweep, correlations, &name_entry, 1, 3),
    CYAML_FIELD_SEQUENCE("wheel_radius_m", OPTP, raw_sweep, wheel_radius_m, &float_entry, 1, 8),
    CYAML_FIELD_END};

static const cyaml_schema_field_t top_fields[] = {
    CYAML_FIELD_STRING_PTR("name", OPT, raw_scenario, name, 1, 128),
    CYAML_FIELD_MAPPING_PTR("bridge", CYAML_FLAG_POINTER, raw_scenario, bridge, bridge_fields),
    CYAML_FIELD_MAPPING_PTR("wind", OPTP, raw_scenario, wind, wind_fields),
    CYAML_FIELD_MAPPING_PTR("pavement", OPTP, raw_scenario, pavement, pavement_fields),
    CYAML_FIELD_MAPPING_PTR("traffic", OPTP, raw_scenario, traffic, traffic_fields),
    CYAML_FIELD_SEQUENCE("vehicles", OPTP, raw_scenario, vehicles, &vehicle_map_entry, 0, CYAML_UNLIMITED),
    CYAML_FIELD_MAPPING_PTR("analysis", OPTP, raw_scenario, analysis, analysis_fields),
    CYAML_FIELD_MAPPING_PTR("assessment", OPTP, raw_scenario, assessment, assessment_fields),
    CYAML_FIELD_MAPPING_PTR("output", OPTP, raw_scenario, output, output_fields),
    CYAML_FIELD_MAPPING_PTR("sweep", OPTP, raw_scenario, sweep, sweep_fields),
    CYAML_FIELD_END};

const cyaml_schema_value_t wvbi_scenario_schema = {CYAML_VALUE_MAPPING(CYAML_FLAG_POINTER, raw_scenario, top_fields)};

const cyaml_config_t wvbi_scenario_cyaml_config = {
    .log_fn = NULL, /* the schema check has already reported everything */
    .mem_fn = cyaml_mem,
    .log_level = CYAML_LOG_ERROR,
    .flags = CYAML_CFG_DEFAULT,
};
