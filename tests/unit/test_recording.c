/* Recordings parsed once per process (src/traffic/recording.c): a replay
 * from the cache gives the same vehicles as a fresh parse; the cache is
 * keyed by the bytes, so a file rewritten in place (same name, length and
 * modification time) is read again, and the same bytes checked against
 * another road are checked again; a bad file is never cached; threads
 * replaying one file parse it once; and with SUMO, the recording that
 * wvbi_traffic_record offers is what parsing its file gives. */
#include <fcntl.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cmocka.h>

#include "test_util.h"

#include "traffic/recording_impl.h"
#include "wvbi/scenario.h"
#include "wvbi/traffic.h"

static const char *tmp_path(const char *name) {
  static char path[4][256];
  static int k;
  char *p = path[k++ % 4];
  snprintf(p, 256, "%s/%s", test_tmpdir, name);
  return p;
}

static void write_text(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

/* A replay scenario on the queensferry-like deck (its length set as the modes would). */
static wvbi_scenario *scenario(const char *csv) {
  char text[1024];
  snprintf(text, sizeof text,
           "bridge:\n  model: queensferry-like\n"
           "traffic:\n  kind: replay\n  replay: %s\n"
           "vehicles:\n  - {match: truck, model: truck12}\n  - {match: passenger, model: car}\n",
           csv);
  const char *path = tmp_path("s.yaml");
  write_text(path, text);
  wvbi_scenario *s = NULL;
  wvbi_error err = {0};
  if (wvbi_scenario_load(path, &s, &err)) fail_msg("%s", err.msg);
  s->deck.length = 2643.0;
  return s;
}

/* Three vehicles over 60 steps of 0.1 s, in the format of wvbi traffic
 * record: a truck towards A2, a car towards A1, a second truck from step
 * 12. dx moves the car by that many metres: one digit, the same length. */
static void write_recording(const char *path, int dx) {
  static char text[65536];
  int n = snprintf(text, sizeof text,
                   "t_s,id,type,vclass,direction,lane,x_m,e_m,speed_ms,length_m,lat_m\n"
                   ",lane,,,,,,12.125,,,\n,lane,,,,,,8.475,,,\n,lane,,,,,,4.825,,,\n"
                   ",lane,,,,,,-12.125,,,\n,lane,,,,,,-8.475,,,\n,lane,,,,,,-4.825,,,\n");
  for (int k = 0; k < 60; k++) {
    const double t = 0.1 * k;
    n += snprintf(text + n, sizeof text - (size_t)n, "%.17g,t1,truck,truck,1,1,%.4f,8.475,25.125,13.45,0\n", t,
                  -317.25 + 25.125 * t);
    n += snprintf(text + n, sizeof text - (size_t)n, "%.17g,c1,car,passenger,-1,0,%.4f,-4.825,31.75,4.6,0.0625\n", t,
                  2917.5 + dx - 31.75 * t);
    if (k >= 12)
      n += snprintf(text + n, sizeof text - (size_t)n, "%.17g,t2,truck,truck,1,0,%.4f,4.825,19.375,16.5,0\n", t,
                    -331.5 + 19.375 * (t - 1.2));
  }
  assert_true((size_t)n < sizeof text);
  write_text(path, text);
}

/* The vehicles of a replay at every 0.05 s (the interpolation between the snapshots included). */
typedef struct trace {
  size_t n;
  wvbi_traffic_vehicle v[65536];
  char model[65536][32], name[65536][32], vclass[65536][16]; /* the source's strings, copied */
} trace;

static void replay_trace(const wvbi_scenario *s, const char *csv, trace *out) {
  wvbi_traffic_source src;
  wvbi_error err = {0};
  if (wvbi_traffic_replay_create(s, csv, &src, &err)) fail_msg("%s", err.msg);
  out->n = 0;
  const size_t cap = src.ops->max_vehicles(src.state);
  wvbi_traffic_vehicle *buf = malloc(cap * sizeof *buf);
  assert_non_null(buf);
  const double t_end = src.ops->end_time(src.state);
  for (double t = 0; t <= t_end + 1e-9; t += 0.05) {
    const long k = src.ops->at(src.state, t, buf, cap, &err);
    if (k < 0) fail_msg("%s", err.msg);
    for (long i = 0; i < k; i++) {
      assert_true(out->n < 65536);
      snprintf(out->model[out->n], sizeof out->model[0], "%s", buf[i].model);
      snprintf(out->name[out->n], sizeof out->name[0], "%s", buf[i].name);
      snprintf(out->vclass[out->n], sizeof out->vclass[0], "%s", buf[i].vclass);
      out->v[out->n] = buf[i];
      out->v[out->n].model = out->v[out->n].name = out->v[out->n].vclass = NULL; /* the source's, freed with it */
      out->n++;
    }
  }
  free(buf);
  wvbi_traffic_source_free(&src);
}

static void assert_same_trace(const trace *a, const trace *b) {
  assert_int_equal(a->n, b->n);
  for (size_t i = 0; i < a->n; i++) {
    const wvbi_traffic_vehicle *p = &a->v[i], *q = &b->v[i];
    assert_int_equal(p->id, q->id);
    assert_string_equal(a->name[i], b->name[i]);
    assert_string_equal(a->vclass[i], b->vclass[i]);
    assert_string_equal(a->model[i], b->model[i]);
    assert_int_equal(p->direction, q->direction);
    assert_int_equal(p->lane, q->lane);
    assert_true(p->e == q->e && p->x == q->x && p->speed == q->speed); /* the same doubles */
  }
}

static size_t loads(void) {
  size_t n = 0;
  wvbi_traffic_recording_cache_info(NULL, NULL, &n);
  return n;
}

/* The car's position at t = 0 in a trace. */
static double car_x0(const trace *t) {
  for (size_t i = 0; i < t->n; i++)
    if (strcmp(t->name[i], "c1") == 0) return t->v[i].x;
  fail_msg("no car in the replay");
  return 0;
}

static trace ta, tb;

/* The second replay of the same bytes comes from the cache (no parse) and
 * gives what a fresh parse gives. */
static void test_cached_as_parsed(void **state) {
  (void)state;
  const char *csv = tmp_path("a.csv");
  write_recording(csv, 0);
  wvbi_scenario *s = scenario(csv);
  wvbi_traffic_recording_cache_clear();
  const size_t l0 = loads();
  replay_trace(s, csv, &ta);
  assert_int_equal(loads(), l0 + 1);
  replay_trace(s, csv, &tb);
  assert_int_equal(loads(), l0 + 1); /* from the cache */
  assert_same_trace(&ta, &tb);
  /* the truck at t = 0.05 s: halfway between its first two rows */
  assert_near(ta.v[2].x, -317.25 + 25.125 * 0.05, 1e-6);
  assert_near(car_x0(&ta), 2917.5, 0);
  wvbi_traffic_recording_cache_clear(); /* freed: the next replay parses again */
  replay_trace(s, csv, &tb);
  assert_int_equal(loads(), l0 + 2);
  assert_same_trace(&ta, &tb);
  wvbi_scenario_free(s);
}

/* The file rewritten in place between two replays, with the same length and
 * modification time: the second replay sees the new content. */
static void test_rewritten_file(void **state) {
  (void)state;
  const char *csv = tmp_path("b.csv");
  write_recording(csv, 0);
  struct stat st0, st1;
  assert_int_equal(stat(csv, &st0), 0);
  wvbi_scenario *s = scenario(csv);
  replay_trace(s, csv, &ta);
  assert_near(car_x0(&ta), 2917.5, 0);
  write_recording(csv, 7);
  const struct timespec times[2] = {st0.st_atim, st0.st_mtim};
  assert_int_equal(utimensat(AT_FDCWD, csv, times, 0), 0);
  assert_int_equal(stat(csv, &st1), 0);
  assert_int_equal(st1.st_size, st0.st_size);
  assert_true(st1.st_mtim.tv_sec == st0.st_mtim.tv_sec && st1.st_mtim.tv_nsec == st0.st_mtim.tv_nsec);
  replay_trace(s, csv, &tb);
  assert_near(car_x0(&tb), 2924.5, 0);
  /* and back: the first content, cached, under the same name */
  const size_t l = loads();
  write_recording(csv, 0);
  replay_trace(s, csv, &tb);
  assert_int_equal(loads(), l);
  assert_same_trace(&ta, &tb);
  wvbi_scenario_free(s);
}

/* The same bytes replayed on a narrower deck are checked against it again;
 * a file that failed is read again (and reports its own name). */
static void test_errors_not_cached(void **state) {
  (void)state;
  const char *csv = tmp_path("c.csv");
  write_recording(csv, 0);
  wvbi_scenario *wide = scenario(csv), *narrow = scenario(csv);
  narrow->deck.width = 20.0;
  replay_trace(wide, csv, &ta);
  wvbi_traffic_source src;
  wvbi_error err = {0};
  for (int k = 0; k < 2; k++) { /* twice: not cached as failed either */
    assert_int_equal(wvbi_traffic_replay_create(narrow, csv, &src, &err), WVBI_EINPUT);
    char want[512];
    snprintf(want, sizeof want, "%s:2: e_m: expected an eccentricity within half the deck width, found 12.125", csv);
    if (!strstr(err.msg, want)) fail_msg("message:\n%s\nlacks: %s", err.msg, want);
  }
  /* the same bad bytes under another name: that name in the message */
  const char *bad = tmp_path("bad.csv"), *bad2 = tmp_path("bad2.csv");
  write_text(bad, "t_s,id,type,vclass,direction,lane,x_m,e_m,speed_ms,length_m,lat_m\n"
                  "0.1,t1,truck,truck,1,0,-333,8.475,25,0,0\n");
  write_text(bad2, "t_s,id,type,vclass,direction,lane,x_m,e_m,speed_ms,length_m,lat_m\n"
                   "0.1,t1,truck,truck,1,0,-333,8.475,25,0,0\n");
  assert_int_equal(wvbi_traffic_replay_create(wide, bad, &src, &err), WVBI_EINPUT);
  assert_non_null(strstr(err.msg, bad));
  assert_non_null(strstr(err.msg, ":2: length_m: expected a vehicle length in [0.1, 60] m, found 0"));
  assert_int_equal(wvbi_traffic_replay_create(wide, bad2, &src, &err), WVBI_EINPUT);
  assert_non_null(strstr(err.msg, bad2));
  wvbi_scenario_free(wide);
  wvbi_scenario_free(narrow);
}

typedef struct worker {
  const wvbi_scenario *s;
  const char *csv;
  trace *out;
} worker;

static void *replay_worker(void *arg) {
  const worker *w = arg;
  replay_trace(w->s, w->csv, w->out);
  return NULL;
}

/* Four threads replaying one file at once parse it once and see the same. */
static void test_threads(void **state) {
  (void)state;
  const char *csv = tmp_path("d.csv");
  write_recording(csv, 3);
  wvbi_scenario *s = scenario(csv);
  wvbi_traffic_recording_cache_clear();
  const size_t l0 = loads();
  static trace t[4];
  pthread_t th[4];
  worker w[4];
  for (int k = 0; k < 4; k++) {
    w[k] = (worker){s, csv, &t[k]};
    assert_int_equal(pthread_create(&th[k], NULL, replay_worker, &w[k]), 0);
  }
  for (int k = 0; k < 4; k++) pthread_join(th[k], NULL);
  assert_int_equal(loads(), l0 + 1);
  for (int k = 1; k < 4; k++) assert_same_trace(&t[0], &t[k]);
  assert_near(car_x0(&t[0]), 2920.5, 0);
  wvbi_scenario_free(s);
}

#ifdef WVBI_SUMO
/* The shipped free-flow scenario on the queensferry-like deck (its length set as the modes would). */
static wvbi_scenario *free_flow(void) {
  if (!getenv("SUMO_HOME")) setenv("SUMO_HOME", "/usr/share/sumo", 1);
  wvbi_scenario *s = NULL;
  wvbi_error err = {0};
  if (wvbi_scenario_load(WVBI_SOURCE_DIR "/scenarios/free-flow.yaml", &s, &err)) fail_msg("%s", err.msg);
  s->deck.length = 2643.0;
  return s;
}

/* SUMO's free flow recorded for 30 s: its replay parses nothing, and gives
 * what a fresh parse of the file gives (the cache cleared). */
static void test_recorded_as_parsed(void **state) {
  (void)state;
  wvbi_scenario *s = free_flow();
  wvbi_error err = {0};
  s->analysis.duration = 30;
  const char *csv = tmp_path("rec.csv");
  wvbi_traffic_recording_cache_clear();
  if (wvbi_traffic_record(s, s->wind.mean_speed, csv, NULL, 0, &err)) fail_msg("%s", err.msg);
  const size_t l0 = loads();
  replay_trace(s, csv, &ta);
  assert_int_equal(loads(), l0); /* the recorder's */
  assert_true(ta.n > 100);
  wvbi_traffic_recording_cache_clear();
  replay_trace(s, csv, &tb);
  assert_int_equal(loads(), l0 + 1);
  assert_same_trace(&ta, &tb);
  wvbi_scenario_free(s);
}

/* libsumo is one simulation per process (src/traffic/session.c): four
 * threads that each load the free-flow network three times at once take
 * turns (without the session they crash in Simulation::start), each finds
 * the network's three lanes per direction, and a configuration SUMO refuses
 * leaves nothing behind: the next start in the process works. */
typedef struct lanes_worker {
  const wvbi_scenario *s;
  int rc;
  size_t n;
  double e[WVBI_MAX_ROAD_LANES];
} lanes_worker;

static void *lanes_of(void *arg) {
  lanes_worker *w = arg;
  wvbi_error err = {0};
  for (int k = 0; k < 3 && !w->rc; k++) w->rc = wvbi_traffic_lanes(w->s, w->e, WVBI_MAX_ROAD_LANES, &w->n, &err);
  if (w->rc) fprintf(stderr, "lanes: %s\n", err.msg);
  return NULL;
}

static void test_one_simulation_at_a_time(void **state) {
  (void)state;
  wvbi_scenario *s = free_flow();
  wvbi_error err = {0};
  pthread_t th[4];
  static lanes_worker w[4];
  for (int k = 0; k < 4; k++) {
    w[k] = (lanes_worker){.s = s};
    assert_int_equal(pthread_create(&th[k], NULL, lanes_of, &w[k]), 0);
  }
  for (int k = 0; k < 4; k++) pthread_join(th[k], NULL);
  /* sumo-net/bridge.net.xml: the deck's three lanes each way, at the scenario's eccentricities within 1 mm */
  assert_int_equal(s->deck.n_lanes, 6);
  for (int k = 0; k < 4; k++) {
    assert_int_equal(w[k].rc, WVBI_OK);
    assert_int_equal(w[k].n, 6);
    for (size_t l = 0; l < 6; l++) assert_near(w[k].e[l], s->deck.lanes[l].e, 1e-3);
    assert_memory_equal(w[k].e, w[0].e, 6 * sizeof w[0].e[0]);
  }
  /* a network file that is not there: SUMO refuses it; then the real one starts */
  const char *cfg = tmp_path("missing.sumocfg");
  write_text(cfg, "<configuration><input><net-file value=\"missing.net.xml\"/></input></configuration>\n");
  wvbi_scenario bad = *s;
  bad.traffic.sumocfg = (char *)cfg;
  if (wvbi_traffic_sumo_check(&bad, &err) != WVBI_EINPUT) fail_msg("a missing network passed: %s", err.msg);
  fprintf(stderr, "(expected) %s\n", err.msg);
  assert_non_null(strstr(err.msg, "SUMO does not start"));
  lanes_worker again = {.s = s};
  lanes_of(&again);
  assert_int_equal(again.rc, WVBI_OK);
  assert_memory_equal(again.e, w[0].e, 6 * sizeof w[0].e[0]);
  wvbi_scenario_free(s);
}
#endif

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_cached_as_parsed),   cmocka_unit_test(test_rewritten_file),
      cmocka_unit_test(test_errors_not_cached),  cmocka_unit_test(test_threads),
#ifdef WVBI_SUMO
      cmocka_unit_test(test_recorded_as_parsed), cmocka_unit_test(test_one_simulation_at_a_time),
#endif
  };
  const int rc = cmocka_run_group_tests(tests, tmpdir_setup, tmpdir_teardown);
  wvbi_traffic_recording_cache_clear();
  return rc;
}
