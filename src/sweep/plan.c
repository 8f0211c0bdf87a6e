/* The plan of a sweep: its scenarios (loaded, modes built), the axes of each
 * (command-line axes, else the scenario's own values), the results groups and
 * the cases in a fixed order: scenario, U, road, correlation, wheel radius,
 * driving speed. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sweep/sweep_impl.h"
#include "wvbi/adapt.h"

int sweep_exists(const char *path) { return access(path, F_OK) == 0; }

void sweep_path(const sweep_plan *p, size_t i, size_t r, const char *suffix, char *buf, size_t n) {
  snprintf(buf, n, "%s/r%04zu%s", p->cases[i].dir, r, suffix);
}

/* The driving speeds and surface options of scenario sc. */
static void scenario_axes(const wvbi_sweep_options *o, sweep_scn *sc) {
  const wvbi_scenario *s = sc->s;
  sc->convoy = s->traffic.kind == WVBI_TRAFFIC_CONVOY;
  if (!sc->convoy) {
    sc->n_v = 1;
    sc->v[0] = 0.0; /* the speeds come from the traffic */
  } else if (o->n_v) {
    sc->n_v = o->n_v;
    memcpy(sc->v, o->v, o->n_v * sizeof *o->v);
  } else if (s->analysis.n_speeds) {
    sc->n_v = s->analysis.n_speeds;
    memcpy(sc->v, s->analysis.speeds_kmh, sc->n_v * sizeof *sc->v);
  } else {
    sc->n_v = 1;
    sc->v[0] = s->traffic.convoy.speed_kmh;
  }
  const size_t nr = o->n_roads ? o->n_roads : 1, nc = o->n_corr ? o->n_corr : 1, nw = o->n_rw ? o->n_rw : 1;
  sc->n_opt = 0;
  for (size_t a = 0; a < nr; a++)
    for (size_t b = 0; b < nc; b++)
      for (size_t d = 0; d < nw; d++) {
        sweep_opt *op = &sc->opt[sc->n_opt++];
        snprintf(op->road, sizeof op->road, "%s", o->n_roads ? o->roads[a] : s->pavement.road);
        op->corr = o->n_corr ? o->corr[b] : s->pavement.correlation;
        op->rw = o->n_rw ? o->rw[d] : s->pavement.wheel_radius;
      }
}

/* A scenario file given twice (by any path to it) would give every case twice. */
static int distinct_files(const wvbi_sweep_options *o, wvbi_error *err) {
  for (size_t k = 0; k < o->n_scenarios; k++) {
    struct stat a;
    if (stat(o->scenarios[k], &a)) continue; /* the loader names the reason */
    for (size_t j = 0; j < k; j++) {
      struct stat b;
      if (!stat(o->scenarios[j], &b) && a.st_dev == b.st_dev && a.st_ino == b.st_ino)
        return wvbi_error_set(err, WVBI_EINPUT, "sweep: the scenario %s is given twice (also as %s)", o->scenarios[k],
                              o->scenarios[j]);
    }
  }
  return WVBI_OK;
}

