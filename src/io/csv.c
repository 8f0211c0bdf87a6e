/* CSV tables with libcsv: reading whole files with line numbers (as a table,
 * or row by row without keeping them), and atomic writing (temporary file
 * renamed into place). */
#include <csv.h>
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "io/io_impl.h"
#include "wvbi/io.h"

/* The rows of a table (pointers and text in one block) come from chunks of at
 * least 1 MiB: a recording of a peak hour is 561 000 rows of 11 fields, one
 * malloc per field cost more than parsing them (and 16 bytes of heap header
 * per field). */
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

/* ---- reading ---------------------------------------------------------------- */

/* The row being parsed: its fields one after the other in buf, each
 * NUL-terminated, at offsets off[]; reused from row to row, so that a file is
 * read without an allocation per field or per row. */
typedef struct csv_scan_state {
  char *buf;
  size_t n_buf, cap_buf;
  size_t *off;
  char **fields; /* off[] as pointers, for the callback */
  size_t n_cur, cap_cur;
  size_t n_cols; /* Fields of the header. */
  int have_header;
  size_t row_line; /* Line where the current row started. */
  size_t line;     /* Current line (counted from newlines seen). */
  size_t n_rows;   /* Rows passed to the callback, the header included. */
  int bad;         /* 1 wrong count, 2 out of memory */
  size_t bad_line, bad_count;
  wvbi_csv_row_fn row;
  void *ctx;
} csv_scan_state;

static void on_field(void *s, size_t len, void *data) {
  csv_scan_state *st = data;
  if (st->bad) return;
  if (st->n_cur == st->cap_cur) {
    size_t cap = st->cap_cur ? st->cap_cur * 2 : 16;
    size_t *no = realloc(st->off, cap * sizeof *no);
    if (no) st->off = no;
    char **nf = realloc(st->fields, cap * sizeof *nf);
    if (nf) st->fields = nf;
    if (!no || !nf) {
      st->bad = 2;
      return;
    }
    st->cap_cur = cap;
  }
  if (st->cap_buf - st->n_buf < len + 1) {
    size_t cap = st->cap_buf ? st->cap_buf : 256;
    while (cap - st->n_buf < len + 1) cap *= 2;
    char *nb = realloc(st->buf, cap);
    if (!nb) {
      st->bad = 2;
      return;
    }
    st->buf = nb;
    st->cap_buf = cap;
  }
  memcpy(st->buf + st->n_buf, s, len);
  st->buf[st->n_buf + len] = '\0';
  st->off[st->n_cur++] = st->n_buf;
  st->n_buf += len + 1;
}

static void on_row(int c, void *data) {
  (void)c;
  csv_scan_state *st = data;
  const size_t n = st->n_cur;
  st->n_cur = 0;
  st->n_buf = 0;
  if (st->bad) return;
  if (st->have_header && n != st->n_cols) {
    st->bad = 1;
    st->bad_line = st->row_line;
    st->bad_count = n;
    return;
  }
  if (!st->have_header) {
    st->have_header = 1;
    st->n_cols = n;
  }
  for (size_t k = 0; k < n; k++) st->fields[k] = st->buf + st->off[k];
  st->n_rows++;
  if (st->row(st->ctx, st->row_line, st->fields, n)) st->bad = 2;
}

