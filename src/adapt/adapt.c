/* The scenario turned into the physics modules' specifications (wvbi/adapt.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wvbi/adapt.h"

int wvbi_adapt_fe_deck(const wvbi_scenario *s, wvbi_fe_deck *out, wvbi_error *err) {
  memset(out, 0, sizeof *out);
  if (s->bridge.model == WVBI_BRIDGE_QUEENSFERRY) {
    const wvbi_fe_deck *q = wvbi_bridge_queensferry();
    *out = *q;
    out->supports = malloc((q->n_supports + 1) * sizeof *out->supports);
    out->cables = malloc((q->n_cables + 1) * sizeof *out->cables);
    if (!out->supports || !out->cables) {
      wvbi_adapt_fe_deck_free(out);
      return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    }
    memcpy(out->supports, q->supports, q->n_supports * sizeof *q->supports);
    memcpy(out->cables, q->cables, q->n_cables * sizeof *q->cables);
    return WVBI_OK;
  }
  if (s->bridge.model != WVBI_BRIDGE_FE)
    return wvbi_error_set(err, WVBI_EINPUT, "%s: bridge.model: imported modes have no beam-line deck", s->path);
  const wvbi_scenario_fe *f = &s->bridge.fe;
  *out = (wvbi_fe_deck){.length = f->length,
                        .element_length = f->element_length,
                        .mass = f->mass,
                        .mass_moment = f->mass_moment,
                        .ei_vertical = f->ei_vertical,
                        .ei_lateral = f->ei_lateral,
                        .gj = f->gj,
                        .n_supports = f->n_supports,
                        .n_cables = f->n_cables};
  out->supports = calloc(f->n_supports + 1, sizeof *out->supports);
  out->cables = calloc(f->n_cables + 1, sizeof *out->cables);
  if (!out->supports || !out->cables) {
    wvbi_adapt_fe_deck_free(out);
    return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  }
  static const wvbi_restraint_type type[3] = {WVBI_RESTRAINT_FREE, WVBI_RESTRAINT_FIXED, WVBI_RESTRAINT_SPRING};
  for (size_t i = 0; i < f->n_supports; i++) {
    wvbi_support *d = &out->supports[i];
    snprintf(d->name, sizeof d->name, "%s", f->supports[i].name);
    d->x = f->supports[i].x;
    for (int k = 0; k < WVBI_FE_NDOF; k++)
      d->dof[k] = (wvbi_restraint){type[f->supports[i].type[k]], f->supports[i].k[k]};
  }
  for (size_t i = 0; i < f->n_cables; i++) {
    const wvbi_scenario_cables *c = &f->cables[i];
    out->cables[i] = (wvbi_cable_set){c->from, c->to, c->spacing, c->k_vertical, c->ea, c->tower_x, c->tower_height};
  }
  return WVBI_OK;
}

void wvbi_adapt_fe_deck_free(wvbi_fe_deck *d) {
  free(d->supports);
  free(d->cables);
  memset(d, 0, sizeof *d);
}

/* Where wvbi keeps what it computes once for many runs (the CalculiX runs):
 * $WVBI_CACHE, else $XDG_CACHE_HOME/wvbi, else ~/.cache/wvbi. */
static void cache_dir(char *out, size_t n) {
  const char *c = getenv("WVBI_CACHE"), *x = getenv("XDG_CACHE_HOME"), *h = getenv("HOME");
  if (c && c[0])
    snprintf(out, n, "%s", c);
  else if (x && x[0])
    snprintf(out, n, "%s/wvbi", x);
  else
    snprintf(out, n, "%s/.cache/wvbi", h && h[0] ? h : "/tmp");
}

/* The modes of a CalculiX model: its given output, or a run of it (cached). */
static int ccx_modes(const wvbi_scenario *s, wvbi_modes **out, wvbi_error *err) {
  wvbi_bridge_ccx_spec sp;
  wvbi_bridge_ccx_spec_init(&sp);
  char *dat = NULL;
  int rc = WVBI_OK;
  if (!s->bridge.ccx.dat) {
    char cache[4096];
    cache_dir(cache, sizeof cache);
    if ((rc = wvbi_bridge_ccx_run(s->bridge.ccx.inp, cache, &dat, err))) return rc;
  }
  sp.inp = s->bridge.ccx.inp;
  sp.dat = dat ? dat : s->bridge.ccx.dat;
  sp.frd = s->bridge.ccx.frd;
  sp.deck_set = s->bridge.ccx.deck_set;
  sp.axes = s->bridge.ccx.axes;
  sp.x_a1 = s->bridge.ccx.x_a1;
  sp.fmax_hz = s->bridge.max_frequency_hz;
  sp.damping = s->bridge.damping;
  sp.deck_mass = s->bridge.ccx.deck_mass;
  sp.deck_mass_moment = s->bridge.ccx.deck_mass_moment;
  sp.min_deck_share = s->bridge.ccx.min_deck_share;
  rc = wvbi_bridge_ccx_import(&sp, out, err);
  free(dat);
  return rc;
}

