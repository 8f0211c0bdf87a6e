/* Core: Philox4x32-10 known answers (Random123 kat_vectors), uniform range and
 * independence of keys, interpolation, segment search, DFTs of any length
 * against the O(n^2) sum, the content digest, programs started without fork,
 * in their own process group, dying with their parent and stopped on request;
 * decimal numbers, messages that keep their reason, the C locale. */
#include <errno.h>
#include <limits.h>
#include <locale.h>
#include <pthread.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include <cmocka.h>

#include "test_util.h"
#include "wvbi/core.h"
#include "wvbi/rng.h"

static void test_philox_known_answers(void **state) {
  (void)state;
  uint32_t out[4];
  wvbi_rng_key k0 = {{0, 0}};
  const uint32_t c0[4] = {0, 0, 0, 0};
  wvbi_core_rng_philox(k0, c0, out);
  assert_int_equal(out[0], 0x6627e8d5u);
  assert_int_equal(out[1], 0xe169c58du);
  assert_int_equal(out[2], 0xbc57ac4cu);
  assert_int_equal(out[3], 0x9b00dbd8u);
  wvbi_rng_key k1 = {{0xffffffffu, 0xffffffffu}};
  const uint32_t c1[4] = {0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu};
  wvbi_core_rng_philox(k1, c1, out);
  assert_int_equal(out[0], 0x408f276du);
  assert_int_equal(out[1], 0x41c83b0eu);
  assert_int_equal(out[2], 0xa20bc7c6u);
  assert_int_equal(out[3], 0x6d5451fdu);
}

static void test_uniform(void **state) {
  (void)state;
  wvbi_rng_key a = wvbi_core_rng_key_make(7, WVBI_RNG_PAVEMENT, 1, 0);
  wvbi_rng_key b = wvbi_core_rng_key_make(7, WVBI_RNG_PAVEMENT, 2, 0);
  double sum = 0, sum2 = 0, cross = 0;
  const int n = 200000;
  for (int i = 0; i < n; i++) {
    double u = wvbi_core_rng_uniform(a, (uint64_t)i, 3), v = wvbi_core_rng_uniform(b, (uint64_t)i, 3);
    assert_true(u >= 0.0 && u < 1.0);
    sum += u;
    sum2 += u * u;
    cross += (u - 0.5) * (v - 0.5);
  }
  /* mean 1/2, variance 1/12, records uncorrelated: 5 sigma bounds. */
  assert_near(sum / n, 0.5, 5 * sqrt(1.0 / 12 / n));
  assert_near(sum2 / n - (sum / n) * (sum / n), 1.0 / 12, 5 * 0.0745 / sqrt(n));
  assert_near(cross / n, 0.0, 5 * (1.0 / 12) / sqrt(n));
  /* Same key and counter: same number (pure function). */
  assert_true(wvbi_core_rng_uniform(a, 12345, 3) ==
              wvbi_core_rng_uniform(wvbi_core_rng_key_make(7, WVBI_RNG_PAVEMENT, 1, 0), 12345, 3));
}

/* A run of uniforms is wvbi_core_rng_uniform counter by counter, bit for bit,
 * for every length around the vector blocks and counters crossing 2^32. */
static void test_uniform_run(void **state) {
  (void)state;
  const wvbi_rng_key k = wvbi_core_rng_key_make(42, 7, 3, 0x1234);
  double u[300];
  const uint64_t a[3] = {0, 0x123456789abcull, ~0ull}, b0[3] = {0, 1, 0xfffffff0ull};
  for (int i = 0; i < 3; i++)
    for (size_t n = 0; n <= 300; n += (n < 20 ? 1 : 37)) {
      wvbi_core_rng_uniform_run(k, a[i], b0[i], n, u);
      for (size_t j = 0; j < n; j++) assert_true(u[j] == wvbi_core_rng_uniform(k, a[i], b0[i] + j));
    }
}

