/* gstcheckutil.h: building the check suites of the element tests, whose
 * check is the one inside gstreamer-check (a test is a TFun, named by the
 * tcase_add_test macro). Include it after <gst/check/gstcheck.h>. */
#ifndef SR_GSTCHECKUTIL_H
#define SR_GSTCHECKUTIL_H

#include <glib.h>

/* Adds the tests named in `names` (their source text, "test_a, test_b"),
 * whose functions are fns[0..n), to tc in that order, each under its own
 * name as tcase_add_test does (and, like it, only those GST_CHECKS
 * selects). */
static inline void
sr_gst_add_tests (TCase * tc, const char *names, const TFun * fns, size_t n)
{
  /* check keeps the name pointers: the vector lives as long as the
   * program */
  gchar **v = g_strsplit (names, ",", -1);
  g_assert (g_strv_length (v) == n);
  for (size_t i = 0; i < n; i++)
    _tcase_add_test (tc, fns[i], g_strstrip (v[i]), 0, 0, 0, 1);
}

/* SR_GST_ADD_TESTS (tc, test_a, test_b, ...): tcase_add_test for each. */
#define SR_GST_ADD_TESTS(tc, ...)                                     \
  sr_gst_add_tests ((tc), #__VA_ARGS__, (const TFun[]) { __VA_ARGS__ }, \
      sizeof ((const TFun[]) { __VA_ARGS__ }) / sizeof (TFun))

/* A suite `suite` with one test case `tcase` (timeout in seconds, 0 for
 * check's default; setup and teardown may be NULL, a checked fixture runs
 * around each test, an unchecked one once around the test case). */
static inline Suite *
sr_gst_suite (const char *suite, const char *tcase, double timeout,
    SFun setup, SFun teardown, gboolean checked, TCase ** tc)
{
  Suite *s = suite_create (suite);
  *tc = tcase_create (tcase);
  if (timeout > 0)
    tcase_set_timeout (*tc, timeout);
  if (checked && (setup || teardown))
    tcase_add_checked_fixture (*tc, setup, teardown);
  else if (setup || teardown)
    tcase_add_unchecked_fixture (*tc, setup, teardown);
  suite_add_tcase (s, *tc);
  return s;
}

/* The suite function name_suite and the main of a test program whose
 * suite (as sr_gst_suite) holds the tests given, in that order. */
#define SR_GST_CHECK_MAIN_FIXTURE(name, suite, tcase, timeout, setup,  \
    teardown, checked, ...)                                           \
  static Suite *                                                      \
  name ## _suite (void)                                               \
  {                                                                   \
    TCase *tc;                                                        \
    Suite *s = sr_gst_suite (suite, tcase, timeout, setup, teardown,  \
        checked, &tc);                                                \
    SR_GST_ADD_TESTS (tc, __VA_ARGS__);                               \
    return s;                                                         \
  }                                                                   \
  GST_CHECK_MAIN (name)

/* Sets pipe PLAYING and waits up to `timeout` for its EOS, then sets it
 * NULL; fails the test on a timeout or an error message (with its text). */
static inline void
sr_gst_run_to_eos (GstElement * pipe, GstClockTime timeout)
{
  GstBus *bus = gst_element_get_bus (pipe);
  GstMessage *msg;
  fail_unless (gst_element_set_state (pipe, GST_STATE_PLAYING) !=
      GST_STATE_CHANGE_FAILURE);
  msg = gst_bus_timed_pop_filtered (bus, timeout,
      GST_MESSAGE_EOS | GST_MESSAGE_ERROR);
  fail_unless (msg != NULL, "pipeline timed out");
  if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_ERROR) {
    GError *err = NULL;
    gchar *dbg = NULL;
    gst_message_parse_error (msg, &err, &dbg);
    fail ("pipeline error: %s (%s)", err->message, dbg ? dbg : "");
  }
  gst_message_unref (msg);
  gst_object_unref (bus);
  gst_element_set_state (pipe, GST_STATE_NULL);
}

/* sr_gst_run_to_eos of the pipeline gst-launch-1.0 `desc` describes. */
static inline void
sr_gst_launch_to_eos (const char *desc, GstClockTime timeout)
{
  GError *err = NULL;
  GstElement *pipe = gst_parse_launch (desc, &err);
  fail_unless (pipe != NULL, "%s: %s", desc, err ? err->message : "?");
  g_clear_error (&err);
  sr_gst_run_to_eos (pipe, timeout);
  gst_object_unref (pipe);
}

#define SR_GST_CHECK_MAIN(name, suite, tcase, timeout, ...)            \
  SR_GST_CHECK_MAIN_FIXTURE (name, suite, tcase, timeout, NULL, NULL,  \
      FALSE, __VA_ARGS__)

#endif
