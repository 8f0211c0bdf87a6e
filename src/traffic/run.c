/* The step loop with a traffic source: traffic sync, then wvbi_engine_step
 * (forces -> coupled solve -> observers' values), then the observers, for one
 * record. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "wvbi/traffic.h"

typedef struct id_slot {
  long id;
  long slot;
  int seen;
} id_slot;

/* The vehicles on the road: the list map (its order, with swap-removal, is
 * the order of the exits and so of the results) and an open-addressing index
 * id -> list position + 1 (0: empty), linear probing with backward-shift
 * deletion: O(1) per vehicle and step instead of a scan of the list. */
typedef struct id_index {
  long *h;
  size_t mask;
} id_index;

static size_t id_home(const id_index *x, long id) {
  return (size_t)(((uint64_t)id * 0x9E3779B97F4A7C15ull) >> 17) & x->mask;
}

/* The position of id in the index, or of the empty place where it would go. */
static size_t id_find(const id_index *x, const id_slot *map, long id) {
  size_t i = id_home(x, id);
  while (x->h[i] && map[x->h[i] - 1].id != id) i = (i + 1) & x->mask;
  return i;
}

static void id_delete(id_index *x, const id_slot *map, size_t i) {
  x->h[i] = 0;
  for (size_t j = (i + 1) & x->mask; x->h[j]; j = (j + 1) & x->mask) {
    const size_t k = id_home(x, map[x->h[j] - 1].id);
    /* the entry at j may fill the hole at i when its home is not in (i, j] (cyclically) */
    const int stays = i <= j ? (k > i && k <= j) : (k > i || k <= j);
    if (!stays) {
      x->h[i] = x->h[j];
      x->h[j] = 0;
      i = j;
    }
  }
}

static int notify_exit(const wvbi_traffic_observer *obs, size_t n_obs, const wvbi_engine *e, long slot, int removed) {
  for (size_t o = 0; o < n_obs; o++)
    if (obs[o].on_exit && obs[o].on_exit(obs[o].ctx, e, slot, removed)) return 1;
  return 0;
}

int wvbi_traffic_run(wvbi_engine *e, const wvbi_traffic_source *src, wvbi_vehicle_registry *reg, double t_end,
                     const wvbi_traffic_observer *obs, size_t n_obs, wvbi_error *err) {
  const size_t cap = wvbi_engine_capacity(e);
  wvbi_traffic_vehicle *buf = calloc(cap, sizeof *buf);
  id_slot *map = calloc(cap, sizeof *map);
  size_t n_map = 0, hcap = 16;
  while (hcap < 4 * cap) hcap *= 2;
  id_index idx = {calloc(hcap, sizeof(long)), hcap - 1};
  int rc = WVBI_OK;
  if (!buf || !map || !idx.h) {
    rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    goto done;
  }
  const double src_end = src ? src->ops->end_time(src->state) : t_end;
  if (src_end < t_end) t_end = src_end;
  while (wvbi_engine_time(e) < t_end - 1e-9) {
    const double t1 = wvbi_engine_time(e) + wvbi_engine_dt(e);
    long n = src ? src->ops->at(src->state, t1, buf, cap, err) : 0;
    if (n < 0) {
      rc = (int)n;
      goto done;
    }
    for (size_t k = 0; k < n_map; k++) map[k].seen = 0;
    for (long i = 0; i < n; i++) {
      const size_t pos = id_find(&idx, map, buf[i].id);
      if (idx.h[pos]) {
        const size_t k = (size_t)idx.h[pos] - 1;
        map[k].seen = 1;
        wvbi_engine_move_vehicle(e, map[k].slot, buf[i].x, buf[i].speed, buf[i].e);
        continue;
      }
      const wvbi_vehicle_model *m = wvbi_vehicle_registry_get(reg, buf[i].model, err);
      if (!m) {
        rc = WVBI_EINPUT;
        goto done;
      }
      long slot = wvbi_engine_add_vehicle(e, m, buf[i].id, buf[i].e, buf[i].direction, buf[i].x, buf[i].speed, err);
      if (slot < 0) {
        rc = (int)slot;
        goto done;
      }
      if (n_map == cap) {
        rc = wvbi_error_set(err, WVBI_EINTERNAL, "traffic: more than %zu vehicles", cap);
        goto done;
      }
      map[n_map++] = (id_slot){buf[i].id, slot, 1};
      idx.h[pos] = (long)n_map;
      for (size_t o = 0; o < n_obs; o++)
        if (obs[o].on_enter && obs[o].on_enter(obs[o].ctx, e, slot, &buf[i])) {
          rc = wvbi_error_set(err, WVBI_EIO, "an observer stopped the run");
          goto done;
        }
    }
    /* Vehicles that left the road (or the source). */
    for (size_t k = 0; k < n_map;) {
      if (map[k].seen) {
        k++;
        continue;
      }
      const int removed = src && src->ops->was_removed ? src->ops->was_removed(src->state, map[k].id) : 0;
      if (notify_exit(obs, n_obs, e, map[k].slot, removed)) {
        rc = wvbi_error_set(err, WVBI_EIO, "an observer stopped the run");
        goto done;
      }
      wvbi_engine_remove_vehicle(e, map[k].slot);
      id_delete(&idx, map, id_find(&idx, map, map[k].id));
      if (k != --n_map) {
        map[k] = map[n_map];
        idx.h[id_find(&idx, map, map[k].id)] = (long)k + 1;
      }
    }
    if ((rc = wvbi_engine_step(e, err))) goto done;
    for (size_t o = 0; o < n_obs; o++)
      if (obs[o].on_step && obs[o].on_step(obs[o].ctx, e)) {
        rc = wvbi_error_set(err, WVBI_EIO, "an observer stopped the run");
        goto done;
      }
  }
  for (size_t k = 0; k < n_map; k++) {
    if (notify_exit(obs, n_obs, e, map[k].slot, 0)) {
      rc = wvbi_error_set(err, WVBI_EIO, "an observer stopped the run");
      goto done;
    }
    wvbi_engine_remove_vehicle(e, map[k].slot);
  }
done:
  free(buf);
  free(map);
  free(idx.h);
  return rc;
}
