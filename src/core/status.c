/* Status strings and error context (see include/wvbi/core.h). */
#include "wvbi/core.h"

#include <stdarg.h>
#include <stdio.h>

const char *wvbi_status_str(int status) {
  switch (status) {
#define WVBI_X_CASE(name, code, text) \
  case code:                          \
    return text;
    WVBI_STATUS_LIST(WVBI_X_CASE)
#undef WVBI_X_CASE
  default:
    return "unknown status";
  }
}

int wvbi_error_set(wvbi_error *err, int status, const char *fmt, ...) {
  if (err) {
    va_list ap;
    va_start(ap, fmt);
    wvbi_core_vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
    err->status = status;
  }
  return status;
}
