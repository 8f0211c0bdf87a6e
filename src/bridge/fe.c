/* Built-in finite-element deck: a beam line with lateral bending, vertical
 * bending (Euler-Bernoulli, Hermitian cubic elements) and uniform torsion
 * (linear elements), consistent mass matrices, supports as restraints or
 * springs, and stays of a central cable plane as vertical springs.
 * Generalised symmetric eigenproblem K z = w^2 M z solved with LAPACK dsygvx
 * (Przemieniecki, Theory of Matrix Structural Analysis, ch. 5 and 11). */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bridge/fe_impl.h"

typedef struct fe_mesh {
  size_t nn; /* nodes */
  double *x; /* node positions */
} fe_mesh;

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Nodes: every support is a node; between consecutive key points the segment
 * is split into equal elements of about element_length. */
static int fe_mesh_build(const wvbi_fe_deck *d, fe_mesh *mesh, wvbi_error *err) {
  size_t nk = d->n_supports + 2;
  double *key = malloc(nk * sizeof *key);
  if (!key) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  key[0] = 0.0;
  key[1] = d->length;
  for (size_t s = 0; s < d->n_supports; s++) key[s + 2] = d->supports[s].x;
  qsort(key, nk, sizeof *key, cmp_double);
  size_t total = 1;
  for (size_t k = 1; k < nk; k++) {
    double len = key[k] - key[k - 1];
    if (len > 1e-9) total += (size_t)fmax(1.0, round(len / d->element_length));
  }
  mesh->x = malloc(total * sizeof *mesh->x);
  if (!mesh->x) {
    free(key);
    return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  }
  size_t n = 0;
  mesh->x[n++] = key[0];
  for (size_t k = 1; k < nk; k++) {
    double len = key[k] - key[k - 1];
    if (len <= 1e-9) continue;
    size_t ne = (size_t)fmax(1.0, round(len / d->element_length));
    for (size_t e = 1; e <= ne; e++) mesh->x[n++] = key[k - 1] + len * (double)e / (double)ne;
  }
  mesh->nn = n;
  free(key);
  return WVBI_OK;
}

static size_t nearest_node(const fe_mesh *mesh, double x) {
  size_t i = wvbi_core_find_segment(mesh->x, mesh->nn, x);
  return (fabs(mesh->x[i + 1] - x) < fabs(mesh->x[i] - x)) ? i + 1 : i;
}

/* Adds the n x n element matrices kf k, mf m (row-major) at dofs (dof[a], dof[b])
 * into the free nf x nf matrices of sys, skipping fixed dofs, and widens the
 * columns' skyline. */
static void add_element(wvbi_fe_system *sys, int n, const size_t *dof, const double *k, double kf, const double *m,
                        double mf) {
  const size_t nf = sys->nf;
  for (int a = 0; a < n; a++)
    for (int b = 0; b < n; b++) {
      const long i = sys->map[dof[a]], j = sys->map[dof[b]];
      if (i < 0 || j < 0) continue;
      sys->K[(size_t)i + (size_t)j * nf] += kf * k[a * n + b];
      sys->M[(size_t)i + (size_t)j * nf] += mf * m[a * n + b];
      if ((size_t)i < sys->top[j]) sys->top[j] = (size_t)i;
    }
}

/* Bending element (dofs v1, r1, v2, r2). */
static void add_bending(wvbi_fe_system *sys, const size_t dof[4], double ei, double m, double L) {
  const double L2 = L * L, L3 = L2 * L;
  const double k[4][4] = {{12, 6 * L, -12, 6 * L},
                          {6 * L, 4 * L2, -6 * L, 2 * L2},
                          {-12, -6 * L, 12, -6 * L},
                          {6 * L, 2 * L2, -6 * L, 4 * L2}};
  const double mm[4][4] = {{156, 22 * L, 54, -13 * L},
                           {22 * L, 4 * L2, 13 * L, -3 * L2},
                           {54, 13 * L, 156, -22 * L},
                           {-13 * L, -3 * L2, -22 * L, 4 * L2}};
  add_element(sys, 4, dof, &k[0][0], ei / L3, &mm[0][0], m * L / 420.0);
}

