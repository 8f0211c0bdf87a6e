/* One study (scenario at a mean wind speed): set-up shared by its records,
 * record inputs, and one analysis per (record, driving speed). */
#include <math.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study/study_impl.h"
#include "wvbi/adapt.h"
#include "wvbi/io.h"
#include "wvbi/study.h"
#include "wvbi/traffic.h"

int study_variants_load(wvbi_vehicle_registry *reg, size_t i, wvbi_error *err) {
  for (size_t k = 0; k < reg->models[i].n_variants; k++) {
    /* by the reference the model was asked by (a file's path), as the traffic asks for it */
    char name[sizeof reg->ref[0] + sizeof reg->models[0].variants[0].name + 1];
    snprintf(name, sizeof name, "%s@%s", reg->ref[i], reg->models[i].variants[k].name);
    if (!wvbi_vehicle_registry_get(reg, name, err)) return WVBI_EINPUT;
  }
  return WVBI_OK;
}

void wvbi_study_free(wvbi_study *st) {
  if (!st) return;
  wvbi_wind_factors_free(st->wind_factors);
  wvbi_wind_spec_free(&st->wind_spec);
  wvbi_aero_deck_free(st->aero);
  wvbi_pavement_spec_free(&st->surface_spec);
  free(st);
}

int wvbi_study_create(wvbi_scenario *s, const wvbi_modes *m, double U, wvbi_study **out, wvbi_error *err) {
  return wvbi_study_create_on_lanes(s, m, U, NULL, 0, out, err);
}

int wvbi_study_create_on_lanes(wvbi_scenario *s, const wvbi_modes *m, double U, const double *lane_e, size_t n_lanes,
                               wvbi_study **out, wvbi_error *err) {
  *out = NULL;
  wvbi_study *st = calloc(1, sizeof *st);
  if (!st) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  st->s = s;
  st->m = m;
  st->U = U;
  int rc;
  double t0 = wvbi_core_now();
  /* Vehicle models of the traffic and their wheel lines. */
  if (s->traffic.kind == WVBI_TRAFFIC_CONVOY) {
    if (!wvbi_vehicle_registry_get(&st->reg, s->traffic.convoy.model, err)) {
      rc = WVBI_EINPUT;
      goto fail;
    }
  } else {
    for (size_t i = 0; i < s->n_vehicle_map; i++)
      if (!wvbi_vehicle_registry_get(&st->reg, s->vehicle_map[i].model, err)) {
        rc = WVBI_EINPUT;
        goto fail;
      }
  }
  for (size_t i = 0, n = st->reg.n; i < n; i++)
    if ((rc = study_variants_load(&st->reg, i, err))) goto fail;
  /* The lane-to-wheel-line adapter: the road surface where the traffic's lanes are. */
  if (lane_e) {
    if (n_lanes > WVBI_MAX_ROAD_LANES) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "study: %zu lane positions, at most %d", n_lanes, WVBI_MAX_ROAD_LANES);
      goto fail;
    }
    if (n_lanes) memcpy(st->lane_e, lane_e, n_lanes * sizeof *lane_e);
    st->n_lanes = n_lanes;
  } else if (s->traffic.kind != WVBI_TRAFFIC_NONE &&
             (rc = wvbi_traffic_lanes(s, st->lane_e, WVBI_MAX_ROAD_LANES, &st->n_lanes, err))) {
    goto fail;
  }
  if ((rc = wvbi_study_surface_spec(st, s->pavement.road, s->pavement.correlation, s->pavement.wheel_radius,
                                    &st->surface_spec, err)))
    goto fail;
  /* Deck section and its wind forces at U. */
  double fit_res = 0;
  if ((rc = wvbi_adapt_deck_aero(s, &st->section, &st->rfa, &fit_res, err))) goto fail;
  if (fit_res > 0.05)
    wvbi_core_fprintf(stderr,
                      "wvbi: warning: %s: the rational fit of the flutter derivatives leaves %.0f %% residual\n",
                      s->bridge.flutter, 100 * sqrt(fit_res));
  if ((rc = wvbi_adapt_wind_spec(s, m, U, &st->wind_spec, err))) goto fail;
  /* Still air (U = 0): no deck wind forces (all are proportional to U^2) and no
   * wind record; the vehicles still feel the air of their own motion. */
  if (U > 0) {
    if ((rc = wvbi_aero_deck_create(m, &st->section, &st->rfa, s->wind.air_density, U, &st->aero, err))) goto fail;
    if ((rc = wvbi_wind_factors_create(&st->wind_spec, &st->wind_factors, err))) goto fail;
  }
  char curves[4096];
  if (s->assessment.pedestrian_curves[0])
    snprintf(curves, sizeof curves, "%s", s->assessment.pedestrian_curves);
  else
    snprintf(curves, sizeof curves, "%s/comfort/pedestrian.csv", wvbi_core_data_dir());
  if ((rc = wvbi_assess_ped_curves_load(curves, &st->curves, err))) goto fail;
  st->n_lines = 1;
  st->line_e[0] = 0.0;
  snprintf(st->line_name[0], sizeof st->line_name[0], "centre");
  for (size_t k = 0; k < s->deck.n_sidewalks && st->n_lines < 8; k++, st->n_lines++) {
    st->line_e[st->n_lines] = s->deck.sidewalk_e[k];
    snprintf(st->line_name[st->n_lines], sizeof st->line_name[0], "edge%u", (unsigned)(k + 1) % 100u);
  }
  st->seconds[0] = wvbi_core_now() - t0;
  *out = st;
  return WVBI_OK;
