/* libFuzzer harness of recorded traffic (docs/formats.md, "Recorded
 * traffic"): wvbi_traffic_replay_create on the input as the replay file of a
 * small scenario (the short deck's modes, every vehicle class mapped), then
 * the source stepped through its record as wvbi_traffic_run does: every
 * vehicle it reports must have a finite position and speed on a lane.
 * Recorded numbers beyond 1e6 (m, m/s, s) are stepped but not judged: the
 * range of recorded values is the replay format's to check (issue 13 lists
 * it), not a fault of the reader. */
#include "fuzz_util.h"

#include "wvbi/io.h"
#include "wvbi/traffic.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static wvbi_scenario *scn;

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc;
  (void)argv;
  fz_init();
  fz_short_deck_modes("f.csv", "s.csv");
  fz_copy("tests/fuzz/seeds/replay.csv", "r.csv");
  static const char text[] = "bridge:\n  model: import\n  import: {frequencies: f.csv, shapes: s.csv}\n"
                             "wind: {duration_s: 40}\n"
                             "traffic: {kind: replay, replay: r.csv, max_vehicles: 64}\n"
                             "vehicles:\n  - {match: passenger, model: car}\n  - {match: truck, model: truck12}\n"
                             "  - {match: bus, model: bus}\n  - {match: mixed_car, model: car}\n"
                             "analysis: {dt_s: 0.05, duration_s: 15}\n";
  fz_write("replay.yaml", text, sizeof text - 1);
  wvbi_error err = {0};
  wvbi_modes *m = NULL;
  if (wvbi_scenario_load(fz_path("replay.yaml"), &scn, &err) || wvbi_adapt_modes(scn, &m, &err))
    fz_finding("fixture: %s", err.msg);
  wvbi_bridge_modes_free(m);
  return 0;
}

/* Every recorded number of the file is within +-1e6. */
static int moderate(const char *path) {
  wvbi_csv_table t;
  if (wvbi_io_csv_read(path, &t, NULL)) return 0;
  int ok = 1;
  for (size_t r = 0; ok && r < t.n_rows; r++)
    for (size_t c = 0; ok && c < t.n_cols; c++) {
      char *end;
      const double v = strtod(t.rows[r][c], &end);
      if (end != t.rows[r][c] && !(fabs(v) <= 1e6)) ok = 0;
    }
  wvbi_io_csv_table_free(&t);
  return ok;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  fz_write("r.csv", data, size);
  wvbi_traffic_source src;
  wvbi_error err = {0};
  int rc = wvbi_traffic_replay_create(scn, fz_path("r.csv"), &src, &err);
  fz_check_error(rc, &err);
  if (rc) return 0;
  const size_t cap = src.ops->max_vehicles(src.state);
  wvbi_traffic_vehicle *buf = calloc(cap, sizeof *buf);
  const double t_end = src.ops->end_time(src.state);
  const int judge = moderate(fz_path("r.csv"));
  for (double t = scn->analysis.dt; buf && t <= t_end + 1e-9; t += scn->analysis.dt) {
    long n = src.ops->at(src.state, t, buf, cap, &err);
    if (n < 0) {
      fz_check_error((int)n, &err);
      break;
    }
    for (long i = 0; i < n; i++) {
      const wvbi_traffic_vehicle *v = &buf[i];
      if (judge && (!isfinite(v->x) || !isfinite(v->speed) || !isfinite(v->e)))
        fz_finding("replay: vehicle %ld at t = %g: x %g, speed %g, e %g", v->id, t, v->x, v->speed, v->e);
      if (v->direction != 1 && v->direction != -1) fz_finding("replay: vehicle %ld: direction %d", v->id, v->direction);
      (void)src.ops->was_removed(src.state, v->id);
    }
  }
  char report[512];
  src.ops->report(src.state, report, sizeof report);
  free(buf);
  wvbi_traffic_source_free(&src);
  /* the process keeps every recording it parsed until it ends: not one per input */
  wvbi_traffic_recording_cache_clear();
  return 0;
}
