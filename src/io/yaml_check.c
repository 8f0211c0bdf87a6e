/* Schema check of a YAML document against the libcyaml schema, with the
 * position of every key path, so that each error names file:line:column and
 * the key (libcyaml itself reports neither the file nor the full key path).
 * The positions are kept for the caller's later errors (a scenario's
 * physical ranges, a vehicle file's values); libcyaml's load, in the C
 * locale, is here too: scenario and vehicle files both use them. */
#include <ctype.h>
#include <cyaml/cyaml.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <yaml.h>

#include "wvbi/io.h"

#define MAX_REPORTED 12

typedef struct key_pos {
  char *path;
  int line, col; /* 1-based position of the value */
} key_pos;

struct wvbi_io_yaml_keys {
  char *file; /* named in the messages (owned) */
  key_pos *e; /* every key path written, in the order read */
  size_t n, cap;
  char *errors; /* accumulated messages, one per line */
  size_t n_errors;
};

static void index_add(wvbi_io_yaml_keys *idx, const char *path, const yaml_node_t *node) {
  if (idx->n == idx->cap) {
    size_t cap = idx->cap ? idx->cap * 2 : 128;
    key_pos *ne = realloc(idx->e, cap * sizeof *ne);
    if (!ne) return;
    idx->e = ne;
    idx->cap = cap;
  }
  idx->e[idx->n].path = strdup(path);
  idx->e[idx->n].line = (int)node->start_mark.line + 1;
  idx->e[idx->n].col = (int)node->start_mark.column + 1;
  idx->n++;
}

static void append_error(wvbi_io_yaml_keys *idx, int line, int col, const char *path, const char *msg) {
  idx->n_errors++;
  if (idx->n_errors > MAX_REPORTED) return;
  char buf[1024];
  /* the file's path shortened when long, never the reason (wvbi_core_format_message) */
  size_t n;
  if (idx->n_errors == MAX_REPORTED)
    n = wvbi_core_format_message(buf, sizeof buf, "%s: more errors not shown\n", idx->file);
  else
    n = wvbi_core_format_message(buf, sizeof buf, "%s:%d:%d: %s%s%s\n", idx->file, line, col, path, path[0] ? ": " : "",
                                 msg);
  /* One line per error: control characters of a key or value (a quoted "\n") shown escaped. */
  char out[4 * sizeof buf];
  size_t k = 0;
  for (size_t i = 0; i < n; i++) {
    const unsigned char ch = (unsigned char)buf[i];
    if (i == n - 1 || (ch >= 0x20 && ch != 0x7f))
      out[k++] = (char)ch;
    else if (ch == '\n')
      k += (size_t)snprintf(out + k, 3, "\\n");
    else if (ch == '\t')
      k += (size_t)snprintf(out + k, 3, "\\t");
    else
      k += (size_t)snprintf(out + k, 5, "\\x%02x", ch);
  }
  out[k] = '\0';
  size_t old = idx->errors ? strlen(idx->errors) : 0;
  char *ne = realloc(idx->errors, old + k + 1);
  if (!ne) return;
  memcpy(ne + old, out, k + 1);
  idx->errors = ne;
}

void wvbi_io_yaml_pos(const wvbi_io_yaml_keys *idx, const char *path, int *line, int *col) {
  char *p = strdup(path);
  *line = *col = 1;
  while (p) {
    for (size_t i = 0; i < idx->n; i++)
      if (strcmp(idx->e[i].path, p) == 0) {
        *line = idx->e[i].line;
        *col = idx->e[i].col;
        free(p);
        return;
      }
    char *cut = strrchr(p, '.');
    char *br = strrchr(p, '[');
    if (br && (!cut || br > cut)) cut = br;
    if (!cut) break;
    *cut = '\0';
  }
  free(p);
}

void wvbi_io_yaml_error(wvbi_io_yaml_keys *idx, const char *path, const char *fmt, ...) {
  /* Past the messages shown only the count matters: the position lookup is a
   * scan of the index, and 38 000 failing entries made it quadratic (10 s). */
  if (idx->n_errors >= MAX_REPORTED) {
    idx->n_errors++;
    return;
  }
  char msg[900];
  va_list ap;
  va_start(ap, fmt);
  wvbi_core_vformat_message(msg, sizeof msg, fmt, ap);
  va_end(ap);
  int line, col;
  wvbi_io_yaml_pos(idx, path, &line, &col);
  append_error(idx, line, col, path, msg);
}

