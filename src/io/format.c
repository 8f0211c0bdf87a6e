/* %.*g and %ld without printf: the CSV writer spent more time in glibc's
 * multi-precision __printf_fp than SUMO took for a peak-hour recording.
 *
 * A finite double is m 2^e exactly (m < 2^53). In the binades
 * 2^-17 <= |v| < 2^50 (7.6e-6 to 1.1e15) and with t = 16 - floor(E log10 2)
 * for |v| in [2^E, 2^(E+1)), v 10^t lies in [10^16, 2 10^17): m 10^t < 2^127
 * is an exact 128-bit integer, its top bits the integer part A (17 or 18
 * digits) and its low -e bits the fraction. A divided by 10^(digits(A) - P)
 * with the remainder and the fraction deciding the last digit (half to even)
 * is v correctly rounded to P significant digits, as glibc rounds. Zero is
 * written directly; everything else (and compilers without __int128) goes to
 * snprintf. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "io/io_impl.h"
#include "wvbi/core.h"

#ifdef __SIZEOF_INT128__
__extension__ typedef unsigned __int128 u128;

/* clang-format off */
static const uint64_t pow10_u64[20] = {
  1u, 10u, 100u, 1000u, 10000u, 100000u, 1000000u, 10000000u, 100000000u, 1000000000u, 10000000000u,
  100000000000u, 1000000000000u, 10000000000000u, 100000000000000u, 1000000000000000u,
  10000000000000000u, 100000000000000000u, 1000000000000000000u, 10000000000000000000u};
/* clang-format on */

#define FAST_E_MIN (-17)
#define FAST_E_MAX 49

/* The P digits of q (10^(P-1) <= q < 10^P) with decimal exponent X laid out
 * as %g does: style e when X < -4 or X >= P, else f; no trailing zeros. */
static size_t layout_g(char *buf, int neg, uint64_t q, int X, int P) {
  char dig[17];
  for (int i = P - 1; i >= 0; i--, q /= 10) dig[i] = (char)('0' + q % 10);
  int nz = P; /* digits up to the last non-zero one */
  while (nz > 1 && dig[nz - 1] == '0') nz--;
  char *o = buf;
  if (neg) *o++ = '-';
  if (X < -4 || X >= P) {
    *o++ = dig[0];
    if (nz > 1) {
      *o++ = '.';
      memcpy(o, dig + 1, (size_t)nz - 1);
      o += nz - 1;
    }
    *o++ = 'e';
    *o++ = X < 0 ? '-' : '+';
    const int a = X < 0 ? -X : X; /* |X| <= 16 here */
    *o++ = (char)('0' + a / 10);
    *o++ = (char)('0' + a % 10);
  } else if (X >= 0) {
    memcpy(o, dig, (size_t)X + 1); /* the integer part keeps its zeros */
    o += X + 1;
    if (nz > X + 1) {
      *o++ = '.';
      memcpy(o, dig + X + 1, (size_t)(nz - X - 1));
      o += nz - X - 1;
    }
  } else {
    *o++ = '0';
    *o++ = '.';
    for (int i = 0; i < -X - 1; i++) *o++ = '0';
    memcpy(o, dig, (size_t)nz);
    o += nz;
  }
  *o = '\0';
  return (size_t)(o - buf);
}

/* |v| = m 2^(E-52), E in [FAST_E_MIN, FAST_E_MAX], rounded to P digits. */
static size_t format_fast(char *buf, int neg, uint64_t m, int E, int P) {
  const int k = 52 - E; /* fraction bits, 3..69 */
  /* floor(E log10 2) as floor(E 78913 / 2^18), exact for |E| < 1000; the
   * offset keeps the shifted value non-negative */
  const int L = (int)((unsigned)(E * 78913 + 6 * 262144) >> 18) - 6;
  const int t = 16 - L; /* 2..22 */
  u128 p = (u128)m * pow10_u64[t < 19 ? t : 19];
  if (t > 19) p *= pow10_u64[t - 19];
  const uint64_t A = (uint64_t)(p >> k);
  const u128 F = p & (((u128)1 << k) - 1);
  const int D = A >= pow10_u64[17] ? 18 : 17;
  int X = D - 1 - t;
  const int drop = D - P;
  uint64_t q;
  int up;
  if (drop == 0) {
    q = A;
    const u128 half = (u128)1 << (k - 1);
    up = F > half || (F == half && (q & 1));
  } else {
    const uint64_t d = pow10_u64[drop], r = A % d, h = d / 2;
    q = A / d;
    up = r > h || (r == h && (F != 0 || (q & 1)));
  }
  q += (uint64_t)up;
  if (q == pow10_u64[P]) { /* 9.99..95 -> 10.0: one more decade */
    q = pow10_u64[P - 1];
    X++;
  }
  return layout_g(buf, neg, q, X, P);
}
#endif

size_t wvbi_io_format_double(char *buf, double v, int digits) {
#ifdef __SIZEOF_INT128__
  uint64_t bits;
  memcpy(&bits, &v, sizeof bits);
  const int neg = (int)(bits >> 63);
  const int biased = (int)(bits >> 52) & 0x7ff;
  const uint64_t frac = bits & ((UINT64_C(1) << 52) - 1);
  if (digits >= 1 && digits <= 17) {
    if (biased == 0 && frac == 0) {
      char *o = buf;
      if (neg) *o++ = '-';
      *o++ = '0';
      *o = '\0';
      return (size_t)(o - buf);
    }
    const int E = biased - 1023;
    if (E >= FAST_E_MIN && E <= FAST_E_MAX) return format_fast(buf, neg, frac | UINT64_C(1) << 52, E, digits);
  }
#endif
  const int n = wvbi_core_snprintf(buf, WVBI_IO_NUMBER_LEN, "%.*g", digits, v); /* '.' in any host locale */
  if (n < 0) {
    buf[0] = '\0';
    return 0;
  }
  return (size_t)n < WVBI_IO_NUMBER_LEN ? (size_t)n : WVBI_IO_NUMBER_LEN - 1;
}

size_t wvbi_io_format_long(char *buf, long v) {
  /* the magnitude in unsigned arithmetic: -LONG_MIN overflows a long */
  unsigned long u = v < 0 ? 0ul - (unsigned long)v : (unsigned long)v;
  char tmp[24];
  size_t n = 0;
  do {
    tmp[n++] = (char)('0' + u % 10);
    u /= 10;
  } while (u);
  char *o = buf;
  if (v < 0) *o++ = '-';
  while (n) *o++ = tmp[--n];
  *o = '\0';
  return (size_t)(o - buf);
}
