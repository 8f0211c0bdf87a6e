/* manifest.yaml: what ran, with what, and how long it took, written with
 * libyaml's emitter (every string escaped as YAML needs; enums by name). */
#include <cyaml/cyaml.h>
#include <fftw3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "wvbi/adapt.h"
#include "wvbi/results.h"

typedef struct emit {
  yaml_emitter_t em;
  char *buf;
  size_t len, cap;
  int bad;
} emit;

static int on_write(void *data, unsigned char *s, size_t n) {
  emit *e = data;
  if (e->len + n + 1 > e->cap) {
    size_t cap = e->cap ? 2 * e->cap : 16384;
    while (cap < e->len + n + 1) cap *= 2;
    char *b = realloc(e->buf, cap);
    if (!b) return 0;
    e->buf = b;
    e->cap = cap;
  }
  memcpy(e->buf + e->len, s, n);
  e->len += n;
  e->buf[e->len] = '\0';
  return 1;
}

static void ev(emit *e, yaml_event_t *event, int ok) {
  if (!ok || (!e->bad && !yaml_emitter_emit(&e->em, event))) e->bad = 1;
}

static void str(emit *e, const char *s) {
  yaml_event_t x;
  ev(e, &x, yaml_scalar_event_initialize(&x, NULL, NULL, (yaml_char_t *)(s ? s : ""), -1, 1, 1, YAML_ANY_SCALAR_STYLE));
}

static void num(emit *e, double v) {
  char b[40];
  wvbi_core_snprintf(b, sizeof b, "%.10g", v);
  str(e, b);
}

static void map_begin(emit *e, int flow) {
  yaml_event_t x;
  ev(e, &x,
     yaml_mapping_start_event_initialize(&x, NULL, NULL, 1, flow ? YAML_FLOW_MAPPING_STYLE : YAML_BLOCK_MAPPING_STYLE));
}

static void map_end(emit *e) {
  yaml_event_t x;
  ev(e, &x, yaml_mapping_end_event_initialize(&x));
}

static void seq_begin(emit *e, int flow) {
  yaml_event_t x;
  ev(e, &x,
     yaml_sequence_start_event_initialize(&x, NULL, NULL, 1,
                                          flow ? YAML_FLOW_SEQUENCE_STYLE : YAML_BLOCK_SEQUENCE_STYLE));
}

static void seq_end(emit *e) {
  yaml_event_t x;
  ev(e, &x, yaml_sequence_end_event_initialize(&x));
}

static void kv_str(emit *e, const char *k, const char *v) {
  str(e, k);
  str(e, v);
}
static void kv_num(emit *e, const char *k, double v) {
  str(e, k);
  num(e, v);
}

static void kv_nums(emit *e, const char *k, const double *v, size_t n) {
  str(e, k);
  seq_begin(e, 1);
  for (size_t i = 0; i < n; i++) num(e, v[i]);
  seq_end(e);
}

