/* The bridge in any SUMO network: the road (upstream platform, deck axis,
 * downstream platform) as a polyline in the network's coordinates, the SUMO
 * lanes that lie on it, and every vehicle's deck x, direction and
 * eccentricity from SUMO's own geometry (docs/traffic.md, "The bridge in the
 * network").
 *
 * A point maps to the nearest segment of the road: x is the arc length along
 * it (the deck part scaled to the deck length L of the modes, the platforms
 * not), e its offset to the left of the direction A1 -> A2 (+y of wvbi). The
 * first and last segments extend beyond the road's ends so that vehicles
 * arriving from an approach map outside it. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wvbi/traffic.h"

/* Lanes whose offset from the axis varies less than this along the road are
 * parallel to it: their vehicles ride on the lane's wheel lines. Half a metre
 * leaves room for an axis of chords on a curve (sagitta c^2 / 8R: 0.3 m for
 * 50 m chords at R = 1 km). */
#define PARALLEL_TOL 0.5
/* Parallel lanes closer than this share one road lane (one set of wheel lines). */
#define MERGE_TOL 0.10
/* Samples along a lane shape at most this far apart [m]. */
#define SAMPLE_STEP 2.0
/* A listed edge whose lanes run more than 30 degrees off the axis over more
 * than half their length on the road is not along the deck. */
#define OBLIQUE_COS 0.8660254037844386

/* ---- the network's lanes ---------------------------------------------------- */

int wvbi_traffic_net_add_lane(wvbi_traffic_net *net, const char *id, const char *edge, double width, double length,
                              const double *xyz, size_t n, const char *next) {
  if (net->n_lanes == net->cap_lanes) {
    size_t cap = net->cap_lanes ? 2 * net->cap_lanes : 64;
    wvbi_traffic_net_lane *nl = realloc(net->lanes, cap * sizeof *nl);
    if (!nl) return WVBI_ENOMEM;
    net->lanes = nl;
    net->cap_lanes = cap;
  }
  wvbi_traffic_net_lane *l = &net->lanes[net->n_lanes];
  memset(l, 0, sizeof *l);
  const char *us = strrchr(id, '_');
  l->index = us ? atoi(us + 1) : 0;
  l->width = width;
  l->length = length;
  l->id = strdup(id);
  l->edge = strdup(edge);
  l->xyz = malloc((n ? n : 1) * 3 * sizeof *l->xyz);
  l->next = strdup(next ? next : "");
  if (!l->id || !l->edge || !l->xyz || !l->next) {
    free(l->id);
    free(l->edge);
    free(l->xyz);
    free(l->next);
    return WVBI_ENOMEM;
  }
  memcpy(l->xyz, xyz, n * 3 * sizeof *xyz);
  l->n = n;
  net->n_lanes++;
  return WVBI_OK;
}

void wvbi_traffic_net_free(wvbi_traffic_net *net) {
  if (!net) return;
  for (size_t i = 0; i < net->n_lanes; i++) {
    free(net->lanes[i].id);
    free(net->lanes[i].edge);
    free(net->lanes[i].xyz);
    free(net->lanes[i].next);
  }
  free(net->lanes);
  memset(net, 0, sizeof *net);
}

static const wvbi_traffic_net_lane *net_lane(const wvbi_traffic_net *net, const char *edge, int index) {
  for (size_t i = 0; i < net->n_lanes; i++)
    if (net->lanes[i].index == index && strcmp(net->lanes[i].edge, edge) == 0) return &net->lanes[i];
  return NULL;
}

static int net_has_edge(const wvbi_traffic_net *net, const char *edge) {
  for (size_t i = 0; i < net->n_lanes; i++)
    if (strcmp(net->lanes[i].edge, edge) == 0) return 1;
  return 0;
}

/* Levenshtein distance of a and b, or cap when it is at least cap (rows of at
 * most 256 characters: longer ids are compared on their first 256). */
static size_t edit_distance(const char *a, const char *b, size_t cap) {
  size_t row[257];
  const size_t na = strnlen(a, 256), nb = strnlen(b, 256);
  if ((na > nb ? na - nb : nb - na) >= cap) return cap;
  for (size_t j = 0; j <= nb; j++) row[j] = j;
  for (size_t i = 1; i <= na; i++) {
    size_t diag = row[0], best = row[0] = i;
    for (size_t j = 1; j <= nb; j++) {
      const size_t up = row[j];
      const size_t v = a[i - 1] == b[j - 1] ? diag
                                            : 1 + (diag < up ? (diag < row[j - 1] ? diag : row[j - 1])
                                                             : (up < row[j - 1] ? up : row[j - 1]));
      diag = up;
      row[j] = v;
      if (v < best) best = v;
    }
    if (best >= cap) return cap;
  }
  return row[nb] < cap ? row[nb] : cap;
}

