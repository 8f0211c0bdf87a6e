/* A sweep described by text options, as a command line or a script gives them
 * (the wvbi command and the Python layer use it): the options are checked as
 * they are set, the defaults of `wvbi run` (one scenario at its own U, records
 * and folder) and of `wvbi sweep` (axes from the first scenario's sweep
 * section) are taken from the scenario when it runs. */
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "wvbi/study.h"
#include "wvbi/sweep.h"

struct wvbi_sweep_request {
  wvbi_sweep_options o;
  int run; /* mode run: one scenario, one U, with details */
  int have_records;
  char *owned[20]; /* copies of the scenario paths and the folder */
  size_t n_owned;
  wvbi_sweep_report rep;
  int have_report;
};

wvbi_sweep_request *wvbi_sweep_request_create(void) {
  wvbi_sweep_request *q = calloc(1, sizeof *q);
  if (q) {
    q->o.threads = 1;
    q->o.command = "sweep";
  }
  return q;
}

void wvbi_sweep_request_free(wvbi_sweep_request *q) {
  if (!q) return;
  for (size_t i = 0; i < q->n_owned; i++) free(q->owned[i]);
  if (q->have_report) wvbi_sweep_report_free(&q->rep);
  free(q);
}

wvbi_sweep_options *wvbi_sweep_request_options(wvbi_sweep_request *q) { return &q->o; }

const wvbi_sweep_report *wvbi_sweep_request_report(const wvbi_sweep_request *q) {
  return q->have_report ? &q->rep : NULL;
}

static const char *own(wvbi_sweep_request *q, const char *v) {
  if (q->n_owned == sizeof q->owned / sizeof q->owned[0]) return NULL;
  char *c = strdup(v);
  if (c) q->owned[q->n_owned++] = c;
  return c;
}

static int boolean(const char *v, int *out) {
  if (!strcasecmp(v, "1") || !strcasecmp(v, "true") || !strcasecmp(v, "yes") || !strcasecmp(v, "on") || !v[0])
    *out = 1;
  else if (!strcasecmp(v, "0") || !strcasecmp(v, "false") || !strcasecmp(v, "no") || !strcasecmp(v, "off"))
    *out = 0;
  else
    return -1;
  return 0;
}

/* key "--speed-kmh", "speed_kmh" ... compared as "speed_kmh". */
static int is(const char *key, const char *name) {
  while (*key == '-') key++;
  for (; *key && *name; key++, name++)
    if (*key != *name && !(*key == '-' && *name == '_')) return 0;
  return !*key && !*name;
}

/* Comma-separated roads (A..H, perfect) or correlations, each once. */
static int words(const char *v, char (*out)[16], size_t *n, size_t max, int corr) {
  char buf[256];
  if (strlen(v) >= sizeof buf) return -1;
  snprintf(buf, sizeof buf, "%s", v);
  *n = 0;
  for (char *w = strtok(buf, ","); w; w = strtok(NULL, ",")) {
    const int ok = corr ? (!strcmp(w, "isotropic") || !strcmp(w, "full") || !strcmp(w, "none"))
                        : ((strlen(w) == 1 && w[0] >= 'A' && w[0] <= 'H') || !strcmp(w, "perfect"));
    if (!ok || *n == max) return -1;
    for (size_t j = 0; j < *n; j++)
      if (!strcmp(out[j], w)) return -1;
    snprintf(out[(*n)++], 16, "%s", w);
  }
  return *n ? 0 : -1;
}