static void scenario(emit *e, const wvbi_scenario *s, size_t n_modes, const char *report) {
  map_begin(e, 0);
  kv_str(e, "file", s->path);
  kv_str(e, "name", s->name);
  str(e, "bridge");
  map_begin(e, 1);
  kv_str(e, "model", wvbi_scenario_model_name(s->bridge.model));
  kv_num(e, "modes", (double)n_modes);
  kv_num(e, "damping_ratio", s->bridge.damping);
  kv_num(e, "max_frequency_hz", s->bridge.max_frequency_hz);
  kv_num(e, "deck_length_m", s->deck.length);
  map_end(e);
  str(e, "deck_aero");
  map_begin(e, 1);
  static const char *aero[6] = {"C_D", "C_L", "C_M", "dC_D", "dC_L", "dC_M"};
  for (int k = 0; k < 6; k++) kv_num(e, aero[k], s->bridge.aero[k]);
  kv_str(e, "flutter", s->bridge.flutter);
  map_end(e);
  str(e, "wind");
  map_begin(e, 1);
  kv_nums(e, "I", s->wind.intensity, 3);
  kv_nums(e, "L_m", s->wind.length, 3);
  kv_nums(e, "C", s->wind.coherence, 3);
  kv_num(e, "duration_s", s->wind.duration);
  kv_num(e, "cutoff_hz", s->wind.cutoff_hz);
  kv_num(e, "rho", s->wind.air_density);
  map_end(e);
  str(e, "pavement");
  map_begin(e, 1);
  kv_str(e, "road", s->pavement.road);
  kv_num(e, "gd0_m3", wvbi_adapt_road_gd0(s->pavement.road, s->pavement.gd0));
  kv_num(e, "waviness", s->pavement.waviness);
  kv_num(e, "n1", s->pavement.n1);
  kv_num(e, "nN", s->pavement.nN);
  kv_num(e, "dr_m", s->pavement.dr);
  kv_str(e, "correlation", wvbi_scenario_correlation_name(s->pavement.correlation));
  kv_num(e, "wheel_radius_m", s->pavement.wheel_radius);
  map_end(e);
  str(e, "traffic");
  map_begin(e, 1);
  kv_str(e, "kind", wvbi_scenario_traffic_name(s->traffic.kind));
  if (s->traffic.kind == WVBI_TRAFFIC_CONVOY) {
    kv_num(e, "count", (double)s->traffic.convoy.count);
    kv_num(e, "spacing_m", s->traffic.convoy.spacing);
    kv_str(e, "model", s->traffic.convoy.model);
    kv_num(e, "lane", (double)s->traffic.convoy.lane);
    kv_str(e, "direction", s->traffic.convoy.direction == WVBI_FORWARD ? "forward" : "backward");
  } else if (s->traffic.kind == WVBI_TRAFFIC_SUMO || s->traffic.kind == WVBI_TRAFFIC_REPLAY) {
    kv_str(e, "file", s->traffic.kind == WVBI_TRAFFIC_SUMO ? s->traffic.sumocfg : s->traffic.replay);
    if (s->traffic.policy.active) kv_num(e, "policy_wind_threshold_ms", s->traffic.policy.wind_threshold);
  }
  map_end(e);
  if (report && report[0]) kv_str(e, "traffic_report", report);
  str(e, "analysis");
  map_begin(e, 1);
  kv_num(e, "dt_s", s->analysis.dt);
  kv_num(e, "newmark_beta", s->analysis.newmark_beta);
  kv_num(e, "newmark_gamma", s->analysis.newmark_gamma);
  kv_num(e, "coupling_tol", s->analysis.coupling_tol);
  kv_num(e, "coupling_max_iter", s->analysis.coupling_max_iter);
  char seed[32];
  snprintf(seed, sizeof seed, "%llu", (unsigned long long)s->analysis.seed);
  kv_str(e, "seed", seed);
  map_end(e);
  str(e, "assessment");
  map_begin(e, 1);
  kv_num(e, "friction", s->assessment.friction);
  kv_num(e, "a_adm_vehicle_ms2", s->assessment.a_adm_vehicle);
  kv_nums(e, "pedestrian_factors", s->assessment.ped_factor, 2);
  kv_num(e, "target_w95", s->assessment.target_w95);
  map_end(e);
  map_end(e);
}

/* The distinct values of an axis over the cases, in order of appearance. */
static void axes(emit *e, const wvbi_results_set *rs) {
  double v[64];
  size_t nv = 0;
  for (size_t i = 0; i < rs->n_cases; i++) {
    size_t k = 0;
    while (k < nv && v[k] != rs->cases[i].V) k++;
    if (k == nv && nv < 64) v[nv++] = rs->cases[i].V;
  }
  str(e, "axes");
  map_begin(e, 0);
  kv_nums(e, "wind_speeds_ms", rs->u, rs->n_u);
  kv_nums(e, "speeds_kmh", v, nv);
  str(e, "curves");
  seq_begin(e, 0);
  for (size_t g = 0; g < rs->n_groups; g++) {
    const wvbi_results_group *gr = &rs->groups[g];
    map_begin(e, 1);
    kv_str(e, "scenario", gr->scenario);
    kv_str(e, "road", gr->road);
    kv_str(e, "correlation", wvbi_scenario_correlation_name(gr->corr));
    kv_num(e, "wheel_radius_m", gr->wheel_radius);
    kv_str(e, "speeds", gr->convoy ? "convoy" : "traffic");
    map_end(e);
  }
  seq_end(e);
  map_end(e);
}

