/* Coupled wind-vehicle-bridge dynamics (paper Eq. 5) with Newmark-beta.
 *
 * Bridge: modal coordinates q (mass-normalised: M = I, K = diag(w^2),
 * C = diag(2 xi w)), deck wind forces Q_mean + Q_b(t) + K_ae q + C_ae q' +
 * sum_i E_i z_i with aeroelastic states z_i' = -r_i z_i + q' (Eq. 9-11).
 * Vehicles: M_v q_v'' + C_v q_v' + K_v q_v = f_wind + tyre inputs, where the
 * tyres connect wheel DOFs to the contact points, whose vertical motion is
 * r(x) + (h + e alpha)(x) . q and lateral motion p(x) . q (the time-varying
 * coupling of Han et al. 2014 in the paper's sign convention: z up, y along
 * the wind). The contact forces act back on the bridge modes.
 *
 * Per step (wvbi_engine_step: vehicles' right-hand sides -> bridge's ->
 * coupled solve -> Newmark updates and observers' values) the coupled
 * implicit system is solved by a partitioned Gauss-Seidel iteration: vehicles
 * on the deck given the bridge, then the bridge given their contact forces.
 * It stops when the change of the bridge state, or its a-posteriori error
 * estimate rho/(1 - rho) dq with the contraction factor rho measured on
 * earlier steps, is below tol (relative to the largest modal displacement).
 * The tyre coupling is weak against the bridge's effective modal stiffness
 * (k phi^2 ~ 1e-2 vs 4/dt^2 = 4e4 for the default bridge): usually one or two
 * iterations, each O(vehicles x modes) (docs/design.md, "Coupled solve").
 *
 * Unilateral contact (docs/model.md, "Wheel contact"): a tyre carries
 * F_z = W + k_z (u_z - z_w) + c_z (u_z' - z_w') >= 0 and its lateral force
 * while the wheel is on the road; off the road it carries nothing, its spring
 * and damper leave the vehicle's effective matrix and its static load W
 * leaves the right-hand side. Every vehicle keeps the inverse of its
 * effective matrix for each contact state (2^contacts, made once per model).
 * The state at the end of a step is found by an active-set iteration within
 * the step: a wheel lifts when its force would be tensile, lands when its free
 * path meets the road (penetration W/k_z + u_z - z_w > 0, the spring-damper
 * force compressive); a wheel lifted during a step does not land again
 * before the step ends, so each wheel switches at most twice per step. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wvbi/engine.h"

#define MAX_MODELS 16

/* The step's own loops (shape interpolation, the vehicles' 12 x 12 products)
 * in AVX2 where the processor has it, chosen at load time: 4 doubles a
 * vector instead of SSE2's 2. The same arithmetic in the same order (no FMA:
 * AVX2 does not include it, and ISO C mode does not contract), so the same
 * bytes on every x86-64 (docs/design.md, "The step's products"). */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(WVBI_NO_CLONES)
#define WVBI_HOT __attribute__((target_clones("avx2", "default")))
#define WVBI_INLINE inline __attribute__((always_inline)) /* into each clone */
#else
#define WVBI_HOT
#define WVBI_INLINE inline
#endif

/* A vehicle's slot: what the observers read (wvbi_engine_vehicle) and the
 * engine's own per-vehicle state. */
typedef struct vslot {
  wvbi_engine_vehicle pub;
  int cache;                            /* index in the model cache */
  long line[WVBI_VEHICLE_MAX_CONTACTS]; /* road line of each contact (-1: flat) */
  int radius_index;                     /* filtered profile of the surface (-1: unfiltered) */
  long col[WVBI_VEHICLE_MAX_CONTACTS];  /* each station's first column in the engine's P this step (-1: off the deck) */
  size_t seg[WVBI_VEHICLE_MAX_CONTACTS];     /* deck segment of each station at the last step */
  int on_deck[WVBI_VEHICLE_MAX_CONTACTS];    /* of each contact */
  double ecc[WVBI_VEHICLE_MAX_CONTACTS];     /* eccentricity of each contact this step */
  int touches_deck;                          /* some contact is on the deck this step */
  size_t wind_seg;                           /* the wind record's segment at the last sample */
  size_t aero_seg;                           /* the aerodynamic table's segment at the last incidence */
  double e_from;                             /* lane change: from this eccentricity ... */
  long line_from[WVBI_VEHICLE_MAX_CONTACTS]; /* ... and these road lines */
  double lc_time;                            /* time since the lane change started [s]; < 0: none */
  double rhs[WVBI_VEHICLE_MAX_DOF];          /* every tyre on the road, without the contact inputs */
  double off_z[WVBI_VEHICLE_MAX_CONTACTS];   /* what a lifted tyre takes off rhs: c_z u_c + W ... */
  double off_y[WVBI_VEHICLE_MAX_CONTACTS];   /* ... and c_y u_c laterally (u_c: Newmark velocity terms) */
  double rdot[WVBI_VEHICLE_MAX_CONTACTS];
  double uc_v[WVBI_VEHICLE_MAX_CONTACTS], uc_l[WVBI_VEHICLE_MAX_CONTACTS]; /* (h + e alpha) . u_c, p . u_c this step */
  double uy[WVBI_VEHICLE_MAX_CONTACTS];      /* lateral contact inputs of the last solve */
  double y_patch[WVBI_VEHICLE_MAX_CONTACTS]; /* lateral offset of each tyre's patch from the road point */
  unsigned cand;                             /* contact state solved for this step (bit c: wheel c off the road) */
  unsigned frozen;                           /* wheels that lifted during this step: they do not land before it ends */
  double qn[WVBI_VEHICLE_MAX_DOF];           /* the new displacements of its last solve this step */
} vslot;

#define N_STATES (1u << WVBI_VEHICLE_MAX_CONTACTS)

typedef struct model_cache {
  const wvbi_vehicle_model *model;
  /* Stations: the distinct positions xi of its contacts along the vehicle
   * (an axle's two wheels share one): the shapes are interpolated and
   * projected once per station, and a wheel's vertical shape is h + e alpha
   * with its own eccentricity e. */
  size_t n_st;
  double st_xi[WVBI_VEHICLE_MAX_CONTACTS];
  int st_of[WVBI_VEHICLE_MAX_CONTACTS]; /* station of each contact */
  /* (K + a0 M + a1 C)^-1 for each contact state s, the tyres of the wheels
   * off the road (bits of s) taken out of K and C. */
  double Kinv[N_STATES][WVBI_VEHICLE_MAX_DOF * WVBI_VEHICLE_MAX_DOF];
} model_cache;

struct wvbi_engine {
  wvbi_engine_config cfg;
  size_t nm; /* modes */
  size_t ld; /* rows of P, Kinv and G and length of the vectors they multiply: nm rounded up to a
                multiple of 4, zeros below nm (the products run in whole vectors) */
  double L;  /* deck length */
  double a0, a1, a2, a3, a4, a5;
  double t;
  long step;
  int last_iter;
  double *q, *qd, *qdd, *qn, *qprev_iter, *rhs, *force, *uc;
  double *Khat;          /* LU of the bridge effective matrix */
  int diagonal;          /* no deck wind forces: Khat and Ctot are diagonal (the modes decouple) */
  double *kdiag, *cdiag; /* their diagonals then */
  double *sh, *sa, *sp;  /* the shapes node by node, modes contiguous: s?[i * n + j] (h, alpha, p) */
  double *amp;           /* each mode's largest |p|, |h| and |alpha| at the nodes: amp[3 j + c] (check_deck) */
  int lateral;           /* some mode moves laterally (else the lateral projections are zero) */
  lapack_int *piv;
  double *Ctot;   /* C_b - C_ae */
  double *G, *gw; /* [Ctot | E_1 .. E_p] (n x (1 + p) n) and its vector [u_c; zb_i z_i - zg_i q]: the bridge's
                     right-hand side's coupled terms as one product */
  double *Kinv;   /* Khat^-1: the coupled solve's bridge step as one product */
  double *z[WVBI_AERO_MAX_POLES];
  double zb[WVBI_AERO_MAX_POLES], zg[WVBI_AERO_MAX_POLES]; /* trapezoid: z+ = zb z + zg (q+ - q) */
  vslot *veh;
  size_t cap;
  model_cache models[MAX_MODELS];
  size_t n_models;
  /* The stations on the deck this step as columns of P (ld x ncol, rows_per
   * columns each: h, alpha and, with lateral modes, p at the station), so
   * that every projection of the bridge state on the contacts is one product
   * P^T x and every contact load one product P w. */
  double *P;
  size_t ncol, rows_per;
  double *y, *yc, *w; /* P^T qn, P^T u_c, the stations' loads (sum F_z, sum F_z e, sum F_y) */
  double rho;         /* measured contraction factor of the coupling iteration (0.5: unknown) */
  double rho_floor;
  int settled;              /* the last iteration changed q by at most tol |q|: the vehicles solved in it stand */
  long n_unconverged;       /* steps whose iteration stopped at max_iter above tol */
  double worst_unconverged; /* their largest error estimate relative to |q|_inf */
};

