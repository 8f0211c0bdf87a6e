/* CalculiX run by wvbi for bridge.model: ccx when no output is given: ccx on
 * a copy of the .inp in a cache folder named by the hash of the .inp's bytes
 * (and of the ccx program's bytes), so a model is solved once however many runs,
 * sweeps and checks use it, and a changed model is never taken for the old
 * one. ccx is started without a shell; the run is made in a scratch folder of
 * its own and renamed into place when complete, with a record of its
 * model.dat (length, digest): a killed run leaves nothing half done, two
 * processes do not clash, a cached model.dat cut short is solved again, and
 * an interrupted solve (wvbi_core_children_stop) removes its folder. */
#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "wvbi/bridge.h"
#include "wvbi/io.h"

/* Finds ccx on PATH, as execvp would: the file whose bytes the cache key hashes. */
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

/* ccx on dir/model.inp (a copy of inp); *failed is set when ccx ran and
 * failed (its log is kept). */
static int run_ccx(const char *dir, const char *inp, int *failed, wvbi_error *err) {
  fflush(stdout);
  fflush(stderr);
  char *argv[] = {"ccx", "-i", "model", NULL};
  long child = 0;
  const int e = wvbi_core_spawn(argv, dir, "ccx.log", &child);
  if (e == ENOENT && access(dir, X_OK) == 0)
    return wvbi_error_set(err, WVBI_EINPUT,
                          "ccx not found: install the Debian package calculix-ccx (scripts/install-deps.sh)");
  if (e) return wvbi_error_set(err, WVBI_EIO, "ccx: cannot start in %s: %s", dir, strerror(e));
  int st = 0;
  const int w = wvbi_core_spawn_wait(child, &st);
  if (w == EINTR) return wvbi_error_set(err, WVBI_EIO, "ccx interrupted: the solve of %s was stopped", inp);
  if (w) return wvbi_error_set(err, WVBI_EIO, "ccx: %s", strerror(w));
  if (WIFEXITED(st) && WEXITSTATUS(st) == 127)
    return wvbi_error_set(err, WVBI_EINPUT,
                          "ccx not found: install the Debian package calculix-ccx (scripts/install-deps.sh)");
  *failed = !WIFEXITED(st) || WEXITSTATUS(st) != 0;
  if (*failed) return wvbi_error_set(err, WVBI_EIO, "ccx failed on %s/model.inp (see %s/ccx.log)", dir, dir);
  return WVBI_OK;
}

/* ---- the cache: a run is complete when its record says so ---------------- */

/* The record of a complete run, written once ccx succeeded: the length and
 * digest of its model.dat. A run without it, or whose model.dat differs from
 * it (cut short), is solved again. */
static int run_record(const char *dir, char *out, size_t n) {
  char dat[PATH_MAX + 256];
  snprintf(dat, sizeof dat, "%s/model.dat", dir);
  uint64_t d[2];
  size_t len = 0;
  if (wvbi_core_digest_file(dat, d, &len, NULL)) return -1;
  snprintf(out, n, "model.dat %zu bytes, digest %016llx%016llx\n", len, (unsigned long long)d[0],
           (unsigned long long)d[1]);
  return 0;
}

static int run_complete(const char *dir) {
  char path[PATH_MAX + 256], want[128];
  snprintf(path, sizeof path, "%s/complete", dir);
  char *text = wvbi_core_read_file(path, NULL, NULL);
  const int ok = text && !run_record(dir, want, sizeof want) && !strcmp(text, want);
  free(text);
  return ok;
}

/* The scratch folders of runs of this model (<hex>.part-<pid>-<n>) whose
 * process is gone: a SIGKILL leaves one. */
