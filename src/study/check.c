/* Everything an analysis will need of its inputs, checked before any is run
 * (`wvbi check`, and a sweep's plan): what passes does not fail later for an
 * input reason. Errors name the scenario file, line, column and key. */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "study/study_impl.h"
#include "wvbi/adapt.h"
#include "wvbi/study.h"
#include "wvbi/traffic.h"

/* The vehicle models the traffic names, each loaded (its file read and
 * checked) with every variant, as a study loads them. */
static int check_vehicles(const wvbi_scenario *s, wvbi_vehicle_registry *reg, wvbi_error *err) {
  wvbi_error e = {0};
  if (s->traffic.kind == WVBI_TRAFFIC_CONVOY) {
    const wvbi_vehicle_model *m = wvbi_vehicle_registry_get(reg, s->traffic.convoy.model, &e);
    if (!m || study_variants_load(reg, reg->n - 1, &e))
      return wvbi_scenario_error(s, err, WVBI_EINPUT, "traffic.convoy.model", "%s", e.msg);
    /* the spacing is from one vehicle's centroid to the next: shorter than a vehicle, they overlap */
    if (s->traffic.convoy.count > 1 && s->traffic.convoy.spacing < m->length)
      return wvbi_scenario_error(s, err, WVBI_EINPUT, "traffic.convoy.spacing_m",
                                 "expected at least the length of the convoy's vehicle, %s, %g m long (vehicles would "
                                 "overlap), found %g",
                                 m->name, m->length, s->traffic.convoy.spacing);
    return WVBI_OK;
  }
  for (size_t i = 0; i < s->n_vehicle_map; i++) {
    const size_t before = reg->n;
    const wvbi_vehicle_model *m = wvbi_vehicle_registry_get(reg, s->vehicle_map[i].model, &e);
    if (!m || (reg->n > before && study_variants_load(reg, before, &e))) {
      char key[64];
      snprintf(key, sizeof key, "vehicles[%zu].model", i);
      return wvbi_scenario_error(s, err, WVBI_EINPUT, key, "%s", e.msg);
    }
  }
  return WVBI_OK;
}

/* The convoy, at every driving speed, must fit in the wind record. */
static int check_convoy(const wvbi_scenario *s, const double *speeds, size_t n, wvbi_error *err) {
  for (size_t i = 0; i < n; i++) {
    wvbi_traffic_source src;
    int rc = wvbi_traffic_convoy_create(s, speeds[i], &src, err);
    if (rc) return rc;
    double t_end = src.ops->end_time(src.state);
    wvbi_traffic_source_free(&src);
    if (s->analysis.duration > 0 && s->analysis.duration < t_end) t_end = s->analysis.duration;
    if (t_end > s->wind.duration + 1e-9)
      return wvbi_scenario_error(s, err, WVBI_EINPUT, "wind.duration_s",
                                 "the traffic needs %.1f s at %g km/h but the wind record lasts %g s", t_end, speeds[i],
                                 s->wind.duration);
  }
  return WVBI_OK;
}

/* A replay file read whole and stepped through, so that every vehicle type
 * in it is mapped to a model; *n_vehicles its vehicles. */
static int check_replay(const wvbi_scenario *s, long *n_vehicles, wvbi_error *err) {
  wvbi_traffic_source src;
  int rc = wvbi_traffic_replay_create(s, s->traffic.replay, &src, err);
  if (rc) return rc;
  const size_t cap = src.ops->max_vehicles(src.state);
  wvbi_traffic_vehicle *buf = malloc((cap ? cap : 1) * sizeof *buf);
  const double t_end = src.ops->end_time(src.state);
  if (!buf) rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  for (double t = 0; !rc && t <= t_end + 1e-9; t += 0.1) {
    const long k = src.ops->at(src.state, t, buf, cap, err);
    if (k < 0) rc = (int)k;
    for (long i = 0; i < k; i++)
      if (buf[i].id > *n_vehicles) *n_vehicles = buf[i].id;
  }
  free(buf);
  wvbi_traffic_source_free(&src);
  return rc;
}

/* An error of the traffic module ("<scenario>: <key>: ...", or any text)
 * as the scenario's, at its key's line and column: key, else key0. */
static int traffic_error(const wvbi_scenario *s, const char *key0, const char *msg, wvbi_error *err) {
  const size_t n = strlen(s->path);
  if (strncmp(msg, s->path, n) == 0 && msg[n] == ':' && msg[n + 1] == ' ') msg += n + 2;
  char key[128];
  const char *colon = strstr(msg, ": ");
  const size_t k = colon ? (size_t)(colon - msg) : 0;
  if (k && k < sizeof key && strncmp(msg, key0, strlen(key0)) == 0 && !memchr(msg, ' ', k)) {
    memcpy(key, msg, k);
    key[k] = '\0';
    return wvbi_scenario_error(s, err, WVBI_EINPUT, key, "%s", colon + 2);
  }
  return wvbi_scenario_error(s, err, WVBI_EINPUT, key0, "%s", msg);
}