int wvbi_io_csv_scan(const char *path, const char *buf, size_t len, wvbi_csv_row_fn row, void *ctx, wvbi_error *err) {
  /* A UTF-8 byte-order mark (spreadsheet exports) is not part of the first name. */
  size_t pos = len >= 3 && memcmp(buf, "\xef\xbb\xbf", 3) == 0 ? 3 : 0;
  /* Fields are C strings: a NUL would cut one short ("0.15\0garbage" read as 0.15). */
  const char *nul = memchr(buf + pos, '\0', len - pos);
  if (nul) {
    size_t line = 1, col = 1;
    for (const char *c = buf + pos; c < nul; c++, col++)
      if (*c == '\n' || (*c == '\r' && c[1] != '\n')) line++, col = 0;
    return wvbi_error_set(err, WVBI_EINPUT, "%s:%zu:%zu: a NUL byte, expected text", path, line, col);
  }
  struct csv_parser p;
  csv_init(&p, CSV_APPEND_NULL);
  csv_scan_state st = {.line = 1, .row_line = 1, .row = row, .ctx = ctx};
  /* comment lines before the header (wvbi traffic record writes its key there) */
  while (pos < len && buf[pos] == '#') {
    const char *lf = memchr(buf + pos, '\n', len - pos);
    pos = lf ? (size_t)(lf - buf) + 1 : len;
    st.line = st.row_line = st.line + 1;
  }
  /* Feed line by line so each row knows the line it started on: a line ends
   * with LF, CRLF or a lone CR (libcsv ends rows at any of them). */
  int rc = WVBI_OK;
  while (pos < len && !st.bad) {
    /* the first LF, or a lone CR before it (memchr: the common case of no CR costs one scan) */
    const char *lf = memchr(buf + pos, '\n', len - pos);
    size_t end = lf ? (size_t)(lf - buf) : len;
    const char *cr = memchr(buf + pos, '\r', end - pos);
    if (cr && cr + 1 < buf + end) end = (size_t)(cr - buf);
    if (end < len) end++;
    const size_t rows_before = st.n_rows;
    if (csv_parse(&p, buf + pos, end - pos, on_field, on_row, &st) != end - pos) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: malformed CSV: %s", path, st.line, csv_strerror(csv_error(&p)));
      break;
    }
    st.line++;
    if (st.n_rows != rows_before || p.pstate == 0) st.row_line = st.line;
    pos = end;
  }
  if (!rc && !st.bad) csv_fini(&p, on_field, on_row, &st);
  csv_free(&p);
  free(st.buf);
  free(st.off);
  free(st.fields);
  if (!rc && st.bad == 1)
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: expected %zu fields as in the header, found %zu", path, st.bad_line,
                        st.n_cols, st.bad_count);
  else if (!rc && st.bad == 2)
    rc = wvbi_error_set(err, WVBI_ENOMEM, "%s: out of memory", path);
  else if (!rc && !st.have_header)
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s:1: empty file, expected a header row", path);
  return rc;
}
/* A table: every row copied into the pool (one block for its pointers and text). */
typedef struct table_state {
  wvbi_csv_table *t;
  size_t cap_rows;
} table_state;

static int table_row(void *ctx, size_t line, char **fields, size_t n) {
  table_state *ts = ctx;
  wvbi_csv_table *t = ts->t;
  size_t bytes = 0;
  for (size_t k = 0; k < n; k++) bytes += strlen(fields[k]) + 1;
  char **row;
  if (!t->header) {
    row = malloc(n * sizeof *row + bytes);
    if (!row) return -1;
    t->header = row;
    t->n_cols = n;
  } else {
    if (t->n_rows == ts->cap_rows) {
      size_t cap = ts->cap_rows ? ts->cap_rows * 2 : 64;
      char ***nr = realloc(t->rows, cap * sizeof *nr);
      size_t *nl = realloc(t->line, cap * sizeof *nl);
      if (nr) t->rows = nr;
      if (nl) t->line = nl;
      if (!nr || !nl) return -1;
      ts->cap_rows = cap;
    }
    if (!(row = pool_alloc(&t->pool, n * sizeof *row + bytes))) return -1;
    t->rows[t->n_rows] = row;
    t->line[t->n_rows] = line;
    t->n_rows++;
  }
  char *text = (char *)(row + n);
  for (size_t k = 0; k < n; k++) {
    const size_t len = strlen(fields[k]) + 1;
    memcpy(text, fields[k], len);
    row[k] = text;
    text += len;
  }
  return 0;
}

int wvbi_io_csv_read(const char *path, wvbi_csv_table *t, wvbi_error *err) {
  memset(t, 0, sizeof *t);
  size_t len = 0;
  char *buf = wvbi_core_read_file(path, &len, err);
  if (!buf) return err ? err->status : WVBI_EINPUT;
  int rc = (t->path = strdup(path)) ? WVBI_OK : wvbi_error_set(err, WVBI_ENOMEM, "%s: out of memory", path);
  table_state ts = {t, 0};
  if (!rc) rc = wvbi_io_csv_scan(path, buf, len, table_row, &ts, err);
  free(buf);
  if (rc) wvbi_io_csv_table_free(t);
  return rc;
}

void wvbi_io_csv_table_free(wvbi_csv_table *t) {
  if (!t) return;
  free(t->header);
  free(t->rows);
  pool_free(t->pool);
  free(t->line);
  free(t->path);
  memset(t, 0, sizeof *t);
}

long wvbi_io_csv_column(const wvbi_csv_table *t, const char *name) {
  for (size_t c = 0; c < t->n_cols; c++)
    if (strcmp(t->header[c], name) == 0) return (long)c;
  return -1;
}

