/* Modal model container: allocation, evaluation at any x, selection. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wvbi/bridge.h"

const char *wvbi_bridge_mode_kind_str(wvbi_mode_kind kind) {
  switch (kind) {
  case WVBI_MODE_VERTICAL: return "vertical";
  case WVBI_MODE_LATERAL: return "lateral";
  case WVBI_MODE_TORSIONAL: return "torsional";
  default: return "coupled";
  }
}

wvbi_modes *wvbi_bridge_modes_alloc(size_t n_nodes, size_t n_modes) {
  wvbi_modes *m = calloc(1, sizeof *m);
  if (!m) return NULL;
  m->n_nodes = n_nodes;
  m->n_modes = n_modes;
  m->x = calloc(n_nodes ? n_nodes : 1, sizeof *m->x);
  m->freq_hz = calloc(n_modes ? n_modes : 1, sizeof *m->freq_hz);
  m->damping = calloc(n_modes ? n_modes : 1, sizeof *m->damping);
  m->kind = calloc(n_modes ? n_modes : 1, sizeof *m->kind);
  m->phi = calloc(n_modes * n_nodes * 3 + 1, sizeof *m->phi);
  if (!m->x || !m->freq_hz || !m->damping || !m->kind || !m->phi) {
    wvbi_bridge_modes_free(m);
    return NULL;
  }
  return m;
}

void wvbi_bridge_modes_free(wvbi_modes *m) {
  if (!m) return;
  free(m->x);
  free(m->freq_hz);
  free(m->damping);
  free(m->kind);
  free(m->phi);
  free(m);
}

int wvbi_bridge_modes_shape_at(const wvbi_modes *m, double x, double *out_p, double *out_h, double *out_a) {
  const size_t nn = m->n_nodes;
  if (nn < 2 || x < m->x[0] || x > m->x[nn - 1]) {
    for (size_t j = 0; j < m->n_modes; j++) {
      if (out_p) out_p[j] = 0.0;
      if (out_h) out_h[j] = 0.0;
      if (out_a) out_a[j] = 0.0;
    }
    return 0;
  }
  size_t i = wvbi_core_find_segment(m->x, nn, x);
  double t = (x - m->x[i]) / (m->x[i + 1] - m->x[i]);
  for (size_t j = 0; j < m->n_modes; j++) {
    const double *a = m->phi + (j * nn + i) * 3, *b = a + 3;
    if (out_p) out_p[j] = a[0] + t * (b[0] - a[0]);
    if (out_h) out_h[j] = a[1] + t * (b[1] - a[1]);
    if (out_a) out_a[j] = a[2] + t * (b[2] - a[2]);
  }
  return 1;
}

/* Moves mode `from` to slot `to` (to <= from). */
static void modes_move(wvbi_modes *m, size_t from, size_t to) {
  if (from == to) return;
  const size_t w = m->n_nodes * 3;
  m->freq_hz[to] = m->freq_hz[from];
  m->damping[to] = m->damping[from];
  m->kind[to] = m->kind[from];
  memmove(m->phi + to * w, m->phi + from * w, w * sizeof *m->phi);
}

int wvbi_bridge_modes_select(wvbi_modes *m, const size_t *numbers, size_t n, wvbi_error *err) {
  char *keep = calloc(m->n_modes + 1, 1);
  if (!keep) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  for (size_t k = 0; k < n; k++) {
    if (numbers[k] < 1 || numbers[k] > m->n_modes) {
      free(keep);
      return wvbi_error_set(err, WVBI_EINPUT, "mode %zu does not exist: the model has modes 1..%zu", numbers[k],
                            m->n_modes);
    }
    if (keep[numbers[k] - 1]) {
      free(keep);
      return wvbi_error_set(err, WVBI_EINPUT, "mode %zu is listed twice", numbers[k]);
    }
    keep[numbers[k] - 1] = 1;
  }
  size_t out = 0;
  for (size_t j = 0; j < m->n_modes; j++)
    if (keep[j]) modes_move(m, j, out++);
  m->n_modes = out;
  free(keep);
  return WVBI_OK;
}

void wvbi_bridge_modes_cutoff(wvbi_modes *m, double fmax_hz) {
  size_t out = 0;
  for (size_t j = 0; j < m->n_modes; j++)
    if (m->freq_hz[j] <= fmax_hz) modes_move(m, j, out++);
  m->n_modes = out;
}

wvbi_mode_kind wvbi_bridge_modes_classify(double share_p, double share_h, double share_a) {
  if (share_h > 0.8) return WVBI_MODE_VERTICAL;
  if (share_p > 0.8) return WVBI_MODE_LATERAL;
  if (share_a > 0.8) return WVBI_MODE_TORSIONAL;
  return WVBI_MODE_COUPLED;
}

/* The Gram matrix of the shapes on the nodes, each shape scaled to unit norm
 * (p, h and alpha as they are): G_jk = cos of the angle between shapes j and
 * k. Its condition number (largest over smallest eigenvalue) measures how
 * near the shapes are to linearly dependent: the engine's modal solve needs
 * them independent. */
int wvbi_bridge_modes_independent(const wvbi_modes *m, double *condition, size_t *alike_j, size_t *alike_k,
                                  double *cosine, wvbi_error *err) {
  const size_t n = m->n_modes, nv = 3 * m->n_nodes;
  *condition = 1.0;
  *alike_j = *alike_k = 0;
  *cosine = 0.0;
  if (n == 0) return WVBI_OK;
  double *u = malloc(n * nv * sizeof *u), *G = malloc(n * n * sizeof *G), *w = malloc(n * sizeof *w);
  int rc = (!u || !G || !w) ? wvbi_error_set(err, WVBI_ENOMEM, "out of memory") : WVBI_OK;
  for (size_t j = 0; j < n && !rc; j++) {
    const double *phi = m->phi + j * nv;
    double s = 0.0;
    for (size_t i = 0; i < nv; i++) s += phi[i] * phi[i];
    if (!(s > 0.0 && isfinite(s))) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "mode %zu (%.4g Hz) has %s shape at the deck's nodes", j + 1, m->freq_hz[j],
                          s > 0.0 ? "a non-finite" : "no motion in its");
      break;
    }
    for (size_t i = 0; i < nv; i++) u[j * nv + i] = phi[i] / sqrt(s);
  }
  for (size_t j = 0; j < n && !rc; j++)
    for (size_t k = 0; k <= j; k++) {
      double s = 0.0;
      for (size_t i = 0; i < nv; i++) s += u[j * nv + i] * u[k * nv + i];
      G[j + k * n] = G[k + j * n] = s;
      if (k < j && fabs(s) > fabs(*cosine)) {
        *cosine = s;
        *alike_j = k;
        *alike_k = j;
      }
    }
  if (!rc) {
    const lapack_int info = LAPACKE_dsyev(LAPACK_COL_MAJOR, 'N', 'U', (lapack_int)n, G, (lapack_int)n, w);
    if (info)
      rc = wvbi_error_set(err, WVBI_ENUMERIC, "modes: eigenvalues of the shapes' Gram matrix (LAPACK dsyev info %d)",
                          (int)info);
    else
      *condition = w[0] > 0.0 ? w[n - 1] / w[0] : INFINITY;
  }
  free(u);
  free(G);
  free(w);
  return rc;
}
