/* Private to the vehicle module: raw parameters of a vehicle file. */
#ifndef WVBI_VEHICLE_IMPL_H
#define WVBI_VEHICLE_IMPL_H

#include "wvbi/io.h" /* the keys' positions, as in scenario files */
#include "wvbi/vehicle.h"

/* One entry of a vehicle file's variants (payload and body). */
typedef struct wvbi_vehicle_variant_params {
  char *name;
  double probability;
  double *payload_kg, *payload_height_m, *payload_length_m, *payload_width_m, *payload_depth_m;
  double *reference_area_m2;
} wvbi_vehicle_variant_params;

typedef struct wvbi_vehicle_params {
  char *topology, *description, *aero;
  double *body_mass, *pitch_inertia, *roll_inertia, *front_wheel_mass, *rear_wheel_mass;
  double *front_axle, *rear_axle, *half_track, *suspension_height, *wheel_height;
  double *k_uz, *k_uy, *c_u_front, *c_u_rear, *k_lz, *k_ly, *c_l;
  double *mass, *stiffness, *damping, *force;
  double *area, *ref_height, *driver_ahead, *driver_across, *wheel_radius, *length;
  wvbi_vehicle_variant_params *variants;
  unsigned variants_count;
} wvbi_vehicle_params;

/* Loads and checks a vehicle file against its schema (types, unknown keys,
 * finite numbers), errors at file:line:col: key. keys (may be NULL) receives
 * the positions of its keys for later errors (wvbi_io_yaml_keys_free). */
int wvbi_vehicle_params_load(const char *path, wvbi_vehicle_params **out, wvbi_io_yaml_keys **keys, wvbi_error *err);
void wvbi_vehicle_params_free(wvbi_vehicle_params *p);

#endif