/* A mode below WVBI_MODES_MIN_HZ is a rigid motion: the supports of an FE
 * deck leave it free (named), or the modes given are not a bridge's. */
static int no_mechanism(const wvbi_scenario *s, const wvbi_modes *m, wvbi_error *err) {
  if (!m->n_modes || m->freq_hz[0] >= WVBI_MODES_MIN_HZ) return WVBI_OK;
  const char *kind = wvbi_bridge_mode_kind_str(m->kind[0]);
  if (s->bridge.model == WVBI_BRIDGE_FE) {
    char list[1024] = "";
    size_t used = 0;
    for (size_t i = 0; i < s->bridge.fe.n_supports && used < sizeof list; i++) {
      const int w = wvbi_core_snprintf(list + used, sizeof list - used, "%s%s at %g m", i ? ", " : "",
                                       s->bridge.fe.supports[i].name, s->bridge.fe.supports[i].x);
      if (w > 0) used += (size_t)w;
    }
    return wvbi_scenario_error(
        s, err, WVBI_EINPUT, "bridge.fe.supports",
        "the deck is a mechanism: mode 1 (%s) at %.3g Hz is a rigid motion that the supports %s "
        "leave free; hold each plane (lateral, vertical) at two points, or at one with its rotation fixed, and "
        "torsion at one at least",
        kind, m->freq_hz[0], list[0] ? list : "(none)");
  }
  return wvbi_scenario_error(
      s, err, WVBI_EINPUT, s->bridge.model == WVBI_BRIDGE_CCX ? "bridge.ccx.inp" : "bridge.import.frequencies",
      "mode 1 (%s) at %.3g Hz: below %g Hz, a rigid motion (a mechanism), not a mode of a bridge", kind, m->freq_hz[0],
      WVBI_MODES_MIN_HZ);
}

/* The shapes independent on the nodes (wvbi_bridge_modes_independent): the
 * modal solve needs them so (200 identical shapes gave ratios of 6e31). */
static int independent(const wvbi_scenario *s, const wvbi_modes *m, wvbi_error *err) {
  double cond, cosine;
  size_t j, k;
  wvbi_error e = {0};
  const int rc = wvbi_bridge_modes_independent(m, &cond, &j, &k, &cosine, &e);
  const char *key = s->bridge.model == WVBI_BRIDGE_IMPORT ? "bridge.import.shapes" : "bridge";
  if (rc) return wvbi_scenario_error(s, err, rc, key, "%s", e.msg);
  if (cond <= WVBI_MODES_MAX_CONDITION) return WVBI_OK;
  return wvbi_scenario_error(
      s, err, WVBI_EINPUT, key,
      "the mode shapes on the deck's nodes are not independent (the condition number of their Gram "
      "matrix is %.3g, at most %.0e): modes %zu and %zu (%.4g and %.4g Hz) are the most alike, "
      "cosine %.9f; drop one (bridge.modes) or give the shapes at more nodes",
      cond, WVBI_MODES_MAX_CONDITION, j + 1, k + 1, m->freq_hz[j], m->freq_hz[k], cosine);
}