static void add_torsion(wvbi_fe_system *sys, size_t d1, size_t d2, double gj, double im, double L) {
  const size_t dof[2] = {d1, d2};
  const double k[2][2] = {{1, -1}, {-1, 1}}, mm[2][2] = {{2, 1}, {1, 2}};
  add_element(sys, 2, dof, &k[0][0], gj / L, &mm[0][0], im * L / 6.0);
}

static int check_deck(const wvbi_fe_deck *d, wvbi_error *err) {
  if (!(d->length > 0) || !(d->element_length > 0))
    return wvbi_error_set(err, WVBI_EINPUT, "deck length and element length must be > 0");
  if (!(d->mass > 0) || !(d->mass_moment > 0))
    return wvbi_error_set(err, WVBI_EINPUT, "deck mass and mass moment must be > 0");
  if (!(d->ei_vertical > 0) || !(d->ei_lateral > 0) || !(d->gj > 0))
    return wvbi_error_set(err, WVBI_EINPUT, "deck stiffnesses must be > 0");
  for (size_t s = 0; s < d->n_supports; s++)
    if (d->supports[s].x < 0 || d->supports[s].x > d->length)
      return wvbi_error_set(err, WVBI_EINPUT, "support %s at x = %g m is off the deck [0, %g]", d->supports[s].name,
                            d->supports[s].x, d->length);
  return WVBI_OK;
}

double wvbi_bridge_cable_stiffness(const wvbi_cable_set *cs, double x) {
  if (!(cs->ea > 0)) return cs->k_vertical;
  const double d = fabs(x - cs->tower_x), H = cs->tower_height;
  const double Lc = sqrt(d * d + H * H);
  const double sin_t = H / Lc;
  return cs->ea * sin_t * sin_t / Lc;
}

void wvbi_bridge_fe_system_free(wvbi_fe_system *sys) {
  if (!sys) return;
  free(sys->x);
  free(sys->map);
  free(sys->K);
  free(sys->M);
  free(sys->top);
  memset(sys, 0, sizeof *sys);
}

/* Fixed dofs are numbered out first and the elements are assembled straight
 * into the free nf x nf matrices: each entry receives the same additions in the
 * same order as an nd x nd assembly followed by the removal of the fixed rows
 * and columns, without the nd x nd buffers (28 MB for the default deck). */