double wvbi_engine_time(const wvbi_engine *e) { return e->t; }
double wvbi_engine_dt(const wvbi_engine *e) { return e->cfg.dt; }

void wvbi_engine_deck_response(const wvbi_engine *e, double x, double ecc, double d[3], double acc[2], double *work) {
  const size_t n = e->nm;
  d[0] = d[1] = d[2] = acc[0] = acc[1] = 0.0;
  if (!n) return;
  double *p = work, *h = work + n, *a = work + 2 * n;
  if (!wvbi_bridge_modes_shape_at(e->cfg.modes, x, p, h, a)) return;
  for (size_t j = 0; j < n; j++) {
    d[0] += p[j] * e->q[j];
    d[1] += h[j] * e->q[j];
    d[2] += a[j] * e->q[j];
    acc[0] += p[j] * e->qdd[j];
    acc[1] += (h[j] + ecc * a[j]) * e->qdd[j];
  }
}
size_t wvbi_engine_capacity(const wvbi_engine *e) { return e->cap; }
const wvbi_engine_vehicle *wvbi_engine_vehicle_at(const wvbi_engine *e, long slot) { return &e->veh[slot].pub; }
const double *wvbi_engine_bridge_q(const wvbi_engine *e) { return e->q; }
const double *wvbi_engine_bridge_qd(const wvbi_engine *e) { return e->qd; }
const double *wvbi_engine_bridge_qdd(const wvbi_engine *e) { return e->qdd; }
int wvbi_engine_last_iterations(const wvbi_engine *e) { return e->last_iter; }
int wvbi_engine_last_settled(const wvbi_engine *e) { return e->settled; }
long wvbi_engine_unconverged_steps(const wvbi_engine *e, double *worst) {
  if (worst) *worst = e->worst_unconverged;
  return e->n_unconverged;
}

void wvbi_engine_free(wvbi_engine *e) {
  if (!e) return;
  free(e->q);
  free(e->qd);
  free(e->qdd);
  free(e->qn);
  free(e->qprev_iter);
  free(e->rhs);
  free(e->force);
  free(e->uc);
  free(e->Khat);
  free(e->piv);
  free(e->Ctot);
  free(e->G);
  free(e->gw);
  free(e->Kinv);
  free(e->kdiag);
  free(e->cdiag);
  free(e->sh);
  free(e->sa);
  free(e->sp);
  free(e->amp);
  for (int i = 0; i < WVBI_AERO_MAX_POLES; i++) free(e->z[i]);
  free(e->veh);
  free(e->P);
  free(e->y);
  free(e->yc);
  free(e->w);
  free(e);
}

/* The shapes node by node with the modes contiguous, so that the shapes at a
 * contact are two rows interpolated (vectorisable) instead of strided reads. */
static int node_major_shapes(wvbi_engine *e, wvbi_error *err) {
  const wvbi_modes *m = e->cfg.modes;
  const size_t n = e->nm, nn = m->n_nodes;
  e->sh = malloc(nn * n * sizeof *e->sh);
  e->sa = malloc(nn * n * sizeof *e->sa);
  e->sp = malloc(nn * n * sizeof *e->sp);
  e->amp = calloc(3 * n, sizeof *e->amp);
  if (!e->sh || !e->sa || !e->sp || !e->amp) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  for (size_t i = 0; i < nn; i++)
    for (size_t j = 0; j < n; j++) {
      const double *f = m->phi + (j * nn + i) * 3;
      e->sp[i * n + j] = f[0];
      e->sh[i * n + j] = f[1];
      e->sa[i * n + j] = f[2];
      e->lateral |= f[0] != 0.0;
      for (int c = 0; c < 3; c++) e->amp[3 * j + (size_t)c] = fmax(e->amp[3 * j + (size_t)c], fabs(f[c]));
    }
  return WVBI_OK;
}

/* With deck wind forces the modes couple: Khat^-1 from its LU (the solve of
 * every coupling iteration becomes one matrix-vector product, 2 n^2 flop
 * contiguous instead of two triangular sweeps), and [Ctot | E_1 .. E_p]. */
static int coupled_products(wvbi_engine *e, wvbi_error *err) {
  const size_t n = e->nm, p = e->cfg.aero->n_poles, ld = e->ld;
  double *inv = malloc(n * n * sizeof *inv);
  e->Kinv = calloc(ld * n, sizeof *e->Kinv);
  e->G = calloc(ld * n * (1 + p), sizeof *e->G);
  e->gw = malloc(n * (1 + p) * sizeof *e->gw);
  if (!inv || !e->Kinv || !e->G || !e->gw) {
    free(inv);
    return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  }
  memcpy(inv, e->Khat, n * n * sizeof *inv);
  lapack_int info = LAPACKE_dgetri(LAPACK_COL_MAJOR, (lapack_int)n, inv, (lapack_int)n, e->piv);
  if (info) {
    free(inv);
    return wvbi_error_set(err, WVBI_ENUMERIC, "engine: singular bridge effective matrix (info %d)", (int)info);
  }
  /* columns of ld rows, zeros below n */
  for (size_t k = 0; k < n; k++) {
    memcpy(e->Kinv + k * ld, inv + k * n, n * sizeof *inv);
    memcpy(e->G + k * ld, e->Ctot + k * n, n * sizeof *inv);
    for (size_t i = 0; i < p; i++) memcpy(e->G + ((1 + i) * n + k) * ld, e->cfg.aero->E[i] + k * n, n * sizeof *inv);
  }
  free(inv);
  return WVBI_OK;
}

