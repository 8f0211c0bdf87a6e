/* Other programs (gnuplot, ccx, SUMO's tools) started without fork(): fork
 * runs the process's fork handlers, and OpenBLAS's stops its threads, under
 * any call another thread of ours is making (two Python threads: one drew its
 * plots while the other's dgemm waited for ever on the stopped threads).
 *
 * Each program runs in its own process group, so that wvbi_core_children_stop
 * can stop it with everything it started, and with PR_SET_PDEATHSIG, so that
 * it dies with the thread that started it, also when wvbi is SIGKILLed.
 * PR_SET_PDEATHSIG fires when that thread ends, not the process: every caller
 * waits for its program in the thread that started it (ccx, SUMO's tools, a
 * set of plots), so no program is killed while it is still used, and one
 * whose thread died goes with it.
 * posix_spawn has no hook for prctl; glibc's vfork runs no fork handlers
 * either and copies no page tables (of a process holding its wind records).
 * The child borrows our memory and stack until it execs: it makes only
 * async-signal-safe calls, with our signal handlers set back to the default
 * first (a handler run in the child would run on our state), and leaves an
 * exec failure's errno in our memory for the parent (docs/design.md,
 * "Programs started without fork", "Children die with their parent"). */
#define _GNU_SOURCE /* vfork, NSIG */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdatomic.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "wvbi/core.h"

extern char **environ;

/* The running programs: their pids (each its process group's id; 0 a free
 * slot, -1 one being filled), read by wvbi_core_children_stop in a signal
 * handler, hence lock-free atomics. */
#define MAX_CHILDREN 256
static _Atomic long live[MAX_CHILDREN];
static atomic_int stopped[MAX_CHILDREN]; /* the slot's program was stopped */
static atomic_uint stops;                /* calls of wvbi_core_children_stop */
static atomic_int stop_sig;              /* the signal of the last one */

/* In the vfork child: only async-signal-safe calls, then exec; *err gets the
 * errno of what failed. */
static void child(char *const argv[], const char *dir, const char *log, pid_t parent, const sigset_t *mask,
                  volatile int *err) {
  setpgid(0, 0);
  /* SIGKILL when the thread that started us ends; if it ended already, we are gone too */
  if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent) _exit(127);
  for (int sig = 1; sig < NSIG; sig++) {
    struct sigaction sa;
    if (sigaction(sig, NULL, &sa) == 0 && sa.sa_handler != SIG_DFL && sa.sa_handler != SIG_IGN) {
      sa.sa_handler = SIG_DFL;
      sigaction(sig, &sa, NULL);
    }
  }
  sigprocmask(SIG_SETMASK, mask, NULL);
  int fd = -1;
  if (dir && chdir(dir) != 0) goto fail;
  if (log) { /* stdout and stderr into log, opened after the chdir */
    if ((fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644)) < 0 || dup2(fd, STDOUT_FILENO) < 0) goto fail;
    if (fd != STDOUT_FILENO) close(fd);
    if (dup2(STDOUT_FILENO, STDERR_FILENO) < 0) goto fail;
  } else if (dup2(STDERR_FILENO, STDOUT_FILENO) < 0) {
    goto fail; /* stdout to our stderr failed: our stdout stays the caller's */
  }
  execvp(argv[0], argv);
fail:
  *err = errno ? errno : ENOEXEC;
  _exit(127);
}

/* A free slot, marked as being filled; -1 when every slot is taken. */
static int slot_take(void) {
  for (int i = 0; i < MAX_CHILDREN; i++) {
    long free_slot = 0;
    if (atomic_compare_exchange_strong(&live[i], &free_slot, -1)) {
      atomic_store(&stopped[i], 0);
      return i;
    }
  }
  return -1;
}

int wvbi_core_spawn(char *const argv[], const char *dir, const char *log, long *pid) {
  const int i = slot_take();
  if (i < 0) return EAGAIN;
  const unsigned stops0 = atomic_load(&stops);
  sigset_t all, mask;
  sigfillset(&all);
  pthread_sigmask(SIG_SETMASK, &all, &mask); /* no handler of ours runs in the child */
  volatile int err = 0;
  const pid_t parent = getpid();
  /* clang-tidy's vfork checks: the parent waiting for the exec is the point,
   * and the child makes only async-signal-safe calls (as glibc's own
   * posix_spawn child does) */
  const pid_t p = vfork();                                /* NOLINT(clang-analyzer-security.insecureAPI.vfork) */
  if (p == 0) child(argv, dir, log, parent, &mask, &err); /* NOLINT(clang-analyzer-unix.Vfork) */
  const int e = p < 0 ? errno : err;
  pthread_sigmask(SIG_SETMASK, &mask, NULL);
  if (p > 0 && e) waitpid(p, NULL, 0); /* the child's _exit(127) after its failure */
  if (p < 0 || e) {
    atomic_store(&live[i], 0);
    return e;
  }
  atomic_store(&live[i], (long)p);
  /* a stop that came while we started it: the handler may not have seen the slot */
  if (atomic_load(&stops) != stops0) {
    atomic_store(&stopped[i], 1);
    kill(-p, atomic_load(&stop_sig));
  }
  *pid = (long)p;
  return 0;
}

int wvbi_core_spawn_wait(long pid, int *status) {
  siginfo_t si;
  /* ended but not reaped: its pid, hence its group's id, is not reused while
   * the slot still names it */
  while (waitid(P_PID, (id_t)pid, &si, WEXITED | WNOWAIT) != 0)
    if (errno != EINTR) return errno;
  int was_stopped = 0;
  for (int i = 0; i < MAX_CHILDREN; i++)
    if (atomic_load(&live[i]) == pid) {
      was_stopped = atomic_load(&stopped[i]);
      atomic_store(&live[i], 0);
      break;
    }
  int st = 0;
  while (waitpid((pid_t)pid, &st, 0) < 0)
    if (errno != EINTR) return errno;
  if (status) *status = st;
  return was_stopped ? EINTR : 0;
}

int wvbi_core_children_stop(int sig) {
  atomic_store(&stop_sig, sig);
  atomic_fetch_add(&stops, 1);
  int n = 0;
  for (int i = 0; i < MAX_CHILDREN; i++) {
    const long p = atomic_load(&live[i]);
    if (p <= 0) continue;
    atomic_store(&stopped[i], 1);
    if (kill(-(pid_t)p, sig) == 0) n++;
  }
  return n;
}
