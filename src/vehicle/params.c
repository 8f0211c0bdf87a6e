/* Vehicle parameter files (data/vehicles/NAME.yaml): schema and loading. The
 * keys are documented in docs/vehicles.md. */
#include <cyaml/cyaml.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "vehicle/vehicle_impl.h"
#include "wvbi/io.h"

#define OPTP (CYAML_FLAG_OPTIONAL | CYAML_FLAG_POINTER)
#define F(key, member) CYAML_FIELD_FLOAT_PTR(key, OPTP, wvbi_vehicle_params, member)

#define VF(key, member) CYAML_FIELD_FLOAT_PTR(key, OPTP, wvbi_vehicle_variant_params, member)
static const cyaml_schema_field_t variant_fields[] = {
    CYAML_FIELD_STRING_PTR("name", CYAML_FLAG_POINTER, wvbi_vehicle_variant_params, name, 1, 15),
    CYAML_FIELD_FLOAT("probability", CYAML_FLAG_DEFAULT, wvbi_vehicle_variant_params, probability),
    VF("payload_kg", payload_kg),
    VF("payload_height_m", payload_height_m),
    VF("payload_length_m", payload_length_m),
    VF("payload_width_m", payload_width_m),
    VF("payload_depth_m", payload_depth_m),
    VF("reference_area_m2", reference_area_m2),
    CYAML_FIELD_END};
static const cyaml_schema_value_t variant_entry = {
    CYAML_VALUE_MAPPING(CYAML_FLAG_DEFAULT, wvbi_vehicle_variant_params, variant_fields)};

static const cyaml_schema_field_t param_fields[] = {
    CYAML_FIELD_STRING_PTR("topology", CYAML_FLAG_POINTER, wvbi_vehicle_params, topology, 1, 15),
    CYAML_FIELD_STRING_PTR("description", CYAML_FLAG_OPTIONAL | CYAML_FLAG_POINTER, wvbi_vehicle_params, description, 0,
                           1000),
    CYAML_FIELD_STRING_PTR("aero", CYAML_FLAG_OPTIONAL | CYAML_FLAG_POINTER, wvbi_vehicle_params, aero, 1, 4096),
    F("body_mass_kg", body_mass),
    F("pitch_inertia_kgm2", pitch_inertia),
    F("roll_inertia_kgm2", roll_inertia),
    F("front_wheel_mass_kg", front_wheel_mass),
    F("rear_wheel_mass_kg", rear_wheel_mass),
    F("front_axle_m", front_axle),
    F("rear_axle_m", rear_axle),
    F("half_track_m", half_track),
    F("suspension_height_m", suspension_height),
    F("wheel_height_m", wheel_height),
    F("upper_vertical_stiffness_n_m", k_uz),
    F("upper_lateral_stiffness_n_m", k_uy),
    F("front_upper_damping_ns_m", c_u_front),
    F("rear_upper_damping_ns_m", c_u_rear),
    F("tyre_vertical_stiffness_n_m", k_lz),
    F("tyre_lateral_stiffness_n_m", k_ly),
    F("tyre_damping_ns_m", c_l),
    F("mass_kg", mass),
    F("stiffness_n_m", stiffness),
    F("damping_ns_m", damping),
    F("force_n", force),
    F("reference_area_m2", area),
    F("reference_height_m", ref_height),
    F("driver_ahead_m", driver_ahead),
    F("driver_across_m", driver_across),
    F("wheel_radius_m", wheel_radius),
    F("length_m", length),
    CYAML_FIELD_SEQUENCE("variants", CYAML_FLAG_OPTIONAL | CYAML_FLAG_POINTER, wvbi_vehicle_params, variants,
                         &variant_entry, 1, WVBI_VEHICLE_MAX_VARIANTS),
    CYAML_FIELD_END};

static const cyaml_schema_value_t param_schema = {
    CYAML_VALUE_MAPPING(CYAML_FLAG_POINTER, wvbi_vehicle_params, param_fields)};

static void log_to_buffer(cyaml_log_t level, void *ctx, const char *fmt, va_list args) {
  (void)level;
  char *buf = ctx;
  size_t n = strlen(buf);
  if (n < 900) vsnprintf(buf + n, 1000 - n, fmt, args);
}

int wvbi_vehicle_params_load(const char *path, wvbi_vehicle_params **out, wvbi_io_yaml_keys **keys, wvbi_error *err) {
  *out = NULL;
  if (keys) *keys = NULL;
  if (access(path, R_OK) != 0) return wvbi_error_set(err, WVBI_EINPUT, "%s: vehicle file not found", path);
  char log[1000] = "";
  cyaml_config_t cfg = {.log_fn = log_to_buffer,
                        .log_ctx = log,
                        .mem_fn = cyaml_mem,
                        .log_level = CYAML_LOG_ERROR,
                        .flags = CYAML_CFG_DEFAULT};
  size_t len = 0;
  char *text = wvbi_io_yaml_read(path, "a vehicle file", &len, err);
  if (!text) return err ? err->status : WVBI_EINPUT;
  const cyaml_err_t ce = (cyaml_err_t)wvbi_io_yaml_load(text, len, &cfg, &param_schema, (void **)out);
  /* libcyaml loads a stream without a document (empty, comments only) as NULL */
  if (ce == CYAML_OK && !*out) {
    free(text);
    return wvbi_error_set(err, WVBI_EINPUT,
                          "%s: empty vehicle file, expected a mapping of the keys of docs/vehicles.md "
                          "(topology: twelve-dof, quarter-car or moving-force, ...)",
                          path);
  }
  /* the checker of scenario files on this schema: its errors name line, column and key, libcyaml's do not */
  wvbi_io_yaml_keys *own = NULL;
  int rc = wvbi_io_yaml_check(path, text, len, &param_schema, &own, err);
  free(text);
  if (!rc && ce != CYAML_OK) {
    for (char *p = log; *p; p++)
      if (*p == '\n') *p = ' ';
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s: %s (%s)", path, cyaml_strerror(ce), log);
  }
  if (rc) {
    wvbi_vehicle_params_free(*out);
    *out = NULL;
  }
  if (!rc && keys)
    *keys = own;
  else
    wvbi_io_yaml_keys_free(own);
  return rc;
}

void wvbi_vehicle_params_free(wvbi_vehicle_params *p) {
  cyaml_config_t cfg = {.mem_fn = cyaml_mem, .log_level = CYAML_LOG_ERROR};
  if (p) cyaml_free(&cfg, &param_schema, p, 0);
}
