/* The wheel lines of a scenario's carriageway and the surface specification. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wvbi/pavement.h"

long wvbi_surface_spec_find_line(const wvbi_surface_spec *spec, double y) {
  for (size_t i = 0; i < spec->n_lines; i++)
    if (fabs(spec->lines[i].y - y) < 1e-3) return (long)i;
  return -1;
}

static long add_line(wvbi_surface_spec *sp, double y, int windward) {
  long i = wvbi_surface_spec_find_line(sp, y);
  if (i >= 0) return i;
  sp->lines[sp->n_lines] = (wvbi_surface_line){y, windward, -1};
  return (long)sp->n_lines++;
}

int wvbi_surface_spec_from_scenario(const wvbi_scenario *s, const double *half_tracks, size_t n_b,
                                    const double *radii, size_t n_radii, wvbi_surface_spec *sp,
                                    wvbi_error *err) {
  memset(sp, 0, sizeof *sp);
  snprintf(sp->road, sizeof sp->road, "%s", s->pavement.road);
  sp->gd0 = strcmp(s->pavement.road, "perfect") == 0 ? 0.0 : s->pavement.gd0;
  sp->waviness = s->pavement.waviness;
  sp->n0 = s->pavement.n0;
  sp->n1 = s->pavement.n1;
  sp->nN = s->pavement.nN;
  sp->dr = s->pavement.dr;
  sp->correlation = s->pavement.correlation;
  sp->x_start = -s->deck.platform_upstream;
  sp->deck_length = s->deck.length;
  sp->x_end = s->deck.length + s->deck.platform_downstream;
  sp->joint_length = s->deck.joint_length;
  sp->misalignment = s->pavement.misalignment;
  sp->seed = s->analysis.seed;
  if (n_radii > sizeof sp->radii / sizeof sp->radii[0])
    return wvbi_error_set(err, WVBI_EINPUT, "pavement: at most 8 distinct wheel radii");
  for (size_t k = 0; k < n_radii; k++) {
    int seen = 0;
    for (size_t q = 0; q < sp->n_radii; q++) seen |= fabs(sp->radii[q] - radii[k]) < 1e-9;
    if (radii[k] > 0 && !seen) sp->radii[sp->n_radii++] = radii[k];
  }
  sp->lines = calloc(2 * n_b * s->deck.n_lanes + 1, sizeof *sp->lines);
  if (!sp->lines) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  for (size_t l = 0; l < s->deck.n_lanes; l++)
    for (size_t q = 0; q < n_b; q++) {
      const double e = s->deck.lanes[l].e, b = half_tracks[q];
      if (!(b > 0) || fabs(e) + b > s->deck.width / 2)
        return wvbi_error_set(err, WVBI_EINPUT, "pavement: wheel lines e %+g +- %g m fall off the deck", e, b);
      long lee = add_line(sp, e + b, 0), win = add_line(sp, e - b, 1);
      if (sp->lines[win].windward && sp->lines[win].partner < 0) sp->lines[win].partner = lee;
      if (!sp->lines[lee].windward && sp->lines[lee].partner < 0) sp->lines[lee].partner = win;
    }
  return WVBI_OK;
}

void wvbi_surface_spec_free(wvbi_surface_spec *spec) {
  free(spec->lines);
  memset(spec, 0, sizeof *spec);
}
