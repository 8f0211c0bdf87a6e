/* Import of CalculiX (ccx 2.20) eigen output: frequencies from the .dat
 * eigenvalue table, mass-normalised shapes of a deck node set from the .dat
 * (*NODE PRINT) or the ASCII .frd (*NODE FILE, OUTPUT=2D), coordinates and
 * sets from the .inp. Formats: CalculiX CrunchiX user's manual (*FREQUENCY:
 * "all output of the eigenmodes is normalized by means of the mass matrix";
 * *NODE PRINT, *NODE FILE), CalculiX GraphiX manual "Result Format" (.frd
 * records 100C, -4, -5, -1, -3). Torsion comes from the vertical motions of
 * the two rigid-link end nodes of each deck station (docs/formats.md). */
#include <ctype.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "wvbi/bridge.h"

/* ---- Text lines with numbers ------------------------------------------- */

typedef struct ccx_text {
  const char *path;
  char *buf;   /* whole file, lines cut in place */
  char *next;  /* start of the next line */
  size_t line; /* number of the current line (1-based) */
} ccx_text;

static int text_open(ccx_text *t, const char *path, wvbi_error *err) {
  t->path = path;
  t->line = 0;
  t->buf = wvbi_core_read_file(path, NULL, err);
  t->next = t->buf;
  return t->buf ? WVBI_OK : (err ? err->status : WVBI_EIO);
}

/* Next line without its end-of-line characters, or NULL at the end. */
static char *text_line(ccx_text *t) {
  if (!t->next || !*t->next) return NULL;
  char *s = t->next, *e = strchr(s, '\n');
  if (e) {
    *e = '\0';
    t->next = e + 1;
  } else {
    t->next = s + strlen(s);
  }
  size_t n = strlen(s);
  if (n && s[n - 1] == '\r') s[n - 1] = '\0';
  t->line++;
  return s;
}

static int blank(const char *s) {
  while (*s && isspace((unsigned char)*s)) s++;
  return *s == '\0';
}

/* A number as ccx's Fortran output writes it: also "0.1234567-100" (an
 * exponent of three digits drops the E). Returns 1 when the whole of
 * [s, s+n) (n = 0: up to the first space or comma) is one number. */
static int parse_number(const char *s, size_t n, double *out) {
  char tmp[64];
  if (n == 0) n = strcspn(s, " \t,");
  while (n && isspace((unsigned char)*s)) s++, n--;
  while (n && isspace((unsigned char)s[n - 1])) n--;
  if (n == 0 || n >= sizeof tmp) return 0;
  memcpy(tmp, s, n);
  tmp[n] = '\0';
  const char *end = tmp;
  double v;
  if (wvbi_core_parse_number_prefix(tmp, &v, &end)) return 0;
  if ((*end == '+' || *end == '-') && end > tmp && isdigit((unsigned char)end[-1])) {
    long long ex;
    if (wvbi_core_parse_integer(end + (*end == '+'), -9999, 9999, &ex)) return 0;
    v *= pow(10.0, (double)ex);
    end += strlen(end);
  }
  if (*end != '\0' || !isfinite(v)) return 0;
  *out = v;
  return 1;
}

/* Splits s at commas and blanks into at most max tokens; max + 1 when there
 * are more. */
static size_t split(char *s, char **tok, size_t max) {
  size_t n = 0;
  for (char *p = s; *p;) {
    while (*p == ' ' || *p == '\t' || *p == ',') p++;
    if (!*p) break;
    if (n == max) return max + 1;
    tok[n++] = p;
    while (*p && *p != ' ' && *p != '\t' && *p != ',') p++;
    if (*p) *p++ = '\0';
  }
  return n;
}

static int parse_long(const char *s, long *out) {
  long long v;
  if (wvbi_core_parse_integer(s, LONG_MIN, LONG_MAX, &v)) return 0;
  *out = (long)v;
  return 1;
}

/* The integer at the start of s after blanks (a ccx I5 field, a count after a label), as sscanf's %ld. */
static int leading_long(const char *s, long *out) {
  while (*s == ' ' || *s == '\t') s++;
  const char *d = s + (*s == '-');
  char digits[24];
  size_t n = (size_t)(d - s) + strspn(d, "0123456789");
  if (n == (size_t)(d - s) || n >= sizeof digits) return 0;
  memcpy(digits, s, n);
  digits[n] = '\0';
  return parse_long(digits, out);
}

static void upcase(char *s) {
  for (; *s; s++) *s = (char)toupper((unsigned char)*s);
}

/* ---- The model (.inp): node coordinates and node sets ------------------- */

typedef struct ccx_set {
  char name[96];
  long *ids;
  size_t n, cap;
} ccx_set;

typedef struct ccx_model {
  long *id;    /* node numbers, sorted after reading */
  double *xyz; /* coordinates, 3 per node */
  size_t n, cap, cap_xyz;
  ccx_set *sets;
  size_t n_sets, cap_sets;
} ccx_model;

