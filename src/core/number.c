/* Numbers read from users and numbers printed, in the C locale whatever the
 * host set (docs/design.md, "Numbers in the C locale"). A host's
 * setlocale(LC_ALL, "de_DE.UTF-8") made strtod stop at the '.' of "0.5" and
 * printf write "0,5": scenarios were refused or read 0.5 as 0 (libcyaml),
 * and case keys and tables changed. Parsing uses strtod_l with a C locale
 * object of its own; printing switches the calling thread's locale to it for
 * the call (uselocale). Nothing is process-wide: no setlocale.
 *
 * A number is decimal (docs/formats.md, "Numbers"): strtod's hexadecimal
 * (0x10 read as 16, 0x1p4), inf and nan are refused before it sees them. */
#define _GNU_SOURCE /* strtod_l */
#include "wvbi/core.h"

#include <errno.h>
#include <limits.h>
#include <locale.h>
#include <pthread.h>
#include <stdlib.h>

static locale_t c_locale;
static pthread_once_t c_once = PTHREAD_ONCE_INIT;

static void c_make(void) { c_locale = newlocale(LC_ALL_MASK, "C", (locale_t)0); }

/* The C locale, made once; (locale_t)0 only if newlocale ran out of memory
 * (the "C" locale always exists): then the thread's locale is used. */
static locale_t c_get(void) {
  pthread_once(&c_once, c_make);
  return c_locale;
}

static int is_digit(char c) { return c >= '0' && c <= '9'; }

/* The length of the decimal number at the start of s: [+-] digits [. digits]
 * or [+-] . digits, then an exponent e[+-]digits if it is complete; 0 when s
 * does not start with one. */
static size_t decimal_span(const char *s) {
  size_t i = s[0] == '+' || s[0] == '-';
  size_t digits = 0;
  for (; is_digit(s[i]); i++) digits++;
  if (s[i] == '.')
    for (i++; is_digit(s[i]); i++) digits++;
  if (!digits) return 0;
  if (s[i] == 'e' || s[i] == 'E') {
    size_t j = i + 1 + (s[i + 1] == '+' || s[i + 1] == '-');
    if (is_digit(s[j])) {
      while (is_digit(s[j])) j++;
      i = j;
    }
  }
  return i;
}

/* A lone 0 before an x: strtod would read on, "0x10" as 16. */
static int hex_prefix(const char *s, size_t n) {
  const size_t sign = s[0] == '+' || s[0] == '-';
  return n == sign + 1 && s[sign] == '0' && (s[n] == 'x' || s[n] == 'X');
}

int wvbi_core_parse_number_prefix(const char *s, double *v, const char **end) {
  const size_t n = decimal_span(s);
  if (!n) return -1;
  double x;
  if (hex_prefix(s, n)) {
    x = s[0] == '-' ? -0.0 : 0.0; /* only the 0 is decimal */
  } else {
    const locale_t c = c_get();
    char *e = NULL;
    errno = 0;
    x = c ? strtod_l(s, &e, c) : strtod(s, &e);
    if (e != s + n) return -1; /* not in the C locale (cannot happen) */
    if (errno == ERANGE) return -2;
  }
  *v = x;
  if (end) *end = s + n;
  return 0;
}

int wvbi_core_parse_number(const char *s, double *v) {
  const char *end = NULL;
  double x;
  const int rc = wvbi_core_parse_number_prefix(s, &x, &end);
  if (rc) return rc;
  if (*end) return -1;
  *v = x;
  return 0;
}

/* The digits of s, all of it, as m: 0, -1 when s is not digits, -2 beyond 2^64 - 1. */
static int digits_value(const char *s, unsigned long long *m) {
  if (!is_digit(*s)) return -1;
  unsigned long long x = 0;
  int over = 0;
  for (; is_digit(*s); s++) {
    const unsigned d = (unsigned)(*s - '0');
    if (x > (ULLONG_MAX - d) / 10)
      over = 1;
    else
      x = 10 * x + d;
  }
  if (*s) return -1;
  *m = x;
  return over ? -2 : 0;
}

int wvbi_core_parse_unsigned(const char *s, unsigned long long hi, unsigned long long *v) {
  unsigned long long m = 0;
  const int rc = digits_value(s, &m);
  if (rc) return rc;
  if (m > hi) return -2;
  *v = m;
  return 0;
}

int wvbi_core_parse_integer(const char *s, long long lo, long long hi, long long *v) {
  const int neg = s[0] == '-';
  unsigned long long m = 0;
  const int rc = digits_value(s + neg, &m);
  if (rc) return rc;
  long long x;
  if (!neg) {
    if (m > (unsigned long long)LLONG_MAX) return -2;
    x = (long long)m;
  } else {
    if (m > (unsigned long long)LLONG_MAX + 1) return -2;
    x = m ? -(long long)(m - 1) - 1 : 0; /* LLONG_MIN without overflow */
  }
  if (x < lo || x > hi) return -2;
  *v = x;
  return 0;
}

int wvbi_core_vsnprintf(char *buf, size_t n, const char *fmt, va_list ap) {
  const locale_t c = c_get();
  const locale_t old = c ? uselocale(c) : (locale_t)0;
  const int r = vsnprintf(buf, n, fmt, ap);
  if (c) uselocale(old);
  return r;
}

int wvbi_core_snprintf(char *buf, size_t n, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  const int r = wvbi_core_vsnprintf(buf, n, fmt, ap);
  va_end(ap);
  return r;
}

int wvbi_core_vfprintf(FILE *f, const char *fmt, va_list ap) {
  const locale_t c = c_get();
  const locale_t old = c ? uselocale(c) : (locale_t)0;
  const int r = vfprintf(f, fmt, ap);
  if (c) uselocale(old);
  return r;
}

int wvbi_core_fprintf(FILE *f, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  const int r = wvbi_core_vfprintf(f, fmt, ap);
  va_end(ap);
  return r;
}

int wvbi_core_in_c_locale(int (*fn)(void *ctx), void *ctx) {
  const locale_t c = c_get();
  const locale_t old = c ? uselocale(c) : (locale_t)0;
  const int r = fn(ctx);
  if (c) uselocale(old);
  return r;
}