static void test_interp(void **state) {
  (void)state;
  const double x[4] = {0.0, 1.5, 4.2, 9.7}, y[4] = {2.0, -1.0, 3.5, 0.25};
  assert_int_equal(wvbi_core_find_segment(x, 4, 4.2), 2);
  assert_int_equal(wvbi_core_find_segment(x, 4, 100.0), 2);
  assert_int_equal(wvbi_core_find_segment(x, 4, -3.0), 0);
  assert_near(wvbi_core_interp_linear(x, y, 4, 2.85), -1.0 + 0.5 * 4.5, 1e-15);
  assert_near(wvbi_core_interp_linear(x, y, 4, -1.0), 2.0, 0);
  assert_near(wvbi_core_interp_linear(x, y, 4, 10.0), 0.25, 0);
}

/* DFTs of real records against the direct sum: smooth lengths (FFTW), large
 * prime factors (Bluestein: 7001 prime, 2 x 7001, 3 x 13 x 359), tiny lengths,
 * odd and even counts. Bound: 1e-12 of the largest coefficient (rounding of
 * O(log n) passes; the direct sum itself is exact to ~1e-14 here). */
static void test_dft_any_length(void **state) {
  (void)state;
  const size_t lengths[] = {1, 2, 3, 16, 17, 97, 1000, 7001, 14002, 14001};
  for (size_t t = 0; t < sizeof lengths / sizeof *lengths; t++) {
    const size_t n = lengths[t], nh = n / 2 + 1, count = t % 2 ? 3 : 2;
    double *x = malloc(count * n * sizeof *x), *X = malloc(count * 2 * nh * sizeof *X);
    assert_non_null(x);
    assert_non_null(X);
    for (size_t i = 0; i < count * n; i++) x[i] = wvbi_core_rng_uniform(wvbi_core_rng_key_make(1, 0, t, 0), i, 0) - 0.3;
    assert_int_equal(wvbi_core_dft_r2c(n, count, x, n, X, 2 * nh, NULL), 0);
    /* the direct sum at a few bins (all of them for short records) */
    const size_t step = n > 200 ? n / 37 + 1 : 1;
    double worst = 0.0, big = 0.0;
    for (size_t r = 0; r < count; r++)
      for (size_t b = 0; b <= (nh - 1) / step + 1; b++) {
        const size_t k = b * step < nh ? b * step : nh - 1; /* every step-th bin and the last */
        double re = 0.0, im = 0.0;
        for (size_t i = 0; i < n; i++) {
          const double ph = -2.0 * M_PI * (double)((i * k) % n) / (double)n;
          re += x[r * n + i] * cos(ph);
          im += x[r * n + i] * sin(ph);
        }
        worst = fmax(worst, hypot(X[r * 2 * nh + 2 * k] - re, X[r * 2 * nh + 2 * k + 1] - im));
        big = fmax(big, hypot(re, im));
      }
    assert_true(worst <= 1e-12 * fmax(big, 1.0));
    free(x);
    free(X);
  }
}

/* A handle reused for record after record gives the bits of a transform set up
 * afresh (FFTW directly: 1000; Bluestein: 14002, records paired and one alone). */
static void test_dft_handle_reuse(void **state) {
  (void)state;
  const size_t lengths[] = {1000, 14002};
  for (size_t t = 0; t < 2; t++) {
    const size_t n = lengths[t], nh = n / 2 + 1;
    double *x = malloc(3 * n * sizeof *x), *X = malloc(3 * 2 * nh * sizeof *X), *Y = malloc(3 * 2 * nh * sizeof *Y);
    assert_non_null(x);
    assert_non_null(X);
    assert_non_null(Y);
    wvbi_core_dft *d;
    assert_int_equal(wvbi_core_dft_create(n, &d, NULL), 0);
    assert_int_equal(wvbi_core_dft_length(d), n);
    for (int pass = 0; pass < 3; pass++) {
      for (size_t i = 0; i < 3 * n; i++)
        x[i] = wvbi_core_rng_uniform(wvbi_core_rng_key_make(2, 0, t, 0), i, (uint64_t)pass) - 0.5;
      assert_int_equal(wvbi_core_dft_r2c(n, 3, x, n, X, 2 * nh, NULL), 0);
      wvbi_core_dft_exec(d, 3, x, n, Y, 2 * nh);
      assert_memory_equal(X, Y, 3 * 2 * nh * sizeof *X);
    }
    wvbi_core_dft_free(d);
    free(x);
    free(X);
    free(Y);
  }
}

