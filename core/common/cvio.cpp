// common/cvio.cpp: image files through OpenCV's imgcodecs (the C API is in
// cvglue.h). Its own library, sr_cvio, which the tools and the tests that
// read or write images link; the plugin does not.
#include "common/cvglue.h"
#include "common/cvguard.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <cstring>

using sr_cv::guarded;
using sr_cv::wrap;

extern "C" SrStatus
sr_cv_imread (const char *path, int channels, uint8_t **pixels, int *width,
    int *height, SrError *err)
{
  if (!path || !pixels || !width || !height || (channels != 1 && channels != 3)) {
    return sr_error_set (err, SR_ERR_ARG, "image '%s': invalid arguments",
        path ? path : "(null)");
  }
  *pixels = nullptr;
  return guarded ([&] () -> SrStatus {
    cv::Mat m = cv::imread (path, channels == 1 ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    if (m.empty ()) {
      return sr_error_set (err, SR_ERR_IO, "cannot read image '%s' (missing, "
          "unreadable or not an image)", path);
    }
    if (channels == 3)
      cv::cvtColor (m, m, cv::COLOR_BGR2RGB);
    size_t row = (size_t) m.cols * channels;
    uint8_t *out = static_cast<uint8_t *> (std::malloc (row * m.rows));
    if (!out) {
      return sr_error_set (err, SR_ERR_NOMEM, "image '%s': out of memory "
          "for %dx%d pixels", path, m.cols, m.rows);
    }
    for (int y = 0; y < m.rows; y++)
      std::memcpy (out + row * y, m.ptr (y), row);
    *pixels = out;
    *width = m.cols;
    *height = m.rows;
    return SR_OK;
  }, err, path);
}

extern "C" SrStatus
sr_cv_imread_raw (const char *path, void **pixels, int *width, int *height,
    int *channels, int *bits, SrError *err)
{
  if (!path || !pixels || !width || !height || !channels || !bits)
    return sr_error_set (err, SR_ERR_ARG, "image '%s': invalid arguments",
        path ? path : "(null)");
  *pixels = nullptr;
  return guarded ([&] () -> SrStatus {
    cv::Mat m = cv::imread (path, cv::IMREAD_UNCHANGED);
    if (m.empty ())
      return sr_error_set (err, SR_ERR_IO, "cannot read image '%s' (missing, "
          "unreadable or not an image)", path);
    int depth = m.depth (), ch = m.channels ();
    if ((depth != CV_8U && depth != CV_16U) || ch < 1 || ch > 4 || ch == 2)
      return sr_error_set (err, SR_ERR_UNSUPPORTED, "'%s' has %d channel(s) "
          "of %s samples; 8- and 16-bit grey, RGB and RGBA images are read",
          path, ch, depth == CV_32F ? "32-bit float" : depth == CV_64F ?
          "64-bit float" : depth == CV_8S || depth == CV_16S ? "signed" :
          "32-bit integer");
    size_t row = (size_t) m.cols * m.elemSize ();
    uint8_t *out = static_cast<uint8_t *> (std::malloc (row * m.rows));
    if (!out)
      return sr_error_set (err, SR_ERR_NOMEM, "image '%s': out of memory",
          path);
    for (int y = 0; y < m.rows; y++)
      std::memcpy (out + row * y, m.ptr (y), row);
    *pixels = out;
    *width = m.cols;
    *height = m.rows;
    *channels = ch;
    *bits = depth == CV_8U ? 8 : 16;
    return SR_OK;
  }, err, path);
}

extern "C" SrStatus
sr_cv_imwrite (const char *path, const uint8_t *pixels, size_t stride,
    int width, int height, int channels, SrError *err)
{
  if (!path || !pixels || width <= 0 || height <= 0 || (channels != 1 && channels != 3)) {
    return sr_error_set (err, SR_ERR_ARG, "image '%s': invalid arguments",
        path ? path : "(null)");
  }
  return guarded ([&] () -> SrStatus {
    cv::Mat m = wrap (pixels, width, height, channels == 1 ? CV_8UC1 : CV_8UC3, stride);
    cv::Mat bgr;
    if (channels == 3)
      cv::cvtColor (m, bgr, cv::COLOR_RGB2BGR);
    else
      bgr = m;
    if (!cv::imwrite (path, bgr)) {
      return sr_error_set (err, SR_ERR_IO, "cannot write image '%s'", path);
    }
    return SR_OK;
  }, err, path);
}
