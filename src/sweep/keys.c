/* The folders of a sweep's cases, keyed by the content of everything that
 * determines their analyses: reuse (--resume) happens only on a matching key,
 * so a changed scenario, vehicle file, mode set or code version is never
 * mistaken for the old one, and two cases never share a folder. */
#include <stdio.h>
#include <string.h>

#include "sweep/sweep_impl.h"

static void hash_modes(wvbi_hash *h, const wvbi_modes *m) {
  wvbi_core_hash_str(h, "modes");
  wvbi_core_hash_bytes(h, &m->n_nodes, sizeof m->n_nodes);
  wvbi_core_hash_bytes(h, &m->n_modes, sizeof m->n_modes);
  wvbi_core_hash_bytes(h, m->x, m->n_nodes * sizeof *m->x);
  wvbi_core_hash_bytes(h, m->freq_hz, m->n_modes * sizeof *m->freq_hz);
  wvbi_core_hash_bytes(h, m->damping, m->n_modes * sizeof *m->damping);
  wvbi_core_hash_bytes(h, m->phi, m->n_modes * m->n_nodes * 3 * sizeof *m->phi);
}

/* What every case of a scenario shares. */
static int scenario_hash(const sweep_scn *sc, wvbi_hash *h, wvbi_error *err) {
  const wvbi_scenario *s = sc->s;
  wvbi_core_hash_init(h);
  wvbi_core_hash_str(h, "wvbi physics");
  const int version = WVBI_PHYSICS_VERSION;
  wvbi_core_hash_bytes(h, &version, sizeof version);
  int rc = wvbi_core_hash_file(h, s->path, err);
  char seed[32];
  snprintf(seed, sizeof seed, "%llu", (unsigned long long)s->analysis.seed);
  wvbi_core_hash_str(h, seed);
  hash_modes(h, sc->m);
  const wvbi_vehicle_registry *reg = &sc->study[0]->reg;
  for (size_t i = 0; i < reg->n && !rc; i++) {
    wvbi_core_hash_str(h, reg->ref[i]);
    rc = wvbi_core_hash_file(h, reg->models[i].file, err);
    if (!rc && reg->models[i].aero_file[0]) rc = wvbi_core_hash_file(h, reg->models[i].aero_file, err);
  }
  char curves[4096];
  if (s->assessment.pedestrian_curves[0])
    snprintf(curves, sizeof curves, "%s", s->assessment.pedestrian_curves);
  else
    snprintf(curves, sizeof curves, "%s/comfort/pedestrian.csv", wvbi_core_data_dir());
  if (!rc) rc = wvbi_core_hash_file(h, curves, err);
  if (!rc && strcmp(s->bridge.flutter, "flat-plate") != 0) rc = wvbi_core_hash_file(h, s->bridge.flutter, err);
  if (!rc && s->traffic.kind == WVBI_TRAFFIC_REPLAY) rc = wvbi_core_hash_file(h, s->traffic.replay, err);
  return rc;
}

/* The recording of policy state pol of a SUMO scenario by its content: its
 * digest (once per file, not once per case: a peak hour's is 68 MB). */
static int recording_digest(const sweep_scn *sc, int pol, uint64_t dig[2][3], int *made, wvbi_error *err) {
  if (made[pol]) return WVBI_OK;
  size_t len = 0;
  const int rc = wvbi_core_digest_file(sc->replay[pol], dig[pol], &len, err);
  dig[pol][2] = (uint64_t)len;
  made[pol] = !rc;
  return rc;
}

int sweep_case_keys(sweep_plan *p, wvbi_error *err) {
  const wvbi_sweep_options *o = p->o;
  int rc = WVBI_OK;
  for (size_t k = 0; k < p->n_scn && !rc; k++) {
    const sweep_scn *sc = &p->scns[k];
    wvbi_hash base;
    if ((rc = scenario_hash(sc, &base, err))) break;
    uint64_t dig[2][3];
    int made[2] = {0, 0};
    for (size_t i = 0; i < p->n_cases && !rc; i++) {
      sweep_case *cs = &p->cases[i];
      if (cs->scn != k) continue;
      wvbi_hash h = base;
      const sweep_opt *op = &sc->opt[cs->opt];
      wvbi_core_hash_str(&h, "case");
      wvbi_core_hash_double(&h, o->u[cs->iu]);
      wvbi_core_hash_str(&h, op->road);
      wvbi_core_hash_str(&h, wvbi_scenario_correlation_name(op->corr));
      wvbi_core_hash_double(&h, op->rw);
      wvbi_core_hash_double(&h, cs->V);
      if (sc->s->traffic.kind == WVBI_TRAFFIC_SUMO) { /* the recording it replays */
        const int pol = sc->study[cs->iu]->s->traffic.replay == sc->replay[1];
        if (!(rc = recording_digest(sc, pol, dig, made, err))) {
          wvbi_core_hash_str(&h, "recording");
          wvbi_core_hash_bytes(&h, dig[pol], sizeof dig[pol]);
        }
      }
      char hex[33];
      wvbi_core_hash_hex(&h, hex);
      snprintf(cs->dir, sizeof cs->dir, "%s/cases/%s_%s", o->out, cs->label, hex);
      if (!rc && p->rank == 0) rc = wvbi_core_mkdir_p(cs->dir, err);
    }
  }
  int all = rc;
  sweep_bcast(p, &all);
  if (!rc && all) rc = wvbi_error_set(err, all, "sweep: rank 0 could not make the case folders");
  sweep_barrier(p);
  return rc;
}
