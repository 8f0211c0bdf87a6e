/* Random road surface (paper Eq. 2-4, 19; docs/reference.md §4, §10).
 *
 * Every wheel line is synthesised at once, per spatial frequency, from the
 * cross-spectral matrix S_ij(n) = G_d(n) gamma(2 pi n |y_i - y_j|) of the
 * isotropic surface: S = G_d L L^T (Cholesky, LAPACK dpotrf) and line i gets
 * sqrt(2 G_d dn) sum_{j<=i} L_ij cos(2 pi n x + theta_j) (Eq. 2-3 in the
 * cross-spectral form of docs/reference.md §10, which reproduces the isotropic
 * cross-spectrum exactly; the printed Eq. 3 with sqrt(G_d,x) does not).
 * The harmonic sum is evaluated with one inverse real FFT per line (FFTW3).
 *
 * No artificial periodicity: the frequency grid is dn = 1/(N dr) with N dr
 * at least the whole length (platform + deck + platform), so the profile
 * repeats only after the end of the road; the paper's dn = 0.01 would repeat
 * every 100 m.
 *
 * Leeward lines come first in the factorisation, so a lane's leeward line is
 * the same under isotropic, full and none correlation (§5.2). */
#include <complex.h>
#include <fftw3.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wvbi/pavement.h"
#include "wvbi/rng.h"

/* FFT length >= n with only factors 2, 3, 5, 7 (fast in FFTW). */
static size_t fft_size(size_t n) {
  for (size_t m = n;; m++) {
    size_t r = m;
    for (size_t p = 2; p <= 7; p++)
      while (r % p == 0) r /= p;
    if (r == 1) return m;
  }
}

/* Stable identity of a line's random stream: its offset (mm) and role. */
static uint64_t line_stream(const wvbi_surface_line *l) {
  return (uint64_t)(llround(l->y * 1000.0) + 1000000) | ((uint64_t)(l->windward != 0) << 40);
}

/* Coherence table gamma(x) on [0, 40] for waviness w (linear interpolation;
 * step 1e-3 keeps the error below 1e-6). */
typedef struct gamma_table {
  double step;
  size_t n;
  double *g;
} gamma_table;

static int gamma_table_make(gamma_table *t, double w) {
  t->step = 1e-3;
  t->n = (size_t)(40.0 / t->step) + 2;
  t->g = malloc(t->n * sizeof *t->g);
  if (!t->g) return -1;
  for (size_t i = 0; i < t->n; i++) t->g[i] = wvbi_pavement_gamma((double)i * t->step, w);
  return 0;
}

static double gamma_lookup(const gamma_table *t, double x) {
  double u = x / t->step;
  if (u >= (double)(t->n - 1)) return 0.0;
  size_t i = (size_t)u;
  double f = u - (double)i;
  return t->g[i] + f * (t->g[i + 1] - t->g[i]);
}

size_t wvbi_pavement_surface_bytes(const wvbi_surface_spec *spec) {
  size_t np = (size_t)floor((spec->x_end - spec->x_start) / spec->dr + 0.5) + 1;
  return np * spec->n_lines * (1 + spec->n_radii) * sizeof(float);
}

void wvbi_pavement_surface_free(wvbi_surface *s) {
  if (!s) return;
  wvbi_core_free_large(s->r, s->n_lines * s->n_points * sizeof *s->r);
  wvbi_core_free_large(s->r_filtered, s->n_radii * s->n_lines * s->n_points * sizeof *s->r_filtered);
  free(s);
}

/* Flat joints at A1 (x = 0) and A2 (x = L), the deck raised by the misalignment. */
static void apply_joints(const wvbi_surface_spec *sp, float *r, size_t np) {
  const double half = sp->joint_length / 2, L = sp->deck_length, m = sp->misalignment;
  for (size_t i = 0; i < np; i++) {
    const double x = sp->x_start + (double)i * sp->dr;
    const int on_deck = x >= 0.0 && x <= L;
    const int in_joint = fabs(x) <= half || fabs(x - L) <= half;
    if (in_joint)
      r[i] = on_deck ? (float)m : 0.0f;
    else if (on_deck)
      r[i] += (float)m;
  }
}

