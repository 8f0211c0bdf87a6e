/* What the mapping of a SUMO network onto a scenario's bridge finds, as a
 * study would make it (wvbi traffic inspect; docs/traffic.md, "wvbi
 * traffic inspect"): the axis and the road, the road lanes against the deck's
 * cross-section, every lane on the road, and the warnings (beyond the deck,
 * crossing or merging, off the road surface's wheel lines, gaps; a listed
 * edge off the deck is the map's error). The road surface is the study's
 * own: these lanes and the half tracks of the mapped models
 * (wvbi_vehicle_registry_half_tracks). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wvbi/adapt.h"
#include "wvbi/io.h"
#include "wvbi/pavement.h"
#include "wvbi/study.h"
#include "wvbi/traffic.h"
#include "wvbi/vehicle.h"

typedef struct report {
  FILE *out;
  size_t n_warn;
} report;

static void warn(report *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void warn(report *r, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fputs("warning: ", r->out);
  wvbi_core_vfprintf(r->out, fmt, ap); /* ids of any length: the whole line */
  fputc('\n', r->out);
  va_end(ap);
  r->n_warn++;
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
static int gaps(const wvbi_traffic_map *m, int dir, report *r, wvbi_error *err) {
  double *iv = malloc((m->n_lanes + 1) * 2 * sizeof *iv);
  if (!iv) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  size_t k = 0;
  for (size_t i = 0; i < m->n_lanes; i++)
    if (m->lanes[i].direction == dir) {
      iv[2 * k] = m->lanes[i].x0;
      iv[2 * k + 1] = m->lanes[i].x1;
      k++;
    }
  qsort(iv, k, 2 * sizeof *iv, cmp_iv);
  double reach = m->road.x_start;
  const char *name = dir > 0 ? "towards A2" : "towards A1";
  for (size_t i = 0; i <= k; i++) {
    const double next = i < k ? iv[2 * i] : m->road.x_end;
    if (next - reach > 0.5)
      warn(r, "gap in the axis %s: no lane covers x = %.2f to %.2f m (%.2f m)", name, reach, next, next - reach);
    if (i < k && iv[2 * i + 1] > reach) reach = iv[2 * i + 1];
  }
  free(iv);
  return WVBI_OK;
}

static void write_shape(FILE *f, const wvbi_traffic_net_lane *l) {
  for (size_t j = 0; j < l->n; j++) wvbi_core_fprintf(f, "%.4f %.4f\n", l->xyz[3 * j], l->xyz[3 * j + 1]);
  fputc('\n', f);
}

/* The network point of the road's axis at deck x (linear between its points). */
static void road_point(const wvbi_traffic_road *r, double x, double *px, double *py) {
  size_t i = 0;
  while (i + 2 < r->n && r->x[i + 1] < x) i++;
  const double span = r->x[i + 1] - r->x[i], t = span > 0 ? (x - r->x[i]) / span : 0.0;
  *px = r->p[i][0] + t * (r->p[i + 1][0] - r->p[i][0]);
  *py = r->p[i][1] + t * (r->p[i + 1][1] - r->p[i][1]);
}

/* The j-th point of lane l's shape sampled every 5 m at most: 1, or 0 past its end. */
static int sample(const wvbi_traffic_net_lane *l, size_t j, double q[2]) {
  for (size_t i = 0; i + 1 < l->n; i++) {
    const double *a = &l->xyz[3 * i], *b = &l->xyz[3 * i + 3];
    const size_t m = (size_t)ceil(hypot(b[0] - a[0], b[1] - a[1]) / 5.0) + 1;
    if (j < m) {
      const double t = (double)j / (double)m;
      q[0] = a[0] + t * (b[0] - a[0]);
      q[1] = a[1] + t * (b[1] - a[1]);
      return 1;
    }
    j -= m;
  }
  if (j > 0 || l->n == 0) return 0;
  q[0] = l->xyz[3 * (l->n - 1)];
  q[1] = l->xyz[3 * (l->n - 1) + 1];
  return 1;
}

