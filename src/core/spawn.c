/* Other programs (gnuplot, ccx, SUMO's tools) started without fork(): fork
 * runs the process's fork handlers, and OpenBLAS's stops its threads, under
 * any call another thread of ours is making (two Python threads: one drew its
 * plots while the other's dgemm waited for ever on the stopped threads).
 * posix_spawn runs no fork handlers, and copies no page tables of a process
 * holding its wind records. */
#define _GNU_SOURCE /* posix_spawn_file_actions_addchdir_np (glibc 2.29) */
#include <fcntl.h>
#include <spawn.h>
#include <unistd.h>

#include "wvbi/core.h"

extern char **environ;

int wvbi_core_spawn(char *const argv[], const char *dir, const char *log, long *pid) {
  posix_spawn_file_actions_t fa;
  int rc = posix_spawn_file_actions_init(&fa);
  if (rc) return rc;
  if (dir) rc = posix_spawn_file_actions_addchdir_np(&fa, dir);
  if (!rc && log) { /* stdout and stderr into log, opened after the chdir */
    rc = posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (!rc) rc = posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  } else if (!rc) { /* stdout to our stderr: our stdout stays the caller's */
    rc = posix_spawn_file_actions_adddup2(&fa, STDERR_FILENO, STDOUT_FILENO);
  }
  pid_t p = 0;
  if (!rc) rc = posix_spawnp(&p, argv[0], &fa, NULL, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  if (!rc) *pid = (long)p;
  return rc;
}
