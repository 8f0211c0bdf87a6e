/* Import and export of modal models as CSV (format: docs/formats.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wvbi/bridge.h"
#include "wvbi/io.h"

static int parse_kind(const char *s, wvbi_mode_kind *k) {
  static const char *names[] = {"vertical", "lateral", "torsional", "coupled"};
  for (int i = 0; i < 4; i++)
    if (strcmp(s, names[i]) == 0) {
      *k = (wvbi_mode_kind)i;
      return 1;
    }
  return 0;
}

static int import_frequencies(const char *path, wvbi_csv_table *t, long cols[4], wvbi_error *err) {
  int rc = wvbi_io_csv_read(path, t, err);
  if (rc) return rc;
  static const char *names[4] = {"mode", "frequency_hz", "damping_ratio", "kind"};
  for (int i = 0; i < 4; i++) cols[i] = wvbi_io_csv_column(t, names[i]);
  if (cols[0] < 0 || cols[1] < 0)
    return wvbi_error_set(err, WVBI_EINPUT,
                          "%s:1: expected columns mode,frequency_hz[,damping_ratio[,kind]], found '%s%s'", path,
                          t->header[0], t->n_cols > 1 ? ",..." : "");
  if (t->n_rows == 0) return wvbi_error_set(err, WVBI_EINPUT, "%s: no modes", path);
  return WVBI_OK;
}

int wvbi_bridge_modes_import(const char *freq_csv, const char *shapes_csv, double default_damping, wvbi_modes **out,
                             wvbi_error *err) {
  *out = NULL;
  wvbi_csv_table ft, st;
  long fc[4];
  int rc = import_frequencies(freq_csv, &ft, fc, err);
  if (rc) {
    wvbi_io_csv_table_free(&ft);
    return rc;
  }
  if ((rc = wvbi_io_csv_read(shapes_csv, &st, err))) {
    wvbi_io_csv_table_free(&ft);
    return rc;
  }
  const size_t nm = ft.n_rows, nn = st.n_rows;
  wvbi_modes *m = NULL;
  if (strcmp(st.header[0], "x_m") != 0) {
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s:1: first column must be x_m, found '%s'", shapes_csv, st.header[0]);
    goto done;
  }
  if (st.n_cols != 1 + 3 * nm) {
    rc = wvbi_error_set(err, WVBI_EINPUT,
                        "%s:1: expected %zu columns (x_m and p,h,alpha for each of the %zu modes of %s), found %zu",
                        shapes_csv, 1 + 3 * nm, nm, freq_csv, st.n_cols);
    goto done;
  }
  if (nn < 2) {
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s: expected at least 2 deck nodes, found %zu", shapes_csv, nn);
    goto done;
  }
  m = wvbi_bridge_modes_alloc(nn, nm);
  if (!m) {
    rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    goto done;
  }
  for (size_t j = 0; j < nm; j++) {
    double num, f, xi = default_damping;
    if ((rc = wvbi_io_csv_get_double(&ft, j, (size_t)fc[0], &num, err))) goto done;
    if (num != (double)(j + 1)) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: expected mode %zu (modes numbered 1, 2, ... in order), found %s",
                          freq_csv, ft.line[j], j + 1, ft.rows[j][fc[0]]);
      goto done;
    }
    if ((rc = wvbi_io_csv_get_double(&ft, j, (size_t)fc[1], &f, err))) goto done;
    if (!(f > 0) || (j > 0 && f < m->freq_hz[j - 1])) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: frequency_hz must be > 0 and not decreasing, found %s", freq_csv,
                          ft.line[j], ft.rows[j][fc[1]]);
      goto done;
    }
    if (fc[2] >= 0 && (rc = wvbi_io_csv_get_double(&ft, j, (size_t)fc[2], &xi, err))) goto done;
    if (!(xi >= 0 && xi < 1)) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: damping_ratio must be in [0, 1), found %g", freq_csv,
                          fc[2] >= 0 ? ft.line[j] : 0, xi);
      goto done;
    }
    m->freq_hz[j] = f;
    m->damping[j] = xi;
    m->kind[j] = WVBI_MODE_COUPLED;
    if (fc[3] >= 0 && !parse_kind(ft.rows[j][fc[3]], &m->kind[j])) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: kind must be vertical, lateral, torsional or coupled, found '%s'",
                          freq_csv, ft.line[j], ft.rows[j][fc[3]]);
      goto done;
    }
  }
  for (size_t j = 0; j < nm; j++) {
    static const char *comp[3] = {"p", "h", "alpha"};
    for (int c = 0; c < 3; c++) {
      char want[32];
      snprintf(want, sizeof want, "%s_%zu", comp[c], j + 1);
      if (strcmp(st.header[1 + 3 * j + (size_t)c], want) != 0) {
        rc = wvbi_error_set(err, WVBI_EINPUT, "%s:1: column %zu must be %s, found '%s'", shapes_csv,
                            2 + 3 * j + (size_t)c, want, st.header[1 + 3 * j + (size_t)c]);
        goto done;
      }
    }
  }
  for (size_t i = 0; i < nn; i++) {
    if ((rc = wvbi_io_csv_get_double(&st, i, 0, &m->x[i], err))) goto done;
    if (i > 0 && !(m->x[i] > m->x[i - 1])) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: x_m must be strictly increasing, found %s after %s", shapes_csv,
                          st.line[i], st.rows[i][0], st.rows[i - 1][0]);
      goto done;
    }
    for (size_t j = 0; j < nm; j++)
      for (size_t c = 0; c < 3; c++) {
        double *v = &m->phi[(j * nn + i) * 3 + c];
        if ((rc = wvbi_io_csv_get_double(&st, i, 1 + 3 * j + c, v, err))) goto done;
        if (!(fabs(*v) < WVBI_BRIDGE_MAX_SHAPE)) {
          rc = wvbi_error_set(err, WVBI_EINPUT,
                              "%s:%zu: column '%s': %g is not a mass-normalised shape value (expected |value| < %g %s: "
                              "PhiT M Phi = I; normalised to a unit maximum, or to another unit?)",
                              shapes_csv, st.line[i], st.header[1 + 3 * j + c], *v, WVBI_BRIDGE_MAX_SHAPE,
                              c == 2 ? "rad/sqrt(kg m2)" : "m/sqrt(kg)");
          goto done;
        }
      }
  }
  /* A mode with no motion on the deck is neither excited nor felt: a column mix-up. */
  for (size_t j = 0; j < nm; j++) {
    size_t k = 0;
    while (k < 3 * nn && m->phi[j * 3 * nn + k] == 0.0) k++;
    if (k == 3 * nn) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s: mode %zu (p_%zu, h_%zu, alpha_%zu) is zero at every node", shapes_csv,
                          j + 1, j + 1, j + 1, j + 1);
      goto done;
    }
  }
  *out = m;
  m = NULL;
