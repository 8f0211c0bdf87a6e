/* The vehicle models of a study, loaded once and looked up by name. */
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
    wvbi_error_set(err, WVBI_EINPUT, "vehicle model: a name or path of at most %zu characters, found %zu", sizeof r->ref[0] - 1,
                   strlen(name));
    return NULL;
  }
  if (wvbi_vehicle_model_load(name, &r->models[r->n], err)) return NULL;
  snprintf(r->ref[r->n], sizeof r->ref[0], "%s", name);
  return &r->models[r->n++];
}
