/* checkutil.h: building and running the check suites of the core tests
 * (check 0.15, whose START_TEST names a const TTest *). Include it after
 * <check.h>. */
#ifndef SR_CHECKUTIL_H
#define SR_CHECKUTIL_H

#include <stdarg.h>
#include <stdlib.h>

/* Adds to s a test case `name` holding the tests given, up to a NULL, in
 * that order; timeout in seconds, 0 for check's default. Returns the test
 * case (loop tests can be added to it). */
static inline TCase *
sr_check_tcase (Suite * s, const char *name, double timeout, ...)
{
  TCase *tc = tcase_create (name);
  const TTest *t;
  va_list ap;
  if (timeout > 0)
    tcase_set_timeout (tc, timeout);
  va_start (ap, timeout);
  while ((t = va_arg (ap, const TTest *)) != NULL)
    tcase_add_test (tc, t);
  va_end (ap);
  suite_add_tcase (s, tc);
  return tc;
}

/* Runs every test of s (CK_NORMAL) and frees the runner; returns the exit
 * status of the program: EXIT_SUCCESS when no test failed. */
static inline int
sr_check_run (Suite * s)
{
  SRunner *sr = srunner_create (s);
  int failed;
  srunner_run_all (sr, CK_NORMAL);
  failed = srunner_ntests_failed (sr);
  srunner_free (sr);
  return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}

/* The main of a test program whose suite `suite` has one test case `tcase`
 * (timeout in seconds, 0 for check's default) holding the tests given, in
 * that order. */
#define SR_CHECK_MAIN(suite, tcase, timeout, ...)                    \
  int                                                                \
  main (void)                                                        \
  {                                                                  \
    Suite *s_ = suite_create (suite);                                \
    sr_check_tcase (s_, tcase, timeout, __VA_ARGS__, NULL);          \
    return sr_check_run (s_);                                        \
  }

#endif