/* output.vehicle_history: numbers of the traffic's vehicles, 1 to n (a
 * convoy's count, a replay's vehicles; SUMO's are known only as it runs, and
 * the run warns of one that never came). */
static int check_history(const wvbi_scenario *s, long n, wvbi_error *err) {
  for (size_t i = 0; i < s->output.n_vehicle_history; i++) {
    const long id = s->output.vehicle_history[i];
    if (id >= 1 && id <= n) continue;
    char key[64];
    snprintf(key, sizeof key, "output.vehicle_history[%zu]", i);
    if (n == LONG_MAX)
      return wvbi_scenario_error(s, err, WVBI_EINPUT, key, "expected a vehicle's number, 1 or more, found %ld", id);
    return wvbi_scenario_error(s, err, WVBI_EINPUT, key, "expected a vehicle's number, 1 to %ld (the %s's), found %ld",
                               n, s->traffic.kind == WVBI_TRAFFIC_CONVOY ? "convoy" : "recording", id);
  }
  return WVBI_OK;
}

/* The files a SUMO configuration names (net-file, route-files,
 * additional-files: value="a.xml,b.xml"), relative to its folder. */
static int check_sumocfg(const wvbi_scenario *s, wvbi_error *err) {
  size_t len = 0;
  char *text = wvbi_core_read_file(s->traffic.sumocfg, &len, err);
  if (!text) return wvbi_scenario_error(s, err, WVBI_EINPUT, "traffic.sumocfg", "%s", err ? err->msg : "cannot read");
  char *dir = wvbi_core_dirname(s->traffic.sumocfg);
  int rc = WVBI_OK;
  static const char *tags[3] = {"<net-file", "<route-files", "<additional-files"};
  for (int k = 0; k < 3 && !rc; k++)
    for (const char *p = strstr(text, tags[k]); p && !rc; p = strstr(p + 1, tags[k])) {
      const char *v = strstr(p, "value=\"");
      const char *close = strchr(p, '>');
      if (!v || (close && v > close)) continue;
      v += 7;
      const char *end = strchr(v, '"');
      for (const char *a = v; end && a < end && !rc;) {
        const char *b = a;
        while (b < end && *b != ',' && *b != ' ') b++;
        if (b > a) {
          char name[4096];
          snprintf(name, sizeof name, "%.*s", (int)(b - a), a);
          char *path = wvbi_core_path_join(dir, name);
          if (!path || access(path, R_OK) != 0)
            rc = wvbi_scenario_error(s, err, WVBI_EINPUT, "traffic.sumocfg", "%s names %s (%s), which cannot be read",
                                     s->traffic.sumocfg, name, path ? path : "?");
          free(path);
        }
        a = b + 1;
      }
    }
  free(dir);
  free(text);
  return rc;
}

/* A SUMO scenario's road lane whose wheel lines fall off the deck: the SUMO
 * lanes it was made of, at bridge.axis with its line and column (err holds
 * the pavement's words, replaced when the lanes are found). */
static int off_deck_lanes(const wvbi_study *st, wvbi_error *err) {
  const wvbi_scenario *s = st->s;
  double b[WVBI_VEHICLE_MAX_MODELS];
  const size_t nb = wvbi_vehicle_registry_half_tracks(&st->reg, b);
  double bmax = 0;
  for (size_t q = 0; q < nb; q++) bmax = fmax(bmax, b[q]);
  size_t at = st->n_lanes;
  for (size_t i = 0; i < st->n_lanes && at == st->n_lanes; i++)
    if (fabs(st->lane_e[i]) + bmax > 0.5 * s->deck.width) at = i;
  if (at == st->n_lanes) return WVBI_EINPUT;
  wvbi_traffic_net net = {0};
  wvbi_traffic_map *map = NULL;
  wvbi_error e = {0};
  char lanes[1024] = "";
  size_t n = 0, shown = 0;
  if (!wvbi_traffic_net_load(s, &net, NULL, &e) && !wvbi_traffic_map_build(s, &net, &map, &e)) {
    const int road = wvbi_traffic_map_road_lane(map, st->lane_e[at]);
    for (size_t l = 0; l < map->n_lanes; l++) {
      const wvbi_traffic_lane *ln = &map->lanes[l];
      if (ln->road_lane != road || !ln->parallel) continue;
      const size_t k = strlen(lanes);
      if (shown < 4 && k + strlen(ln->id) + strlen(ln->edge) + 16 < sizeof lanes) {
        snprintf(lanes + k, sizeof lanes - k, "%s%s (edge %s)", shown ? ", " : "", ln->id, ln->edge);
        shown++;
      }
      n++;
    }
  }
  wvbi_traffic_map_free(map);
  wvbi_traffic_net_free(&net);
  if (!n) return WVBI_EINPUT;
  return wvbi_scenario_error(s, err, WVBI_EINPUT, "bridge.axis",
                             "the road lane at e = %+.3f m, from SUMO lane%s %s%s, has wheel lines (+-%.3f m about it) "
                             "beyond half the deck's width (%g m): a road, a footway or a junction beside the deck? "
                             "Keep it off with bridge.axis.half_width_m, or list the deck's edges in bridge.axis.edges",
                             st->lane_e[at], n == 1 ? "" : "s", lanes, n > shown ? ", ..." : "", bmax,
                             0.5 * s->deck.width);
}

