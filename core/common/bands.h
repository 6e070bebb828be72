/* common/bands.h: rows split into bands that run in parallel, one thread a
 * band, for work done once per call where starting threads costs little
 * next to the work (a frame of the SIMD bilateral, a scene raster). */
#ifndef SR_BANDS_H
#define SR_BANDS_H

#define SR_BANDS_MAX 8

/* fn (ctx, band, j0, j1) does rows [j0, j1) of band `band`. */
typedef void (*SrBandFn) (void *ctx, int band, int j0, int j1);

/* Splits rows [0, n_rows) evenly into n_bands bands (clamped to 1 ..
 * SR_BANDS_MAX and to n_rows) and returns when every band is done. Bands
 * 0 .. n-2 run on new threads, the last on the caller's, and so does any
 * band whose thread could not be started. */
void sr_run_bands (int n_rows, int n_bands, SrBandFn fn, void *ctx);

#endif
