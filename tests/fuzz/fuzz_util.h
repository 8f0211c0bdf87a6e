/* Shared by the libFuzzer harnesses (one per parser, tests/fuzz/README.md):
 * a scratch folder per process holding the input under test and the files
 * it may refer to, and the checks that turn a quiet misbehaviour into a
 * finding (abort(): libFuzzer saves the input). */
#ifndef WVBI_FUZZ_UTIL_H
#define WVBI_FUZZ_UTIL_H

#define _GNU_SOURCE /* nftw's FTW_DEPTH */
#include <ftw.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "wvbi/adapt.h"
#include "wvbi/bridge.h"
#include "wvbi/core.h"
#include "wvbi/scenario.h"

/* The folder; files are named relative to it. */
static char fz_dir[512];

static inline int fz_rm(const char *p, const struct stat *sb, int flag, struct FTW *ftw) {
  (void)sb;
  (void)flag;
  (void)ftw;
  return remove(p);
}

static inline void fz_cleanup(void) {
  if (fz_dir[0]) nftw(fz_dir, fz_rm, 16, FTW_DEPTH | FTW_PHYS);
}

/* A finding: the reason, then abort() so that libFuzzer keeps the input. */
__attribute__((noreturn, format(printf, 1, 2))) static void fz_finding(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fputs("FINDING: ", stderr);
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
  va_end(ap);
  abort();
}

static inline void fz_init(void) {
  if (fz_dir[0]) return;
  const char *base = getenv("TMPDIR");
  snprintf(fz_dir, sizeof fz_dir, "%s/wvbi_fuzz_XXXXXX", base && base[0] && strlen(base) < 400 ? base : "/tmp");
  if (!mkdtemp(fz_dir)) fz_finding("cannot make a scratch folder %s", fz_dir);
  atexit(fz_cleanup);
  /* The data folder (vehicle files, comfort curves) of the source tree. */
  setenv("WVBI_DATA", WVBI_SOURCE_DIR "/data", 1);
}

static inline const char *fz_path(const char *name) {
  static char p[1024];
  snprintf(p, sizeof p, "%s/%s", fz_dir, name);
  return p;
}

static inline void fz_write(const char *name, const void *data, size_t size) {
  const char *p = fz_path(name);
  FILE *f = fopen(p, "wb");
  if (!f || fwrite(data, 1, size, f) != size || fclose(f) != 0) fz_finding("cannot write %s", p);
}

static inline void fz_mkdir(const char *name) {
  if (mkdir(fz_path(name), 0777) != 0) fz_finding("cannot make %s", fz_path(name));
}

/* Copies a file of the source tree into the folder. */
static inline void fz_copy(const char *src_rel, const char *name) {
  size_t len = 0;
  wvbi_error err = {0};
  char src[1024];
  snprintf(src, sizeof src, "%s/%s", WVBI_SOURCE_DIR, src_rel);
  char *text = wvbi_core_read_file(src, &len, &err);
  if (!text) fz_finding("fixture: %s", err.msg);
  fz_write(name, text, len);
  free(text);
}

/* frequencies.csv and shapes.csv (as NAME_f.csv, NAME_s.csv) of the modes of
 * tests/data/short-deck.yaml: a small, valid modal pair to refer to. */
static inline void fz_short_deck_modes(const char *fname, const char *sname) {
  wvbi_scenario *s = NULL;
  wvbi_modes *m = NULL;
  wvbi_error err = {0};
  if (wvbi_scenario_load(WVBI_SOURCE_DIR "/tests/data/short-deck.yaml", &s, &err) || wvbi_adapt_modes(s, &m, &err))
    fz_finding("fixture: %s", err.msg);
  char f[1024];
  snprintf(f, sizeof f, "%s", fz_path(fname));
  if (wvbi_bridge_modes_export(m, f, fz_path(sname), &err)) fz_finding("fixture: %s", err.msg);
  wvbi_bridge_modes_free(m);
  wvbi_scenario_free(s);
}

/* An input error must name a file of the folder (the input or one it refers
 * to), and never with strerror's "Success". */
static inline void fz_check_error(int rc, const wvbi_error *err) {
  if (rc == WVBI_OK) return;
  if (rc != WVBI_EINPUT) return; /* out of memory under the RSS limit, numerical failures */
  if (!strstr(err->msg, fz_dir)) fz_finding("an input error that names no file: %s", err->msg);
  /* strerror(0) closing a line: a reason taken from a stale errno */
  for (const char *p = strstr(err->msg, "(Success)"); p; p = strstr(p + 1, "(Success)"))
    if (p[9] == '\n' || p[9] == '\0') fz_finding("an error with errno 0: %s", err->msg);
}

/* Every value of a modal model a successful import or build gives. */
static inline void fz_check_modes(const wvbi_modes *m) {
  if (m->n_nodes < 2 || m->n_modes < 1) fz_finding("modes: %zu nodes, %zu modes", m->n_nodes, m->n_modes);
  for (size_t i = 0; i < m->n_nodes; i++)
    if (!isfinite(m->x[i]) || (i > 0 && !(m->x[i] > m->x[i - 1]))) fz_finding("modes: x[%zu] = %g", i, m->x[i]);
  for (size_t j = 0; j < m->n_modes; j++) {
    if (!(m->freq_hz[j] > 0) || !isfinite(m->freq_hz[j])) fz_finding("modes: f[%zu] = %g", j, m->freq_hz[j]);
    if (!(m->damping[j] >= 0 && m->damping[j] < 1)) fz_finding("modes: damping[%zu] = %g", j, m->damping[j]);
    double largest = 0.0;
    for (size_t k = 0; k < 3 * m->n_nodes; k++) {
      const double v = fabs(m->phi[j * 3 * m->n_nodes + k]);
      if (!(v < WVBI_BRIDGE_MAX_SHAPE)) fz_finding("modes: |phi| of mode %zu is %g", j + 1, v);
      largest = fmax(largest, v);
    }
    if (largest == 0.0) fz_finding("modes: mode %zu is zero everywhere", j + 1);
  }
}

#endif