/* The digest's first lane is XXH64 with seed 0 (known answers of xxHash's
 * reference and its Python binding); streaming in pieces of any size gives
 * the one-shot digest, and so does a file read in 1 MiB pieces. */
static void test_digest(void **state) {
  (void)state;
  const char *txt[3] = {"", "abc", "Nobody inspects the spammish repetition"};
  const uint64_t xxh64[3] = {0xef46db3751d8e999ull, 0x44bc2cf5ad770999ull, 0xfbcea83c8a378bf1ull};
  for (int i = 0; i < 3; i++) {
    uint64_t h[2];
    wvbi_core_digest(txt[i], strlen(txt[i]), h);
    assert_true(h[0] == xxh64[i]);
  }
  const size_t n = (3u << 20) + 77; /* more than one piece of a file, and a tail */
  unsigned char *b = malloc(n);
  assert_non_null(b);
  uint64_t x = 12345;
  for (size_t i = 0; i < n; i++) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    b[i] = (unsigned char)(x >> 56);
  }
  uint64_t whole[2], part[2];
  const size_t lens[] = {0, 1, 31, 32, 33, 64, 100, 1000};
  for (size_t L = 0; L < sizeof lens / sizeof lens[0]; L++) {
    wvbi_core_digest(b, lens[L], whole);
    for (size_t piece = 1; piece <= 40; piece += 3) {
      wvbi_digest d;
      wvbi_core_digest_init(&d);
      for (size_t o = 0; o < lens[L]; o += piece)
        wvbi_core_digest_add(&d, b + o, lens[L] - o < piece ? lens[L] - o : piece);
      wvbi_core_digest_final(&d, part);
      assert_memory_equal(whole, part, sizeof whole);
    }
  }
  wvbi_core_digest(b, n, whole);
  char path[128];
  snprintf(path, sizeof path, "%s/digest.bin", test_tmpdir);
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(b, 1, n, f), n);
  assert_int_equal(fclose(f), 0);
  size_t len = 0;
  assert_int_equal(wvbi_core_digest_file(path, part, &len, NULL), WVBI_OK);
  assert_int_equal(len, n);
  assert_memory_equal(whole, part, sizeof whole);
  b[n / 2] ^= 1; /* one bit changes both lanes */
  wvbi_core_digest(b, n, part);
  assert_true(part[0] != whole[0] && part[1] != whole[1]);
  wvbi_error err = {0};
  remove(path);
  assert_int_equal(wvbi_core_digest_file(path, part, &len, &err), WVBI_EINPUT);
  assert_non_null(strstr(err.msg, "cannot open"));
  free(b);
}

/* Programs started without fork (src/core/spawn.c): no fork handler runs
 * (OpenBLAS's stops its threads under other threads' calls), the program
 * works in the folder given with its output in the log there, and a missing
 * program or folder is ENOENT. */
static int fork_handlers;
static void count_fork(void) { fork_handlers++; }

static void test_spawn(void **state) {
  (void)state;
  assert_int_equal(pthread_atfork(count_fork, NULL, NULL), 0);
  char *argv[] = {"sh", "-c", "pwd; echo to-stderr >&2; exit 3", NULL};
  long pid = 0;
  assert_int_equal(wvbi_core_spawn(argv, test_tmpdir, "spawn.log", &pid), 0);
  int st = 0;
  assert_int_equal(waitpid((pid_t)pid, &st, 0), (pid_t)pid);
  assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 3);
  assert_int_equal(fork_handlers, 0);
  char path[128], text[256] = "", expect[256];
  snprintf(path, sizeof path, "%s/spawn.log", test_tmpdir);
  FILE *f = fopen(path, "r");
  assert_non_null(f);
  text[fread(text, 1, sizeof text - 1, f)] = '\0';
  fclose(f);
  char *real = realpath(test_tmpdir, NULL);
  snprintf(expect, sizeof expect, "%s\nto-stderr\n", real);
  free(real);
  assert_string_equal(text, expect);
  char *none[] = {"wvbi-no-such-program", NULL};
  assert_int_equal(wvbi_core_spawn(none, NULL, NULL, &pid), ENOENT);
  assert_int_equal(wvbi_core_spawn(argv, "/nonexistent-wvbi-folder", NULL, &pid), ENOENT);
  /* the handler counts a real fork: the check above can fail */
  const pid_t p = fork();
  if (p == 0) _exit(0);
  waitpid(p, NULL, 0);
  assert_int_equal(fork_handlers, 1);
}

