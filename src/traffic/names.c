/* A pool of names of any length (recording_impl.h): blocks of 64 KiB, or one
 * of its own for a longer name, chained; a name never moves once copied. */
#include <stdlib.h>
#include <string.h>

#include "traffic/recording_impl.h"

struct name_block {
  name_block *next;
  size_t used, cap;
  char text[]; /* cap bytes */
};

enum { NAME_BLOCK = 65536 };

const char *wvbi_traffic_names_add(name_pool *p, const char *s) {
  const size_t n = strlen(s) + 1;
  name_block *b = p->head;
  if (!b || b->cap - b->used < n) {
    const size_t cap = n > NAME_BLOCK ? n : NAME_BLOCK;
    name_block *nb = malloc(sizeof *nb + cap);
    if (!nb) return NULL;
    nb->used = 0;
    nb->cap = cap;
    if (b && n > NAME_BLOCK) { /* a long name's own block goes behind the current one, which keeps filling */
      nb->next = b->next;
      b->next = nb;
    } else {
      nb->next = b;
      p->head = nb;
    }
    p->bytes += sizeof *nb + cap;
    b = nb;
  }
  char *d = b->text + b->used;
  memcpy(d, s, n);
  b->used += n;
  return d;
}

void wvbi_traffic_names_free(name_pool *p) {
  for (name_block *b = p->head, *next; b; b = next) {
    next = b->next;
    free(b);
  }
  p->head = NULL;
  p->bytes = 0;
}
