/* CSV tables with libcsv: reading whole files with line numbers, and
 * atomic writing (temporary file renamed into place). */
#include <csv.h>
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "output/output_impl.h"
#include "wvbi/output.h"

/* The fields and rows of a table come from chunks of at least 1 MiB: a
 * recording of a peak hour is 6 million fields, one malloc each cost more
 * than parsing them (and 16 bytes of heap header per field). */
typedef struct pool_chunk {
  struct pool_chunk *next;
  size_t used, cap;
  max_align_t data[];
} pool_chunk;

#define POOL_CHUNK ((size_t)1 << 20)

static void *pool_alloc(void **pool, size_t n) {
  n = (n + sizeof(max_align_t) - 1) / sizeof(max_align_t) * sizeof(max_align_t);
  pool_chunk *c = *pool;
  if (!c || c->cap - c->used < n) {
    const size_t cap = n > POOL_CHUNK ? n : POOL_CHUNK;
    pool_chunk *nc = malloc(sizeof *nc + cap);
    if (!nc) return NULL;
    nc->next = c;
    nc->used = 0;
    nc->cap = cap;
    *pool = c = nc;
  }
  void *p = (char *)c->data + c->used;
  c->used += n;
  return p;
}

static void pool_free(void *pool) {
  for (pool_chunk *c = pool, *next; c; c = next) {
    next = c->next;
    free(c);
  }
}

typedef struct csv_reader_state {
  wvbi_csv_table *t;
  char **cur;       /* Fields of the row being parsed. */
  size_t n_cur, cap_cur;
  size_t row_line;  /* Line where the current row started. */
  size_t line;      /* Current line (counted from newlines seen). */
  size_t cap_rows;
  int bad;          /* 1 wrong count, 2 out of memory */
  size_t bad_line, bad_count;
} csv_reader_state;

static void on_field(void *s, size_t len, void *data) {
  csv_reader_state *st = data;
  if (st->bad) return;
  if (st->n_cur == st->cap_cur) {
    size_t cap = st->cap_cur ? st->cap_cur * 2 : 16;
    char **nc = realloc(st->cur, cap * sizeof *nc);
    if (!nc) { st->bad = 2; return; }
    st->cur = nc;
    st->cap_cur = cap;
  }
  char *f = pool_alloc(&st->t->pool, len + 1);
  if (!f) { st->bad = 2; return; }
  memcpy(f, s, len);
  f[len] = '\0';
  st->cur[st->n_cur++] = f;
}

static void on_row(int c, void *data) {
  (void)c;
  csv_reader_state *st = data;
  wvbi_csv_table *t = st->t;
  if (st->bad) { st->n_cur = 0; return; }
  if (!t->header) {
    t->header = st->cur;
    t->n_cols = st->n_cur;
    st->cur = NULL;
    st->n_cur = st->cap_cur = 0;
    return;
  }
  if (st->n_cur != t->n_cols) {
    st->bad = 1;
    st->bad_line = st->row_line;
    st->bad_count = st->n_cur;
    st->n_cur = 0;
    return;
  }
  if (t->n_rows == st->cap_rows) {
    size_t cap = st->cap_rows ? st->cap_rows * 2 : 64;
    char ***nr = realloc(t->rows, cap * sizeof *nr);
    size_t *nl = realloc(t->line, cap * sizeof *nl);
    if (nr) t->rows = nr;
    if (nl) t->line = nl;
    if (!nr || !nl) { st->bad = 2; st->n_cur = 0; return; }
    st->cap_rows = cap;
  }
  char **row = pool_alloc(&t->pool, t->n_cols * sizeof *row);
  if (!row) { st->bad = 2; st->n_cur = 0; return; }
  memcpy(row, st->cur, t->n_cols * sizeof *row);
  t->rows[t->n_rows] = row;
  t->line[t->n_rows] = st->row_line;
  t->n_rows++;
  st->n_cur = 0;
}

int wvbi_output_csv_read(const char *path, wvbi_csv_table *t, wvbi_error *err) {
  memset(t, 0, sizeof *t);
  size_t len = 0;
  char *buf = wvbi_core_read_file(path, &len, err);
  if (!buf) return err ? err->status : WVBI_EINPUT;
  /* A UTF-8 byte-order mark (spreadsheet exports) is not part of the first name. */
  size_t pos = len >= 3 && memcmp(buf, "\xef\xbb\xbf", 3) == 0 ? 3 : 0;
  /* Fields are C strings: a NUL would cut one short ("0.15\0garbage" read as 0.15). */
  const char *nul = memchr(buf + pos, '\0', len - pos);
  if (nul) {
    size_t line = 1, col = 1;
    for (const char *c = buf + pos; c < nul; c++, col++)
      if (*c == '\n' || (*c == '\r' && c[1] != '\n')) line++, col = 0;
    free(buf);
    return wvbi_error_set(err, WVBI_EINPUT, "%s:%zu:%zu: a NUL byte, expected text", path, line, col);
  }
  t->path = strdup(path);
  struct csv_parser p;
  csv_init(&p, CSV_APPEND_NULL);
  csv_reader_state st = {.t = t, .line = 1, .row_line = 1};
  /* Feed line by line so each row knows the line it started on: a line ends
   * with LF, CRLF or a lone CR (libcsv ends rows at any of them). */
  int rc = WVBI_OK;
  while (pos < len && !st.bad) {
    size_t end = pos;
    while (end < len && buf[end] != '\n' && !(buf[end] == '\r' && (end + 1 == len || buf[end + 1] != '\n')))
      end++;
    if (end < len) end++;
    size_t rows_before = t->n_rows + (t->header ? 1 : 0);
    if (csv_parse(&p, buf + pos, end - pos, on_field, on_row, &st) != end - pos) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: malformed CSV: %s", path, st.line,
                          csv_strerror(csv_error(&p)));
      break;
    }
    st.line++;
    if (t->n_rows + (t->header ? 1 : 0) != rows_before || p.pstate == 0) st.row_line = st.line;
    pos = end;
  }
  if (!rc && !st.bad) csv_fini(&p, on_field, on_row, &st);
  csv_free(&p);
  free(buf);
  free(st.cur);
  if (!rc && st.bad == 1)
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: expected %zu fields as in the header, found %zu",
                        path, st.bad_line, t->n_cols, st.bad_count);
  else if (!rc && st.bad == 2)
    rc = wvbi_error_set(err, WVBI_ENOMEM, "%s: out of memory", path);
  else if (!rc && !t->header)
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s:1: empty file, expected a header row", path);
  if (rc) wvbi_output_csv_table_free(t);
  return rc;
}

