/* wvbi assess-accel FILE.csv --weighting Wk|Wd: ISO 2631 weighted RMS of any record. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "wvbi/assess.h"
#include "wvbi/io.h"

static const char *assess_help = "usage: wvbi assess-accel FILE.csv --weighting Wk|Wd [--column NAME] [--dt S]\n"
                                 "\n"
                                 "Computes the frequency-weighted RMS acceleration a_w (paper Eq. 14, 16; ISO 2631-1\n"
                                 "weighting Wk for vertical or Wd for lateral vibration) of an acceleration record\n"
                                 "in a CSV file with a header, so measured data can be assessed with the criteria of\n"
                                 "wvbi run. The column is the first one named like a_*, az*, ay* or acc* unless\n"
                                 "--column is given; the time step comes from a t_s column or --dt.\n"
                                 "Prints a_w in m/s^2 and the comfort reaction band of ISO 2631-1.\n";

static const char *reaction(double aw) {
  if (aw < 0.315) return "not uncomfortable";
  if (aw < 0.63) return "a little uncomfortable";
  if (aw < 1.0) return "fairly uncomfortable";
  if (aw < 1.6) return "uncomfortable";
  if (aw < 2.5) return "very uncomfortable";
  return "extremely uncomfortable";
}

/* The resolution of a number as printed: one unit of its last digit
 * ("0.0039" -> 1e-4, "3.9e-3" -> 1e-4, "12" -> 1). */
static double printed_unit(const char *s) {
  const char *dot = strchr(s, '.'), *ex = strpbrk(s, "eE");
  long frac = 0;
  if (dot && (!ex || dot < ex))
    for (const char *p = dot + 1; *p >= '0' && *p <= '9'; p++) frac++;
  double e = 0; /* s is a decimal number already: its exponent is */
  if (ex) wvbi_core_parse_number_prefix(ex + 1, &e, NULL);
  return pow(10.0, e - (double)frac);
}

/* The time step of a t_s column: strictly increasing and uniform (each step
 * within 0.1 % of the mean step, or within the rounding of the times as
 * printed, one unit of their last digit, when that is under a quarter step),
 * else the line that is not. */
static int uniform_step(const wvbi_csv_table *t, size_t tc, double *dt, wvbi_error *err) {
  double t0, t1;
  int rc = wvbi_io_csv_get_double(t, 0, tc, &t0, err);
  if (!rc) rc = wvbi_io_csv_get_double(t, t->n_rows - 1, tc, &t1, err);
  if (rc) return rc;
  *dt = (t1 - t0) / (double)(t->n_rows - 1);
  if (!(*dt > 0)) return wvbi_error_set(err, WVBI_EINPUT, "%s: t_s must increase, from %g to %g s", t->path, t0, t1);
  double prev = t0, unit = printed_unit(t->rows[0][tc]);
  for (size_t r = 1; r < t->n_rows; r++) unit = fmax(unit, printed_unit(t->rows[r][tc]));
  /* rounding at the printed precision moves a difference by up to one unit;
   * times printed coarser than a quarter step must be exact */
  const double slack = unit < 0.25 * *dt ? fmax(1e-3 * *dt, 1.0001 * unit) : 1e-3 * *dt;
  for (size_t r = 1; r < t->n_rows; r++) {
    double ti;
    if ((rc = wvbi_io_csv_get_double(t, r, tc, &ti, err))) return rc;
    if (!(fabs(ti - prev - *dt) <= slack))
      return wvbi_error_set(err, WVBI_EINPUT,
                            "%s:%zu: t_s = %g s: expected uniform sampling, %g s after the row before (found %g s)",
                            t->path, t->line[r], ti, *dt, ti - prev);
    prev = ti;
  }
  return WVBI_OK;
}

