/* wvbi_sweep_run: plan (plan.c), execute (exec.c), aggregate (aggregate.c). */
#include <stdlib.h>
#include <string.h>

#include "sweep/sweep_impl.h"

int wvbi_sweep_run(const wvbi_sweep_options *o, wvbi_sweep_report *rep, wvbi_error *err) {
  memset(rep, 0, sizeof *rep);
  sweep_plan p;
  const double t0 = wvbi_core_now();
  int rc = sweep_plan_make(o, &p, err);
  p.t_start = t0;
  if (!rc) rc = sweep_estimate(&p, err);
  if (!rc) rc = sweep_exec(&p, rep, err);
  if (!rc && p.rank == 0 && !o->setup_only) rc = sweep_write_results(&p, rep, err);
  if (o->comm) {
    int all = rc;
    sweep_bcast(&p, &all);
    if (!rc && all) rc = wvbi_error_set(err, all, "sweep: rank 0 could not write the results");
  }
  sweep_plan_free(&p);
  return rc;
}

void wvbi_sweep_report_free(wvbi_sweep_report *rep) {
  wvbi_results_set_free(&rep->results);
  free(rep->groups);
  free(rep->cases);
  free(rep->u);
  free(rep->scenario_names);
  memset(rep, 0, sizeof *rep);
}