static int load_scenarios(const wvbi_sweep_options *o, sweep_plan *p, wvbi_error *err) {
  p->scns = calloc(o->n_scenarios, sizeof *p->scns);
  if (!p->scns) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  p->n_scn = o->n_scenarios;
  int rc = distinct_files(o, err);
  if (rc) return rc;
  for (size_t k = 0; k < p->n_scn; k++) {
    sweep_scn *sc = &p->scns[k];
    rc = wvbi_scenario_load(o->scenarios[k], &sc->s, err);
    for (size_t j = 0; !rc && j < k; j++)
      if (!strcmp(p->scns[j].s->name, sc->s->name))
        rc = wvbi_scenario_error(sc->s, err, WVBI_EINPUT, "name",
                                 "'%s' is also the name of %s: the scenarios of a sweep need different names (their "
                                 "rows in cases.csv would be told apart by nothing else)",
                                 sc->s->name, p->scns[j].s->path);
    /* a stop that came between two CalculiX solves: not one more */
    if (!rc && o->stop && *o->stop)
      rc = wvbi_error_set(err, WVBI_EIO, "interrupted before the modes of %s", o->scenarios[k]);
    if (!rc) rc = wvbi_adapt_modes(sc->s, &sc->m, err);
    if (rc) return rc;
    if (o->seed_given) sc->s->analysis.seed = o->seed;
    if (sc->s->traffic.kind == WVBI_TRAFFIC_NONE)
      return wvbi_scenario_error(sc->s, err, WVBI_EINPUT, "traffic.kind", WVBI_STUDY_NO_TRAFFIC);
    scenario_axes(o, sc);
    /* every input of every case checked before anything runs */
    if ((rc = wvbi_study_check(sc->s, sc->m, sc->v, sc->n_v, err))) return rc;
  }
  return WVBI_OK;
}

static int make_cases(sweep_plan *p, wvbi_error *err) {
  const wvbi_sweep_options *o = p->o;
  size_t nc = 0, ng = 0;
  for (size_t k = 0; k < p->n_scn; k++) {
    nc += o->n_u * p->scns[k].n_opt * p->scns[k].n_v;
    ng += p->scns[k].n_opt;
  }
  p->cases = calloc(nc + 1, sizeof *p->cases);
  p->rcases = calloc(nc + 1, sizeof *p->rcases);
  p->groups = calloc(ng + 1, sizeof *p->groups);
  if (!p->cases || !p->rcases || !p->groups) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  for (size_t k = 0; k < p->n_scn; k++) {
    sweep_scn *sc = &p->scns[k];
    sc->group0 = p->n_groups;
    for (size_t q = 0; q < sc->n_opt; q++) {
      wvbi_results_group *g = &p->groups[p->n_groups++];
      g->scenario = sc->s->name;
      g->convoy = sc->convoy;
      snprintf(g->road, sizeof g->road, "%s", sc->opt[q].road);
      g->corr = sc->opt[q].corr;
      g->wheel_radius = sc->opt[q].rw;
    }
    for (size_t iu = 0; iu < o->n_u; iu++)
      for (size_t q = 0; q < sc->n_opt; q++)
        for (size_t iv = 0; iv < sc->n_v; iv++) {
          sweep_case *cs = &p->cases[p->n_cases];
          wvbi_results_case *rc = &p->rcases[p->n_cases++];
          *cs = (sweep_case){.scn = k, .iu = iu, .opt = q, .V = sc->v[iv]};
          const sweep_opt *op = &sc->opt[q];
          wvbi_core_snprintf(cs->label, sizeof cs->label, "%s_U%g_road%s_%s_rw%g%s%g", sc->s->name, o->u[iu], op->road,
                             wvbi_scenario_correlation_name(op->corr), op->rw, sc->convoy ? "_V" : "_", cs->V);
          *rc = (wvbi_results_case){.group = sc->group0 + q,
                                    .iu = iu,
                                    .V = cs->V,
                                    .seed = sc->s->analysis.seed,
                                    .auto_mask = sc->s->assessment.auto_mask,
                                    .target_w95 = sc->s->assessment.target_w95};
        }
  }
  return WVBI_OK;
}

/* The analysis files (r*.csv, r*.failed) of the case folders under cases/:
 * counted, or removed when clear. */
