/* SUMO started on the scenario's configuration: its network read
 * (wvbi_traffic_net_load), the configuration checked (wvbi_traffic_sumo_check),
 * and the key of the recording a session makes, read from the running SUMO
 * (docs/design.md, "A recording keyed by its inputs"). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "traffic/sumo_impl.h"

#ifdef WVBI_SUMO
static void add_lane(void *ctx, const char *id, const char *edge, double width, double length, const double *xyz,
                     int n_points, const char *next) {
  wvbi_traffic_net *net = ctx;
  if (net->n_lanes == SIZE_MAX) return;
  if (wvbi_traffic_net_add_lane(net, id, edge, width, length, xyz, (size_t)n_points, next)) {
    wvbi_traffic_net_free(net);
    net->n_lanes = SIZE_MAX; /* out of memory */
  }
}

int wvbi_traffic_net_read(const wvbi_sumo_api *api, wvbi_traffic_net *net, wvbi_error *err) {
  char msg[512] = "";
  memset(net, 0, sizeof *net);
  if (api->lanes(add_lane, net, msg, sizeof msg)) {
    wvbi_traffic_net_free(net);
    return wvbi_error_set(err, WVBI_EINPUT, "SUMO: %s", msg);
  }
  if (net->n_lanes == SIZE_MAX) {
    memset(net, 0, sizeof *net);
    return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  }
  if (api->option("net-file", net->net_file, sizeof net->net_file, msg, sizeof msg)) net->net_file[0] = '\0';
  return WVBI_OK;
}

/* routes: route files that replace the configuration's (NULL: its own).
 * all_routes: every route loaded at the start (--route-steps 0), so that a
 * route file SUMO would refuse later, as it reads ahead, is refused now. */
int wvbi_traffic_sumo_start(const wvbi_scenario *s, const wvbi_sumo_api *api, const char *routes, int all_routes,
                            wvbi_error *err) {
  char seed[32];
  snprintf(seed, sizeof seed, "%llu", (unsigned long long)(s->analysis.seed % 2147483647ull));
  const char *argv[15] = {"sumo",          "-c",   s->traffic.sumocfg,       "--seed", seed, "--no-step-log", "true",
                          "--no-warnings", "true", "--duration-log.disable", "true"};
  int argc = 11;
  if (routes) {
    argv[argc++] = "--route-files";
    argv[argc++] = routes;
  }
  if (all_routes) {
    argv[argc++] = "--route-steps";
    argv[argc++] = "0";
  }
  char msg[1024] = "";
  if (wvbi_traffic_session_start(api, argv, argc, s->traffic.sumo_port, msg, sizeof msg))
    return wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.sumocfg: SUMO could not start %s: %s", s->path,
                          s->traffic.sumocfg, msg);
  return WVBI_OK;
}

/* SUMO in process on the scenario's configuration, whatever the scenario
 * attaches to (a sumo-gui over TraCI serves its run, not the checks). */
static int start_libsumo(const wvbi_scenario *s, int all_routes, wvbi_error *err) {
  wvbi_scenario tmp = *s;
  tmp.traffic.sumo_port = 0;
  return wvbi_traffic_sumo_start(&tmp, &wvbi_traffic_shim_libsumo, NULL, all_routes, err);
}

typedef struct type_list {
  char *text;
  size_t n, cap;
  int oom;
} type_list;

static void add_type(void *ctx, const char *id) {
  type_list *l = ctx;
  size_t k = strlen(id) + 1;
  if (l->oom) return;
  if (l->n + k + 1 > l->cap) {
    size_t cap = l->cap ? 2 * l->cap + k : 256 + k;
    char *t = realloc(l->text, cap);
    if (!t) {
      l->oom = 1;
      return;
    }
    l->text = t;
    l->cap = cap;
  }
  memcpy(l->text + l->n, id, k - 1);
  l->n += k;
  l->text[l->n - 1] = '\n';
  l->text[l->n] = '\0';
}
#endif

int wvbi_traffic_net_load(const wvbi_scenario *s, wvbi_traffic_net *net, char **types, wvbi_error *err) {
  memset(net, 0, sizeof *net);
  if (types) *types = NULL;
  if (!s->traffic.sumocfg) return wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.sumocfg is required", s->path);
#ifndef WVBI_SUMO
  return wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.sumocfg: this wvbi was built without SUMO (WVBI_SUMO=OFF)",
                        s->path);