int cli_assess_accel(int argc, char **argv) {
  static const cli_option opts[3] = {{"weighting", 1}, {"column", 1}, {"dt", 1}};
  const char *val[3], *file = NULL;
  size_t n_pos = 0;
  int prc = cli_parse(argc, argv, "assess-accel", opts, 3, assess_help, val, &file, 1, &n_pos);
  if (prc) return prc < 0 ? CLI_OK : prc;
  const char *weighting = val[0], *column = val[1];
  double dt = val[2] ? cli_parse_double(val[2], "--dt") : 0;
  if (!file || !weighting || (strcmp(weighting, "Wk") && strcmp(weighting, "Wd"))) {
    fprintf(stderr, "wvbi assess-accel: %s\n\n%s",
            !file ? "a CSV file is required" : "--weighting Wk or Wd is required", assess_help);
    return CLI_USAGE;
  }
  wvbi_error err = {0};
  wvbi_csv_table t;
  int rc = wvbi_io_csv_read(file, &t, &err);
  double *a = NULL;
  if (rc) goto done;
  long col = -1;
  if (column)
    col = wvbi_io_csv_column(&t, column);
  else
    for (size_t c = 0; c < t.n_cols && col < 0; c++)
      if (!strncmp(t.header[c], "a_", 2) || !strncmp(t.header[c], "az", 2) || !strncmp(t.header[c], "ay", 2) ||
          !strncmp(t.header[c], "acc", 3))
        col = (long)c;
  if (col < 0) {
    rc = wvbi_error_set(&err, WVBI_EINPUT, "%s:1: no acceleration column%s%s", file,
                        column ? " named " : " (use --column)", column ? column : "");
    goto done;
  }
  if (t.n_rows < 16) {
    rc = wvbi_error_set(&err, WVBI_EINPUT, "%s: expected at least 16 samples, found %zu", file, t.n_rows);
    goto done;
  }
  long tc = wvbi_io_csv_column(&t, "t_s");
  if (val[2] && !(dt >= 1e-5 && dt <= 1.0)) {
    rc = wvbi_error_set(&err, WVBI_EINPUT, "--dt: expected a time step in [1e-05, 1] s, found %s", val[2]);
    goto done;
  }
  if (!val[2]) {
    if (tc < 0) {
      rc = wvbi_error_set(&err, WVBI_EINPUT, "%s:1: no t_s column: give the time step with --dt", file);
      goto done;
    }
    if ((rc = uniform_step(&t, (size_t)tc, &dt, &err))) goto done;
  } else if (tc >= 0) {
    /* both: they must agree (the file's times are what was measured) */
    double dt_file;
    if ((rc = uniform_step(&t, (size_t)tc, &dt_file, &err))) goto done;
    if (!(fabs(dt - dt_file) <= 1e-6 * dt_file)) {
      rc = wvbi_error_set(&err, WVBI_EINPUT,
                          "--dt %s disagrees with the time step %.9g s of %s's t_s column: leave --dt out", val[2],
                          dt_file, file);
      goto done;
    }
  }
  if ((double)t.n_rows * dt < 2.0) {
    rc = wvbi_error_set(&err, WVBI_EINPUT, "%s: a record of %g s: expected at least 2 s (the 0.5 Hz band)", file,
                        (double)t.n_rows * dt);
    goto done;
  }
  a = malloc(t.n_rows * sizeof *a);
  if (!a) {
    rc = wvbi_error_set(&err, WVBI_ENOMEM, "out of memory");
    goto done;
  }
  for (size_t r = 0; r < t.n_rows; r++) {
    if ((rc = wvbi_io_csv_get_double(&t, r, (size_t)col, &a[r], &err))) goto done;
    if (fabs(a[r]) > 1e4) {
      rc = wvbi_error_set(&err, WVBI_EINPUT,
                          "%s:%zu: column '%s': expected an acceleration within +-1e4 m/s^2 (1000 g), found %g", file,
                          t.line[r], t.header[col], a[r]);
      goto done;
    }
  }
  if (0.5 / dt < 80.0)
    fprintf(stderr, "wvbi assess-accel: note: sampled at %g Hz, the bands above %g Hz (of 0.5-80 Hz) are not covered\n",
            1.0 / dt, 0.5 / dt);
  double aw;
  if ((rc = wvbi_assess_weighted_rms(a, t.n_rows, dt, weighting[1] == 'k' ? 'k' : 'd', &aw, &err))) goto done;
  if (!isfinite(aw)) {
    rc = wvbi_error_set(&err, WVBI_ENUMERIC, "%s: the weighted RMS is not finite", file);
    goto done;
  }
  printf("a_w = %.6g m/s^2 (%s, column %s, %zu samples at dt = %g s): %s\n", aw, weighting, t.header[col], t.n_rows, dt,
         reaction(aw));
done:
  if (rc) cli_report("assess-accel", &err);
  free(a);
  wvbi_io_csv_table_free(&t);
  return cli_exit_code(rc);
}