int wvbi_engine_create(const wvbi_engine_config *cfg, wvbi_engine **out, wvbi_error *err) {
  *out = NULL;
  int rc;
  wvbi_engine *e = calloc(1, sizeof *e);
  if (!e) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  e->cfg = *cfg;
  wvbi_engine_config *c = &e->cfg;
  if (!(c->dt > 0)) c->dt = 0.01;
  if (!(c->beta > 0)) c->beta = 0.25;
  if (!(c->gamma > 0)) c->gamma = 0.5;
  if (!(c->rho > 0)) c->rho = 1.25;
  if (!c->max_vehicles) c->max_vehicles = 64;
  if (!(c->tol > 0)) c->tol = WVBI_ENGINE_TOL;
  if (c->max_iter <= 0) c->max_iter = WVBI_ENGINE_MAX_ITER;
  if (!(c->lane_change_s > 0)) c->lane_change_s = 3.0;
  const double dt = c->dt, b = c->beta, g = c->gamma;
  e->a0 = 1.0 / (b * dt * dt);
  e->a1 = g / (b * dt);
  e->a2 = 1.0 / (b * dt);
  e->a3 = 1.0 / (2.0 * b) - 1.0;
  e->a4 = g / b - 1.0;
  e->a5 = dt * (g / (2.0 * b) - 1.0);
  const size_t n = c->modes ? c->modes->n_modes : 0;
  e->nm = n;
  e->ld = (n + 3) / 4 * 4;
  e->L = c->modes ? c->modes->x[c->modes->n_nodes - 1] : 0.0;
  e->rho = 0.5;
  e->rho_floor = 1e-12;
  e->cap = c->max_vehicles;
  const size_t nn = n ? n : 1, nl = n ? e->ld : 1; /* the products' vectors have ld values */
  e->q = calloc(nn, sizeof(double));
  e->qd = calloc(nn, sizeof(double));
  e->qdd = calloc(nn, sizeof(double));
  e->qn = calloc(nl, sizeof(double));
  e->qprev_iter = calloc(nn, sizeof(double));
  e->rhs = calloc(nl, sizeof(double));
  e->force = calloc(nl, sizeof(double));
  e->uc = calloc(nl, sizeof(double));
  e->Khat = calloc(nn * nn, sizeof(double));
  e->Ctot = calloc(nn * nn, sizeof(double));
  e->piv = calloc(nn, sizeof(lapack_int));
  e->veh = calloc(e->cap, sizeof *e->veh);
  if (!e->q || !e->qd || !e->qdd || !e->qn || !e->qprev_iter || !e->rhs || !e->force || !e->uc || !e->Khat ||
      !e->Ctot || !e->piv || !e->veh) {
    wvbi_engine_free(e);
    return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  }
  if (n) {
    const wvbi_deck_aero *a = c->aero;
    for (size_t j = 0; j < n; j++) {
      const double w = 2 * M_PI * c->modes->freq_hz[j];
      e->Ctot[j + j * n] = 2.0 * c->modes->damping[j] * w;
      e->Khat[j + j * n] = w * w + e->a0;
    }
    if (a) {
      for (size_t i = 0; i < a->n_poles; i++) {
        const double h = 0.5 * a->rate[i] * dt;
        e->zg[i] = 1.0 / (1.0 + h);
        e->zb[i] = (1.0 - h) * e->zg[i];
        e->z[i] = calloc(n, sizeof(double));
        if (!e->z[i]) {
          wvbi_engine_free(e);
          return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
        }
      }
      for (size_t k = 0; k < n * n; k++) {
        e->Ctot[k] -= a->C_ae[k];
        e->Khat[k] -= a->K_ae[k];
        for (size_t i = 0; i < a->n_poles; i++) e->Khat[k] -= e->zg[i] * a->E[i][k];
      }
    }
    for (size_t k = 0; k < n * n; k++) e->Khat[k] += e->a1 * e->Ctot[k];
    /* Without deck wind forces the modes decouple: the solve is a division per
     * mode and the damping a product, O(n) instead of O(n^2). */
    e->diagonal = a == NULL;
    e->kdiag = malloc(n * sizeof *e->kdiag);
    e->cdiag = malloc(n * sizeof *e->cdiag);
    if (!e->kdiag || !e->cdiag) {
      wvbi_engine_free(e);
      return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    }
    for (size_t j = 0; j < n; j++) {
      e->kdiag[j] = e->Khat[j + j * n];
      e->cdiag[j] = e->Ctot[j + j * n];
    }
    lapack_int info = LAPACKE_dgetrf(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)n, e->Khat, (lapack_int)n, e->piv);
    if (info) {
      wvbi_engine_free(e);
      return wvbi_error_set(err, WVBI_ENUMERIC, "engine: singular bridge effective matrix (info %d)", (int)info);
    }
    if (!e->diagonal && (rc = coupled_products(e, err))) {
      wvbi_engine_free(e);
      return rc;
    }
    if ((rc = node_major_shapes(e, err))) {
      wvbi_engine_free(e);
      return rc;
    }
    e->rows_per = e->lateral ? 3 : 2;
    const size_t cols = e->cap * WVBI_VEHICLE_MAX_CONTACTS * e->rows_per;
    e->P = calloc(e->ld * cols, sizeof *e->P); /* rows below n stay zero */
    e->y = malloc(cols * sizeof *e->y);
    e->yc = malloc(cols * sizeof *e->yc);
    e->w = malloc(cols * sizeof *e->w);
    if (!e->P || !e->y || !e->yc || !e->w) {
      wvbi_engine_free(e);
      return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    }
  }
  *out = e;
  return WVBI_OK;
}

int wvbi_engine_init(wvbi_engine *e, double t0, const double *q0, const double *qd0) {
  e->t = t0;
  e->step = 0;
  const size_t n = e->nm;
  for (size_t j = 0; j < n; j++) {
    e->q[j] = q0 ? q0[j] : (e->cfg.aero ? e->cfg.aero->q_static[j] : 0.0);
    e->qd[j] = qd0 ? qd0[j] : 0.0;
  }
  /* Initial accelerations from the equation of motion without vehicles. */
  if (n) {
    for (size_t j = 0; j < n; j++) e->force[j] = 0.0;
    const wvbi_deck_aero *a = e->cfg.aero;
    for (size_t j = 0; j < n; j++) {
      const double w = 2 * M_PI * e->cfg.modes->freq_hz[j];
      double f = -w * w * e->q[j];
      for (size_t k = 0; k < n; k++) f -= e->Ctot[j + k * n] * e->qd[k];
      if (a) {
        f += a->Q_mean[j];
        for (size_t k = 0; k < n; k++) f += a->K_ae[j + k * n] * e->q[k];
        if (e->cfg.buffeting) f += e->cfg.buffeting[j * e->cfg.buffeting_steps + 0];
      }
      e->qdd[j] = f;
    }
    if (a)
      for (size_t i = 0; i < a->n_poles; i++) memset(e->z[i], 0, n * sizeof(double));
    /* a structure at rest: the aeroelastic states (filtered velocities) are zero */
  }
  for (size_t s = 0; s < e->cap; s++) e->veh[s].pub.active = 0;
  return WVBI_OK;
}

static int model_cache_get(wvbi_engine *e, const wvbi_vehicle_model *m, wvbi_error *err) {
  for (size_t i = 0; i < e->n_models; i++)
    if (e->models[i].model == m) return (int)i;
  if (e->n_models == MAX_MODELS)
    return wvbi_error_set(err, WVBI_EINPUT, "engine: more than %d vehicle models", MAX_MODELS);
  model_cache *c = &e->models[e->n_models];
  const size_t n = m->n_dof;
  c->model = m;
  c->n_st = 0;
  for (size_t k = 0; k < m->n_contacts; k++) {
    size_t st = 0;
    while (st < c->n_st && c->st_xi[st] != m->contact[k].xi) st++;
    if (st == c->n_st) c->st_xi[c->n_st++] = m->contact[k].xi;
    c->st_of[k] = (int)st;
  }
  /* Every contact state at once: 2^contacts Cholesky inversions of n x n
   * (16 of 12 x 12 for the truck), once per model and engine. a0 M keeps
   * each one positive definite, even with every wheel off the road. */
  for (unsigned st = 0; n && st < (1u << m->n_contacts); st++) {
    double *Ki = c->Kinv[st];
    for (size_t k = 0; k < n * n; k++) Ki[k] = m->K[k] + e->a0 * m->M[k] + e->a1 * m->C[k];
    for (size_t k = 0; k < m->n_contacts; k++) {
      const wvbi_contact_def *cd = &m->contact[k];
      if (!(st >> k & 1u)) continue;
      if (cd->dof_z >= 0) Ki[cd->dof_z + (size_t)cd->dof_z * n] -= cd->k_z + e->a1 * cd->c_z;
      if (cd->dof_y >= 0) Ki[cd->dof_y + (size_t)cd->dof_y * n] -= cd->k_y + e->a1 * cd->c_y;
    }
    lapack_int info = LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', (lapack_int)n, Ki, (lapack_int)n);
    if (!info) info = LAPACKE_dpotri(LAPACK_COL_MAJOR, 'L', (lapack_int)n, Ki, (lapack_int)n);
    if (info)
      return wvbi_error_set(err, WVBI_ENUMERIC, "vehicle %s: effective matrix not positive (wheels off %#x)", m->name,
                            st);
    for (size_t j = 0; j < n; j++)
      for (size_t i = 0; i < j; i++) Ki[i + j * n] = Ki[j + i * n];
  }
  return (int)e->n_models++;
}