/* Spectra of every line for one record: Y[line][k], k = 0..N/2. */
static int synthesise(const wvbi_surface_spec *sp, uint64_t record, size_t nfft, fftw_complex *Y, wvbi_error *err) {
  const size_t nl = sp->n_lines, nh = nfft / 2 + 1;
  const double dn = 1.0 / ((double)nfft * sp->dr);
  size_t *order = malloc(nl * sizeof *order);
  double *G = malloc(nl * nl * sizeof *G);
  double complex *ph = malloc(nl * sizeof *ph);
  gamma_table gt = {0};
  int rc = WVBI_OK;
  if (!order || !G || !ph || gamma_table_make(&gt, sp->waviness)) {
    rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    goto done;
  }
  /* Factorised lines: leeward first, then windward. The same matrix is
   * factorised under every option, so the leeward rows (and lines) are the
   * same bits; full and none then replace the windward lines. */
  size_t nf = 0;
  for (size_t i = 0; i < nl; i++)
    if (!sp->lines[i].windward) order[nf++] = i;
  for (size_t i = 0; i < nl; i++)
    if (sp->lines[i].windward) order[nf++] = i;
  const wvbi_rng_key key =
      wvbi_core_rng_key_make(sp->seed, WVBI_RNG_PAVEMENT, record, wvbi_core_rng_hash_str(sp->road));
  memset(Y, 0, nl * nh * sizeof *Y);
  size_t k1 = (size_t)ceil(sp->n1 / dn - 1e-9), kN = (size_t)floor(sp->nN / dn + 1e-9);
  if (k1 < 1) k1 = 1;
  if (kN > nh - 1) kN = nh - 1;
  for (size_t k = k1; k <= kN; k++) {
    const double n = (double)k * dn;
    const double amp = 0.5 * sqrt(2.0 * wvbi_pavement_psd(sp->gd0, sp->n0, sp->waviness, n) * dn);
    for (size_t a = 0; a < nl; a++)
      ph[a] = cexp(I * 2.0 * M_PI * wvbi_core_rng_uniform(key, line_stream(&sp->lines[a]), k));
    /* Normalised cross-spectral matrix of the factorised lines (lower part). */
    int coupled = 0;
    for (size_t b = 0; b < nf; b++)
      for (size_t a = b; a < nf; a++) {
        double g =
            a == b ? 1.0 : gamma_lookup(&gt, 2.0 * M_PI * n * fabs(sp->lines[order[a]].y - sp->lines[order[b]].y));
        G[a + b * nf] = g;
        if (a != b && g != 0.0) coupled = 1;
      }
    if (coupled) {
      /* Close lines make the matrix nearly singular at low n: a tiny diagonal
       * jitter keeps dpotrf positive (documented in docs/model.md). */
      double jitter = 0.0;
      lapack_int info;
      double *Gc = G;
      for (;;) {
        for (size_t a = 0; a < nf; a++) Gc[a + a * nf] = 1.0 + jitter;
        info = LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', (lapack_int)nf, Gc, (lapack_int)nf);
        if (info == 0 || jitter > 1e-3) break;
        jitter = jitter > 0 ? jitter * 1000.0 : 1e-12;
        /* dpotrf overwrote the lower part: rebuild it before retrying. */
        for (size_t b = 0; b < nf; b++)
          for (size_t a = b + 1; a < nf; a++)
            Gc[a + b * nf] = gamma_lookup(&gt, 2.0 * M_PI * n * fabs(sp->lines[order[a]].y - sp->lines[order[b]].y));
      }
      if (info != 0) {
        rc = wvbi_error_set(err, WVBI_ENUMERIC, "pavement: cross-spectral matrix not positive at n = %g cycles/m", n);
        goto done;
      }
    }
    for (size_t a = 0; a < nf; a++) {
      double complex s = 0.0;
      if (coupled)
        for (size_t b = 0; b <= a; b++) s += G[a + b * nf] * ph[order[b]];
      else
        s = ph[order[a]];
      Y[order[a] * nh + k] = amp * s;
    }
    /* full: windward = its leeward line; none: an independent line. */
    for (size_t i = 0; i < nl && sp->correlation != WVBI_PAVEMENT_ISOTROPIC; i++) {
      if (!sp->lines[i].windward) continue;
      if (sp->correlation == WVBI_PAVEMENT_FULL && sp->lines[i].partner >= 0)
        Y[i * nh + k] = Y[(size_t)sp->lines[i].partner * nh + k];
      else
        Y[i * nh + k] = amp * ph[i];
    }
  }
done:
  free(order);
  free(G);
  free(ph);
  free(gt.g);
  return rc;
}