static void model_free(ccx_model *m) {
  free(m->id);
  free(m->xyz);
  for (size_t s = 0; s < m->n_sets; s++) free(m->sets[s].ids);
  free(m->sets);
  memset(m, 0, sizeof *m);
}

static int grow(void **p, size_t *cap, size_t need, size_t size) {
  if (need <= *cap) return 1;
  size_t c = *cap ? *cap : 64;
  while (c < need) c *= 2;
  void *q = realloc(*p, c * size);
  if (!q) return 0;
  *p = q;
  *cap = c;
  return 1;
}

static ccx_set *model_set(const ccx_model *m, const char *name) {
  for (size_t s = 0; s < m->n_sets; s++)
    if (strcmp(m->sets[s].name, name) == 0) return &m->sets[s];
  return NULL;
}

static ccx_set *model_set_add(ccx_model *m, const char *name) {
  ccx_set *s = model_set(m, name);
  if (s) return s;
  if (!grow((void **)&m->sets, &m->cap_sets, m->n_sets + 1, sizeof *m->sets)) return NULL;
  s = &m->sets[m->n_sets++];
  memset(s, 0, sizeof *s);
  snprintf(s->name, sizeof s->name, "%s", name);
  return s;
}

static int set_push(ccx_set *s, long id) {
  if (!grow((void **)&s->ids, &s->cap, s->n + 1, sizeof *s->ids)) return 0;
  s->ids[s->n++] = id;
  return 1;
}

/* Keyword line "*NAME, KEY=VALUE, ...": the upper-case name (inner blanks
 * kept: "NODE PRINT") and the value of parameter key (upper-cased), if any. */
static void keyword_name(const char *line, char *name, size_t n) {
  size_t k = 0;
  for (const char *p = line + 1; *p && *p != ',' && k + 1 < n; p++)
    if (!(k == 0 && isspace((unsigned char)*p))) name[k++] = (char)toupper((unsigned char)*p);
  while (k && isspace((unsigned char)name[k - 1])) k--;
  name[k] = '\0';
}

static int keyword_param(const char *line, const char *key, char *val, size_t n, int keep_case) {
  const char *p = strchr(line, ',');
  while (p) {
    p++;
    while (isspace((unsigned char)*p)) p++;
    size_t kl = strlen(key);
    if (strncasecmp(p, key, kl) == 0) {
      const char *q = p + kl;
      while (isspace((unsigned char)*q)) q++;
      if (*q == '=' || *q == ',' || *q == '\0') {
        size_t k = 0;
        if (*q == '=') {
          q++;
          while (isspace((unsigned char)*q)) q++;
          while (*q && *q != ',' && k + 1 < n) {
            val[k++] = keep_case ? *q : (char)toupper((unsigned char)*q);
            q++;
          }
          while (k && isspace((unsigned char)val[k - 1])) k--;
        }
        val[k] = '\0';
        return 1;
      }
    }
    p = strchr(p, ',');
  }
  return 0;
}

static int inp_read(ccx_model *m, const char *path, int depth, wvbi_error *err);

static int inp_node_line(ccx_model *m, ccx_text *t, char *line, ccx_set *also, wvbi_error *err) {
  char copy[256], *tok[4];
  snprintf(copy, sizeof copy, "%s", line);
  size_t n = split(line, tok, 4);
  long id;
  double c[3] = {0, 0, 0};
  int ok = n >= 2 && n <= 4 && parse_long(tok[0], &id) && id > 0;
  for (size_t k = 1; ok && k < n; k++) ok = parse_number(tok[k], 0, &c[k - 1]);
  if (!ok)
    return wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: *NODE: expected 'node, x, y, z', found '%s'", t->path, t->line,
                          copy);
  if (!grow((void **)&m->id, &m->cap, m->n + 1, sizeof *m->id) ||
      !grow((void **)&m->xyz, &m->cap_xyz, 3 * (m->n + 1), sizeof *m->xyz) || (also && !set_push(also, id)))
    return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  m->id[m->n] = id;
  memcpy(m->xyz + 3 * m->n, c, sizeof c);
  m->n++;
  return WVBI_OK;
}

static int inp_nset_line(ccx_model *m, ccx_text *t, char *line, ccx_set *s, int generate, wvbi_error *err) {
  char *tok[64];
  char copy[256];
  snprintf(copy, sizeof copy, "%s", line);
  size_t n = split(line, tok, 64);
  if (n > 64)
    return wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: *NSET %s: more than 64 entries on a line (ccx reads 16)", t->path,
                          t->line, s->name);
  if (generate) {
    long a, b, step = 1;
    if (n < 2 || n > 3 || !parse_long(tok[0], &a) || !parse_long(tok[1], &b) ||
        (n == 3 && !parse_long(tok[2], &step)) || step <= 0 || b < a)
      return wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: *NSET, GENERATE: expected 'first, last[, step]', found '%s'",
                            t->path, t->line, copy);
    for (long id = a; id <= b; id += step)
      if (!set_push(s, id)) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    return WVBI_OK;
  }
  for (size_t k = 0; k < n; k++) {
    long id;
    if (parse_long(tok[k], &id)) {
      if (!set_push(s, id)) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
      continue;
    }
    upcase(tok[k]);
    const ccx_set *other = model_set(m, tok[k]);
    if (!other || other == s)
      return wvbi_error_set(err, WVBI_EINPUT,
                            "%s:%zu: *NSET %s: '%s' is neither a node number nor a node set defined above", t->path,
                            t->line, s->name, tok[k]);
    for (size_t i = 0; i < other->n; i++)
      if (!set_push(s, other->ids[i])) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  }
  return WVBI_OK;
}

