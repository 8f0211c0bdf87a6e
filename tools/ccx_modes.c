/* wvbi-ccx-modes: converts the eigen output of a CalculiX *FREQUENCY step into
 * the frequencies.csv / shapes.csv pair of `bridge.model: import`
 * (docs/formats.md), through wvbi_bridge_ccx_import. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wvbi/bridge.h"

static void usage(FILE *f) {
  fprintf(f, "usage: wvbi-ccx-modes --inp MODEL.inp --dat RUN.dat [--frd RUN.frd] --deck-mass KG_M\n"
             "                      --deck-mass-moment KGM2_M [--set DECK] [--axes x,y,z] [--x-a1 M]\n"
             "                      [--fmax HZ] [--damping XI] [--min-deck-share S] --out DIR\n"
             "\n"
             "Writes DIR/frequencies.csv and DIR/shapes.csv (docs/formats.md) and prints the\n"
             "modes with their kind and the share of their kinetic energy in the deck.\n"
             "Shapes come from the .dat (*NODE PRINT of the deck set) unless --frd is given.\n"
             "exit codes: 0 success, 1 failure while running, 2 bad usage or bad input\n");
}

static double number(const char *text, const char *option) {
  double v = 0;
  if (wvbi_core_parse_number(text, &v)) {
    fprintf(stderr, "wvbi-ccx-modes: %s: expected a decimal number, found '%s'\n", option, text);
    exit(2);
  }
  return v;
}

int main(int argc, char **argv) {
  wvbi_bridge_ccx_spec spec;
  wvbi_bridge_ccx_spec_init(&spec);
  const char *out = NULL;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
      usage(stdout);
      return 0;
    }
    if (i + 1 >= argc) {
      fprintf(stderr, "wvbi-ccx-modes: %s: missing value\n", a);
      usage(stderr);
      return 2;
    }
    const char *v = argv[++i];
    if (strcmp(a, "--inp") == 0)
      spec.inp = v;
    else if (strcmp(a, "--dat") == 0)
      spec.dat = v;
    else if (strcmp(a, "--frd") == 0)
      spec.frd = v;
    else if (strcmp(a, "--set") == 0)
      spec.deck_set = v;
    else if (strcmp(a, "--axes") == 0)
      spec.axes = v;
    else if (strcmp(a, "--x-a1") == 0)
      spec.x_a1 = number(v, a);
    else if (strcmp(a, "--fmax") == 0)
      spec.fmax_hz = number(v, a);
    else if (strcmp(a, "--damping") == 0)
      spec.damping = number(v, a);
    else if (strcmp(a, "--deck-mass") == 0)
      spec.deck_mass = number(v, a);
    else if (strcmp(a, "--deck-mass-moment") == 0)
      spec.deck_mass_moment = number(v, a);
    else if (strcmp(a, "--min-deck-share") == 0)
      spec.min_deck_share = number(v, a);
    else if (strcmp(a, "--out") == 0)
      out = v;
    else {
      fprintf(stderr, "wvbi-ccx-modes: unknown option %s\n", a);
      usage(stderr);
      return 2;
    }
  }
  if (!out || !spec.inp || !spec.dat) {
    fprintf(stderr, "wvbi-ccx-modes: --inp, --dat and --out are required\n");
    usage(stderr);
    return 2;
  }
  wvbi_error err = {0};
  wvbi_modes *m = NULL;
  char fpath[4096], spath[4096];
  snprintf(fpath, sizeof fpath, "%s/frequencies.csv", out);
  snprintf(spath, sizeof spath, "%s/shapes.csv", out);
  int rc = wvbi_bridge_ccx_import(&spec, &m, &err);
  if (!rc) rc = wvbi_core_mkdir_p(out, &err);
  if (!rc) rc = wvbi_bridge_modes_export(m, fpath, spath, &err);
  if (rc) {
    fprintf(stderr, "wvbi-ccx-modes: %s\n", err.msg);
    wvbi_bridge_modes_free(m);
    return rc == WVBI_EINPUT ? 2 : 1;
  }
  printf("%zu modes, %zu deck nodes (x %.6g .. %.6g m)\n", m->n_modes, m->n_nodes, m->x[0], m->x[m->n_nodes - 1]);
  printf("mode  frequency_hz  kind       deck_share\n");
  for (size_t j = 0; j < m->n_modes; j++)
    printf("%4zu  %12.6f  %-9s  %10.3f\n", j + 1, m->freq_hz[j], wvbi_bridge_mode_kind_str(m->kind[j]),
           wvbi_bridge_ccx_deck_share(m, j, spec.deck_mass, spec.deck_mass_moment));
  printf("wrote %s and %s\n", fpath, spath);
  wvbi_bridge_modes_free(m);
  return 0;
}