/* Wind on the vehicle body at its position and the current time. */
static double vehicle_wind(const wvbi_engine *e, vslot *v, double t, double *f) {
  for (size_t i = 0; i < v->pub.model->n_dof; i++) f[i] = 0.0;
  double w[3] = {0.0, 0.0, 0.0}; /* no record: still air, the vehicle's own motion only */
  if (e->cfg.wind) wvbi_wind_sample_near(e->cfg.wind, v->pub.x, t, w, &v->wind_seg);
  return wvbi_vehicle_wind_load_near(v->pub.model, e->cfg.rho, w[0], w[1], v->pub.V, v->pub.dir, f, &v->aero_seg);
}

long wvbi_engine_add_vehicle(wvbi_engine *e, const wvbi_vehicle_model *m, long id, double lane_e, int dir, double x,
                             double V, wvbi_error *err) {
  size_t s = 0;
  while (s < e->cap && e->veh[s].pub.active) s++;
  if (s == e->cap) return wvbi_error_set(err, WVBI_EINPUT, "engine: more than %zu vehicles at once", e->cap);
  int cache = model_cache_get(e, m, err);
  if (cache < 0) return cache;
  vslot *v = &e->veh[s];
  memset(v, 0, sizeof *v);
  v->pub.model = m;
  v->pub.id = id;
  v->pub.dir = dir >= 0 ? 1 : -1;
  v->pub.e = lane_e;
  v->pub.x = x;
  v->pub.V = V;
  v->cache = cache;
  v->lc_time = -1.0;
  v->radius_index = (e->cfg.surface && e->cfg.surface->n_radii > 0) ? 0 : -1;
  for (size_t c = 0; c < m->n_contacts; c++) {
    v->line[c] = -1;
    if (e->cfg.surface && e->cfg.surface_spec) {
      v->line[c] = wvbi_pavement_spec_find_line(e->cfg.surface_spec, lane_e + m->contact[c].eta);
      if (v->line[c] < 0)
        return wvbi_error_set(err, WVBI_EINPUT,
                              "engine: the road surface has no wheel line at y = %+.3f m (vehicle %s)",
                              lane_e + m->contact[c].eta, m->name);
    }
    v->pub.Fz[c] = m->contact[c].static_load;
  }
  /* Static equilibrium under the wind at entry: K_v q = f_wind. */
  const size_t n = m->n_dof;
  if (n) {
    double K[WVBI_VEHICLE_MAX_DOF * WVBI_VEHICLE_MAX_DOF], f[WVBI_VEHICLE_MAX_DOF];
    v->pub.side_force = vehicle_wind(e, v, e->t, f);
    memcpy(K, m->K, n * n * sizeof *K);
    if (LAPACKE_dposv(LAPACK_COL_MAJOR, 'L', (lapack_int)n, 1, K, (lapack_int)n, f, (lapack_int)n) == 0)
      memcpy(v->pub.q, f, n * sizeof *f);
  }
  v->pub.active = 1;
  return (long)s;
}

void wvbi_engine_remove_vehicle(wvbi_engine *e, long slot) { e->veh[slot].pub.active = 0; }

void wvbi_engine_move_vehicle(wvbi_engine *e, long slot, double x, double V, double lane_e) {
  vslot *v = &e->veh[slot];
  v->pub.x = x;
  v->pub.V = V;
  if (lane_e == v->pub.e) return;
  /* Lane change (SUMO changes lanes in one step): the wheels cross to the new
   * lane's lines over lane_change_s, the road under them blended between the
   * old and the new lines, so that neither the contact eccentricity nor the
   * road elevation jumps. */
  v->e_from = v->pub.e;
  for (size_t c = 0; c < v->pub.model->n_contacts; c++) {
    v->line_from[c] = v->line[c];
    if (e->cfg.surface_spec) {
      long l = wvbi_pavement_spec_find_line(e->cfg.surface_spec, lane_e + v->pub.model->contact[c].eta);
      if (l >= 0) v->line[c] = l;
    }
  }
  v->pub.e = lane_e;
  v->lc_time = 0.0;
}

/* Weight of the new lane during a lane change: a cosine ramp from 0 to 1. */
static double lane_weight(const wvbi_engine *e, const vslot *v) {
  if (v->lc_time < 0 || v->lc_time >= e->cfg.lane_change_s) return 1.0;
  return 0.5 - 0.5 * cos(M_PI * v->lc_time / e->cfg.lane_change_s);
}

static double road_at(const wvbi_engine *e, const vslot *v, long line, double x, double *slope) {
  return wvbi_pavement_surface_elevation_slope(e->cfg.surface, (size_t)line, v->radius_index, x, slope);
}

/* The step's matrix-vector products (P^T x, P w, [Ctot | E] g, Khat^-1 f) in
 * wvbi's own loops instead of BLAS: every sum in an order fixed here, so the
 * step's results do not depend on which kernel a BLAS library picks for the
 * processor (OpenBLAS has one per family, each with its own order and FMA or
 * not), and 1.4-2.2 x faster than OpenBLAS's dgemv at 59 modes (fewer passes
 * over the output, no call overhead). The matrices are column-major with a
 * leading dimension ld, the modes rounded up to a multiple of 4 with zero
 * rows below, so that a column is a whole number of 4-double vectors.
 * GCC's vector types do each lane's operations as written (no FMA, no
 * reassociation): the AVX2 and the generic clones give the same bits. */
#if defined(__GNUC__)
typedef double v4d __attribute__((vector_size(4 * sizeof(double))));
#define V4_LOAD(v, p) memcpy(&(v), (p), sizeof(v4d))
#define V4_STORE(p, v) memcpy((p), &(v), sizeof(v4d))

/* y[r] (+)= s t[r] for the 4 nb rows from A and y on, t = A x = sum_k A[., k] x_k
 * summed in k order. nb is a constant in each call: the accumulators stay in
 * registers. */
static WVBI_INLINE void mv_n_rows(int nb, size_t ld, size_t m, const double *restrict A, const double *restrict x,
                                  double s, int add, double *restrict y) {
  v4d acc[8], a;
  for (int j = 0; j < nb; j++) {
    V4_LOAD(a, A + 4 * j);
    acc[j] = a * x[0];
  }
  for (size_t k = 1; k < m; k++) {
    const double *col = A + k * ld, xk = x[k];
    for (int j = 0; j < nb; j++) {
      V4_LOAD(a, col + 4 * j);
      acc[j] += a * xk;
    }
  }
  for (int j = 0; j < nb; j++) {
    v4d out = acc[j] * s;
    if (add) {
      V4_LOAD(a, y + 4 * j);
      out = a + out;
    }
    V4_STORE(y + 4 * j, out);
  }
}

/* t[c] = A[., c] . x for nc columns: lane l sums rows 4 i + l in i order, then
 * (l0 + l1) + (l2 + l3). */
static WVBI_INLINE void mv_t_cols(int nc, size_t ld, const double *restrict A, const double *restrict x,
                                  double *restrict t) {
  v4d acc[8], a, xv;
  V4_LOAD(xv, x);
  for (int c = 0; c < nc; c++) {
    V4_LOAD(a, A + (size_t)c * ld);
    acc[c] = a * xv;
  }
  for (size_t i = 4; i < ld; i += 4) {
    V4_LOAD(xv, x + i);
    for (int c = 0; c < nc; c++) {
      V4_LOAD(a, A + (size_t)c * ld + i);
      acc[c] += a * xv;
    }
  }
  for (int c = 0; c < nc; c++) t[c] = (acc[c][0] + acc[c][1]) + (acc[c][2] + acc[c][3]);
}
#else /* the same sums, lane by lane */
static WVBI_INLINE void mv_n_rows(int nb, size_t ld, size_t m, const double *restrict A, const double *restrict x,
                                  double s, int add, double *restrict y) {
  for (size_t r = 0; r < 4 * (size_t)nb; r++) {
    double t = A[r] * x[0];
    for (size_t k = 1; k < m; k++) t += A[r + k * ld] * x[k];
    y[r] = add ? y[r] + t * s : t * s;
  }
}
static WVBI_INLINE void mv_t_cols(int nc, size_t ld, const double *restrict A, const double *restrict x,
                                  double *restrict t) {
  for (int c = 0; c < nc; c++) {
    const double *a = A + (size_t)c * ld;
    double l[4];
    for (int k = 0; k < 4; k++) l[k] = a[k] * x[k];
    for (size_t i = 4; i < ld; i += 4)
      for (int k = 0; k < 4; k++) l[k] += a[i + k] * x[i + k];
    t[c] = (l[0] + l[1]) + (l[2] + l[3]);
  }
}
#endif