/* " (did you mean 'x', 'y'?)": the network's edges closest to a mistyped id,
 * at most 3 and within a third of its length; "" when none is. */
static void suggest_edges(const wvbi_traffic_net *net, const char *id, char *out, size_t n) {
  const char *best[3] = {NULL, NULL, NULL};
  size_t d[3] = {SIZE_MAX, SIZE_MAX, SIZE_MAX};
  const size_t cap = strlen(id) / 3 + 1;
  for (size_t i = 0; i < net->n_lanes; i++) {
    const char *e = net->lanes[i].edge;
    if (i > 0 && strcmp(e, net->lanes[i - 1].edge) == 0) continue; /* an edge's lanes come together */
    int seen = 0;
    for (int k = 0; k < 3; k++) seen |= best[k] && strcmp(best[k], e) == 0;
    if (seen) continue;
    const size_t v = edit_distance(id, e, cap + 1);
    if (v > cap) continue;
    for (int k = 0; k < 3; k++)
      if (v < d[k]) {
        for (int q = 2; q > k; q--) best[q] = best[q - 1], d[q] = d[q - 1];
        best[k] = e;
        d[k] = v;
        break;
      }
  }
  out[0] = '\0';
  for (int k = 0; k < 3 && best[k]; k++) {
    const size_t len = strlen(out);
    snprintf(out + len, n - len, "%s'%s'", k ? ", " : " (did you mean ", best[k]);
  }
  if (best[0] && strlen(out) + 3 < n) strcat(out, "?)");
}

/* ---- the road polyline ------------------------------------------------------ */

typedef struct pline {
  size_t n, cap;
  double (*p)[2];
} pline;

static int pl_push(pline *l, double x, double y) {
  if (l->n && hypot(x - l->p[l->n - 1][0], y - l->p[l->n - 1][1]) < 1e-3) return 0; /* the same point */
  if (l->n == l->cap) {
    size_t cap = l->cap ? 2 * l->cap : 16;
    double(*np)[2] = realloc(l->p, cap * sizeof *np);
    if (!np) return -1;
    l->p = np;
    l->cap = cap;
  }
  l->p[l->n][0] = x;
  l->p[l->n][1] = y;
  l->n++;
  return 0;
}

/* Nearest point of a polyline to (x, y): its position on the polyline. */
static void pl_nearest(const pline *l, double x, double y, double *fx, double *fy) {
  double best = INFINITY;
  *fx = l->p[0][0];
  *fy = l->p[0][1];
  for (size_t i = 0; i + 1 < l->n; i++) {
    const double dx = l->p[i + 1][0] - l->p[i][0], dy = l->p[i + 1][1] - l->p[i][1];
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0 ? ((x - l->p[i][0]) * dx + (y - l->p[i][1]) * dy) / len2 : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    const double px = l->p[i][0] + t * dx, py = l->p[i][1] + t * dy, d = hypot(x - px, y - py);
    if (d < best) {
      best = d;
      *fx = px;
      *fy = py;
    }
  }
}

/* The centre line of an edge's lanes (the pointwise mean of its lane shapes
 * when they have as many points, else its middle lane) appended to l. */
static int edge_centre(const wvbi_traffic_net *net, const char *edge, pline *l) {
  const wvbi_traffic_net_lane *ln[64];
  size_t k = 0;
  for (int i = 0; i < 64; i++) {
    const wvbi_traffic_net_lane *x = net_lane(net, edge, i);
    if (!x) break;
    ln[k++] = x;
  }
  if (!k) return 1;
  int same = 1;
  for (size_t i = 1; i < k; i++) same &= ln[i]->n == ln[0]->n;
  if (!same) {
    const wvbi_traffic_net_lane *m = ln[k / 2];
    for (size_t j = 0; j < m->n; j++)
      if (pl_push(l, m->xyz[3 * j], m->xyz[3 * j + 1])) return -1;
    return 0;
  }
  for (size_t j = 0; j < ln[0]->n; j++) {
    double x = 0, y = 0;
    for (size_t i = 0; i < k; i++) {
      x += ln[i]->xyz[3 * j] - ln[0]->xyz[3 * j];
      y += ln[i]->xyz[3 * j + 1] - ln[0]->xyz[3 * j + 1];
    }
    if (pl_push(l, ln[0]->xyz[3 * j] + x / (double)k, ln[0]->xyz[3 * j + 1] + y / (double)k)) return -1;
  }
  return 0;
}

