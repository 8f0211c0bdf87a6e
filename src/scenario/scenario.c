/* Scenario loading: schema check with positions (wvbi_io_yaml_index), libcyaml
 * load into raw structs (schema.c), then defaults and physical validation into
 * the resolved wvbi_scenario. Defaults and units: docs/scenario.md. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "scenario/scenario_impl.h"
#include "wvbi/io.h"

#define GET(ptr, def) ((ptr) ? *(ptr) : (def))

typedef struct resolve_ctx {
  wvbi_io_yaml_keys *ix;
  wvbi_scenario *s;
} resolve_ctx;

/* Records an error at `path` unless ok. Returns ok. */
static int need(resolve_ctx *c, int ok, const char *path, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
static int need(resolve_ctx *c, int ok, const char *path, const char *fmt, ...) {
  if (ok) return 1;
  char msg[800];
  va_list ap;
  va_start(ap, fmt);
  wvbi_core_vformat_message(msg, sizeof msg, fmt, ap);
  va_end(ap);
  wvbi_io_yaml_error(c->ix, path, "%s", msg);
  return 0;
}

/* A number in its physical range [lo, hi] (docs/scenario.md, "Physical
 * ranges"); lo_open: lo itself excluded. Returns 1 when it is. */
static int in(resolve_ctx *c, double v, const char *path, double lo, int lo_open, double hi, const char *unit) {
  return need(c, isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi, path,
              "expected a value in %c%g, %g] %s (a physical range), found %g", lo_open ? '(' : '[', lo, hi, unit, v);
}

/* The values of a list axis each once, and far enough apart to be told apart in
 * the results (as on the command line, src/sweep/request.c). */
static void distinct(resolve_ctx *c, const char *key, const double *x, size_t n, const char *unit) {
  size_t i = 0, j = 0;
  const int dup = wvbi_core_axis_distinct(x, n, &i, &j);
  if (!dup) return;
  char p[80];
  snprintf(p, sizeof p, "%s[%zu]", key, j);
  need(c, dup != 1, p, "expected each value once, found %g %s a second time (also at [%zu])", x[j], unit, i);
  need(c, dup != 2, p,
       "expected values that differ by at least %g relative, found %.17g %s next to %.17g at [%zu]: they "
       "would be "
       "indistinguishable in the results",
       WVBI_AXIS_REL_TOL, x[j], unit, x[i], i);
}

static void distinct_words(resolve_ctx *c, const char *key, char *const *w, size_t n) {
  for (size_t j = 1; j < n; j++)
    for (size_t i = 0; i < j; i++)
      if (!strcmp(w[i], w[j])) {
        char p[80];
        snprintf(p, sizeof p, "%s[%zu]", key, j);
        need(c, 0, p, "expected each value once, found '%s' a second time (also at [%zu])", w[j], i);
        return;
      }
}

/* A scenario's name makes folder names (results/NAME, a sweep's cases): a
 * plain file name, never a path, a hidden file or a line break. */
static void check_name(resolve_ctx *c, const char *name) {
  size_t n = 0;
  int ok = name[0] != '.';
  for (; name[n] && ok; n++) ok = isalnum((unsigned char)name[n]) || name[n] == '.' || name[n] == '_' || name[n] == '-';
  if (ok && n >= 1 && n <= 63) return;
  char shown[80];
  size_t k = 0;
  for (const char *q = name; *q && k < 70; q++) shown[k++] = isprint((unsigned char)*q) ? *q : '?';
  shown[k] = '\0';
  need(c, 0, "name",
       "expected 1 to 63 characters of A-Z, a-z, 0-9, '.', '_' and '-', not starting with '.' (it names the "
       "results' folders), found '%s%s'",
       shown, name[k] ? "..." : "");
}

/* A copy the scenario owns: a SUMO id of any length. */
static char *own(resolve_ctx *c, const char *s) {
  char *d = strdup(s);
  need(c, d != NULL, "", "out of memory");
  return d;
}

static char *resolve_path(resolve_ctx *c, const char *p) { return wvbi_core_path_join(c->s->dir, p); }

/* A vehicle model reference: a built-in name as it is, a file (.yaml)
 * resolved against the scenario's folder. */
static char *vehicle_ref(resolve_ctx *c, const char *ref) {
  const size_t n = strlen(ref);
  return n > 5 && strcmp(ref + n - 5, ".yaml") == 0 ? resolve_path(c, ref) : strdup(ref);
}

static void need_file(resolve_ctx *c, const char *resolved, const char *path) {
  /* errno read after access(): as an argument beside it, its order was unspecified */
  struct stat st;
  if (access(resolved, R_OK) != 0) {
    const int e = errno;
    need(c, 0, path, "expected a readable file, found none at %s (%s)", resolved, strerror(e));
  } else if (stat(resolved, &st) == 0 && S_ISDIR(st.st_mode)) {
    need(c, 0, path, "expected a readable file, found a folder at %s", resolved);
  }
}

/* "fixed", "free" or a spring stiffness > 0. */
static void resolve_restraint(resolve_ctx *c, const char *text, const char *path, wvbi_scenario_restraint *type,
                              double *k_out) {
  *type = WVBI_SCENARIO_FREE;
  *k_out = 0.0;
  if (!text) return;
  if (strcmp(text, "fixed") == 0) {
    *type = WVBI_SCENARIO_FIXED;
    return;
  }
  if (strcmp(text, "free") == 0) return;
  double k = 0;
  if (need(c, wvbi_core_parse_number(text, &k) == 0 && k > 0, path,
           "expected fixed, free or a spring stiffness > 0, found '%s'", text)) {
    *type = WVBI_SCENARIO_SPRING;
    *k_out = k;
  }
}

static void resolve_fe(resolve_ctx *c, const raw_fe *f) {
  wvbi_scenario_fe *d = &c->s->bridge.fe;
  d->length = f->length_m;
  d->element_length = GET(f->element_length_m, 10.0);
  d->mass = f->mass_kg_m;
  d->mass_moment = f->mass_moment_kgm2_m;
  d->ei_vertical = f->ei_vertical_nm2;
  d->ei_lateral = f->ei_lateral_nm2;
  d->gj = f->gj_nm2;
  in(c, d->length, "bridge.fe.length_m", 10, 0, 20000, "m");
  if (in(c, d->element_length, "bridge.fe.element_length_m", 0.1, 0, 100, "m"))
    need(c, d->element_length <= fmax(d->length, 0), "bridge.fe.element_length_m",
         "expected a length in (0, deck length], found %g", d->element_length);
  in(c, d->mass, "bridge.fe.mass_kg_m", 1, 0, 1e6, "kg/m");
  in(c, d->mass_moment, "bridge.fe.mass_moment_kgm2_m", 1, 0, 1e10, "kg m^2/m");
  in(c, d->ei_vertical, "bridge.fe.ei_vertical_nm2", 1e3, 0, 1e17, "N m^2");
  in(c, d->ei_lateral, "bridge.fe.ei_lateral_nm2", 1e3, 0, 1e17, "N m^2");
  in(c, d->gj, "bridge.fe.gj_nm2", 1e3, 0, 1e17, "N m^2");
  d->n_supports = f->supports_count;
  d->supports = calloc(f->supports_count + 1, sizeof *d->supports);
  for (unsigned i = 0; d->supports && i < f->supports_count; i++) {
    const raw_support *rs = &f->supports[i];
    wvbi_scenario_support *sp = &d->supports[i];
    char p[128];
    snprintf(sp->name, sizeof sp->name, "%s", rs->name);
    sp->x = rs->x_m;
    snprintf(p, sizeof p, "bridge.fe.supports[%u].x_m", i);
    need(c, sp->x >= 0 && sp->x <= d->length, p, "expected a position on the deck [0, %g] m, found %g", d->length,
         sp->x);
    const char *texts[5] = {rs->lateral, rs->rotation_lateral, rs->vertical, rs->rotation_vertical, rs->torsion};
    const char *keys[5] = {"lateral", "rotation_lateral", "vertical", "rotation_vertical", "torsion"};
    for (int k = 0; k < 5; k++) {
      snprintf(p, sizeof p, "bridge.fe.supports[%u].%s", i, keys[k]);
      resolve_restraint(c, texts[k], p, &sp->type[k], &sp->k[k]);
    }
  }
  d->n_cables = f->cables_count;
  d->cables = calloc(f->cables_count + 1, sizeof *d->cables);
  for (unsigned i = 0; d->cables && i < f->cables_count; i++) {
    const raw_cable *rc = &f->cables[i];
    wvbi_scenario_cables *cs = &d->cables[i];
    char p[128];
    cs->from = rc->from_m;
    cs->to = rc->to_m;
    cs->spacing = rc->spacing_m;
    cs->k_vertical = GET(rc->stiffness_n_m, 0.0);
    cs->ea = GET(rc->ea_n, 0.0);
    cs->tower_x = GET(rc->tower_x_m, 0.0);
    cs->tower_height = GET(rc->tower_height_m, 0.0);
    snprintf(p, sizeof p, "bridge.fe.cables[%u]", i);
    need(c, cs->from >= 0 && cs->to <= d->length && cs->from <= cs->to, p,
         "expected 0 <= from_m <= to_m <= %g, found from_m %g, to_m %g", d->length, cs->from, cs->to);
    snprintf(p, sizeof p, "bridge.fe.cables[%u].spacing_m", i);
    in(c, cs->spacing, p, 0.5, 0, 1000, "m");
    snprintf(p, sizeof p, "bridge.fe.cables[%u]", i);
    if (need(c, (rc->stiffness_n_m != NULL) != (rc->ea_n != NULL), p,
             "expected exactly one of stiffness_n_m or ea_n (with tower_x_m, tower_height_m)")) {
      if (rc->stiffness_n_m) {
        snprintf(p, sizeof p, "bridge.fe.cables[%u].stiffness_n_m", i);
        in(c, cs->k_vertical, p, 1, 0, 1e12, "N/m");
      } else {
        snprintf(p, sizeof p, "bridge.fe.cables[%u].ea_n", i);
        in(c, cs->ea, p, 1e3, 0, 1e14, "N");
        snprintf(p, sizeof p, "bridge.fe.cables[%u].tower_height_m", i);
        in(c, cs->tower_height, p, 1, 0, 1000, "m");
        snprintf(p, sizeof p, "bridge.fe.cables[%u]", i);
        need(c, rc->tower_x_m != NULL, p, "tower_x_m is required with ea_n");
      }
    }
  }
}

static void resolve_ccx(resolve_ctx *c, const raw_ccx *x) {
  wvbi_scenario *s = c->s;
  s->bridge.ccx.inp = resolve_path(c, x->inp);
  need_file(c, s->bridge.ccx.inp, "bridge.ccx.inp");
  if (x->dat) {
    s->bridge.ccx.dat = resolve_path(c, x->dat);
    need_file(c, s->bridge.ccx.dat, "bridge.ccx.dat");
  }
  if (x->frd) {
    need(c, x->dat != NULL, "bridge.ccx.frd", "frd goes with dat (the .dat of the same run)");
    s->bridge.ccx.frd = resolve_path(c, x->frd);
    need_file(c, s->bridge.ccx.frd, "bridge.ccx.frd");
  }
  snprintf(s->bridge.ccx.deck_set, sizeof s->bridge.ccx.deck_set, "%s", x->deck_set ? x->deck_set : "DECK");
  snprintf(s->bridge.ccx.axes, sizeof s->bridge.ccx.axes, "%s", x->axes ? x->axes : "x,y,z");
  s->bridge.ccx.x_a1 = GET(x->x_a1_m, 0.0);
  s->bridge.ccx.deck_mass = *x->deck_mass_kg_m;
  s->bridge.ccx.deck_mass_moment = *x->deck_mass_moment_kgm2_m;
  s->bridge.ccx.min_deck_share = GET(x->min_deck_share, 0.0);
  in(c, s->bridge.ccx.x_a1, "bridge.ccx.x_a1_m", -1e6, 0, 1e6, "m");
  in(c, s->bridge.ccx.deck_mass, "bridge.ccx.deck_mass_kg_m", 1, 0, 1e6, "kg/m");
  in(c, s->bridge.ccx.deck_mass_moment, "bridge.ccx.deck_mass_moment_kgm2_m", 1, 0, 1e10, "kg m^2/m");
  in(c, s->bridge.ccx.min_deck_share, "bridge.ccx.min_deck_share", 0, 0, 1, "");
}

static void resolve_deck(resolve_ctx *c, const raw_deck *r) {
  static const raw_deck none = {0};
  if (!r) r = &none;
  wvbi_deck_geometry *g = &c->s->deck;
  g->width = GET(r->width_m, 39.8);
  g->platform_upstream = GET(r->platform_upstream_m, 340.0);
  g->platform_downstream = GET(r->platform_downstream_m, 340.0);
  g->joint_length = GET(r->joint_length_m, 1.92);
  g->left_hand = r->traffic_side == 0;
  g->lanes_per_direction = GET(r->lanes_per_direction, 3u);
  g->lane_width = GET(r->lane_width_m, 3.65);
  double median = GET(r->median_width_m, 6.0);
  in(c, g->width, "bridge.deck.width_m", 2, 0, 100, "m");
  in(c, g->platform_upstream, "bridge.deck.platform_upstream_m", 0, 0, 10000, "m");
  in(c, g->platform_downstream, "bridge.deck.platform_downstream_m", 0, 0, 10000, "m");
  if (in(c, g->joint_length, "bridge.deck.joint_length_m", 0, 0, 20, "m"))
    need(c, g->joint_length <= g->platform_upstream && g->joint_length <= g->platform_downstream,
         "bridge.deck.joint_length_m", "expected a joint no longer than either platform (%g m, %g m), found %g",
         g->platform_upstream, g->platform_downstream, g->joint_length);
  in(c, g->lane_width, "bridge.deck.lane_width_m", 2, 0, 6, "m");
  in(c, median, "bridge.deck.median_width_m", 0, 0, 50, "m");
  if (!need(c, g->lanes_per_direction >= 1 && 2 * g->lanes_per_direction <= WVBI_MAX_LANES,
            "bridge.deck.lanes_per_direction", "expected 1 to %d lanes per direction, found %zu", WVBI_MAX_LANES / 2,
            g->lanes_per_direction))
    return;
  const size_t n = g->lanes_per_direction;
  g->n_lanes = 2 * n;
  if (r->lane_eccentricities_m &&
      !need(c, r->lane_eccentricities_m_count == 2 * n, "bridge.deck.lane_eccentricities_m",
            "expected %zu values (forward lanes 0..%zu then backward lanes 0..%zu), found %u", 2 * n, n - 1, n - 1,
            r->lane_eccentricities_m_count))
    return;
  /* Kerb lane 0 is the outermost; forward traffic (+x) keeps to +y when driving on the left. */
  const double side = g->left_hand ? 1.0 : -1.0;
  for (size_t d = 0; d < 2; d++)
    for (size_t i = 0; i < n; i++) {
      wvbi_lane *l = &g->lanes[d * n + i];
      l->direction = d == 0 ? WVBI_FORWARD : WVBI_BACKWARD;
      l->index = (int)i;
      double e = median / 2 + ((double)(n - i) - 0.5) * g->lane_width;
      l->e = r->lane_eccentricities_m ? r->lane_eccentricities_m[d * n + i] : (d == 0 ? side : -side) * e;
      char p[96];
      snprintf(p, sizeof p, r->lane_eccentricities_m ? "bridge.deck.lane_eccentricities_m[%zu]" : "bridge.deck",
               d * n + i);
      need(c, fabs(l->e) + g->lane_width / 2 <= g->width / 2 + 1e-9, p,
           "lane %s %zu (centre at %g m, width %g m) does not fit on a deck %g m wide", d == 0 ? "forward" : "backward",
           i, l->e, g->lane_width, g->width);
    }
  if (r->sidewalk_eccentricities_m) {
    g->n_sidewalks = r->sidewalk_eccentricities_m_count;
    for (size_t i = 0; i < g->n_sidewalks; i++) {
      g->sidewalk_e[i] = r->sidewalk_eccentricities_m[i];
      char p[96];
      snprintf(p, sizeof p, "bridge.deck.sidewalk_eccentricities_m[%zu]", i);
      need(c, fabs(g->sidewalk_e[i]) <= g->width / 2, p, "expected |e| <= half the deck width (%g m), found %g",
           g->width / 2, g->sidewalk_e[i]);
    }
  } else {
    g->n_sidewalks = 2;
    g->sidewalk_e[0] = 18.5;
    g->sidewalk_e[1] = -18.5;
    need(c, 18.5 <= g->width / 2, "bridge.deck.width_m",
         "the default sidewalk lines at +-18.5 m do not fit on a deck %g m wide: set sidewalk_eccentricities_m",
         g->width);
  }
}

/* A polyline of bridge.axis: finite points, consecutive ones apart. */
static size_t resolve_polyline(resolve_ctx *c, double (*in)[2], unsigned n, const char *key, double (*out)[2]) {
  char p[96];
  for (unsigned i = 0; i < n; i++) {
    snprintf(p, sizeof p, "bridge.axis.%s[%u]", key, i);
    if (!need(c, isfinite(in[i][0]) && isfinite(in[i][1]), p,
              "expected finite network coordinates [x, y], found [%g, %g]", in[i][0], in[i][1]))
      return 0;
    if (i > 0 &&
        !need(c, hypot(in[i][0] - in[i - 1][0], in[i][1] - in[i - 1][1]) > 1e-3, p,
              "expected a point apart from the one before (%g, %g), found the same point", in[i - 1][0], in[i - 1][1]))
      return 0;
    out[i][0] = in[i][0];
    out[i][1] = in[i][1];
  }
  return n;
}

/* bridge.axis: the deck axis, the platforms and the deck's edges in the SUMO
 * network (docs/scenario.md). Whether the edges exist is for the traffic
 * module to say, with the network loaded. */
static void resolve_axis(resolve_ctx *c, const raw_axis *r) {
  wvbi_scenario_axis *a = &c->s->axis;
  memset(a, 0, sizeof *a);
  a->z_tolerance = 2.5;
  a->scale_tolerance = 0.02;
  if (!r) return;
  a->n_points = resolve_polyline(c, r->points_m, r->points_m_count, "points_m", a->points);
  a->n_upstream = resolve_polyline(c, r->upstream_m, r->upstream_m_count, "upstream_m", a->upstream);
  a->n_downstream = resolve_polyline(c, r->downstream_m, r->downstream_m_count, "downstream_m", a->downstream);
  if (a->n_points && a->n_upstream) {
    const double *e = a->upstream[a->n_upstream - 1], *a1 = a->points[0];
    need(c, hypot(e[0] - a1[0], e[1] - a1[1]) <= 0.01, "bridge.axis.upstream_m",
         "expected the upstream platform to end at A1 (%g, %g), the first point of points_m; it ends at (%g, %g)",
         a1[0], a1[1], e[0], e[1]);
  }
  if (a->n_points && a->n_downstream) {
    const double *b = a->downstream[0], *a2 = a->points[a->n_points - 1];
    need(c, hypot(b[0] - a2[0], b[1] - a2[1]) <= 0.01, "bridge.axis.downstream_m",
         "expected the downstream platform to start at A2 (%g, %g), the last point of points_m; it starts at (%g, %g)",
         a2[0], a2[1], b[0], b[1]);
  }
  a->n_edges = r->edges_count;
  for (unsigned i = 0; i < r->edges_count; i++) a->edges[i] = own(c, r->edges[i]);
  a->n_reverse_edges = r->reverse_edges_count;
  for (unsigned i = 0; i < r->reverse_edges_count; i++) a->reverse_edges[i] = own(c, r->reverse_edges[i]);
  need(c, !a->n_reverse_edges || a->n_edges || a->n_points, "bridge.axis.reverse_edges",
       "expected edges (towards A2) or points_m with reverse_edges: they alone do not say where A1 is");
  a->has_z = r->z_m != NULL;
  a->z = GET(r->z_m, 0.0);
  a->z_tolerance = GET(r->z_tolerance_m, 2.5);
  need(c, isfinite(a->z), "bridge.axis.z_m", "expected a finite level, found %g", a->z);
  need(c, a->z_tolerance > 0 && isfinite(a->z_tolerance), "bridge.axis.z_tolerance_m",
       "expected a tolerance > 0 m, found %g", a->z_tolerance);
  a->scale_tolerance = GET(r->scale_tolerance, 0.02);
  need(c, a->scale_tolerance > 0 && a->scale_tolerance <= 0.5, "bridge.axis.scale_tolerance",
       "expected a fraction of the deck's length in (0, 0.5], found %g", a->scale_tolerance);
  a->half_width = GET(r->half_width_m, 0.0); /* 0: half the deck's width, checked with the deck */
  if (r->half_width_m) in(c, a->half_width, "bridge.axis.half_width_m", 0, 1, 1000, "m");
}

static void resolve_bridge(resolve_ctx *c, const raw_bridge *b) {
  wvbi_scenario *s = c->s;
  s->bridge.model = (wvbi_bridge_model)b->model;
  s->bridge.damping = GET(b->damping_ratio, 0.005);
  s->bridge.damping_given = b->damping_ratio != NULL;
  s->bridge.max_frequency_hz = GET(b->max_frequency_hz, 2.7);
  need(c, s->bridge.damping >= 0 && s->bridge.damping < 1, "bridge.damping_ratio",
       "expected a damping ratio in [0, 1), found %g", s->bridge.damping);
  in(c, s->bridge.max_frequency_hz, "bridge.max_frequency_hz", 0, 1, 50, "Hz");
  if (b->modes_count) {
    s->bridge.n_select = b->modes_count;
    s->bridge.select = calloc(b->modes_count, sizeof *s->bridge.select);
    for (unsigned i = 0; s->bridge.select && i < b->modes_count; i++) {
      char p[64];
      snprintf(p, sizeof p, "bridge.modes[%u]", i);
      need(c, b->modes[i] >= 1, p, "expected a mode number >= 1, found %u", b->modes[i]);
      s->bridge.select[i] = b->modes[i];
    }
  }
  switch (s->bridge.model) {
  case WVBI_BRIDGE_QUEENSFERRY:
    need(c, !b->ccx, "bridge.ccx", "a CalculiX model is for model: ccx");
    need(c, !b->fe, "bridge.fe", "fe properties are for model: fe (queensferry-like has its own)");
    need(c, !b->import, "bridge.import", "import files are for model: import");
    break;
  case WVBI_BRIDGE_FE:
    need(c, !b->ccx, "bridge.ccx", "a CalculiX model is for model: ccx");
    need(c, !b->import, "bridge.import", "import files are for model: import");
    if (need(c, b->fe != NULL, "bridge.model", "model: fe needs a bridge.fe section")) resolve_fe(c, b->fe);
    break;
  case WVBI_BRIDGE_CCX:
    need(c, !b->fe, "bridge.fe", "fe properties are for model: fe");
    need(c, !b->import, "bridge.import", "import files are for model: import");
    if (need(c, b->ccx != NULL, "bridge.model", "model: ccx needs a bridge.ccx section")) resolve_ccx(c, b->ccx);
    break;
  case WVBI_BRIDGE_IMPORT:
    need(c, !b->ccx, "bridge.ccx", "a CalculiX model is for model: ccx");
    need(c, !b->fe, "bridge.fe", "fe properties are for model: fe");
    if (need(c, b->import != NULL, "bridge.model", "model: import needs a bridge.import section")) {
      s->bridge.frequencies_csv = resolve_path(c, b->import->frequencies);
      s->bridge.shapes_csv = resolve_path(c, b->import->shapes);
      need_file(c, s->bridge.frequencies_csv, "bridge.import.frequencies");
      need_file(c, s->bridge.shapes_csv, "bridge.import.shapes");
    }
    break;
  }
  resolve_deck(c, b->deck);
  resolve_axis(c, b->axis);
  static const raw_aero none = {0};
  const raw_aero *ae = b->aero ? b->aero : &none;
  const double def[6] = {0.12, 0.0, 0.0, 0.0, 2.0 * M_PI, M_PI / 2.0};
  double *const src[6] = {ae->drag, ae->lift, ae->moment, ae->drag_slope, ae->lift_slope, ae->moment_slope};
  for (int k = 0; k < 6; k++) s->bridge.aero[k] = src[k] ? *src[k] : def[k];
  static const char *aero_keys[6] = {"bridge.aero.drag_coefficient",   "bridge.aero.lift_coefficient",
                                     "bridge.aero.moment_coefficient", "bridge.aero.drag_slope_per_rad",
                                     "bridge.aero.lift_slope_per_rad", "bridge.aero.moment_slope_per_rad"};
  in(c, s->bridge.aero[0], aero_keys[0], 0, 0, 10, "");
  for (int k = 1; k < 3; k++) in(c, s->bridge.aero[k], aero_keys[k], -10, 0, 10, "");
  for (int k = 3; k < 6; k++) in(c, s->bridge.aero[k], aero_keys[k], -50, 0, 50, "per rad");
  snprintf(s->bridge.flutter, sizeof s->bridge.flutter, "%s", ae->flutter ? ae->flutter : "flat-plate");
  if (strcmp(s->bridge.flutter, "flat-plate") != 0) {
    char *p = resolve_path(c, s->bridge.flutter);
    snprintf(s->bridge.flutter, sizeof s->bridge.flutter, "%s", p ? p : "");
    need_file(c, s->bridge.flutter, "bridge.aero.flutter");
    free(p);
  }
}

const char *wvbi_scenario_model_name(wvbi_bridge_model m) {
  return m == WVBI_BRIDGE_QUEENSFERRY ? "queensferry-like"
         : m == WVBI_BRIDGE_FE        ? "fe"
         : m == WVBI_BRIDGE_CCX       ? "ccx"
                                      : "import";
}

const char *wvbi_scenario_traffic_name(wvbi_traffic_kind k) {
  switch (k) {
  case WVBI_TRAFFIC_CONVOY: return "convoy";
  case WVBI_TRAFFIC_SUMO: return "sumo";
  case WVBI_TRAFFIC_REPLAY: return "replay";
  default: return "none";
  }
}

const char *wvbi_scenario_correlation_name(wvbi_correlation c) {
  return c == WVBI_CORR_ISOTROPIC ? "isotropic" : c == WVBI_CORR_FULL ? "full" : "none";
}

const char *wvbi_scenario_ratio_name(wvbi_ratio r) {
  static const char *names[WVBI_N_RATIOS] = {"accident",       "overturning", "sideslip",    "comfort_centroid",
                                             "comfort_driver", "ped_lateral", "ped_vertical"};
  return (r >= 0 && r < WVBI_N_RATIOS) ? names[r] : "?";
}

static void resolve_wind(resolve_ctx *c, const raw_wind *w) {
  static const raw_wind none = {0};
  if (!w) w = &none;
  wvbi_scenario *s = c->s;
  s->wind.mean_speed = GET(w->mean_speed_ms, 20.0);
  const double *inten[3] = {w->intensity_u, w->intensity_v, w->intensity_w};
  const double *len[3] = {w->length_u_m, w->length_v_m, w->length_w_m};
  const double *coh[3] = {w->coherence_u, w->coherence_v, w->coherence_w};
  static const double din[3] = {0.11, 0.08, 0.06}, dlen[3] = {108, 54, 30}, dcoh[3] = {10, 6.5, 6.5};
  static const char comp[3] = {'u', 'v', 'w'};
  for (int k = 0; k < 3; k++) {
    char p[64];
    s->wind.intensity[k] = GET(inten[k], din[k]);
    s->wind.length[k] = GET(len[k], dlen[k]);
    s->wind.coherence[k] = GET(coh[k], dcoh[k]);
    snprintf(p, sizeof p, "wind.intensity_%c", comp[k]);
    in(c, s->wind.intensity[k], p, 0, 1, 0.5, "");
    snprintf(p, sizeof p, "wind.length_%c_m", comp[k]);
    in(c, s->wind.length[k], p, 1, 0, 1000, "m");
    snprintf(p, sizeof p, "wind.coherence_%c", comp[k]);
    in(c, s->wind.coherence[k], p, 0, 1, 100, "");
  }
  s->wind.duration = GET(w->duration_s, 600.0);
  s->wind.air_density = GET(w->air_density_kg_m3, 1.25);
  s->wind.point_spacing = GET(w->point_spacing_m, 10.0);
  s->wind.cutoff_hz = GET(w->cutoff_hz, 5.0);
  in(c, s->wind.mean_speed, "wind.mean_speed_ms", 0, 0, 100, "m/s");
  in(c, s->wind.duration, "wind.duration_s", 10, 0, 86400, "s");
  in(c, s->wind.air_density, "wind.air_density_kg_m3", 0.5, 0, 2, "kg/m^3");
  in(c, s->wind.point_spacing, "wind.point_spacing_m", 0.5, 0, 1000, "m");
  in(c, s->wind.cutoff_hz, "wind.cutoff_hz", 0, 1, 50, "Hz");
}

static void resolve_pavement(resolve_ctx *c, const raw_pavement *r) {
  static const raw_pavement none = {0};
  if (!r) r = &none;
  wvbi_scenario *s = c->s;
  const char *road = r->road ? r->road : (r->gd0_m3 ? "custom" : "A");
  snprintf(s->pavement.road, sizeof s->pavement.road, "%s", road);
  int is_class = strlen(road) == 1 && road[0] >= 'A' && road[0] <= 'H';
  int ok = need(c, is_class || strcmp(road, "perfect") == 0 || strcmp(road, "custom") == 0, "pavement.road",
                "expected an ISO 8608 class A..H, perfect or custom, found '%s'", road);
  if (ok && is_class) {
    need(c, !r->gd0_m3, "pavement.gd0_m3", "gd0_m3 is for road: custom (class %s sets it)", road);
  } else if (ok && strcmp(road, "custom") == 0) {
    s->pavement.gd0 = GET(r->gd0_m3, 0.0);
    if (!r->gd0_m3)
      need(c, 0, "pavement.road", "road: custom needs gd0_m3");
    else
      in(c, s->pavement.gd0, "pavement.gd0_m3", 0, 1, 1, "m^3");
  }
  s->pavement.waviness = GET(r->waviness, 2.0);
  s->pavement.n0 = GET(r->n0_cycles_m, 0.1);
  s->pavement.n1 = GET(r->n1_cycles_m, 0.01);
  s->pavement.nN = GET(r->nN_cycles_m, 30.0);
  s->pavement.dr = GET(r->dr_m, 0.01);
  s->pavement.correlation = (wvbi_correlation)r->correlation;
  s->pavement.misalignment = GET(r->misalignment_m, 0.0);
  s->pavement.wheel_radius = GET(r->wheel_radius_m, 0.0);
  need(c, s->pavement.wheel_radius >= 0 && s->pavement.wheel_radius < 1.5, "pavement.wheel_radius_m",
       "expected a wheel radius in [0, 1.5) m (0: no tyre filter), found %g", s->pavement.wheel_radius);
  in(c, s->pavement.waviness, "pavement.waviness", 0.5, 0, 5, "");
  in(c, s->pavement.n0, "pavement.n0_cycles_m", 0, 1, 10, "cycles/m");
  in(c, s->pavement.nN, "pavement.nN_cycles_m", 0, 1, 200, "cycles/m");
  need(c, s->pavement.n1 > 0 && s->pavement.n1 < s->pavement.nN, "pavement.n1_cycles_m",
       "expected 0 < n1 < nN (%g), found %g", s->pavement.nN, s->pavement.n1);
  if (in(c, s->pavement.dr, "pavement.dr_m", 1e-4, 0, 1, "m"))
    need(c, s->pavement.dr <= 1.0 / (2.0 * s->pavement.nN) + 1e-12, "pavement.dr_m",
         "expected a spacing <= 1/(2 nN) = %g m to resolve nN = %g cycles/m, found %g", 1.0 / (2.0 * s->pavement.nN),
         s->pavement.nN, s->pavement.dr);
  need(c, isfinite(s->pavement.misalignment) && fabs(s->pavement.misalignment) < 0.5, "pavement.misalignment_m",
       "expected a joint step below 0.5 m, found %g", s->pavement.misalignment);
}

static void resolve_traffic(resolve_ctx *c, const raw_traffic *t) {
  wvbi_scenario *s = c->s;
  s->traffic.kind = t ? (wvbi_traffic_kind)t->kind : WVBI_TRAFFIC_NONE;
  static const raw_convoy none = {0};
  const raw_convoy *cv = (t && t->convoy) ? t->convoy : &none;
  s->traffic.convoy.count = GET(cv->count, 9u);
  s->traffic.convoy.spacing = GET(cv->spacing_m, 70.0);
  s->traffic.convoy.speed_kmh = GET(cv->speed_kmh, 100.0);
  s->traffic.convoy.lane = GET(cv->lane, 0u);
  s->traffic.convoy.direction = cv->direction == WVBI_FORWARD ? WVBI_FORWARD : WVBI_BACKWARD;
  s->traffic.convoy.model = vehicle_ref(c, cv->model ? cv->model : "truck12");
  s->traffic.max_vehicles = 512;
  if (!t) return;
  if (t->max_vehicles) s->traffic.max_vehicles = *t->max_vehicles;
  need(c, s->traffic.max_vehicles >= 1 && s->traffic.max_vehicles <= 100000, "traffic.max_vehicles",
       "expected 1 to 100000, found %zu", s->traffic.max_vehicles);
  if (t->sumo_port) s->traffic.sumo_port = (int)*t->sumo_port;
  need(c, s->traffic.sumo_port >= 0 && s->traffic.sumo_port < 65536, "traffic.sumo_port",
       "expected a port 1..65535, found %d", s->traffic.sumo_port);
  s->traffic.warmup = GET(t->warmup_s, 0.0);
  in(c, s->traffic.warmup, "traffic.warmup_s", 0, 0, 86400, "s");
  if (t->policy) {
    s->traffic.policy.active = 1;
    s->traffic.policy.wind_threshold = GET(t->policy->wind_threshold_ms, 0.0);
    s->traffic.policy.speed_limit_kmh = GET(t->policy->deck_speed_limit_kmh, 0.0);
    in(c, s->traffic.policy.wind_threshold, "traffic.policy.wind_threshold_ms", 0, 0, 100, "m/s");
    in(c, s->traffic.policy.speed_limit_kmh, "traffic.policy.deck_speed_limit_kmh", 0, 0, 300, "km/h");
    s->traffic.policy.n_closed = t->policy->close_to_count;
    for (unsigned i = 0; i < t->policy->close_to_count; i++)
      snprintf(s->traffic.policy.closed[i], sizeof s->traffic.policy.closed[i], "%s", t->policy->close_to[i]);
  }
  if (s->traffic.kind == WVBI_TRAFFIC_CONVOY) {
    in(c, (double)s->traffic.convoy.count, "traffic.convoy.count", 1, 0, 10000, "vehicles");
    in(c, s->traffic.convoy.spacing, "traffic.convoy.spacing_m", 1, 0, 10000, "m");
    need(c, s->traffic.convoy.speed_kmh > 0 && s->traffic.convoy.speed_kmh <= 300, "traffic.convoy.speed_kmh",
         "expected a speed in (0, 300] km/h, found %g", s->traffic.convoy.speed_kmh);
    need(c, s->traffic.convoy.lane < s->deck.lanes_per_direction, "traffic.convoy.lane",
         "expected a lane index 0..%zu (the deck has %zu lanes per direction), found %zu",
         s->deck.lanes_per_direction ? s->deck.lanes_per_direction - 1 : 0, s->deck.lanes_per_direction,
         s->traffic.convoy.lane);
  } else if (s->traffic.kind == WVBI_TRAFFIC_SUMO) {
    if (need(c, t->sumocfg != NULL, "traffic.kind", "kind: sumo needs traffic.sumocfg")) {
      s->traffic.sumocfg = resolve_path(c, t->sumocfg);
      need_file(c, s->traffic.sumocfg, "traffic.sumocfg");
    }
  } else if (s->traffic.kind == WVBI_TRAFFIC_REPLAY) {
    if (need(c, t->replay != NULL, "traffic.kind", "kind: replay needs traffic.replay")) {
      s->traffic.replay = resolve_path(c, t->replay);
      need_file(c, s->traffic.replay, "traffic.replay");
    }
  }
}

/* traffic.counts: files and the hour (the counts themselves are read with the network). */
static void resolve_counts(resolve_ctx *c, const raw_traffic *t) {
  wvbi_scenario_counts *k = &c->s->counts;
  k->hour = 8;
  if (!t || !t->counts) return;
  need(c, t->kind == WVBI_TRAFFIC_SUMO, "traffic.counts",
       "expected traffic.kind: sumo with counts (SUMO drives the demand)");
  k->file = resolve_path(c, t->counts->file);
  need_file(c, k->file, "traffic.counts.file");
  if (t->counts->hour) k->hour = (int)*t->counts->hour;
  need(c, k->hour >= 0 && k->hour <= 23, "traffic.counts.hour", "expected an hour of the day 0..23, found %d", k->hour);
  if (t->counts->routes) {
    k->routes = resolve_path(c, t->counts->routes);
    need_file(c, k->routes, "traffic.counts.routes");
  }
}

static void resolve_analysis(resolve_ctx *c, const raw_analysis *a) {
  static const raw_analysis none = {0};
  if (!a) a = &none;
  wvbi_scenario *s = c->s;
  s->analysis.dt = GET(a->dt_s, 0.01);
  s->analysis.duration = GET(a->duration_s, 0.0);
  s->analysis.max_records = GET(a->max_records, 100u);
  s->analysis.seed = GET(a->seed, (uint64_t)1);
  s->analysis.newmark_beta = GET(a->newmark_beta, 0.25);
  s->analysis.newmark_gamma = GET(a->newmark_gamma, 0.5);
  /* the engine's defaults (wvbi_engine_config) */
  s->analysis.coupling_tol = GET(a->coupling_tol, 1e-10);
  const unsigned max_iter = GET(a->coupling_max_iter, 20u);
  s->analysis.coupling_max_iter = max_iter <= 1000 ? (int)max_iter : 1001;
  s->analysis.records = 10;
  if (a->records) {
    if (strcmp(a->records, "auto") == 0) {
      s->analysis.records_auto = 1;
      s->analysis.records = 0;
    } else {
      unsigned long long v = 0;
      if (need(c, wvbi_core_parse_unsigned(a->records, WVBI_MAX_RECORDS, &v) == 0 && v >= 1, "analysis.records",
               "expected a number of records in [1, %d] or auto, found '%s'", WVBI_MAX_RECORDS, a->records))
        s->analysis.records = (size_t)v;
    }
  }
  in(c, s->analysis.dt, "analysis.dt_s", 1e-4, 0, 0.1, "s");
  in(c, s->analysis.duration, "analysis.duration_s", 0, 0, 86400, "s (0: until the last vehicle leaves)");
  s->analysis.n_speeds = a->speeds_kmh_count;
  for (unsigned i = 0; i < a->speeds_kmh_count; i++) {
    char p[64];
    snprintf(p, sizeof p, "analysis.speeds_kmh[%u]", i);
    s->analysis.speeds_kmh[i] = a->speeds_kmh[i];
    need(c, a->speeds_kmh[i] > 0 && a->speeds_kmh[i] <= 300, p, "expected a speed in (0, 300] km/h, found %g",
         a->speeds_kmh[i]);
  }
  distinct(c, "analysis.speeds_kmh", a->speeds_kmh, a->speeds_kmh_count, "km/h");
  in(c, (double)s->analysis.max_records, "analysis.max_records", 1, 0, WVBI_MAX_RECORDS, "records");
  in(c, s->analysis.coupling_tol, "analysis.coupling_tol", 1e-14, 0, 1e-3, "(relative)");
  in(c, (double)s->analysis.coupling_max_iter, "analysis.coupling_max_iter", 1, 0, 1000, "iterations");
  need(c, s->analysis.newmark_gamma >= 0.5 && s->analysis.newmark_gamma <= 1, "analysis.newmark_gamma",
       "expected gamma in [0.5, 1] (unconditional stability needs gamma >= 0.5), found %g", s->analysis.newmark_gamma);
  need(c, s->analysis.newmark_beta >= 0.25 * s->analysis.newmark_gamma && s->analysis.newmark_beta <= 0.5,
       "analysis.newmark_beta", "expected beta in [gamma/4, 0.5] (unconditionally stable Newmark), found %g",
       s->analysis.newmark_beta);
}

static void resolve_rest(resolve_ctx *c, const raw_scenario *r) {
  wvbi_scenario *s = c->s;
  static const raw_assessment none = {0};
  const raw_assessment *as = r->assessment ? r->assessment : &none;
  s->assessment.friction = GET(as->friction, 0.9);
  s->assessment.a_adm_vehicle = GET(as->a_adm_vehicle_ms2, 1.2);
  s->assessment.target_w95 = GET(as->target_w95, 0.1);
  in(c, s->assessment.friction, "assessment.friction", 0, 1, 2, "");
  in(c, s->assessment.a_adm_vehicle, "assessment.a_adm_vehicle_ms2", 0, 1, 20, "m/s^2");
  in(c, s->assessment.target_w95, "assessment.target_w95", 0, 1, 10, "");
  s->assessment.ped_factor[0] = GET(as->pedestrian_factor_frequent, 60.0);
  s->assessment.ped_factor[1] = GET(as->pedestrian_factor_storm, 180.0);
  in(c, s->assessment.ped_factor[0], "assessment.pedestrian_factor_frequent", 0, 1, 1e4, "");
  in(c, s->assessment.ped_factor[1], "assessment.pedestrian_factor_storm", 0, 1, 1e4, "");
  if (as->pedestrian_curves) {
    /* a built-in table by name (data/comfort/<name>.csv), or a file */
    const char *pc = as->pedestrian_curves;
    char builtin[4096];
    if (!strchr(pc, '/') && !strstr(pc, ".csv")) {
      snprintf(builtin, sizeof builtin, "%s/comfort/%s.csv", wvbi_core_data_dir(), pc);
      pc = builtin;
    }
    char *p = resolve_path(c, pc);
    snprintf(s->assessment.pedestrian_curves, sizeof s->assessment.pedestrian_curves, "%s", p ? p : "");
    need_file(c, s->assessment.pedestrian_curves, "assessment.pedestrian_curves");
    free(p);
  }
  s->assessment.auto_mask = (1u << WVBI_RATIO_ACCIDENT) | (1u << WVBI_RATIO_COMFORT_DRIVER);
  if (as->auto_ratios) {
    s->assessment.auto_mask = 0;
    for (unsigned i = 0; i < as->auto_ratios_count; i++) {
      int found = -1;
      for (int r = 0; r < WVBI_N_RATIOS; r++)
        if (strcmp(as->auto_ratios[i], wvbi_scenario_ratio_name((wvbi_ratio)r)) == 0) found = r;
      char p[64];
      snprintf(p, sizeof p, "assessment.auto_ratios[%u]", i);
      if (need(c, found >= 0, p,
               "expected one of accident, overturning, sideslip, comfort_centroid, comfort_driver, ped_lateral, "
               "ped_vertical, found '%s'",
               as->auto_ratios[i]))
        s->assessment.auto_mask |= 1u << found;
    }
  }
  if (r->sweep) {
    const raw_sweep *w = r->sweep;
    s->sweep.n_u = w->wind_speeds_ms_count;
    for (unsigned i = 0; i < w->wind_speeds_ms_count; i++) {
      char p[64];
      snprintf(p, sizeof p, "sweep.wind_speeds_ms[%u]", i);
      in(c, w->wind_speeds_ms[i], p, 0, 0, 100, "m/s");
      s->sweep.u[i] = w->wind_speeds_ms[i];
    }
    distinct(c, "sweep.wind_speeds_ms", w->wind_speeds_ms, w->wind_speeds_ms_count, "m/s");
    s->sweep.n_v = w->speeds_kmh_count;
    for (unsigned i = 0; i < w->speeds_kmh_count; i++) {
      char p[64];
      snprintf(p, sizeof p, "sweep.speeds_kmh[%u]", i);
      need(c, w->speeds_kmh[i] > 0 && w->speeds_kmh[i] <= 300, p, "expected a speed in (0, 300] km/h, found %g",
           w->speeds_kmh[i]);
      s->sweep.v[i] = w->speeds_kmh[i];
    }
    distinct(c, "sweep.speeds_kmh", w->speeds_kmh, w->speeds_kmh_count, "km/h");
    s->sweep.n_rw = w->wheel_radius_m_count;
    for (unsigned i = 0; i < w->wheel_radius_m_count; i++) {
      char p[64];
      snprintf(p, sizeof p, "sweep.wheel_radius_m[%u]", i);
      need(c, w->wheel_radius_m[i] >= 0 && w->wheel_radius_m[i] < 1.5, p, "expected a radius in [0, 1.5) m, found %g",
           w->wheel_radius_m[i]);
      s->sweep.rw[i] = w->wheel_radius_m[i];
    }
    distinct(c, "sweep.wheel_radius_m", w->wheel_radius_m, w->wheel_radius_m_count, "m");
    s->sweep.n_roads = w->roads_count;
    for (unsigned i = 0; i < w->roads_count; i++) {
      char p[64];
      snprintf(p, sizeof p, "sweep.roads[%u]", i);
      const char *t = w->roads[i];
      need(c, (strlen(t) == 1 && t[0] >= 'A' && t[0] <= 'H') || !strcmp(t, "perfect"), p,
           "expected an ISO 8608 class A..H or perfect, found '%s'", t);
      snprintf(s->sweep.roads[i], sizeof s->sweep.roads[i], "%s", t);
    }
    distinct_words(c, "sweep.roads", w->roads, w->roads_count);
    s->sweep.n_corr = w->correlations_count;
    for (unsigned i = 0; i < w->correlations_count; i++) {
      char p[64];
      snprintf(p, sizeof p, "sweep.correlations[%u]", i);
      const char *t = w->correlations[i];
      int ok = !strcmp(t, "isotropic") || !strcmp(t, "full") || !strcmp(t, "none");
      need(c, ok, p, "expected isotropic, full or none, found '%s'", t);
      s->sweep.corr[i] = !strcmp(t, "full")   ? WVBI_CORR_FULL
                         : !strcmp(t, "none") ? WVBI_CORR_NONE
                                              : WVBI_CORR_ISOTROPIC;
    }
    distinct_words(c, "sweep.correlations", w->correlations, w->correlations_count);
  }
  s->output.history_every = 1;
  if (r->output) {
    s->output.n_vehicle_history = r->output->vehicle_history_count;
    for (unsigned i = 0; i < r->output->vehicle_history_count; i++)
      s->output.vehicle_history[i] = r->output->vehicle_history[i];
    s->output.n_deck_history = r->output->deck_history_m_count;
    for (unsigned i = 0; i < r->output->deck_history_m_count; i++)
      s->output.deck_history[i] = r->output->deck_history_m[i];
    if (r->output->history_every) s->output.history_every = *r->output->history_every;
    in(c, (double)s->output.history_every, "output.history_every", 1, 0, 1e6, "steps");
  }
  if (r->output && r->output->dir) {
    s->output.dir = resolve_path(c, r->output->dir);
  } else {
    size_t n = strlen(s->name) + 16;
    s->output.dir = malloc(n);
    if (s->output.dir) snprintf(s->output.dir, n, "results/%s", s->name);
  }
}

/* Checks across keys that the file alone settles (the rest, which needs the
 * modes or a sweep's speeds: wvbi_study_check, src/study/check.c). */
static void cross_checks(resolve_ctx *c) {
  const wvbi_scenario *s = c->s;
  if (!isfinite(s->analysis.dt) || !(s->analysis.dt > 0)) return;
  need(c, s->wind.cutoff_hz <= 0.5 / s->analysis.dt + 1e-12, "wind.cutoff_hz",
       "expected at most the Nyquist frequency 1/(2 analysis.dt_s) = %g Hz, found %g", 0.5 / s->analysis.dt,
       s->wind.cutoff_hz);
  need(c, s->wind.duration >= 100 * s->analysis.dt, "wind.duration_s",
       "expected a record of at least 100 time steps (%g s at analysis.dt_s = %g s), found %g", 100 * s->analysis.dt,
       s->analysis.dt, s->wind.duration);
  need(c, s->analysis.duration <= s->wind.duration, "analysis.duration_s",
       "expected at most the wind record, wind.duration_s = %g s (the wind must cover the traffic), found %g",
       s->wind.duration, s->analysis.duration);
  need(c, s->analysis.duration == 0 || s->analysis.duration >= 10 * s->analysis.dt, "analysis.duration_s",
       "expected 0 (until the last vehicle leaves) or at least 10 time steps, found %g", s->analysis.duration);
}

int wvbi_scenario_error(const wvbi_scenario *s, wvbi_error *err, int status, const char *key, const char *fmt, ...) {
  char msg[2048];
  va_list ap;
  va_start(ap, fmt);
  wvbi_core_vformat_message(msg, sizeof msg, fmt, ap);
  va_end(ap);
  int line = 1, col = 1;
  if (s->keys) wvbi_io_yaml_pos(s->keys, key, &line, &col);
  return wvbi_error_set(err, status, "%s:%d:%d: %s: %s", s->path, line, col, key, msg);
}

static char *name_from_path(const char *path) {
  const char *base = strrchr(path, '/');
  base = base ? base + 1 : path;
  char *n = strdup(base);
  if (n) {
    char *dot = strrchr(n, '.');
    if (dot && (strcmp(dot, ".yaml") == 0 || strcmp(dot, ".yml") == 0)) *dot = '\0';
  }
  return n;
}

/* Every error found in the file, one a line, as err (WVBI_EINPUT); the keys freed. */
static int report(wvbi_io_yaml_keys *ix, wvbi_error *err) {
  const char *msg = wvbi_io_yaml_messages(ix);
  const int rc = wvbi_error_set(err, WVBI_EINPUT, "%s", msg ? msg : "invalid scenario\n");
  wvbi_io_yaml_keys_free(ix);
  return rc;
}

int wvbi_scenario_load(const char *path, wvbi_scenario **out, wvbi_error *err) {
  *out = NULL;
  size_t len = 0;
  char *text = wvbi_io_yaml_read(path, "a scenario file", &len, err);
  if (!text) return err ? err->status : WVBI_EINPUT;
  wvbi_io_yaml_keys *ix = wvbi_io_yaml_index(path, text, len, &wvbi_scenario_schema);
  if (!ix || wvbi_io_yaml_errors(ix) > 0) {
    free(text);
    return ix ? report(ix, err) : wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  }
  raw_scenario *raw = NULL;
  const cyaml_err_t ce =
      (cyaml_err_t)wvbi_io_yaml_load(text, len, &wvbi_scenario_cyaml_config, &wvbi_scenario_schema, (void **)&raw);
  free(text);
  if (ce != CYAML_OK) {
    wvbi_io_yaml_keys_free(ix);
    return wvbi_error_set(err, WVBI_EINPUT, "%s: %s", path, cyaml_strerror(ce));
  }
  wvbi_scenario *s = calloc(1, sizeof *s);
  if (!s) {
    cyaml_free(&wvbi_scenario_cyaml_config, &wvbi_scenario_schema, raw, 0);
    wvbi_io_yaml_keys_free(ix);
    return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  }
  s->path = strdup(path);
  s->dir = wvbi_core_dirname(path);
  s->name = raw->name ? strdup(raw->name) : name_from_path(path);
  resolve_ctx c = {ix, s};
  if (raw->name) check_name(&c, raw->name);
  resolve_bridge(&c, raw->bridge);
  resolve_wind(&c, raw->wind);
  resolve_pavement(&c, raw->pavement);
  resolve_traffic(&c, raw->traffic);
  resolve_counts(&c, raw->traffic);
  resolve_analysis(&c, raw->analysis);
  resolve_rest(&c, raw);
  s->n_vehicle_map = 0;
  for (unsigned i = 0; i < raw->vehicles_count; i++) {
    char p[64];
    snprintf(p, sizeof p, "vehicles[%u]", i);
    if (!need(&c, i < 32, p, "expected at most 32 vehicle mappings")) break;
    s->vehicle_map[i].match = own(&c, raw->vehicles[i].match);
    s->vehicle_map[i].model = vehicle_ref(&c, raw->vehicles[i].model);
    s->n_vehicle_map++;
  }
  cross_checks(&c);
  cyaml_free(&wvbi_scenario_cyaml_config, &wvbi_scenario_schema, raw, 0);
  if (wvbi_io_yaml_errors(ix) > 0) {
    wvbi_scenario_free(s);
    return report(ix, err);
  }
  s->keys = ix; /* kept for wvbi_scenario_error */
  *out = s;
  return WVBI_OK;
}

void wvbi_scenario_free(wvbi_scenario *s) {
  if (!s) return;
  wvbi_io_yaml_keys_free(s->keys);
  free(s->path);
  free(s->dir);
  free(s->name);
  free(s->bridge.select);
  free(s->bridge.frequencies_csv);
  free(s->bridge.shapes_csv);
  free(s->bridge.ccx.inp);
  free(s->bridge.ccx.dat);
  free(s->bridge.ccx.frd);
  free(s->bridge.fe.supports);
  free(s->bridge.fe.cables);
  free(s->traffic.sumocfg);
  free(s->traffic.convoy.model);
  for (size_t i = 0; i < s->n_vehicle_map; i++) {
    free(s->vehicle_map[i].match);
    free(s->vehicle_map[i].model);
  }
  for (size_t i = 0; i < s->axis.n_edges; i++) free(s->axis.edges[i]);
  for (size_t i = 0; i < s->axis.n_reverse_edges; i++) free(s->axis.reverse_edges[i]);
  free(s->traffic.replay);
  free(s->counts.file);
  free(s->counts.routes);
  free(s->output.dir);
  free(s);
}
