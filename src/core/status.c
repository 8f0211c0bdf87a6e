/* Status strings and error context (see include/wvbi/core.h). */
#include "wvbi/core.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *wvbi_status_str(int status) {
  switch (status) {
#define WVBI_X_CASE(name, code, text)                                                                                  \
  case code: return text;
    WVBI_STATUS_LIST(WVBI_X_CASE)
#undef WVBI_X_CASE
  default: return "unknown status";
  }
}

static int is_blank(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
static int is_continuation(char c) { return ((unsigned char)c & 0xc0) == 0x80; }

/* Every word of s[0..len) longer than WVBI_CORE_WORD_MAX as its first and
 * last WVBI_CORE_WORD_KEPT bytes around "..." (not within a UTF-8
 * character), in place; returns the new length. */
static size_t shorten_words(char *s, size_t len) {
  size_t o = 0;
  for (size_t i = 0; i < len;) {
    size_t j = i;
    if (is_blank(s[i]))
      j++;
    else
      while (j < len && !is_blank(s[j])) j++;
    if (j - i <= WVBI_CORE_WORD_MAX) {
      memmove(s + o, s + i, j - i);
      o += j - i;
    } else {
      size_t head = WVBI_CORE_WORD_KEPT, tail = j - WVBI_CORE_WORD_KEPT;
      while (head > 0 && is_continuation(s[i + head])) head--;
      while (tail < j && is_continuation(s[tail])) tail++;
      memmove(s + o, s + i, head);
      memcpy(s + o + head, "...", 3);
      memmove(s + o + head + 3, s + tail, j - tail);
      o += head + 3 + (j - tail);
    }
    i = j;
  }
  s[o] = '\0';
  return o;
}

/* s (len bytes) into buf of n: whole, or its start and end around " ... ". */
static size_t fit(char *buf, size_t n, const char *s, size_t len) {
  if (n < 16) { /* no room for both ends */
    const size_t k = n && len >= n ? n - 1 : len;
    if (n) memcpy(buf, s, k), buf[k] = '\0';
    return k;
  }
  if (len < n) {
    memcpy(buf, s, len + 1);
    return len;
  }
  const size_t room = n - 1 - 5;
  size_t head = room / 2, tail = len - (room - head);
  while (head > 0 && is_continuation(s[head])) head--;
  while (tail < len && is_continuation(s[tail])) tail++;
  memcpy(buf, s, head);
  memcpy(buf + head, " ... ", 5);
  memcpy(buf + head + 5, s + tail, len - tail + 1);
  return head + 5 + len - tail;
}

size_t wvbi_core_vformat_message(char *buf, size_t n, const char *fmt, va_list ap) {
  va_list again;
  va_copy(again, ap);
  const int len = wvbi_core_vsnprintf(NULL, 0, fmt, ap);
  char *s = len >= 0 ? malloc((size_t)len + 1) : NULL;
  size_t out;
  if (s) {
    wvbi_core_vsnprintf(s, (size_t)len + 1, fmt, again);
    out = fit(buf, n, s, shorten_words(s, (size_t)len));
    free(s);
  } else { /* out of memory: as much as fits */
    const int k = wvbi_core_vsnprintf(buf, n, fmt, again);
    out = k < 0 ? 0 : (size_t)k < n ? (size_t)k : n - 1;
    if (k < 0) buf[0] = '\0';
  }
  va_end(again);
  return out;
}

size_t wvbi_core_format_message(char *buf, size_t n, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  const size_t out = wvbi_core_vformat_message(buf, n, fmt, ap);
  va_end(ap);
  return out;
}

int wvbi_error_set(wvbi_error *err, int status, const char *fmt, ...) {
  if (err) {
    va_list ap;
    va_start(ap, fmt);
    wvbi_core_vformat_message(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
    err->status = status;
  }
  return status;
}
