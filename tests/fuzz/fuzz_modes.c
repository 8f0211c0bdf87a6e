/* libFuzzer harness of the modal import (docs/formats.md): the input is a
 * frequencies.csv and a shapes.csv joined by a line "====" (no line: all of
 * it is the frequencies and the shapes are empty), imported as a scenario
 * with bridge.model: import does (wvbi_adapt_modes: wvbi_bridge_modes_import,
 * x from 0, the cut-off). A model that imports must hold only valid values. */
#include "fuzz_util.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static wvbi_scenario *scn;

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc;
  (void)argv;
  fz_init();
  fz_short_deck_modes("mf.csv", "ms.csv");
  static const char text[] = "bridge:\n  model: import\n  import: {frequencies: mf.csv, shapes: ms.csv}\n";
  fz_write("modes.yaml", text, sizeof text - 1);
  wvbi_error err = {0};
  if (wvbi_scenario_load(fz_path("modes.yaml"), &scn, &err)) fz_finding("fixture: %s", err.msg);
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static const char sep[] = "\n====\n";
  const uint8_t *cut = memmem(data, size, sep, sizeof sep - 1);
  const size_t nf = cut ? (size_t)(cut - data) + 1 : size; /* the frequencies keep their last newline */
  fz_write("mf.csv", data, nf);
  fz_write("ms.csv", cut ? cut + sizeof sep - 1 : data, cut ? size - nf - (sizeof sep - 2) : 0);
  wvbi_modes *m = NULL;
  wvbi_error err = {0};
  int rc = wvbi_adapt_modes(scn, &m, &err);
  fz_check_error(rc, &err);
  if (!rc) fz_check_modes(m);
  wvbi_bridge_modes_free(m);
  return 0;
}