/* Each program in its own process group, and killed when the process that
 * started it is SIGKILLed (PR_SET_PDEATHSIG): a helper process starts
 * `sleep 60` and is killed; the sleep, reparented to this test (a subreaper),
 * must end by SIGKILL within 5 s. */
static void sleep_ms(long ms) {
  const struct timespec t = {.tv_sec = ms / 1000, .tv_nsec = (ms % 1000) * 1000000};
  nanosleep(&t, NULL);
}

static pid_t reap_within(pid_t pid, int *st, double seconds) {
  for (int i = 0; i < (int)(seconds * 100); i++) {
    const pid_t r = waitpid(pid, st, WNOHANG);
    if (r != 0) return r;
    sleep_ms(10);
  }
  return 0;
}

static void test_spawn_group_and_parent_death(void **state) {
  (void)state;
  char *argv[] = {"sleep", "60", NULL};
  long pid = 0;
  assert_int_equal(wvbi_core_spawn(argv, NULL, NULL, &pid), 0);
  assert_int_equal(getpgid((pid_t)pid), (pid_t)pid);
  assert_true(getpgid((pid_t)pid) != getpgid(0));
  kill((pid_t)pid, SIGKILL);
  waitpid((pid_t)pid, NULL, 0);

  assert_int_equal(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  int fd[2];
  assert_int_equal(pipe(fd), 0);
  const pid_t helper = fork();
  if (helper == 0) {
    long p = 0;
    if (wvbi_core_spawn(argv, NULL, NULL, &p) || write(fd[1], &p, sizeof p) != (ssize_t)sizeof p) _exit(1);
    pause();
    _exit(0);
  }
  long sleeper = 0;
  assert_int_equal(read(fd[0], &sleeper, sizeof sleeper), (ssize_t)sizeof sleeper);
  close(fd[0]);
  close(fd[1]);
  kill(helper, SIGKILL);
  assert_int_equal(waitpid(helper, NULL, 0), helper);
  int st = 0;
  const pid_t r = reap_within((pid_t)sleeper, &st, 5.0);
  if (r == 0) kill((pid_t)sleeper, SIGKILL), waitpid((pid_t)sleeper, NULL, 0);
  prctl(PR_SET_CHILD_SUBREAPER, 0);
  assert_int_equal(r, (pid_t)sleeper); /* the sleep did not outlive its parent */
  assert_true(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL);
}

/* wvbi_core_children_stop from a signal handler (as the wvbi command's):
 * the program's group gets the signal and its wait says EINTR; a program
 * that ends by itself, and one started after the stop, wait with 0. */
static void stop_children(int sig) {
  (void)sig;
  wvbi_core_children_stop(SIGTERM);
}

static void test_spawn_stop(void **state) {
  (void)state;
  struct sigaction sa = {.sa_handler = stop_children}, old;
  sigemptyset(&sa.sa_mask);
  assert_int_equal(sigaction(SIGUSR1, &sa, &old), 0);
  assert_int_equal(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  char *sleeper[] = {"sh", "-c", "sleep 60 & wait", NULL}, *quick[] = {"true", NULL};
  long pid = 0, q = 0;
  assert_int_equal(wvbi_core_spawn(sleeper, NULL, NULL, &pid), 0);
  sleep_ms(100); /* sh has started its sleep, in sh's group */
  const double t0 = wvbi_core_now();
  raise(SIGUSR1);
  int st = 0;
  assert_int_equal(wvbi_core_spawn_wait(pid, &st), EINTR);
  assert_true(WIFSIGNALED(st) && WTERMSIG(st) == SIGTERM);
  assert_true(wvbi_core_now() - t0 < 5);
  /* the group's sleep was stopped too: reparented to this test, it ended by SIGTERM */
  const pid_t r = reap_within(-(pid_t)pid, &st, 5.0);
  if (r == 0) kill(-(pid_t)pid, SIGKILL);
  assert_true(r > 0 && WIFSIGNALED(st) && WTERMSIG(st) == SIGTERM);
  assert_int_equal(wvbi_core_spawn(quick, NULL, NULL, &q), 0);
  assert_int_equal(wvbi_core_spawn_wait(q, &st), 0);
  assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);
  assert_int_equal(wvbi_core_children_stop(SIGTERM), 0); /* none running */
  sigaction(SIGUSR1, &old, NULL);
  prctl(PR_SET_CHILD_SUBREAPER, 0);
}

/* Numbers from users are decimal (docs/formats.md, "Numbers"): what strtod
 * reads besides (hexadecimal, inf, nan) is refused, and what is decimal reads
 * to strtod's correctly rounded double. */
static void test_parse_number(void **state) {
  (void)state;
  static const struct {
    const char *s;
    double v;
  } ok[] = {{"2.385", 2.385},
            {"-1e-3", -1e-3},
            {"+4.5E+02", 450},
            {".5", 0.5},
            {"5.", 5},
            {"-0", 0},
            {"0.1", 0.1},
            {"1.7976931348623157e308", 1.7976931348623157e308},
            {"2.2250738585072014e-308", 2.2250738585072014e-308},
            {"0e999999", 0},
            {"007", 7}};
  for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
    double v = -1;
    if (wvbi_core_parse_number(ok[i].s, &v) != 0 || v != ok[i].v) fail_msg("'%s' read as %.17g", ok[i].s, v);
  }
  static const char *const bad[] = {"0x10", "0X10",  "-0x10", "0x1p4", "0x",  "inf",  "-inf", "infinity",
                                    "nan",  "NAN",   ".",     "",      "+",   "--1",  " 1",   "1 ",
                                    "1,5",  "1_000", "e5",    "1e",    "1e+", "1.5.5"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    double v = 1;
    if (wvbi_core_parse_number(bad[i], &v) != -1 || v != 1) fail_msg("'%s' read as a number (%.17g)", bad[i], v);
  }
  static const char *const range[] = {"1e999", "-1e999", "1e-400", "1.8e308"};
  for (size_t i = 0; i < sizeof range / sizeof range[0]; i++) {
    double v = 1;
    if (wvbi_core_parse_number(range[i], &v) != -2) fail_msg("'%s' is beyond a double's range", range[i]);
  }
  /* a prefix: the number and what follows it */
  static const struct {
    const char *s;
    double v;
    const char *rest;
  } pre[] = {{"12.5abc", 12.5, "abc"}, {"0x10", 0, "x10"},  {"-0X1p4", 0, "X1p4"},
             {"5e", 5, "e"},           {"1e+5x", 1e5, "x"}, {"3:4", 3, ":4"},
             {"2.5,1", 2.5, ",1"},     {"10x", 10, "x"},    {"0.0x1", 0, "x1"}};
  for (size_t i = 0; i < sizeof pre / sizeof pre[0]; i++) {
    double v = -1;
    const char *end = NULL;
    assert_int_equal(wvbi_core_parse_number_prefix(pre[i].s, &v, &end), 0);
    if (v != pre[i].v) fail_msg("'%s' read as %.17g", pre[i].s, v);
    assert_string_equal(end, pre[i].rest);
  }
}

