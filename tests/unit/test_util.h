/* Helpers shared by the unit tests (cmocka 1.1.5 has no float asserts). */
#ifndef WVBI_TEST_UTIL_H
#define WVBI_TEST_UTIL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A scratch folder per test program: test_tmpdir, made by tmpdir_setup and
 * removed by tmpdir_teardown (cmocka group fixtures). */
static char test_tmpdir[64] __attribute__((unused));

__attribute__((unused)) static int tmpdir_setup(void **state) {
  (void)state;
  const char *base = getenv("TMPDIR");
  /* TMPDIR when it is short enough for the fixed buffers of the tests */
  snprintf(test_tmpdir, sizeof test_tmpdir, "%s/wvbi_test_XXXXXX",
           base && base[0] && strlen(base) < 40 ? base : P_tmpdir);
  return mkdtemp(test_tmpdir) ? 0 : -1;
}

__attribute__((unused)) static int tmpdir_teardown(void **state) {
  (void)state;
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", test_tmpdir);
  return system(cmd);
}

/* |a - b| <= tol, with both values in the failure message. */
#define assert_near(a, b, tol)                                                                                         \
  do {                                                                                                                 \
    double a_ = (a), b_ = (b), t_ = (tol);                                                                             \
    if (!(fabs(a_ - b_) <= t_)) fail_msg("%s = %.17g, expected %s = %.17g within %g", #a, a_, #b, b_, t_);             \
  } while (0)

/* |a/b - 1| <= rel. */
#define assert_rel(a, b, rel)                                                                                          \
  do {                                                                                                                 \
    double a_ = (a), b_ = (b), r_ = (rel);                                                                             \
    if (!(fabs(a_ / b_ - 1.0) <= r_))                                                                                  \
      fail_msg("%s = %.10g, expected %s = %.10g within %g %%", #a, a_, #b, b_, 100 * r_);                              \
  } while (0)

#endif
