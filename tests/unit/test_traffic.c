/* Traffic: the road polyline and its projection, the map of a network's lanes
 * onto the scenario's bridge.axis (parallel and under-passing roads left out,
 * ramps on the nearest lane), the vehicles' entry and exit rule, the
 * bridge.axis keys' errors, and the replay reader's checks (file:line, what
 * was expected). No SUMO: networks are built here lane by lane. */
#include <complex.h>
#include <fftw3.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "test_util.h"

#include "wvbi/adapt.h"
#include "wvbi/pavement.h"
#include "wvbi/scenario.h"
#include "wvbi/traffic.h"

static const char *write_file(const char *name, const char *text) {
  static char path[4][256];
  static int k;
  char *p = path[k++ % 4];
  snprintf(p, 256, "%s/%s", test_tmpdir, name);
  FILE *f = fopen(p, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
  return p;
}

static const char *base_yaml = "bridge:\n  model: queensferry-like\n%s";

/* A scenario with a bridge section tail (under bridge:) and the deck length set as the modes would. */
static wvbi_scenario *scenario(const char *bridge_tail, const char *rest) {
  char text[8192];
  snprintf(text, sizeof text, base_yaml, bridge_tail);
  strncat(text, rest, sizeof text - strlen(text) - 1);
  const char *path = write_file("s.yaml", text);
  wvbi_scenario *s = NULL;
  wvbi_error err = {0};
  if (wvbi_scenario_load(path, &s, &err)) fail_msg("%s", err.msg);
  s->deck.length = 2643.0;
  return s;
}

static void expect_scenario_error(const char *bridge_tail, const char *needle) {
  char text[8192];
  snprintf(text, sizeof text, base_yaml, bridge_tail);
  const char *path = write_file("bad.yaml", text);
  wvbi_scenario *s = NULL;
  wvbi_error err = {0};
  assert_int_equal(wvbi_scenario_load(path, &s, &err), WVBI_EINPUT);
  assert_null(s);
  if (!strstr(err.msg, needle)) fail_msg("message:\n%s\nlacks: %s", err.msg, needle);
}

/* A straight lane from (x0, y) to (x1, y) at level z. */
static void add_straight(wvbi_traffic_net *net, const char *edge, int index, double x0, double x1, double y, double z) {
  char id[80];
  snprintf(id, sizeof id, "%s_%d", edge, index);
  const double xyz[6] = {x0, y, z, x1, y, z};
  assert_int_equal(wvbi_traffic_net_add_lane(net, id, edge, 3.65, fabs(x1 - x0), xyz, 2, NULL), 0);
}

/* The shipped corridor: three lanes a direction at the deck's eccentricities. */
static void corridor(wvbi_traffic_net *net) {
  static const char *fe[3] = {"west_f", "deck_f", "east_f"}, *be[3] = {"east_b", "deck_b", "west_b"};
  const double xs[4] = {-340, 0, 2643, 2983};
  const double e[3] = {12.125, 8.475, 4.825};
  for (int k = 0; k < 3; k++)
    for (int i = 0; i < 3; i++) {
      add_straight(net, fe[k], i, xs[k], xs[k + 1], e[i], 0);
      add_straight(net, be[k], i, xs[3 - k], xs[2 - k], -e[i], 0);
    }
}

static void test_projection_straight(void **state) {
  (void)state;
  wvbi_scenario *s = scenario("", "");
  wvbi_traffic_net net = {0};
  corridor(&net);
  wvbi_traffic_map *m = NULL;
  wvbi_error err = {0};
  if (wvbi_traffic_map_build(s, &net, &m, &err)) fail_msg("%s", err.msg);
  double x, e, ux, uy;
  /* on the deck and the downstream platform x is the network's x to the bit, e its y */
  const double pts[4][2] = {{1234.5678, 4.825}, {2.385, -12.125}, {2700.25, 8.475}, {-123.456, -8.475}};
  for (int k = 0; k < 4; k++) {
    wvbi_traffic_road_project(&m->road, pts[k][0], pts[k][1], &x, &e, &ux, &uy);
    assert_true(x == pts[k][0]);
    assert_true(e == pts[k][1]);
  }
  /* beyond the road's ends the first and last segments go on */
  wvbi_traffic_road_project(&m->road, -350.5, 4.825, &x, &e, &ux, &uy);
  assert_near(x, -350.5, 1e-12);
  wvbi_traffic_road_project(&m->road, 2990.25, -4.825, &x, &e, &ux, &uy);
  assert_near(x, 2990.25, 1e-12);
  /* the six road lanes at the deck's eccentricities, every edge in driving order, towards A2 first */
  assert_int_equal(m->n_road_lanes, 6);
  assert_int_equal(m->n_lanes, 18);
  const double road[6] = {-12.125, -8.475, -4.825, 4.825, 8.475, 12.125};
  for (int i = 0; i < 6; i++) assert_true(m->road_e[i] == road[i]);
  static const char *order[6] = {"west_f", "deck_f", "east_f", "east_b", "deck_b", "west_b"};
  assert_int_equal(m->n_edges, 6);
  for (int k = 0; k < 6; k++) assert_string_equal(m->edges[k].id, order[k]);
  assert_true(m->edges[1].on_deck && !m->edges[0].on_deck);
  wvbi_traffic_map_free(m);
  wvbi_traffic_net_free(&net);
  wvbi_scenario_free(s);
}

/* Entry when the centroid reaches the road, exit when the front is within
 * SUMO's arrival tolerance (0.1 m) of its end. */
static void test_vehicle_entry_exit(void **state) {
  (void)state;
  wvbi_scenario *s = scenario("", "");
  wvbi_traffic_net net = {0};
  corridor(&net);
  wvbi_traffic_map *m = NULL;
  wvbi_error err = {0};
  if (wvbi_traffic_map_build(s, &net, &m, &err)) fail_msg("%s", err.msg);
  wvbi_traffic_mapped v;
  const double len = 13.45;
  /* west_f (edge 0), lane 0, heading east (90 degrees) */
  double p[3] = {-340 + 0.5 * len, 12.125, 0};
  assert_int_equal(wvbi_traffic_map_vehicle(m, 0, 0, p, 90.0, len, &v), 1);
  assert_near(v.x, -340, 1e-12);
  assert_int_equal(v.direction, 1);
  assert_true(v.e == 12.125);
  p[0] = -340 + 0.5 * len - 0.01; /* centroid 1 cm before the start */
  assert_int_equal(wvbi_traffic_map_vehicle(m, 0, 0, p, 90.0, len, &v), 0);
  /* east_f (edge 2): front 0.11 m before the end in, 0.09 m out */
  p[0] = 2983 - 0.11;
  assert_int_equal(wvbi_traffic_map_vehicle(m, 2, 0, p, 90.0, len, &v), 1);
  assert_near(v.front, 2983 - 0.11, 1e-9);
  p[0] = 2983 - 0.09;
  assert_int_equal(wvbi_traffic_map_vehicle(m, 2, 0, p, 90.0, len, &v), 0);
  /* deck_b (edge 4), heading west: direction -1, centroid half the length behind the front */
  double q[3] = {1000.0, -4.825, 0};
  assert_int_equal(wvbi_traffic_map_vehicle(m, 4, 2, q, 270.0, len, &v), 1);
  assert_int_equal(v.direction, -1);
  assert_near(v.x, 1000.0 + 0.5 * len, 1e-9);
  assert_true(v.e == -4.825);
  /* a lane the map does not know */
  assert_int_equal(wvbi_traffic_map_vehicle(m, 4, 7, q, 270.0, len, &v), 0);
  wvbi_traffic_map_free(m);
  wvbi_traffic_net_free(&net);
  wvbi_scenario_free(s);
}

/* A parallel road beside the deck, a road under it (lower, not listed), an
 * on-ramp merging on the upstream platform and a lane of another width. */
static void test_other_roads(void **state) {
  (void)state;
  for (int variant = 0; variant < 2; variant++) {
    /* variant 0 tells the lower road by its level, 1 by the deck's edges */
    wvbi_scenario *s = scenario(variant == 0 ? "  axis:\n    z_m: 0\n    z_tolerance_m: 2\n"
                                             : "  axis:\n    points_m: [[0, 0], [2643, 0]]\n    edges: [deck_f]\n"
                                               "    reverse_edges: [deck_b]\n",
                                "");
    wvbi_traffic_net net = {0};
    corridor(&net);
    add_straight(&net, "parallel", 0, -340, 2983, 26.0, 0);      /* beside: 26 m from the axis */
    const double under[6] = {1500, -200, -8.0, 1500, 200, -8.0}; /* crosses under the deck at x = 1500 */
    assert_int_equal(wvbi_traffic_net_add_lane(&net, "under_0", "under", 3.5, 400, under, 2, NULL), 0);
    const double ramp[9] = {-400, 40, 0, -200, 20, 0, -150, 14.5, 0}; /* on-ramp meeting the platform */
    assert_int_equal(wvbi_traffic_net_add_lane(&net, "ramp_0", "ramp", 3.65, 280, ramp, 3, NULL), 0);
    wvbi_traffic_map *m = NULL;
    wvbi_error err = {0};
    if (wvbi_traffic_map_build(s, &net, &m, &err)) fail_msg("%s", err.msg);
    int parallel = 0, under_on = 0, ramp_i = -1;
    for (size_t i = 0; i < m->n_lanes; i++) {
      parallel |= strcmp(m->lanes[i].edge, "parallel") == 0;
      under_on |= strcmp(m->lanes[i].edge, "under") == 0 && m->lanes[i].on_deck;
      if (strcmp(m->lanes[i].edge, "ramp") == 0) ramp_i = (int)i;
    }
    assert_false(parallel);
    assert_false(under_on);
    if (variant == 0) {
      /* level: the lower road is not on the road at all */
      for (size_t i = 0; i < m->n_lanes; i++) assert_string_not_equal(m->lanes[i].edge, "under");
    }
    /* the ramp: on the platform where it is within the deck's width, not parallel */
    assert_true(ramp_i >= 0);
    assert_false(m->lanes[ramp_i].parallel);
    assert_true(m->lanes[ramp_i].x0 > -340 && m->lanes[ramp_i].x1 <= -150 + 1e-9);
    assert_int_equal(m->n_road_lanes, 6);
    /* a vehicle on the ramp rides on the nearest road lane's lines */
    size_t g = 0;
    while (strcmp(m->edges[g].id, "ramp") != 0) g++;
    const double p[3] = {-160, 16.0, 0};
    wvbi_traffic_mapped v;
    assert_int_equal(wvbi_traffic_map_vehicle(m, g, 0, p, 112.0, 4.6, &v), 1);
    assert_true(v.e == 12.125);
    /* a vehicle on the lower road under the deck is not on the bridge */
    for (g = 0; g < m->n_edges && strcmp(m->edges[g].id, "under") != 0; g++) {}
    if (g < m->n_edges) {
      const double u[3] = {1500, 3.0, -8.0};
      assert_int_equal(wvbi_traffic_map_vehicle(m, g, 0, u, 0.0, 4.6, &v), 0);
    }
    wvbi_traffic_map_free(m);
    wvbi_traffic_net_free(&net);
    wvbi_scenario_free(s);
  }
}

/* A curved deck (a circular arc of radius 2000 m in 40 chords): x is the arc
 * length scaled to the deck length, e the offset from the axis. */
static void test_curved_axis(void **state) {
  (void)state;
  char tail[8192] = "  axis:\n    points_m: [";
  const double R = 2000.0, th = 2643.0 / R; /* the arc is as long as the deck */
  const int n = 40;
  for (int k = 0; k <= n; k++) {
    char p[64];
    const double a = th * k / n;
    snprintf(p, sizeof p, "%s[%.10f, %.10f]", k ? ", " : "", R * sin(a), R - R * cos(a));
    strcat(tail, p);
  }
  strcat(tail, "]\n");
  wvbi_scenario *s = scenario(tail, "");
  wvbi_traffic_net net = {0};
  /* one lane along the arc at 8.475 m left of the axis (towards the centre) */
  double xyz[3 * 81];
  for (int k = 0; k <= 80; k++) {
    const double a = th * k / 80, r = R - 8.475;
    xyz[3 * k] = r * sin(a);
    xyz[3 * k + 1] = R - r * cos(a);
    xyz[3 * k + 2] = 0;
  }
  assert_int_equal(wvbi_traffic_net_add_lane(&net, "arc_0", "arc", 3.65, th * (R - 8.475), xyz, 81, NULL), 0);
  wvbi_traffic_map *m = NULL;
  wvbi_error err = {0};
  if (wvbi_traffic_map_build(s, &net, &m, &err)) fail_msg("%s", err.msg);
  /* the chords are 66 m: the polyline is 2643 (1 - th^2 / (24 n^2)) long; x is scaled to 2643 */
  assert_near(m->road.axis_length, 2643.0 * (1 - th * th / (24.0 * n * n)), 0.01);
  assert_int_equal(m->n_lanes, 1);
  assert_true(m->lanes[0].parallel);
  /* offset within the chords' sagitta (R (1 - cos(th / 2n)) = 0.27 m) */
  assert_near(m->lanes[0].e, 8.475, 0.3);
  double x, e, ux, uy;
  const double a = th * 0.4, r = R - 8.475;
  wvbi_traffic_road_project(&m->road, r * sin(a), R - r * cos(a), &x, &e, &ux, &uy);
  assert_near(x, 0.4 * 2643.0, 0.5);
  wvbi_traffic_map_free(m);
  wvbi_traffic_net_free(&net);
  wvbi_scenario_free(s);
}

static void test_axis_errors(void **state) {
  (void)state;
  expect_scenario_error("  axis:\n    points_m: [[0, 0], [0, 0]]\n", "bridge.axis.points_m[1]: expected a point apart");
  expect_scenario_error("  axis:\n    points_m: [[0, 0]]\n", "bridge.axis.points_m");
  expect_scenario_error("  axis:\n    points_m: [[0, 0, 1], [5, 0, 1]]\n", "bridge.axis.points_m[0]");
  expect_scenario_error("  axis:\n    points_m: [[0, 0], [2643, 0]]\n    upstream_m: [[-340, 0], [-1, 0]]\n",
                        "bridge.axis.upstream_m: expected the upstream platform to end at A1");
  expect_scenario_error("  axis:\n    points_m: [[0, 0], [2643, 0]]\n    downstream_m: [[2644, 0], [2983, 0]]\n",
                        "bridge.axis.downstream_m: expected the downstream platform to start at A2");
  expect_scenario_error("  axis:\n    z_tolerance_m: -1\n", "bridge.axis.z_tolerance_m: expected a tolerance > 0 m");
  expect_scenario_error("  axis:\n    reverse_edges: [b]\n", "bridge.axis.reverse_edges: expected edges");
  /* with the network: an edge it lacks, an axis that misses it, a platform too short */
  wvbi_traffic_net net = {0};
  corridor(&net);
  wvbi_traffic_map *m = NULL;
  wvbi_error err = {0};
  wvbi_scenario *s = scenario("  axis:\n    edges: [deck_f, nowhere]\n", "");
  assert_int_equal(wvbi_traffic_map_build(s, &net, &m, &err), WVBI_EINPUT);
  assert_non_null(strstr(err.msg, "bridge.axis.edges[1]: the network has no edge 'nowhere'"));
  wvbi_scenario_free(s);
  s = scenario("  axis:\n    points_m: [[0, 500], [2643, 500]]\n", "");
  assert_int_equal(wvbi_traffic_map_build(s, &net, &m, &err), WVBI_EINPUT);
  assert_non_null(strstr(err.msg, "bridge.axis: no lane of the SUMO network lies on the deck"));
  wvbi_scenario_free(s);
  s = scenario("  axis:\n    points_m: [[0, 0], [2643, 0]]\n    upstream_m: [[-100, 0], [0, 0]]\n", "");
  assert_int_equal(wvbi_traffic_map_build(s, &net, &m, &err), WVBI_EINPUT);
  assert_non_null(strstr(err.msg, "bridge.axis.upstream_m: the platform's axis is 100.000 m long"));
  wvbi_scenario_free(s);
  /* the axis from the edges: midway between the carriageways, the shipped corridor's */
  s = scenario("  axis:\n    edges: [deck_f]\n    reverse_edges: [deck_b]\n", "");
  if (wvbi_traffic_map_build(s, &net, &m, &err)) fail_msg("%s", err.msg);
  assert_near(m->road.p[m->road.i_a1][1], 0.0, 1e-12);
  assert_near(m->road.p[m->road.i_a2][0], 2643.0, 1e-12);
  assert_int_equal(m->n_road_lanes, 6);
  wvbi_traffic_map_free(m);
  wvbi_scenario_free(s);
  wvbi_traffic_net_free(&net);
}

/* ---- replay ------------------------------------------------------------------ */

static const char *rec_header = "t_s,id,type,vclass,direction,lane,x_m,e_m,speed_ms,length_m,lat_m\n";

static void expect_replay_error(const char *rows, const char *needle) {
  char text[4096];
  snprintf(text, sizeof text, "%s%s", rec_header, rows);
  const char *csv = write_file("rec.csv", text);
  char yaml[512];
  snprintf(yaml, sizeof yaml, "traffic:\n  kind: replay\n  replay: %s\nvehicles:\n  - {match: truck, model: truck12}\n",
           csv);
  wvbi_scenario *s = scenario("", yaml);
  wvbi_traffic_source src;
  wvbi_error err = {0};
  assert_int_equal(wvbi_traffic_replay_create(s, s->traffic.replay, &src, &err), WVBI_EINPUT);
  char want[512];
  snprintf(want, sizeof want, "%s:%s", csv, needle);
  if (!strstr(err.msg, want)) fail_msg("message:\n%s\nlacks: %s", err.msg, want);
  wvbi_scenario_free(s);
}

static void test_replay_errors(void **state) {
  (void)state;
  /* time going back (issue 13: one row's t_s set to 0), and rows out of order */
  expect_replay_error("0.1,a,truck,truck,1,0,-333,12.125,25,13.45,0\n0.2,a,truck,truck,1,0,-330.5,12.125,25,13.45,0\n"
                      "0,a,truck,truck,1,0,-328,12.125,25,13.45,0\n",
                      "4: t_s: expected rows in the order of wvbi traffic record, time never going back; found t = 0 s "
                      "after t = 0.20000000000000001 s");
  expect_replay_error("0.2,a,truck,truck,1,0,-330.5,12.125,25,13.45,0\n0.1,b,truck,truck,1,0,-333,12.125,25,13.45,0\n",
                      "3: t_s: expected rows in the order");
  expect_replay_error("0.1,a,truck,truck,1,0,-333,12.125,25,13.45,0\n0.1,a,truck,truck,1,0,-330,12.125,25,13.45,0\n",
                      "3: id: vehicle 'a' is a second time in the step at t = 0.10000000000000001 s");
  expect_replay_error("0.1,a,truck,truck,0,0,-333,12.125,25,13.45,0\n",
                      "2: direction: expected 1 (towards A2) or -1, found 0");
  expect_replay_error("0.1,a,truck,truck,1,0.5,-333,12.125,25,13.45,0\n",
                      "2: lane: expected a lane index, an integer in [0, 999], found 0.5");
  expect_replay_error("0.1,a,truck,truck,1,0,-400,12.125,25,13.45,0\n",
                      "2: x_m: expected a position on this scenario's road");
  expect_replay_error("0.1,a,truck,truck,1,0,-333,21,25,13.45,0\n",
                      "2: e_m: expected an eccentricity within half the deck width");
  expect_replay_error("0.1,a,truck,truck,1,0,-333,12.125,nan,13.45,0\n",
                      "2: column 'speed_ms': expected a decimal number, found 'nan'");
  expect_replay_error("0.1,a,truck,truck,1,0,-333,12.125,25,0,0\n",
                      "2: length_m: expected a vehicle length in [0.1, 60] m, found 0");
  expect_replay_error(",lane,,,,,,12.125,,,\n0.1,a,truck,truck,1,0,-333,8.475,25,13.45,0\n",
                      "3: e_m: expected the eccentricity of one of the road's lanes");
  expect_replay_error("0.1,a,truck,truck,1,0,-333,12.125,25,13.45,0\n,lane,,,,,,12.125,,,\n",
                      "3: t_s: expected a time");
  /* the earlier, network-bound format */
  char text[512];
  snprintf(text, sizeof text,
           "t_s,id,type,vclass,edge,lane,pos_m,speed_ms,lat_m,length_m\n0,a,truck,truck,west_f,0,6.7,25,0,13.45\n");
  const char *csv = write_file("old.csv", text);
  char yaml[512];
  snprintf(yaml, sizeof yaml, "traffic:\n  kind: replay\n  replay: %s\n", csv);
  wvbi_scenario *s = scenario("", yaml);
  wvbi_traffic_source src;
  wvbi_error err = {0};
  assert_int_equal(wvbi_traffic_replay_create(s, s->traffic.replay, &src, &err), WVBI_EINPUT);
  assert_non_null(strstr(err.msg, ":1: a recording of the earlier format"));
  assert_non_null(strstr(err.msg, "scripts/convert-recording.py"));
  wvbi_scenario_free(s);
}

/* The road lanes of a recording in the canonical order: the deck's lanes in
 * the scenario's order first. */
static void test_replay_lanes(void **state) {
  (void)state;
  char text[4096];
  snprintf(
      text, sizeof text,
      "%s,lane,,,,,,-12.125,,,\n,lane,,,,,,-4.825,,,\n,lane,,,,,,4.825,,,\n,lane,,,,,,15.775,,,\n,lane,,,,,,12.125,,,\n"
      "0.1,a,truck,truck,1,0,-333,12.125,25,13.45,0\n0.2,a,truck,truck,1,0,-330.5,12.125,25,13.45,0\n",
      rec_header);
  const char *csv = write_file("lanes.csv", text);
  char yaml[512];
  snprintf(yaml, sizeof yaml, "traffic:\n  kind: replay\n  replay: %s\n", csv);
  wvbi_scenario *s = scenario("", yaml);
  double e[32];
  size_t n = 0;
  wvbi_error err = {0};
  if (wvbi_traffic_lanes(s, e, 32, &n, &err)) fail_msg("%s", err.msg);
  assert_int_equal(n, 5);
  const double want[5] = {12.125, 4.825, -12.125, -4.825, 15.775}; /* forward 0, 2, backward 0, 2, then the rest */
  for (size_t i = 0; i < n; i++) assert_true(e[i] == want[i]);
  /* a convoy: the scenario's lanes */
  wvbi_scenario_free(s);
  s = scenario("", "traffic:\n  kind: convoy\n");
  if (wvbi_traffic_lanes(s, e, 32, &n, &err)) fail_msg("%s", err.msg);
  assert_int_equal(n, 6);
  for (size_t i = 0; i < n; i++) assert_true(e[i] == s->deck.lanes[i].e);
  wvbi_scenario_free(s);
}

/* ---- the road surface on the mapped lanes ------------------------------------ */

/* Band-averaged magnitude-squared coherence of two series (Hann segments of
 * ns points, 50 % overlap), accumulated over records. */
typedef struct coh {
  size_t ns, nb;
  double *sxx, *syy, *w, *bx, *by;
  double complex *sxy;
  fftw_complex *fx, *fy;
  fftw_plan px, py;
} coh;

static void coh_init(coh *c, size_t ns) {
  memset(c, 0, sizeof *c);
  c->ns = ns;
  c->nb = ns / 2 + 1;
  c->sxx = calloc(c->nb, sizeof(double));
  c->syy = calloc(c->nb, sizeof(double));
  c->sxy = calloc(c->nb, sizeof(double complex));
  c->w = malloc(ns * sizeof(double));
  c->bx = fftw_malloc(ns * sizeof(double));
  c->by = fftw_malloc(ns * sizeof(double));
  c->fx = fftw_malloc(c->nb * sizeof(fftw_complex));
  c->fy = fftw_malloc(c->nb * sizeof(fftw_complex));
  c->px = fftw_plan_dft_r2c_1d((int)ns, c->bx, c->fx, FFTW_ESTIMATE);
  c->py = fftw_plan_dft_r2c_1d((int)ns, c->by, c->fy, FFTW_ESTIMATE);
  for (size_t i = 0; i < ns; i++) c->w[i] = 0.5 - 0.5 * cos(2 * M_PI * (double)i / (double)ns);
}

static void coh_add(coh *c, const float *x, const float *y, size_t n) {
  for (size_t s0 = 0; s0 + c->ns <= n; s0 += c->ns / 2) {
    for (size_t i = 0; i < c->ns; i++) {
      c->bx[i] = x[s0 + i] * c->w[i];
      c->by[i] = y[s0 + i] * c->w[i];
    }
    fftw_execute(c->px);
    fftw_execute(c->py);
    for (size_t k = 0; k < c->nb; k++) {
      const double complex X = c->fx[k], Y = c->fy[k];
      c->sxx[k] += creal(X * conj(X));
      c->syy[k] += creal(Y * conj(Y));
      c->sxy[k] += X * conj(Y);
    }
  }
}

static void coh_free(coh *c) {
  free(c->sxx);
  free(c->syy);
  free(c->sxy);
  free(c->w);
  fftw_free(c->bx);
  fftw_free(c->by);
  fftw_free(c->fx);
  fftw_free(c->fy);
  fftw_destroy_plan(c->px);
  fftw_destroy_plan(c->py);
}

/* Lanes of unequal width (3.0, 3.65, 4.2 m) and a fourth lane on part of the
 * deck: the wheel lines are where the mapped lanes are and every pair of them,
 * across lanes too, has the isotropic surface's coherence gamma^2(2 pi n dy).
 * In third-octave bands 0.02-2 cycles/m over 4 records the estimate must lie
 * within 4 standard errors of gamma^2 (sd^2 = 2 g (1 - g)^2 / n_d for n_d
 * independent segment-bins, 0.9 of the Hann segments with 50 % overlap) plus
 * 0.01. */
static void test_surface_on_lanes(void **state) {
  (void)state;
  wvbi_scenario *s = scenario("", "pavement:\n  road: A\n");
  wvbi_traffic_net net = {0};
  const double ef[3] = {3.0 + 4.2 + 3.65 + 1.5, 3.0 + 4.2 + 1.825, 3.0 + 2.1}, wf[3] = {3.0, 3.65, 4.2};
  for (int i = 0; i < 3; i++) {
    add_straight(&net, "deck_f", i, 0, 2643, ef[i], 0);
    add_straight(&net, "deck_b", i, 2643, 0, -(3.0 + 1.825 + 3.65 * (2 - i)), 0);
    net.lanes[net.n_lanes - 2].width = wf[i];
  }
  add_straight(&net, "wide_f", 0, 1000, 1800, ef[0] + 3.3, 0); /* a fourth lane on part of the deck */
  wvbi_traffic_map *m = NULL;
  wvbi_error err = {0};
  if (wvbi_traffic_map_build(s, &net, &m, &err)) fail_msg("%s", err.msg);
  assert_int_equal(m->n_road_lanes, 7);
  const double b = 1.1;
  wvbi_surface_spec sp;
  if (wvbi_adapt_surface_spec_lanes(s, "A", WVBI_CORR_ISOTROPIC, 0, m->road_e, m->n_road_lanes, &b, 1, &sp, &err))
    fail_msg("%s", err.msg);
  assert_int_equal(sp.n_lines, 14);
  for (size_t i = 0; i < m->n_road_lanes; i++) {
    assert_true(wvbi_pavement_spec_find_line(&sp, m->road_e[i] - b) >= 0);
    assert_true(wvbi_pavement_spec_find_line(&sp, m->road_e[i] + b) >= 0);
  }
  /* pairs: across the 4.2 m lane's neighbour, from the partial lane to the far kerb lane */
  const double pairs[3][2] = {
      {ef[2] + b, ef[1] - b}, {ef[0] + 3.3 - b, ef[1] + b}, {ef[0] + 3.3 + b, -(3.0 + 1.825 + 7.3) - b}};
  coh c[3];
  for (int p = 0; p < 3; p++) coh_init(&c[p], 16384);
  for (uint64_t rec = 1; rec <= 4; rec++) {
    wvbi_surface *sf = NULL;
    assert_int_equal(wvbi_pavement_surface_generate(&sp, rec, &sf, &err), 0);
    const size_t i0 = (size_t)(340.0 / sp.dr), n = (size_t)(2643.0 / sp.dr);
    for (int p = 0; p < 3; p++) {
      const long la = wvbi_pavement_spec_find_line(&sp, pairs[p][0]),
                 lb = wvbi_pavement_spec_find_line(&sp, pairs[p][1]);
      assert_true(la >= 0 && lb >= 0);
      coh_add(&c[p], sf->r + (size_t)la * sf->n_points + i0, sf->r + (size_t)lb * sf->n_points + i0, n);
    }
    wvbi_pavement_surface_free(sf);
  }
  for (int p = 0; p < 3; p++) {
    const double dy = fabs(pairs[p][0] - pairs[p][1]), dn = 1.0 / ((double)c[p].ns * sp.dr);
    double worst = 0;
    const double segs = 4.0 * (double)((size_t)(2643.0 / sp.dr) / (c[p].ns / 2) - 1);
    for (double lo = 0.02; lo < 2.0; lo *= pow(2.0, 1.0 / 3.0)) {
      const double hi = lo * pow(2.0, 1.0 / 3.0);
      double sxx = 0, syy = 0, target = 0;
      double complex sxy = 0;
      size_t cnt = 0;
      for (size_t k = (size_t)ceil(lo / dn); (double)k * dn < hi; k++, cnt++) {
        sxx += c[p].sxx[k];
        syy += c[p].syy[k];
        sxy += c[p].sxy[k];
        const double g = wvbi_pavement_gamma(2 * M_PI * (double)k * dn * dy, 2.0);
        target += g * g;
      }
      if (!cnt) continue;
      const double est = creal(sxy * conj(sxy)) / (sxx * syy);
      target /= (double)cnt;
      worst = fmax(worst, fabs(est - target));
      const double sd = sqrt(2.0 * target * (1 - target) * (1 - target) / (0.9 * segs * (double)cnt));
      if (fabs(est - target) > 4 * sd + 0.01)
        fail_msg("lines %.3f m apart, band %.3f-%.3f: coherence %.3f, target %.3f (sd %.3f)", dy, lo, hi, est, target,
                 sd);
    }
    print_message("wheel lines %.3f m apart on the mapped lanes: worst coherence error %.3f (0.02-2 cycles/m)\n", dy,
                  worst);
    coh_free(&c[p]);
  }
  wvbi_pavement_spec_free(&sp);
  wvbi_traffic_map_free(m);
  wvbi_traffic_net_free(&net);
  wvbi_scenario_free(s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_projection_straight), cmocka_unit_test(test_vehicle_entry_exit),
      cmocka_unit_test(test_other_roads),         cmocka_unit_test(test_curved_axis),
      cmocka_unit_test(test_axis_errors),         cmocka_unit_test(test_replay_errors),
      cmocka_unit_test(test_replay_lanes),        cmocka_unit_test(test_surface_on_lanes),
  };
  return cmocka_run_group_tests(tests, tmpdir_setup, tmpdir_teardown);
}