static void node_error(wvbi_io_yaml_keys *idx, const yaml_node_t *node, const char *path, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static void node_error(wvbi_io_yaml_keys *idx, const yaml_node_t *node, const char *path, const char *fmt, ...) {
  char msg[900];
  va_list ap;
  va_start(ap, fmt);
  wvbi_core_vformat_message(msg, sizeof msg, fmt, ap);
  va_end(ap);
  append_error(idx, (int)node->start_mark.line + 1, (int)node->start_mark.column + 1, path, msg);
}

/* "'text'", "a mapping", "a list" or "nothing" for messages. */
static void describe(const yaml_node_t *n, char *buf, size_t size) {
  if (n->type == YAML_MAPPING_NODE)
    snprintf(buf, size, "a mapping");
  else if (n->type == YAML_SEQUENCE_NODE)
    snprintf(buf, size, "a list");
  else if (n->data.scalar.length == 0)
    snprintf(buf, size, "nothing");
  else
    snprintf(buf, size, "'%.*s'", (int)(n->data.scalar.length > 60 ? 60 : n->data.scalar.length),
             (const char *)n->data.scalar.value);
}

/* An integer of a field of `size` bytes, as libcyaml will read it: libcyaml
 * parses with base 0 (010 is octal 8) and refuses a value out of range with
 * "Invalid value" and no position, so both are reported here. */
static void check_int(wvbi_io_yaml_keys *idx, const yaml_node_t *node, const char *where, const char *s,
                      const char *found, int is_signed, size_t size) {
  const char *d = s + (*s == '+' || (is_signed && *s == '-'));
  if (!isdigit((unsigned char)*d) || d[strspn(d, "0123456789")] != '\0') {
    node_error(idx, node, where, "expected %s, found %s", is_signed ? "an integer" : "a non-negative integer", found);
    return;
  }
  if (d[0] == '0' && d[1] != '\0') {
    node_error(idx, node, where, "expected a decimal integer, found %s (with a leading zero YAML reads it as octal)",
               found);
    return;
  }
  const unsigned bits = size >= 8 ? 64 : (unsigned)(8 * size);
  if (is_signed) {
    long long v;
    const long long hi = bits == 64 ? LLONG_MAX : (1LL << (bits - 1)) - 1, lo = -hi - 1;
    if (wvbi_core_parse_integer(s + (*s == '+'), lo, hi, &v))
      node_error(idx, node, where, "expected an integer from %lld to %lld, found %s", lo, hi, found);
  } else {
    unsigned long long v;
    const unsigned long long hi = bits == 64 ? ULLONG_MAX : (1ULL << bits) - 1;
    if (wvbi_core_parse_unsigned(s + (*s == '+'), hi, &v))
      node_error(idx, node, where, "expected a non-negative integer up to %llu, found %s", hi, found);
  }
}

/* A decimal number (libcyaml's strtod also reads 0x10, 0x1p4 and, in the
 * host's locale, "0,5"; it is run in the C locale: wvbi_io_yaml_load). */
static int scalar_is_float(const char *s) {
  double v;
  return wvbi_core_parse_number(s, &v) == 0;
}

static int scalar_is_bool(const char *s) {
  static const char *ok[] = {"true", "false", "yes", "no", "on", "off", "1", "0"};
  for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++)
    if (strcasecmp(s, ok[i]) == 0) return 1;
  return 0;
}

static void walk(wvbi_io_yaml_keys *idx, yaml_document_t *doc, yaml_node_t *node, const cyaml_schema_value_t *schema,
                 const char *path);

static void walk_mapping(wvbi_io_yaml_keys *idx, yaml_document_t *doc, yaml_node_t *node,
                         const cyaml_schema_value_t *schema, const char *path) {
  const cyaml_schema_field_t *fields = schema->mapping.fields;
  size_t nf = 0;
  while (fields[nf].key) nf++;
  char *seen = calloc(nf + 1, 1);
  if (!seen) return;
  for (yaml_node_pair_t *pair = node->data.mapping.pairs.start; pair < node->data.mapping.pairs.top; pair++) {
    yaml_node_t *k = yaml_document_get_node(doc, pair->key);
    yaml_node_t *v = yaml_document_get_node(doc, pair->value);
    if (!k || !v) continue;
    if (k->type != YAML_SCALAR_NODE) {
      node_error(idx, k, path, "expected a key name, found a %s", k->type == YAML_MAPPING_NODE ? "mapping" : "list");
      continue;
    }
    const char *key = (const char *)k->data.scalar.value;
    if (memchr(key, '\0', k->data.scalar.length)) {
      node_error(idx, k, path[0] ? path : "(top level)", "expected a key name without NUL characters, found '%s'", key);
      continue;
    }
    char sub[512];
    snprintf(sub, sizeof sub, "%s%s%s", path, path[0] ? "." : "", key);
    size_t f = 0;
    while (f < nf && strcmp(fields[f].key, key) != 0) f++;
    if (f == nf) {
      char allowed[600] = "";
      for (size_t i = 0; i < nf; i++) {
        strncat(allowed, fields[i].key, sizeof allowed - strlen(allowed) - 3);
        if (i + 1 < nf) strncat(allowed, ", ", sizeof allowed - strlen(allowed) - 1);
      }
      node_error(idx, k, sub, "unknown key (expected one of: %s)", allowed);
      continue;
    }
    if (seen[f]) {
      node_error(idx, k, sub, "key given twice");
      continue;
    }
    seen[f] = 1;
    index_add(idx, sub, v);
    walk(idx, doc, v, &fields[f].value, sub);
  }
  for (size_t f = 0; f < nf; f++)
    if (!seen[f] && !(fields[f].value.flags & CYAML_FLAG_OPTIONAL)) {
      char sub[512];
      snprintf(sub, sizeof sub, "%s%s%s", path, path[0] ? "." : "", fields[f].key);
      node_error(idx, node, sub, "required key is missing");
    }
  free(seen);
}

