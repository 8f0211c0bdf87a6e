/* Atomic text files and gnuplot, started without a shell. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "wvbi/io.h"

int wvbi_io_write_text(const char *path, const char *text, wvbi_error *err) {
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

int wvbi_io_start_gnuplot(const char *dir, const char *script, long *pid, wvbi_error *err) {
  fflush(stdout);
  fflush(stderr);
  /* in the folder of the data; gnuplot's messages go to stderr; no shell sees the paths */
  char *argv[] = {"gnuplot", (char *)script, NULL};
  const int e = wvbi_core_spawn(argv, dir, NULL, pid);
  if (e == ENOENT && access(dir, X_OK) == 0)
    return wvbi_error_set(err, WVBI_EIO, "gnuplot not found (Debian package gnuplot-nox): %s/%s not drawn", dir,
                          script);
  if (e) return wvbi_error_set(err, WVBI_EIO, "gnuplot: cannot start in %s: %s", dir, strerror(e));
  return WVBI_OK;
}

int wvbi_io_wait_gnuplot(long pid, const char *dir, const char *script, wvbi_error *err) {
  int st = 0;
  const int e = wvbi_core_spawn_wait(pid, &st);
  if (e == EINTR) return wvbi_error_set(err, WVBI_EIO, "gnuplot interrupted: %s/%s not drawn", dir, script);
  if (e) return wvbi_error_set(err, WVBI_EIO, "gnuplot: %s", strerror(e));
  if (WIFEXITED(st) && WEXITSTATUS(st) == 127)
    return wvbi_error_set(err, WVBI_EIO, "gnuplot not found (Debian package gnuplot-nox): %s/%s not drawn", dir,
                          script);
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0)
    return wvbi_error_set(err, WVBI_EIO, "gnuplot failed on %s/%s", dir, script);
  return WVBI_OK;
}

int wvbi_io_run_gnuplot(const char *dir, const char *script, wvbi_error *err) {
  long pid;
  const int rc = wvbi_io_start_gnuplot(dir, script, &pid, err);
  return rc ? rc : wvbi_io_wait_gnuplot(pid, dir, script, err);
}
