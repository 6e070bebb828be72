/* common/cvglue.h: the C API over the few OpenCV 4.6 functions skinrough uses.
 *
 * All images are row-major. Strides are in bytes. Functions return an
 * SrStatus (common/status.h): SR_OK, SR_ERR_ARG on bad arguments,
 * SR_ERR_NOMEM or SR_ERR_NUMERIC when OpenCV failed; the file functions
 * also SR_ERR_IO, with the sentence in err. None of them throws across the
 * C boundary.
 *
 * The three image file functions (sr_cv_imread, sr_cv_imread_raw,
 * sr_cv_imwrite) are in cvio.cpp, library sr_cvio (meson: sr_cvio_dep),
 * which only the tools and tests that touch image files link.
 */
#ifndef SR_CVGLUE_H
#define SR_CVGLUE_H

#include <stddef.h>
#include <stdint.h>

#include "common/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Bilateral filter of a float32 plane (cv::bilateralFilter, d = 2r+1,
 * circular window dx^2+dy^2 <= r^2, reflect-101 borders). */
SrStatus sr_cv_bilateral_f32 (const float *src, size_t src_stride, float *dst,
    size_t dst_stride, int width, int height, int radius,
    double sigma_range, double sigma_space);

/* 3x3 Sobel derivatives (cv::Sobel, reflect-101) times scale. */
SrStatus sr_cv_sobel_f32 (const float *src, size_t src_stride, float *gx,
    float *gy, size_t dst_stride, int width, int height, double scale);

/* Reads an image file as 8-bit RGB (channels = 3) or grey (channels = 1).
 * *pixels is malloc()ed, tightly packed; free() it. */
SrStatus sr_cv_imread (const char *path, int channels, uint8_t **pixels,
    int *width, int *height, SrError *err);

/* Reads an image file as stored (cv::IMREAD_UNCHANGED): 8- or 16-bit
 * samples (*bits 8 or 16), 1, 3 or 4 channels in OpenCV's order (grey,
 * BGR, BGRA), 16-bit samples in host byte order. *pixels is malloc()ed,
 * tightly packed; free() it. Returns SR_ERR_IO (or SR_ERR_NUMERIC when
 * OpenCV throws) for a file that is not an image OpenCV reads,
 * SR_ERR_UNSUPPORTED for a depth other than 8 or 16 bits. */
SrStatus sr_cv_imread_raw (const char *path, void **pixels, int *width,
    int *height, int *channels, int *bits, SrError *err);

/* Writes 8-bit RGB (channels = 3) or grey (1) pixels; the format follows
 * the file name's extension (.png, .jpg, ...). */
SrStatus sr_cv_imwrite (const char *path, const uint8_t *pixels, size_t stride,
    int width, int height, int channels, SrError *err);

/* Colour maps (OpenCV's perceptual ones). */
typedef enum {
  SR_CMAP_VIRIDIS = 0,
  SR_CMAP_INFERNO,
  SR_CMAP_MAGMA,
  SR_CMAP_PLASMA,
  SR_CMAP_TURBO,
  SR_CMAP_CIVIDIS
} SrColormap;

/* Maps a float32 plane through a colour map after scaling [lo, hi] to
 * [0, 255] (clamped). NaN and +-Inf map to the colour given in nan_rgb.
 * Output is 8-bit RGB, rgb_stride bytes a row. The output size may differ
 * from the input: the plane is resized bilinearly to out_w x out_h. */
SrStatus sr_cv_colormap_f32 (const float *src, size_t src_stride, int width,
    int height, float lo, float hi, SrColormap map, const uint8_t nan_rgb[3],
    uint8_t *rgb, size_t rgb_stride, int out_w, int out_h);

/* Blends src over dst in place: dst = alpha*src + (1-alpha)*dst (8-bit RGB). */
SrStatus sr_cv_blend_rgb (uint8_t *dst, size_t dst_stride, const uint8_t *src,
    size_t src_stride, int width, int height, double alpha);

/* Draws text (Hershey simplex) with its baseline-left corner at (x, y) on an
 * 8-bit RGB image; a dark outline keeps it readable on any background.
 * Returns the text width in pixels through *text_w when not NULL. */
SrStatus sr_cv_text_rgb (uint8_t *rgb, size_t stride, int width, int height,
    int x, int y, const char *text, double font_scale, const uint8_t col[3],
    int *text_w, int *text_h);

/* The size in pixels that sr_cv_text_rgb gives text at this scale: its
 * width, and its height from the top of the tallest glyph to the lowest
 * descender. */
SrStatus sr_cv_text_size (const char *text, double font_scale, int *text_w,
    int *text_h);

/* Draws a rectangle outline on an 8-bit RGB image. */
SrStatus sr_cv_rect_rgb (uint8_t *rgb, size_t stride, int width, int height,
    int x, int y, int w, int h, const uint8_t col[3], int thickness);

/* Draws an open polyline through n points (xy: x0, y0, x1, y1, ...; pixel
 * coordinates, fractions kept) on an 8-bit RGB image, antialiased. */
SrStatus sr_cv_polyline_rgb (uint8_t *rgb, size_t stride, int width, int height,
    const double *xy, int n, const uint8_t col[3], int thickness);

/* Resizes a float32 plane bilinearly (cv::resize INTER_LINEAR). */
SrStatus sr_cv_resize_f32 (const float *src, size_t src_stride, int sw, int sh,
    float *dst, size_t dst_stride, int dw, int dh);

/* Number of threads OpenCV uses (cv::setNumThreads); n < 0 keeps it. */
int sr_cv_threads (int n);

#ifdef __cplusplus
}
#endif
#endif