/* Reads *NODE, *NSET and *INCLUDE; every other keyword and its data is skipped. */
static int inp_read(ccx_model *m, const char *path, int depth, wvbi_error *err) {
  ccx_text t;
  int rc = text_open(&t, path, err);
  if (rc) return rc;
  enum { SKIP, NODE, NSET } mode = SKIP;
  ccx_set *cur = NULL;
  int generate = 0;
  for (char *line; !rc && (line = text_line(&t));) {
    if (line[0] == '*' && line[1] == '*') continue;
    if (blank(line)) continue;
    if (line[0] != '*') {
      if (mode == NODE)
        rc = inp_node_line(m, &t, line, cur, err);
      else if (mode == NSET)
        rc = inp_nset_line(m, &t, line, cur, generate, err);
      continue;
    }
    char name[64], val[1024];
    keyword_name(line, name, sizeof name);
    mode = SKIP;
    cur = NULL;
    if (strcmp(name, "NODE") == 0) {
      mode = NODE;
      if (keyword_param(line, "NSET", val, sizeof val, 0) && !(cur = model_set_add(m, val)))
        rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    } else if (strcmp(name, "NSET") == 0) {
      if (!keyword_param(line, "NSET", val, sizeof val, 0) || !val[0])
        rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: *NSET without NSET=name", path, t.line);
      else if (!(cur = model_set_add(m, val)))
        rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
      generate = keyword_param(line, "GENERATE", val, sizeof val, 0);
      mode = NSET;
    } else if (strcmp(name, "INCLUDE") == 0) {
      if (!keyword_param(line, "INPUT", val, sizeof val, 1) || !val[0] || depth >= 8) {
        rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: *INCLUDE: expected INPUT=file (at most 8 levels)", path, t.line);
        continue;
      }
      char *dir = wvbi_core_dirname(path), *full = dir ? wvbi_core_path_join(dir, val) : NULL;
      rc = full ? inp_read(m, full, depth + 1, err) : wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
      free(dir);
      free(full);
    }
  }
  free(t.buf);
  return rc;
}

static int cmp_long(const void *a, const void *b) {
  long x = *(const long *)a, y = *(const long *)b;
  return (x > y) - (x < y);
}

static long find_id(const long *ids, size_t n, long id) {
  if (n == 0 || !ids) return -1;
  const long *p = bsearch(&id, ids, n, sizeof *ids, cmp_long);
  return p ? (long)(p - ids) : -1;
}

typedef struct ccx_node {
  long id;
  double xyz[3];
} ccx_node;

static int cmp_node(const void *a, const void *b) {
  return cmp_long(&((const ccx_node *)a)->id, &((const ccx_node *)b)->id);
}

/* Sorts the nodes by number; a node defined twice is an error. */
static int model_index(ccx_model *m, const char *path, wvbi_error *err) {
  ccx_node *nd = malloc((m->n + 1) * sizeof *nd);
  if (!nd) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  for (size_t i = 0; i < m->n; i++) {
    nd[i].id = m->id[i];
    memcpy(nd[i].xyz, m->xyz + 3 * i, sizeof nd[i].xyz);
  }
  qsort(nd, m->n, sizeof *nd, cmp_node);
  int rc = WVBI_OK;
  for (size_t i = 0; i < m->n; i++) {
    if (i > 0 && nd[i].id == nd[i - 1].id) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s: node %ld is defined twice", path, nd[i].id);
      break;
    }
    m->id[i] = nd[i].id;
    memcpy(m->xyz + 3 * i, nd[i].xyz, sizeof nd[i].xyz);
  }
  free(nd);
  return rc;
}

/* ---- Axes ----------------------------------------------------------------- */

typedef struct ccx_axes {
  int axis[3]; /* ccx axis (0 x, 1 y, 2 z) of wvbi x, y, z */
  double sign[3];
} ccx_axes;

