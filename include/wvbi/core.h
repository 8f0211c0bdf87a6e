/* wvbi core: status codes, error messages with context, small numerics.
 * Conventions follow SUNDIALS (X-macro status list) and GSL (no hidden state). */
#ifndef WVBI_CORE_H
#define WVBI_CORE_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

/* The library's public functions: exported from libwvbi.so, every other
 * symbol is hidden (-fvisibility=hidden). */
#define WVBI_API __attribute__((visibility("default")))

/* Limits (docs/scenario.md, "Limits"): each gives a clear error, never a truncation. */
#define WVBI_MAX_RECORDS 100000 /* records of a run or sweep */
#define WVBI_MAX_THREADS 1024   /* threads of a sweep */
#define WVBI_MAX_MODES 2000     /* bridge modes kept (the paper keeps 82) */

/* Status codes: 0 success, negative errors. WVBI_EINPUT is bad user input
 * (the CLI exits 2), every other error is a failure while running (exit 1). */
#define WVBI_STATUS_LIST(X)                                                                                            \
  X(WVBI_OK, 0, "success")                                                                                             \
  X(WVBI_EINPUT, -1, "invalid input")                                                                                  \
  X(WVBI_ENOMEM, -2, "out of memory")                                                                                  \
  X(WVBI_EIO, -3, "input/output error")                                                                                \
  X(WVBI_ENUMERIC, -4, "numerical failure")                                                                            \
  X(WVBI_EINTERNAL, -5, "internal error")                                                                              \
  X(WVBI_EEMPTY, -6, "no traffic in the analysis window")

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

/* Sets err (if not NULL) and returns status. printf-style, written as
 * wvbi_core_format_message writes (the C locale, long words shortened). */