/* y = s A x (add: y + s A x), A ld x m (ld a multiple of 4, m >= 1); s = +-1 in
 * the engine, so s t is exact. Rows in blocks of 32 (8 vectors). */
WVBI_HOT static void mv_n(size_t ld, size_t m, const double *restrict A, const double *restrict x, double s, int add,
                          double *restrict y) {
  size_t r = 0;
  for (; ld - r >= 32; r += 32) mv_n_rows(8, ld, m, A + r, x, s, add, y + r);
  switch ((ld - r) / 4) {
  case 7: mv_n_rows(7, ld, m, A + r, x, s, add, y + r); break;
  case 6: mv_n_rows(6, ld, m, A + r, x, s, add, y + r); break;
  case 5: mv_n_rows(5, ld, m, A + r, x, s, add, y + r); break;
  case 4: mv_n_rows(4, ld, m, A + r, x, s, add, y + r); break;
  case 3: mv_n_rows(3, ld, m, A + r, x, s, add, y + r); break;
  case 2: mv_n_rows(2, ld, m, A + r, x, s, add, y + r); break;
  case 1: mv_n_rows(1, ld, m, A + r, x, s, add, y + r); break;
  default: break;
  }
}

/* t = A^T x, A ld x m, x of ld values (zeros below the modes). Columns in
 * blocks of 8. */
WVBI_HOT static void mv_t(size_t ld, size_t m, const double *restrict A, const double *restrict x, double *restrict t) {
  size_t c = 0;
  for (; c + 8 <= m; c += 8) mv_t_cols(8, ld, A + c * ld, x, t + c);
  for (; c < m; c++) mv_t_cols(1, ld, A + c * ld, x, t + c);
}

/* out = row0 + t (row1 - row0), row1 = row0 + n (node-major shapes: the two
 * nodes' rows are contiguous). */
static WVBI_INLINE void interp_row(const double *restrict r0, size_t n, double t, double *restrict out) {
  const double *r1 = r0 + n;
  for (size_t j = 0; j < n; j++) out[j] = r0[j] + t * (r1[j] - r0[j]);
}

/* Contact geometry of a vehicle at the new time: the shapes at its stations
 * on the deck (h, alpha, p as columns of P from e->ncol on) and the road
 * under each wheel. */
static WVBI_INLINE void contacts_prepare(wvbi_engine *e, vslot *v) {
  const wvbi_vehicle_model *m = v->pub.model;
  const model_cache *mc = &e->models[v->cache];
  const size_t n = e->nm;
  const double w = lane_weight(e, v);
  const double e_lane = w * v->pub.e + (1.0 - w) * v->e_from;
  const wvbi_modes *md = e->cfg.modes;
  for (size_t st = 0; st < mc->n_st; st++) {
    const double xs = v->pub.x + v->pub.dir * mc->st_xi[st];
    v->col[st] = -1;
    if (!(n && xs >= 0.0 && xs <= e->L)) continue;
    /* its previous segment or a neighbour first: vehicles move by much less than a segment per step */
    const size_t i = wvbi_core_find_segment_near(md->x, md->n_nodes, xs, v->seg[st]);
    v->seg[st] = i;
    const double t = (xs - md->x[i]) / (md->x[i + 1] - md->x[i]);
    double *col = e->P + e->ncol * e->ld;
    interp_row(e->sh + i * n, n, t, col);
    interp_row(e->sa + i * n, n, t, col + e->ld);
    if (e->lateral) interp_row(e->sp + i * n, n, t, col + 2 * e->ld);
    v->col[st] = (long)e->ncol;
    e->ncol += e->rows_per;
  }
  v->touches_deck = 0;
  for (size_t c = 0; c < m->n_contacts; c++) {
    const double xc = v->pub.x + v->pub.dir * m->contact[c].xi;
    v->ecc[c] = e_lane + m->contact[c].eta;
    v->on_deck[c] = v->col[mc->st_of[c]] >= 0;
    v->touches_deck |= v->on_deck[c];
    double r = 0.0, rd = 0.0;
    if (e->cfg.surface && v->line[c] >= 0) {
      double slope;
      r = road_at(e, v, v->line[c], xc, &slope);
      if (w < 1.0 && v->line_from[c] >= 0) {
        double s0;
        const double r0 = road_at(e, v, v->line_from[c], xc, &s0);
        r = w * r + (1.0 - w) * r0;
        slope = w * slope + (1.0 - w) * s0;
      }
      rd = slope * v->pub.dir * v->pub.V;
    }
    v->pub.road[c] = r;
    v->rdot[c] = rd;
  }
}

/* The vehicle's new displacements qn in contact state st given the contact
 * inputs: the effective system of that state (its inverse from the cache). */
static WVBI_INLINE void vehicle_state_solve(const wvbi_engine *e, const vslot *v, unsigned st, const double *uz,
                                            const double *uzd, const double *uy, const double *uyd, double *qn) {
  const wvbi_vehicle_model *m = v->pub.model;
  const size_t n = m->n_dof;
  double r[WVBI_VEHICLE_MAX_DOF];
  memcpy(r, v->rhs, n * sizeof *r);
  for (size_t c = 0; c < m->n_contacts; c++) {
    const wvbi_contact_def *cd = &m->contact[c];
    const int off = st >> c & 1u;
    if (cd->dof_z >= 0) r[cd->dof_z] += off ? -v->off_z[c] : cd->k_z * uz[c] + cd->c_z * uzd[c];
    if (cd->dof_y >= 0) r[cd->dof_y] += off ? -v->off_y[c] : cd->k_y * (uy[c] + v->y_patch[c]) + cd->c_y * uyd[c];
  }
  /* qn = Ki r by columns (each qn_i still summed over k in order) */
  const double *Ki = e->models[v->cache].Kinv[st];
  double s[WVBI_VEHICLE_MAX_DOF] = {0};
  for (size_t k = 0; k < n; k++)
    for (size_t i = 0; i < n; i++) s[i] += Ki[i + k * n] * r[k];
  memcpy(qn, s, n * sizeof *qn);
}

/* Newmark velocity of DOF d at the new time for the candidate qn. */
static WVBI_INLINE double new_velocity(const wvbi_engine *e, const vslot *v, int d, const double *qn) {
  return e->a1 * (qn[d] - v->pub.q[d]) - e->a4 * v->pub.qd[d] - e->a5 * v->pub.qdd[d];
}

/* Contact forces of the candidate qn in state v->cand, and the switches the
 * contact rule asks for: *lift, wheels on the road whose force is tensile;
 * *land, wheels off the road (not lifted during this step) whose free path
 * meets the road with a compressive spring-damper force. */