static int axes_parse(const char *text, ccx_axes *ax, wvbi_error *err) {
  char buf[64], *tok[4];
  snprintf(buf, sizeof buf, "%s", text ? text : "x,y,z");
  size_t n = split(buf, tok, 4);
  int used[3] = {0, 0, 0};
  for (size_t k = 0; k < n && k < 3; k++) {
    const char *s = tok[k];
    ax->sign[k] = 1.0;
    if (*s == '+' || *s == '-') ax->sign[k] = *s++ == '-' ? -1.0 : 1.0;
    int a = tolower((unsigned char)s[0]) - 'x';
    if (s[0] == '\0' || s[1] != '\0' || a < 0 || a > 2 || used[a])
      n = 0;
    else
      used[a] = 1, ax->axis[k] = a;
  }
  if (n != 3)
    return wvbi_error_set(
        err, WVBI_EINPUT,
        "ccx axes '%s': expected three distinct signed ccx axes for wvbi x,y,z, e.g. 'x,y,z' or 'z,-x,y'", text);
  /* the mapping must keep the handedness, or alpha (about +x) changes sign */
  int parity = (ax->axis[0] + 1) % 3 == ax->axis[1] ? 1 : -1;
  if (parity * ax->sign[0] * ax->sign[1] * ax->sign[2] < 0)
    return wvbi_error_set(err, WVBI_EINPUT, "ccx axes '%s' is a left-handed mapping: torsion would change sign", text);
  return WVBI_OK;
}

static void axes_map(const ccx_axes *ax, const double in[3], double out[3]) {
  for (int k = 0; k < 3; k++) out[k] = ax->sign[k] * in[ax->axis[k]];
}

/* ---- Deck stations --------------------------------------------------------- */

typedef struct ccx_deck {
  size_t n;   /* stations */
  double *x;  /* wvbi x of each station, from A1 */
  long *node; /* 3 per station: spine, left (+y), right (-y) node numbers */
  double *y;  /* 3 per station: their wvbi y */
  long *set;  /* sorted unique node numbers of the deck set */
  size_t n_set;
} ccx_deck;

static void deck_free(ccx_deck *d) {
  free(d->x), free(d->node), free(d->y), free(d->set);
  memset(d, 0, sizeof *d);
}

typedef struct deck_point {
  long id;
  double p[3]; /* wvbi coordinates */
} deck_point;

static int cmp_point(const void *a, const void *b) {
  const deck_point *p = a, *q = b;
  if (p->p[0] != q->p[0]) return (p->p[0] > q->p[0]) - (p->p[0] < q->p[0]);
  return (p->p[1] > q->p[1]) - (p->p[1] < q->p[1]);
}

/* Groups the set's nodes by x (tolerance 1e-6 of the deck length) into
 * stations of three: right (lowest y), spine, left (highest y). */
static int deck_stations(const deck_point *pt, size_t n, double tol, const wvbi_bridge_ccx_spec *sp, ccx_deck *d,
                         wvbi_error *err) {
  size_t k = 0;
  while (k < n) {
    size_t e = k;
    while (e < n && pt[e].p[0] - pt[k].p[0] <= tol) e++;
    if (e - k != 3)
      return wvbi_error_set(err, WVBI_EINPUT,
                            "%s: deck set %s: the station at x = %.6g m (node %ld) has %zu node%s; expected 3: the "
                            "spine node and the two rigid-link end nodes at +y and -y",
                            sp->inp, sp->deck_set, pt[k].p[0], pt[k].id, e - k, e - k == 1 ? "" : "s");
    const deck_point *q[3] = {&pt[k], &pt[k + 1], &pt[k + 2]};
    for (int a = 0; a < 2; a++) /* by y: right, spine, left */
      for (int b = 0; b < 2 - a; b++)
        if (q[b]->p[1] > q[b + 1]->p[1]) {
          const deck_point *tmp = q[b];
          q[b] = q[b + 1], q[b + 1] = tmp;
        }
    const deck_point *r = q[0], *s = q[1], *l = q[2];
    if (!(l->p[1] - s->p[1] > tol && s->p[1] - r->p[1] > tol))
      return wvbi_error_set(err, WVBI_EINPUT,
                            "%s: deck set %s: the station at x = %.6g m has nodes %ld, %ld, %ld at y = %g, %g, %g; "
                            "expected one on each side of the spine",
                            sp->inp, sp->deck_set, s->p[0], r->id, s->id, l->id, r->p[1], s->p[1], l->p[1]);
    size_t i = d->n++;
    d->x[i] = s->p[0];
    const deck_point *order[3] = {s, l, r};
    for (int c = 0; c < 3; c++) d->node[3 * i + c] = order[c]->id, d->y[3 * i + c] = order[c]->p[1];
    if (i > 0 && d->x[i] - d->x[i - 1] <= 10 * tol)
      return wvbi_error_set(err, WVBI_EINPUT, "%s: deck set %s: stations at x = %.9g and %.9g m are too close", sp->inp,
                            sp->deck_set, d->x[i - 1], d->x[i]);
    k = e;
  }
  return WVBI_OK;
}