static void walk(wvbi_io_yaml_keys *idx, yaml_document_t *doc, yaml_node_t *node, const cyaml_schema_value_t *schema,
                 const char *path) {
  char found[96];
  describe(node, found, sizeof found);
  const char *where = path[0] ? path : "(top level)";
  switch (schema->type) {
  case CYAML_MAPPING:
    if (node->type != YAML_MAPPING_NODE) {
      node_error(idx, node, where, "expected a mapping of keys, found %s", found);
      return;
    }
    walk_mapping(idx, doc, node, schema, path);
    return;
  case CYAML_SEQUENCE:
  case CYAML_SEQUENCE_FIXED: {
    if (node->type != YAML_SEQUENCE_NODE) {
      node_error(idx, node, where, "expected a list, found %s", found);
      return;
    }
    size_t n = (size_t)(node->data.sequence.items.top - node->data.sequence.items.start);
    if (n < schema->sequence.min || n > schema->sequence.max) {
      if (schema->sequence.max == CYAML_UNLIMITED)
        node_error(idx, node, where, "expected a list of at least %u entries, found %zu", schema->sequence.min, n);
      else
        node_error(idx, node, where, "expected a list of %u to %u entries, found %zu", schema->sequence.min,
                   schema->sequence.max, n);
    }
    size_t i = 0;
    for (yaml_node_item_t *it = node->data.sequence.items.start; it < node->data.sequence.items.top; it++, i++) {
      yaml_node_t *v = yaml_document_get_node(doc, *it);
      if (!v) continue;
      char sub[512];
      snprintf(sub, sizeof sub, "%s[%zu]", path, i);
      index_add(idx, sub, v);
      walk(idx, doc, v, schema->sequence.entry, sub);
    }
    return;
  }
  default: break;
  }
  if (node->type != YAML_SCALAR_NODE) {
    node_error(idx, node, where, "expected a single value, found %s", found);
    return;
  }
  const char *s = (const char *)node->data.scalar.value;
  /* "a\0b" in double quotes: C would see "a" */
  if (memchr(s, '\0', node->data.scalar.length)) {
    node_error(idx, node, where, "expected a text without NUL characters, found %s", found);
    return;
  }
  switch (schema->type) {
  case CYAML_INT:
  case CYAML_UINT: check_int(idx, node, where, s, found, schema->type == CYAML_INT, schema->data_size); break;
  case CYAML_FLOAT:
    if (!scalar_is_float(s)) node_error(idx, node, where, "expected a decimal number, found %s", found);
    break;
  case CYAML_BOOL:
    if (!scalar_is_bool(s)) node_error(idx, node, where, "expected true or false, found %s", found);
    break;
  case CYAML_ENUM: {
    char allowed[400] = "";
    int ok = 0;
    for (uint32_t i = 0; i < schema->enumeration.count; i++) {
      if (strcmp(s, schema->enumeration.strings[i].str) == 0) ok = 1;
      strncat(allowed, schema->enumeration.strings[i].str, sizeof allowed - strlen(allowed) - 3);
      if (i + 1 < schema->enumeration.count) strncat(allowed, ", ", sizeof allowed - strlen(allowed) - 1);
    }
    if (!ok) node_error(idx, node, where, "expected one of %s, found %s", allowed, found);
    break;
  }
  case CYAML_STRING:
    if (node->data.scalar.length < schema->string.min)
      node_error(idx, node, where, "expected a text of at least %u characters, found %s", schema->string.min, found);
    else if (node->data.scalar.length > schema->string.max)
      node_error(idx, node, where, "expected a text of at most %u characters, found %s", schema->string.max, found);
    break;
  default: break;
  }
}

