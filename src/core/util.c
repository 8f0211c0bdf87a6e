/* Small numerics and file helpers shared by every module. */
#define _GNU_SOURCE /* dladdr */
#include "wvbi/core.h"

#include <dlfcn.h>
#ifdef __linux__
#include <sys/mman.h>
#endif
#include <limits.h>
#include <stdint.h>
#include <unistd.h>

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

size_t wvbi_core_find_segment(const double *x, size_t n, double xq) {
  if (n < 2 || xq <= x[0]) return 0;
  if (xq >= x[n - 1]) return n - 2;
  size_t lo = 0, hi = n - 1; /* invariant x[lo] <= xq < x[hi] */
  while (hi - lo > 1) {
    size_t mid = lo + (hi - lo) / 2;
    if (x[mid] <= xq)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

size_t wvbi_core_find_segment_near(const double *x, size_t n, double xq, size_t hint) {
  if (n < 3) return wvbi_core_find_segment(x, n, xq);
  const size_t last = n - 2;
  for (size_t i = hint > 0 ? hint - 1 : 0; i <= hint + 1 && i <= last; i++)
    if ((i == 0 || xq >= x[i]) && (i == last || xq < x[i + 1])) return i; /* as wvbi_core_find_segment */
  return wvbi_core_find_segment(x, n, xq);
}

double wvbi_core_interp_linear(const double *x, const double *y, size_t n, double xq) {
  if (n == 1) return y[0];
  if (xq <= x[0]) return y[0];
  if (xq >= x[n - 1]) return y[n - 1];
  size_t i = wvbi_core_find_segment(x, n, xq);
  double t = (xq - x[i]) / (x[i + 1] - x[i]);
  return y[i] + t * (y[i + 1] - y[i]);
}

/* The file at path opened for reading, or NULL with the error set. */
static FILE *open_input(const char *path, wvbi_error *err) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    wvbi_error_set(err, WVBI_EINPUT, "%s: cannot open: %s", path, strerror(errno));
    return NULL;
  }
  /* fopen opens a folder and fread then fails: say what was found */
  struct stat st;
  if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
    fclose(f);
    wvbi_error_set(err, WVBI_EINPUT, "%s: a folder, expected a file", path);
    return NULL;
  }
  return f;
}

char *wvbi_core_read_file_max(const char *path, size_t max, const char *what, size_t *len, wvbi_error *err) {
  FILE *f = open_input(path, err);
  if (!f) return NULL;
  struct stat st;
  /* a regular file in one read (the size and the byte after it, to see the end); others grow */
  size_t cap = 4096, n = 0;
  if (fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0 && (uintmax_t)st.st_size < max)
    cap = (size_t)st.st_size + 2;
  char *buf = malloc(cap);
  while (buf && n <= max) {
    size_t got = fread(buf + n, 1, cap - n - 1, f);
    n += got;
    if (n < cap - 1) break;
    char *nb = realloc(buf, cap * 2);
    if (!nb) {
      free(buf);
      buf = NULL;
      break;
    }
    buf = nb;
    cap *= 2;
  }
  const int bad = ferror(f), e = errno;
  fclose(f);
  if (!buf) {
    wvbi_error_set(err, WVBI_ENOMEM, "%s: out of memory", path);
    return NULL;
  }
  if (bad || n > max) {
    free(buf);
    if (bad)
      wvbi_error_set(err, WVBI_EIO, "%s: cannot read: %s", path, strerror(e));
    else
      wvbi_error_set(err, WVBI_EINPUT, "%s: larger than %zu bytes, the limit of %s", path, max, what);
    return NULL;
  }
  buf[n] = '\0';
  if (len) *len = n;
  return buf;
}

char *wvbi_core_read_file(const char *path, size_t *len, wvbi_error *err) {
  return wvbi_core_read_file_max(path, WVBI_CORE_MAX_FILE_BYTES, "an input file", len, err);
}