fail:
  wvbi_study_free(st);
  return rc;
}

int wvbi_study_surface_spec(const wvbi_study *st, const char *road, wvbi_correlation corr, double wheel_radius,
                            wvbi_surface_spec *out, wvbi_error *err) {
  double b[WVBI_VEHICLE_MAX_MODELS]; /* the wheel tracks of every vehicle model of the study */
  const size_t nb = wvbi_vehicle_registry_half_tracks(&st->reg, b);
  if (!st->n_lanes) return wvbi_adapt_surface_spec(st->s, road, corr, wheel_radius, b, nb, out, err);
  return wvbi_adapt_surface_spec_lanes(st->s, road, corr, wheel_radius, st->lane_e, st->n_lanes, b, nb, out, err);
}

void wvbi_study_record_free(wvbi_record *rec) {
  wvbi_wind_record_free(rec->wind);
  free(rec->buffeting);
  wvbi_pavement_surface_free(rec->surface);
  memset(rec, 0, sizeof *rec);
}

int wvbi_study_record_make(wvbi_study *st, uint64_t r, wvbi_record *rec, wvbi_error *err) {
  memset(rec, 0, sizeof *rec);
  rec->r = r;
  double t0 = wvbi_core_now();
  int rc = WVBI_OK;
  if (st->wind_factors) { /* U > 0 */
    rc = wvbi_wind_record_generate(st->wind_factors, r, &rec->wind, err);
    if (!rc) rc = wvbi_aero_deck_buffeting(st->aero, st->m, rec->wind, &rec->buffeting, err);
  }
  double t1 = wvbi_core_now();
  const int flat = st->surface_spec.gd0 == 0 && st->surface_spec.misalignment == 0; /* no surface at all */
  if (!rc && !flat) rc = wvbi_pavement_surface_generate(&st->surface_spec, r, &rec->surface, err);
  rec->seconds[0] = t1 - t0;
  rec->seconds[1] = wvbi_core_now() - t1;
  if (rc) wvbi_study_record_free(rec);
  return rc;
}

void wvbi_study_result_free(wvbi_analysis_result *r) {
  free(r->deck);
  memset(r, 0, sizeof *r);
}