int wvbi_bridge_fe_system_build(const wvbi_fe_deck *d, wvbi_fe_system *sys, wvbi_error *err) {
  memset(sys, 0, sizeof *sys);
  int rc = check_deck(d, err);
  if (rc) return rc;
  fe_mesh mesh = {0};
  if ((rc = fe_mesh_build(d, &mesh, err))) return rc;
  const size_t nn = mesh.nn, nd = nn * WVBI_FE_NDOF;
  sys->nn = nn;
  sys->nd = nd;
  sys->x = mesh.x;
  sys->map = calloc(nd, sizeof *sys->map);
  long *map = sys->map;
  if (!map) {
    rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    goto fail;
  }
  for (size_t s = 0; s < d->n_supports; s++) {
    size_t node = nearest_node(&mesh, d->supports[s].x);
    for (int c = 0; c < WVBI_FE_NDOF; c++)
      if (d->supports[s].dof[c].type == WVBI_RESTRAINT_FIXED) map[node * WVBI_FE_NDOF + (size_t)c] = -1;
  }
  size_t nf = 0;
  for (size_t i = 0; i < nd; i++) map[i] = (map[i] < 0) ? -1 : (long)nf++;
  if (nf == 0) {
    rc = wvbi_error_set(err, WVBI_EINPUT, "every degree of freedom is fixed");
    goto fail;
  }
  sys->nf = nf;
  double *K = sys->K = calloc(nf * nf, sizeof *sys->K);
  sys->M = calloc(nf * nf, sizeof *sys->M);
  sys->top = malloc(nf * sizeof *sys->top);
  if (!K || !sys->M || !sys->top) {
    rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    goto fail;
  }
  for (size_t j = 0; j < nf; j++) sys->top[j] = j;

  for (size_t e = 0; e + 1 < nn; e++) {
    const double L = mesh.x[e + 1] - mesh.x[e];
    const size_t a = e * WVBI_FE_NDOF, b = (e + 1) * WVBI_FE_NDOF;
    const size_t lat[4] = {a + WVBI_DOF_P, a + WVBI_DOF_RZ, b + WVBI_DOF_P, b + WVBI_DOF_RZ};
    const size_t ver[4] = {a + WVBI_DOF_H, a + WVBI_DOF_RY, b + WVBI_DOF_H, b + WVBI_DOF_RY};
    add_bending(sys, lat, d->ei_lateral, d->mass, L);
    add_bending(sys, ver, d->ei_vertical, d->mass, L);
    add_torsion(sys, a + WVBI_DOF_ALPHA, b + WVBI_DOF_ALPHA, d->gj, d->mass_moment, L);
  }
  for (size_t s = 0; s < d->n_supports; s++) {
    size_t node = nearest_node(&mesh, d->supports[s].x);
    for (int c = 0; c < WVBI_FE_NDOF; c++) {
      const wvbi_restraint *r = &d->supports[s].dof[c];
      long g = map[node * WVBI_FE_NDOF + (size_t)c];
      if (r->type == WVBI_RESTRAINT_SPRING && g >= 0) K[(size_t)g * (nf + 1)] += r->k;
    }
  }
  /* Stays of a central plane: a vertical spring at the node nearest each anchorage. */
  for (size_t c = 0; c < d->n_cables; c++) {
    const wvbi_cable_set *cs = &d->cables[c];
    size_t na = cs->spacing > 0 ? (size_t)floor((cs->to - cs->from) / cs->spacing + 1e-9) + 1 : 1;
    for (size_t a = 0; a < na; a++) {
      const double x = cs->from + (double)a * cs->spacing;
      long g = map[nearest_node(&mesh, x) * WVBI_FE_NDOF + WVBI_DOF_H];
      if (g >= 0) K[(size_t)g * (nf + 1)] += wvbi_bridge_cable_stiffness(cs, x);
    }
  }
  return WVBI_OK;
fail:
  wvbi_bridge_fe_system_free(sys);
  return rc;
}

/* The arrays of one dsygvx call of order n: K, M and z (n x n), w and ifail (n). */
typedef struct fe_work {
  double *K, *M, *w, *z;
  lapack_int *ifail;
} fe_work;

static void fe_work_free(fe_work *ws) {
  free(ws->K);
  free(ws->M);
  free(ws->w);
  free(ws->z);
  free(ws->ifail);
}

static int fe_work_alloc(fe_work *ws, size_t n, wvbi_error *err) {
  ws->K = malloc(n * n * sizeof *ws->K);
  ws->M = malloc(n * n * sizeof *ws->M);
  ws->w = malloc(n * sizeof *ws->w);
  ws->z = malloc(n * n * sizeof *ws->z);
  ws->ifail = malloc(n * sizeof *ws->ifail);
  if (ws->K && ws->M && ws->w && ws->z && ws->ifail) return WVBI_OK;
  fe_work_free(ws);
  return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
}

/* One generalised problem of order n in ws with the settings of every solve
 * here: eigenvalues in (-1, (2 pi fmax)^2] (range 'V'), abstol twice the safe
 * minimum. ws->K and ws->M (upper triangles read) are overwritten; ws->w and
 * ws->z receive the *found pairs, w ascending. */