/* The plot's group of network lane l: 1 on the platforms, 2 on the deck, 3
 * beside or below the road (near it, not on it: another level, a road or a
 * footway the mapping left out), 0 elsewhere. */
static int lane_group(const wvbi_traffic_net_lane *l, const wvbi_traffic_map *m) {
  for (size_t k = 0; k < m->n_lanes; k++)
    if (strcmp(m->lanes[k].id, l->id) == 0) /* meeting the road at one point: drawn as any other lane */
      return m->lanes[k].x1 - m->lanes[k].x0 < 1e-6 ? 0 : m->lanes[k].on_deck ? 2 : 1;
  const wvbi_traffic_road *r = &m->road;
  double q[2];
  for (size_t j = 0; sample(l, j, q); j++) {
    double x, e, ux, uy;
    wvbi_traffic_road_project(r, q[0], q[1], &x, &e, &ux, &uy);
    if (x >= r->x_start && x <= r->x_end && fabs(e) <= r->half_width + 10.0) return 3;
  }
  return 0;
}

/* DIR/network.dat and network.gp (data/gnuplot/network.gp), and network.png by
 * gnuplot: the modelled road and what lies around it, zoomed to the road
 * with a margin; the abutments and the deck's supports marked. */
static int plot_network(const char *dir, const wvbi_scenario *s, const wvbi_traffic_net *net, const wvbi_traffic_map *m,
                        wvbi_error *err) {
  int rc = wvbi_core_mkdir_p(dir, err);
  if (rc) return rc;
  const wvbi_traffic_road *r = &m->road;
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (size_t i = 0; i < r->n; i++)
    for (int k = 0; k < 2; k++) lo[k] = fmin(lo[k], r->p[i][k]), hi[k] = fmax(hi[k], r->p[i][k]);
  const double margin = fmax(100.0, 0.2 * fmax(hi[0] - lo[0], hi[1] - lo[1])) + r->half_width;
  char path[4200];
  snprintf(path, sizeof path, "%s/network.dat", dir);
  FILE *f = fopen(path, "w");
  if (!f) return wvbi_error_set(err, WVBI_EIO, "%s: cannot write", path);
  fprintf(f, "# lanes near the road, on the platforms, on the deck, beside or below it; the axis; A1, A2; supports\n");
  static const char *const titles[4] = {"other lanes", "on the platforms", "on the deck",
                                        "beside or below (not on it)"};
  /* each lane's group once (-1: far from the road, not drawn), then the groups' blocks */
  int *group = malloc((net->n_lanes + 1) * sizeof *group);
  if (!group) {
    fclose(f);
    return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  }
  for (size_t i = 0; i < net->n_lanes; i++) {
    const wvbi_traffic_net_lane *l = &net->lanes[i];
    group[i] = lane_group(l, m);
    int near = group[i] > 0;
    double q[2];
    for (size_t j = 0; !near && sample(l, j, q); j++)
      near = q[0] >= lo[0] - margin && q[0] <= hi[0] + margin && q[1] >= lo[1] - margin && q[1] <= hi[1] + margin;
    if (!near) group[i] = -1;
  }
  size_t count[4] = {0, 0, 0, 0};
  for (int g = 0; g < 4; g++) {
    for (size_t i = 0; i < net->n_lanes; i++)
      if (group[i] == g) {
        write_shape(f, &net->lanes[i]);
        count[g]++;
      }
    if (!count[g]) fputs("nan nan\n", f); /* an empty block still counts as one */
    fputs("\n\n", f);
  }
  free(group);
  for (size_t i = 0; i < r->n; i++) wvbi_core_fprintf(f, "%.4f %.4f\n", r->p[i][0], r->p[i][1]);
  fputs("\n\n", f);
  wvbi_core_fprintf(f, "%.4f %.4f A1\n%.4f %.4f A2\n\n\n", r->p[r->i_a1][0], r->p[r->i_a1][1], r->p[r->i_a2][0],
                    r->p[r->i_a2][1]);
  wvbi_fe_deck deck;
  size_t n_supports = 0;
  if (wvbi_adapt_fe_deck(s, &deck, NULL) == WVBI_OK) { /* a beam-line deck: its supports (not for imported modes) */
    for (size_t i = 0; i < deck.n_supports; i++) {
      if (deck.supports[i].x <= 1e-6 || deck.supports[i].x >= r->length - 1e-6) continue; /* A1, A2: labelled */
      double px, py;
      road_point(r, deck.supports[i].x, &px, &py);
      wvbi_core_fprintf(f, "%.4f %.4f %s\n", px, py, deck.supports[i].name);
      n_supports++;
    }
    wvbi_adapt_fe_deck_free(&deck);
  }
  if (!n_supports) fputs("nan nan -\n", f);
  if (fclose(f)) return wvbi_error_set(err, WVBI_EIO, "%s: write failed", path);
  /* the plot command: the groups that have lanes (gnuplot warns of an empty one) */
  static const char *const styles[4] = {"lc rgb '#c8c8c8' lw 1", "lc rgb '#1f5fbf' lw 2", "lc rgb '#d62728' lw 2",
                                        "lc rgb '#ff9f1c' lw 1.5"};
  char plot[2048] = "plot ";
  for (int g = 0; g < 4; g++)
    if (count[g]) {
      const size_t k = strlen(plot);
      snprintf(plot + k, sizeof plot - k, "'network.dat' index %d using 1:2 with lines %s title '%s', \\\n     ", g,
               styles[g], titles[g]);
    }
  const size_t k = strlen(plot);
  snprintf(plot + k, sizeof plot - k,
           "'network.dat' index 4 using 1:2 with lines lc rgb 'black' lw 1 dt 2 title 'axis (platforms, deck)', \\\n"
           "     '' index 5 using 1:2:3 with labels point pt 7 ps 1.2 offset 1,1 notitle%s",
           n_supports ? ", \\\n     '' index 6 using 1:2:3 with labels point pt 5 ps 1 lc rgb '#444444' offset 1,-1 "
                        "title 'supports'"
                      : "");
  char range[256];
  wvbi_core_snprintf(range, sizeof range, "set xrange [%.1f:%.1f]\nset yrange [%.1f:%.1f]", lo[0] - margin,
                     hi[0] + margin, lo[1] - margin, hi[1] + margin);
  snprintf(path, sizeof path, "%s/gnuplot/network.gp", wvbi_core_data_dir());
  size_t len = 0;
  char *tpl = wvbi_core_read_file(path, &len, err);
  if (!tpl) return WVBI_EIO;
  char title[512];
  snprintf(title, sizeof title, "%s: %s", s->name, s->traffic.sumocfg);
  const char *const keys[3] = {"@TITLE@", "@RANGE@", "@PLOT@"}, *const values[3] = {title, range, plot};
  char *out = tpl;
  for (int q = 0; q < 3 && out; q++) {
    const char *at = strstr(out, keys[q]);
    if (!at) continue;
    const size_t n = strlen(out) - strlen(keys[q]) + strlen(values[q]) + 1;
    char *next = malloc(n);
    if (next) snprintf(next, n, "%.*s%s%s", (int)(at - out), out, values[q], at + strlen(keys[q]));
    free(out);
    out = next;
  }
  if (!out) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  snprintf(path, sizeof path, "%s/network.gp", dir);
  rc = wvbi_io_write_text(path, out, err);
  free(out);
  if (!rc) rc = wvbi_io_run_gnuplot(dir, "network.gp", err);
  return rc;
}

