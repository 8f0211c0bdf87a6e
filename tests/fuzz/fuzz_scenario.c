/* libFuzzer harness of the scenario parser: wvbi_scenario_load on the input
 * written to a scratch file (files it names resolve in the scratch folder,
 * which holds a modal pair f.csv/s.csv, a replay r.csv, a SUMO config and the
 * pedestrian curves p.csv), then what `wvbi check` does with a scenario that
 * loads: wvbi_adapt_modes, and the tables it names (pedestrian curves,
 * flutter derivatives). Built-in decks whose solve is expensive are skipped:
 * their cost is that of absurd but valid values, not of the parser. */
#include "fuzz_util.h"

#include "wvbi/assess.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc;
  (void)argv;
  fz_init();
  fz_short_deck_modes("f.csv", "s.csv");
  fz_copy("tests/fuzz/seeds/replay.csv", "r.csv");
  fz_copy("scenarios/sumo/free-flow.sumocfg", "sumo.cfg");
  fz_copy("data/comfort/pedestrian.csv", "p.csv");
  return 0;
}

/* A beam-line deck that solves in milliseconds: few elements and stays. */
static int cheap_deck(const wvbi_scenario *s) {
  if (s->bridge.model == WVBI_BRIDGE_IMPORT) return 1;
  if (s->bridge.model != WVBI_BRIDGE_FE) return 0;
  const wvbi_scenario_fe *f = &s->bridge.fe;
  if (!(f->length / f->element_length <= 100) || f->n_supports > 50 || f->n_cables > 8) return 0;
  for (size_t i = 0; i < f->n_cables; i++)
    if (!((f->cables[i].to - f->cables[i].from) / f->cables[i].spacing <= 200)) return 0;
  return 1;
}

/* Every message of a scenario that does not load names the file and the
 * line and column of the problem, the file alone only when it cannot be read. */
static void check_positions(const char *path, const char *msg) {
  for (const char *line = msg; *line; line = strchr(line, '\n') ? strchr(line, '\n') + 1 : line + strlen(line)) {
    const size_t n = strlen(path);
    if (strncmp(line, path, n) != 0 || line[n] != ':') fz_finding("scenario: a message not of its file: %s", msg);
    const char *rest = line + n + 1;
    if (*rest >= '0' && *rest <= '9') continue;
    if (!strncmp(rest, " larger than", 12) || !strncmp(rest, " more errors not shown", 22)) continue;
    fz_finding("scenario: a message with no line and column: %s", msg);
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  fz_write("scenario.yaml", data, size);
  wvbi_scenario *s = NULL;
  wvbi_error err = {0};
  int rc = wvbi_scenario_load(fz_path("scenario.yaml"), &s, &err);
  fz_check_error(rc, &err);
  if (rc == WVBI_EINPUT) check_positions(fz_path("scenario.yaml"), err.msg);
  if (rc) {
    if (s) fz_finding("a scenario returned with an error");
    return 0;
  }
  if (cheap_deck(s)) {
    wvbi_modes *m = NULL;
    rc = wvbi_adapt_modes(s, &m, &err);
    fz_check_error(rc, &err);
    if (!rc) fz_check_modes(m);
    wvbi_bridge_modes_free(m);
  }
  if (s->assessment.pedestrian_curves[0]) {
    wvbi_ped_curves c;
    fz_check_error(wvbi_assess_ped_curves_load(s->assessment.pedestrian_curves, &c, &err), &err);
  }
  if (strcmp(s->bridge.flutter, "flat-plate") != 0) {
    wvbi_flutter_table t;
    fz_check_error(wvbi_aero_flutter_load(s->bridge.flutter, &t, &err), &err);
  }
  wvbi_scenario_free(s);
  return 0;
}