#else
  const wvbi_sumo_api *api = &wvbi_traffic_shim_libsumo;
  int rc = start_libsumo(s, 0, err);
  if (rc) return rc;
  rc = wvbi_traffic_net_read(api, net, err);
  if (!rc && types) {
    type_list l = {0};
    char msg[512] = "";
    if (api->vtypes(add_type, &l, msg, sizeof msg))
      rc = wvbi_error_set(err, WVBI_EINPUT, "SUMO: %s", msg);
    else if (l.oom)
      rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    if (rc)
      free(l.text);
    else
      *types = l.text ? l.text : calloc(1, 1);
  }
  wvbi_traffic_session_close(api);
  if (rc) wvbi_traffic_net_free(net);
  return rc;
#endif
}

int wvbi_traffic_sumo_check(const wvbi_scenario *s, wvbi_error *err) {
#ifndef WVBI_SUMO
  (void)s;
  (void)err;
  return WVBI_OK; /* kind: sumo is refused where a source is made */
#else
  if (!s->traffic.sumocfg) return WVBI_OK;
  const wvbi_sumo_api *api = &wvbi_traffic_shim_libsumo;
  wvbi_error e2 = {0};
  if (start_libsumo(s, 1, &e2)) {
    /* SUMO's own words, after wvbi_traffic_sumo_start's "...: SUMO could not start CFG: " (its full text is on stderr)
     */
    const char *why = strstr(e2.msg, "SUMO could not start ");
    why = why ? why + strlen("SUMO could not start ") + strlen(s->traffic.sumocfg) + 2 : e2.msg;
    return wvbi_scenario_error(s, err, WVBI_EINPUT, "traffic.sumocfg",
                               "SUMO does not start on %s (its options, network or routes, all loaded: SUMO says why "
                               "above): %s",
                               s->traffic.sumocfg, why);
  }
  /* SUMO's step: wvbi interpolates its vehicles linearly between two steps
   * (what a step of a second or less makes of a vehicle's motion); a step of
   * 2^32 s kept SUMO busy for minutes in its first step (the fuzzer's) */
  const double step = api->delta();
  if (!(step > 0 && step <= 1.0)) {
    wvbi_traffic_session_close(api);
    return wvbi_scenario_error(s, err, WVBI_EINPUT, "traffic.sumocfg",
                               "%s: SUMO's step-length is %g s: expected (0, 1] s (wvbi interpolates the vehicles "
                               "linearly between SUMO's steps; the shipped configurations step 0.1 s)",
                               s->traffic.sumocfg, step);
  }
  /* Every route is loaded (--route-steps 0): a route file SUMO would refuse
   * as it reads ahead during a run is refused here. Which vehicle types the
   * routes use (through flows and distributions) is known only as SUMO
   * inserts them: an unmapped one is refused by the run when
   * its first vehicle appears (exit 2, nothing written). */
  wvbi_traffic_session_close(api);
  return WVBI_OK;
#endif
}

/* ---- the key of a recording ---------------------------------------------------- */

/* What a recording holds and how it is made (its columns, the mapping of
 * SUMO's vehicles onto the axis): in its key beside the physics version. */
#define RECORDING_FORMAT 1

#ifdef WVBI_SUMO
/* The bytes of every file SUMO's option names (a comma-separated list), in
 * its order: SUMO gives the paths as it opens them (a name in the
 * configuration already joined to the configuration's folder). */
static int hash_named_files(wvbi_hash *h, const wvbi_scenario *s, const wvbi_sumo_api *api, const char *option,
                            wvbi_error *err) {
  char msg[512] = "";
  const size_t cap = 1 << 20;
  char *value = malloc(cap);
  if (!value) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  int rc = WVBI_OK;
  if (api->option(option, value, cap, msg, sizeof msg))
    value[0] = '\0'; /* not an option of this SUMO: none */
  else if (strlen(value) + 1 >= cap)
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s: SUMO's %s: more than 1 MB of names", s->path, option);
  wvbi_core_hash_str(h, option);
  for (char *item = value, *next; !rc && item && *item; item = next) {
    next = strchr(item, ',');
    if (next) *next++ = '\0';
    while (*item == ' ') item++;
    for (char *end = item + strlen(item); end > item && end[-1] == ' ';) *--end = '\0';
    if (*item && wvbi_core_hash_file(h, item, err))
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.sumocfg: SUMO's %s names %s, which cannot be read", s->path,
                          option, item);
  }
  free(value);
  return rc;
}

