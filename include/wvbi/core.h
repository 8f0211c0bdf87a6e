/* wvbi core: status codes, error messages with context, small numerics.
 * Conventions follow SUNDIALS (X-macro status list) and GSL (no hidden state). */
#ifndef WVBI_CORE_H
#define WVBI_CORE_H

#include <stddef.h>

/* The library's public functions: exported from libwvbi.so, every other
 * symbol is hidden (-fvisibility=hidden). */
#define WVBI_API __attribute__((visibility("default")))

/* Status codes: 0 success, negative errors. WVBI_EINPUT is bad user input
 * (the CLI exits 2), every other error is a failure while running (exit 1). */
#define WVBI_STATUS_LIST(X)                                   \
  X(WVBI_OK, 0, "success")                                    \
  X(WVBI_EINPUT, -1, "invalid input")                         \
  X(WVBI_ENOMEM, -2, "out of memory")                         \
  X(WVBI_EIO, -3, "input/output error")                       \
  X(WVBI_ENUMERIC, -4, "numerical failure")                   \
  X(WVBI_EINTERNAL, -5, "internal error")

enum wvbi_status {
#define WVBI_X_ENUM(name, code, text) name = code,
  WVBI_STATUS_LIST(WVBI_X_ENUM)
#undef WVBI_X_ENUM
};

WVBI_API const char *wvbi_status_str(int status);

/* An error: the status and a message with context (file:line:col: key: ...).
 * Fallible functions take a `wvbi_error *` (may be NULL) as last argument. */
typedef struct wvbi_error {
  int status;
  char msg[4096];
} wvbi_error;

/* Sets err (if not NULL) and returns status. printf-style. */
WVBI_API int wvbi_error_set(wvbi_error *err, int status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Index i of the segment [x[i], x[i+1]] holding xq in a strictly increasing
 * grid of n >= 2 points, clamped to [0, n-2]. Bisection, O(log n). */
WVBI_API size_t wvbi_core_find_segment(const double *x, size_t n, double xq);

/* Linear interpolation of y(x) at xq; constant extrapolation outside. */
WVBI_API double wvbi_core_interp_linear(const double *x, const double *y, size_t n, double xq);

/* Reads a whole text file of at most WVBI_CORE_MAX_FILE_BYTES; caller frees.
 * NULL on failure with err set: a missing file, a folder or a larger file is
 * an input error, a read error an I/O error with its reason. */
#define WVBI_CORE_MAX_FILE_BYTES ((size_t)1 << 30)
WVBI_API char *wvbi_core_read_file(const char *path, size_t *len, wvbi_error *err);
/* The same for at most max bytes; a larger file is the input error
 * "PATH: larger than MAX bytes, the limit of WHAT". */
WVBI_API char *wvbi_core_read_file_max(const char *path, size_t max, const char *what, size_t *len,
                                       wvbi_error *err);

/* Joins dir and a relative path (absolute paths are returned copied). Caller frees. */
WVBI_API char *wvbi_core_path_join(const char *dir, const char *path);

/* Directory part of a path ("." when none). Caller frees. */
WVBI_API char *wvbi_core_dirname(const char *path);

/* Creates a directory and its parents (mkdir -p). */
WVBI_API int wvbi_core_mkdir_p(const char *path, wvbi_error *err);

/* The folder of built-in tables (vehicle files, comfort curves, plot
 * templates): the WVBI_DATA environment variable, else share/wvbi of the
 * installation the program or libwvbi.so belongs to (../share/wvbi next to
 * bin/ or lib/), or <build>/share/wvbi in the build tree. */
WVBI_API const char *wvbi_core_data_dir(void);

/* The library's version, e.g. "0.1.0". */
WVBI_API const char *wvbi_version(void);

/* A list of numbers >= 0 written "A:B:STEP" or "x1,x2,...": at most max into
 * v[0..*n-1]. Returns 0, or -1 when malformed or empty. */
WVBI_API int wvbi_core_parse_list(const char *text, double *v, size_t *n, size_t max);

/* Monotonic wall-clock time [s] (for timings and progress). */
WVBI_API double wvbi_core_now(void);

/* Around every FFTW plan creation and destruction: FFTW's planner is shared by
 * the process and not thread-safe, so the library's threads take turns
 * (callers need not make it thread-safe). */
WVBI_API void wvbi_core_fftw_lock(void);
WVBI_API void wvbi_core_fftw_unlock(void);

#endif
