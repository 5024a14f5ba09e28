/* Fault injection for the reliability tests: a preload library (LD_PRELOAD)
 * that makes writes to some files fail as on a full disk. Every write(),
 * pwrite(), writev() and fsync() on a file descriptor whose path contains the
 * text in OSPREY_FAIL_WRITE returns -1 with errno ENOSPC
 * (OSPREY_FAIL_ERRNO=EIO gives EIO instead). Without the variable it passes
 * everything through. Test-only code: it is never linked into osprey. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

static int should_fail(int fd) {
  const char* pat = getenv("OSPREY_FAIL_WRITE");
  if (!pat || !*pat || fd < 0) return 0;
  char link[64], path[4096];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, path, sizeof path - 1);
  if (n <= 0) return 0;
  path[n] = '\0';
  if (!strstr(path, pat)) return 0;
  const char* e = getenv("OSPREY_FAIL_ERRNO");
  errno = (e && strcmp(e, "EIO") == 0) ? EIO : ENOSPC;
  return 1;
}

typedef ssize_t (*write_fn)(int, const void*, size_t);
typedef ssize_t (*pwrite_fn)(int, const void*, size_t, off_t);
typedef ssize_t (*writev_fn)(int, const struct iovec*, int);
typedef int (*fsync_fn)(int);

ssize_t write(int fd, const void* buf, size_t n) {
  static write_fn real = 0;
  if (!real) real = (write_fn)dlsym(RTLD_NEXT, "write");
  if (should_fail(fd)) return -1;
  return real(fd, buf, n);
}

ssize_t pwrite(int fd, const void* buf, size_t n, off_t off) {
  static pwrite_fn real = 0;
  if (!real) real = (pwrite_fn)dlsym(RTLD_NEXT, "pwrite");
  if (should_fail(fd)) return -1;
  return real(fd, buf, n, off);
}

ssize_t pwrite64(int fd, const void* buf, size_t n, off_t off) {
  static pwrite_fn real = 0;
  if (!real) real = (pwrite_fn)dlsym(RTLD_NEXT, "pwrite64");
  if (should_fail(fd)) return -1;
  return real(fd, buf, n, off);
}

ssize_t writev(int fd, const struct iovec* iov, int cnt) {
  static writev_fn real = 0;
  if (!real) real = (writev_fn)dlsym(RTLD_NEXT, "writev");
  if (should_fail(fd)) return -1;
  return real(fd, iov, cnt);
}

int fsync(int fd) {
  static fsync_fn real = 0;
  if (!real) real = (fsync_fn)dlsym(RTLD_NEXT, "fsync");
  if (should_fail(fd)) return -1;
  return real(fd);
}
