/* wvbi adapt: a scenario (pure data, wvbi/scenario.h) turned into the plain
 * specifications the physics modules take. This is the one place that reads a
 * scenario on behalf of bridge, wind, pavement and aero, so that those modules
 * depend on nothing above them (docs/design.md, "Layers"). */
#ifndef WVBI_ADAPT_H
#define WVBI_ADAPT_H

#include <stddef.h>

#include "wvbi/aero.h"
#include "wvbi/bridge.h"
#include "wvbi/core.h"
#include "wvbi/pavement.h"
#include "wvbi/scenario.h"
#include "wvbi/wind.h"

/* The beam-line deck of the scenario's bridge: the built-in queensferry-like
 * deck or bridge.fe. out owns copies of the supports and stays: free with
 * wvbi_adapt_fe_deck_free. Not for imported modes, model import or ccx
 * (WVBI_EINPUT). */
WVBI_API int wvbi_adapt_fe_deck(const wvbi_scenario *s, wvbi_fe_deck *out, wvbi_error *err);
WVBI_API void wvbi_adapt_fe_deck_free(wvbi_fe_deck *d);

/* Builds the modal model the scenario asks for (built-in, FE, import or ccx), with
 * the cut-off, selection and damping applied, and sets s->deck.length from it. */
WVBI_API int wvbi_adapt_modes(wvbi_scenario *s, wvbi_modes **out, wvbi_error *err);

/* G_d(n0) [m^3] of a road: its ISO 8608 class (A..H), 0 for perfect, custom_gd0 for custom. */
WVBI_API double wvbi_adapt_road_gd0(const char *road, double custom_gd0);

/* The pavement module's correlation for the scenario's. */
WVBI_API wvbi_pavement_correlation wvbi_adapt_correlation(wvbi_correlation c);

/* The wind field at mean speed U: every deck node of m plus points along both
 * platforms at wind.point_spacing_m; spectra, coherence and record length from
 * the scenario. Checks that the record resolves the lowest mode and that the
 * cut-off is below the Nyquist frequency of analysis.dt_s. */
WVBI_API int wvbi_adapt_wind_spec(const wvbi_scenario *s, const wvbi_modes *m, double U, wvbi_wind_spec *spec,
                                  wvbi_error *err);

/* The road surface of the scenario with another road, correlation and wheel
 * radius (the sweep axes): wheel lines of every lane for each half track in
 * half_tracks (the tracks e +- b), the deck and platform lengths, joints and
 * the seed. The modes must have been built (s->deck.length). */
WVBI_API int wvbi_adapt_surface_spec(const wvbi_scenario *s, const char *road, wvbi_correlation corr,
                                     double wheel_radius, const double *half_tracks, size_t n_b, wvbi_surface_spec *out,
                                     wvbi_error *err);

/* The same on the wheel lines of the given lane centres (lane_e, n_lanes)
 * instead of the scenario's deck lanes: the road surface of the lanes the
 * traffic drives on (wvbi_traffic_lanes; the study passes them). */
WVBI_API int wvbi_adapt_surface_spec_lanes(const wvbi_scenario *s, const char *road, wvbi_correlation corr,
                                           double wheel_radius, const double *lane_e, size_t n_lanes,
                                           const double *half_tracks, size_t n_b, wvbi_surface_spec *out,
                                           wvbi_error *err);

/* The deck section (bridge.aero) and its self-excited force model: the flat
 * plate, or a rational fit of the flutter derivatives of bridge.aero.flutter
 * (fit_residual: the fit's mean relative squared residual, 0 for the plate). */
WVBI_API int wvbi_adapt_deck_aero(const wvbi_scenario *s, wvbi_deck_section *section, wvbi_deck_rfa *rfa,
                                  double *fit_residual, wvbi_error *err);

#endif
