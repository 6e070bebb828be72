// common/cvglue.cpp: OpenCV's filters and colour maps behind the C API of
// cvglue.h, every exception turned into an SrStatus (status.h). The image
// file functions are in cvio.cpp, so that the plugin, which never reads or
// writes image files, does not load OpenCV's image codecs (imgcodecs and
// the 140 libraries behind it).
#include "common/cvglue.h"
#include "common/cvguard.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

using sr_cv::guarded;
using sr_cv::wrap;

extern "C" SrStatus
sr_cv_bilateral_f32 (const float *src, size_t src_stride, float *dst,
    size_t dst_stride, int width, int height, int radius, double sigma_range,
    double sigma_space)
{
  if (!src || !dst || width <= 0 || height <= 0 || radius < 0 || src == dst)
    return SR_ERR_ARG;
  return guarded ([&] () -> SrStatus {
    cv::Mat s = wrap (src, width, height, CV_32FC1, src_stride);
    cv::Mat d = wrap (dst, width, height, CV_32FC1, dst_stride);
    if (radius == 0) {
      s.copyTo (d);
      return SR_OK;
    }
    cv::bilateralFilter (s, d, 2 * radius + 1, sigma_range, sigma_space,
        cv::BORDER_REFLECT_101);
    return SR_OK;
  });
}

extern "C" SrStatus
sr_cv_sobel_f32 (const float *src, size_t src_stride, float *gx, float *gy,
    size_t dst_stride, int width, int height, double scale)
{
  if (!src || !gx || !gy || width <= 0 || height <= 0)
    return SR_ERR_ARG;
  return guarded ([&] () -> SrStatus {
    cv::Mat s = wrap (src, width, height, CV_32FC1, src_stride);
    cv::Mat dx = wrap (gx, width, height, CV_32FC1, dst_stride);
    cv::Mat dy = wrap (gy, width, height, CV_32FC1, dst_stride);
    cv::Sobel (s, dx, CV_32F, 1, 0, 3, scale, 0.0, cv::BORDER_REFLECT_101);
    cv::Sobel (s, dy, CV_32F, 0, 1, 3, scale, 0.0, cv::BORDER_REFLECT_101);
    return SR_OK;
  });
}

extern "C" SrStatus
sr_cv_colormap_f32 (const float *src, size_t src_stride, int width, int height,
    float lo, float hi, SrColormap map, const uint8_t nan_rgb[3], uint8_t *rgb,
    size_t rgb_stride, int out_w, int out_h)
{
  static const int maps[] = { cv::COLORMAP_VIRIDIS, cv::COLORMAP_INFERNO,
    cv::COLORMAP_MAGMA, cv::COLORMAP_PLASMA, cv::COLORMAP_TURBO,
    cv::COLORMAP_CIVIDIS };
  // A C caller may pass any int as the map, which need not be a valid value
  // of the C++ enum: read its bits, never load it as an SrColormap.
  int mi;
  static_assert (sizeof mi == sizeof map, "SrColormap is an int");
  std::memcpy (&mi, &map, sizeof mi);
  if (!src || !rgb || width <= 0 || height <= 0 || out_w <= 0 || out_h <= 0 ||
      mi < 0 || (size_t) mi >= sizeof maps / sizeof maps[0])
    return SR_ERR_ARG;
  return guarded ([&] () -> SrStatus {
    cv::Mat s = wrap (src, width, height, CV_32FC1, src_stride);
    // OpenCV's vectorised comparisons do not flag NaN, so mark it by hand.
    cv::Mat nanmask (height, width, CV_8UC1);
    cv::Mat clean (height, width, CV_32FC1);
    for (int y = 0; y < height; y++) {
      const float *in = s.ptr<float> (y);
      float *c = clean.ptr<float> (y);
      uint8_t *m = nanmask.ptr<uint8_t> (y);
      for (int x = 0; x < width; x++) {
        bool bad = !std::isfinite (in[x]);
        m[x] = bad ? 255 : 0;
        c[x] = bad ? lo : in[x];
      }
    }
    cv::Mat resized, nanr;
    if (out_w != width || out_h != height) {
      cv::resize (clean, resized, cv::Size (out_w, out_h), 0, 0, cv::INTER_LINEAR);
      cv::resize (nanmask, nanr, cv::Size (out_w, out_h), 0, 0, cv::INTER_NEAREST);
    } else {
      resized = clean;
      nanr = nanmask;
    }
    double span = (double) hi - (double) lo;
    double a = span > 0 ? 255.0 / span : 0.0;
    cv::Mat u8;
    resized.convertTo (u8, CV_8UC1, a, -a * lo);   // saturating
    cv::Mat bgr;
    cv::applyColorMap (u8, bgr, maps[mi]);
    cv::Mat out = wrap (rgb, out_w, out_h, CV_8UC3, rgb_stride);
    cv::cvtColor (bgr, out, cv::COLOR_BGR2RGB);
    if (nan_rgb)
      out.setTo (cv::Scalar (nan_rgb[0], nan_rgb[1], nan_rgb[2]), nanr);
    return SR_OK;
  });
}

