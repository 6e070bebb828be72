# sfg/: surface from gradients. dgp.c: local shaping and global blending
# (Xie et al. 2014); frankot_chellappa.c and poisson_dct.c: the study's
# baseline integrators; baselines.c what those two share.
sr_sfg_lib = static_library('sr_sfg', files('dgp.c', 'frankot_chellappa.c',
    'poisson_dct.c', 'baselines.c'),
  include_directories : core_inc,
  dependencies : [sr_common_dep, cholmod_dep, fftw_dep, fftw_threads_dep],
  pic : true)
sr_sfg_dep = declare_dependency(link_with : sr_sfg_lib,
  include_directories : core_inc,
  dependencies : [sr_common_dep, cholmod_dep, fftw_dep, fftw_threads_dep])
