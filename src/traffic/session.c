/* One SUMO simulation per process. libsumo keeps one simulation in global
 * state (its options, network and vehicles), and libtraci one default
 * connection: two threads that start either at once crash in
 * Simulation::start or abort on an edge "that exists". A session holds the
 * backend from start to close; every call of the shim (sumo_shim.h) is made
 * inside one, so all of them are behind this one lock. A second caller
 * (another thread of a sweep, another Python thread of the library) waits
 * for the first to close. The lock is a flag under a mutex rather than the
 * mutex itself, so that the thread that closes need not be the one that
 * started; the same thread asking for a second session would wait for
 * itself, and is refused instead. */
#include <pthread.h>
#include <stdio.h>

#include "traffic/sumo_shim.h"

static pthread_mutex_t session_mutex = PTHREAD_MUTEX_INITIALIZER;
static pthread_cond_t session_closed = PTHREAD_COND_INITIALIZER;
static int session_open;
static pthread_t session_owner;

int wvbi_traffic_session_start(const wvbi_sumo_api *api, const char *const *argv, int argc, int port, char *err,
                               size_t n) {
  pthread_mutex_lock(&session_mutex);
  if (session_open && pthread_equal(session_owner, pthread_self())) {
    pthread_mutex_unlock(&session_mutex);
    if (err && n) snprintf(err, n, "%s: a simulation is already open in this thread (one per process)", api->name);
    return -1;
  }
  while (session_open) pthread_cond_wait(&session_closed, &session_mutex);
  session_open = 1;
  session_owner = pthread_self();
  pthread_mutex_unlock(&session_mutex);
  const int rc = api->start(argv, argc, port, err, n);
  if (rc) wvbi_traffic_session_close(api); /* what a failed start left is closed too: the next one starts clean */
  return rc;
}

void wvbi_traffic_session_close(const wvbi_sumo_api *api) {
  api->close();
  pthread_mutex_lock(&session_mutex);
  session_open = 0;
  pthread_cond_signal(&session_closed);
  pthread_mutex_unlock(&session_mutex);
}
