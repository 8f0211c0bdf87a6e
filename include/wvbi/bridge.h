/* wvbi bridge: the modal model of the deck (paper Stage 1, Fig. 1a) and its
 * cross-section. Mode shapes are mass-normalised, sampled at deck nodes for
 * lateral p, vertical h and torsion alpha, and evaluated at any x by linear
 * interpolation between nodes. x runs from abutment A1 (x = 0) to A2. */
#ifndef WVBI_BRIDGE_H
#define WVBI_BRIDGE_H

#include <stddef.h>

#include "wvbi/core.h"

typedef enum wvbi_mode_kind {
  WVBI_MODE_VERTICAL = 0,
  WVBI_MODE_LATERAL,
  WVBI_MODE_TORSIONAL,
  WVBI_MODE_COUPLED
} wvbi_mode_kind;

WVBI_API const char *wvbi_bridge_mode_kind_str(wvbi_mode_kind kind);

typedef struct wvbi_modes {
  size_t n_nodes;       /* Deck nodes. */
  double *x;            /* Node positions [m], strictly increasing. */
  size_t n_modes;       /* Modes kept. */
  double *freq_hz;      /* Natural frequencies [Hz], ascending. */
  double *damping;      /* Modal damping ratios [-]. */
  wvbi_mode_kind *kind; /* Dominant motion of each mode. */
  double *phi;          /* Shapes: phi[(j*n_nodes + i)*3 + c], c = 0 p, 1 h, 2 alpha
                           [m/sqrt(kg), rad/sqrt(kg m^2)]: mass-normalised. */
} wvbi_modes;

WVBI_API wvbi_modes *wvbi_bridge_modes_alloc(size_t n_nodes, size_t n_modes);
WVBI_API void wvbi_bridge_modes_free(wvbi_modes *m);

/* Mode shapes at x (deck only): out_p/out_h/out_a[j] for every mode j.
 * Returns 1 on the deck, 0 off it (then all zeros: approach platforms are rigid ground). */
WVBI_API int wvbi_bridge_modes_shape_at(const wvbi_modes *m, double x, double *out_p, double *out_h, double *out_a);

/* Keeps only the modes listed (1-based numbers, any order, no repeats). */
WVBI_API int wvbi_bridge_modes_select(wvbi_modes *m, const size_t *numbers, size_t n, wvbi_error *err);
/* Keeps the modes with frequency <= fmax_hz. */
WVBI_API void wvbi_bridge_modes_cutoff(wvbi_modes *m, double fmax_hz);
/* How independent the shapes are on the nodes: the condition number of
 * their Gram matrix with each shape scaled to unit norm (1: orthogonal,
 * inf: dependent), and the two modes (0-based) whose shapes are most alike
 * with the cosine of their angle. A shape with no motion at the nodes is
 * an error (bad input). */
WVBI_API int wvbi_bridge_modes_independent(const wvbi_modes *m, double *condition, size_t *alike_j, size_t *alike_k,
                                           double *cosine, wvbi_error *err);
/* The largest condition number wvbi accepts (docs/model.md, "Bridge modal model (Stage 1)"): 10^4
 * times that of the shipped CalculiX model's 80 modes on its deck nodes
 * (1.1e6; the built-in decks' are 1.0-1.03). */
#define WVBI_MODES_MAX_CONDITION 1e10
/* Below this a mode is a mechanism's (a rigid motion the supports allow):
 * no bridge has a period of 1000 s. */
#define WVBI_MODES_MIN_HZ 1e-3

/* Classifies a mode from the share of its kinetic energy in each motion:
 * the share above 0.8 names it, otherwise it is coupled. */
WVBI_API wvbi_mode_kind wvbi_bridge_modes_classify(double share_p, double share_h, double share_a);

/* ---- Import / export (docs/formats.md) ---------------------------------- */