static WVBI_INLINE void contact_forces(const wvbi_engine *e, vslot *v, const double *uz, const double *uzd,
                                       const double *uy, const double *uyd, const double *qn, unsigned *lift,
                                       unsigned *land) {
  const wvbi_vehicle_model *m = v->pub.model;
  *lift = *land = 0;
  for (size_t c = 0; c < m->n_contacts; c++) {
    const wvbi_contact_def *cd = &m->contact[c];
    const unsigned bit = 1u << c;
    double fz = cd->static_load, fy = 0.0;
    if (cd->dof_z >= 0) {
      const int d = cd->dof_z;
      const double rate = uzd[c] - new_velocity(e, v, d, qn);
      fz += cd->k_z * (uz[c] - qn[d]) + cd->c_z * rate; /* = k_z (tyre deflection) + c_z (its rate) */
      if (v->cand & bit) {
        /* the tyre's deflection W/k_z + u_z - z_w > 0: the free wheel's path meets the road */
        const double defl = cd->static_load / cd->k_z + uz[c] - qn[d];
        if (!(v->frozen & bit) && defl > 0 && fz > 0) *land |= bit;
        fz = 0.0;
      } else if (fz < 0) {
        *lift |= bit;
      }
    }
    if (cd->dof_y >= 0 && !(v->cand & bit)) {
      const int d = cd->dof_y;
      fy = cd->k_y * (uy[c] + v->y_patch[c] - qn[d]) + cd->c_y * (uyd[c] - new_velocity(e, v, d, qn));
    }
    v->pub.Fz[c] = fz;
    v->pub.Fy[c] = fy;
  }
}

/* The projections of the bridge vector x on the stations' shapes, out =
 * P^T x (rows_per values per station), one matrix-vector product. */
static void stations_project(const wvbi_engine *e, const double *x, double *out) {
  if (e->ncol) mv_t(e->ld, e->ncol, e->P, x, out);
}

/* A contact's vertical and lateral motion from its station's projections:
 * (h + e alpha) . x and p . x. */
static WVBI_INLINE void contact_projection(const wvbi_engine *e, const vslot *v, size_t c, const double *y,
                                           double d[2]) {
  const double *ys = y + v->col[e->models[v->cache].st_of[c]];
  d[0] = ys[0] + v->ecc[c] * ys[1];
  d[1] = e->lateral ? ys[2] : 0.0;
}

/* Vehicle solve given the bridge state at the new time (its projections yq
 * on the stations, P^T qn); fills the vehicle's new state into qn (vehicle
 * fields are updated at the end of the step) and the contact forces,
 * resolving the contact state by the active-set rule. Returns 1 when the
 * contact state changed. */
WVBI_HOT static int vehicle_solve(wvbi_engine *e, vslot *v, const double *yq, double *qn) {
  const wvbi_vehicle_model *m = v->pub.model;
  double uz[WVBI_VEHICLE_MAX_CONTACTS], uzd[WVBI_VEHICLE_MAX_CONTACTS];
  double uy[WVBI_VEHICLE_MAX_CONTACTS], uyd[WVBI_VEHICLE_MAX_CONTACTS];
  for (size_t c = 0; c < m->n_contacts; c++) {
    uz[c] = v->pub.road[c];
    uzd[c] = v->rdot[c];
    uy[c] = uyd[c] = 0.0;
    if (v->on_deck[c]) {
      /* displacements phi . q; velocities phi . q' = a1 phi . q - phi . u_c,
       * linear in q (Newmark), phi . u_c made once per step */
      double d[2];
      contact_projection(e, v, c, yq, d);
      uz[c] += d[0];
      uzd[c] += e->a1 * d[0] - v->uc_v[c];
      uy[c] = d[1];
      uyd[c] = e->a1 * d[1] - v->uc_l[c];
    }
    v->uy[c] = uy[c];
  }
  /* Active set: a wheel that lifts is frozen off the road for the rest of the
   * step, so a wheel switches at most twice (land, lift) per step and the loop
   * ends after at most 2 n_contacts + 1 solves; the bound is a safeguard. */
  int switched = 0;
  for (size_t pass = 0;; pass++) {
    vehicle_state_solve(e, v, v->cand, uz, uzd, uy, uyd, qn);
    unsigned lift, land;
    contact_forces(e, v, uz, uzd, uy, uyd, qn, &lift, &land);
    if (!(lift | land) || pass == 2 * WVBI_VEHICLE_MAX_CONTACTS) break;
    v->cand = (v->cand | lift) & ~land;
    v->frozen |= lift;
    switched = 1;
  }
  return switched;
}

/* The road under a vehicle's wheels and the wind record where it is, at t1,
 * asked of memory ahead of their use: a step works through megabytes (the
 * shapes, P, every vehicle's state), so the lines a vehicle read at the last
 * step are gone from the caches, and each lookup waited for memory (perf:
 * 60 % of the road lookup's samples on its first load, 13 % of a peak
 * hour's dynamics). */
static WVBI_INLINE void vehicle_prefetch(const wvbi_engine *e, const vslot *v, double t1) {
  const wvbi_vehicle_model *m = v->pub.model;
  if (e->cfg.surface)
    for (size_t c = 0; c < m->n_contacts; c++) {
      const double xc = v->pub.x + v->pub.dir * m->contact[c].xi;
      if (v->line[c] >= 0) wvbi_pavement_surface_prefetch(e->cfg.surface, (size_t)v->line[c], v->radius_index, xc);
      if (v->lc_time >= 0 && v->line_from[c] >= 0)
        wvbi_pavement_surface_prefetch(e->cfg.surface, (size_t)v->line_from[c], v->radius_index, xc);
    }
  if (e->cfg.wind) wvbi_wind_prefetch(e->cfg.wind, v->wind_seg, t1);
}

/* Prefetches run this many vehicles ahead of the one worked on (about 1 us). */
#define PREFETCH_AHEAD 4

/* The prefetch of the first active slot from pf on; returns the slot after it. */
static WVBI_INLINE size_t prefetch_next(const wvbi_engine *e, size_t pf, double t1) {
  while (pf < e->cap && !e->veh[pf].pub.active) pf++;
  if (pf < e->cap) vehicle_prefetch(e, &e->veh[pf++], t1);
  return pf;
}

/* Stage 1 (traffic already synced): contact geometry and the vehicles'
 * right-hand sides at t1. */
WVBI_HOT static void vehicles_rhs(wvbi_engine *e, double t1) {
  e->ncol = 0;
  size_t pf = 0; /* the next slot to prefetch */
  for (int k = 0; k < PREFETCH_AHEAD; k++) pf = prefetch_next(e, pf, t1);
  for (size_t s = 0; s < e->cap; s++) {
    vslot *v = &e->veh[s];
    if (!v->pub.active) continue;
    pf = prefetch_next(e, pf, t1);
    contacts_prepare(e, v);
    const wvbi_vehicle_model *m = v->pub.model;
    const size_t nv = m->n_dof;
    v->pub.side_force = vehicle_wind(e, v, t1, v->rhs);
    double um[WVBI_VEHICLE_MAX_DOF], uc[WVBI_VEHICLE_MAX_DOF];
    for (size_t k = 0; k < nv; k++) {
      um[k] = e->a0 * v->pub.q[k] + e->a2 * v->pub.qd[k] + e->a3 * v->pub.qdd[k];
      uc[k] = e->a1 * v->pub.q[k] + e->a4 * v->pub.qd[k] + e->a5 * v->pub.qdd[k];
    }
    /* M u_m + C u_c by columns (each row still summed over k in order) */
    double acc[WVBI_VEHICLE_MAX_DOF] = {0};
    for (size_t k = 0; k < nv; k++)
      for (size_t i = 0; i < nv; i++) acc[i] += m->M[i + k * nv] * um[k] + m->C[i + k * nv] * uc[k];
    for (size_t i = 0; i < nv; i++) v->rhs[i] += acc[i];
    /* Off the road a tyre's damper leaves C u_c and its static load W is no
     * longer balanced (DOFs are measured from static equilibrium). */
    for (size_t c = 0; c < m->n_contacts; c++) {
      const wvbi_contact_def *cd = &m->contact[c];
      v->off_z[c] = cd->dof_z >= 0 ? cd->c_z * uc[cd->dof_z] + cd->static_load : 0.0;
      v->off_y[c] = cd->dof_y >= 0 ? cd->c_y * uc[cd->dof_y] : 0.0;
    }
    v->cand = v->pub.lifted; /* the step starts from the state at its beginning */
    v->frozen = 0;
  }
}

/* Stage 2: the bridge's right-hand side without the contact forces (deck
 * wind: mean, buffeting, self-excited states), and the predictor. */
