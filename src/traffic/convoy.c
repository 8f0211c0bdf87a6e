/* Convoy traffic (paper §3): N vehicles of one model at constant spacing and
 * speed in one lane, from the start of the upstream platform to the end of
 * the downstream one. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wvbi/traffic.h"
#include "wvbi/vehicle.h"

typedef struct convoy {
  size_t n;
  double spacing, speed; /* [m], [m/s] */
  int dir, lane;
  double e;
  double x_in, length; /* entry end and road length */
  const char *model;
  char *vclass;          /* truck for truck* models, else the model's name (owned) */
  double vehicle_length; /* of the model [m] */
  char **models;         /* per vehicle when the model has variants (else NULL; owned) */
} convoy;

static long convoy_at(void *state, double t, wvbi_traffic_vehicle *out, size_t cap, wvbi_error *err) {
  const convoy *c = state;
  size_t k = 0;
  for (size_t i = 0; i < c->n; i++) {
    const double d = c->speed * t - (double)i * c->spacing; /* distance travelled on the road */
    /* on the road from the start (centroid at the start of the entry platform)
     * until its front reaches the end of the exit platform, as in SUMO */
    if (d < -1e-9 || d > c->length - 0.5 * c->vehicle_length) continue;
    if (k == cap) return wvbi_error_set(err, WVBI_EINTERNAL, "convoy: more than %zu vehicles", cap);
    wvbi_traffic_vehicle *v = &out[k++];
    memset(v, 0, sizeof *v);
    v->id = (long)i + 1;
    v->model = c->models ? c->models[i] : c->model;
    v->vclass = c->vclass;
    v->direction = c->dir;
    v->lane = c->lane;
    v->e = c->e;
    v->x = c->x_in + c->dir * d;
    v->speed = c->speed;
  }
  return (long)k;
}

static double convoy_end(const void *state) {
  const convoy *c = state;
  return (c->length - 0.5 * c->vehicle_length + (double)(c->n - 1) * c->spacing) / c->speed;
}

static size_t convoy_max(const void *state) { return ((const convoy *)state)->n; }

static void convoy_free(void *state) {
  convoy *c = state;
  if (c && c->models)
    for (size_t i = 0; i < c->n; i++) free(c->models[i]);
  if (c) free(c->models);
  if (c) free(c->vclass);
  free(c);
}

static const wvbi_traffic_ops convoy_ops = {"convoy", convoy_at, convoy_end, convoy_max, NULL, NULL, convoy_free};

int wvbi_traffic_convoy_create(const wvbi_scenario *s, double speed_kmh, wvbi_traffic_source *out, wvbi_error *err) {
  out->ops = NULL;
  out->state = NULL;
  if (!(speed_kmh > 0))
    return wvbi_error_set(err, WVBI_EINPUT, "convoy: expected a speed > 0 km/h, found %g", speed_kmh);
  convoy *c = calloc(1, sizeof *c);
  if (!c) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  const wvbi_deck_geometry *g = &s->deck;
  c->n = s->traffic.convoy.count;
  c->spacing = s->traffic.convoy.spacing;
  c->speed = speed_kmh / 3.6;
  c->dir = s->traffic.convoy.direction == WVBI_FORWARD ? 1 : -1;
  c->lane = (int)s->traffic.convoy.lane;
  c->e = g->lanes[(c->dir > 0 ? 0 : g->lanes_per_direction) + s->traffic.convoy.lane].e;
  c->length = g->platform_upstream + g->length + g->platform_downstream;
  c->x_in = c->dir > 0 ? -g->platform_upstream : g->length + g->platform_downstream;
  c->model = s->traffic.convoy.model;
  wvbi_vehicle_model vm;
  int rc = wvbi_vehicle_model_load(c->model, &vm, err);
  if (rc) {
    free(c);
    return rc;
  }
  c->vehicle_length = vm.length;
  if (!(c->vclass = strdup(strncmp(vm.name, "truck", 5) == 0 ? "truck" : vm.name))) {
    free(c);
    return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  }
  if (vm.n_variants) {
    /* each vehicle its variant, drawn from (seed, its number): "<model>@<variant>" */
    c->models = calloc(c->n, sizeof *c->models);
    if (!c->models) {
      convoy_free(c);
      return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    }
    for (size_t i = 0; i < c->n; i++) {
      char id[32];
      snprintf(id, sizeof id, "%zu", i + 1);
      const int k = wvbi_vehicle_variant_pick(&vm, wvbi_vehicle_variant_uniform(s->analysis.seed, id));
      const size_t len = strlen(c->model) + strlen(vm.variants[k].name) + 2;
      if (!(c->models[i] = malloc(len))) {
        convoy_free(c);
        return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
      }
      snprintf(c->models[i], len, "%s@%s", c->model, vm.variants[k].name);
    }
  }
  out->ops = &convoy_ops;
  out->state = c;
  return WVBI_OK;
}

void wvbi_traffic_source_free(wvbi_traffic_source *src) {
  if (src && src->ops) src->ops->free(src->state);
  if (src) {
    src->ops = NULL;
    src->state = NULL;
  }
}
