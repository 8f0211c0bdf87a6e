/* The arithmetic of one wvbi_engine_step, counted from the code of
 * src/engine/engine.c stage by stage (vehicles' right-hand sides -> bridge's
 * -> coupled solve -> final pass and updates) for the sizes of a case and the
 * measured coupling iterations and share of settled steps. Convention: +, -, *, / one flop each (a fused
 * multiply-add two), loop-invariant products counted once; comparisons,
 * fabs, fmax, copies, searches and index arithmetic are not flop. The
 * per-vehicle scalar work (wind sample, vehicle wind load with its atan2
 * counted as one flop, road lookup) is a fixed estimate: it is < 3 % of the
 * modal work in the benchmarked cases. Assumes every contact is on the deck
 * and no wheel changes its contact state (one active-set pass), which holds
 * in bench_step and bench_engine (checked: all vehicles stay on the deck). */
#ifndef WVBI_BENCH_FLOPS_H
#define WVBI_BENCH_FLOPS_H

#include <stddef.h>

#include "wvbi/vehicle.h"

typedef struct bench_flops {
  double vehicles_rhs, bridge_rhs, couple, finish; /* per stage [flop] */
  double total;
} bench_flops;

/* The stations of model m: the distinct positions of its contacts along the
 * vehicle (an axle's wheels share one), where the engine interpolates and
 * projects the shapes. */
static inline double bench_flops_stations(const wvbi_vehicle_model *m) {
  size_t n = 0;
  for (size_t c = 0; c < m->n_contacts; c++) {
    size_t k = 0;
    while (k < c && m->contact[k].xi != m->contact[c].xi) k++;
    n += k == c;
  }
  return (double)n;
}

/* One vehicle solve (vehicle_solve: the contacts' motion from the stations'
 * projections, state solve, contact forces), the projections not included. */
static inline double bench_flops_vehicle_solve(const wvbi_vehicle_model *m, int lateral) {
  const double nv = (double)m->n_dof;
  double f = 2 * nv * nv; /* qn = Ki r */
  for (size_t c = 0; c < m->n_contacts; c++) {
    const int y = m->contact[c].dof_y >= 0;
    f += 2 + 4 + (lateral ? 2 : 0); /* h . q + e alpha . q, the contact rates */
    f += 4 + (y ? 5 : 0);           /* r += k_z u_z + c_z u_z' (and laterally) */
    f += 12 + (y ? 12 : 0);         /* F_z (and F_y) from the Newmark velocities */
  }
  return f;
}

/* n_veh vehicles of model m on the deck; nm modes; n_poles aeroelastic poles
 * (0: still air, the diagonal bridge); lateral: some mode moves laterally;
 * wind: a wind record is sampled; surface: a road surface is looked up;
 * iters: mean coupling iterations per step. */
static inline bench_flops bench_flops_step(const wvbi_vehicle_model *m, size_t n_veh, size_t nm_, size_t n_poles,
                                           int lateral, int wind, int surface, double iters, double settled) {
  const double nm = (double)nm_, nv = (double)m->n_dof, nc = (double)m->n_contacts, V = (double)n_veh;
  const double np = (double)n_poles;
  const int diagonal = n_poles == 0;
  /* the columns of P: h, alpha (and p) at every station on the deck; one
   * product P^T x or P w is 2 nm cols */
  const double cols = V * bench_flops_stations(m) * (lateral ? 3 : 2), proj = 2 * nm * cols;
  bench_flops f = {0};
  /* Stage 1, per vehicle: shapes at each station (row0 + t (row1 - row0): 3
   * per mode and column of P), the contact point, eccentricity and road;
   * wind on the body; u_m, u_c (5 + 5 per DOF), M u_m + C u_c (4 nv^2 + nv),
   * what a lifted tyre takes off. */
  double veh = nc * (7 + (surface ? 8 : 0));
  veh += (wind ? 42 : 0) + (m->has_aero ? 45 : 0);
  veh += 10 * nv + 4 * nv * nv + nv + 3 * nc;
  f.vehicles_rhs = V * veh + 3 * nm * cols;
  /* Stage 2: u_c (5), the right-hand side's Newmark terms (5), its damping
   * (2, diagonal) or the product [Ctot | E_1..E_p] [u_c; zb z - zg q]
   * (2 nm x nm (1 + p) and 3 per mode and pole), mean and buffeting forces (2),
   * the predictor (4). */
  f.bridge_rhs = nm * (5 + 5 + 4) + (diagonal ? 2 * nm : 2 * nm * nm * (1 + np) + 3 * nm * np + 2 * nm);
  /* Stage 3: P^T u_c and the contacts' share of it (2 per contact) once; per
   * iteration P^T qn, the vehicles on the deck, the stations' loads (3 per
   * contact) and P w, the bridge solve (a division per mode, or Khat^-1 f:
   * 2 nm^2) and the change of q (1 per mode). */
  const double per_iter =
      proj + V * (bench_flops_vehicle_solve(m, lateral) + 3 * nc) + proj + (diagonal ? nm : 2 * nm * nm) + nm;
  f.couple = proj + V * nc * 2 + iters * per_iter;
  /* Stage 4: P^T qn and the final vehicle pass in the steps that did not
   * settle (a share 1 - settled), the vehicles' Newmark updates (11 per DOF)
   * and observers (6), the bridge's (11 per mode) and the aeroelastic states
   * (4 per mode and pole). */
  f.finish =
      (1.0 - settled) * (proj + V * bench_flops_vehicle_solve(m, lateral)) + V * (11 * nv + 6) + 11 * nm + 4 * nm * np;
  f.total = f.vehicles_rhs + f.bridge_rhs + f.couple + f.finish;
  return f;
}

#endif