static size_t earlier_analyses(const char *out, int clear) {
  char cases[SWEEP_PATH + 16], dir[SWEEP_PATH + 300], path[SWEEP_PATH + 600];
  snprintf(cases, sizeof cases, "%s/cases", out);
  DIR *top = opendir(cases);
  if (!top) return 0;
  size_t n = 0;
  for (struct dirent *c; (c = readdir(top));) {
    if (c->d_name[0] == '.') continue;
    snprintf(dir, sizeof dir, "%s/%s", cases, c->d_name);
    DIR *d = opendir(dir);
    if (!d) continue;
    for (struct dirent *e; (e = readdir(d));) {
      const char *f = e->d_name;
      const size_t l = strlen(f);
      if (f[0] != 'r' || (l < 4 || (strcmp(f + l - 4, ".csv") && (l < 7 || strcmp(f + l - 7, ".failed"))))) continue;
      n++;
      if (clear) {
        snprintf(path, sizeof path, "%s/%s", dir, f);
        remove(path);
      }
    }
    closedir(d);
  }
  closedir(top);
  return n;
}

/* The output folder: refused when it holds the analyses of an earlier run or
 * sweep unless --resume (reuse those that match) or fresh (wvbi run: start
 * again); the traffic and history folders. */
static int make_folders(sweep_plan *p, wvbi_error *err) {
  const wvbi_sweep_options *o = p->o;
  if (!o->resume && earlier_analyses(o->out, o->fresh) && !o->fresh)
    return wvbi_error_set(err, WVBI_EINPUT,
                          "%s holds the analyses of an earlier sweep: add --resume to reuse those that match this one "
                          "(by content) and compute the rest, or choose another --out",
                          o->out);
  char d[SWEEP_PATH + 32];
  snprintf(d, sizeof d, "%s/traffic", o->out);
  int rc = wvbi_core_mkdir_p(d, err);
  int hist = 0;
  for (size_t k = 0; k < p->n_scn; k++)
    hist |= p->scns[k].s->output.n_vehicle_history || p->scns[k].s->output.n_deck_history;
  if (!rc && o->details && hist) {
    snprintf(d, sizeof d, "%s/histories", o->out);
    rc = wvbi_core_mkdir_p(d, err);
  }
  return rc;
}

int sweep_plan_make(const wvbi_sweep_options *o, sweep_plan *p, wvbi_error *err) {
  memset(p, 0, sizeof *p);
  p->o = o;
  p->rank = o->comm ? o->comm->rank : 0;
  p->size = o->comm ? o->comm->size : 1;
  if (!o->n_scenarios || !o->n_u || !o->out || !o->out[0] || !o->records)
    return wvbi_error_set(err, WVBI_EINPUT, "sweep: scenarios, wind speeds, records and an output folder are required");
  int rc = load_scenarios(o, p, err);
  if (!rc) rc = make_cases(p, err);
  /* the folder taken before anything in it is written or removed */
  if (!rc && p->rank == 0) rc = sweep_lock_take(o->out, &p->lock, err);
  if (!rc && p->rank == 0) rc = make_folders(p, err);
  int all = rc;
  sweep_bcast(p, &all);
  if (!rc && all) rc = wvbi_error_set(err, all, "sweep: rank 0 could not prepare the output folder %s", o->out);
  return rc;
}

wvbi_results_set sweep_plan_results(const sweep_plan *p) {
  return (wvbi_results_set){.n_groups = p->n_groups,
                            .groups = p->groups,
                            .n_u = p->o->n_u,
                            .u = p->o->u,
                            .n_cases = p->n_cases,
                            .cases = p->rcases};
}

void sweep_plan_free(sweep_plan *p) {
  for (size_t k = 0; p->scns && k < p->n_scn; k++) {
    sweep_scn *sc = &p->scns[k];
    for (size_t iu = 0; sc->study && iu < p->o->n_u; iu++) {
      if (!sc->study[iu]) continue;
      if (sc->study[iu]->s != sc->s) free(sc->study[iu]->s); /* the replaying copy */
      wvbi_study_free(sc->study[iu]);
    }
    free(sc->study);
    wvbi_bridge_modes_free(sc->m);
    wvbi_scenario_free(sc->s);
  }
  free(p->scns);
  free(p->cases);
  free(p->rcases);
  free(p->groups);
  sweep_lock_release(&p->lock);
  memset(p, 0, sizeof *p);
}
