/* The memory and the order of the time of a sweep, from its sizes, before any
 * work: a sweep that would not fit is refused (exit 2) instead of growing past
 * the machine and dying hours later. Memory: what every worker holds at once
 * (a wind record, its buffeting forces, the surfaces of its options, one
 * analysis: engine, assessment records, vehicle tracks) plus what is shared
 * (modes, per U the aerodynamic matrices and the wind factors). Time: the
 * dynamics' cost per step grows with modes^2 and with vehicles x modes, the
 * wind synthesis with points x steps; the constants are those measured on the
 * default scenario (docs/performance.md), so the figure is an order only. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sweep/sweep_impl.h"
#include "wvbi/adapt.h"

/* The number at the start of the first line of file path that begins with key (a number, "max": none). */
static double number_in(const char *path, const char *key) {
  FILE *f = fopen(path, "r");
  double v = INFINITY;
  if (!f) return v;
  char line[256];
  const size_t k = strlen(key);
  while (fgets(line, sizeof line, f))
    if (strncmp(line, key, k) == 0) {
      const char *p = line + k;
      while (*p == ' ') p++;
      if (wvbi_core_parse_number_prefix(p, &v, NULL)) v = INFINITY;
      break;
    }
  fclose(f);
  return v;
}

/* Bytes the machine can give: MemAvailable and the cgroup's limit, the smaller. */
static double machine_bytes(void) {
  double avail = number_in("/proc/meminfo", "MemAvailable:") * 1024.0;
  static const char *limits[2] = {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"};
  for (int k = 0; k < 2; k++) {
    const double v = number_in(limits[k], "");
    if (v > 0 && v < avail) avail = v;
  }
  return avail;
}

/* A size that stays readable at any magnitude, 3 significant digits in B, kB,
 * MB or GB: 1 byte was "0 MB". */
static void human(double b, char *buf, size_t n) {
  static const char *const unit[4] = {"B", "kB", "MB", "GB"};
  int k = 0;
  for (; k < 3 && b >= 999.5; k++) b /= 1000; /* 999.5 would print as 1e+03 */
  wvbi_core_snprintf(buf, n, b < 999.5 ? "%.3g %s" : "%.0f %s", b, unit[k]);
}

static void duration(double s, char *buf, size_t n) {
  if (s < 90)
    wvbi_core_snprintf(buf, n, "%.0f s", s);
  else if (s < 5400)
    wvbi_core_snprintf(buf, n, "%.0f min", s / 60);
  else
    wvbi_core_snprintf(buf, n, "%.1f h", s / 3600);
}

int sweep_estimate(const sweep_plan *p, wvbi_error *err) {
  const wvbi_sweep_options *o = p->o;
  const int threads = o->threads > 0 ? o->threads : 1;
  double worker = 0, shared = 0, seconds = 0, serial = 0;
  for (size_t k = 0; k < p->n_scn; k++) {
    const sweep_scn *sc = &p->scns[k];
    const wvbi_scenario *s = sc->s;
    const double nm = (double)sc->m->n_modes, nn = (double)sc->m->n_nodes;
    wvbi_wind_spec ws;
    if (wvbi_adapt_wind_spec(s, sc->m, o->u[0], &ws, err)) return WVBI_EINPUT;
    const double M = (double)ws.n_points, N = s->wind.duration / s->analysis.dt;
    wvbi_wind_spec_free(&ws);
    const double steps = (s->analysis.duration > 0 ? s->analysis.duration : s->wind.duration) / s->analysis.dt;
    const double road_m = s->deck.platform_upstream + s->deck.length + s->deck.platform_downstream;
    const double road = road_m / s->pavement.dr;        /* profile points of a line */
    const double lines = 4.0 * (double)s->deck.n_lanes; /* a few half tracks per lane */
    const double vehicles =
        s->traffic.kind == WVBI_TRAFFIC_CONVOY ? (double)s->traffic.convoy.count : (double)s->traffic.max_vehicles;
    const double cap = s->traffic.kind == WVBI_TRAFFIC_CONVOY ? vehicles + 1 : (double)s->traffic.max_vehicles + 1;
    /* one worker's unit: wind record + buffeting + surfaces + one analysis */
    const double unit = 3 * M * N * 4 + nm * N * 4 + (double)sc->n_opt * lines * road * 4 * 2 + 2 * nm * steps * 8 +
                        3 * nm * nm * 8 + cap * 8 * nm * 8 + vehicles * steps * 2 * 8 / 4;
    worker = fmax(worker, unit);
    /* shared: modes; per U the deck's aerodynamic matrices and the wind factors (closed form: one r per point
     * and frequency, 3 components) */
    const double K = s->wind.cutoff_hz * s->wind.duration;
    shared += nn * nm * 3 * 8 + (double)o->n_u * (6 * nm * nm * 8 + 3 * K * M * 8 + 2 * nn * nm * 8);
    /* time: the dynamics of every case on every record, the wind of every (U, record); a convoy's analysis
     * lasts until its last vehicle leaves the road (convoy.c), at most the analysis' duration */
    double case_steps = (double)sc->n_v * steps;
    if (s->traffic.kind == WVBI_TRAFFIC_CONVOY) {
      case_steps = 0;
      const double len = road_m + (vehicles - 1) * s->traffic.convoy.spacing;
      for (size_t i = 0; i < sc->n_v; i++) case_steps += fmin(steps, len / (sc->v[i] / 3.6) / s->analysis.dt);
    }
    const double records = (double)o->records;
    /* per step with the assessment: 13.7 us for the default convoy's 59 modes and 9 trucks, against the
     * 12.7 us it took when this was fitted (issue 15; today's step: docs/performance.md) */
    const double per_step = 0.55e-9 * (nm * nm + 40.0 * fmin(vehicles, 100.0) * nm) + 1e-7;
    seconds +=
        records * ((double)o->n_u * (double)sc->n_opt * case_steps * per_step + (double)o->n_u * 1.1e-8 * 3 * M * N);
    /* SUMO's recording, once and before the analyses: ~3 s for the 600 s peak hour (74 vehicles on the deck) */
    if (s->traffic.kind == WVBI_TRAFFIC_SUMO) serial += 5e-7 * fmin(vehicles, 100.0) * steps;
  }
  const double total = shared + (double)threads * worker;
  const double limit = o->max_memory > 0 ? o->max_memory : machine_bytes();
  char a[32], b[32], c[32];
  human(total, a, sizeof a);
  human(limit, b, sizeof b);
  duration(serial + seconds / (double)(threads * p->size), c, sizeof c);
  if (p->rank == 0 && !o->quiet)
    wvbi_core_fprintf(stderr, "wvbi: estimate: %s of memory (%d worker%s), about %s%s\n", a, threads,
                      threads > 1 ? "s" : "", c, p->size > 1 ? " with every rank" : "");
  if (total > limit)
    return wvbi_error_set(err, WVBI_EINPUT,
                          "the %s this needs exceed the %s %s: fewer threads, a shorter record (wind.duration_s), "
                          "fewer modes (bridge.max_frequency_hz) or another machine",
                          a, b, o->max_memory > 0 ? "of --max-memory" : "the machine has available");
  return WVBI_OK;
}