/* libyaml's error, at its place. */
static void parser_error(wvbi_io_yaml_keys *idx, const yaml_parser_t *parser) {
  char msg[600];
  snprintf(msg, sizeof msg, "malformed YAML: %s%s%s", parser->problem ? parser->problem : "syntax error",
           parser->context ? " " : "", parser->context ? parser->context : "");
  append_error(idx, (int)parser->problem_mark.line + 1, (int)parser->problem_mark.column + 1, "", msg);
}

static void check(wvbi_io_yaml_keys *idx, const char *text, size_t len, const cyaml_schema_value_t *schema) {
  yaml_parser_t parser;
  yaml_document_t doc;
  if (!yaml_parser_initialize(&parser)) {
    append_error(idx, 1, 1, "", "cannot initialise the YAML parser");
    return;
  }
  yaml_parser_set_input_string(&parser, (const unsigned char *)text, len);
  if (!yaml_parser_load(&parser, &doc)) {
    parser_error(idx, &parser);
    yaml_parser_delete(&parser);
    return;
  }
  yaml_node_t *root = yaml_document_get_root_node(&doc);
  if (!root)
    append_error(idx, 1, 1, "", "empty scenario file, expected a mapping with a 'bridge' section");
  else
    walk(idx, &doc, root, schema, "");
  yaml_document_delete(&doc);
  /* One document: what follows it (after a '...' or '---') is an error here,
   * at its place; libcyaml would report it without one. */
  yaml_document_t more;
  if (!yaml_parser_load(&parser, &more)) {
    parser_error(idx, &parser);
  } else {
    const yaml_node_t *next = yaml_document_get_root_node(&more);
    if (next)
      append_error(idx, (int)next->start_mark.line + 1, (int)next->start_mark.column + 1, "",
                   "a second YAML document, expected one in a scenario file");
    yaml_document_delete(&more);
  }
  yaml_parser_delete(&parser);
}

wvbi_io_yaml_keys *wvbi_io_yaml_index(const char *file, const char *text, size_t len, const void *schema) {
  wvbi_io_yaml_keys *keys = calloc(1, sizeof *keys);
  if (keys) keys->file = strdup(file);
  if (!keys || !keys->file) {
    free(keys);
    return NULL;
  }
  check(keys, text, len, schema);
  return keys;
}

int wvbi_io_yaml_check(const char *file, const char *text, size_t len, const void *schema, wvbi_io_yaml_keys **keys,
                       wvbi_error *err) {
  *keys = wvbi_io_yaml_index(file, text, len, schema);
  if (!*keys) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  if ((*keys)->n_errors == 0) return WVBI_OK;
  char *msg = (*keys)->errors;
  const size_t n = msg ? strlen(msg) : 0;
  if (n && msg[n - 1] == '\n') msg[n - 1] = '\0';
  const int rc = wvbi_error_set(err, WVBI_EINPUT, "%s", n ? msg : "invalid file");
  wvbi_io_yaml_keys_free(*keys);
  *keys = NULL;
  return rc;
}

size_t wvbi_io_yaml_errors(const wvbi_io_yaml_keys *keys) { return keys->n_errors; }

const char *wvbi_io_yaml_messages(const wvbi_io_yaml_keys *keys) { return keys->errors; }

int wvbi_io_yaml_find(const wvbi_io_yaml_keys *keys, const char *key, size_t key_len, int *line, int *col) {
  for (size_t i = 0; keys && i < keys->n; i++)
    if (strlen(keys->e[i].path) == key_len && strncmp(keys->e[i].path, key, key_len) == 0) {
      *line = keys->e[i].line;
      *col = keys->e[i].col;
      return 1;
    }
  return 0;
}

void wvbi_io_yaml_keys_free(wvbi_io_yaml_keys *keys) {
  if (!keys) return;
  for (size_t i = 0; i < keys->n; i++) free(keys->e[i].path);
  free(keys->e);
  free(keys->errors);
  free(keys->file);
  free(keys);
}

typedef struct cyaml_call {
  const char *text;
  size_t len;
  const cyaml_config_t *cfg;
  const cyaml_schema_value_t *schema;
  void **out;
} cyaml_call;

static int cyaml_call_load(void *ctx) {
  const cyaml_call *c = ctx;
  return (int)cyaml_load_data((const uint8_t *)c->text, c->len, c->cfg, c->schema, (cyaml_data_t **)c->out, NULL);
}

int wvbi_io_yaml_load(const char *text, size_t len, const void *config, const void *schema, void **out) {
  cyaml_call c = {text, len, config, schema, out};
  return wvbi_core_in_c_locale(cyaml_call_load, &c);
}