/* The deck axis from bridge.axis.edges (and reverse_edges: then midway
 * between the two carriageways). */
static int axis_from_edges(const wvbi_scenario *s, const wvbi_traffic_net *net, pline *deck, wvbi_error *err) {
  const wvbi_scenario_axis *a = &s->axis;
  pline fwd = {0}, bwd = {0};
  int rc = WVBI_OK;
  for (size_t i = 0; i < a->n_edges && !rc; i++)
    if (edge_centre(net, a->edges[i], &fwd)) rc = WVBI_ENOMEM;
  for (size_t i = 0; i < a->n_reverse_edges && !rc; i++)
    if (edge_centre(net, a->reverse_edges[i], &bwd)) rc = WVBI_ENOMEM;
  if (rc) {
    rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    goto done;
  }
  if (fwd.n < 2) {
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s: bridge.axis.edges: the edges %s... give no axis (a single point)",
                        s->path, a->edges[0]);
    goto done;
  }
  for (size_t i = 0; i < fwd.n; i++) {
    double x = fwd.p[i][0], y = fwd.p[i][1];
    if (bwd.n >= 2) {
      double bx, by;
      pl_nearest(&bwd, x, y, &bx, &by);
      x = 0.5 * (x + bx);
      y = 0.5 * (y + by);
    }
    if (pl_push(deck, x, y)) {
      rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
      goto done;
    }
  }
done:
  free(fwd.p);
  free(bwd.p);
  return rc;
}

/* Appends a platform given as a polyline from (or to) the abutment, or a
 * straight one continuing the deck axis by `length`. */