/* A list of numbers in [lo, hi] (open at lo when lo_open, at hi when hi_open). */
static int set_list(const char *key, const char *v, double *x, size_t *n, size_t max, double lo, int lo_open, double hi,
                    int hi_open, const char *what, wvbi_error *err) {
  const int got = wvbi_core_parse_list(v, x, n, max);
  if (got == -2) return wvbi_error_set(err, WVBI_EINPUT, "%s: at most %zu values, found more in '%s'", key, max, v);
  int bad = got != 0;
  for (size_t i = 0; !bad && i < *n; i++)
    bad = !(lo_open ? x[i] > lo : x[i] >= lo) || !(hi_open ? x[i] < hi : x[i] <= hi);
  if (bad) return wvbi_error_set(err, WVBI_EINPUT, "%s: expected %s, found '%s'", key, what, v);
  size_t i = 0, j = 0;
  const int dup = wvbi_core_axis_distinct(x, *n, &i, &j);
  if (dup == 1) return wvbi_error_set(err, WVBI_EINPUT, "%s: the value %.17g is given twice in '%s'", key, x[i], v);
  if (dup == 2)
    return wvbi_error_set(err, WVBI_EINPUT,
                          "%s: the values %.17g and %.17g differ by less than %g relative: they would be "
                          "indistinguishable in the results, found '%s'",
                          key, x[i], x[j], WVBI_AXIS_REL_TOL, v);
  return WVBI_OK;
}

/* An integer in [lo, hi], every digit of it (no sign games, no saturation). */
static int set_number(const char *key, const char *v, unsigned long long lo, unsigned long long hi,
                      unsigned long long *out, wvbi_error *err) {
  unsigned long long x = 0;
  if (wvbi_core_parse_unsigned(v, hi, &x) || x < lo)
    return wvbi_error_set(err, WVBI_EINPUT, "%s: expected an integer in [%llu, %llu], found '%s'", key, lo, hi, v);
  *out = x;
  return WVBI_OK;
}

/* The results' folder: a new one or an existing folder, never the file
 * system's root (the results would be written all over it) nor a file. */
static int out_folder(const char *key, const char *v, wvbi_error *err) {
  if (!v[0]) return wvbi_error_set(err, WVBI_EINPUT, "%s: expected a folder, found ''", key);
  char real[PATH_MAX];
  struct stat st;
  if (realpath(v, real) && !strcmp(real, "/"))
    return wvbi_error_set(err, WVBI_EINPUT, "%s: expected a folder for the results, found '%s', the file system's root",
                          key, v);
  if (!stat(v, &st) && !S_ISDIR(st.st_mode))
    return wvbi_error_set(err, WVBI_EINPUT, "%s: expected a folder for the results, found '%s', an existing file", key,
                          v);
  return WVBI_OK;
}