int wvbi_core_digest_file(const char *path, uint64_t out[2], size_t *len, wvbi_error *err) {
  FILE *f = open_input(path, err);
  if (!f) return WVBI_EINPUT; /* cannot open, or a folder */
  enum { PIECE = 1 << 20 };   /* read in pieces: a recording is never whole in memory */
  unsigned char *buf = malloc(PIECE);
  if (!buf) {
    fclose(f);
    return wvbi_error_set(err, WVBI_ENOMEM, "%s: out of memory", path);
  }
  wvbi_digest d;
  wvbi_core_digest_init(&d);
  size_t got;
  while ((got = fread(buf, 1, PIECE, f)) > 0) wvbi_core_digest_add(&d, buf, got);
  const int bad = ferror(f), e = errno;
  fclose(f);
  free(buf);
  if (bad) return wvbi_error_set(err, WVBI_EIO, "%s: cannot read: %s", path, strerror(e));
  wvbi_core_digest_final(&d, out);
  if (len) *len = (size_t)d.len;
  return WVBI_OK;
}

char *wvbi_core_path_join(const char *dir, const char *path) {
  if (path[0] == '/' || !dir || !dir[0] || strcmp(dir, ".") == 0) return strdup(path);
  size_t n = strlen(dir) + strlen(path) + 2;
  char *out = malloc(n);
  if (out) snprintf(out, n, "%s/%s", dir, path);
  return out;
}

char *wvbi_core_dirname(const char *path) {
  const char *slash = strrchr(path, '/');
  if (!slash) return strdup(".");
  if (slash == path) return strdup("/");
  return strndup(path, (size_t)(slash - path));
}

int wvbi_core_mkdir_p(const char *path, wvbi_error *err) {
  char *tmp = strdup(path);
  if (!tmp) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  for (char *p = tmp + 1;; p++) {
    if (*p == '/' || *p == '\0') {
      char c = *p;
      *p = '\0';
      if (mkdir(tmp, 0777) != 0 && errno != EEXIST) {
        int e = errno;
        free(tmp);
        return wvbi_error_set(err, WVBI_EIO, "%s: cannot create directory: %s", path, strerror(e));
      }
      *p = c;
      if (c == '\0') break;
    }
  }
  free(tmp);
  return WVBI_OK;
}

void wvbi_core_remove_dir(const char *dir) {
  DIR *d = opendir(dir);
  if (!d) return;
  char path[PATH_MAX + 256];
  for (struct dirent *e; (e = readdir(d));)
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
      snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
      unlink(path);
    }
  closedir(d);
  rmdir(dir);
}

/* <dir of path>/<rel> when it holds the data (a vehicle file as the marker). */
static int data_at(const char *path, const char *rel, char *out, size_t n) {
  char dir[PATH_MAX];
  if (!path || !path[0] || !realpath(path, dir)) return 0;
  char *slash = strrchr(dir, '/');
  if (!slash) return 0;
  *slash = '\0';
  char probe[PATH_MAX + 160];
  snprintf(out, n, "%s/%s", dir, rel);
  snprintf(probe, sizeof probe, "%s/vehicles/truck12.yaml", out);
  return access(probe, R_OK) == 0;
}

static char data_dir[PATH_MAX + 64];
static pthread_once_t data_once = PTHREAD_ONCE_INIT;

/* Where the program or the shared library is: the data is installed at
 * ../share/wvbi from either (the relative paths of GNUInstallDirs), and the
 * build tree links <build>/share/wvbi to the source data. */
static void find_data(void) {
  char exe[PATH_MAX] = "";
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  exe[n > 0 ? n : 0] = '\0';
  Dl_info info;
  const char *lib = dladdr((const void *)data_dir, &info) && info.dli_fname ? info.dli_fname : NULL;
  const char *from[4][2] = {
      {lib, WVBI_DATA_FROM_LIB}, {exe, WVBI_DATA_FROM_BIN}, {exe, "share/wvbi"}, {exe, "../share/wvbi"}};
  for (int k = 0; k < 4; k++)
    if (data_at(from[k][0], from[k][1], data_dir, sizeof data_dir)) return;
  data_dir[0] = '\0';
}