static int deck_build(const ccx_model *m, const ccx_axes *ax, const wvbi_bridge_ccx_spec *sp, ccx_deck *d,
                      wvbi_error *err) {
  char name[96];
  snprintf(name, sizeof name, "%s", sp->deck_set);
  upcase(name);
  const ccx_set *s = model_set(m, name);
  if (!s || s->n == 0)
    return wvbi_error_set(err, WVBI_EINPUT, "%s: no node set %s (*NSET, NSET=%s or *NODE, NSET=%s)", sp->inp, name,
                          name, name);
  d->set = malloc(s->n * sizeof *d->set);
  deck_point *pt = malloc(s->n * sizeof *pt);
  d->x = malloc(s->n * sizeof *d->x);
  d->node = malloc(3 * s->n * sizeof *d->node);
  d->y = malloc(3 * s->n * sizeof *d->y);
  if (!d->set || !pt || !d->x || !d->node || !d->y) {
    free(pt);
    return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  }
  memcpy(d->set, s->ids, s->n * sizeof *d->set);
  qsort(d->set, s->n, sizeof *d->set, cmp_long);
  size_t n = 0;
  for (size_t i = 0; i < s->n; i++)
    if (i == 0 || d->set[i] != d->set[i - 1]) d->set[n++] = d->set[i];
  d->n_set = n;
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < n; i++) {
    long k = find_id(m->id, m->n, d->set[i]);
    if (k < 0) {
      free(pt);
      return wvbi_error_set(err, WVBI_EINPUT, "%s: node %ld of set %s has no coordinates (*NODE)", sp->inp, d->set[i],
                            name);
    }
    pt[i].id = d->set[i];
    axes_map(ax, m->xyz + 3 * k, pt[i].p);
    pt[i].p[0] -= sp->x_a1;
    lo = fmin(lo, pt[i].p[0]);
    hi = fmax(hi, pt[i].p[0]);
  }
  qsort(pt, n, sizeof *pt, cmp_point);
  double tol = 1e-6 * fmax(hi - lo, 1.0);
  int rc = deck_stations(pt, n, tol, sp, d, err);
  if (!rc && d->n < 2)
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s: deck set %s: %zu station; expected at least 2", sp->inp, name, d->n);
  if (!rc && d->x[0] < -tol)
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s: deck set %s starts at x = %g m, before A1 (x_a1 = %g m)", sp->inp, name,
                        d->x[0], sp->x_a1);
  if (!rc && d->x[0] < 0) d->x[0] = 0.0;
  free(pt);
  return rc;
}

/* ---- Results: eigenvalues and the displacements of the deck set ------------ */

typedef struct ccx_results {
  size_t n_modes;
  double *eig; /* eigenvalues (omega^2) from the .dat */
  double *u;   /* [mode][set node][3] ccx displacements */
  char *seen;  /* [mode][set node] */
  size_t n_set;
} ccx_results;

static void results_free(ccx_results *r) {
  free(r->eig), free(r->u), free(r->seen);
  memset(r, 0, sizeof *r);
}

/* The eigenvalue table: rows 'mode eigenvalue omega frequency imaginary'. */
static int dat_table(ccx_text *t, ccx_results *r, wvbi_error *err) {
  size_t cap = 0;
  for (char *line; (line = text_line(t));) {
    if (strstr(line, "E I G E N V A L U E   O U T P U T")) {
      size_t hdr = t->line;
      /* the column headers, then the rows */
      while ((line = text_line(t)) && t->line <= hdr + 10 && !isdigit((unsigned char)line[strspn(line, " ")])) {}
      for (; line && !blank(line); line = text_line(t)) {
        char copy[256], *tok[8];
        snprintf(copy, sizeof copy, "%s", line);
        size_t n = split(line, tok, 8);
        long mode;
        double v[4];
        int ok = n == 5 && parse_long(tok[0], &mode) && mode == (long)r->n_modes + 1;
        for (int k = 0; ok && k < 4; k++) ok = parse_number(tok[k + 1], 0, &v[k]);
        if (!ok)
          return wvbi_error_set(err, WVBI_EINPUT,
                                "%s:%zu: eigenvalue table: expected 'mode %zu, eigenvalue, omega, frequency, "
                                "imaginary part' (5 numbers), found '%s'",
                                t->path, t->line, r->n_modes + 1, copy);
        if (!(v[0] > 0))
          return wvbi_error_set(err, WVBI_EINPUT,
                                "%s:%zu: mode %ld has eigenvalue %g <= 0: a rigid-body or unstable mode (is the model "
                                "restrained?)",
                                t->path, t->line, mode, v[0]);
        if (!grow((void **)&r->eig, &cap, r->n_modes + 1, sizeof *r->eig))
          return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
        r->eig[r->n_modes++] = v[0];
      }
      if (!line)
        return wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: the eigenvalue table runs to the end of the file (truncated?)",
                              t->path, t->line);
      if (r->n_modes == 0)
        return wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: the eigenvalue table has no rows", t->path, hdr);
      return WVBI_OK;
    }
  }
  return wvbi_error_set(
      err, WVBI_EINPUT,
      "%s: no eigenvalue table ('E I G E N V A L U E   O U T P U T'): not the .dat of a *FREQUENCY step", t->path);
}

static int results_alloc(ccx_results *r, size_t n_set, wvbi_error *err) {
  r->n_set = n_set;
  r->u = calloc(r->n_modes * n_set * 3 + 1, sizeof *r->u);
  r->seen = calloc(r->n_modes * n_set + 1, 1);
  return r->u && r->seen ? WVBI_OK : wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
}