static int road_build(const wvbi_scenario *s, const pline *deck, wvbi_traffic_road *r, wvbi_error *err) {
  const wvbi_scenario_axis *a = &s->axis;
  const double P = s->deck.platform_upstream, Q = s->deck.platform_downstream, L = s->deck.length;
  memset(r, 0, sizeof *r);
  if (deck->n < 2)
    return wvbi_error_set(err, WVBI_EINPUT, "%s: bridge.axis: the deck axis has fewer than 2 points", s->path);
  double alen = 0;
  for (size_t i = 0; i + 1 < deck->n; i++)
    alen += hypot(deck->p[i + 1][0] - deck->p[i][0], deck->p[i + 1][1] - deck->p[i][1]);
  if (!(alen > 0) || !(L > 0))
    return wvbi_error_set(err, WVBI_EINPUT, "%s: bridge.axis: the deck axis has no length", s->path);
  const size_t cap = a->n_upstream + deck->n + a->n_downstream + 4;
  r->p = calloc(cap, sizeof *r->p);
  r->x = calloc(cap, sizeof *r->x);
  r->seg = calloc(cap, sizeof *r->seg);
  if (!r->p || !r->x || !r->seg) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  size_t n = 0;
  /* upstream platform, ending at A1: x = -(arc length back from A1) */
  if (a->n_upstream) {
    double acc = 0;
    double *xs = calloc(a->n_upstream, sizeof *xs);
    if (!xs) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    for (size_t i = a->n_upstream - 1; i-- > 0;) {
      acc += hypot(a->upstream[i + 1][0] - a->upstream[i][0], a->upstream[i + 1][1] - a->upstream[i][1]);
      xs[i] = -acc;
    }
    if (acc < P - 1e-6) {
      free(xs);
      return wvbi_error_set(err, WVBI_EINPUT,
                            "%s: bridge.axis.upstream_m: the platform's axis is %.3f m long, shorter than the platform "
                            "(bridge.deck.platform_upstream_m %g m)",
                            s->path, acc, P);
    }
    for (size_t i = 0; i + 1 < a->n_upstream; i++) {
      r->p[n][0] = a->upstream[i][0];
      r->p[n][1] = a->upstream[i][1];
      r->x[n++] = xs[i];
    }
    free(xs);
  } else if (P > 0) {
    const double dx = deck->p[1][0] - deck->p[0][0], dy = deck->p[1][1] - deck->p[0][1], d = hypot(dx, dy);
    r->p[n][0] = deck->p[0][0] - dx / d * P;
    r->p[n][1] = deck->p[0][1] - dy / d * P;
    r->x[n++] = -P;
  }
  r->i_a1 = n;
  const double scale = L / alen;
  double acc = 0;
  for (size_t i = 0; i < deck->n; i++) {
    if (i) acc += hypot(deck->p[i][0] - deck->p[i - 1][0], deck->p[i][1] - deck->p[i - 1][1]);
    r->p[n][0] = deck->p[i][0];
    r->p[n][1] = deck->p[i][1];
    r->x[n++] = i + 1 == deck->n ? L : acc * scale;
  }
  r->i_a2 = n - 1;
  if (a->n_downstream) {
    acc = 0;
    for (size_t i = 1; i < a->n_downstream; i++) {
      acc += hypot(a->downstream[i][0] - a->downstream[i - 1][0], a->downstream[i][1] - a->downstream[i - 1][1]);
      r->p[n][0] = a->downstream[i][0];
      r->p[n][1] = a->downstream[i][1];
      r->x[n++] = L + acc;
    }
    if (acc < Q - 1e-6)
      return wvbi_error_set(
          err, WVBI_EINPUT,
          "%s: bridge.axis.downstream_m: the platform's axis is %.3f m long, shorter than the platform "
          "(bridge.deck.platform_downstream_m %g m)",
          s->path, acc, Q);
  } else if (Q > 0) {
    const size_t k = deck->n - 1;
    const double dx = deck->p[k][0] - deck->p[k - 1][0], dy = deck->p[k][1] - deck->p[k - 1][1], d = hypot(dx, dy);
    r->p[n][0] = deck->p[k][0] + dx / d * Q;
    r->p[n][1] = deck->p[k][1] + dy / d * Q;
    r->x[n++] = L + Q;
  }
  r->n = n;
  /* per segment: unit direction, length and the scale from network metres to x */
  for (size_t i = 0; i + 1 < n; i++) {
    wvbi_traffic_segment *g = &r->seg[i];
    const double dx = r->p[i + 1][0] - r->p[i][0], dy = r->p[i + 1][1] - r->p[i][1];
    g->len = hypot(dx, dy);
    g->ux = dx / g->len;
    g->uy = dy / g->len;
    g->scale = (r->x[i + 1] - r->x[i]) / g->len;
    g->ref_end = r->x[i + 1] <= 0.0; /* upstream platform: measured from its end (A1) */
  }
  r->x_start = -P;
  r->x_end = L + Q;
  r->length = L;
  r->axis_length = alen;
  if (fabs(L / alen - 1.0) > a->scale_tolerance)
    return wvbi_error_set(err, WVBI_EINPUT,
                          "%s: bridge.axis: the axis is %.1f m long in the network and the deck %.1f m: x along it "
                          "would be scaled by %.4f, outside 1 +- %g (bridge.axis.scale_tolerance): an axis across "
                          "other roads, or another deck",
                          s->path, alen, L, L / alen, a->scale_tolerance);
  if (a->half_width > 0.5 * s->deck.width + 1e-9)
    return wvbi_error_set(err, WVBI_EINPUT,
                          "%s: bridge.axis.half_width_m: expected at most half the deck's width (%g m of "
                          "bridge.deck.width_m %g m), found %g m",
                          s->path, 0.5 * s->deck.width, s->deck.width, a->half_width);
  r->half_width = a->half_width > 0 ? a->half_width : 0.5 * s->deck.width; /* the mapping's, not the wind's */
  r->has_z = a->has_z;
  r->z = a->z;
  r->z_tolerance = a->z_tolerance;
  return WVBI_OK;
}

void wvbi_traffic_road_project(const wvbi_traffic_road *r, double px, double py, double *x, double *e, double *ux,
                               double *uy) {
  double best = INFINITY;
  *x = *e = NAN; /* a point that is not a number maps nowhere (and is on no road) */
  *ux = 1.0;
  *uy = 0.0;
  const size_t ns = r->n - 1;
  for (size_t i = 0; i < ns; i++) {
    const wvbi_traffic_segment *g = &r->seg[i];
    const size_t k = g->ref_end ? i + 1 : i; /* reference point */
    const double rx = px - r->p[k][0], ry = py - r->p[k][1];
    double d = g->ux * rx + g->uy * ry; /* along, from the reference point */
    const double lo = g->ref_end ? -g->len : 0.0, hi = g->ref_end ? 0.0 : g->len;
    double dc = d;
    if (i > 0 && dc < lo) dc = lo; /* the road's first and last segments extend beyond its ends */
    if (i + 1 < ns && dc > hi) dc = hi;
    const double fx = rx - g->ux * dc, fy = ry - g->uy * dc, dist = fx * fx + fy * fy;
    if (dist < best) {
      best = dist;
      *x = r->x[k] + dc * g->scale;
      *e = g->ux * ry - g->uy * rx;
      *ux = g->ux;
      *uy = g->uy;
    }
  }
}