static void test_parse_integer(void **state) {
  (void)state;
  long long v = 0;
  unsigned long long u = 0;
  assert_int_equal(wvbi_core_parse_integer("-5", -10, 10, &v), 0);
  assert_true(v == -5);
  assert_int_equal(wvbi_core_parse_integer("-9223372036854775808", LLONG_MIN, LLONG_MAX, &v), 0);
  assert_true(v == LLONG_MIN);
  assert_int_equal(wvbi_core_parse_integer("9223372036854775808", LLONG_MIN, LLONG_MAX, &v), -2);
  assert_int_equal(wvbi_core_parse_integer("11", -10, 10, &v), -2);
  assert_int_equal(wvbi_core_parse_integer("-1", 0, 10, &v), -2);
  for (const char *const *s = (const char *const[]){"+5", "0x10", " 5", "5 ", "", "-", "5.0", "1e3", NULL}; *s; s++)
    if (wvbi_core_parse_integer(*s, -100, 10000, &v) != -1) fail_msg("'%s' read as an integer", *s);
  assert_int_equal(wvbi_core_parse_unsigned("18446744073709551615", ULLONG_MAX, &u), 0);
  assert_true(u == ULLONG_MAX);
  assert_int_equal(wvbi_core_parse_unsigned("18446744073709551616", ULLONG_MAX, &u), -2);
  assert_int_equal(wvbi_core_parse_unsigned("-0", 10, &u), -1);
  assert_int_equal(wvbi_core_parse_unsigned("0x10", 100, &u), -1);
}