int wvbi_sweep_request_set(wvbi_sweep_request *q, const char *key, const char *v, wvbi_error *err) {
  wvbi_sweep_options *o = &q->o;
  unsigned long long x = 0;
  int b = 0, rc = WVBI_OK;
  if (!v) v = "";
  if (is(key, "mode")) {
    if (strcmp(v, "run") && strcmp(v, "sweep"))
      return wvbi_error_set(err, WVBI_EINPUT, "%s: expected run or sweep, found '%s'", key, v);
    q->run = !strcmp(v, "run");
    o->details = o->fresh = o->stop_on_failure = q->run;
    o->analysis_threads = q->run ? 2 : 1; /* a run's one worker and its spare core */
    o->command = q->run ? "run" : "sweep";
  } else if (is(key, "scenario")) {
    if (o->n_scenarios == sizeof o->scenarios / sizeof o->scenarios[0] || !(o->scenarios[o->n_scenarios] = own(q, v)))
      return wvbi_error_set(err, WVBI_EINPUT, "%s: at most 16 scenarios", key);
    o->n_scenarios++;
  } else if (is(key, "wind_speeds") || is(key, "wind_speed")) {
    rc = set_list(key, v, o->u, &o->n_u, 64, 0, 0, 100, 0, "U or A:B:STEP or U1,U2,... in m/s (0 <= U <= 100)", err);
  } else if (is(key, "speeds_kmh") || is(key, "speed_kmh")) {
    rc = set_list(key, v, o->v, &o->n_v, 64, 0, 1, 300, 0, "V or A:B:STEP in km/h (0 < V <= 300)", err);
  } else if (is(key, "wheel_radius") || is(key, "wheel_radii")) {
    rc = set_list(key, v, o->rw, &o->n_rw, 8, 0, 0, 1.5, 1, "wheel radii in [0, 1.5) m", err);
  } else if (is(key, "roads")) {
    if (words(v, o->roads, &o->n_roads, 8, 0))
      rc = wvbi_error_set(err, WVBI_EINPUT,
                          "%s: expected at most 8 different ISO 8608 classes A..H or perfect, found '%s'", key, v);
  } else if (is(key, "correlations")) {
    char w[3][16];
    size_t n = 0;
    if (words(v, w, &n, 3, 1))
      return wvbi_error_set(err, WVBI_EINPUT, "%s: expected isotropic, full or none, each once, found '%s'", key, v);
    o->n_corr = n;
    for (size_t i = 0; i < n; i++)
      o->corr[i] = !strcmp(w[i], "full")   ? WVBI_CORR_FULL
                   : !strcmp(w[i], "none") ? WVBI_CORR_NONE
                                           : WVBI_CORR_ISOTROPIC;
  } else if (is(key, "records")) {
    q->have_records = 1;
    o->records_auto = !strcmp(v, "auto");
    if (!o->records_auto) {
      if ((rc = set_number(key, v, 1, WVBI_MAX_RECORDS, &x, err)))
        return wvbi_error_set(err, rc, "%s: expected N in [1, %d] or auto, found '%s'", key, WVBI_MAX_RECORDS, v);
      o->records = (size_t)x;
    }
  } else if (is(key, "seed")) {
    if (!(rc = set_number(key, v, 0, UINT64_MAX, &x, err))) {
      o->seed = (uint64_t)x;
      o->seed_given = 1;
    }
  } else if (is(key, "threads")) {
    if (!(rc = set_number(key, v, 1, WVBI_MAX_THREADS, &x, err))) o->threads = (int)x;
  } else if (is(key, "max_memory")) {
    const char *end = v;
    double m = 0;
    const int bad = wvbi_core_parse_number_prefix(v, &m, &end); /* decimal: 0x10 is not 16 bytes */
    const double unit = !*end ? 1 : !strcmp(end, "K") ? 1e3 : !strcmp(end, "M") ? 1e6 : !strcmp(end, "G") ? 1e9 : -1;
    if (bad || unit < 0 || !(m > 0) || !isfinite(m * unit))
      return wvbi_error_set(err, WVBI_EINPUT, "%s: expected a size in bytes, or with K, M or G (e.g. 2G), found '%s'",
                            key, v);
    o->max_memory = m * unit;
  } else if (is(key, "out")) {
    if (!(rc = out_folder(key, v, err)) && !(o->out = own(q, v)))
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s: expected a folder", key);
  } else if (is(key, "resume") || is(key, "fresh") || is(key, "details") || is(key, "stop_on_failure") ||
             is(key, "quiet") || is(key, "setup_only")) {
    if (boolean(v, &b)) return wvbi_error_set(err, WVBI_EINPUT, "%s: expected true or false, found '%s'", key, v);
    int *f = is(key, "resume")            ? &o->resume
             : is(key, "fresh")           ? &o->fresh
             : is(key, "details")         ? &o->details
             : is(key, "stop_on_failure") ? &o->stop_on_failure
             : is(key, "quiet")           ? &o->quiet
                                          : &o->setup_only;
    *f = b;
  } else {
    rc = wvbi_error_set(
        err, WVBI_EINPUT,
        "unknown option '%s': expected mode, scenario, wind_speeds, speeds_kmh, roads, correlations, "
        "wheel_radius, records, seed, threads, max_memory, out, resume, fresh, details, stop_on_failure, quiet "
        "or setup_only",
        key);
  }
  return rc;
}

