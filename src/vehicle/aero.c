/* Vehicle wind forces (paper Eq. 6-8) from a coefficient table. */
#include <math.h>
#include <string.h>

#include "wvbi/io.h"
#include "wvbi/vehicle.h"

int wvbi_vehicle_aero_load(const char *csv, wvbi_vehicle_aero *a, wvbi_error *err) {
  memset(a, 0, sizeof *a);
  wvbi_csv_table t;
  int rc = wvbi_io_csv_read(csv, &t, err);
  if (rc) return rc;
  static const char *cols[7] = {"psi_deg", "C_D", "C_S", "C_L", "C_R", "C_P", "C_Y"};
  long ci[7];
  for (int k = 0; k < 7; k++)
    if ((ci[k] = wvbi_io_csv_column(&t, cols[k])) < 0) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s:1: expected column %s (psi_deg,C_D,C_S,C_L,C_R,C_P,C_Y)", csv, cols[k]);
      goto done;
    }
  if (t.n_rows < 2 || t.n_rows > 64) {
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s: expected 2 to 64 rows, found %zu", csv, t.n_rows);
    goto done;
  }
  a->n = t.n_rows;
  for (size_t r = 0; r < t.n_rows; r++) {
    if ((rc = wvbi_io_csv_get_double(&t, r, (size_t)ci[0], &a->psi_deg[r], err))) goto done;
    if (a->psi_deg[r] < 0 || a->psi_deg[r] > 90 || (r > 0 && !(a->psi_deg[r] > a->psi_deg[r - 1]))) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: psi_deg must increase within [0, 90], found %g", csv, t.line[r],
                          a->psi_deg[r]);
      goto done;
    }
    for (int k = 0; k < 6; k++)
      if ((rc = wvbi_io_csv_get_double(&t, r, (size_t)ci[k + 1], &a->c[k][r], err))) goto done;
  }
done:
  wvbi_io_csv_table_free(&t);
  return rc;
}

/* seg: the table's segment of the last call (NULL: none), updated. */
static void coefficients(const wvbi_vehicle_aero *a, double psi, double c[6], size_t *seg) {
  double deg = fabs(psi) * 180.0 / M_PI;
  double drag_sign = 1.0;
  if (deg > 90.0) {
    deg = 180.0 - deg;
    drag_sign = -1.0;
  } /* wind from behind */
  /* the six coefficients at one angle: one search of the table, the
   * arithmetic of wvbi_core_interp_linear for each */
  const double *x = a->psi_deg;
  const size_t n = a->n;
  if (n == 1 || deg <= x[0] || deg >= x[n - 1]) {
    const size_t i = n == 1 || deg <= x[0] ? 0 : n - 1;
    for (int k = 0; k < 6; k++) c[k] = a->c[k][i];
  } else {
    /* the incidence changes little from one step to the next: the last segment first */
    const size_t i = seg ? wvbi_core_find_segment_near(x, n, deg, *seg) : wvbi_core_find_segment(x, n, deg);
    if (seg) *seg = i;
    const double t = (deg - x[i]) / (x[i + 1] - x[i]);
    for (int k = 0; k < 6; k++) c[k] = a->c[k][i] + t * (a->c[k][i + 1] - a->c[k][i]);
  }
  c[WVBI_AERO_D] *= drag_sign;
}

void wvbi_vehicle_aero_coefficients(const wvbi_vehicle_aero *a, double psi, double c[6]) {
  coefficients(a, psi, c, NULL);
}

double wvbi_vehicle_wind_load(const wvbi_vehicle_model *m, double rho, double u, double v, double V, int dir,
                              double *out) {
  return wvbi_vehicle_wind_load_near(m, rho, u, v, V, dir, out, NULL);
}

double wvbi_vehicle_wind_load_near(const wvbi_vehicle_model *m, double rho, double u, double v, double V, int dir,
                                   double *out, size_t *seg) {
  if (!m->has_aero) return 0.0;
  const double head = V - dir * v; /* relative air speed along the vehicle (Eq. 7) */
  const double vr2 = u * u + head * head;
  if (vr2 <= 0) return 0.0;
  const double psi = atan2(fabs(u), head); /* incidence (Eq. 8) */
  double c[6];
  coefficients(&m->aero, psi, c, seg);
  const double q = 0.5 * rho * vr2 * m->area; /* Eq. 6 */
  const double side = (u >= 0 ? 1.0 : -1.0) * q * c[WVBI_AERO_S];
  if (m->dof_y >= 0) out[m->dof_y] += side;
  if (m->dof_z >= 0) out[m->dof_z] += q * c[WVBI_AERO_L];
  /* Roll moment overturns towards leeward: it lowers the +y side (negative roll about +x). */
  if (m->dof_roll >= 0) out[m->dof_roll] -= (u >= 0 ? 1.0 : -1.0) * q * m->ref_height * c[WVBI_AERO_R];
  /* a payload raised the centroid by cg_shift above the point the table's roll
   * moment is about: the side force acts that much below it */
  if (m->dof_roll >= 0 && m->cg_shift != 0) out[m->dof_roll] += m->cg_shift * side;
  if (m->dof_pitch >= 0) out[m->dof_pitch] += q * m->ref_height * c[WVBI_AERO_P];
  return side;
}
