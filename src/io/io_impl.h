/* Private to the io module: numbers as text, byte for byte what printf
 * writes, for the CSV writer (and its unit test). */
#ifndef WVBI_IO_IMPL_H
#define WVBI_IO_IMPL_H

#include <stddef.h>

/* Room for any %.*g with digits <= 17 ("-1.2345678901234567e-308") and any long. */
#define WVBI_IO_NUMBER_LEN 32

/* Writes what snprintf(buf, WVBI_IO_NUMBER_LEN, "%.*g", digits, v) writes
 * (glibc, round to nearest) and returns its length; 1 <= digits <= 17. */
size_t wvbi_io_format_double(char *buf, double v, int digits);
/* Writes what "%ld" writes and returns its length. */
size_t wvbi_io_format_long(char *buf, long v);

#endif