/* Time histories (output.vehicle_history, output.deck_history_m). */
typedef struct history {
  wvbi_csv_writer veh, deck;
  int veh_open, deck_open;
  const wvbi_scenario *s;
  size_t step;
  unsigned char seen[64]; /* each of output.vehicle_history written at least once */
  double work[3 * 512];
} history;

/* Whether vehicle id's history is asked for, marked as seen. */
static int wants_vehicle(history *h, long id) {
  const wvbi_scenario *s = h->s;
  for (size_t i = 0; i < s->output.n_vehicle_history; i++)
    if (s->output.vehicle_history[i] == id) return h->seen[i] = 1;
  return 0;
}

static int history_step(void *ctx, const wvbi_engine *e) {
  history *h = ctx;
  if (h->step++ % h->s->output.history_every) return 0;
  const double t = wvbi_engine_time(e);
  if (h->veh_open)
    for (size_t sl = 0; sl < wvbi_engine_capacity(e); sl++) {
      const wvbi_engine_vehicle *v = wvbi_engine_vehicle_at(e, (long)sl);
      if (!v->active || !wants_vehicle(h, v->id)) continue;
      wvbi_csv_writer *w = &h->veh;
      wvbi_io_csv_field_double_prec(w, t, 10);
      wvbi_io_csv_field_long(w, v->id);
      wvbi_io_csv_field_double_prec(w, v->x, 10);
      for (size_t i = 0; i < 12; i++) wvbi_io_csv_field_double_prec(w, i < v->model->n_dof ? v->q[i] : 0.0, 8);
      for (size_t c = 0; c < 4; c++) wvbi_io_csv_field_double_prec(w, c < v->model->n_contacts ? v->Fz[c] : 0.0, 8);
      for (size_t c = 0; c < 4; c++) wvbi_io_csv_field_double_prec(w, c < v->model->n_contacts ? v->Fy[c] : 0.0, 8);
      wvbi_io_csv_field_double_prec(w, v->a_driver[0], 8);
      wvbi_io_csv_field_double_prec(w, v->a_driver[1], 8);
      wvbi_io_csv_field_double_prec(w, v->side_force, 8);
      for (size_t c = 0; c < 4; c++) wvbi_io_csv_field_double_prec(w, c < v->model->n_contacts ? v->road[c] : 0.0, 8);
      wvbi_io_csv_end_row(w);
    }
  if (h->deck_open)
    for (size_t k = 0; k < h->s->output.n_deck_history; k++) {
      double d[3], a[2];
      wvbi_engine_deck_response(e, h->s->output.deck_history[k], 0.0, d, a, h->work);
      wvbi_csv_writer *w = &h->deck;
      wvbi_io_csv_field_double_prec(w, t, 10);
      wvbi_io_csv_field_double_prec(w, h->s->output.deck_history[k], 10);
      for (int c = 0; c < 3; c++) wvbi_io_csv_field_double_prec(w, d[c], 8);
      for (int c = 0; c < 2; c++) wvbi_io_csv_field_double_prec(w, a[c], 8);
      wvbi_io_csv_end_row(w);
    }
  return 0;
}

