# common/: what every stage shares: the status and error type, grid helpers
# (reflect-101, the non-finite scan), the FFTW planner lock, and the one C++
# file that reaches OpenCV.
sr_common_lib = static_library('sr_common',
  files('status.c', 'grid.c', 'fftw_lock.c', 'cvglue.cpp'),
  include_directories : [core_inc, config_inc],
  dependencies : [opencv_dep, fftw_dep, thread_dep, m_dep], pic : true)
sr_common_dep = declare_dependency(link_with : sr_common_lib,
  include_directories : [core_inc, config_inc],
  dependencies : [opencv_dep, fftw_dep, thread_dep, m_dep])
sr_cv_lib = sr_common_lib
# Sources for the fuzz binaries, which compile the code under test in.
sr_common_c_sources = files('status.c', 'grid.c')