WVBI_HOT static void bridge_rhs(wvbi_engine *e) {
  const size_t n = e->nm;
  const wvbi_deck_aero *a = e->cfg.aero;
  const size_t ib = e->cfg.buffeting_steps ? (size_t)((e->step + 1) % (long)e->cfg.buffeting_steps) : 0;
  /* u_c = a1 q + a4 q' + a5 q'': the new velocity is a1 q+ - u_c */
  double *uc = e->uc;
  for (size_t k = 0; k < n; k++) uc[k] = e->a1 * e->q[k] + e->a4 * e->qd[k] + e->a5 * e->qdd[k];
  if (!e->diagonal) memcpy(e->gw, uc, n * sizeof *uc);
  for (size_t j = 0; j < n; j++) {
    double f = e->a0 * e->q[j] + e->a2 * e->qd[j] + e->a3 * e->qdd[j];
    if (e->diagonal) f += e->cdiag[j] * uc[j];
    if (a) {
      f += a->Q_mean[j];
      if (e->cfg.buffeting) f += e->cfg.buffeting[j * e->cfg.buffeting_steps + ib];
    }
    e->rhs[j] = f;
    e->qn[j] = e->q[j] + e->cfg.dt * e->qd[j] + 0.5 * e->cfg.dt * e->cfg.dt * e->qdd[j]; /* predictor */
  }
  if (!e->diagonal) {
    /* Ctot u_c + sum_i E_i (zb_i z_i - zg_i q): one product over [Ctot | E_1 .. E_p] */
    for (size_t i = 0; a && i < a->n_poles; i++)
      for (size_t k = 0; k < n; k++) e->gw[(1 + i) * n + k] = e->zb[i] * e->z[i][k] - e->zg[i] * e->q[k];
    const size_t cols = n * (1 + (a ? a->n_poles : 0));
    mv_n(e->ld, cols, e->G, e->gw, 1.0, 1, e->rhs);
  }
}

/* The contacts' forces on the modes, f -= P w: per station w = (sum F_z,
 * sum F_z e, sum F_y) over its wheels, as F_z (h + e alpha) + F_y p summed. */
static void stations_load(wvbi_engine *e, double *f) {
  if (!e->ncol) return;
  memset(e->w, 0, e->ncol * sizeof *e->w);
  for (size_t s = 0; s < e->cap; s++) {
    const vslot *v = &e->veh[s];
    if (!v->pub.active || !v->touches_deck) continue;
    for (size_t c = 0; c < v->pub.model->n_contacts; c++) {
      if (!v->on_deck[c]) continue;
      double *ws = e->w + v->col[e->models[v->cache].st_of[c]];
      ws[0] += v->pub.Fz[c];
      ws[1] += v->pub.Fz[c] * v->ecc[c];
      if (e->lateral) ws[2] += v->pub.Fy[c];
    }
  }
  mv_n(e->ld, e->ncol, e->P, e->w, -1.0, 1, f);
}

/* Stage 3: the partitioned iteration, vehicles on the deck given the bridge,
 * then the bridge given their contact forces. An iteration in which a wheel
 * on the deck changed its contact state is never the last (up to max_iter):
 * the bridge then sees forces of the final contact state. Returns the
 * iterations, or a negative status when the solution diverged. */
static int couple(wvbi_engine *e, double t1, wvbi_error *err) {
  const size_t n = e->nm;
  int it = 0;
  double dq_prev = 0.0;
  /* Every 50 steps at least three iterations refresh the contraction estimate. */
  const int refresh = e->step % 50 == 0;
  e->settled = 0;
  if (!n) return 1;
  stations_project(e, e->uc, e->yc);
  for (size_t s = 0; s < e->cap; s++) {
    vslot *v = &e->veh[s];
    if (!v->pub.active || !v->touches_deck) continue;
    for (size_t c = 0; c < v->pub.model->n_contacts; c++) {
      double d[2] = {0.0, 0.0};
      if (v->on_deck[c]) contact_projection(e, v, c, e->yc, d);
      v->uc_v[c] = d[0];
      v->uc_l[c] = d[1];
    }
  }
  for (;;) {
    it++;
    /* Only vehicles touching the deck take part in the iteration; the others
     * (on the platforms) are solved once in the final pass. */
    int switched = 0;
    stations_project(e, e->qn, e->y);
    for (size_t s = 0; s < e->cap; s++)
      if (e->veh[s].pub.active && e->veh[s].touches_deck) switched |= vehicle_solve(e, &e->veh[s], e->y, e->veh[s].qn);
    memcpy(e->force, e->rhs, e->ld * sizeof *e->force);
    stations_load(e, e->force);
    memcpy(e->qprev_iter, e->qn, n * sizeof *e->qn);
    if (e->diagonal)
      for (size_t j = 0; j < n; j++) e->qn[j] = e->force[j] / e->kdiag[j];
    else
      mv_n(e->ld, n, e->Kinv, e->force, 1.0, 0, e->qn);
    /* the largest change and value by comparisons (fmax is a call here);
     * their sum carries a NaN or inf, which the comparisons would skip */
    double dq = 0.0, qmax = 1e-300, sum = 0.0;
    for (size_t j = 0; j < n; j++) {
      const double d = fabs(e->qn[j] - e->qprev_iter[j]), a = fabs(e->qn[j]);
      dq = d > dq ? d : dq;
      qmax = a > qmax ? a : qmax;
      sum += d + a;
    }
    if (!isfinite(sum)) return wvbi_error_set(err, WVBI_ENUMERIC, "engine: the solution diverged at t = %g s", t1);
    /* Stop when the change, or the a-posteriori error estimate of a
     * contraction with factor rho, rho/(1 - rho) dq, is below tol. */
    if (switched && it < e->cfg.max_iter) {
      dq_prev = 0.0; /* a change of dq made by a switch is no measure of the contraction */
      continue;
    }
    /* rho from the third iteration on: the first contracts the error of the
     * initial guess in the directions the contacts do not see as well, so
     * dq_2 / dq_1 underestimates the contraction of what remains; changes
     * near round-off measure nothing */
    if (!switched && it >= 3 && dq_prev > 0 && dq > 1e-13 * qmax) e->rho = fmax(e->rho_floor, dq / dq_prev);
    /* What tol bounds: the error of the bridge state, |q - q*|_inf <=
     * rho/(1 - rho) |dq|_inf for a contraction with factor rho, relative to
     * |q|_inf (docs/model.md, "Coupled system (Eq. 5) and time integration"). rho unknown counts as 0.5
     * (the estimate is then dq itself); a measured rho >= 1 gives no bound. */
    const double est = e->rho < 1.0 ? dq * e->rho / (1.0 - e->rho) : INFINITY;
    /* The vehicles of this iteration were solved against the bridge state
     * before it; when that differs from the new one by at most tol |q|, they
     * stand (the final pass does not solve them again) */
    e->settled = dq <= e->cfg.tol * qmax;
    if (est <= e->cfg.tol * qmax && !(refresh && it < 3 && dq > e->cfg.tol * qmax)) break;
    if (it >= e->cfg.max_iter) {
      /* stopped without meeting tol: counted, and reported in the manifest */
      e->n_unconverged++;
      e->worst_unconverged = fmax(e->worst_unconverged, est / qmax);
      break;
    }
    dq_prev = dq;
  }
  return it;
}

/* Stage 4: the final vehicle pass with the converged bridge, the Newmark
 * updates of vehicles and bridge, and what the observers read. The vehicles
 * on the deck keep their last iteration's solve when it settled (the bridge
 * state it saw is within tol |q| of the final one, and the bridge carries
 * exactly those contact forces); the others, and all after an iteration that
 * did not settle, are solved with the final bridge state. */