/* Deck level at x (the network's z; 0 when the scenario gives none). */
static int z_ok(const wvbi_traffic_road *r, double z) { return !r->has_z || fabs(z - r->z) <= r->z_tolerance; }

/* ---- lanes on the road ------------------------------------------------------ */

static int listed(const wvbi_scenario *s, const char *edge) {
  for (size_t i = 0; i < s->axis.n_edges; i++)
    if (strcmp(s->axis.edges[i], edge) == 0) return 1;
  for (size_t i = 0; i < s->axis.n_reverse_edges; i++)
    if (strcmp(s->axis.reverse_edges[i], edge) == 0) return 1;
  return 0;
}

/* On the deck only the listed edges (and junctions' internal lanes) count,
 * when the scenario lists any: a road under the deck is not on it. */
static int deck_member(const wvbi_scenario *s, const char *edge) {
  return (s->axis.n_edges + s->axis.n_reverse_edges) == 0 || edge[0] == ':' || listed(s, edge);
}

/* A point of a lane on the road? With its x and offset. */
static int sample_in(const wvbi_traffic_road *r, int member, const double p[3], double *x, double *e) {
  double ux, uy;
  wvbi_traffic_road_project(r, p[0], p[1], x, e, &ux, &uy);
  return *x >= r->x_start - 1e-6 && *x <= r->x_end + 1e-6 && fabs(*e) <= r->half_width && z_ok(r, p[2]) &&
         (member || *x <= 1e-6 || *x >= r->length - 1e-6);
}

/* Where a lane enters or leaves the road between two samples (bisection):
 * its x widens the lane's x range to the exact end. */
static void refine_ends(const wvbi_traffic_road *r, int member, const double in_p[3], const double out_p[3],
                        wvbi_traffic_lane *out) {
  double a[3] = {in_p[0], in_p[1], in_p[2]}, b[3] = {out_p[0], out_p[1], out_p[2]}, x = 0, e;
  for (int it = 0; it < 40; it++) {
    double m[3] = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
    if (sample_in(r, member, m, &x, &e))
      memcpy(a, m, sizeof a);
    else
      memcpy(b, m, sizeof b);
  }
  sample_in(r, member, a, &x, &e);
  out->x0 = fmin(out->x0, x);
  out->x1 = fmax(out->x1, x);
}

/* Maps one lane: the samples of its shape that lie on the road. 1: mapped,
 * 0: not on the road, -1: out of memory. */