size_t wvbi_study_check_speeds(const wvbi_scenario *s, double *v, size_t cap) {
  size_t n = 0;
  for (size_t i = 0; i < s->analysis.n_speeds && n < cap; i++) v[n++] = s->analysis.speeds_kmh[i];
  for (size_t i = 0; i < s->sweep.n_v && n < cap; i++) v[n++] = s->sweep.v[i];
  if (!n && cap) v[n++] = s->traffic.convoy.speed_kmh;
  return n;
}

int wvbi_study_check(const wvbi_scenario *s, const wvbi_modes *m, const double *speeds_kmh, size_t n_speeds,
                     wvbi_error *err) {
  wvbi_study *st = calloc(1, sizeof *st);
  if (!st) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  st->s = (wvbi_scenario *)s; /* read only */
  st->m = m;
  int rc = s->traffic.kind == WVBI_TRAFFIC_NONE
               ? wvbi_scenario_error(s, err, WVBI_EINPUT, "traffic.kind", WVBI_STUDY_NO_TRAFFIC)
               : check_vehicles(s, &st->reg, err);
  /* the traffic's source: a replay read through, SUMO's configuration and its start, the counts */
  long n_vehicles = s->traffic.kind == WVBI_TRAFFIC_CONVOY   ? (long)s->traffic.convoy.count
                    : s->traffic.kind == WVBI_TRAFFIC_REPLAY ? 0
                                                             : LONG_MAX;
  if (!rc && s->traffic.kind == WVBI_TRAFFIC_CONVOY) rc = check_convoy(s, speeds_kmh, n_speeds, err);
  if (!rc && s->traffic.kind == WVBI_TRAFFIC_REPLAY) rc = check_replay(s, &n_vehicles, err);
  if (!rc) rc = check_history(s, n_vehicles, err);
  if (!rc && s->traffic.kind == WVBI_TRAFFIC_SUMO) rc = check_sumocfg(s, err);
  if (!rc && s->traffic.kind == WVBI_TRAFFIC_SUMO) rc = wvbi_traffic_sumo_check(s, err);
  if (!rc && s->traffic.kind == WVBI_TRAFFIC_SUMO && s->counts.file) {
    wvbi_error e = {0};
    if (wvbi_traffic_counts_check(s, &e)) rc = wvbi_scenario_error(s, err, WVBI_EINPUT, "traffic.counts", "%s", e.msg);
  }
  /* the lanes it drives on, as the study finds them: SUMO's network mapped onto the axis, a replay's */
  if (!rc && (s->traffic.kind == WVBI_TRAFFIC_SUMO || s->traffic.kind == WVBI_TRAFFIC_REPLAY)) {
    wvbi_error e = {0};
    if (wvbi_traffic_lanes(s, st->lane_e, WVBI_MAX_ROAD_LANES, &st->n_lanes, &e))
      rc = traffic_error(s, s->traffic.kind == WVBI_TRAFFIC_SUMO ? "bridge.axis" : "traffic.replay", e.msg, err);
  }
  /* the road has a wheel line under every wheel of every model */
  wvbi_surface_spec sp;
  if (!rc && !(rc = wvbi_study_surface_spec(st, s->pavement.road, s->pavement.correlation, s->pavement.wheel_radius,
                                            &sp, err)))
    wvbi_pavement_spec_free(&sp);
  else if (rc == WVBI_EINPUT && s->traffic.kind == WVBI_TRAFFIC_SUMO)
    rc = off_deck_lanes(st, err); /* which SUMO lanes, and the key */
  for (size_t i = 0; !rc && i < s->output.n_deck_history; i++)
    if (!(s->output.deck_history[i] >= 0 && s->output.deck_history[i] <= s->deck.length)) {
      char key[64];
      snprintf(key, sizeof key, "output.deck_history_m[%zu]", i);
      rc = wvbi_scenario_error(s, err, WVBI_EINPUT, key, "expected a point on the deck [0, %g] m, found %g",
                               s->deck.length, s->output.deck_history[i]);
    }
  wvbi_wind_spec ws;
  if (!rc && !(rc = wvbi_adapt_wind_spec(s, m, s->wind.mean_speed, &ws, err))) wvbi_wind_spec_free(&ws);
  double fit = 0;
  if (!rc) rc = wvbi_adapt_deck_aero(s, &st->section, &st->rfa, &fit, err);
  if (!rc) {
    char curves[4096];
    if (s->assessment.pedestrian_curves[0])
      snprintf(curves, sizeof curves, "%s", s->assessment.pedestrian_curves);
    else
      snprintf(curves, sizeof curves, "%s/comfort/pedestrian.csv", wvbi_core_data_dir());
    rc = wvbi_assess_ped_curves_load(curves, &st->curves, err);
  }
  free(st);
  return rc;
}