static int fe_dsygvx(size_t n, fe_work *ws, double fmax_hz, size_t *found, wvbi_error *err) {
  const double wmax = 2.0 * M_PI * fmax_hz;
  const lapack_int ln = (lapack_int)n;
  lapack_int m = 0;
  lapack_int info = LAPACKE_dsygvx(LAPACK_COL_MAJOR, 1, 'V', 'V', 'U', ln, ws->K, ln, ws->M, ln, -1.0, wmax * wmax, 0,
                                   0, 2.0 * LAPACKE_dlamch('S'), &m, ws->w, ws->z, ln, ws->ifail);
  if (info != 0) return wvbi_error_set(err, WVBI_ENUMERIC, "eigen-solution failed (LAPACK dsygvx info %d)", (int)info);
  *found = (size_t)m;
  return WVBI_OK;
}

int wvbi_bridge_fe_system_eigen_dense(const wvbi_fe_system *sys, double fmax_hz, double **w2, double **Z, size_t *count,
                                      wvbi_error *err) {
  const size_t nf = sys->nf;
  *w2 = NULL;
  *Z = NULL;
  *count = 0;
  fe_work ws;
  int rc = fe_work_alloc(&ws, nf, err);
  if (rc) return rc;
  memcpy(ws.K, sys->K, nf * nf * sizeof *ws.K);
  memcpy(ws.M, sys->M, nf * nf * sizeof *ws.M);
  if (!(rc = fe_dsygvx(nf, &ws, fmax_hz, count, err))) {
    *w2 = ws.w;
    *Z = ws.z;
    ws.w = ws.z = NULL;
  }
  fe_work_free(&ws);
  return rc;
}

/* First row of column j's skyline. */
static size_t fe_top(const wvbi_fe_system *sys, size_t j) { return sys->top ? sys->top[j] : 0; }

/* Connected components of the free dofs' coupling graph: i ~ j when K[i,j] or
 * M[i,j] is non-zero in the upper triangles (what dsygvx reads). Union-find
 * whose roots are the lowest dofs; the components are numbered by their lowest
 * dof into comp[]; parent[] is workspace (both nf). Returns their number. */
static size_t fe_components(const wvbi_fe_system *sys, size_t *comp, size_t *parent) {
  const size_t nf = sys->nf;
  for (size_t i = 0; i < nf; i++) parent[i] = i;
  for (size_t j = 0; j < nf; j++) {
    const double *kj = sys->K + j * nf, *mj = sys->M + j * nf;
    for (size_t i = fe_top(sys, j); i < j; i++) {
      if (kj[i] == 0.0 && mj[i] == 0.0) continue;
      size_t ri = i, rj = j;
      while (parent[ri] != ri) ri = parent[ri] = parent[parent[ri]];
      while (parent[rj] != rj) rj = parent[rj] = parent[parent[rj]];
      if (ri < rj)
        parent[rj] = ri;
      else
        parent[ri] = rj;
    }
  }
  /* Every parent is lower than its child: one ascending pass reaches the roots. */
  size_t nc = 0;
  for (size_t i = 0; i < nf; i++) {
    parent[i] = parent[parent[i]];
    comp[i] = parent[i] == i ? nc++ : comp[parent[i]];
  }
  return nc;
}

/* An eigenpair of one component: its w^2, component, rank in the component and
 * the offset of its compact vector (the component's dofs only). */
typedef struct fe_pair {
  double w2;
  size_t comp, rank, off;
} fe_pair;

/* w^2 ascending, ties by component, then by rank: a total, fixed order. */
static int cmp_pair(const void *a, const void *b) {
  const fe_pair *p = a, *q = b;
  if (p->w2 != q->w2) return p->w2 < q->w2 ? -1 : 1;
  if (p->comp != q->comp) return p->comp < q->comp ? -1 : 1;
  return (p->rank > q->rank) - (p->rank < q->rank);
}

/* Solves each component's problem, appending its pairs to pairs[] (*np) and its
 * compact vectors to *zc (*nzc doubles). dofs[start[c] ... start[c+1]) are
 * component c's, ascending. */