int wvbi_pavement_surface_generate(const wvbi_surface_spec *sp, uint64_t record, wvbi_surface **out, wvbi_error *err) {
  *out = NULL;
  const size_t np = (size_t)floor((sp->x_end - sp->x_start) / sp->dr + 0.5) + 1;
  const size_t nl = sp->n_lines;
  wvbi_surface *s = calloc(1, sizeof *s);
  if (!s) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  s->n_lines = nl;
  s->n_points = np;
  s->x0 = sp->x_start;
  s->dr = sp->dr;
  s->n_radii = sp->n_radii;
  memcpy(s->radii, sp->radii, sizeof s->radii);
  /* the wheels read the lines at scattered places every step: huge pages
   * where the profiles are large (a peak hour's lines), so that the lookups
   * do not miss the TLB */
  s->r = wvbi_core_alloc_large(nl * np * sizeof *s->r);
  if (s->r) memset(s->r, 0, nl * np * sizeof *s->r);
  if (sp->n_radii) s->r_filtered = wvbi_core_alloc_large(sp->n_radii * nl * np * sizeof *s->r_filtered);
  if (!s->r || (sp->n_radii && !s->r_filtered)) {
    wvbi_pavement_surface_free(s);
    return wvbi_error_set(err, WVBI_ENOMEM, "out of memory for a surface of %zu lines x %zu points", nl, np);
  }
  int rc = WVBI_OK;
  if (sp->gd0 > 0) {
    const size_t nfft = fft_size(np), nh = nfft / 2 + 1;
    fftw_complex *Y = fftw_malloc(nl * nh * sizeof *Y);
    double *buf = fftw_malloc(nfft * sizeof *buf);
    fftw_complex *tmp = fftw_malloc(nh * sizeof *tmp);
    fftw_plan plan = NULL;
    if (!Y || !buf || !tmp)
      rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    else {
      wvbi_core_fftw_lock();
      plan = fftw_plan_dft_c2r_1d((int)nfft, tmp, buf, FFTW_ESTIMATE);
      wvbi_core_fftw_unlock();
    }
    if (!rc) rc = synthesise(sp, record, nfft, Y, err);
    for (size_t l = 0; !rc && l < nl; l++) {
      memcpy(tmp, Y + l * nh, nh * sizeof *tmp); /* c2r destroys its input */
      fftw_execute_dft_c2r(plan, tmp, buf);
      for (size_t i = 0; i < np; i++) s->r[l * np + i] = (float)buf[i];
    }
    if (plan) {
      wvbi_core_fftw_lock();
      fftw_destroy_plan(plan);
      wvbi_core_fftw_unlock();
    }
    fftw_free(Y);
    fftw_free(buf);
    fftw_free(tmp);
  }
  if (rc) {
    wvbi_pavement_surface_free(s);
    return rc;
  }
  for (size_t l = 0; l < nl; l++) {
    apply_joints(sp, s->r + l * np, np);
    for (size_t k = 0; k < sp->n_radii; k++)
      wvbi_pavement_disk_filter(s->r + l * np, np, sp->dr, sp->radii[k], s->r_filtered + (k * nl + l) * np);
  }
  *out = s;
  return WVBI_OK;
}

/* Linear interpolation at u = (x - x0) / dr, constant beyond the ends. */
static inline double elevation_at(const float *r, size_t n, double u) {
  if (u <= 0) return r[0];
  if (u >= (double)(n - 1)) return r[n - 1];
  const size_t i = (size_t)u;
  const double f = u - (double)i;
  return (1.0 - f) * r[i] + f * r[i + 1];
}

static const float *line_profile(const wvbi_surface *s, size_t line, int radius_index) {
  return radius_index < 0 ? s->r + line * s->n_points
                          : s->r_filtered + ((size_t)radius_index * s->n_lines + line) * s->n_points;
}

double wvbi_pavement_surface_elevation(const wvbi_surface *s, size_t line, int radius_index, double x) {
  return elevation_at(line_profile(s, line, radius_index), s->n_points, (x - s->x0) / s->dr);
}

double wvbi_pavement_surface_elevation_slope(const wvbi_surface *s, size_t line, int radius_index, double x,
                                             double *slope) {
  const float *r = line_profile(s, line, radius_index);
  const double u = (x - s->x0) / s->dr;
  *slope = (elevation_at(r, s->n_points, u + 1.0) - elevation_at(r, s->n_points, u - 1.0)) / (2.0 * s->dr);
  return elevation_at(r, s->n_points, u);
}

void wvbi_pavement_surface_prefetch(const wvbi_surface *s, size_t line, int radius_index, double x) {
  const double u = (x - s->x0) / s->dr;
  if (!(u > 1.0 && u < (double)s->n_points - 2.0)) return;
  const float *r = line_profile(s, line, radius_index) + (size_t)u;
  __builtin_prefetch(r - 1); /* the points u - 1 .. u + 2 the lookup reads: one or two cache lines */
  __builtin_prefetch(r + 2);
}

void wvbi_pavement_disk_filter(const float *r, size_t n, double dr, double radius, float *out) {
  if (!(radius > 0)) {
    memcpy(out, r, n * sizeof *r);
    return;
  }
  const long wc = (long)floor(radius / dr + 1e-9);
  /* Drop of the disk rim below its lowest point at offset j: sqrt(R^2 - d^2) - R <= 0. */
  double *c = malloc((size_t)(wc + 1) * sizeof *c);
  if (!c) {
    memcpy(out, r, n * sizeof *r);
    return;
  }
  for (long j = 0; j <= wc; j++) {
    const double d = (double)j * dr;
    c[j] = sqrt(fmax(radius * radius - d * d, 0.0)) - radius;
  }
  for (size_t i = 0; i < n; i++) {
    double best = r[i];
    for (long j = 1; j <= wc; j++) {
      if ((long)i - j >= 0 && r[i - (size_t)j] + c[j] > best) best = r[i - (size_t)j] + c[j];
      if (i + (size_t)j < n && r[i + (size_t)j] + c[j] > best) best = r[i + (size_t)j] + c[j];
    }
    out[i] = (float)best;
  }
  free(c);
}
