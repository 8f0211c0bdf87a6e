/* Recordings parsed once per process: every replay of the same bytes (a
 * sweep's analyses in any thread, the study's lanes, wvbi check) shares one
 * immutable parsed recording, found by the content of the file, never by its
 * name (docs/design.md, "Recordings parsed once per process").
 *
 * The key is the bytes' digest (wvbi_core_digest: 2 x 64 bits), their
 * length, and the road the rows were checked against. */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "traffic/recording_impl.h"
#include "wvbi/traffic.h"

/* ---- the key ----------------------------------------------------------------- */

void wvbi_traffic_recording_key_of(const uint64_t h[2], size_t len, double half_width, double x0, double x1,
                                   wvbi_recording_key *k) {
  memset(k, 0, sizeof *k);
  k->h[0] = h[0];
  k->h[1] = h[1];
  k->len = len;
  k->half_width = half_width;
  k->x0 = x0;
  k->x1 = x1;
}

void wvbi_traffic_recording_key(const char *buf, size_t len, double half_width, double x0, double x1,
                                wvbi_recording_key *k) {
  uint64_t h[2];
  wvbi_core_digest(buf, len, h);
  wvbi_traffic_recording_key_of(h, len, half_width, x0, x1, k);
}

static int key_equal(const wvbi_recording_key *a, const wvbi_recording_key *b) {
  return a->h[0] == b->h[0] && a->h[1] == b->h[1] && a->len == b->len && a->half_width == b->half_width &&
         a->x0 == b->x0 && a->x1 == b->x1;
}

/* ---- the cache ----------------------------------------------------------------- */

/* Entries stay until the process ends or wvbi_traffic_recording_cache_clear
 * (a sweep has at most two recordings per scenario, one per policy state,
 * tens of MB each for a peak hour); they stay reachable from `cache`, which
 * the leak sanitizer counts as in use. The references count the replays
 * reading an entry, so that a clear frees only the unused. */
typedef struct entry {
  wvbi_recording_key k;
  wvbi_recording *r; /* NULL while a caller parses it */
  long refs;
  struct entry *next;
} entry;

static entry *cache;
static pthread_mutex_t cache_lock = PTHREAD_MUTEX_INITIALIZER;
static pthread_cond_t cache_loaded = PTHREAD_COND_INITIALIZER;
static size_t cache_loads; /* parses handed out, for the tests */

static entry *find(const wvbi_recording_key *k) {
  for (entry *e = cache; e; e = e->next)
    if (key_equal(&e->k, k)) return e;
  return NULL;
}

static entry *add(const wvbi_recording_key *k, wvbi_recording *r, long refs) {
  entry *e = malloc(sizeof *e);
  if (!e) return NULL;
  e->k = *k;
  e->r = r;
  e->refs = refs;
  e->next = cache;
  cache = e;
  return e;
}

static void unlink_entry(entry *gone) {
  for (entry **e = &cache; *e; e = &(*e)->next)
    if (*e == gone) {
      *e = gone->next;
      return;
    }
}

const wvbi_recording *wvbi_traffic_recording_acquire(const wvbi_recording_key *k) {
  const wvbi_recording *r = NULL;
  pthread_mutex_lock(&cache_lock);
  for (;;) {
    entry *e = find(k);
    if (!e) {
      add(k, NULL, 0); /* being loaded by this caller (without memory for it: loaded adds it) */
      cache_loads++;
      break;
    }
    if (e->r) {
      e->refs++;
      r = e->r;
      break;
    }
    pthread_cond_wait(&cache_loaded, &cache_lock);
  }
  pthread_mutex_unlock(&cache_lock);
  return r;
}

const wvbi_recording *wvbi_traffic_recording_loaded(const wvbi_recording_key *k, wvbi_recording *r) {
  pthread_mutex_lock(&cache_lock);
  entry *e = find(k);
  if (!r) { /* the parse failed: the next caller parses again (and reports its own error) */
    if (e && !e->r) {
      unlink_entry(e);
      free(e);
    }
  } else if (e && e->r) { /* cached meanwhile (not by a waiter: they wait) */
    wvbi_traffic_recording_free(r);
    r = e->r;
    e->refs++;
  } else if (e || (e = add(k, NULL, 0))) {
    e->r = r;
    e->refs = 1;
  } else {
    wvbi_traffic_recording_free(r);
    r = NULL;
  }
  pthread_cond_broadcast(&cache_loaded);
  pthread_mutex_unlock(&cache_lock);
  return r;
}

void wvbi_traffic_recording_offer(const wvbi_recording_key *k, wvbi_recording *r) {
  pthread_mutex_lock(&cache_lock);
  if (find(k) || !add(k, r, 0)) wvbi_traffic_recording_free(r);
  pthread_mutex_unlock(&cache_lock);
}

void wvbi_traffic_recording_release(const wvbi_recording *r) {
  if (!r) return;
  pthread_mutex_lock(&cache_lock);
  for (entry *e = cache; e; e = e->next)
    if (e->r == r) {
      e->refs--;
      break;
    }
  pthread_mutex_unlock(&cache_lock);
}

void wvbi_traffic_recording_cache_clear(void) {
  pthread_mutex_lock(&cache_lock);
  for (entry **e = &cache; *e;) {
    entry *x = *e;
    if (x->r && x->refs == 0) {
      *e = x->next;
      wvbi_traffic_recording_free(x->r);
      free(x);
    } else {
      e = &x->next;
    }
  }
  pthread_mutex_unlock(&cache_lock);
}

void wvbi_traffic_recording_cache_info(size_t *entries, size_t *bytes, size_t *loads) {
  pthread_mutex_lock(&cache_lock);
  size_t n = 0, b = 0;
  for (const entry *e = cache; e; e = e->next)
    if (e->r) {
      n++;
      b += e->r->bytes;
    }
  if (entries) *entries = n;
  if (bytes) *bytes = b;
  if (loads) *loads = cache_loads;
  pthread_mutex_unlock(&cache_lock);
}

void wvbi_traffic_recording_free(wvbi_recording *r) {
  if (!r) return;
  for (size_t i = 0; i < r->n_all; i++) free(r->all[i].v);
  free(r->all);
  for (size_t i = 0; i < r->n_ids; i++) free(r->ids[i].model);
  free(r->ids);
  wvbi_traffic_names_free(&r->names);
  free(r);
}