int wvbi_io_csv_parse_double(const char *s, double *out) {
  /* blanks around it, as strtod allowed them (a quoted " 1.5", a CR) */
  while (*s == ' ' || *s == '\t') s++;
  const char *end = NULL;
  double v;
  if (wvbi_core_parse_number_prefix(s, &v, &end)) return -1;
  while (*end == ' ' || *end == '\t' || *end == '\r') end++;
  if (*end != '\0') return -1;
  *out = v;
  return 0;
}

int wvbi_io_csv_get_double(const wvbi_csv_table *t, size_t r, size_t c, double *out, wvbi_error *err) {
  const char *s = t->rows[r][c];
  if (wvbi_io_csv_parse_double(s, out))
    return wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: column '%s': expected a decimal number, found '%s'", t->path,
                          t->line[r], t->header[c], s);
  return WVBI_OK;
}

/* ---- writing ---------------------------------------------------------------- */

int wvbi_io_csv_open(wvbi_csv_writer *w, const char *path, wvbi_error *err) {
  memset(w, 0, sizeof *w);
  w->path = strdup(path);
  size_t n = strlen(path) + 8;
  w->tmp_path = malloc(n);
  if (!w->path || !w->tmp_path) {
    wvbi_io_csv_abort(w);
    return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  }
  snprintf(w->tmp_path, n, "%s.tmp", path);
  w->f = fopen(w->tmp_path, "w");
  if (!w->f) {
    int e = errno;
    wvbi_io_csv_abort(w);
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

void wvbi_io_csv_field_str(wvbi_csv_writer *w, const char *s) {
  sep(w);
  if (strpbrk(s, ",\"\n\r"))
    csv_fwrite(w->f, s, strlen(s));
  else
    put(w, s, strlen(s));
}

void wvbi_io_csv_field_double(wvbi_csv_writer *w, double v) { wvbi_io_csv_field_double_prec(w, v, 17); }

void wvbi_io_csv_field_double_prec(wvbi_csv_writer *w, double v, int digits) {
  if (!isfinite(v) && !w->failed) {
    w->failed = 1;
    w->bad_row = w->row + 1;
    w->bad_col = w->col + 1;
  }
  sep(w);
  if (v == 0.0) v = 0.0; /* no "-0" */
  if (digits < 1 || digits > 17) {
    wvbi_core_fprintf(w->f, "%.*g", digits, v);
    return;
  }
  char b[WVBI_IO_NUMBER_LEN];
  put(w, b, wvbi_io_format_double(b, v, digits));
}

void wvbi_io_csv_field_long(wvbi_csv_writer *w, long v) {
  sep(w);
  char b[WVBI_IO_NUMBER_LEN];
  put(w, b, wvbi_io_format_long(b, v));
}

void wvbi_io_csv_comment(wvbi_csv_writer *w, const char *text) {
  if (w->row || w->col || strpbrk(text, "\n\r")) return; /* before the header only, one line */
  fprintf(w->f, "# %s\n", text);
}

void wvbi_io_csv_end_row(wvbi_csv_writer *w) {
  putc_unlocked('\n', w->f);
  w->col = 0;
  w->row++;
}

int wvbi_io_csv_close(wvbi_csv_writer *w, wvbi_error *err) {
  if (w->failed) {
    int rc = wvbi_error_set(err, WVBI_ENUMERIC, "%s: a non-finite number in data row %zu, column %zu: not written",
                            w->path, w->bad_row > 0 ? w->bad_row - 1 : 0, w->bad_col);
    wvbi_io_csv_abort(w);
    return rc;
  }
  int bad = (fflush(w->f) != 0) | ferror(w->f) | (fclose(w->f) != 0);
  w->f = NULL;
  if (bad || rename(w->tmp_path, w->path) != 0) {
    int e = errno;
    int rc = wvbi_error_set(err, WVBI_EIO, "%s: cannot write: %s", w->path, strerror(e));
    wvbi_io_csv_abort(w);
    return rc;
  }
  free(w->path);
  free(w->tmp_path);
  memset(w, 0, sizeof *w);
  return WVBI_OK;
}

void wvbi_io_csv_abort(wvbi_csv_writer *w) {
  if (w->f) fclose(w->f);
  if (w->tmp_path) remove(w->tmp_path);
  free(w->path);
  free(w->tmp_path);
  memset(w, 0, sizeof *w);
}
