/* common/names.h: values named by a table of names (solver methods, field
 * kinds, pixel layouts, scene kinds): value i is names[i]. Header only, so
 * that code outside the core's libraries (the plugin's caps glue, the
 * tools) takes it without linking them. */
#ifndef SR_COMMON_NAMES_H
#define SR_COMMON_NAMES_H

#include <string.h>

/* names[i] for 0 <= i < n, else "unknown". */
static inline const char *
sr_name_of (const char *const *names, int n, int i)
{
  return i >= 0 && i < n ? names[i] : "unknown";
}

/* The i with names[i] equal to name, or -1 (also for a NULL name). */
static inline int
sr_name_index (const char *const *names, int n, const char *name)
{
  for (int i = 0; name && i < n; i++)
    if (strcmp (name, names[i]) == 0)
      return i;
  return -1;
}

#endif
