/* libFuzzer harness of `wvbi assess-accel` (src/cli/cmd_assess.c): the CSV
 * reader on the input, the acceleration column found as the command finds it
 * (the first a_*, az*, ay* or acc* column), the time step from t_s (or 0.01 s
 * as --dt 0.01 would give), then the ISO 2631 weighted RMS, Wk or Wd by the
 * input's length. A value it returns must be finite when the record is
 * moderate (|a| <= 1e6 m/s^2, dt >= 1e-6 s): that absurd values overflow is
 * for a range check to refuse (issue 13 lists it), not the reader's fault. */
#include "fuzz_util.h"

#include "wvbi/assess.h"
#include "wvbi/io.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc;
  (void)argv;
  fz_init();
  return 0;
}

static long accel_column(const wvbi_csv_table *t) {
  for (size_t c = 0; c < t->n_cols; c++)
    if (!strncmp(t->header[c], "a_", 2) || !strncmp(t->header[c], "az", 2) || !strncmp(t->header[c], "ay", 2) ||
        !strncmp(t->header[c], "acc", 3))
      return (long)c;
  return -1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  fz_write("a.csv", data, size);
  wvbi_csv_table t;
  wvbi_error err = {0};
  int rc = wvbi_io_csv_read(fz_path("a.csv"), &t, &err);
  fz_check_error(rc, &err);
  if (rc) return 0;
  for (size_t r = 0; r < t.n_rows; r++)
    if (t.line[r] < 2 || (r > 0 && t.line[r] <= t.line[r - 1])) fz_finding("csv: row %zu on line %zu", r, t.line[r]);
  const long col = accel_column(&t), tc = wvbi_io_csv_column(&t, "t_s");
  double dt = 0.01, *a = NULL;
  if (col < 0 || t.n_rows < 16) goto done;
  if (tc >= 0) {
    double t0, t1;
    if (wvbi_io_csv_get_double(&t, 0, (size_t)tc, &t0, &err) ||
        wvbi_io_csv_get_double(&t, t.n_rows - 1, (size_t)tc, &t1, &err))
      goto done;
    dt = (t1 - t0) / (double)(t.n_rows - 1);
    if (!(dt > 0)) goto done;
  }
  a = malloc(t.n_rows * sizeof *a);
  int moderate = dt >= 1e-6;
  for (size_t r = 0; a && r < t.n_rows; r++) {
    if (wvbi_io_csv_get_double(&t, r, (size_t)col, &a[r], &err)) goto done;
    moderate &= fabs(a[r]) <= 1e6;
  }
  double aw = 0.0;
  rc = wvbi_assess_weighted_rms(a, t.n_rows, dt, size % 2 ? 'k' : 'd', &aw, &err);
  if (!rc && moderate && !isfinite(aw)) fz_finding("assess-accel: a_w = %g", aw);
done:
  free(a);
  wvbi_io_csv_table_free(&t);
  return 0;
}
