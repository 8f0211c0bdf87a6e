/* Private to the study module: what check.c and study.c share. */
#ifndef WVBI_STUDY_IMPL_H
#define WVBI_STUDY_IMPL_H

#include "wvbi/vehicle.h"

/* Every variant of model i of reg (each "<its reference>@<variant>"), loaded
 * now: a study's records then only read the registry, and a check finds
 * what a variant's build refuses. */
int study_variants_load(wvbi_vehicle_registry *reg, size_t i, wvbi_error *err);

#endif