const char *wvbi_core_data_dir(void) {
  const char *env = getenv("WVBI_DATA");
  if (env && env[0]) return env;
  pthread_once(&data_once, find_data);
  return data_dir[0] ? data_dir
                     : "/nonexistent/wvbi-data (set WVBI_DATA to the folder of vehicles/, comfort/, gnuplot/)";
}

const char *wvbi_version(void) { return WVBI_VERSION; }

char *wvbi_core_format(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  const int n = wvbi_core_vsnprintf(NULL, 0, fmt, ap); /* numbers in the C locale */
  va_end(ap);
  char *s = n >= 0 ? malloc((size_t)n + 1) : NULL;
  if (!s) return NULL;
  va_start(ap, fmt);
  wvbi_core_vsnprintf(s, (size_t)n + 1, fmt, ap);
  va_end(ap);
  return s;
}

double wvbi_core_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* FFTW's planner is one per process and not thread-safe (only fftw_execute
 * is): the library's threads take turns. */
static pthread_mutex_t fftw_planner = PTHREAD_MUTEX_INITIALIZER;

void wvbi_core_fftw_lock(void) { pthread_mutex_lock(&fftw_planner); }
void wvbi_core_fftw_unlock(void) { pthread_mutex_unlock(&fftw_planner); }

int wvbi_core_parse_list(const char *t, double *v, size_t *n, size_t max) {
  double x[3];
  const char *p = t, *end = t;
  *n = 0;
  if (strchr(t, ':')) { /* A:B:STEP, all of it */
    for (int k = 0; k < 3; k++, p = end + 1)
      if (wvbi_core_parse_number_prefix(p, &x[k], &end) || *end != (k < 2 ? ':' : '\0')) return -1;
    const double a = x[0], b = x[1], c = x[2];
    if (!(c > 0) || b < a || a < 0) return -1;
    const double steps = floor((b - a) / c + 1e-9);
    if (steps + 1 > (double)max) return -2;
    for (size_t i = 0; i <= (size_t)steps; i++) v[(*n)++] = a + (double)i * c;
    return *n ? 0 : -1;
  }
  while (*p) {
    if (wvbi_core_parse_number_prefix(p, &x[0], &end) || x[0] < 0) return -1;
    if (*n == max) return -2;
    v[(*n)++] = x[0];
    if (*end == ',' && end[1])
      p = end + 1;
    else if (*end == '\0')
      break;
    else
      return -1;
  }
  return *n ? 0 : -1;
}

int wvbi_core_axis_distinct(const double *x, size_t n, size_t *i, size_t *j) {
  for (size_t b = 1; b < n; b++)
    for (size_t a = 0; a < b; a++)
      if (x[a] == x[b] || fabs(x[a] - x[b]) < WVBI_AXIS_REL_TOL * fmax(fabs(x[a]), fabs(x[b]))) {
        *i = a;
        *j = b;
        return x[a] == x[b] ? 1 : 2;
      }
  return 0;
}

void wvbi_core_hash_init(wvbi_hash *h) {
  h->a = 0xcbf29ce484222325ull;
  h->b = 0x6a09e667f3bcc909ull;
}

void wvbi_core_hash_bytes(wvbi_hash *h, const void *p, size_t n) {
  const unsigned char *c = p;
  for (size_t i = 0; i < n; i++) {
    h->a = (h->a ^ c[i]) * 0x100000001b3ull;
    h->b = (h->b + c[i] + 1) * 0x9e3779b97f4a7c15ull;
    h->b ^= h->b >> 29;
  }
}

void wvbi_core_hash_str(wvbi_hash *h, const char *s) {
  const uint64_t n = s ? strlen(s) : 0;
  wvbi_core_hash_bytes(h, &n, sizeof n);
  if (n) wvbi_core_hash_bytes(h, s, n);
}