static int map_lane(const wvbi_scenario *s, const wvbi_traffic_road *r, const wvbi_traffic_net_lane *nl,
                    wvbi_traffic_lane *out) {
  memset(out, 0, sizeof *out);
  if (nl->n < 2) return 0;
  const int member = deck_member(s, nl->edge);
  double w_sum = 0, e_ref = 0, e_acc = 0, dx_sum = 0;
  int any = 0;
  double prev_x = 0, prev_p[3] = {0, 0, 0};
  int prev_in = 0, have_prev = 0;
  for (size_t j = 0; j + 1 < nl->n; j++) {
    const double *a = &nl->xyz[3 * j], *b = &nl->xyz[3 * j + 3];
    const double seg = hypot(b[0] - a[0], b[1] - a[1]);
    const size_t k = (size_t)ceil(seg / SAMPLE_STEP);
    const size_t m = k ? k : 1;
    for (size_t q = 0; q <= m; q++) {
      if (q == 0 && j > 0) continue; /* shared with the previous segment */
      const double t = (double)q / (double)m;
      const double p[3] = {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
      double x, e;
      const int in = sample_in(r, member, p, &x, &e);
      if (in) {
        const double w = seg / (double)m;
        if (!any) {
          e_ref = e;
          out->x0 = out->x1 = x;
          out->e_min = out->e_max = e;
        }
        any = 1;
        e_acc += w * (e - e_ref);
        w_sum += w;
        out->x0 = fmin(out->x0, x);
        out->x1 = fmax(out->x1, x);
        out->e_min = fmin(out->e_min, e);
        out->e_max = fmax(out->e_max, e);
        if (prev_in) {
          dx_sum += x - prev_x;
          /* more than 30 degrees off the axis: less than cos 30 of the path along it (x scaled by < 2 %) */
          if (fabs(x - prev_x) < OBLIQUE_COS * w) out->oblique_length += w;
        }
      }
      if (have_prev && in != prev_in && any) refine_ends(r, member, in ? p : prev_p, in ? prev_p : p, out);
      prev_in = in;
      prev_x = x;
      memcpy(prev_p, p, sizeof prev_p);
      have_prev = 1;
    }
  }
  if (!any) return 0;
  if (!(out->id = strdup(nl->id)) || !(out->edge = strdup(nl->edge))) {
    free(out->id);
    out->id = NULL;
    return -1; /* out of memory */
  }
  out->index = nl->index;
  out->internal = nl->edge[0] == ':';
  out->width = nl->width;
  /* its direction: along the road from its first point to its last */
  if (dx_sum == 0) {
    double xa, xb, ea, ux, uy;
    const double *a = nl->xyz, *b = &nl->xyz[3 * (nl->n - 1)];
    wvbi_traffic_road_project(r, a[0], a[1], &xa, &ea, &ux, &uy);
    wvbi_traffic_road_project(r, b[0], b[1], &xb, &ea, &ux, &uy);
    dx_sum = xb - xa;
  }
  out->direction = dx_sum > 0 ? 1 : dx_sum < 0 ? -1 : 0; /* 0: a lane of no length along the road */
  /* a lane of equal offsets keeps it exactly: no rounding from the mean */
  out->e = w_sum > 0 ? e_ref + e_acc / w_sum : e_ref;
  out->parallel = out->e_max - out->e_min <= PARALLEL_TOL;
  out->on_deck = out->x1 > 1e-6 && out->x0 < r->length - 1e-6;
  out->deck_member = member;
  out->road_lane = -1;
  out->mapped_length = w_sum;
  return 1;
}

static int cmp_double(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Road lanes: the parallel lanes' offsets, those closer than MERGE_TOL
 * merged (on the longest member's offset). */
static int road_lanes(wvbi_traffic_map *m, wvbi_error *err) {
  double *e = malloc((m->n_lanes + 1) * 2 * sizeof *e);
  if (!e) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  size_t k = 0;
  for (size_t i = 0; i < m->n_lanes; i++)
    if (m->lanes[i].parallel) {
      e[2 * k] = m->lanes[i].e;
      e[2 * k + 1] = m->lanes[i].mapped_length;
      k++;
    }
  qsort(e, k, 2 * sizeof *e, cmp_double);
  m->n_road_lanes = 0;
  for (size_t i = 0; i < k;) {
    size_t j = i, best = i;
    while (j + 1 < k && e[2 * (j + 1)] - e[2 * j] < MERGE_TOL) {
      j++;
      if (e[2 * j + 1] > e[2 * best + 1]) best = j;
    }
    if (m->n_road_lanes == WVBI_MAX_ROAD_LANES) {
      free(e);
      return wvbi_error_set(err, WVBI_EINPUT, "bridge.axis: more than %d distinct lane positions on the road",
                            WVBI_MAX_ROAD_LANES);
    }
    m->road_e[m->n_road_lanes++] = e[2 * best];
    i = j + 1;
  }
  free(e);
  for (size_t i = 0; i < m->n_lanes; i++)
    if (m->lanes[i].parallel) m->lanes[i].road_lane = wvbi_traffic_map_road_lane(m, m->lanes[i].e);
  return WVBI_OK;
}

int wvbi_traffic_map_road_lane(const wvbi_traffic_map *m, double e) {
  int best = -1;
  double d = INFINITY;
  for (size_t i = 0; i < m->n_road_lanes; i++)
    if (fabs(m->road_e[i] - e) < d) {
      d = fabs(m->road_e[i] - e);
      best = (int)i;
    }
  return best;
}

static int cmp_lane(const void *a, const void *b) {
  const wvbi_traffic_lane *x = a, *y = b;
  int c = strcmp(x->edge, y->edge);
  return c ? c : (x->index > y->index) - (x->index < y->index);
}

static int cmp_edge(const void *a, const void *b) {
  const wvbi_traffic_map_edge *x = a, *y = b;
  if (x->direction != y->direction) return x->direction > y->direction ? -1 : 1;
  if (x->at != y->at) return x->at < y->at ? -1 : 1;
  return strcmp(x->id, y->id);
}

void wvbi_traffic_map_free(wvbi_traffic_map *m) {
  if (!m) return;
  free(m->road.p);
  free(m->road.x);
  free(m->road.seg);
  for (size_t i = 0; i < m->n_lanes; i++) {
    free(m->lanes[i].id);
    free(m->lanes[i].edge);
  }
  free(m->lanes);
  free(m->edges);
  free(m);
}

/* Each edge bridge.axis lists lies on the deck, along the axis, in its
 * direction (edges towards A2, reverse_edges towards A1): else the axis, or
 * the list, is not the deck's. */
static int listed_edges_check(const wvbi_scenario *s, const wvbi_traffic_map *m, wvbi_error *err) {
  const wvbi_scenario_axis *a = &s->axis;
  for (size_t i = 0; i < a->n_edges + a->n_reverse_edges; i++) {
    const int fwd = i < a->n_edges;
    const char *id = fwd ? a->edges[i] : a->reverse_edges[i - a->n_edges];
    const char *key = fwd ? "edges" : "reverse_edges";
    const size_t k = fwd ? i : i - a->n_edges;
    double len = 0, oblique = 0;
    int on_deck = 0, against = 0;
    for (size_t l = 0; l < m->n_lanes; l++) {
      const wvbi_traffic_lane *ln = &m->lanes[l];
      if (strcmp(ln->edge, id) != 0) continue;
      on_deck |= ln->on_deck;
      len += ln->mapped_length;
      oblique += ln->oblique_length;
      against |= ln->direction == (fwd ? -1 : 1);
    }
    if (!on_deck)
      return wvbi_error_set(err, WVBI_EINPUT,
                            "%s: bridge.axis.%s[%zu]: edge '%s' has no lane on the deck (within %g m of the axis%s)",
                            s->path, key, k, id, m->road.half_width, m->road.has_z ? ", at the deck level z_m" : "");
    if (oblique > 0.5 * len)
      return wvbi_error_set(err, WVBI_EINPUT,
                            "%s: bridge.axis.%s[%zu]: edge '%s' runs more than 30 degrees off the axis over %.1f of "
                            "its %.1f m on the road: it is not along the deck",
                            s->path, key, k, id, oblique, len);
    if (against)
      return wvbi_error_set(err, WVBI_EINPUT,
                            "%s: bridge.axis.%s[%zu]: edge '%s' runs towards %s, against the list it is in (edges "
                            "carry the deck towards A2, reverse_edges towards A1)",
                            s->path, key, k, id, fwd ? "A1" : "A2");
  }
  return WVBI_OK;
}

int wvbi_traffic_map_build(const wvbi_scenario *s, const wvbi_traffic_net *net, wvbi_traffic_map **out,
                           wvbi_error *err) {
  *out = NULL;
  const wvbi_scenario_axis *a = &s->axis;
  for (size_t i = 0; i < a->n_edges + a->n_reverse_edges; i++) {
    const int fwd = i < a->n_edges;
    const char *id = fwd ? a->edges[i] : a->reverse_edges[i - a->n_edges];
    if (!net_has_edge(net, id)) {
      char hint[1024];
      suggest_edges(net, id, hint, sizeof hint);
      return wvbi_error_set(err, WVBI_EINPUT, "%s: bridge.axis.%s[%zu]: the network has no edge '%s'%s", s->path,
                            fwd ? "edges" : "reverse_edges", fwd ? i : i - a->n_edges, id, hint);
    }
  }
  wvbi_traffic_map *m = calloc(1, sizeof *m);
  if (!m) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  pline deck = {0};
  int rc = WVBI_OK;
  if (a->n_points) {
    for (size_t i = 0; i < a->n_points && !rc; i++)
      if (pl_push(&deck, a->points[i][0], a->points[i][1])) rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  } else if (a->n_edges) {
    rc = axis_from_edges(s, net, &deck, err);
  } else {
    /* the shipped corridor's: A1 at the origin, the deck along +x */
    if (pl_push(&deck, 0.0, 0.0) || pl_push(&deck, s->deck.length, 0.0))
      rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  }
  if (!rc) rc = road_build(s, &deck, &m->road, err);
  free(deck.p);
  if (rc) goto fail;
  m->lanes = calloc(net->n_lanes + 1, sizeof *m->lanes);
  if (!m->lanes) {
    rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    goto fail;
  }
  for (size_t i = 0; i < net->n_lanes; i++) {
    const int mapped = map_lane(s, &m->road, &net->lanes[i], &m->lanes[m->n_lanes]);
    if (mapped < 0) {
      rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
      goto fail;
    }
    m->n_lanes += (size_t)mapped;
  }
  qsort(m->lanes, m->n_lanes, sizeof *m->lanes, cmp_lane);
  int deck_lanes = 0;
  for (size_t i = 0; i < m->n_lanes; i++) deck_lanes += m->lanes[i].on_deck;
  if (!deck_lanes) {
    rc = wvbi_error_set(err, WVBI_EINPUT,
                        "%s: bridge.axis: no lane of the SUMO network lies on the deck (within %g m of the axis from "
                        "(%g, %g) to (%g, %g)%s): the axis misses the network",
                        s->path, m->road.half_width, m->road.p[m->road.i_a1][0], m->road.p[m->road.i_a1][1],
                        m->road.p[m->road.i_a2][0], m->road.p[m->road.i_a2][1],
                        m->road.has_z ? ", at the deck level z_m" : "");
    goto fail;
  }
  if ((rc = road_lanes(m, err))) goto fail;
  if (!m->n_road_lanes) {
    rc = wvbi_error_set(
        err, WVBI_EINPUT,
        "%s: bridge.axis: no lane on the road runs along the axis (its offset varying by less than %g m): "
        "give the axis more points",
        s->path, PARALLEL_TOL);
    goto fail;
  }
  /* the edges to ask SUMO for vehicles, each with its lanes (sorted by index) */
  m->edges = calloc(m->n_lanes + 1, sizeof *m->edges);
  if (!m->edges) {
    rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    goto fail;
  }
  for (size_t i = 0; i < m->n_lanes; i++) {
    wvbi_traffic_map_edge *g = m->n_edges ? &m->edges[m->n_edges - 1] : NULL;
    if (!g || strcmp(g->id, m->lanes[i].edge) != 0) {
      g = &m->edges[m->n_edges++];
      g->id = m->lanes[i].edge;
      g->first = i;
      g->internal = m->lanes[i].internal;
    }
    g->n++;
    g->on_deck |= m->lanes[i].on_deck;
    g->direction = m->lanes[i].direction;
    const double at = g->direction > 0 ? m->lanes[i].x0 : -m->lanes[i].x1;
    if (g->n == 1 || at < g->at) g->at = at;
  }
  if ((rc = listed_edges_check(s, m, err))) goto fail;
  /* SUMO is asked edge by edge in driving order, towards A2 first: vehicles
   * are numbered in the order they are met */
  qsort(m->edges, m->n_edges, sizeof *m->edges, cmp_edge);
  *out = m;
  return WVBI_OK;
fail:
  wvbi_traffic_map_free(m);
  return rc;
}

const wvbi_traffic_lane *wvbi_traffic_map_lane(const wvbi_traffic_map *m, size_t edge, int index) {
  const wvbi_traffic_map_edge *g = &m->edges[edge];
  for (size_t i = g->first; i < g->first + g->n; i++)
    if (m->lanes[i].index == index) return &m->lanes[i];
  return NULL;
}

/* SUMO's arrival tolerance (POSITION_EPS): a vehicle whose front is this
 * close to the end of its route has arrived. */
#define ARRIVAL_EPS 0.1

int wvbi_traffic_map_vehicle(const wvbi_traffic_map *m, size_t edge, int lane, const double xyz[3], double angle_deg,
                             double length, wvbi_traffic_mapped *out) {
  const wvbi_traffic_road *r = &m->road;
  const wvbi_traffic_lane *ln = wvbi_traffic_map_lane(m, edge, lane);
  if (!ln) return 0;
  /* centroid: half the length behind the front bumper along the heading */
  const double th = angle_deg * (M_PI / 180.0), hx = sin(th), hy = cos(th);
  const double cx = xyz[0] - hx * 0.5 * length, cy = xyz[1] - hy * 0.5 * length;
  double x, e, ux, uy;
  wvbi_traffic_road_project(r, cx, cy, &x, &e, &ux, &uy);
  const int dir = hx * ux + hy * uy >= 0 ? 1 : -1;
  const double front = x + dir * 0.5 * length;
  /* on the road from the moment its centroid is on it until its front reaches the end */
  const int in = (dir > 0 ? x >= r->x_start - 1e-3 && front <= r->x_end - ARRIVAL_EPS + 1e-9
                          : x <= r->x_end + 1e-3 && front >= r->x_start + ARRIVAL_EPS - 1e-9) &&
                 fabs(e) <= r->half_width && z_ok(r, xyz[2]) &&
                 /* SUMO's lane is the front's: on the deck only a listed edge's lane carries it */
                 (ln->deck_member || front <= 1e-6 || front >= r->length - 1e-6);
  if (!in) return 0;
  out->x = x;
  out->front = front;
  out->direction = dir;
  out->lane = lane;
  out->e_raw = e;
  /* the wheels ride on the road lane's lines: the lane's own for a lane along
   * the axis, the nearest one for a lane crossing or merging */
  const int rl = ln->road_lane >= 0 ? ln->road_lane : wvbi_traffic_map_road_lane(m, e);
  out->e = m->road_e[rl];
  return 1;
}