static void remove_stale(const char *cache, const char *hex) {
  char top[PATH_MAX], path[PATH_MAX + 300];
  snprintf(top, sizeof top, "%s/ccx", cache);
  DIR *d = opendir(top);
  if (!d) return;
  const size_t n = strlen(hex);
  for (struct dirent *e; (e = readdir(d));) {
    const char *name = e->d_name;
    if (strncmp(name, hex, n) || strncmp(name + n, ".part-", 6)) continue;
    char *end = NULL;
    const long pid = strtol(name + n + 6, &end, 10);
    if (pid <= 0 || *end != '-' || kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue; /* alive */
    snprintf(path, sizeof path, "%s/%s", top, name);
    wvbi_core_remove_dir(path);
  }
  closedir(d);
}

/* The finished run part renamed into dir: in place of an incomplete run there,
 * or given up for a complete one another process put there first. */
static int keep_run(const char *part, const char *dir, wvbi_error *err) {
  char aside[PATH_MAX + 192];
  snprintf(aside, sizeof aside, "%s.old", part);
  for (int tries = 0; tries < 3; tries++) {
    if (rename(part, dir) == 0) return WVBI_OK;
    if (errno != ENOTEMPTY && errno != EEXIST) break;
    if (run_complete(dir)) {
      wvbi_core_remove_dir(part);
      return WVBI_OK;
    }
    if (rename(dir, aside) == 0) wvbi_core_remove_dir(aside);
  }
  return wvbi_error_set(err, WVBI_EIO, "%s: cannot keep the run: %s", dir, strerror(errno));
}

/* A scratch folder of this process for dir: <dir>.part-<pid>-<n>, n counting
 * this process's solves (two threads may solve one model). One there already
 * is a leftover of a dead process that had our pid. */
static int make_part(const char *dir, char *part, size_t n, wvbi_error *err) {
  static atomic_uint solves;
  snprintf(part, n, "%s.part-%ld-%u", dir, (long)getpid(), atomic_fetch_add(&solves, 1));
  if (mkdir(part, 0777) != 0 && errno == EEXIST) wvbi_core_remove_dir(part);
  if (access(part, F_OK) != 0 && mkdir(part, 0777) != 0)
    return wvbi_error_set(err, WVBI_EIO, "%s: cannot create: %s", part, strerror(errno));
  return WVBI_OK;
}

/* Solves text (the .inp's bytes) in a scratch folder of its own, then keeps
 * it as dir. Only a failed ccx leaves its folder (for its log; removed as
 * stale by the next solve of the model once this process is gone). */
static int solve(const char *inp, const char *text, size_t len, const char *dir, wvbi_error *err) {
  char part[PATH_MAX + 128], path[PATH_MAX + 256];
  int rc = make_part(dir, part, sizeof part, err), failed = 0;
  if (rc) return rc;
  snprintf(path, sizeof path, "%s/model.inp", part);
  FILE *f = fopen(path, "w");
  if (!f || fwrite(text, 1, len, f) != len || fclose(f) != 0)
    rc = wvbi_error_set(err, WVBI_EIO, "%s: cannot write: %s", path, strerror(errno));
  if (!rc) {
    if (access(dir, F_OK) == 0)
      fprintf(stderr,
              "wvbi: %s: the cached CalculiX run is incomplete (its model.dat does not match its record, or it "
              "has none): solving it again\n",
              dir);
    fprintf(stderr, "wvbi: solving the CalculiX model %s (once; cached in %s)...\n", inp, dir);
    rc = run_ccx(part, inp, &failed, err);
  }
  char record[128];
  snprintf(path, sizeof path, "%s/complete", part);
  if (!rc && (run_record(part, record, sizeof record) || wvbi_io_write_text(path, record, err)))
    rc = wvbi_error_set(err, WVBI_EIO, "%s: cannot record the run", part);
  if (!rc) rc = keep_run(part, dir, err);
  if (rc && !failed) wvbi_core_remove_dir(part);
  return rc;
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
                          "output (bridge.ccx.dat)",
                          inp);
      break;
    }
  char ccx[PATH_MAX] = "";
  if (!rc && find_ccx(ccx, sizeof ccx))
    rc = wvbi_error_set(err, WVBI_EINPUT,
                        "ccx not found on PATH: install the Debian package calculix-ccx (scripts/install-deps.sh)");
  if (rc) {
    free(text);
    return rc;
  }
  wvbi_hash h;
  wvbi_core_hash_init(&h);
  wvbi_core_hash_str(&h, "ccx run, the program's bytes");
  if ((rc = wvbi_core_hash_file(&h, ccx, err))) { /* its content, not its name: an upgraded ccx solves again */
    free(text);
    return rc;
  }
  wvbi_core_hash_bytes(&h, text, len);
  char hex[33];
  wvbi_core_hash_hex(&h, hex);
  char top[PATH_MAX], dir[PATH_MAX + 64], path[PATH_MAX + 128];
  snprintf(top, sizeof top, "%s/ccx", cache);
  snprintf(dir, sizeof dir, "%s/%s", top, hex);
  snprintf(path, sizeof path, "%s/model.dat", dir);
  if (!run_complete(dir)) {
    remove_stale(cache, hex);
    if (!(rc = wvbi_core_mkdir_p(top, err))) rc = solve(inp, text, len, dir, err);
  }
  free(text);
  if (!rc && !(*dat = strdup(path))) rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  return rc;
}