static void test_parse_list(void **state) {
  (void)state;
  double v[16];
  size_t n = 0;
  assert_int_equal(wvbi_core_parse_list("0:25:5", v, &n, 16), 0);
  assert_int_equal(n, 6);
  assert_true(v[5] == 25);
  assert_int_equal(wvbi_core_parse_list("10,12.5", v, &n, 16), 0);
  assert_true(n == 2 && v[1] == 12.5);
  assert_int_equal(wvbi_core_parse_list("0:100:1", v, &n, 16), -2);
  /* strtod's and sscanf's hexadecimal (0:0x14:5 was 0:20:5), and what is no list */
  for (const char *const *s = (const char *const[]){"0x10", "0:0x14:5", "10,0x14", "10,inf", "nan", "1e999", "0:10:5x",
                                                    "0:10", "10,", ",10", "-1", "10;20", NULL};
       *s; s++)
    if (wvbi_core_parse_list(*s, v, &n, 16) != -1) fail_msg("'%s' read as a list", *s);
}

/* A valid UTF-8 text: no character cut. */
static int utf8_whole(const char *s) {
  for (const unsigned char *p = (const unsigned char *)s; *p;) {
    const int k = *p < 0x80 ? 0 : (*p & 0xe0) == 0xc0 ? 1 : (*p & 0xf0) == 0xe0 ? 2 : (*p & 0xf8) == 0xf0 ? 3 : -1;
    if (k < 0) return 0;
    p++;
    for (int i = 0; i < k; i++, p++)
      if ((*p & 0xc0) != 0x80) return 0;
  }
  return 1;
}

/* Messages keep their reason: a word (a path) of more than 512 bytes is
 * shown as its first and last 200 around "...", a message longer than its
 * buffer loses its middle, never its end. */
static void test_format_message(void **state) {
  (void)state;
  char word[5001], buf[4096], expect[600];
  memset(word, 'a', sizeof word - 1);
  word[sizeof word - 1] = '\0';
  for (int i = 0; i < 200; i++) word[i] = (char)('A' + i % 26), word[4800 + i] = (char)('a' + i % 26);
  /* the word is "PATH:": its last 200 bytes hold the ':' */
  snprintf(expect, sizeof expect, "%.200s...%s: cannot open: File name too long", word, word + 4801);
  assert_int_equal(wvbi_core_format_message(buf, sizeof buf, "%s: cannot open: %s", word, "File name too long"),
                   strlen(expect));
  assert_string_equal(buf, expect);
  /* 512 bytes stay whole */
  word[512] = '\0';
  wvbi_core_format_message(buf, sizeof buf, "x %s y", word);
  assert_int_equal(strlen(buf), 516);
  word[512] = 'a';
  /* through wvbi_error_set, its fixed message: the reason after a path of 5000 bytes */
  wvbi_error err = {0};
  assert_int_equal(wvbi_error_set(&err, WVBI_EINPUT, "%s:3:18: key: expected %g, found %s", word, 0.5, "x"),
                   WVBI_EINPUT);
  assert_non_null(strstr(err.msg, "...") && strstr(err.msg, ":3:18: key: expected 0.5, found x"));
  assert_true(strlen(err.msg) < 500 && err.status == WVBI_EINPUT);
  /* UTF-8: two-byte characters are never cut */
  char wide[1201] = "";
  for (int i = 0; i < 600; i++) memcpy(wide + 2 * i, "\xc3\xa9", 2);
  wvbi_core_format_message(buf, sizeof buf, "%s!", wide);
  assert_true(utf8_whole(buf) && strstr(buf, "...") && buf[strlen(buf) - 1] == '!');
  /* too long for its buffer without a long word: the start and the end */
  char small[40];
  wvbi_core_format_message(small, sizeof small, "%s", "one two three four five six seven eight nine ten eleven");
  assert_string_equal(small, "one two three fou ... t nine ten eleven");
  assert_int_equal(strlen(small), sizeof small - 1);
}