int wvbi_adapt_modes(wvbi_scenario *s, wvbi_modes **out, wvbi_error *err) {
  *out = NULL;
  wvbi_modes *m = NULL;
  int rc;
  if (s->bridge.model == WVBI_BRIDGE_CCX) {
    if ((rc = ccx_modes(s, &m, err))) return rc;
  } else if (s->bridge.model == WVBI_BRIDGE_IMPORT) {
    rc = wvbi_bridge_modes_import(s->bridge.frequencies_csv, s->bridge.shapes_csv, s->bridge.damping, &m, err);
    if (rc) return rc;
    if (fabs(m->x[0]) > 1e-9) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s:2: x_m must start at 0 (abutment A1), found %g", s->bridge.shapes_csv,
                          m->x[0]);
      wvbi_bridge_modes_free(m);
      return rc;
    }
    if (s->bridge.damping_given)
      for (size_t j = 0; j < m->n_modes; j++) m->damping[j] = s->bridge.damping;
    wvbi_bridge_modes_cutoff(m, s->bridge.max_frequency_hz);
  } else {
    wvbi_fe_deck d;
    if ((rc = wvbi_adapt_fe_deck(s, &d, err))) return rc;
    rc = wvbi_bridge_fe_solve(&d, s->bridge.max_frequency_hz, s->bridge.damping, &m, err);
    wvbi_adapt_fe_deck_free(&d);
    if (rc) return rc;
  }
  s->deck.length = m->x[m->n_nodes - 1];
  if (s->bridge.n_select && (rc = wvbi_bridge_modes_select(m, s->bridge.select, s->bridge.n_select, err))) {
    char msg[sizeof err->msg];
    snprintf(msg, sizeof msg, "%s", err ? err->msg : "");
    wvbi_error_set(err, rc, "%s: bridge.modes: %s (after the %g Hz cut-off)", s->path, msg, s->bridge.max_frequency_hz);
    wvbi_bridge_modes_free(m);
    return rc;
  }
  if (m->n_modes > WVBI_MAX_MODES) {
    rc = wvbi_scenario_error(
        s, err, WVBI_EINPUT, "bridge.max_frequency_hz",
        "%zu modes up to %g Hz: at most %d are kept (lower the cut-off or select modes with bridge.modes)", m->n_modes,
        s->bridge.max_frequency_hz, WVBI_MAX_MODES);
    wvbi_bridge_modes_free(m);
    return rc;
  }
  if (m->n_modes == 0) {
    wvbi_bridge_modes_free(m);
    return wvbi_error_set(err, WVBI_EINPUT, "%s: bridge.max_frequency_hz: no mode below %g Hz", s->path,
                          s->bridge.max_frequency_hz);
  }
  if ((rc = no_mechanism(s, m, err)) || (rc = independent(s, m, err))) {
    wvbi_bridge_modes_free(m);
    return rc;
  }
  *out = m;
  return WVBI_OK;
}

double wvbi_adapt_road_gd0(const char *road, double custom_gd0) {
  if (strlen(road) == 1 && road[0] >= 'A' && road[0] <= 'H') return wvbi_pavement_class_gd0(road[0]);
  return strcmp(road, "custom") == 0 ? custom_gd0 : 0.0;
}

wvbi_pavement_correlation wvbi_adapt_correlation(wvbi_correlation c) {
  switch (c) {
  case WVBI_CORR_FULL: return WVBI_PAVEMENT_FULL;
  case WVBI_CORR_NONE: return WVBI_PAVEMENT_UNCORRELATED;
  default: return WVBI_PAVEMENT_ISOTROPIC;
  }
}

int wvbi_adapt_wind_spec(const wvbi_scenario *s, const wvbi_modes *m, double U, wvbi_wind_spec *sp, wvbi_error *err) {
  memset(sp, 0, sizeof *sp);
  sp->U = U;
  for (int c = 0; c < 3; c++) {
    sp->intensity[c] = s->wind.intensity[c];
    sp->length[c] = s->wind.length[c];
    sp->decay[c] = s->wind.coherence[c];
  }
  sp->duration = s->wind.duration;
  sp->dt = s->analysis.dt;
  sp->cutoff_hz = s->wind.cutoff_hz;
  sp->seed = s->analysis.seed;
  if (!(U >= 0) || !isfinite(U))
    return wvbi_error_set(err, WVBI_EINPUT, "wind speed: expected U >= 0 m/s, found %g", U);
  const double f1 = m->freq_hz[0];
  if (sp->duration < 10.0 / f1)
    return wvbi_scenario_error(s, err, WVBI_EINPUT, "wind.duration_s",
                               "expected at least %.1f s (10 periods of the lowest bridge mode, %.3f Hz, so that the "
                               "frequency step 1/T resolves it), found %g",
                               10.0 / f1, f1, sp->duration);
  if (sp->cutoff_hz > 0.5 / sp->dt)
    return wvbi_scenario_error(s, err, WVBI_EINPUT, "wind.cutoff_hz",
                               "expected at most the Nyquist frequency 1/(2 dt) = %g Hz, found %g", 0.5 / sp->dt,
                               sp->cutoff_hz);
  const double L = m->x[m->n_nodes - 1], sp_up = s->wind.point_spacing;
  const size_t n_up = s->deck.platform_upstream > 0 ? (size_t)ceil(s->deck.platform_upstream / sp_up - 1e-9) : 0;
  const size_t n_dn = s->deck.platform_downstream > 0 ? (size_t)ceil(s->deck.platform_downstream / sp_up - 1e-9) : 0;
  sp->n_points = n_up + m->n_nodes + n_dn;
  sp->x = malloc(sp->n_points * sizeof *sp->x);
  if (!sp->x) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  size_t j = 0;
  for (size_t i = n_up; i >= 1; i--) sp->x[j++] = -(double)i * s->deck.platform_upstream / (double)n_up;
  for (size_t i = 0; i < m->n_nodes; i++) sp->x[j++] = m->x[i];
  for (size_t i = 1; i <= n_dn; i++) sp->x[j++] = L + (double)i * s->deck.platform_downstream / (double)n_dn;
  return WVBI_OK;
}