static int history_open(history *h, const wvbi_scenario *s, const char *prefix, size_t n_modes, wvbi_error *err) {
  memset(h, 0, sizeof *h);
  h->s = s;
  if (3 * n_modes > sizeof h->work / sizeof h->work[0])
    return wvbi_error_set(err, WVBI_EINPUT, "time histories: too many modes");
  char path[4200];
  if (s->output.n_vehicle_history) {
    snprintf(path, sizeof path, "%svehicle_history.csv", prefix);
    int rc = wvbi_io_csv_open(&h->veh, path, err);
    if (rc) return rc;
    h->veh_open = 1;
    static const char *dof[12] = {"y", "z", "roll", "pitch", "yw1", "yw2", "yw3", "yw4", "zw1", "zw2", "zw3", "zw4"};
    wvbi_io_csv_field_str(&h->veh, "t_s");
    wvbi_io_csv_field_str(&h->veh, "vehicle_id");
    wvbi_io_csv_field_str(&h->veh, "x_m");
    for (int i = 0; i < 12; i++) wvbi_io_csv_field_str(&h->veh, dof[i]);
    const char *rest[] = {"Fz_1",      "Fz_2",      "Fz_3",         "Fz_4", "Fy_1", "Fy_2", "Fy_3", "Fy_4",
                          "ay_driver", "az_driver", "side_force_n", "r_1",  "r_2",  "r_3",  "r_4"};
    for (size_t i = 0; i < sizeof rest / sizeof rest[0]; i++) wvbi_io_csv_field_str(&h->veh, rest[i]);
    wvbi_io_csv_end_row(&h->veh);
  }
  if (s->output.n_deck_history) {
    snprintf(path, sizeof path, "%sdeck_history.csv", prefix);
    int rc = wvbi_io_csv_open(&h->deck, path, err);
    if (rc) return rc;
    h->deck_open = 1;
    const char *cols[] = {"t_s", "x_m", "p_m", "h_m", "alpha_rad", "ay_ms2", "az_ms2"};
    for (size_t i = 0; i < 7; i++) wvbi_io_csv_field_str(&h->deck, cols[i]);
    wvbi_io_csv_end_row(&h->deck);
  }
  return WVBI_OK;
}

/* A SUMO vehicle's number is known only as the run meets it (the check
 * holds a convoy's and a replay's to theirs): one that never came says so. */
static int history_close(history *h, int ok, wvbi_error *err) {
  int rc = WVBI_OK;
  for (size_t i = 0; ok && h->veh_open && i < h->s->output.n_vehicle_history; i++)
    if (!h->seen[i])
      fprintf(stderr,
              "wvbi: warning: %s: output.vehicle_history[%zu]: vehicle %ld was never on the road: no rows in %s\n",
              h->s->path, i, h->s->output.vehicle_history[i], h->veh.path);
  if (h->veh_open) {
    if (ok)
      rc = wvbi_io_csv_close(&h->veh, err);
    else
      wvbi_io_csv_abort(&h->veh);
  }
  if (h->deck_open) {
    if (ok && !rc)
      rc = wvbi_io_csv_close(&h->deck, err);
    else
      wvbi_io_csv_abort(&h->deck);
  }
  return rc;
}

typedef struct collect {
  wvbi_analysis_result *res;
  const wvbi_analysis_hooks *hooks;
} collect;

static int collect_vehicle(void *ctx, const wvbi_vehicle_result *r) {
  collect *c = ctx;
  double *pk = c->res->peak;
  pk[WVBI_RATIO_ACCIDENT] = fmax(pk[WVBI_RATIO_ACCIDENT], r->eta_accident);
  pk[WVBI_RATIO_OVERTURNING] = fmax(pk[WVBI_RATIO_OVERTURNING], r->eta_overturning);
  pk[WVBI_RATIO_SIDESLIP] = fmax(pk[WVBI_RATIO_SIDESLIP], r->eta_sideslip);
  pk[WVBI_RATIO_COMFORT_CENTROID] = fmax(pk[WVBI_RATIO_COMFORT_CENTROID], r->eta_comfort_centroid);
  pk[WVBI_RATIO_COMFORT_DRIVER] = fmax(pk[WVBI_RATIO_COMFORT_DRIVER], r->eta_comfort_driver);
  c->res->n_vehicles++;
  c->res->lost_contact += r->lost_contact;
  return c->hooks && c->hooks->on_vehicle ? c->hooks->on_vehicle(c->hooks->ctx, r) : 0;
}

static int stop_check(void *ctx, const wvbi_engine *e) {
  (void)e;
  const volatile int *stop = ctx;
  return stop && *stop;
}

