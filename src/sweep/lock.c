/* One writer per output folder: rank 0 of a run or sweep holds an fcntl lock
 * on DIR/.wvbi-lock from before it writes or removes anything in DIR until it
 * ends (docs/design.md, "One writer per output folder"). The kernel drops the
 * lock when the process ends, SIGKILL included, so a lock is never stale.
 * Two traps of fcntl locks: they belong to the process (another thread of
 * ours would be granted the lock again), and closing any descriptor of the
 * file drops all the process's locks on it. So the folders this process holds
 * are also listed here by device and inode, under a mutex, and the file is
 * opened only for a folder that is not listed. The file is never removed: a
 * process that opened it before the removal would lock the old inode while
 * the next one locked a new one. */
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sweep/sweep_impl.h"

typedef struct held_dir {
  dev_t dev;
  ino_t ino;
  struct held_dir *next;
} held_dir;

static pthread_mutex_t held_lock = PTHREAD_MUTEX_INITIALIZER;
static held_dir *held; /* the folders this process holds */

static held_dir **held_find(dev_t dev, ino_t ino) {
  held_dir **h = &held;
  while (*h && ((*h)->dev != dev || (*h)->ino != ino)) h = &(*h)->next;
  return h;
}

/* The pid of the process holding fd's lock: the kernel's answer (the file may
 * still hold a killed holder's pid while the next one writes its own), else
 * the one written in the file (a holder in another pid namespace is 0). */
static long holder(int fd) {
  struct flock lk = {.l_type = F_WRLCK, .l_whence = SEEK_SET};
  if (fcntl(fd, F_GETLK, &lk) == 0 && lk.l_type != F_UNLCK && lk.l_pid > 0) return (long)lk.l_pid;
  char buf[32] = {0};
  return pread(fd, buf, sizeof buf - 1, 0) > 0 ? strtol(buf, NULL, 10) : 0;
}

/* Opens and locks DIR/.wvbi-lock and writes our pid in it (held_lock held). */
static int lock_file(const char *out, sweep_lock *l, wvbi_error *err) {
  char path[SWEEP_PATH + 16];
  snprintf(path, sizeof path, "%s/.wvbi-lock", out);
  const int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return wvbi_error_set(err, WVBI_EIO, "%s: cannot create: %s", path, strerror(errno));
  struct flock lk = {.l_type = F_WRLCK, .l_whence = SEEK_SET};
  if (fcntl(fd, F_SETLK, &lk) != 0) {
    const int e = errno;
    const long pid = holder(fd);
    close(fd); /* this process holds no lock on the file: nothing is dropped */
    if (e == EACCES || e == EAGAIN)
      return wvbi_error_set(err, WVBI_EINPUT,
                            "%s is in use by process %ld (another run or sweep writes there): wait for it to end or "
                            "choose another output folder",
                            out, pid);
    return wvbi_error_set(err, WVBI_EIO, "%s: cannot lock: %s", path, strerror(e));
  }
  char text[32];
  const int n = snprintf(text, sizeof text, "%ld\n", (long)getpid());
  if (ftruncate(fd, 0) != 0 || pwrite(fd, text, (size_t)n, 0) != n) {
    const int e = errno;
    close(fd);
    return wvbi_error_set(err, WVBI_EIO, "%s: cannot write: %s", path, strerror(e));
  }
  l->fd = fd;
  return WVBI_OK;
}

int sweep_lock_take(const char *out, sweep_lock *l, wvbi_error *err) {
  memset(l, 0, sizeof *l);
  int rc = wvbi_core_mkdir_p(out, err);
  if (rc) return rc;
  struct stat st;
  if (stat(out, &st) != 0) return wvbi_error_set(err, WVBI_EIO, "%s: %s", out, strerror(errno));
  held_dir *node = malloc(sizeof *node);
  if (!node) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  *node = (held_dir){.dev = st.st_dev, .ino = st.st_ino};
  pthread_mutex_lock(&held_lock);
  if (*held_find(st.st_dev, st.st_ino))
    rc = wvbi_error_set(err, WVBI_EINPUT,
                        "%s is in use by this process (pid %ld): another thread's run or sweep writes there; wait for "
                        "it to end or choose another output folder",
                        out, (long)getpid());
  else if (!(rc = lock_file(out, l, err))) {
    node->next = held;
    held = node;
    node = NULL;
    l->dev = st.st_dev;
    l->ino = st.st_ino;
    l->held = 1;
  }
  pthread_mutex_unlock(&held_lock);
  free(node);
  return rc;
}

void sweep_lock_release(sweep_lock *l) {
  if (!l->held) return;
  pthread_mutex_lock(&held_lock);
  held_dir **h = held_find(l->dev, l->ino), *node = *h;
  if (node) *h = node->next;
  close(l->fd); /* drops the lock */
  pthread_mutex_unlock(&held_lock);
  free(node);
  memset(l, 0, sizeof *l);
}
