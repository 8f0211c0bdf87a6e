/* The vehicles of a SUMO source by name (sumo_impl.h, id_table): open
 * addressing on a hash of the names gives a vehicle's known id, or a new one. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "traffic/sumo_impl.h"

static size_t name_hash(const char *s) {
  uint64_t h = 1469598103934665603ull;
  for (; *s; s++) h = (h ^ (unsigned char)*s) * 1099511628211ull;
  return (size_t)h;
}

static int hash_grow(id_table *t) {
  size_t cap = t->hash_cap ? 2 * t->hash_cap : 1024;
  long *h = calloc(cap, sizeof *h);
  if (!h) return -1;
  for (size_t i = 0; i < t->n; i++) {
    size_t k = name_hash(t->v[i].name) & (cap - 1);
    while (h[k]) k = (k + 1) & (cap - 1);
    h[k] = t->v[i].id;
  }
  free(t->hash);
  t->hash = h;
  t->hash_cap = cap;
  return 0;
}

known *wvbi_traffic_ids_lookup(id_table *t, const char *name, int create) {
  if (t->hash_cap) {
    for (size_t k = name_hash(name) & (t->hash_cap - 1); t->hash[k]; k = (k + 1) & (t->hash_cap - 1))
      if (strcmp(t->v[t->hash[k] - 1].name, name) == 0) return &t->v[t->hash[k] - 1];
  }
  if (!create) return NULL;
  if (t->n == t->cap) {
    size_t cap = t->cap ? 2 * t->cap : 256;
    known *n = realloc(t->v, cap * sizeof *n);
    if (!n) return NULL;
    t->v = n;
    t->cap = cap;
  }
  if (2 * (t->n + 1) > t->hash_cap && hash_grow(t)) return NULL;
  known *k = &t->v[t->n];
  memset(k, 0, sizeof *k);
  if (!(k->name = wvbi_traffic_names_add(t->names, name))) return NULL;
  k->id = (long)++t->n;
  k->first = -1;
  k->seen = -1;
  size_t h = name_hash(name) & (t->hash_cap - 1);
  while (t->hash[h]) h = (h + 1) & (t->hash_cap - 1);
  t->hash[h] = k->id;
  return k;
}
