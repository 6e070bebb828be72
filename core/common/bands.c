/* common/bands.c: see bands.h. */
#include "common/bands.h"

#include <pthread.h>

typedef struct {
  SrBandFn fn;
  void *ctx;
  int band, j0, j1;
} Band;

static void *
run_band (void *p)
{
  const Band *b = p;
  b->fn (b->ctx, b->band, b->j0, b->j1);
  return NULL;
}

void
sr_run_bands (int n_rows, int n_bands, SrBandFn fn, void *ctx)
{
  pthread_t tid[SR_BANDS_MAX];
  Band b[SR_BANDS_MAX];
  int n = n_bands < 1 ? 1 : n_bands > SR_BANDS_MAX ? SR_BANDS_MAX : n_bands;
  int started = 0;

  if (n > n_rows)
    n = n_rows > 0 ? n_rows : 1;
  for (int t = 0; t < n; t++)
    b[t] = (Band) { fn, ctx, t, (int) ((long) n_rows * t / n),
      (int) ((long) n_rows * (t + 1) / n) };
  for (int t = 0; t < n - 1; t++) {
    if (pthread_create (&tid[t], NULL, run_band, &b[t]) != 0)
      break;
    started++;
  }
  for (int t = started; t < n; t++)
    run_band (&b[t]);
  for (int t = 0; t < started; t++)
    pthread_join (tid[t], NULL);
}
