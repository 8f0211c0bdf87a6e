/* wvbi traffic record SCENARIO.yaml --out FILE: records the mapped state of a
 * SUMO run for traffic.kind: replay. wvbi traffic inspect SCENARIO.yaml: what
 * the mapping of the SUMO network onto the scenario's bridge found. wvbi
 * traffic demand SCENARIO.yaml --out DIR: the SUMO demand built from the
 * scenario's hourly counts, kept. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "wvbi/io.h"
#include "wvbi/pavement.h"
#include "wvbi/traffic.h"
#include "wvbi/vehicle.h"

static const char *traffic_help =
    "usage: wvbi traffic record SCENARIO.yaml --out FILE.csv [--wind-speed U] [--seed S]\n"
    "       wvbi traffic inspect SCENARIO.yaml [--plot DIR]\n"
    "       wvbi traffic demand SCENARIO.yaml --out DIR\n"
    "\n"
    "record: runs the scenario's SUMO traffic (traffic.kind: sumo) for\n"
    "analysis.duration_s (default: wind.duration_s) and records every SUMO step's\n"
    "vehicles on the road as wvbi mapped them (the road's lanes, then\n"
    "t_s,id,type,vclass,direction,lane,x_m,e_m,speed_ms,length_m,lat_m). A scenario\n"
    "with traffic.kind: replay and traffic.replay: FILE.csv then gives the same\n"
    "results as live coupling with the same seed, for every wind speed and record,\n"
    "with any network. U (default wind.mean_speed_ms) decides whether the\n"
    "traffic.policy applies.\n"
    "\n"
    "inspect: maps the SUMO network of traffic.sumocfg onto the scenario's\n"
    "bridge.axis and prints the axis, every lane on the deck and the platforms\n"
    "with its x range and eccentricity against the deck cross-section\n"
    "(bridge.deck), its road lane, and warnings: lanes beyond the deck's width,\n"
    "gaps along the axis, lanes that cross or merge, lanes whose eccentricity\n"
    "matches no wheel line of the road surface. --plot DIR draws the network with\n"
    "the deck highlighted (DIR/network.png, with network.dat and network.gp).\n"
    "\n"
    "demand: builds the SUMO demand of the scenario's traffic.counts hour into DIR\n"
    "with SUMO's tools (findAllRoutes.py, routeSampler.py once per class), as a\n"
    "run does before it starts SUMO, and keeps it (demand_<class>.rou.xml, or\n"
    "demand_line<N>.rou.xml for a class whose id is no plain file name: N its\n"
    "first line in the counts file).\n";

static int cli_traffic_inspect(int argc, char **argv);
static int cli_traffic_demand(int argc, char **argv);

int cli_traffic(int argc, char **argv) {
  if (argc >= 2 && cli_is_help(argv[1])) { fputs(traffic_help, stdout); return CLI_OK; }
  if (argc >= 2 && strcmp(argv[1], "inspect") == 0) return cli_traffic_inspect(argc - 1, argv + 1);
  if (argc >= 2 && strcmp(argv[1], "demand") == 0) return cli_traffic_demand(argc - 1, argv + 1);
  if (argc < 2 || strcmp(argv[1], "record") != 0) {
    fprintf(stderr, "wvbi traffic: expected the subcommand 'record', 'inspect' or 'demand'\n\n%s", traffic_help);
    return CLI_USAGE;
  }
  static const cli_option opts[3] = {{"out", 1}, {"wind-speed", 1}, {"seed", 1}};
  const char *val[3], *scenario = NULL;
  size_t n_pos = 0;
  int prc = cli_parse(argc - 1, argv + 1, "traffic record", opts, 3, traffic_help, val, &scenario, 1, &n_pos);
  if (prc) return prc < 0 ? CLI_OK : prc;
  const char *out = val[0];
  double U = val[1] ? cli_parse_wind_speed(val[1], "--wind-speed") : -1;
  const int seed_given = val[2] != NULL;
  const uint64_t seed = seed_given ? cli_parse_seed(val[2], "--seed") : 0;
  if (!scenario || !out) { fputs(traffic_help, stderr); return CLI_USAGE; }
  wvbi_error err = {0};
  wvbi_scenario *s = NULL;
  wvbi_modes *m = NULL;
  int rc = wvbi_scenario_load(scenario, &s, &err);
  if (!rc) rc = wvbi_adapt_modes(s, &m, &err); /* the deck length */
  if (rc) goto done;
  if (s->traffic.kind != WVBI_TRAFFIC_SUMO) {
    rc = wvbi_error_set(&err, WVBI_EINPUT, "%s: traffic.kind: expected sumo to record SUMO traffic", s->path);
    goto done;
  }
  if (seed_given) s->analysis.seed = seed;
  if (U < 0) U = s->wind.mean_speed;
  char report[256] = "";
  if ((rc = wvbi_traffic_record(s, U, out, report, sizeof report, &err))) goto done;
  printf("wrote %s: %.0f s of SUMO traffic; %s\n", out, s->analysis.duration > 0 ? s->analysis.duration : s->wind.duration,
         report);