WVBI_HOT static void finish(wvbi_engine *e, double t1) {
  const size_t n = e->nm;
  const wvbi_deck_aero *a = e->cfg.aero;
  if (!e->settled) stations_project(e, e->qn, e->y);
  for (size_t s = 0; s < e->cap; s++) {
    vslot *v = &e->veh[s];
    if (!v->pub.active) continue;
    double *qv_new = v->qn;
    if (!(e->settled && v->touches_deck)) vehicle_solve(e, v, e->y, qv_new);
    const wvbi_vehicle_model *m = v->pub.model;
    for (size_t i = 0; i < m->n_dof; i++) {
      const double acc = e->a0 * (qv_new[i] - v->pub.q[i]) - e->a2 * v->pub.qd[i] - e->a3 * v->pub.qdd[i];
      v->pub.qd[i] += e->cfg.dt * ((1.0 - e->cfg.gamma) * v->pub.qdd[i] + e->cfg.gamma * acc);
      v->pub.qdd[i] = acc;
      v->pub.q[i] = qv_new[i];
    }
    v->pub.lifted = v->cand;
    if (v->cand) v->pub.lost_contact = 1;
    /* A wheel off the road lands on a new patch under where it is: its lateral
     * tyre spring starts unstretched at the landing step's start, so a landing
     * stores no lateral spring energy the wheel did not bring. */
    for (size_t c = 0; c < m->n_contacts; c++)
      if ((v->cand >> c & 1u) && m->contact[c].dof_y >= 0) v->y_patch[c] = qv_new[m->contact[c].dof_y] - v->uy[c];
    if (v->lc_time >= 0) v->lc_time += e->cfg.dt;
    /* observers: centroid and driver's seat (L_c ahead, b_d on the vehicle's right) */
    const double ay = m->dof_y >= 0 ? v->pub.qdd[m->dof_y] : 0.0, az = m->dof_z >= 0 ? v->pub.qdd[m->dof_z] : 0.0;
    const double ar = m->dof_roll >= 0 ? v->pub.qdd[m->dof_roll] : 0.0,
                 ap = m->dof_pitch >= 0 ? v->pub.qdd[m->dof_pitch] : 0.0;
    v->pub.a_centroid[0] = ay;
    v->pub.a_centroid[1] = az;
    v->pub.a_driver[0] = ay;
    v->pub.a_driver[1] = az + m->driver_ahead * ap + (-v->pub.dir * m->driver_across) * ar;
  }
  for (size_t j = 0; j < n; j++) {
    const double acc = e->a0 * (e->qn[j] - e->q[j]) - e->a2 * e->qd[j] - e->a3 * e->qdd[j];
    e->qd[j] += e->cfg.dt * ((1.0 - e->cfg.gamma) * e->qdd[j] + e->cfg.gamma * acc);
    e->qdd[j] = acc;
  }
  if (a)
    for (size_t i = 0; i < a->n_poles; i++)
      for (size_t k = 0; k < n; k++) e->z[i][k] = e->zb[i] * e->z[i][k] + e->zg[i] * (e->qn[k] - e->q[k]);
  memcpy(e->q, e->qn, n * sizeof *e->q);
  e->t = t1;
  e->step++;
}

/* A non-finite vehicle state stops the analysis: no result may hold NaN or
 * inf, and the likely cause is a parameter out of range. */
WVBI_HOT static int check_finite(const wvbi_engine *e, double t1, wvbi_error *err) {
  for (size_t s = 0; s < e->cap; s++) {
    const wvbi_engine_vehicle *v = &e->veh[s].pub;
    if (!v->active) continue;
    /* A finite sum of the state's magnitudes and an acceleration bound met
     * by every DOF is the common case, in one pass: a NaN or inf carries
     * into the sum. Otherwise the checks below, value by value, find what
     * to report. */
    double sum = fabs(v->x) + fabs(v->V), amax = 0.0;
    for (size_t i = 0; i < v->model->n_dof; i++) {
      const double a = fabs(v->qdd[i]);
      sum += fabs(v->q[i]) + fabs(v->qd[i]) + a;
      amax = a > amax ? a : amax;
    }
    for (size_t c = 0; c < v->model->n_contacts; c++) sum += fabs(v->Fz[c]) + fabs(v->Fy[c]);
    if (isfinite(sum) && amax <= 1e4) continue;
    int ok = isfinite(v->x) && isfinite(v->V);
    for (size_t i = 0; ok && i < v->model->n_dof; i++)
      ok = isfinite(v->q[i]) && isfinite(v->qd[i]) && isfinite(v->qdd[i]);
    for (size_t c = 0; ok && c < v->model->n_contacts; c++) ok = isfinite(v->Fz[c]) && isfinite(v->Fy[c]);
    /* beyond 1000 g (m/s^2, or rad/s^2 for rotations) no vehicle is physical,
     * and the comfort assessment's squares would overflow */
    for (size_t i = 0; ok && i < v->model->n_dof; i++)
      if (!(fabs(v->qdd[i]) <= 1e4))
        return wvbi_error_set(
            err, WVBI_ENUMERIC,
            "engine: vehicle %ld (model %s) accelerates at %.3g m/s^2 (DOF %zu) at t = %.3f s, x = %.1f m, "
            "beyond 1000 g: the bridge's modes (shapes, frequencies) or the vehicle's parameters are likely "
            "out of range",
            v->id, v->model->name, v->qdd[i], i, t1, v->x);
    if (!ok)
      return wvbi_error_set(
          err, WVBI_ENUMERIC,
          "engine: vehicle %ld (model %s) has a non-finite state at t = %.3f s, x = %.1f m: a parameter "
          "of its vehicle file is likely out of range (masses, inertias, stiffnesses, dampings)",
          v->id, v->model->name, t1, v->x);
  }
  return WVBI_OK;
}

/* A deck that accelerates beyond WVBI_ENGINE_MAX_DECK_ACC (m/s^2 laterally
 * or vertically at a node, or that over 10 m in torsion) stops the analysis:
 * no bridge does, and what follows is an unstable model (modes, time step),
 * not results. The bound sum_j max|phi_j| |q''_j| is the common case; only
 * past it are the nodes' accelerations computed. */
WVBI_HOT static int check_deck(const wvbi_engine *e, double t1, wvbi_error *err) {
  const size_t n = e->nm;
  double b[3] = {0.0, 0.0, 0.0};
  for (size_t j = 0; j < n; j++) {
    const double a = fabs(e->qdd[j]);
    b[0] += e->amp[3 * j] * a;
    b[1] += e->amp[3 * j + 1] * a;
    b[2] += e->amp[3 * j + 2] * a;
  }
  const double lim = WVBI_ENGINE_MAX_DECK_ACC, lim_a = lim / 10.0;
  if (b[0] <= lim && b[1] <= lim && b[2] <= lim_a) return WVBI_OK;
  const wvbi_modes *m = e->cfg.modes;
  static const char *const what[3] = {"laterally", "vertically", "in torsion"};
  for (size_t i = 0; i < m->n_nodes; i++)
    for (int c = 0; c < 3; c++) {
      double acc = 0.0;
      for (size_t j = 0; j < n; j++) acc += m->phi[(j * m->n_nodes + i) * 3 + (size_t)c] * e->qdd[j];
      if (fabs(acc) <= (c == 2 ? lim_a : lim)) continue;
      return wvbi_error_set(err, WVBI_ENUMERIC,
                            "engine: the deck accelerates %s at %.4g %s at x = %.1f m, t = %.3f s (at most %g m/s^2, "
                            "%g rad/s^2 in torsion, for any bridge): the model is unstable (its modes, damping or time "
                            "step), not a result",
                            what[c], acc, c == 2 ? "rad/s^2" : "m/s^2", m->x[i], t1, lim, lim_a);
    }
  return WVBI_OK;
}

int wvbi_engine_step(wvbi_engine *e, wvbi_error *err) {
  const double t1 = e->t + e->cfg.dt;
  vehicles_rhs(e, t1);
  if (e->nm) bridge_rhs(e);
  const int it = couple(e, t1, err);
  if (it < 0) return it;
  e->last_iter = it;
  finish(e, t1);
  const int rc = e->nm ? check_deck(e, t1, err) : WVBI_OK;
  return rc ? rc : check_finite(e, t1, err);
}