int wvbi_adapt_surface_spec(const wvbi_scenario *s, const char *road, wvbi_correlation corr, double wheel_radius,
                            const double *half_tracks, size_t n_b, wvbi_surface_spec *sp, wvbi_error *err) {
  double e[WVBI_MAX_LANES];
  for (size_t l = 0; l < s->deck.n_lanes; l++) e[l] = s->deck.lanes[l].e;
  return wvbi_adapt_surface_spec_lanes(s, road, corr, wheel_radius, e, s->deck.n_lanes, half_tracks, n_b, sp, err);
}

int wvbi_adapt_surface_spec_lanes(const wvbi_scenario *s, const char *road, wvbi_correlation corr, double wheel_radius,
                                  const double *lane_e, size_t n_lanes, const double *half_tracks, size_t n_b,
                                  wvbi_surface_spec *sp, wvbi_error *err) {
  memset(sp, 0, sizeof *sp);
  const int is_class = strlen(road) == 1 && road[0] >= 'A' && road[0] <= 'H';
  if (!is_class && strcmp(road, "perfect") != 0 && strcmp(road, "custom") != 0)
    return wvbi_error_set(err, WVBI_EINPUT, "road '%s': expected A..H, perfect or custom", road);
  snprintf(sp->road, sizeof sp->road, "%s", road);
  sp->gd0 = wvbi_adapt_road_gd0(road, s->pavement.gd0);
  sp->waviness = s->pavement.waviness;
  sp->n0 = s->pavement.n0;
  sp->n1 = s->pavement.n1;
  sp->nN = s->pavement.nN;
  sp->dr = s->pavement.dr;
  sp->correlation = wvbi_adapt_correlation(corr);
  sp->x_start = -s->deck.platform_upstream;
  sp->deck_length = s->deck.length;
  sp->x_end = s->deck.length + s->deck.platform_downstream;
  sp->joint_length = s->deck.joint_length;
  sp->misalignment = s->pavement.misalignment;
  sp->seed = s->analysis.seed;
  if (wheel_radius > 0) sp->radii[sp->n_radii++] = wheel_radius;
  int rc = wvbi_pavement_spec_set_lines(sp, lane_e, n_lanes, half_tracks, n_b, s->deck.width / 2, err);
  if (rc) wvbi_pavement_spec_free(sp);
  return rc;
}

int wvbi_adapt_deck_aero(const wvbi_scenario *s, wvbi_deck_section *sec, wvbi_deck_rfa *rfa, double *fit_residual,
                         wvbi_error *err) {
  *sec = (wvbi_deck_section){s->deck.width,     s->bridge.aero[0], s->bridge.aero[1], s->bridge.aero[2],
                             s->bridge.aero[3], s->bridge.aero[4], s->bridge.aero[5]};
  *fit_residual = 0.0;
  if (strcmp(s->bridge.flutter, "flat-plate") == 0) {
    wvbi_aero_rfa_flat_plate(sec, rfa);
    return WVBI_OK;
  }
  wvbi_flutter_table ft;
  int rc = wvbi_aero_flutter_load(s->bridge.flutter, &ft, err);
  if (!rc) rc = wvbi_aero_rfa_fit(sec, &ft, rfa, fit_residual, err);
  return rc;
}
