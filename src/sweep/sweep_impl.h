/* Private to the sweep module: the plan (plan.c), its execution (exec.c),
 * the aggregation of its analyses into results (aggregate.c), and what they
 * share: the output folder's lock (lock.c), the estimate (estimate.c) and
 * the content keys (keys.c). */
#ifndef WVBI_SWEEP_IMPL_H
#define WVBI_SWEEP_IMPL_H

#include <sys/types.h>

#include "wvbi/study.h"
#include "wvbi/sweep.h"

#define SWEEP_PATH 4600

/* A surface option of a scenario: one road, correlation and wheel radius. */
typedef struct sweep_opt {
  char road[16];
  wvbi_correlation corr;
  double rw;
} sweep_opt;

typedef struct sweep_scn {
  wvbi_scenario *s;
  wvbi_modes *m;
  wvbi_study **study; /* per U */
  int convoy;         /* the driving speed is a case axis */
  size_t n_v;
  double v[64]; /* its driving speeds [km/h] (convoy) */
  size_t n_opt;
  sweep_opt opt[192];         /* roads x correlations x wheel radii */
  size_t group0;              /* its first results group (one per option) */
  char replay[2][SWEEP_PATH]; /* recorded SUMO traffic: policy off / on */
  char report[256];           /* what the SUMO recording reported */
} sweep_scn;

typedef struct sweep_case {
  size_t scn, iu, opt;
  double V;
  char label[256];      /* readable: <scenario>_U20_roadA_isotropic_rw0_V100 */
  char dir[SWEEP_PATH]; /* its analyses: <out>/cases/<label>_<content hash> (sweep_case_keys) */
} sweep_case;

/* lock.c: rank 0's hold on its output folder (one writer per folder). */
typedef struct sweep_lock {
  int held, fd; /* fd: DIR/.wvbi-lock, locked while held */
  dev_t dev;    /* the folder's, in this process's list of held folders */
  ino_t ino;
} sweep_lock;

/* Takes DIR (made when missing) for this run or sweep: the input error "DIR is
 * in use by process N" while another process holds it, "... by this process"
 * while another thread of ours does. */
int sweep_lock_take(const char *out, sweep_lock *l, wvbi_error *err);
/* Gives it up (nothing when not held). */
void sweep_lock_release(sweep_lock *l);

typedef struct sweep_plan {
  const wvbi_sweep_options *o;
  sweep_lock lock; /* rank 0: o->out, from before anything is written there to the end */
  int rank, size;
  size_t n_scn;
  sweep_scn *scns;
  size_t n_cases;
  sweep_case *cases;
  size_t n_groups;
  wvbi_results_group *groups;
  wvbi_results_case *rcases; /* the results' view of the cases */
  double t_start;            /* wvbi_core_now() at the start */
  double seconds[6];         /* total, wind factors, wind records, pavement, dynamics, assessment */
} sweep_plan;

/* plan.c: scenarios, axes, cases and their folders (rank 0 makes them). */
int sweep_plan_make(const wvbi_sweep_options *o, sweep_plan *p, wvbi_error *err);
void sweep_plan_free(sweep_plan *p);
/* The plan's groups, wind speeds and cases as a results set, without peaks
 * (wvbi_results_set_alloc gives it its own). */
wvbi_results_set sweep_plan_results(const sweep_plan *p);
/* Path of an analysis file of case i on record r: r0001<suffix>. */
void sweep_path(const sweep_plan *p, size_t i, size_t r, const char *suffix, char *buf, size_t n);
int sweep_exists(const char *path);

/* estimate.c: prints the memory and the order of the time; refuses (bad
 * input) when the memory exceeds o->max_memory or what the machine has. */
int sweep_estimate(const sweep_plan *p, wvbi_error *err);

/* keys.c: every case's folder keyed by the hash of what determines its
 * analyses (physics version, scenario file, seed, modes, vehicle files, curves,
 * flutter table, traffic recording, axis values), made by rank 0. */
int sweep_case_keys(sweep_plan *p, wvbi_error *err);

/* exec.c: the studies, the SUMO recordings and every analysis. */
int sweep_exec(sweep_plan *p, wvbi_sweep_report *rep, wvbi_error *err);
/* The same, one process's share: a barrier / a broadcast / a sum over ranks. */
void sweep_barrier(const sweep_plan *p);
void sweep_bcast(const sweep_plan *p, int *v);
unsigned long long sweep_sum(const sweep_plan *p, unsigned long long v);

/* aggregate.c: the peaks of the analyses on records 1..n into a results set
 * (rank 0), and every result file. */
int sweep_load_peaks(const sweep_plan *p, size_t n, wvbi_results_set *rs, long *at_max_iter,
                     size_t *analyses_at_max_iter, wvbi_error *err);
/* Records 1..n such that every case analysed (or failed) each of them. */
size_t sweep_complete_records(const sweep_plan *p, size_t n);
int sweep_write_results(sweep_plan *p, wvbi_sweep_report *rep, wvbi_error *err);

/* The per-analysis tables (docs/formats.md): columns of r####.vehicles.csv and r####.deck.csv. */
#define SWEEP_VEHICLE_COLS 20
extern const char *const sweep_vehicle_cols[SWEEP_VEHICLE_COLS];
extern const char *const sweep_deck_cols[6];

#endif