WVBI_API int wvbi_error_set(wvbi_error *err, int status, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* A message into buf of n bytes (n >= 16): printf in the C locale, every word
 * (a run without blanks: a path, a quoted value) of more than
 * WVBI_CORE_WORD_MAX bytes shown as its first and last WVBI_CORE_WORD_KEPT
 * bytes around "...", and a message still longer than buf shortened in its
 * middle, so that the reason at its end is never cut. Returns its length. */
#define WVBI_CORE_WORD_MAX 512
#define WVBI_CORE_WORD_KEPT 200
WVBI_API size_t wvbi_core_format_message(char *buf, size_t n, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
WVBI_API size_t wvbi_core_vformat_message(char *buf, size_t n, const char *fmt, va_list ap)
    __attribute__((format(printf, 3, 0)));

/* Numbers from users are decimal (docs/formats.md, "Numbers"): [+-] digits
 * [. digits] (or [+-] . digits), then an optional exponent e|E [+-] digits,
 * read in the C locale whatever the host's. Hexadecimal (0x10, 0x1p4), inf,
 * nan, a decimal comma and blanks are not numbers. The number at the start of
 * s: 0 with *v and *end (after it) set; -1 when s does not start with one;
 * -2 when it is beyond a double's range (overflow, or underflow below
 * DBL_MIN). */
WVBI_API int wvbi_core_parse_number_prefix(const char *s, double *v, const char **end);
/* All of s as one decimal number: as above, -1 also when anything follows it. */
WVBI_API int wvbi_core_parse_number(const char *s, double *v);
/* All of s as a decimal integer: digits with an optional '-' (no '+', no
 * blanks, no 0x), in [lo, hi]: 0, -1 when it is not an integer, -2 when it
 * is one outside [lo, hi]. */
WVBI_API int wvbi_core_parse_integer(const char *s, long long lo, long long hi, long long *v);
/* The same without a sign, in [0, hi]. */
WVBI_API int wvbi_core_parse_unsigned(const char *s, unsigned long long hi, unsigned long long *v);

/* printf in the C locale ('.' before the decimals) whatever the calling
 * thread's or the process's locale: the thread's locale is the C one for the
 * call only (uselocale), the process's is never changed (no setlocale). */
WVBI_API int wvbi_core_snprintf(char *buf, size_t n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
WVBI_API int wvbi_core_vsnprintf(char *buf, size_t n, const char *fmt, va_list ap)
    __attribute__((format(printf, 3, 0)));
WVBI_API int wvbi_core_fprintf(FILE *f, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
WVBI_API int wvbi_core_vfprintf(FILE *f, const char *fmt, va_list ap) __attribute__((format(printf, 2, 0)));
/* fn(ctx) with the calling thread in the C locale: around a library that
 * reads numbers in the thread's locale (libcyaml's strtod). Returns fn's. */
WVBI_API int wvbi_core_in_c_locale(int (*fn)(void *ctx), void *ctx);

/* Index i of the segment [x[i], x[i+1]] holding xq in a strictly increasing
 * grid of n >= 2 points, clamped to [0, n-2]. Bisection, O(log n). */
WVBI_API size_t wvbi_core_find_segment(const double *x, size_t n, double xq);
/* The same segment, looked for first at hint and its neighbours (a point that
 * moves little between calls), else by bisection. */
WVBI_API size_t wvbi_core_find_segment_near(const double *x, size_t n, double xq, size_t hint);

/* Linear interpolation of y(x) at xq; constant extrapolation outside. */
WVBI_API double wvbi_core_interp_linear(const double *x, const double *y, size_t n, double xq);

/* Reads a whole text file of at most WVBI_CORE_MAX_FILE_BYTES; caller frees.
 * NULL on failure with err set: a missing file, a folder or a larger file is
 * an input error, a read error an I/O error with its reason. */
#define WVBI_CORE_MAX_FILE_BYTES ((size_t)1 << 30)
WVBI_API char *wvbi_core_read_file(const char *path, size_t *len, wvbi_error *err);
/* A large array read at scattered places (wind records, road profiles): from
 * 32 MiB on, 2 MiB-aligned and advised as transparent huge pages where Linux
 * has them, so that lookups do not miss the TLB; not zeroed (possibly a block
 * freed before, with its old values). NULL when out of memory. Released by
 * wvbi_core_free_large with the same size (or by free(), without reuse). */
WVBI_API void *wvbi_core_alloc_large(size_t bytes);
/* Releases a block of wvbi_core_alloc_large(bytes); a block of 32 MiB or more
 * is kept (a few at most) for the next allocation of the same size, which
 * then finds its pages in memory; an allocation of another size frees the
 * kept ones first. */
WVBI_API void wvbi_core_free_large(void *p, size_t bytes);
/* Frees the kept blocks (at the end of a sweep). */
WVBI_API void wvbi_core_large_release(void);
/* The same for at most max bytes; a larger file is the input error
 * "PATH: larger than MAX bytes, the limit of WHAT". */
WVBI_API char *wvbi_core_read_file_max(const char *path, size_t max, const char *what, size_t *len, wvbi_error *err);

/* Joins dir and a relative path (absolute paths are returned copied). Caller frees. */
WVBI_API char *wvbi_core_path_join(const char *dir, const char *path);

/* Directory part of a path ("." when none). Caller frees. */
WVBI_API char *wvbi_core_dirname(const char *path);

/* Creates a directory and its parents (mkdir -p). */
WVBI_API int wvbi_core_mkdir_p(const char *path, wvbi_error *err);

/* Removes a folder of files (a run's scratch folder): its files, then it. */
WVBI_API void wvbi_core_remove_dir(const char *dir);

/* The folder of built-in tables (vehicle files, comfort curves, plot
 * templates): the WVBI_DATA environment variable, else share/wvbi of the
 * installation the program or libwvbi.so belongs to (../share/wvbi next to
 * bin/ or lib/), or <build>/share/wvbi in the build tree. */
WVBI_API const char *wvbi_core_data_dir(void);

/* The library's version, e.g. "0.1.0". */
WVBI_API const char *wvbi_version(void);

/* A list of numbers >= 0 written "A:B:STEP" or "x1,x2,...": at most max into
 * v[0..*n-1] (A:B:STEP gives A + i STEP). Returns 0, -1 when malformed or
 * empty, -2 when there would be more than max values (nothing is dropped). */
WVBI_API int wvbi_core_parse_list(const char *text, double *v, size_t *n, size_t max);

/* Relative distance below which two values of one axis count as one: results
 * print them alike (cases.csv, folder keys), so they would be indistinguishable. */
#define WVBI_AXIS_REL_TOL 1e-9

/* The values of one axis each once: 0 when they are, 1 when x[*j] equals
 * x[*i] (i < j), 2 when they differ by less than WVBI_AXIS_REL_TOL relative. */
WVBI_API int wvbi_core_axis_distinct(const double *x, size_t n, size_t *i, size_t *j);

/* A 128-bit content hash (two 64-bit FNV-style lanes, finalised by
 * SplitMix64): results are keyed by what determines them, never by a name. */
typedef struct wvbi_hash {
  uint64_t a, b;
} wvbi_hash;

WVBI_API void wvbi_core_hash_init(wvbi_hash *h);
WVBI_API void wvbi_core_hash_bytes(wvbi_hash *h, const void *p, size_t n);
/* A text with its length (so that "ab","c" and "a","bc" differ). */
WVBI_API void wvbi_core_hash_str(wvbi_hash *h, const char *s);
/* A number by its 17 significant digits. */
WVBI_API void wvbi_core_hash_double(wvbi_hash *h, double v);
/* The bytes of a file. */
WVBI_API int wvbi_core_hash_file(wvbi_hash *h, const char *path, wvbi_error *err);
/* 32 hexadecimal digits and a NUL. */
WVBI_API void wvbi_core_hash_hex(const wvbi_hash *h, char out[33]);

/* A 2 x 64-bit digest of bytes (two-seed XXH64, ~10 x faster than
 * wvbi_core_hash_bytes): what a large input (a recording) is keyed by.
 * Streaming: init, add in any pieces, final gives the digest of all of them. */
typedef struct wvbi_digest {
  uint64_t v[2][4];
  unsigned char tail[32];
  size_t n_tail;
  uint64_t len;
} wvbi_digest;

WVBI_API void wvbi_core_digest_init(wvbi_digest *d);
WVBI_API void wvbi_core_digest_add(wvbi_digest *d, const void *p, size_t n);
WVBI_API void wvbi_core_digest_final(const wvbi_digest *d, uint64_t out[2]);
WVBI_API void wvbi_core_digest(const void *p, size_t n, uint64_t out[2]);
/* The digest of a file's bytes and their number, read in pieces. */
WVBI_API int wvbi_core_digest_file(const char *path, uint64_t out[2], size_t *len, wvbi_error *err);

/* The version of the physics: bumped by every change that changes results, so
 * that analyses of an earlier version are never reused (tests/golden checks
 * that the golden results and this number change together). */
#define WVBI_PHYSICS_VERSION 9

/* A string printf-formatted into memory of its own size (caller frees), or
 * NULL when out of memory: for names and paths of any length. */
WVBI_API char *wvbi_core_format(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* Monotonic wall-clock time [s] (for timings and progress). */
WVBI_API double wvbi_core_now(void);

/* Around every FFTW plan creation and destruction: FFTW's planner is shared by
 * the process and not thread-safe, so the library's threads take turns
 * (callers need not make it thread-safe). */
WVBI_API void wvbi_core_fftw_lock(void);
WVBI_API void wvbi_core_fftw_unlock(void);

/* Starts argv[0] (searched on PATH when it has no '/') without fork
 * (src/core/spawn.c: fork would run OpenBLAS's fork handler, which stops its
 * threads under another thread's call): in folder dir (NULL: this process's),
 * its stdout and stderr into the file log (relative to dir; NULL: its stdout
 * to this process's stderr). The program runs in its own process group and
 * is killed when the thread that started it ends (PR_SET_PDEATHSIG; a SIGKILL
 * of the process included): that thread waits for it with
 * wvbi_core_spawn_wait. Returns 0 with *pid set, or an errno (ENOENT: no such
 * program, or no folder dir; EAGAIN: 256 programs running already). */
WVBI_API int wvbi_core_spawn(char *const argv[], const char *dir, const char *log, long *pid);
/* Waits for a program of wvbi_core_spawn (through EINTR): 0 with *status as
 * waitpid gives it (status may be NULL), EINTR when wvbi_core_children_stop
 * stopped it (an interruption, not a failure of the program), else an errno. */
WVBI_API int wvbi_core_spawn_wait(long pid, int *status);
/* Sends sig to the process group of every program of wvbi_core_spawn still
 * running (and of one being started meanwhile); their waits return EINTR.
 * Returns how many were signalled. Async-signal-safe: for a program's
 * SIGINT and SIGTERM handlers (the library installs none, and programs
 * started later run as usual). */
WVBI_API int wvbi_core_children_stop(int sig);

/* Forward DFTs X_k = sum_n x_n e^{-2 pi i n k / n} (k = 0 .. n/2) of `count`
 * real records of length n, record r at x + r ldx, its transform as re, im
 * pairs at X + r ldX (ldX >= 2 (n/2 + 1) doubles). As fast for any n as for
 * a smooth one: FFTW directly when n's prime factors are at most 13,
 * Bluestein's chirp convolution otherwise (src/core/dft.c). Deterministic. */
WVBI_API int wvbi_core_dft_r2c(size_t n, size_t count, const double *x, size_t ldx, double *X, size_t ldX,
                               wvbi_error *err);

/* The same transforms with their set-up (plans, Bluestein's chirp and its
 * spectrum) made once for a length n >= 1 and reused: the same bits as
 * wvbi_core_dft_r2c. A handle is used by one thread at a time (creating and
 * freeing are thread-safe). */
typedef struct wvbi_core_dft wvbi_core_dft;
WVBI_API int wvbi_core_dft_create(size_t n, wvbi_core_dft **out, wvbi_error *err);
WVBI_API void wvbi_core_dft_exec(wvbi_core_dft *d, size_t count, const double *x, size_t ldx, double *X, size_t ldX);
WVBI_API size_t wvbi_core_dft_length(const wvbi_core_dft *d);
WVBI_API void wvbi_core_dft_free(wvbi_core_dft *d);

#endif