static int fe_solve_components(const wvbi_fe_system *sys, double fmax_hz, size_t nc, const size_t *start,
                               const size_t *dofs, fe_pair *pairs, size_t *np, double **zc, size_t *nzc,
                               wvbi_error *err) {
  const size_t nf = sys->nf;
  size_t nmax = 0;
  for (size_t c = 0; c < nc; c++) nmax = start[c + 1] - start[c] > nmax ? start[c + 1] - start[c] : nmax;
  fe_work ws;
  int rc = fe_work_alloc(&ws, nmax, err);
  if (rc) return rc;
  for (size_t c = 0; c < nc; c++) {
    const size_t n = start[c + 1] - start[c], *d = dofs + start[c];
    /* The upper triangles (dsygvx reads no other), inside the skyline. */
    memset(ws.K, 0, n * n * sizeof *ws.K);
    memset(ws.M, 0, n * n * sizeof *ws.M);
    for (size_t b = 0; b < n; b++) {
      const double *kb = sys->K + d[b] * nf, *mb = sys->M + d[b] * nf;
      for (size_t a = b + 1; a-- > 0 && d[a] >= fe_top(sys, d[b]);) {
        ws.K[a + b * n] = kb[d[a]];
        ws.M[a + b * n] = mb[d[a]];
      }
    }
    size_t found = 0;
    if ((rc = fe_dsygvx(n, &ws, fmax_hz, &found, err))) break;
    if (found == 0) continue;
    double *grown = realloc(*zc, (*nzc + n * found) * sizeof *grown);
    if (!grown) {
      rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
      break;
    }
    *zc = grown;
    memcpy(*zc + *nzc, ws.z, n * found * sizeof *ws.z);
    for (size_t k = 0; k < found; k++) pairs[(*np)++] = (fe_pair){ws.w[k], c, k, *nzc + k * n};
    *nzc += n * found;
  }
  fe_work_free(&ws);
  return rc;
}

/* The motions that K and M do not couple (for the beam line: lateral, vertical,
 * torsional) are solved one component at a time: the same eigenpairs as one
 * dense solve (to round-off), at a fraction of its O(nf^3) cost. */
int wvbi_bridge_fe_system_eigen(const wvbi_fe_system *sys, double fmax_hz, double **w2, double **Z, size_t *count,
                                wvbi_error *err) {
  const size_t nf = sys->nf;
  *w2 = NULL;
  *Z = NULL;
  *count = 0;
  size_t *comp = malloc(nf * sizeof *comp), *dofs = malloc(nf * sizeof *dofs);
  size_t *start = calloc(nf + 1, sizeof *start);
  fe_pair *pairs = malloc(nf * sizeof *pairs);
  double *zc = NULL;
  size_t np = 0, nzc = 0;
  int rc = WVBI_OK;
  if (!comp || !dofs || !start || !pairs) {
    rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    goto done;
  }
  const size_t nc = fe_components(sys, comp, dofs);
  if (nc == 1) {
    rc = wvbi_bridge_fe_system_eigen_dense(sys, fmax_hz, w2, Z, count, err);
    goto done;
  }
  /* Counting sort of the dofs by component, ascending within each. */
  for (size_t i = 0; i < nf; i++) start[comp[i] + 1]++;
  for (size_t c = 0; c < nc; c++) start[c + 1] += start[c];
  for (size_t i = 0; i < nf; i++) dofs[start[comp[i]]++] = i;
  for (size_t c = nc; c > 0; c--) start[c] = start[c - 1];
  start[0] = 0;
  if ((rc = fe_solve_components(sys, fmax_hz, nc, start, dofs, pairs, &np, &zc, &nzc, err))) goto done;
  qsort(pairs, np, sizeof *pairs, cmp_pair);
  double *w = malloc((np ? np : 1) * sizeof *w), *z = calloc(nf * (np ? np : 1), sizeof *z);
  if (!w || !z) {
    free(w);
    free(z);
    rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    goto done;
  }
  for (size_t k = 0; k < np; k++) {
    const fe_pair *p = &pairs[k];
    const size_t n = start[p->comp + 1] - start[p->comp], *d = dofs + start[p->comp];
    w[k] = p->w2;
    for (size_t a = 0; a < n; a++) z[d[a] + k * nf] = zc[p->off + a];
  }
  *w2 = w;
  *Z = z;
  *count = np;
done:
  free(comp);
  free(dofs);
  free(start);
  free(pairs);
  free(zc);
  return rc;
}