static void results_store(ccx_results *r, const ccx_deck *d, size_t mode, long node, const double u[3]) {
  long k = find_id(d->set, d->n_set, node);
  if (k < 0) return;
  memcpy(r->u + (mode * r->n_set + (size_t)k) * 3, u, 3 * sizeof *u);
  r->seen[mode * r->n_set + (size_t)k] = 1;
}

/* Every node of the set has a displacement in every mode. */
static int results_check(const ccx_results *r, const ccx_deck *d, const char *path, const size_t *block_line,
                         const char *hint, wvbi_error *err) {
  for (size_t j = 0; j < r->n_modes; j++) {
    if (!block_line[j])
      return wvbi_error_set(err, WVBI_EINPUT,
                            "%s: the eigenvalue table lists %zu modes but mode %zu has no displacements of the deck "
                            "set (truncated file? %s)",
                            path, r->n_modes, j + 1, hint);
    for (size_t k = 0; k < d->n_set; k++)
      if (!r->seen[j * r->n_set + k])
        return wvbi_error_set(err, WVBI_EINPUT,
                              "%s:%zu: mode %zu: node %ld of the deck set has no displacement (truncated file? %s)",
                              path, block_line[j], j + 1, d->set[k], hint);
  }
  return WVBI_OK;
}

/* Mode blocks: 'E I G E N V A L U E    N U M B E R  j', then 'displacements
 * (vx,vy,vz) for set NAME and time ...' and rows 'node vx vy vz'. */
static int dat_shapes(ccx_text *t, const ccx_deck *d, const char *set, ccx_results *r, wvbi_error *err) {
  size_t *block = calloc(r->n_modes + 1, sizeof *block);
  if (!block) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  int rc = WVBI_OK;
  long mode = 0;
  char *line = text_line(t);
  while (!rc && line) {
    static const char key[] = "E I G E N V A L U E    N U M B E R";
    const char *num = strstr(line, key);
    if (num) {
      if (!leading_long(num + sizeof key - 1, &mode)) mode = 0;
      line = text_line(t);
      continue;
    }
    const char *hdr = strstr(line, "displacements (vx,vy,vz) for set ");
    char name[96] = "";
    if (hdr) { /* the set's name: the word after the label */
      const char *w = hdr + strlen("displacements (vx,vy,vz) for set ");
      w += strspn(w, " \t");
      const size_t k = strcspn(w, " \t\r\n");
      snprintf(name, sizeof name, "%.*s", (int)(k < sizeof name ? k : sizeof name - 1), w);
    }
    if (!hdr || strcasecmp(name, set) != 0 || mode < 1 || (size_t)mode > r->n_modes) {
      line = text_line(t);
      continue;
    }
    block[mode - 1] = t->line;
    while ((line = text_line(t)) && blank(line)) {}
    for (; line && !blank(line) && !rc; line = text_line(t)) {
      char copy[256], *tok[6];
      snprintf(copy, sizeof copy, "%s", line);
      long node;
      double u[3];
      size_t n = split(line, tok, 6);
      int ok = n == 4 && parse_long(tok[0], &node);
      for (int c = 0; ok && c < 3; c++) ok = parse_number(tok[c + 1], 0, &u[c]);
      if (!ok)
        rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: mode %ld: expected 'node, vx, vy, vz', found '%s'", t->path,
                            t->line, mode, copy);
      else
        results_store(r, d, (size_t)mode - 1, node, u);
    }
  }
  if (!rc) {
    char hint[160];
    snprintf(hint, sizeof hint, "is *NODE PRINT, NSET=%s, U in the *FREQUENCY step?", set);
    rc = results_check(r, d, t->path, block, hint, err);
  }
  free(block);
  return rc;
}

/* ASCII .frd: per mode '1PGK' (eigenvalue), '1PMODE', a ' 100C' header with
 * the format indicator (columns 74-75: 0 short, 1 long, 2 binary), then the
 * DISP dataset (' -4  DISP'), ' -5' component records and ' -1' node rows
 * (1X,I2,I5|I10,6E12.5), ended by ' -3'. */