void wvbi_output_csv_table_free(wvbi_csv_table *t) {
  if (!t) return;
  free(t->header);
  free(t->rows);
  pool_free(t->pool);
  free(t->line);
  free(t->path);
  memset(t, 0, sizeof *t);
}

long wvbi_output_csv_column(const wvbi_csv_table *t, const char *name) {
  for (size_t c = 0; c < t->n_cols; c++)
    if (strcmp(t->header[c], name) == 0) return (long)c;
  return -1;
}

int wvbi_output_csv_get_double(const wvbi_csv_table *t, size_t r, size_t c, double *out, wvbi_error *err) {
  const char *s = t->rows[r][c];
  char *end = NULL;
  errno = 0;
  double v = strtod(s, &end);
  while (end && (*end == ' ' || *end == '\t' || *end == '\r')) end++;
  if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v))
    return wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: column '%s': expected a finite number, found '%s'",
                          t->path, t->line[r], t->header[c], s);
  *out = v;
  return WVBI_OK;
}

/* ---- writing ---------------------------------------------------------------- */

int wvbi_output_csv_open(wvbi_csv_writer *w, const char *path, wvbi_error *err) {
  memset(w, 0, sizeof *w);
  w->path = strdup(path);
  size_t n = strlen(path) + 8;
  w->tmp_path = malloc(n);
  if (!w->path || !w->tmp_path) {
    wvbi_output_csv_abort(w);
    return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  }
  snprintf(w->tmp_path, n, "%s.tmp", path);
  w->f = fopen(w->tmp_path, "w");
  if (!w->f) {
    int e = errno;
    wvbi_output_csv_abort(w);
    return wvbi_error_set(err, WVBI_EIO, "%s: cannot write: %s", path, strerror(e));
  }
  return WVBI_OK;
}

/* A writer's FILE is used by one thread: the unlocked putc, and the numbers
 * formatted here, not by fprintf (a peak-hour recording is 3.4 million doubles). */
static void put(wvbi_csv_writer *w, const char *s, size_t n) {
  for (size_t i = 0; i < n; i++) putc_unlocked(s[i], w->f);
}

static void sep(wvbi_csv_writer *w) {
  if (w->col++ > 0) putc_unlocked(',', w->f);
}

void wvbi_output_csv_field_str(wvbi_csv_writer *w, const char *s) {
  sep(w);
  if (strpbrk(s, ",\"\n\r")) csv_fwrite(w->f, s, strlen(s));
  else put(w, s, strlen(s));
}

void wvbi_output_csv_field_double(wvbi_csv_writer *w, double v) { wvbi_output_csv_field_double_prec(w, v, 17); }

void wvbi_output_csv_field_double_prec(wvbi_csv_writer *w, double v, int digits) {
  if (!isfinite(v) && !w->failed) {
    w->failed = 1;
    w->bad_row = w->row + 1;
    w->bad_col = w->col + 1;
  }
  sep(w);
  if (v == 0.0) v = 0.0; /* no "-0" */
  if (digits < 1 || digits > 17) {
    fprintf(w->f, "%.*g", digits, v);
    return;
  }
  char b[WVBI_OUTPUT_NUMBER_LEN];
  put(w, b, wvbi_output_format_double(b, v, digits));
}

void wvbi_output_csv_field_long(wvbi_csv_writer *w, long v) {
  sep(w);
  char b[WVBI_OUTPUT_NUMBER_LEN];
  put(w, b, wvbi_output_format_long(b, v));
}

void wvbi_output_csv_end_row(wvbi_csv_writer *w) {
  putc_unlocked('\n', w->f);
  w->col = 0;
  w->row++;
}

int wvbi_output_csv_close(wvbi_csv_writer *w, wvbi_error *err) {
  if (w->failed) {
    int rc = wvbi_error_set(err, WVBI_ENUMERIC, "%s: a non-finite number in data row %zu, column %zu: not written", w->path,
                            w->bad_row > 0 ? w->bad_row - 1 : 0, w->bad_col);
    wvbi_output_csv_abort(w);
    return rc;
  }
  int bad = (fflush(w->f) != 0) | ferror(w->f) | (fclose(w->f) != 0);
  w->f = NULL;
  if (bad || rename(w->tmp_path, w->path) != 0) {
    int e = errno;
    int rc = wvbi_error_set(err, WVBI_EIO, "%s: cannot write: %s", w->path, strerror(e));
    wvbi_output_csv_abort(w);
    return rc;
  }
  free(w->path);
  free(w->tmp_path);
  memset(w, 0, sizeof *w);
  return WVBI_OK;
}

void wvbi_output_csv_abort(wvbi_csv_writer *w) {
  if (w->f) fclose(w->f);
  if (w->tmp_path) remove(w->tmp_path);
  free(w->path);
  free(w->tmp_path);
  memset(w, 0, sizeof *w);
}