/* The axis, the road and its lanes. */
static void print_road(report *rp, const wvbi_scenario *s, const wvbi_traffic_net *net, const wvbi_traffic_map *map) {
  FILE *out = rp->out;
  const wvbi_traffic_road *r = &map->road;
  fprintf(out, "%s: %s, %zu lanes in the network\n", s->path, s->traffic.sumocfg, net->n_lanes);
  wvbi_core_fprintf(
      out, "axis: A1 (%.3f, %.3f) to A2 (%.3f, %.3f), %.3f m along the axis for a deck of %.3f m (x scale %.6f)\n",
      r->p[r->i_a1][0], r->p[r->i_a1][1], r->p[r->i_a2][0], r->p[r->i_a2][1], r->axis_length, r->length,
      r->length / r->axis_length);
  wvbi_core_fprintf(out, "road: x = %.2f to %.2f m (platforms %.2f and %.2f m), %.2f m either side of the axis%s\n",
                    r->x_start, r->x_end, -r->x_start, r->x_end - r->length, r->half_width,
                    r->has_z ? "" : ", any level");
  if (r->has_z) wvbi_core_fprintf(out, "level: z = %.2f +- %.2f m\n", r->z, r->z_tolerance);
  if (fabs(r->axis_length / r->length - 1) > 0.01)
    warn(rp, "bridge.axis is %.1f m long in the network, the deck %.1f m: x along the deck is scaled by %.4f",
         r->axis_length, r->length, r->length / r->axis_length);
  fprintf(out, "\nroad lanes (the road surface's wheel lines follow them):\n   #   e [m]   deck cross-section\n");
  for (size_t i = 0; i < map->n_road_lanes; i++) {
    char name[32];
    const double d = nearest_deck_lane(s, map->road_e[i], name, sizeof name);
    if (fabs(d) < 1e-3)
      wvbi_core_fprintf(out, "%4zu %+8.3f   %s\n", i, map->road_e[i], name);
    else
      wvbi_core_fprintf(out, "%4zu %+8.3f   %s %+.3f m\n", i, map->road_e[i], name, d);
  }
  fprintf(out, "\nlanes on the road:\n%-24s %-5s %-4s %10s %10s %9s %16s %6s %5s  %s\n", "lane", "dir", "part",
          "x0 [m]", "x1 [m]", "e [m]", "e range [m]", "width", "road", "deck cross-section");
  size_t touching = 0;
  for (size_t i = 0; i < map->n_lanes; i++) {
    const wvbi_traffic_lane *l = &map->lanes[i];
    if (l->x1 - l->x0 < 1e-6 && !l->internal) {
      touching++;
      continue;
    } /* meets the road at one point */
    char name[32];
    const double d = nearest_deck_lane(s, l->e, name, sizeof name);
    const char *part = l->on_deck ? (l->x0 < -5e-3 || l->x1 > r->length + 5e-3 ? "both" : "deck") : "plat";
    char road[16];
    if (l->road_lane >= 0)
      snprintf(road, sizeof road, "%d", l->road_lane);
    else
      snprintf(road, sizeof road, "-");
    wvbi_core_fprintf(out, "%-24s %-5s %-4s %10.2f %10.2f %+9.3f %7.3f..%-7.3f %6.2f %5s  %s (%+.3f)\n", l->id,
                      l->direction > 0   ? "->A2"
                      : l->direction < 0 ? "->A1"
                                         : "-",
                      part, tidy(l->x0), tidy(l->x1), l->e, l->e_min, l->e_max, l->width, road, name, d);
  }
  if (touching) fprintf(out, "(and %zu lanes that meet the road's ends at one point)\n", touching);
  fprintf(out, "\n");
}