/* frequencies.csv: mode,frequency_hz[,damping_ratio[,kind]]
 * shapes.csv:      x_m,p_1,h_1,alpha_1,p_2,h_2,alpha_2,...
 * A missing damping column takes default_damping. Every shape value must be
 * below WVBI_BRIDGE_MAX_SHAPE in magnitude and no mode zero at every node.
 * ASSUMPTION (plausibility bound): a mass-normalised value of 1 m/sqrt(kg)
 * (or rad/sqrt(kg m2)) is the mode of a deck of about 1 kg; real decks give
 * 1e-3 and less, a shape normalised to a unit maximum gives 1. */
#define WVBI_BRIDGE_MAX_SHAPE 1.0
WVBI_API int wvbi_bridge_modes_import(const char *freq_csv, const char *shapes_csv, double default_damping,
                                      wvbi_modes **out, wvbi_error *err);
WVBI_API int wvbi_bridge_modes_export(const wvbi_modes *m, const char *freq_csv, const char *shapes_csv,
                                      wvbi_error *err);

/* ---- Built-in finite-element deck generator ----------------------------- */

typedef enum wvbi_restraint_type {
  WVBI_RESTRAINT_FREE = 0,
  WVBI_RESTRAINT_FIXED,
  WVBI_RESTRAINT_SPRING
} wvbi_restraint_type;

typedef struct wvbi_restraint {
  wvbi_restraint_type type;
  double k; /* Spring stiffness [N/m or N m/rad] when type is SPRING. */
} wvbi_restraint;

/* Restrained directions of a support, in wvbi_fe_dof order. */
enum wvbi_fe_dof {
  WVBI_DOF_P = 0, /* lateral displacement */
  WVBI_DOF_RZ,    /* lateral bending slope dp/dx */
  WVBI_DOF_H,     /* vertical displacement */
  WVBI_DOF_RY,    /* vertical bending slope dh/dx */
  WVBI_DOF_ALPHA, /* torsion */
  WVBI_FE_NDOF
};

typedef struct wvbi_support {
  char name[16];
  double x;                         /* Position from A1 [m]. */
  wvbi_restraint dof[WVBI_FE_NDOF]; /* Per-direction restraint. Default free. */
} wvbi_support;

/* A fan of stays in a central plane (no torsional stiffness), anchored every
 * `spacing` in [from, to]. Each stay is a vertical spring at its anchorage:
 * k = EA sin^2(theta) / L_c with L_c and theta from the anchorage to the
 * tower top (tower_x, tower_height above the deck); or k_vertical when ea = 0. */
typedef struct wvbi_cable_set {
  double from, to;     /* Anchorage range along the deck [m]. */
  double spacing;      /* Anchorage spacing [m]. */
  double k_vertical;   /* Vertical stiffness of one stay [N/m] when ea = 0. */
  double ea;           /* Axial stiffness of one stay [N] (0: use k_vertical). */
  double tower_x;      /* Tower position along the deck [m]. */
  double tower_height; /* Height of the stay anchorage on the tower above the deck [m]. */
} wvbi_cable_set;

/* Vertical stiffness [N/m] of the stay of set `cs` anchored at x. */
WVBI_API double wvbi_bridge_cable_stiffness(const wvbi_cable_set *cs, double x);

typedef struct wvbi_fe_deck {
  double length;         /* Deck length A1-A2 [m]. */
  double element_length; /* Target element length [m]. Default: 10. */
  double mass;           /* Mass per length [kg/m]. */
  double mass_moment;    /* Torsional mass moment of inertia per length [kg m^2/m]. */
  double ei_vertical;    /* Vertical bending stiffness [N m^2]. */
  double ei_lateral;     /* Lateral bending stiffness [N m^2]. */
  double gj;             /* Torsional stiffness [N m^2]. */
  size_t n_supports;
  wvbi_support *supports;
  size_t n_cables;
  wvbi_cable_set *cables;
} wvbi_fe_deck;

/* Builds the beam-line model (Hermitian bending elements in two planes, linear
 * torsion elements, consistent mass), applies supports and stays, and solves
 * K phi = w^2 M phi (LAPACK dsygvx) for the modes with f <= fmax_hz.
 * Every mode gets the damping ratio `damping`. */