/* LeakSanitizer off (1) and on again (0) around an allocation of the C
 * library's that it never frees, in a sanitizer build (-DWVBI_SANITIZE). */
#if defined(__SANITIZE_ADDRESS__) /* gcc */
#define TEST_LSAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) /* clang */
#define TEST_LSAN 1
#endif
#endif
#ifdef TEST_LSAN
#include <sanitizer/lsan_interface.h>
static void no_leak_check(int off) {
  if (off)
    __lsan_disable();
  else
    __lsan_enable();
}
#else
static void no_leak_check(int off) { (void)off; }
#endif

/* Numbers in the C locale whatever the thread's: a decimal-comma locale is
 * made for the test with localedef (Debian's package locales: the machine
 * need not have it installed), then set for this thread only. */
static void test_c_locale(void **state) {
  (void)state;
  char cmd[512], buf[64];
  snprintf(cmd, sizeof cmd, "localedef -i de_DE -f UTF-8 '%s/de_DE.UTF-8' > '%s/localedef.log' 2>&1", test_tmpdir,
           test_tmpdir);
  assert_int_equal(system(cmd), 0);
  assert_int_equal(setenv("LOCPATH", test_tmpdir, 1), 0);
  no_leak_check(1); /* glibc 2.36's newlocale keeps the 38-byte list it makes of LOCPATH */
  const locale_t de = newlocale(LC_ALL_MASK, "de_DE.UTF-8", (locale_t)0);
  no_leak_check(0);
  assert_true(de != (locale_t)0);
  wvbi_hash h0, h1;
  wvbi_core_hash_init(&h0);
  wvbi_core_hash_double(&h0, 12.5);
  const locale_t old = uselocale(de);
  snprintf(buf, sizeof buf, "%.2f", 0.5);
  const int comma = strcmp(buf, "0,50") == 0; /* the control: the thread is in a decimal-comma locale */
  double v = 0;
  const int parsed = wvbi_core_parse_number("0.5", &v);
  wvbi_core_snprintf(buf, sizeof buf, "%.2f %g", 0.5, 1.5e-7);
  wvbi_error err = {0};
  wvbi_error_set(&err, WVBI_EINPUT, "found %g", 2.5);
  wvbi_core_hash_init(&h1);
  wvbi_core_hash_double(&h1, 12.5);
  uselocale(old);
  freelocale(de);
  assert_true(comma);
  assert_true(parsed == 0 && v == 0.5);
  assert_string_equal(buf, "0.50 1.5e-07");
  assert_string_equal(err.msg, "found 2.5");
  assert_true(h0.a == h1.a && h0.b == h1.b); /* the case keys */
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_philox_known_answers),
      cmocka_unit_test(test_uniform),
      cmocka_unit_test(test_uniform_run),
      cmocka_unit_test(test_interp),
      cmocka_unit_test(test_dft_any_length),
      cmocka_unit_test(test_dft_handle_reuse),
      cmocka_unit_test(test_digest),
      cmocka_unit_test(test_spawn),
      cmocka_unit_test(test_spawn_group_and_parent_death),
      cmocka_unit_test(test_spawn_stop),
      cmocka_unit_test(test_parse_number),
      cmocka_unit_test(test_parse_integer),
      cmocka_unit_test(test_parse_list),
      cmocka_unit_test(test_format_message),
      cmocka_unit_test(test_c_locale),
  };
  return cmocka_run_group_tests(tests, tmpdir_setup, tmpdir_teardown);
}