static int frd_shapes(ccx_text *t, const ccx_deck *d, ccx_results *r, wvbi_error *err) {
  size_t *block = calloc(r->n_modes + 1, sizeof *block);
  if (!block) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  int rc = WVBI_OK, format = 1;
  long mode = 0;
  double gk = NAN;
  for (char *line; !rc && (line = text_line(t));) {
    if (strncmp(line, "    1PGK", 8) == 0 && !parse_number(line + 8, strlen(line + 8), &gk))
      gk = NAN;
    else if (strncmp(line, "    1PMODE", 10) == 0 && !leading_long(line + 10, &mode))
      mode = 0;
    else if (strncmp(line, "  100C", 6) == 0) {
      long f = 0; /* atoi's 0 when the field is not a number */
      format = strlen(line) < 75 ? 1 : leading_long(line + 73, &f) ? (int)f : 0;
      if (format == 2)
        rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: binary .frd results: write the .frd in ASCII", t->path, t->line);
    } else if (strncmp(line, " -4  DISP", 9) == 0) {
      if (mode < 1 || (size_t)mode > r->n_modes) {
        rc = wvbi_error_set(err, WVBI_EINPUT,
                            "%s:%zu: displacements of mode %ld, but the .dat's eigenvalue table has modes 1..%zu: "
                            "the .frd and the .dat are not from the same run",
                            t->path, t->line, mode, r->n_modes);
        break;
      }
      double e = r->eig[mode - 1];
      if (!(fabs(gk - e) <= 1e-5 * fabs(e) + 1e-12)) {
        rc = wvbi_error_set(err, WVBI_EINPUT,
                            "%s:%zu: mode %ld has eigenvalue %.7g in the .frd and %.7g in the .dat: not the same run",
                            t->path, t->line, mode, gk, e);
        break;
      }
      block[mode - 1] = t->line;
      size_t w = format == 0 ? 5 : 10;
      while (!rc && (line = text_line(t)) && strncmp(line, " -3", 3) != 0) {
        if (strncmp(line, " -1", 3) != 0) continue;
        double u[3];
        char idbuf[16];
        long node;
        int ok = strlen(line) >= 3 + w + 36;
        if (ok) {
          snprintf(idbuf, sizeof idbuf, "%.*s", (int)w, line + 3);
          ok = parse_long(idbuf + strspn(idbuf, " "), &node);
        }
        for (int c = 0; ok && c < 3; c++) ok = parse_number(line + 3 + w + 12 * (size_t)c, 12, &u[c]);
        if (!ok)
          rc = wvbi_error_set(err, WVBI_EINPUT,
                              "%s:%zu: mode %ld: expected a node row ' -1' node D1 D2 D3 (E12.5 each), found '%s'",
                              t->path, t->line, mode, line);
        else
          results_store(r, d, (size_t)mode - 1, node, u);
      }
    }
  }
  if (!rc)
    rc = results_check(r, d, t->path, block, "is *NODE FILE, NSET=<deck set>, OUTPUT=2D, U in the *FREQUENCY step?",
                       err);
  free(block);
  return rc;
}

/* ---- Modes ------------------------------------------------------------------- */

double wvbi_bridge_ccx_deck_share(const wvbi_modes *m, size_t j, double deck_mass, double deck_mass_moment) {
  const size_t nn = m->n_nodes;
  double s = 0.0;
  for (size_t i = 0; i < nn; i++) {
    double w = 0.5 * (m->x[i + 1 < nn ? i + 1 : i] - m->x[i > 0 ? i - 1 : i]);
    const double *f = m->phi + (j * nn + i) * 3;
    s += w * (deck_mass * (f[0] * f[0] + f[1] * f[1]) + deck_mass_moment * f[2] * f[2]);
  }
  return s;
}

/* Shapes of mode j in wvbi axes at every station; the rigid-link end nodes
 * must move rigidly with the spine node (1 % of the mode's largest vertical
 * motion at the deck). */
static int mode_shape(const ccx_results *r, const ccx_deck *d, const ccx_axes *ax, size_t j, double *phi,
                      const char *path, wvbi_error *err) {
  double worst = 0.0, scale = 0.0, worst_x = 0.0;
  for (size_t i = 0; i < d->n; i++) {
    double u[3][3];
    for (int c = 0; c < 3; c++) {
      long k = find_id(d->set, d->n_set, d->node[3 * i + c]);
      axes_map(ax, r->u + (j * r->n_set + (size_t)k) * 3, u[c]);
    }
    const double *y = d->y + 3 * i;
    double alpha = (u[1][2] - u[2][2]) / (y[1] - y[2]);
    double h_rigid = u[2][2] + alpha * (y[0] - y[2]);
    phi[3 * i + 0] = u[0][1];
    phi[3 * i + 1] = u[0][2];
    phi[3 * i + 2] = alpha;
    scale = fmax(scale, fmax(fmax(fabs(u[0][1]), fabs(u[0][2])), fmax(fabs(u[1][2]), fabs(u[2][2]))));
    if (fabs(u[0][2] - h_rigid) > worst) worst = fabs(u[0][2] - h_rigid), worst_x = d->x[i];
  }
  if (worst > 1e-2 * scale)
    return wvbi_error_set(
        err, WVBI_EINPUT,
        "%s: mode %zu, x = %.6g m: the deck set's side nodes do not move rigidly with the spine node "
        "(vertical mismatch %.3g, largest deck displacement %.3g): are they the rigid-link end nodes?",
        path, j + 1, worst_x, worst, scale);
  return WVBI_OK;
}

static void mode_classify(wvbi_modes *m, size_t j, double mass, double moment) {
  const size_t nn = m->n_nodes;
  double s[3] = {0, 0, 0};
  for (size_t i = 0; i < nn; i++) {
    double w = 0.5 * (m->x[i + 1 < nn ? i + 1 : i] - m->x[i > 0 ? i - 1 : i]);
    const double *f = m->phi + (j * nn + i) * 3;
    s[0] += w * mass * f[0] * f[0];
    s[1] += w * mass * f[1] * f[1];
    s[2] += w * moment * f[2] * f[2];
  }
  double t = s[0] + s[1] + s[2];
  m->kind[j] = t > 0 ? wvbi_bridge_modes_classify(s[0] / t, s[1] / t, s[2] / t) : WVBI_MODE_COUPLED;
}

