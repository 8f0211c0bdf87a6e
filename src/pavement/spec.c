/* The wheel lines of a surface specification. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wvbi/pavement.h"

long wvbi_pavement_spec_find_line(const wvbi_surface_spec *spec, double y) {
  for (size_t i = 0; i < spec->n_lines; i++)
    if (fabs(spec->lines[i].y - y) < 1e-3) return (long)i;
  return -1;
}

static long add_line(wvbi_surface_spec *sp, double y, int windward) {
  long i = wvbi_pavement_spec_find_line(sp, y);
  if (i >= 0) return i;
  sp->lines[sp->n_lines] = (wvbi_surface_line){y, windward, -1};
  return (long)sp->n_lines++;
}

int wvbi_pavement_spec_set_lines(wvbi_surface_spec *sp, const double *e, size_t n_lanes, const double *half_tracks,
                                 size_t n_b, double half_width, wvbi_error *err) {
  free(sp->lines);
  sp->n_lines = 0;
  sp->lines = calloc(2 * n_b * n_lanes + 1, sizeof *sp->lines);
  if (!sp->lines) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  for (size_t l = 0; l < n_lanes; l++)
    for (size_t q = 0; q < n_b; q++) {
      const double b = half_tracks[q];
      if (!(b >= 0) || fabs(e[l]) + b > half_width)
        return wvbi_error_set(err, WVBI_EINPUT, "pavement: wheel lines e %+g +- %g m fall off the deck", e[l], b);
      if (b == 0) { /* a single-track vehicle (quarter car, moving force): the lane's centre line */
        add_line(sp, e[l], 0);
        continue;
      }
      long lee = add_line(sp, e[l] + b, 0), win = add_line(sp, e[l] - b, 1);
      if (sp->lines[win].windward && sp->lines[win].partner < 0) sp->lines[win].partner = lee;
      if (!sp->lines[lee].windward && sp->lines[lee].partner < 0) sp->lines[lee].partner = win;
    }
  return WVBI_OK;
}

void wvbi_pavement_spec_free(wvbi_surface_spec *spec) {
  free(spec->lines);
  memset(spec, 0, sizeof *spec);
}