/* The key of the recording a session of api makes: everything above read
 * from the running SUMO (its options, its version). With counts, the
 * routes are the demand built from them (the counts, the candidate routes,
 * the network, the seed and SUMO's tools are in the key): SUMO's route-files
 * are not. */
int wvbi_traffic_recording_key_of_session(const wvbi_scenario *s, double U, const wvbi_sumo_api *api, char hex[33],
                                          wvbi_error *err) {
  wvbi_hash h;
  wvbi_core_hash_init(&h);
  wvbi_core_hash_str(&h, "wvbi recording");
  const int versions[2] = {RECORDING_FORMAT, WVBI_PHYSICS_VERSION};
  wvbi_core_hash_bytes(&h, versions, sizeof versions);
  /* the scenario: its file, and what a caller may set beside it (a sweep's seed, the deck from the modes) */
  int rc = wvbi_core_hash_file(&h, s->path, err);
  const double values[7] = {s->analysis.duration,
                            s->analysis.dt,
                            (double)s->traffic.max_vehicles,
                            s->deck.length,
                            s->deck.width,
                            s->deck.platform_upstream,
                            s->deck.platform_downstream};
  wvbi_core_hash_bytes(&h, values, sizeof values);
  wvbi_core_hash_bytes(&h, &s->analysis.seed, sizeof s->analysis.seed);
  const int applied = s->traffic.policy.active && U >= s->traffic.policy.wind_threshold;
  wvbi_core_hash_bytes(&h, &applied, sizeof applied);
  /* the demand from counts: the counts and the candidate routes given (else they come from the network) */
  if (!rc && s->counts.file) rc = wvbi_core_hash_file(&h, s->counts.file, err);
  if (!rc && s->counts.routes) rc = wvbi_core_hash_file(&h, s->counts.routes, err);
  /* SUMO's configuration, the files it names as SUMO reads them, and SUMO's version (its tools' too) */
  if (!rc) rc = wvbi_core_hash_file(&h, s->traffic.sumocfg, err);
  char version[256] = "", msg[512] = "";
  if (!rc && api->version(version, sizeof version, msg, sizeof msg))
    rc = wvbi_error_set(err, WVBI_EINPUT, "SUMO: %s", msg);
  wvbi_core_hash_str(&h, version);
  static const char *const named[3] = {"net-file", "additional-files", "route-files"};
  for (int k = 0; k < (s->counts.file ? 2 : 3) && !rc; k++) rc = hash_named_files(&h, s, api, named[k], err);
  /* later issues add the begin, the warm-up and the hour of the day here */
  if (!rc) wvbi_core_hash_hex(&h, hex);
  return rc;
}
#endif

int wvbi_traffic_recording_key_make(const wvbi_scenario *s, double U, char hex[33], wvbi_error *err) {
  hex[0] = '\0';
  if (!s->traffic.sumocfg) return wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.sumocfg is required", s->path);
#ifndef WVBI_SUMO
  (void)U;
  return wvbi_error_set(err, WVBI_EINPUT, "%s: traffic.sumocfg: this wvbi was built without SUMO (WVBI_SUMO=OFF)",
                        s->path);
#else
  const wvbi_sumo_api *api = &wvbi_traffic_shim_libsumo;
  int rc = start_libsumo(s, 0, err);
  if (!rc) {
    rc = wvbi_traffic_recording_key_of_session(s, U, api, hex, err);
    wvbi_traffic_session_close(api);
  }
  return rc;
#endif
}

int wvbi_traffic_recording_key_read(const char *csv, char hex[33]) {
  hex[0] = '\0';
  FILE *f = fopen(csv, "r");
  if (!f) return -1;
  char line[128];
  const int got = fgets(line, sizeof line, f) != NULL;
  fclose(f);
  const size_t np = strlen("# " KEY_PREFIX);
  if (!got || strncmp(line, "# " KEY_PREFIX, np) != 0 || strspn(line + np, "0123456789abcdef") != 32) return -1;
  memcpy(hex, line + np, 32);
  hex[32] = '\0';
  return 0;
}
