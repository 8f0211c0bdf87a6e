/* The lanes the vehicles drive on, in a canonical order (the order of the
 * road surface's lines): from the SUMO network, a recording, or the deck. */
#include <math.h>
#include <string.h>

#include "traffic/sumo_impl.h"

static int add_unique(double *e, size_t cap, size_t *n, double v, const char *what, wvbi_error *err) {
  for (size_t i = 0; i < *n; i++)
    if (e[i] == v) return WVBI_OK;
  if (*n == cap) return wvbi_error_set(err, WVBI_EINPUT, "%s: more than %zu lane positions", what, cap);
  e[(*n)++] = v;
  return WVBI_OK;
}

/* The road lanes in a canonical order (the order of the surface's lines):
 * those on the scenario's deck lanes in its order, then the others. */
static int canonical(const wvbi_scenario *s, const double *road, size_t n_road, double *e, size_t cap, size_t *n,
                     const char *what, wvbi_error *err) {
  int rc = WVBI_OK;
  for (size_t l = 0; l < s->deck.n_lanes && !rc; l++)
    for (size_t i = 0; i < n_road && !rc; i++)
      if (fabs(road[i] - s->deck.lanes[l].e) < 1e-3) rc = add_unique(e, cap, n, road[i], what, err);
  for (size_t i = 0; i < n_road && !rc; i++) rc = add_unique(e, cap, n, road[i], what, err);
  return rc;
}

int wvbi_traffic_lanes(const wvbi_scenario *s, double *e, size_t cap, size_t *n, wvbi_error *err) {
  *n = 0;
  int rc = WVBI_OK;
  switch (s->traffic.kind) {
  case WVBI_TRAFFIC_SUMO: {
    wvbi_traffic_net net;
    wvbi_traffic_map *m = NULL;
    if ((rc = wvbi_traffic_net_load(s, &net, NULL, err))) return rc;
    rc = wvbi_traffic_map_build(s, &net, &m, err);
    wvbi_traffic_net_free(&net);
    if (!rc) rc = canonical(s, m->road_e, m->n_road_lanes, e, cap, n, s->path, err);
    wvbi_traffic_map_free(m);
    return rc;
  }
  case WVBI_TRAFFIC_REPLAY: {
    const wvbi_recording *r = NULL;
    if ((rc = wvbi_traffic_replay_get(s, s->traffic.replay, &r, err))) return rc;
    double road[WVBI_MAX_ROAD_LANES];
    size_t n_road = r->n_road_lanes;
    memcpy(road, r->road_e, sizeof road);
    if (!n_road) /* a recording that does not list them: the lanes its vehicles use */
      for (size_t a = 0; !rc && a < r->n_all; a++)
        for (size_t i = 0; !rc && i < r->all[a].n; i++) {
          size_t k = 0;
          while (k < n_road && road[k] != r->all[a].v[i].e) k++;
          if (k < n_road) continue;
          if (k == WVBI_MAX_ROAD_LANES)
            rc = wvbi_error_set(err, WVBI_EINPUT, "%s: more than %d lane positions", s->traffic.replay,
                                WVBI_MAX_ROAD_LANES);
          else
            road[n_road++] = r->all[a].v[i].e;
        }
    if (!rc) rc = canonical(s, road, n_road, e, cap, n, s->traffic.replay, err);
    wvbi_traffic_recording_release(r);
    return rc;
  }
  default:
    for (size_t l = 0; l < s->deck.n_lanes && !rc; l++) rc = add_unique(e, cap, n, s->deck.lanes[l].e, s->path, err);
    return rc;
  }
}