done:
  wvbi_bridge_modes_free(m);
  wvbi_io_csv_table_free(&ft);
  wvbi_io_csv_table_free(&st);
  return rc;
}

int wvbi_bridge_modes_export(const wvbi_modes *m, const char *freq_csv, const char *shapes_csv, wvbi_error *err) {
  wvbi_csv_writer w;
  int rc = wvbi_io_csv_open(&w, freq_csv, err);
  if (rc) return rc;
  wvbi_io_csv_field_str(&w, "mode");
  wvbi_io_csv_field_str(&w, "frequency_hz");
  wvbi_io_csv_field_str(&w, "damping_ratio");
  wvbi_io_csv_field_str(&w, "kind");
  wvbi_io_csv_end_row(&w);
  for (size_t j = 0; j < m->n_modes; j++) {
    wvbi_io_csv_field_long(&w, (long)(j + 1));
    wvbi_io_csv_field_double(&w, m->freq_hz[j]);
    wvbi_io_csv_field_double(&w, m->damping[j]);
    wvbi_io_csv_field_str(&w, wvbi_bridge_mode_kind_str(m->kind[j]));
    wvbi_io_csv_end_row(&w);
  }
  if ((rc = wvbi_io_csv_close(&w, err))) return rc;
  if ((rc = wvbi_io_csv_open(&w, shapes_csv, err))) return rc;
  wvbi_io_csv_field_str(&w, "x_m");
  for (size_t j = 0; j < m->n_modes; j++) {
    char name[32];
    static const char *comp[3] = {"p", "h", "alpha"};
    for (int c = 0; c < 3; c++) {
      snprintf(name, sizeof name, "%s_%zu", comp[c], j + 1);
      wvbi_io_csv_field_str(&w, name);
    }
  }
  wvbi_io_csv_end_row(&w);
  for (size_t i = 0; i < m->n_nodes; i++) {
    wvbi_io_csv_field_double(&w, m->x[i]);
    for (size_t j = 0; j < m->n_modes; j++)
      for (size_t c = 0; c < 3; c++) wvbi_io_csv_field_double(&w, m->phi[(j * m->n_nodes + i) * 3 + c]);
    wvbi_io_csv_end_row(&w);
  }
  return wvbi_io_csv_close(&w, err);
}