done:
  if (rc) cli_report("traffic", &err);
  wvbi_bridge_modes_free(m);
  wvbi_scenario_free(s);
  return cli_exit_code(rc);
}

/* ---- inspect ------------------------------------------------------------------ */

static void warn(size_t *n, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void warn(size_t *n, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fputs("warning: ", stdout);
  vprintf(fmt, ap);
  fputc('\n', stdout);
  va_end(ap);
  (*n)++;
}

/* The deck cross-section's lane nearest e ("forward 0", ...) and e minus its eccentricity. */
static double nearest_deck_lane(const wvbi_scenario *s, double e, char *name, size_t n) {
  double best = INFINITY, diff = 0;
  snprintf(name, n, "-");
  for (size_t l = 0; l < s->deck.n_lanes; l++) {
    const double d = fabs(s->deck.lanes[l].e - e);
    if (d < best) {
      best = d;
      diff = e - s->deck.lanes[l].e;
      snprintf(name, n, "%s %d", s->deck.lanes[l].direction == WVBI_FORWARD ? "forward" : "backward",
               s->deck.lanes[l].index);
    }
  }
  return fabs(diff) < 5e-4 ? 0.0 : diff;
}

/* No "-0.00" for a round-off below what is printed. */
static double tidy(double x) { return fabs(x) < 5e-3 ? 0.0 : x; }

static int cmp_iv(const void *a, const void *b) {
  const double *x = a, *y = b;
  return (x[0] > y[0]) - (x[0] < y[0]);
}

/* Stretches of the road no lane of direction dir covers (longer than 0.5 m). */
static void gaps(const wvbi_traffic_map *m, int dir, size_t *n_warn) {
  double *iv = malloc((m->n_lanes + 1) * 2 * sizeof *iv);
  if (!iv) return;
  size_t k = 0;
  for (size_t i = 0; i < m->n_lanes; i++)
    if (m->lanes[i].direction == dir) { iv[2 * k] = m->lanes[i].x0; iv[2 * k + 1] = m->lanes[i].x1; k++; }
  qsort(iv, k, 2 * sizeof *iv, cmp_iv);
  double reach = m->road.x_start;
  const char *name = dir > 0 ? "towards A2" : "towards A1";
  for (size_t i = 0; i <= k; i++) {
    const double next = i < k ? iv[2 * i] : m->road.x_end;
    if (next - reach > 0.5)
      warn(n_warn, "gap in the axis %s: no lane covers x = %.2f to %.2f m (%.2f m)", name, reach, next, next - reach);
    if (i < k && iv[2 * i + 1] > reach) reach = iv[2 * i + 1];
  }
  free(iv);
}

static void write_shape(FILE *f, const wvbi_traffic_net_lane *l) {
  for (size_t j = 0; j < l->n; j++) fprintf(f, "%.4f %.4f\n", l->xyz[3 * j], l->xyz[3 * j + 1]);
  fputc('\n', f);
}

static int plot_network(const char *dir, const wvbi_scenario *s, const wvbi_traffic_net *net, const wvbi_traffic_map *m,
                        wvbi_error *err) {
  int rc = wvbi_core_mkdir_p(dir, err);
  if (rc) return rc;
  char path[4200];
  snprintf(path, sizeof path, "%s/network.dat", dir);
  FILE *f = fopen(path, "w");
  if (!f) return wvbi_error_set(err, WVBI_EIO, "%s: cannot write", path);
  fprintf(f, "# lanes not on the road, on the platforms, on the deck; the road's axis; A1 and A2\n");
  for (int group = 0; group < 3; group++) {
    for (size_t i = 0; i < net->n_lanes; i++) {
      const wvbi_traffic_net_lane *l = &net->lanes[i];
      int g = 0;
      for (size_t k = 0; k < m->n_lanes; k++)
        if (strcmp(m->lanes[k].id, l->id) == 0 && m->lanes[k].x1 - m->lanes[k].x0 >= 1e-6) g = m->lanes[k].on_deck ? 2 : 1;
      if (g == group) write_shape(f, l);
    }
    fputs("\n\n", f);
  }
  for (size_t i = 0; i < m->road.n; i++) fprintf(f, "%.4f %.4f\n", m->road.p[i][0], m->road.p[i][1]);
  fputs("\n\n", f);
  fprintf(f, "%.4f %.4f A1\n%.4f %.4f A2\n", m->road.p[m->road.i_a1][0], m->road.p[m->road.i_a1][1],
          m->road.p[m->road.i_a2][0], m->road.p[m->road.i_a2][1]);
  if (fclose(f)) return wvbi_error_set(err, WVBI_EIO, "%s: write failed", path);
  snprintf(path, sizeof path, "%s/gnuplot/network.gp", wvbi_core_data_dir());
  size_t len = 0;
  char *tpl = wvbi_core_read_file(path, &len, err);
  if (!tpl) return WVBI_EIO;
  char title[512];
  snprintf(title, sizeof title, "%s: %s", s->name, s->traffic.sumocfg);
  const char *at = strstr(tpl, "@TITLE@");
  char *out = malloc(len + strlen(title) + 1);
  if (!out) { free(tpl); return wvbi_error_set(err, WVBI_ENOMEM, "out of memory"); }
  if (at) snprintf(out, len + strlen(title) + 1, "%.*s%s%s", (int)(at - tpl), tpl, title, at + 7);
  else snprintf(out, len + 1, "%s", tpl);
  free(tpl);
  snprintf(path, sizeof path, "%s/network.gp", dir);
  rc = wvbi_io_write_text(path, out, err);
  free(out);
  if (!rc) rc = wvbi_io_run_gnuplot(dir, "network.gp", err);
  return rc;
}

static int cli_traffic_inspect(int argc, char **argv) {
  static const cli_option opts[1] = {{"plot", 1}};
  const char *val[1], *scenario = NULL;
  size_t n_pos = 0;
  int prc = cli_parse(argc, argv, "traffic inspect", opts, 1, traffic_help, val, &scenario, 1, &n_pos);
  if (prc) return prc < 0 ? CLI_OK : prc;
  if (!scenario) { fputs(traffic_help, stderr); return CLI_USAGE; }
  wvbi_error err = {0};
  wvbi_scenario *s = NULL;
  wvbi_modes *m = NULL;
  wvbi_traffic_net net = {0};
  wvbi_traffic_map *map = NULL;
  wvbi_vehicle_registry *reg = calloc(1, sizeof *reg);
  wvbi_surface_spec sp = {0};
  int rc = reg ? WVBI_OK : wvbi_error_set(&err, WVBI_ENOMEM, "out of memory");
  if (!rc) rc = wvbi_scenario_load(scenario, &s, &err);
  if (!rc && s->traffic.kind != WVBI_TRAFFIC_SUMO)
    rc = wvbi_error_set(&err, WVBI_EINPUT, "%s: traffic.kind: expected sumo: inspect maps the SUMO network of traffic.sumocfg",
                        s->path);
  if (!rc) rc = wvbi_adapt_modes(s, &m, &err); /* the deck length */
  if (!rc) rc = wvbi_traffic_net_load(s, &net, NULL, &err);
  if (!rc) rc = wvbi_traffic_map_build(s, &net, &map, &err);
  if (rc) goto done;
  const wvbi_traffic_road *r = &map->road;
  printf("%s: %s, %zu lanes in the network\n", s->path, s->traffic.sumocfg, net.n_lanes);
  printf("axis: A1 (%.3f, %.3f) to A2 (%.3f, %.3f), %.3f m along the axis for a deck of %.3f m (x scale %.6f)\n",
         r->p[r->i_a1][0], r->p[r->i_a1][1], r->p[r->i_a2][0], r->p[r->i_a2][1], r->axis_length, r->length,
         r->length / r->axis_length);
  printf("road: x = %.2f to %.2f m (platforms %.2f and %.2f m), %.2f m either side of the axis%s\n", r->x_start,
         r->x_end, -r->x_start, r->x_end - r->length, r->half_width, r->has_z ? "" : ", any level");
  if (r->has_z) printf("level: z = %.2f +- %.2f m\n", r->z, r->z_tolerance);
  size_t n_warn = 0;
  if (fabs(r->axis_length / r->length - 1) > 0.01)
    warn(&n_warn, "bridge.axis is %.1f m long in the network, the deck %.1f m: x along the deck is scaled by %.4f",
         r->axis_length, r->length, r->length / r->axis_length);
  /* the road surface the study would make: these lanes, the mapped models' tracks */
  double b[16];
  size_t nb = 0;
  for (size_t i = 0; i < s->n_vehicle_map && !rc; i++) {
    const wvbi_vehicle_model *vm = wvbi_vehicle_registry_get(reg, s->vehicle_map[i].model, &err);
    if (!vm) { rc = WVBI_EINPUT; break; }
    int seen = 0;
    for (size_t k = 0; k < nb; k++) seen |= fabs(b[k] - vm->half_track) < 1e-9;
    if (!seen && vm->half_track > 0 && nb < 16) b[nb++] = vm->half_track;
  }
  if (rc) goto done;
  if (!nb) b[nb++] = 1.1;
  if ((rc = wvbi_adapt_surface_spec_lanes(s, "perfect", WVBI_CORR_ISOTROPIC, 0, map->road_e, map->n_road_lanes, b, nb,
                                          &sp, &err)))
    goto done;
  printf("\nroad lanes (the road surface's wheel lines follow them):\n   #   e [m]   deck cross-section\n");
  for (size_t i = 0; i < map->n_road_lanes; i++) {
    char name[32];
    const double d = nearest_deck_lane(s, map->road_e[i], name, sizeof name);
    if (fabs(d) < 1e-3) printf("%4zu %+8.3f   %s\n", i, map->road_e[i], name);
    else printf("%4zu %+8.3f   %s %+.3f m\n", i, map->road_e[i], name, d);
  }
  printf("\nlanes on the road:\n%-24s %-5s %-4s %10s %10s %9s %16s %6s %5s  %s\n", "lane", "dir", "part", "x0 [m]", "x1 [m]",
         "e [m]", "e range [m]", "width", "road", "deck cross-section");
  size_t touching = 0;
  for (size_t i = 0; i < map->n_lanes; i++) {
    const wvbi_traffic_lane *l = &map->lanes[i];
    if (l->x1 - l->x0 < 1e-6 && !l->internal) { touching++; continue; } /* meets the road at one point */
    char name[32];
    const double d = nearest_deck_lane(s, l->e, name, sizeof name);
    const char *part = l->on_deck ? (l->x0 < -5e-3 || l->x1 > r->length + 5e-3 ? "both" : "deck") : "plat";
    char road[16];
    if (l->road_lane >= 0) snprintf(road, sizeof road, "%d", l->road_lane);
    else snprintf(road, sizeof road, "-");
    printf("%-24s %-5s %-4s %10.2f %10.2f %+9.3f %7.3f..%-7.3f %6.2f %5s  %s (%+.3f)\n", l->id,
           l->direction > 0 ? "->A2" : l->direction < 0 ? "->A1" : "-", part, tidy(l->x0), tidy(l->x1), l->e, l->e_min, l->e_max, l->width, road, name, d);
  }
  if (touching) printf("(and %zu lanes that meet the road's ends at one point)\n", touching);
  printf("\n");
  /* warnings: beyond the deck, crossing or merging, off the wheel lines, gaps, listed edges off the road */
  for (size_t i = 0; i < map->n_lanes; i++) {
    const wvbi_traffic_lane *l = &map->lanes[i];
    const double outer = fmax(fabs(l->e_min), fabs(l->e_max)) + 0.5 * l->width;
    if (outer > r->half_width + 1e-6)
      warn(&n_warn, "lane %s (edge %s) reaches %.2f m from the axis, beyond the deck's width (%.2f m either side)", l->id,
           l->edge, outer, r->half_width);
    if (!l->parallel) {
      warn(&n_warn,
           "lane %s (edge %s) crosses or merges (offset %.2f to %.2f m at x = %.1f to %.1f m): its vehicles ride on the "
           "nearest road lane's wheel lines",
           l->id, l->edge, l->e_min, l->e_max, l->x0, l->x1);
      continue;
    }
    /* within 1 cm of a wheel line is on it (the surface does not vary at that scale) */
    for (size_t q = 0; q < nb; q++)
      if (fabs(l->e - map->road_e[l->road_lane]) > 0.01 &&
          (wvbi_pavement_spec_find_line(&sp, l->e - b[q]) < 0 || wvbi_pavement_spec_find_line(&sp, l->e + b[q]) < 0)) {
        warn(&n_warn,
             "lane %s (edge %s) at e = %+.3f m matches no wheel line of the road surface (track +-%.3f m): its vehicles "
             "ride on road lane %d at %+.3f m",
             l->id, l->edge, l->e, b[q], l->road_lane, map->road_e[l->road_lane]);
        break;
      }
  }
  gaps(map, 1, &n_warn);
  gaps(map, -1, &n_warn);
  for (size_t i = 0; i < s->axis.n_edges + s->axis.n_reverse_edges; i++) {
    const char *id = i < s->axis.n_edges ? s->axis.edges[i] : s->axis.reverse_edges[i - s->axis.n_edges];
    int on = 0;
    for (size_t k = 0; k < map->n_edges; k++) on |= strcmp(map->edges[k].id, id) == 0 && map->edges[k].on_deck;
    if (!on) warn(&n_warn, "bridge.axis lists edge %s, but none of its lanes lies on the deck", id);
  }
  printf("%zu warning%s\n", n_warn, n_warn == 1 ? "" : "s");
  if (val[0]) {
    if ((rc = plot_network(val[0], s, &net, map, &err))) goto done;
    printf("wrote %s/network.png (network.dat, network.gp)\n", val[0]);
  }
done:
  if (rc) cli_report("traffic inspect", &err);
  wvbi_pavement_spec_free(&sp);
  free(reg);
  wvbi_traffic_map_free(map);
  wvbi_traffic_net_free(&net);
  wvbi_bridge_modes_free(m);
  wvbi_scenario_free(s);
  return cli_exit_code(rc);
}

/* ---- demand ------------------------------------------------------------------- */

static int cli_traffic_demand(int argc, char **argv) {
  static const cli_option opts[1] = {{"out", 1}};
  const char *val[1], *scenario = NULL;
  size_t n_pos = 0;
  int prc = cli_parse(argc, argv, "traffic demand", opts, 1, traffic_help, val, &scenario, 1, &n_pos);
  if (prc) return prc < 0 ? CLI_OK : prc;
  if (!scenario || !val[0]) { fputs(traffic_help, stderr); return CLI_USAGE; }
  wvbi_error err = {0};
  wvbi_scenario *s = NULL;
  char routes[16384], report[512];
  int rc = wvbi_scenario_load(scenario, &s, &err);
  if (!rc && !s->counts.file) rc = wvbi_error_set(&err, WVBI_EINPUT, "%s: traffic.counts: the scenario gives no counts", s->path);
  if (!rc) rc = wvbi_core_mkdir_p(val[0], &err);
  if (!rc) rc = wvbi_traffic_demand_build(s, val[0], routes, sizeof routes, report, sizeof report, &err);
  if (!rc) printf("%s\nroute files: %s\n", report, routes);
  else cli_report("traffic demand", &err);
  wvbi_scenario_free(s);
  return cli_exit_code(rc);
}
