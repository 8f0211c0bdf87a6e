/* Private to the bridge module (and its tests): the assembled FE system. */
#ifndef WVBI_BRIDGE_FE_IMPL_H
#define WVBI_BRIDGE_FE_IMPL_H

#include "wvbi/bridge.h"

typedef struct wvbi_fe_system {
  size_t nn;   /* nodes */
  size_t nd;   /* all dofs, nn * WVBI_FE_NDOF */
  size_t nf;   /* free dofs */
  double *x;   /* node positions [m] */
  long *map;   /* dof -> free index, -1 when fixed */
  double *K;   /* nf x nf stiffness, column-major */
  double *M;   /* nf x nf consistent mass, column-major */
  size_t *top; /* nf: column j of K and M is zero above row top[j] (skyline); NULL: row 0 */
} wvbi_fe_system;

int wvbi_bridge_fe_system_build(const wvbi_fe_deck *d, wvbi_fe_system *sys, wvbi_error *err);
void wvbi_bridge_fe_system_free(wvbi_fe_system *sys);

/* Eigenpairs with w^2 <= (2 pi fmax)^2: *w2 (count) and *Z (nf x count), Z^T M Z = I.
 * Each connected component of the dofs' coupling graph (i ~ j when K[i,j] or
 * M[i,j] != 0, upper triangles) is solved on its own with dsygvx: w2 ascending,
 * ties by component (numbered by its lowest dof), then by rank within it; each
 * column of Z is zero outside its component. One component: exactly
 * wvbi_bridge_fe_system_eigen_dense. */
int wvbi_bridge_fe_system_eigen(const wvbi_fe_system *sys, double fmax_hz, double **w2, double **Z, size_t *count,
                                wvbi_error *err);

/* The same from one dsygvx on the whole nf x nf system (the reference for the tests). */
int wvbi_bridge_fe_system_eigen_dense(const wvbi_fe_system *sys, double fmax_hz, double **w2, double **Z, size_t *count,
                                      wvbi_error *err);

#endif