extern "C" SrStatus
sr_cv_blend_rgb (uint8_t *dst, size_t dst_stride, const uint8_t *src,
    size_t src_stride, int width, int height, double alpha)
{
  if (!dst || !src || width <= 0 || height <= 0)
    return SR_ERR_ARG;
  return guarded ([&] () -> SrStatus {
    cv::Mat d = wrap (dst, width, height, CV_8UC3, dst_stride);
    cv::Mat s = wrap (src, width, height, CV_8UC3, src_stride);
    cv::addWeighted (s, alpha, d, 1.0 - alpha, 0.0, d);
    return SR_OK;
  });
}

extern "C" SrStatus
sr_cv_text_rgb (uint8_t *rgb, size_t stride, int width, int height, int x,
    int y, const char *text, double font_scale, const uint8_t col[3],
    int *text_w, int *text_h)
{
  if (!rgb || !text || width <= 0 || height <= 0)
    return SR_ERR_ARG;
  return guarded ([&] () -> SrStatus {
    cv::Mat m = wrap (rgb, width, height, CV_8UC3, stride);
    int thick = font_scale >= 1.0 ? 2 : 1;
    int base = 0;
    cv::Size sz = cv::getTextSize (text, cv::FONT_HERSHEY_SIMPLEX, font_scale, thick, &base);
    if (text_w)
      *text_w = sz.width;
    if (text_h)
      *text_h = sz.height + base;
    cv::putText (m, text, cv::Point (x, y), cv::FONT_HERSHEY_SIMPLEX, font_scale,
        cv::Scalar (0, 0, 0), thick + 2, cv::LINE_AA);
    cv::putText (m, text, cv::Point (x, y), cv::FONT_HERSHEY_SIMPLEX, font_scale,
        cv::Scalar (col[0], col[1], col[2]), thick, cv::LINE_AA);
    return SR_OK;
  });
}

extern "C" SrStatus
sr_cv_text_size (const char *text, double font_scale, int *text_w, int *text_h)
{
  if (!text || !text_w || !text_h)
    return SR_ERR_ARG;
  return guarded ([&] () -> SrStatus {
    int thick = font_scale >= 1.0 ? 2 : 1;
    int base = 0;
    cv::Size sz = cv::getTextSize (text, cv::FONT_HERSHEY_SIMPLEX, font_scale, thick, &base);
    *text_w = sz.width;
    *text_h = sz.height + base;
    return SR_OK;
  });
}

extern "C" SrStatus
sr_cv_rect_rgb (uint8_t *rgb, size_t stride, int width, int height, int x,
    int y, int w, int h, const uint8_t col[3], int thickness)
{
  if (!rgb || width <= 0 || height <= 0)
    return SR_ERR_ARG;
  return guarded ([&] () -> SrStatus {
    cv::Mat m = wrap (rgb, width, height, CV_8UC3, stride);
    cv::rectangle (m, cv::Rect (x, y, w, h), cv::Scalar (col[0], col[1], col[2]),
        thickness, cv::LINE_8);
    return SR_OK;
  });
}

extern "C" SrStatus
sr_cv_polyline_rgb (uint8_t *rgb, size_t stride, int width, int height,
    const double *xy, int n, const uint8_t col[3], int thickness)
{
  if (!rgb || !xy || n < 1 || width <= 0 || height <= 0 || thickness < 1)
    return SR_ERR_ARG;
  return guarded ([&] () -> SrStatus {
    cv::Mat m = wrap (rgb, width, height, CV_8UC3, stride);
    const int shift = 4;        // 1/16 pixel
    std::vector<cv::Point> pts (n);
    for (int i = 0; i < n; i++)
      pts[i] = cv::Point ((int) std::lround (xy[2 * i] * (1 << shift)),
          (int) std::lround (xy[2 * i + 1] * (1 << shift)));
    if (n == 1)
      cv::circle (m, pts[0], (thickness + 1) << shift,
          cv::Scalar (col[0], col[1], col[2]), -1, cv::LINE_AA, shift);
    else
      cv::polylines (m, pts, false, cv::Scalar (col[0], col[1], col[2]),
          thickness, cv::LINE_AA, shift);
    return SR_OK;
  });
}

extern "C" SrStatus
sr_cv_resize_f32 (const float *src, size_t src_stride, int sw, int sh,
    float *dst, size_t dst_stride, int dw, int dh)
{
  if (!src || !dst || sw <= 0 || sh <= 0 || dw <= 0 || dh <= 0)
    return SR_ERR_ARG;
  return guarded ([&] () -> SrStatus {
    cv::Mat s = wrap (src, sw, sh, CV_32FC1, src_stride);
    cv::Mat d = wrap (dst, dw, dh, CV_32FC1, dst_stride);
    cv::resize (s, d, cv::Size (dw, dh), 0, 0, cv::INTER_LINEAR);
    return SR_OK;
  });
}

extern "C" int
sr_cv_threads (int n)
{
  if (n >= 0)
    cv::setNumThreads (n);
  return cv::getNumThreads ();
}