int wvbi_results_write_manifest(const wvbi_results_set *rs, const wvbi_results_manifest *m, const char *dir,
                                wvbi_error *err) {
  emit e = {0};
  yaml_event_t x;
  if (!yaml_emitter_initialize(&e.em)) return wvbi_error_set(err, WVBI_ENOMEM, "manifest: out of memory");
  yaml_emitter_set_output(&e.em, on_write, &e);
  yaml_emitter_set_unicode(&e.em, 1);
  ev(&e, &x, yaml_stream_start_event_initialize(&x, YAML_UTF8_ENCODING));
  ev(&e, &x, yaml_document_start_event_initialize(&x, NULL, NULL, NULL, 1));
  map_begin(&e, 0);
  kv_str(&e, "wvbi", WVBI_VERSION);
  kv_num(&e, "physics_version", WVBI_PHYSICS_VERSION);
  kv_str(&e, "command", m->command);
  str(&e, "libraries");
  map_begin(&e, 1);
  kv_str(&e, "fftw", fftw_version);
  kv_str(&e, "libcyaml", cyaml_version_str);
  kv_str(&e, "libyaml", yaml_get_version_string());
  map_end(&e);
  str(&e, "scenarios");
  seq_begin(&e, 0);
  for (size_t k = 0; k < m->n_scenarios; k++)
    scenario(&e, m->scenarios[k], m->n_modes[k], m->traffic_reports ? m->traffic_reports[k] : NULL);
  seq_end(&e);
  axes(&e, rs);
  kv_num(&e, "records", (double)m->n_records);
  kv_num(&e, "analyses_failed", (double)m->n_failed);
  kv_str(&e, "stopped", m->stopped ? m->stopped : "no (all records done)");
  /* the coupling iteration (each scenario's analysis.coupling_tol and
   * coupling_max_iter; docs/model.md, "Coupled system (Eq. 5) and time integration") */
  str(&e, "coupling");
  map_begin(&e, 1);
  kv_num(&e, "steps_at_max_iter", (double)m->steps_at_max_iter);
  kv_num(&e, "analyses_at_max_iter", (double)m->analyses_at_max_iter);
  map_end(&e);
  str(&e, "warnings");
  seq_begin(&e, 0);
  if (m->steps_at_max_iter > 0) {
    char w[256];
    snprintf(w, sizeof w,
             "%ld step(s) in %zu analysis(es) stopped the coupling iteration at analysis.coupling_max_iter above "
             "analysis.coupling_tol: their bridge state is less accurate than the tolerance",
             m->steps_at_max_iter, m->analyses_at_max_iter);
    str(&e, w);
  }
  seq_end(&e);
  str(&e, "seconds");
  map_begin(&e, 1);
  static const char *sec[6] = {"total", "wind_factors", "wind_records", "pavement", "dynamics", "assessment"};
  for (int k = 0; k < 6; k++) {
    char b[32];
    wvbi_core_snprintf(b, sizeof b, "%.2f", m->seconds[k]);
    kv_str(&e, sec[k], b);
  }
  map_end(&e);
  map_end(&e);
  ev(&e, &x, yaml_document_end_event_initialize(&x, 1));
  ev(&e, &x, yaml_stream_end_event_initialize(&x));
  yaml_emitter_delete(&e.em);
  int rc = WVBI_OK;
  if (e.bad || !e.buf) {
    rc = wvbi_error_set(err, WVBI_EINTERNAL, "manifest: the YAML emitter failed");
  } else {
    static const char *head = "# wvbi manifest: what ran, with what, and how long it took.\n";
    char *text = malloc(strlen(head) + e.len + 1);
    char path[4400];
    snprintf(path, sizeof path, "%s/manifest.yaml", dir);
    if (!text)
      rc = wvbi_error_set(err, WVBI_ENOMEM, "manifest: out of memory");
    else {
      strcpy(text, head);
      strcat(text, e.buf);
      rc = wvbi_io_write_text(path, text, err);
      free(text);
    }
  }
  free(e.buf);
  return rc;
}
