# core/: the numerics, no GStreamer. One static library per step of the
# method, so a test links only what it checks; skinrough_core_dep bundles all.
core_inc = include_directories('.')
core_libs = []

# OpenCV reached through one C++ file with a C API.
sr_cv_lib = static_library('sr_cv', 'cvglue.cpp',
  dependencies : [opencv_dep], pic : true)
core_libs += sr_cv_lib

# --- module blocks (each step adds its own library here) -------------------
#@MODULES@

skinrough_core_dep = declare_dependency(
  include_directories : core_inc,
  link_with : core_libs,
  dependencies : [opencv_dep, cholmod_dep, openblas_dep, fftw_dep, fftwf_dep,
                  fftw_threads_dep, gpiod_dep, hidapi_dep, thread_dep, m_dep])