/* Lanes beyond the deck, crossing or merging, off the wheel lines of the road surface sp (half tracks b). */
static void lane_warnings(report *rp, const wvbi_traffic_map *map, const wvbi_surface_spec *sp, const double *b,
                          size_t nb) {
  const wvbi_traffic_road *r = &map->road;
  for (size_t i = 0; i < map->n_lanes; i++) {
    const wvbi_traffic_lane *l = &map->lanes[i];
    const double outer = fmax(fabs(l->e_min), fabs(l->e_max)) + 0.5 * l->width;
    if (outer > r->half_width + 1e-6)
      warn(rp, "lane %s (edge %s) reaches %.2f m from the axis, beyond the deck's width (%.2f m either side)", l->id,
           l->edge, outer, r->half_width);
    if (!l->parallel) {
      warn(
          rp,
          "lane %s (edge %s) crosses or merges (offset %.2f to %.2f m at x = %.1f to %.1f m): its vehicles ride on the "
          "nearest road lane's wheel lines",
          l->id, l->edge, l->e_min, l->e_max, l->x0, l->x1);
      continue;
    }
    /* within 1 cm of a wheel line is on it (the surface does not vary at that scale) */
    for (size_t q = 0; q < nb; q++)
      if (fabs(l->e - map->road_e[l->road_lane]) > 0.01 &&
          (wvbi_pavement_spec_find_line(sp, l->e - b[q]) < 0 || wvbi_pavement_spec_find_line(sp, l->e + b[q]) < 0)) {
        warn(
            rp,
            "lane %s (edge %s) at e = %+.3f m matches no wheel line of the road surface (track +-%.3f m): its vehicles "
            "ride on road lane %d at %+.3f m",
            l->id, l->edge, l->e, b[q], l->road_lane, map->road_e[l->road_lane]);
        break;
      }
  }
}

