/* Atomic text files and gnuplot invocation. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "wvbi/output.h"

int wvbi_output_write_text(const char *path, const char *text, wvbi_error *err) {
  size_t n = strlen(path) + 8;
  char *tmp = malloc(n);
  if (!tmp) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  snprintf(tmp, n, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  int rc = WVBI_OK;
  if (!f || fputs(text, f) < 0 || fclose(f) != 0 || rename(tmp, path) != 0) {
    rc = wvbi_error_set(err, WVBI_EIO, "%s: cannot write: %s", path, strerror(errno));
    remove(tmp);
  }
  free(tmp);
  return rc;
}

int wvbi_output_run_gnuplot(const char *dir, const char *script, wvbi_error *err) {
  size_t n = strlen(dir) + strlen(script) + 64;
  char *cmd = malloc(n);
  if (!cmd) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  snprintf(cmd, n, "cd '%s' && gnuplot '%s' 2>&1", dir, script);
  int st = system(cmd);
  free(cmd);
  if (st == -1 || !WIFEXITED(st) || WEXITSTATUS(st) != 0)
    return wvbi_error_set(err, WVBI_EIO, "gnuplot failed on %s/%s (is gnuplot-nox installed?)",
                          dir, script);
  return WVBI_OK;
}
