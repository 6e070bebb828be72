// common/cvguard.hpp: what the two C++ files over OpenCV (cvglue.cpp,
// cvio.cpp) share: exceptions to SrStatus, caller memory as a cv::Mat.
#ifndef SR_CVGUARD_HPP
#define SR_CVGUARD_HPP

#include "common/status.h"

#include <opencv2/core.hpp>

namespace sr_cv {

// Runs f (which returns an SrStatus) and turns any exception into a
// status: OpenCV's allocation failure is SR_ERR_NOMEM, any other failure
// inside the library SR_ERR_NUMERIC. With err, the sentence names the
// image file (path) and says what OpenCV said.
template <class F>
inline SrStatus guarded (F f, SrError *err = nullptr, const char *path = nullptr)
{
  try {
    return f ();
  } catch (const cv::Exception &e) {
    return sr_error_set (err, e.code == cv::Error::StsNoMem ? SR_ERR_NOMEM
        : SR_ERR_NUMERIC, "image '%s': %s", path ? path : "", e.what ());
  } catch (...) {
    return sr_error_set (err, SR_ERR_NUMERIC, "image '%s': OpenCV failed",
        path ? path : "");
  }
}

// Wraps caller memory without copying; OpenCV never owns it.
inline cv::Mat wrap (const void *p, int w, int h, int type, size_t stride)
{
  return cv::Mat (h, w, type, const_cast<void *> (p), stride);
}

}  // namespace sr_cv

#endif
