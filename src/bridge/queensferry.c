/* The built-in `queensferry-like` deck (docs/model.md, "The `queensferry-like` deck").
 * Geometry after the reference paper §3 and Fig. 2 (2643 m continuous deck,
 * two 650 m main spans, towers T1-T2-T3, piers P1-P10, cable-stayed region
 * P7-P10); span lengths of the approaches and every section property are
 * assumptions calibrated so that the first vertical, first lateral, second
 * vertical and first torsional frequencies match the paper's Table 1
 * (0.15, 0.18, 0.25, 0.40 Hz). */
#include <string.h>

#include "wvbi/bridge.h"

#define F                                                                                                              \
  { WVBI_RESTRAINT_FREE, 0.0 }
#define X                                                                                                              \
  { WVBI_RESTRAINT_FIXED, 0.0 }

/* dof order: p, dp/dx, h, dh/dx, alpha */
static wvbi_support qf_supports[] = {
    {"A1", 0.0, {X, F, X, F, X}},    {"P1", 112.6, {X, F, X, F, X}},  {"P2", 225.2, {X, F, X, F, X}},
    {"P3", 337.8, {X, F, X, F, X}},  {"P4", 450.4, {X, F, X, F, X}},  {"P5", 563.0, {X, F, X, F, X}},
    {"P6", 675.6, {X, F, X, F, X}},  {"P7", 788.2, {X, F, X, F, X}},  {"P8", 898.7, {X, F, X, F, X}},
    {"T1", 1009.2, {X, F, F, F, X}}, /* vertical carried by the stays */
    {"T2", 1659.2, {X, F, X, F, X}}, /* deck fixed to the central tower */
    {"T3", 2309.2, {X, F, F, F, X}}, {"P9", 2419.7, {X, F, X, F, X}}, {"P10", 2530.2, {X, F, X, F, X}},
    {"A2", 2643.0, {X, F, X, F, X}},
};

#undef F
#undef X

/* Stays of the central plane, anchored every 20 m from 40 m off each tower to
 * 325 m (midspan) and over the back spans; tower anchorage 150 m above the
 * deck. EA of one stay is the calibrated quantity (assumption). */
#define QF_EA 3.5e8
#define QF_H 150.0
static wvbi_cable_set qf_cables[] = {
    {798.2, 969.2, 19.0, 0.0, QF_EA, 1009.2, QF_H},   /* T1 back stays (P7-T1) */
    {1049.2, 1329.2, 20.0, 0.0, QF_EA, 1009.2, QF_H}, /* T1 fore stays */
    {1339.2, 1619.2, 20.0, 0.0, QF_EA, 1659.2, QF_H}, /* T2 stays, span 1 */
    {1699.2, 1979.2, 20.0, 0.0, QF_EA, 1659.2, QF_H}, /* T2 stays, span 2 */
    {1989.2, 2269.2, 20.0, 0.0, QF_EA, 2309.2, QF_H}, /* T3 fore stays */
    {2349.2, 2520.2, 19.0, 0.0, QF_EA, 2309.2, QF_H}, /* T3 back stays (T3-P10) */
};

static const wvbi_fe_deck qf_deck = {
    .length = 2643.0,
    .element_length = 10.0,
    .mass = 28000.0,      /* kg/m: steel box + 39.8 m concrete slab (assumption) */
    .mass_moment = 3.8e6, /* kg m^2/m ~ m (B^2 + D^2)/12 (assumption) */
    .ei_vertical = 3.0e12,
    .ei_lateral = 3.16e13,
    .gj = 1.0e12,
    .n_supports = sizeof qf_supports / sizeof qf_supports[0],
    .supports = qf_supports,
    .n_cables = sizeof qf_cables / sizeof qf_cables[0],
    .cables = qf_cables,
};

const wvbi_fe_deck *wvbi_bridge_queensferry(void) { return &qf_deck; }
