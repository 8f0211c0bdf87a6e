/* CalculiX run by wvbi for bridge.model: ccx when no output is given: ccx on
 * a copy of the .inp in a cache folder named by the hash of the .inp's bytes
 * (and of the ccx program), so a model is solved once however many runs,
 * sweeps and checks use it, and a changed model is never taken for the old
 * one. ccx is started without a shell; the run is made in a folder of its own
 * and renamed into place when complete, so a killed run leaves nothing half
 * done and two processes do not clash. */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "wvbi/bridge.h"

/* Finds ccx on PATH (execvp would, but the cache key wants its real path). */
static int find_ccx(char *out, size_t n) {
  const char *path = getenv("PATH");
  char buf[8192];
  snprintf(buf, sizeof buf, "%s", path ? path : "/usr/bin:/bin");
  for (char *dir = strtok(buf, ":"); dir; dir = strtok(NULL, ":")) {
    char p[PATH_MAX];
    snprintf(p, sizeof p, "%s/ccx", dir);
    if (access(p, X_OK) == 0 && realpath(p, out)) return 0;
  }
  (void)n;
  return -1;
}

static int run_ccx(const char *dir, wvbi_error *err) {
  fflush(stdout);
  fflush(stderr);
  char *argv[] = {"ccx", "-i", "model", NULL};
  long child = 0;
  const int e = wvbi_core_spawn(argv, dir, "ccx.log", &child);
  if (e == ENOENT && access(dir, X_OK) == 0)
    return wvbi_error_set(err, WVBI_EINPUT, "ccx not found: install the Debian package calculix-ccx (scripts/install-deps.sh)");
  if (e) return wvbi_error_set(err, WVBI_EIO, "ccx: cannot start in %s: %s", dir, strerror(e));
  int st = 0;
  const int w = wvbi_core_spawn_wait(child, &st);
  if (w == EINTR) return wvbi_error_set(err, WVBI_EIO, "ccx interrupted: the solve in %s was stopped", dir);
  if (w) return wvbi_error_set(err, WVBI_EIO, "ccx: %s", strerror(w));
  if (WIFEXITED(st) && WEXITSTATUS(st) == 127)
    return wvbi_error_set(err, WVBI_EINPUT, "ccx not found: install the Debian package calculix-ccx (scripts/install-deps.sh)");
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0)
    return wvbi_error_set(err, WVBI_EIO, "ccx failed on %s/model.inp (see %s/ccx.log)", dir, dir);
  return WVBI_OK;
}

int wvbi_bridge_ccx_run(const char *inp, const char *cache, char **dat, wvbi_error *err) {
  *dat = NULL;
  size_t len = 0;
  char *text = wvbi_core_read_file(inp, &len, err);
  if (!text) return WVBI_EINPUT;
  int rc = WVBI_OK;
  for (const char *p = text; p && *p; p = strchr(p, '\n') ? strchr(p, '\n') + 1 : NULL)
    if (!strncasecmp(p, "*INCLUDE", 8)) {
      rc = wvbi_error_set(err, WVBI_EINPUT,
                          "%s: *INCLUDE: wvbi runs ccx on a self-contained .inp only; run ccx yourself and give its "
                          "output (bridge.ccx.dat)", inp);
      break;
    }
  char ccx[PATH_MAX] = "";
  if (!rc && find_ccx(ccx, sizeof ccx))
    rc = wvbi_error_set(err, WVBI_EINPUT, "ccx not found on PATH: install the Debian package calculix-ccx (scripts/install-deps.sh)");
  if (rc) {
    free(text);
    return rc;
  }
  wvbi_hash h;
  wvbi_core_hash_init(&h);
  wvbi_core_hash_str(&h, "ccx run");
  wvbi_core_hash_str(&h, ccx);
  wvbi_core_hash_bytes(&h, text, len);
  char hex[33];
  wvbi_core_hash_hex(&h, hex);
  char dir[PATH_MAX], part[PATH_MAX + 32], path[PATH_MAX + 64];
  snprintf(dir, sizeof dir, "%s/ccx/%s", cache, hex);
  snprintf(path, sizeof path, "%s/model.dat", dir);
  if (access(path, R_OK) != 0) {
    snprintf(part, sizeof part, "%s.part-%ld", dir, (long)getpid());
    if (!(rc = wvbi_core_mkdir_p(part, err))) {
      char copy[PATH_MAX + 64];
      snprintf(copy, sizeof copy, "%s/model.inp", part);
      FILE *f = fopen(copy, "w");
      if (!f || fwrite(text, 1, len, f) != len || fclose(f) != 0)
        rc = wvbi_error_set(err, WVBI_EIO, "%s: cannot write: %s", copy, strerror(errno));
      if (!rc) {
        fprintf(stderr, "wvbi: solving the CalculiX model %s (once; cached in %s)...\n", inp, dir);
        rc = run_ccx(part, err);
      }
      if (!rc && rename(part, dir) != 0 && access(path, R_OK) != 0)
        rc = wvbi_error_set(err, WVBI_EIO, "%s: cannot keep the run: %s", dir, strerror(errno));
    }
  }
  free(text);
  if (!rc && !(*dat = strdup(path))) rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  return rc;
}
