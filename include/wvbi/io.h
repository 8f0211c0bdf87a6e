/* wvbi io: CSV tables (libcsv) read and written atomically, YAML input
 * within limits and checked against a schema with the keys' positions, text
 * files, and gnuplot started without a shell. */
#ifndef WVBI_IO_H
#define WVBI_IO_H

#include <stdio.h>

#include "wvbi/core.h"

/* A CSV file read whole: a header row and data rows of text fields. */
typedef struct wvbi_csv_table {
  char *path;
  size_t n_cols; /* Columns of the header. */
  char **header;
  size_t n_rows; /* Data rows. */
  char ***rows;  /* rows[r][c], every row has n_cols fields. */
  size_t *line;  /* Line number of each data row in the file (1-based). */
  void *pool;    /* The memory of the fields and rows (owned; freed with the table). */
} wvbi_csv_table;

/* Reads a CSV file with a header. Rows with a different number of fields are
 * an error naming the line. */
WVBI_API int wvbi_io_csv_read(const char *path, wvbi_csv_table *t, wvbi_error *err);
WVBI_API void wvbi_io_csv_table_free(wvbi_csv_table *t);
/* The rows of CSV text buf[0..len) (a file's bytes, named path in the
 * messages) one by one, the header first (lines that start with # before it
 * are comments: a recording's key): row(ctx, line, fields, n) with the
 * line the row starts on and its n NUL-terminated fields, valid during the
 * call; a nonzero return is out of memory. The same checks and messages as
 * wvbi_io_csv_read (which reads through it), reported after the last row:
 * a caller that checks rows itself reports its own errors only when this
 * returns WVBI_OK. */
typedef int (*wvbi_csv_row_fn)(void *ctx, size_t line, char **fields, size_t n);
WVBI_API int wvbi_io_csv_scan(const char *path, const char *buf, size_t len, wvbi_csv_row_fn row, void *ctx,
                              wvbi_error *err);
/* Column index of a header name, -1 when absent. */
WVBI_API long wvbi_io_csv_column(const wvbi_csv_table *t, const char *name);
/* s as a decimal number (wvbi_core_parse_number; blanks around it allowed): 0, or -1 when it is not one. */
WVBI_API int wvbi_io_csv_parse_double(const char *s, double *out);
/* Parses field (r, c) as a decimal number; error names file, line and column. */
WVBI_API int wvbi_io_csv_get_double(const wvbi_csv_table *t, size_t r, size_t c, double *out, wvbi_error *err);

/* A CSV file written to PATH.tmp and renamed to PATH on close, so a result
 * file appears complete or not at all. */
typedef struct wvbi_csv_writer {
  FILE *f;
  char *path;
  char *tmp_path;
  size_t col; /* Fields written in the current row. */
  size_t row; /* Rows written. */
  int failed; /* a non-finite number was given: the file is refused at close */
  size_t bad_row, bad_col;
} wvbi_csv_writer;

WVBI_API int wvbi_io_csv_open(wvbi_csv_writer *w, const char *path, wvbi_error *err);
WVBI_API void wvbi_io_csv_field_str(wvbi_csv_writer *w, const char *s);
/* %.17g: doubles round-trip exactly. */
WVBI_API void wvbi_io_csv_field_double(wvbi_csv_writer *w, double v);
/* Shorter form (%.*g) for large tables that need no exact round trip. */
WVBI_API void wvbi_io_csv_field_double_prec(wvbi_csv_writer *w, double v, int digits);
WVBI_API void wvbi_io_csv_field_long(wvbi_csv_writer *w, long v);
WVBI_API void wvbi_io_csv_end_row(wvbi_csv_writer *w);
/* A line "# text" before the header (wvbi_io_csv_scan passes over it);
 * nothing once a field is written, or when text holds a line break. */
WVBI_API void wvbi_io_csv_comment(wvbi_csv_writer *w, const char *text);
/* Flushes, closes and renames into place. On error (a write failed, or a
 * non-finite number was given: no result file ever holds NaN or inf) the
 * temporary is removed and the error names the file. */
WVBI_API int wvbi_io_csv_close(wvbi_csv_writer *w, wvbi_error *err);
/* Abandons the file: removes the temporary, leaves no output. */
WVBI_API void wvbi_io_csv_abort(wvbi_csv_writer *w);