/* The pedestrian ratios along the deck (Eq. 15) and their peaks over it. */
static int deck_ratios(const wvbi_study *st, wvbi_assess *as, wvbi_analysis_result *out, wvbi_error *err) {
  const size_t n = st->n_lines * st->m->n_nodes;
  out->deck = calloc(n * 4, sizeof *out->deck);
  if (!out->deck) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  const int rc = wvbi_assess_deck(as, out->deck, err);
  if (rc) return rc;
  for (size_t i = 0; i < n; i++) {
    out->peak[WVBI_RATIO_PED_LATERAL] = fmax(out->peak[WVBI_RATIO_PED_LATERAL], out->deck[i * 4 + 0]);
    out->peak[WVBI_RATIO_PED_VERTICAL] = fmax(out->peak[WVBI_RATIO_PED_VERTICAL], out->deck[i * 4 + 1]);
  }
  return WVBI_OK;
}

int wvbi_study_analyse(wvbi_study *st, const wvbi_record *rec, double speed_kmh, const wvbi_analysis_hooks *hooks,
                       wvbi_analysis_result *out, wvbi_error *err) {
  memset(out, 0, sizeof *out);
  const wvbi_scenario *s = st->s;
  wvbi_traffic_source src = {0};
  wvbi_engine *e = NULL;
  wvbi_assess *as = NULL;
  history hist = {0};
  int hist_open = 0;
  int rc = WVBI_OK;
  switch (s->traffic.kind) {
  case WVBI_TRAFFIC_CONVOY: rc = wvbi_traffic_convoy_create(s, speed_kmh, &src, err); break;
  case WVBI_TRAFFIC_SUMO: rc = wvbi_traffic_sumo_create(s, st->U, &src, err); break;
  case WVBI_TRAFFIC_REPLAY: rc = wvbi_traffic_replay_create(s, s->traffic.replay, &src, err); break;
  default: rc = wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.kind: none: there is no traffic to analyse", s->path);
  }
  if (rc) return rc;
  double t_end = src.ops->end_time(src.state);
  if (s->analysis.duration > 0 && s->analysis.duration < t_end) t_end = s->analysis.duration;
  if (t_end > s->wind.duration + 1e-9) {
    rc = wvbi_error_set(err, WVBI_EINPUT,
                        "%s: wind.duration_s: the traffic needs %.1f s at %g km/h but the wind record lasts %g s",
                        s->path, t_end, speed_kmh, s->wind.duration);
    goto done;
  }
  const size_t steps = (size_t)ceil(t_end / s->analysis.dt) + 2;
  wvbi_engine_config cfg = {.modes = st->m,
                            .aero = st->aero,
                            .buffeting = rec->buffeting,
                            .buffeting_steps = rec->wind ? rec->wind->n_steps : 0,
                            .wind = rec->wind,
                            .surface = rec->surface,
                            .surface_spec = rec->surface_spec ? rec->surface_spec : &st->surface_spec,
                            .dt = s->analysis.dt,
                            .beta = s->analysis.newmark_beta,
                            .gamma = s->analysis.newmark_gamma,
                            .rho = s->wind.air_density,
                            .tol = s->analysis.coupling_tol,
                            .max_iter = s->analysis.coupling_max_iter,
                            .max_vehicles = src.ops->max_vehicles(src.state) + 1};
  if ((rc = wvbi_engine_create(&cfg, &e, err))) goto done;
  wvbi_engine_init(e, 0.0, NULL, NULL);
  collect col = {out, hooks};
  wvbi_assess_config acfg = {.friction = s->assessment.friction,
                             .a_adm = s->assessment.a_adm_vehicle,
                             .dt = s->analysis.dt,
                             .max_vehicles = cfg.max_vehicles,
                             .max_steps = steps,
                             .modes = st->m,
                             .curves = &st->curves,
                             .factor = {s->assessment.ped_factor[0], s->assessment.ped_factor[1]},
                             .n_lines = st->n_lines,
                             .on_vehicle = collect_vehicle,
                             .ctx = &col};
  memcpy(acfg.line_e, st->line_e, sizeof acfg.line_e);
  if ((rc = wvbi_assess_create(&acfg, &as, err))) goto done;
  wvbi_traffic_observer obs[3];
  memset(obs, 0, sizeof obs);
  obs[0] = wvbi_assess_observer(as);
  size_t n_obs = 1;
  if (hooks && hooks->history_prefix && (s->output.n_vehicle_history || s->output.n_deck_history)) {
    if ((rc = history_open(&hist, s, hooks->history_prefix, st->m->n_modes, err))) goto done;
    hist_open = 1;
    obs[n_obs++] = (wvbi_traffic_observer){&hist, NULL, history_step, NULL};
  }
  if (hooks && hooks->stop) obs[n_obs++] = (wvbi_traffic_observer){(void *)hooks->stop, NULL, stop_check, NULL};
  double t0 = wvbi_core_now(), t_dynamics = -1.0, t_assessed = 0.0; /* the ends of the phases */
  int deck_done = 0;
#ifdef _OPENMP
  if (hooks && hooks->threads > 1 && s->traffic.kind != WVBI_TRAFFIC_SUMO) {
    /* this thread runs the traffic (a live SUMO stays in its own thread: not
     * here), the other assesses the comfort of the trips that ended; a team
     * of one (nested in a parallel region, a thread limit) assesses them at
     * their exits, as it would queue every trip's records until the end */
#pragma omp parallel num_threads(2)
#pragma omp master
    {
      const int two = omp_get_num_threads() > 1;
      if (two && wvbi_assess_defer(as)) rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
      if (!rc) rc = wvbi_traffic_run(e, &src, &st->reg, t_end, obs, n_obs, err);
      t_dynamics = wvbi_core_now();
      /* the deck while the other thread finishes the last trips */
      if (!rc && two) {
        rc = deck_ratios(st, as, out, err);
        deck_done = 1;
      }
      if (wvbi_assess_flush(as) && !rc) rc = wvbi_error_set(err, WVBI_EIO, "an observer stopped the run");
      t_assessed = wvbi_core_now();
    }
  } else
#endif
    rc = wvbi_traffic_run(e, &src, &st->reg, t_end, obs, n_obs, err);
  if (t_dynamics < 0) t_dynamics = wvbi_core_now();
  out->seconds[0] = t_dynamics - t0;
  if (rc) goto done;
  if (out->n_vehicles == 0 && (s->traffic.kind == WVBI_TRAFFIC_SUMO || s->traffic.kind == WVBI_TRAFFIC_REPLAY)) {
    /* no vehicle is not "ratios of 0": the window is empty (a sumocfg's begin, a short window, a closed road) */
    rc = wvbi_error_set(err, WVBI_EEMPTY,
                        "%s: no vehicle was on the modelled road in the analysis window (%g s from SUMO's begin + "
                        "traffic.warmup_s): an empty window has no vehicle ratios",
                        s->path, t_end);
    goto done;
  }
  out->steps_at_max_iter = wvbi_engine_unconverged_steps(e, NULL);
  if (src.ops->report) src.ops->report(src.state, out->traffic_report, sizeof out->traffic_report);
  out->duration = t_end;
  if (deck_done) { /* beside the last trips' comfort: the time until both were done */
    out->seconds[1] = t_assessed - t_dynamics;
  } else {
    t0 = wvbi_core_now();
    if ((rc = deck_ratios(st, as, out, err))) goto done;
    out->seconds[1] = wvbi_core_now() - t0;
  }
done:
  if (hist_open) {
    int hrc = history_close(&hist, rc == WVBI_OK, rc ? NULL : err);
    if (!rc) rc = hrc;
  }
  if (rc) wvbi_study_result_free(out);
  wvbi_assess_free(as);
  wvbi_engine_free(e);
  wvbi_traffic_source_free(&src);
  return rc;
}