int wvbi_bridge_fe_solve(const wvbi_fe_deck *d, double fmax_hz, double damping, wvbi_modes **out, wvbi_error *err) {
  *out = NULL;
  wvbi_fe_system sys;
  int rc = wvbi_bridge_fe_system_build(d, &sys, err);
  if (rc) return rc;
  const size_t nn = sys.nn, nf = sys.nf;
  double *w2 = NULL, *Z = NULL;
  size_t found = 0;
  double *y = malloc(nf * sizeof *y);
  unsigned char *dof_of = calloc(nf, 1);
  if (!y || !dof_of) {
    rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    goto done;
  }
  for (size_t g = 0; g < sys.nd; g++)
    if (sys.map[g] >= 0) dof_of[sys.map[g]] = (unsigned char)(g % WVBI_FE_NDOF);
  if ((rc = wvbi_bridge_fe_system_eigen(&sys, fmax_hz, &w2, &Z, &found, err))) goto done;
  wvbi_modes *m = wvbi_bridge_modes_alloc(nn, found);
  if (!m) {
    rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    goto done;
  }
  memcpy(m->x, sys.x, nn * sizeof *m->x);
  for (size_t j = 0; j < found; j++) {
    const double *z = Z + j * nf;
    /* y = M z from the upper triangle inside the skyline (M is symmetric). */
    memset(y, 0, nf * sizeof *y);
    for (size_t c = 0; c < nf; c++) {
      const double *mc = sys.M + c * nf;
      double s = mc[c] * z[c];
      for (size_t i = sys.top[c]; i < c; i++) {
        s += mc[i] * z[i];
        y[i] += mc[i] * z[c];
      }
      y[c] += s;
    }
    double share[WVBI_FE_NDOF] = {0};
    for (size_t i = 0; i < nf; i++) share[dof_of[i]] += z[i] * y[i];
    const double sp = share[WVBI_DOF_P] + share[WVBI_DOF_RZ];
    const double sh = share[WVBI_DOF_H] + share[WVBI_DOF_RY];
    const double sa = share[WVBI_DOF_ALPHA];
    m->kind[j] = wvbi_bridge_modes_classify(sp, sh, sa);
    /* Sign: the largest component of the dominant motion is positive. */
    const int comp = (sh >= sp && sh >= sa) ? WVBI_DOF_H : (sp >= sa ? WVBI_DOF_P : WVBI_DOF_ALPHA);
    double big = 0.0;
    for (size_t i = 0; i < nn; i++) {
      long g = sys.map[i * WVBI_FE_NDOF + (size_t)comp];
      if (g >= 0 && fabs(z[g]) > fabs(big)) big = z[g];
    }
    const double sign = big < 0 ? -1.0 : 1.0;
    static const int comps[3] = {WVBI_DOF_P, WVBI_DOF_H, WVBI_DOF_ALPHA};
    for (size_t i = 0; i < nn; i++)
      for (int c = 0; c < 3; c++) {
        long g = sys.map[i * WVBI_FE_NDOF + (size_t)comps[c]];
        m->phi[(j * nn + i) * 3 + (size_t)c] = g >= 0 ? sign * z[g] : 0.0;
      }
    m->freq_hz[j] = sqrt(fmax(w2[j], 0.0)) / (2.0 * M_PI);
    m->damping[j] = damping;
  }
  *out = m;
done:
  free(w2);
  free(Z);
  free(y);
  free(dof_of);
  wvbi_bridge_fe_system_free(&sys);
  return rc;
}