/* A YAML file (scenario, vehicle file) read whole within the limits of
 * docs/scenario.md, "Limits": at most WVBI_YAML_MAX_BYTES, collections nested
 * at most WVBI_YAML_MAX_DEPTH deep (error "PATH:LINE:COL: nested deeper than
 * 64 levels, the limit of WHAT"). Caller frees. */
#define WVBI_YAML_MAX_BYTES ((size_t)1 << 20)
#define WVBI_YAML_MAX_DEPTH 64
WVBI_API char *wvbi_io_yaml_read(const char *path, const char *what, size_t *len, wvbi_error *err);

/* The positioned YAML checker (docs/design.md, "Scenario checking"): a
 * document walked alongside the libcyaml schema its loader will use, with the
 * position of every key path, so that each error reads
 * "file:line:col: key: message" (libcyaml names neither the file nor the full
 * key path). The schema and config arguments are libcyaml's
 * (const cyaml_schema_value_t *, const cyaml_config_t *), passed untyped so
 * that this header needs no libcyaml; the keys are opaque. */
typedef struct wvbi_io_yaml_keys wvbi_io_yaml_keys;

/* Parses text (named file in the messages, copied), records the position of
 * every key path and checks it against the schema: syntax, unknown keys,
 * types, required keys, list lengths. The errors stay in the keys, for the
 * caller to add its own (wvbi_io_yaml_error) and report all at once. NULL
 * when out of memory; freed with wvbi_io_yaml_keys_free. */
WVBI_API wvbi_io_yaml_keys *wvbi_io_yaml_index(const char *file, const char *text, size_t len, const void *schema);
/* The same as a status: WVBI_OK with the keys in *keys, or WVBI_EINPUT with
 * the errors in err, one a line (the last without its line break), *keys NULL. */
WVBI_API int wvbi_io_yaml_check(const char *file, const char *text, size_t len, const void *schema,
                                wvbi_io_yaml_keys **keys, wvbi_error *err);
/* Adds "file:line:col: key: message" at the key's place (its nearest parent
 * written, else 1:1). */
WVBI_API void wvbi_io_yaml_error(wvbi_io_yaml_keys *keys, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* The number of errors, and their messages one a line (the first 11, then
 * "FILE: more errors not shown"; NULL: none kept). */
WVBI_API size_t wvbi_io_yaml_errors(const wvbi_io_yaml_keys *keys);
WVBI_API const char *wvbi_io_yaml_messages(const wvbi_io_yaml_keys *keys);
/* The position of a key path, or of its nearest parent written, else 1:1. */
WVBI_API void wvbi_io_yaml_pos(const wvbi_io_yaml_keys *keys, const char *key, int *line, int *col);
/* The position of key[0..key_len) itself (no parent): 1, or 0 when absent. */
WVBI_API int wvbi_io_yaml_find(const wvbi_io_yaml_keys *keys, const char *key, size_t key_len, int *line, int *col);
WVBI_API void wvbi_io_yaml_keys_free(wvbi_io_yaml_keys *keys);
/* cyaml_load_data(text, len, config, schema, out) in the C locale: libcyaml
 * reads floats with strtod in the thread's locale, so a host in a
 * decimal-comma locale had "0.5" read as 0. Returns libcyaml's cyaml_err_t. */
WVBI_API int wvbi_io_yaml_load(const char *text, size_t len, const void *config, const void *schema, void **out);

/* Writes a text file atomically (tmp + rename). */
WVBI_API int wvbi_io_write_text(const char *path, const char *text, wvbi_error *err);

/* Runs gnuplot on a script in directory dir (the script is kept so users can
 * edit it). Returns 0 on success; a missing gnuplot is reported, not fatal. */
WVBI_API int wvbi_io_run_gnuplot(const char *dir, const char *script, wvbi_error *err);
/* The same in two halves, so that several plots draw at once: gnuplot
 * started (its process id in *pid), then waited for. */
WVBI_API int wvbi_io_start_gnuplot(const char *dir, const char *script, long *pid, wvbi_error *err);
WVBI_API int wvbi_io_wait_gnuplot(long pid, const char *dir, const char *script, wvbi_error *err);

#endif