WVBI_API int wvbi_bridge_fe_solve(const wvbi_fe_deck *deck, double fmax_hz, double damping, wvbi_modes **out,
                                  wvbi_error *err);

/* Parameters of the built-in `queensferry-like` deck (docs/model.md).
 * Returns static storage describing the supports and stays: do not free. */
WVBI_API const wvbi_fe_deck *wvbi_bridge_queensferry(void);

/* ==== CalculiX (ccx) eigen output: src/bridge/ccx.c ======================= *
 * Modes of a ccx *FREQUENCY step (docs/formats.md, "CalculiX"): frequencies
 * from the eigenvalue table of the .dat; shapes from the .dat (*NODE PRINT,
 * NSET=<deck set>, U) or from an ASCII .frd (*NODE FILE, NSET=<deck set>,
 * OUTPUT=2D, U) of the same run; node coordinates and the deck set from the
 * .inp. The deck set holds, at every deck station (one x), the spine node
 * (shear centre) and two rigid-link end nodes on either side of it: p and h
 * are the spine node's lateral and vertical displacements, alpha =
 * (h_left - h_right)/(y_left - y_right) (left: +y), so no beam-node rotation
 * is used (ccx expands beams into solids). ccx mass-normalises eigenvectors
 * (phi^T M phi = 1): the shapes are taken as written, in SI units. */

typedef struct wvbi_bridge_ccx_spec {
  const char *inp;         /* Model: *NODE coordinates and *NSET of deck_set (*INCLUDE followed). Required. */
  const char *dat;         /* Eigenvalue table; the shapes too when frd is NULL. Required. */
  const char *frd;         /* ASCII .frd of the same run for the shapes, or NULL. Default: NULL. */
  const char *deck_set;    /* Deck node set (case-insensitive). Default: "DECK". */
  const char *axes;        /* wvbi x,y,z as signed ccx axes, right-handed, e.g. "z,-x,y". Default: "x,y,z". */
  double x_a1;             /* Coordinate of abutment A1 along wvbi x [m]. Default: 0. */
  double fmax_hz;          /* Keep modes with f <= fmax_hz; 0 keeps all. Default: 0. */
  double damping;          /* Damping ratio of every mode. Default: 0.005 (paper §3). */
  double deck_mass;        /* Deck mass per length [kg/m] (kinetic-energy shares). Required (> 0). */
  double deck_mass_moment; /* Deck torsional mass moment per length [kg m^2/m]. Required (> 0). */
  double min_deck_share;   /* Drop modes whose deck kinetic-energy share is below (tower and pier
                              modes). Default: 0 (keep all). */
} wvbi_bridge_ccx_spec;

/* Sets the defaults above (pointers NULL except deck_set and axes). */
WVBI_API void wvbi_bridge_ccx_spec_init(wvbi_bridge_ccx_spec *spec);

/* Reads the modes: x from A1, strictly increasing; kind from the kinetic-energy
 * shares m*int(p^2), m*int(h^2), I_m*int(alpha^2) (wvbi_bridge_modes_classify). On
 * error *out is NULL and err names the file, the line and what was expected. */
WVBI_API int wvbi_bridge_ccx_import(const wvbi_bridge_ccx_spec *spec, wvbi_modes **out, wvbi_error *err);

/* Share of mode j's (unit) modal kinetic energy in the deck:
 * int(m (p^2 + h^2) + I_m alpha^2) dx, trapezoidal rule over the nodes. */
WVBI_API double wvbi_bridge_ccx_deck_share(const wvbi_modes *m, size_t j, double deck_mass, double deck_mass_moment);

/* Runs ccx on inp, unless that model was solved before: in cache/ccx/<hash
 * of the .inp's bytes and of the ccx program's bytes>/, the .dat at *dat (caller
 * frees). The .inp must be self-contained (no *INCLUDE) and hold its
 * *FREQUENCY step and *NODE PRINT of the deck set. */
WVBI_API int wvbi_bridge_ccx_run(const char *inp, const char *cache, char **dat, wvbi_error *err);

/* ==== end of CalculiX section ============================================= */

#endif
