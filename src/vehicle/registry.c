/* The vehicle models of a study, loaded once and looked up by name. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "wvbi/vehicle.h"

const wvbi_vehicle_model *wvbi_vehicle_registry_get(wvbi_vehicle_registry *r, const char *name, wvbi_error *err) {
  for (size_t i = 0; i < r->n; i++)
    if (strcmp(r->ref[i], name) == 0) return &r->models[i];
  if (r->n == sizeof r->models / sizeof r->models[0]) {
    wvbi_error_set(err, WVBI_EINPUT, "more than %zu vehicle models", r->n);
    return NULL;
  }
  if (strlen(name) >= sizeof r->ref[0]) {
    wvbi_error_set(err, WVBI_EINPUT, "vehicle model: a name or path of at most %zu characters, found %zu",
                   sizeof r->ref[0] - 1, strlen(name));
    return NULL;
  }
  if (wvbi_vehicle_model_load(name, &r->models[r->n], err)) return NULL;
  snprintf(r->ref[r->n], sizeof r->ref[0], "%s", name);
  return &r->models[r->n++];
}

size_t wvbi_vehicle_registry_half_tracks(const wvbi_vehicle_registry *r, double b[WVBI_VEHICLE_MAX_MODELS]) {
  size_t nb = 0;
  for (size_t i = 0; i < r->n; i++) {
    int seen = 0;
    for (size_t k = 0; k < nb; k++) seen |= fabs(b[k] - r->models[i].half_track) < 1e-9;
    if (!seen) b[nb++] = r->models[i].half_track;
  }
  if (!nb) b[nb++] = 1.1;
  return nb;
}