void wvbi_core_hash_double(wvbi_hash *h, double v) {
  char b[40];
  wvbi_core_snprintf(b, sizeof b, "%.17g", v); /* the same key in any host locale */
  wvbi_core_hash_str(h, b);
}

int wvbi_core_hash_file(wvbi_hash *h, const char *path, wvbi_error *err) {
  size_t len = 0;
  char *text = wvbi_core_read_file(path, &len, err);
  if (!text) return err ? err->status : WVBI_EIO;
  wvbi_core_hash_str(h, "file");
  wvbi_core_hash_bytes(h, &len, sizeof len);
  wvbi_core_hash_bytes(h, text, len);
  free(text);
  return WVBI_OK;
}

static uint64_t splitmix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

void wvbi_core_hash_hex(const wvbi_hash *h, char out[33]) {
  snprintf(out, 33, "%016llx%016llx", (unsigned long long)splitmix(h->a ^ splitmix(h->b)),
           (unsigned long long)splitmix(h->b + h->a));
}

#define HUGE_PAGE ((size_t)2 << 20) /* transparent huge page of x86-64 and arm64 (4 KiB base pages) */
#define HUGE_MIN ((size_t)32 << 20) /* from this size in huge pages (rounding wastes < 6 %) */

/* Freed large blocks kept for the next allocation of the same size: a sweep
 * makes a wind record of the same size for every (U, record), and faulting in
 * and zeroing a fresh 238 MB block cost 0.09 s of a record's 0.32 s on the
 * benchmark VM (perf: clear_page and the paravirtualised page faults). An
 * allocation of another size releases every kept block first, so no more
 * memory is held than without them while blocks are in use. */
#define KEPT_MAX 8
static struct kept_block {
  void *p;
  size_t bytes;
} kept[KEPT_MAX];
static size_t n_kept;
static pthread_mutex_t kept_lock = PTHREAD_MUTEX_INITIALIZER;

static size_t large_rounded(size_t bytes) { return (bytes + HUGE_PAGE - 1) / HUGE_PAGE * HUGE_PAGE; }

/* The kept blocks taken out under the lock (freed by the caller, outside it). */
static size_t kept_take_all(struct kept_block *out) {
  const size_t n = n_kept;
  memcpy(out, kept, n * sizeof *out);
  n_kept = 0;
  return n;
}

/* The advice is only that: failing it leaves ordinary pages. */
void *wvbi_core_alloc_large(size_t bytes) {
  if (bytes < HUGE_MIN) return malloc(bytes + 1); /* + 1: no NULL for an empty array */
  const size_t rounded = large_rounded(bytes);
  void *p = NULL;
  struct kept_block drop[KEPT_MAX];
  size_t n_drop = 0;
  pthread_mutex_lock(&kept_lock);
  for (size_t i = 0; i < n_kept && !p; i++)
    if (kept[i].bytes == rounded) {
      p = kept[i].p;
      kept[i] = kept[--n_kept];
    }
  if (!p) n_drop = kept_take_all(drop);
  pthread_mutex_unlock(&kept_lock);
  for (size_t i = 0; i < n_drop; i++) free(drop[i].p);
  if (p) return p;
  p = aligned_alloc(HUGE_PAGE, rounded);
#ifdef MADV_HUGEPAGE
  if (p) (void)madvise(p, rounded, MADV_HUGEPAGE);
#endif
  return p;
}

void wvbi_core_free_large(void *p, size_t bytes) {
  if (p && bytes >= HUGE_MIN) {
    pthread_mutex_lock(&kept_lock);
    if (n_kept < KEPT_MAX) {
      kept[n_kept].p = p;
      kept[n_kept++].bytes = large_rounded(bytes);
      p = NULL;
    }
    pthread_mutex_unlock(&kept_lock);
  }
  free(p);
}

void wvbi_core_large_release(void) {
  struct kept_block drop[KEPT_MAX];
  pthread_mutex_lock(&kept_lock);
  const size_t n = kept_take_all(drop);
  pthread_mutex_unlock(&kept_lock);
  for (size_t i = 0; i < n; i++) free(drop[i].p);
}