static int modes_make(const ccx_results *r, const ccx_deck *d, const ccx_axes *ax, const wvbi_bridge_ccx_spec *sp,
                      const char *shapes_path, wvbi_modes **out, wvbi_error *err) {
  wvbi_modes *m = wvbi_bridge_modes_alloc(d->n, r->n_modes);
  if (!m) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  for (size_t i = 0; i < d->n; i++) m->x[i] = d->x[i];
  size_t kept = 0;
  int rc = WVBI_OK;
  for (size_t j = 0; j < r->n_modes && !rc; j++) {
    double f = sqrt(r->eig[j]) / (2.0 * M_PI);
    if (sp->fmax_hz > 0 && f > sp->fmax_hz) continue;
    if (kept > 0 && f < m->freq_hz[kept - 1]) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s: mode %zu: frequencies not ascending", sp->dat, j + 1);
      break;
    }
    rc = mode_shape(r, d, ax, j, m->phi + kept * d->n * 3, shapes_path, err);
    if (rc) break;
    m->freq_hz[kept] = f;
    m->damping[kept] = sp->damping;
    m->n_modes = kept + 1;
    if (wvbi_bridge_ccx_deck_share(m, kept, sp->deck_mass, sp->deck_mass_moment) < sp->min_deck_share) continue;
    mode_classify(m, kept, sp->deck_mass, sp->deck_mass_moment);
    kept++;
  }
  m->n_modes = kept;
  if (!rc && kept == 0)
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s: no mode left (fmax_hz %g, min_deck_share %g)", sp->dat, sp->fmax_hz,
                        sp->min_deck_share);
  if (rc) {
    wvbi_bridge_modes_free(m);
    return rc;
  }
  *out = m;
  return WVBI_OK;
}

/* ---- Entry points ------------------------------------------------------------ */

void wvbi_bridge_ccx_spec_init(wvbi_bridge_ccx_spec *spec) {
  memset(spec, 0, sizeof *spec);
  spec->deck_set = "DECK";
  spec->axes = "x,y,z";
  spec->damping = 0.005;
}

static int spec_check(const wvbi_bridge_ccx_spec *sp, wvbi_error *err) {
  if (!sp->inp || !sp->dat) return wvbi_error_set(err, WVBI_EINPUT, "ccx import: the .inp and the .dat are required");
  if (!(sp->deck_mass > 0) || !(sp->deck_mass_moment > 0))
    return wvbi_error_set(err, WVBI_EINPUT,
                          "ccx import: deck_mass (%g kg/m) and deck_mass_moment (%g kg m^2/m) must be > 0 (they weigh "
                          "the kinetic-energy shares of each mode)",
                          sp->deck_mass, sp->deck_mass_moment);
  if (!(sp->damping >= 0 && sp->damping < 1))
    return wvbi_error_set(err, WVBI_EINPUT, "ccx import: damping %g is not in [0, 1)", sp->damping);
  if (!(sp->min_deck_share >= 0 && sp->min_deck_share < 1) || !(sp->fmax_hz >= 0) || !isfinite(sp->x_a1))
    return wvbi_error_set(err, WVBI_EINPUT, "ccx import: min_deck_share must be in [0, 1), fmax_hz >= 0, x_a1 finite");
  return WVBI_OK;
}

int wvbi_bridge_ccx_import(const wvbi_bridge_ccx_spec *spec, wvbi_modes **out, wvbi_error *err) {
  *out = NULL;
  wvbi_bridge_ccx_spec sp = *spec;
  if (!sp.deck_set) sp.deck_set = "DECK";
  ccx_axes ax;
  int rc = spec_check(&sp, err);
  if (!rc) rc = axes_parse(sp.axes ? sp.axes : "x,y,z", &ax, err);
  if (rc) return rc;
  ccx_model model = {0};
  ccx_deck deck = {0};
  ccx_results res = {0};
  ccx_text dat = {0}, frd = {0};
  rc = inp_read(&model, sp.inp, 0, err);
  if (!rc) rc = model_index(&model, sp.inp, err);
  if (!rc) rc = deck_build(&model, &ax, &sp, &deck, err);
  if (!rc) rc = text_open(&dat, sp.dat, err);
  if (!rc) rc = dat_table(&dat, &res, err);
  if (!rc) rc = results_alloc(&res, deck.n_set, err);
  if (!rc && !sp.frd) rc = dat_shapes(&dat, &deck, sp.deck_set, &res, err);
  if (!rc && sp.frd) rc = text_open(&frd, sp.frd, err);
  if (!rc && sp.frd) rc = frd_shapes(&frd, &deck, &res, err);
  if (!rc) rc = modes_make(&res, &deck, &ax, &sp, sp.frd ? sp.frd : sp.dat, out, err);
  free(dat.buf);
  free(frd.buf);
  results_free(&res);
  deck_free(&deck);
  model_free(&model);
  return rc;
}