/* wvbi run: one scenario at its own U, records and folder unless given. */
static int run_defaults(wvbi_sweep_request *q, const wvbi_scenario *s, wvbi_error *err) {
  wvbi_sweep_options *o = &q->o;
  if (o->n_scenarios != 1)
    return wvbi_error_set(err, WVBI_EINPUT, "run: expected one scenario, found %zu", o->n_scenarios);
  if (s->traffic.kind == WVBI_TRAFFIC_NONE)
    return wvbi_scenario_error(s, err, WVBI_EINPUT, "traffic.kind", WVBI_STUDY_NO_TRAFFIC);
  if (o->n_u > 1) return wvbi_error_set(err, WVBI_EINPUT, "wind speed: wvbi run takes one U (a sweep takes several)");
  if (!o->n_u) o->u[o->n_u++] = s->wind.mean_speed;
  if (o->n_v && s->traffic.kind != WVBI_TRAFFIC_CONVOY)
    return wvbi_error_set(err, WVBI_EINPUT, "speed-kmh: driving speeds are SUMO's with traffic.kind %s",
                          wvbi_scenario_traffic_name(s->traffic.kind));
  if (!o->out) {
    const int rc = out_folder("output.dir", s->output.dir ? s->output.dir : "", err);
    if (rc) return rc;
    o->out = own(q, s->output.dir);
  }
  return WVBI_OK;
}

/* wvbi sweep: axes not given come from the first scenario's sweep section. */
static void sweep_defaults(wvbi_sweep_options *o, const wvbi_scenario *s) {
  if (!o->n_u) {
    o->n_u = s->sweep.n_u;
    memcpy(o->u, s->sweep.u, sizeof o->u);
  }
  if (!o->n_v) {
    o->n_v = s->sweep.n_v;
    memcpy(o->v, s->sweep.v, sizeof o->v);
  }
  if (!o->n_rw) {
    o->n_rw = s->sweep.n_rw;
    memcpy(o->rw, s->sweep.rw, sizeof o->rw);
  }
  if (!o->n_roads) {
    o->n_roads = s->sweep.n_roads;
    memcpy(o->roads, s->sweep.roads, sizeof o->roads);
  }
  if (!o->n_corr) {
    o->n_corr = s->sweep.n_corr;
    memcpy(o->corr, s->sweep.corr, sizeof o->corr);
  }
}

int wvbi_sweep_request_prepare(wvbi_sweep_request *q, wvbi_error *err) {
  wvbi_sweep_options *o = &q->o;
  if (!o->n_scenarios) return wvbi_error_set(err, WVBI_EINPUT, "a scenario is required");
  wvbi_scenario *s = NULL;
  int rc = wvbi_scenario_load(o->scenarios[0], &s, err);
  if (!rc && q->run) rc = run_defaults(q, s, err);
  if (!rc && !q->run) sweep_defaults(o, s);
  if (!rc) {
    /* records: the scenario's (wvbi run), and the most for auto */
    if (!q->have_records && q->run) {
      o->records_auto = s->analysis.records_auto;
      o->records = s->analysis.records;
    }
    if (o->records_auto) o->records = s->analysis.max_records;
    if (!o->n_u)
      rc = wvbi_error_set(err, WVBI_EINPUT, "wind speeds are required (or the scenario's sweep.wind_speeds_ms)");
    else if (!o->records)
      rc = wvbi_error_set(err, WVBI_EINPUT, "records are required");
    else if (!o->out)
      rc = wvbi_error_set(err, WVBI_EINPUT, "an output folder is required");
  }
  wvbi_scenario_free(s);
  return rc;
}

int wvbi_sweep_request_run(wvbi_sweep_request *q, wvbi_error *err) {
  if (q->have_report) {
    wvbi_sweep_report_free(&q->rep);
    q->have_report = 0;
  }
  int rc = wvbi_sweep_request_prepare(q, err);
  if (rc) return rc;
  rc = wvbi_sweep_run(&q->o, &q->rep, err);
  q->have_report = 1;
  return rc;
}