int wvbi_study_inspect(wvbi_scenario *s, FILE *out, const char *plot_dir, size_t *n_warnings, wvbi_error *err) {
  if (s->traffic.kind != WVBI_TRAFFIC_SUMO)
    return wvbi_error_set(err, WVBI_EINPUT,
                          "%s: traffic.kind: expected sumo: inspect maps the SUMO network of traffic.sumocfg", s->path);
  wvbi_modes *m = NULL;
  wvbi_traffic_net net = {0};
  wvbi_traffic_map *map = NULL;
  wvbi_vehicle_registry *reg = calloc(1, sizeof *reg);
  wvbi_surface_spec sp = {0};
  report rp = {.out = out};
  int rc = reg ? WVBI_OK : wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  if (!rc) rc = wvbi_adapt_modes(s, &m, err); /* the deck length */
  if (!rc) rc = wvbi_traffic_net_load(s, &net, NULL, err);
  if (!rc) rc = wvbi_traffic_map_build(s, &net, &map, err);
  for (size_t i = 0; i < s->n_vehicle_map && !rc; i++)
    if (!wvbi_vehicle_registry_get(reg, s->vehicle_map[i].model, err)) rc = WVBI_EINPUT;
  if (rc) goto done;
  print_road(&rp, s, &net, map);
  /* the road surface the study would make: these lanes, the mapped models' tracks */
  double b[WVBI_VEHICLE_MAX_MODELS];
  const size_t nb = wvbi_vehicle_registry_half_tracks(reg, b);
  if ((rc = wvbi_adapt_surface_spec_lanes(s, "perfect", WVBI_CORR_ISOTROPIC, 0, map->road_e, map->n_road_lanes, b, nb,
                                          &sp, err)))
    goto done;
  lane_warnings(&rp, map, &sp, b, nb);
  if ((rc = gaps(map, 1, &rp, err)) || (rc = gaps(map, -1, &rp, err))) goto done;
  fprintf(out, "%zu warning%s\n", rp.n_warn, rp.n_warn == 1 ? "" : "s");
  if (plot_dir) {
    if ((rc = plot_network(plot_dir, s, &net, map, err))) goto done;
    fprintf(out, "wrote %s/network.png (network.dat, network.gp)\n", plot_dir);
  }
done:
  if (n_warnings) *n_warnings = rp.n_warn;
  wvbi_pavement_spec_free(&sp);
  free(reg);
  wvbi_traffic_map_free(map);
  wvbi_traffic_net_free(&net);
  wvbi_bridge_modes_free(m);
  return rc;
}
