/* YAML input within limits: the file's size and the nesting depth of its
 * collections are bounded before libyaml and libcyaml see the document.
 * Why: libyaml's scanner keeps a simple-key slot per flow level and checks
 * every slot at every token, so deep flow nesting costs O(depth^2) (100 000
 * nested '[' took 52 s), and the loaders recurse per level. The limits are
 * documented in docs/scenario.md, "Limits". */
#include <stdio.h>
#include <stdlib.h>
#include <yaml.h>

#include "wvbi/io.h"

/* Walks the events up to the first level beyond the limit, or to a second
 * document (the loaders read the first and would ignore the rest). A syntax
 * error is left to the parser that follows (which reports it with its own
 * message), so only the depth and the documents are judged here. */
static int check_depth(const char *path, const char *text, size_t len, const char *what, wvbi_error *err) {
  yaml_parser_t p;
  if (!yaml_parser_initialize(&p)) return wvbi_error_set(err, WVBI_ENOMEM, "%s: out of memory", path);
  yaml_parser_set_input_string(&p, (const unsigned char *)text, len);
  int depth = 0, documents = 0, rc = WVBI_OK;
  for (;;) {
    yaml_event_t ev;
    if (!yaml_parser_parse(&p, &ev)) break;
    const yaml_event_type_t type = ev.type;
    if (type == YAML_SEQUENCE_START_EVENT || type == YAML_MAPPING_START_EVENT) {
      if (++depth > WVBI_YAML_MAX_DEPTH) {
        rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu:%zu: nested deeper than %d levels, the limit of %s", path,
                            ev.start_mark.line + 1, ev.start_mark.column + 1, WVBI_YAML_MAX_DEPTH, what);
        yaml_event_delete(&ev);
        break;
      }
    } else if (type == YAML_SEQUENCE_END_EVENT || type == YAML_MAPPING_END_EVENT) {
      depth--;
    } else if (type == YAML_DOCUMENT_START_EVENT && ++documents > 1) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu:%zu: a second YAML document, expected one in %s", path,
                          ev.start_mark.line + 1, ev.start_mark.column + 1, what);
      yaml_event_delete(&ev);
      break;
    }
    yaml_event_delete(&ev);
    if (type == YAML_STREAM_END_EVENT) break;
  }
  yaml_parser_delete(&p);
  return rc;
}

char *wvbi_io_yaml_read(const char *path, const char *what, size_t *len, wvbi_error *err) {
  size_t n = 0;
  char *text = wvbi_core_read_file_max(path, WVBI_YAML_MAX_BYTES, what, &n, err);
  if (!text) return NULL;
  if (check_depth(path, text, n, what, err)) {
    free(text);
    return NULL;
  }
  if (len) *len = n;
  return text;
}
