# core/: the numerics, no GStreamer. One static library per step of the
# method, so a test links only what it checks; skinrough_core_dep bundles all.
core_inc = include_directories('.')
core_libs = []

# OpenCV reached through one C++ file with a C API.
sr_cv_lib = static_library('sr_cv', 'cvglue.cpp',
  dependencies : [opencv_dep], pic : true)
core_libs += sr_cv_lib

# --- module blocks (each step adds its own library here) -------------------
# Bilateral filter in SIMD lanes (AVX-512 / AVX2 / generic, chosen at run
# time), float sums; docs/bilateral-simd.md.
sr_bilateral_simd_lib = static_library('sr_bilateral_simd',
  files('bilateral_simd.c'), dependencies : [thread_dep, m_dep], pic : true,
  c_args : ['-ffp-contract=fast'],
  override_options : ['optimization=3'])
sr_bilateral_simd_dep = declare_dependency(link_with : sr_bilateral_simd_lib,
  include_directories : core_inc, dependencies : [thread_dep, m_dep])
core_libs += sr_bilateral_simd_lib
# Pre-processing (eqs. 1-11): grey conversion + contrast stretch, bilateral
# filter, Sobel gradients.
# gcc's -O2 cost model leaves the stencil and scan loops scalar; the
# dynamic one vectorises them (Sobel 2.5x faster, see docs/preprocessing.md).
sr_pre_cargs = cc.get_supported_arguments(['-fvect-cost-model=dynamic'])
sr_pre_lib = static_library('sr_pre', files('stretch.c', 'bilateral.c', 'sobel.c'),
  c_args : sr_pre_cargs, link_with : [sr_cv_lib, sr_bilateral_simd_lib],
  dependencies : [thread_dep, m_dep], pic : true)
sr_pre_dep = declare_dependency(
  link_with : [sr_pre_lib, sr_bilateral_simd_lib, sr_cv_lib],
  include_directories : core_inc, dependencies : [opencv_dep, thread_dep, m_dep])
core_libs += sr_pre_lib
# Synthetic skin with ground truth (furrows, pores, form, lesions; render).
sr_synth_lib = static_library('sr_synth', files('synth.c'),
  dependencies : [m_dep], pic : true)
sr_synth_dep = declare_dependency(link_with : sr_synth_lib,
  include_directories : core_inc, dependencies : [m_dep])
core_libs += sr_synth_lib
# Roughness (eqs. 17-19): angle-deficit curvature, cotangent Laplacian,
# statistics (ROI, ISO 25178 after form removal); annotated frame drawing.
# -O3, no errno from sqrt and no FP traps (nothing here uses them) let GCC
# vectorise the per-row loops (tools/bench-rough measures the effect).
sr_rough_lib = static_library('sr_rough', files('curvature.c', 'roughness.c',
  'surfstats.c', 'surface.c'), dependencies : [m_dep], pic : true,
  c_args : ['-fno-math-errno', '-fno-trapping-math'],
  override_options : ['optimization=3'])
sr_rough_dep = declare_dependency(link_with : sr_rough_lib,
  include_directories : core_inc, dependencies : [m_dep])
core_libs += sr_rough_lib
sr_annotate_lib = static_library('sr_annotate', files('annotate.c'),
  link_with : [sr_cv_lib], dependencies : [m_dep], pic : true)
sr_annotate_dep = declare_dependency(link_with : [sr_annotate_lib, sr_cv_lib],
  include_directories : core_inc, dependencies : [opencv_dep, m_dep])
core_libs += sr_annotate_lib
# sfg: surface from gradients (dgp.c: local shaping + global blending;
# fc.c, poisson.c: the baseline integrators). Owner: sfg.
sr_sfg_lib = static_library('sr_sfg', files('dgp.c', 'fc.c', 'poisson.c',
    'sfg_baselines.c', 'sr_fftw_lock.c'),
  dependencies : [cholmod_dep, fftw_dep, fftw_threads_dep, thread_dep, m_dep],
  pic : true)
sr_sfg_dep = declare_dependency(link_with : sr_sfg_lib,
  include_directories : core_inc,
  dependencies : [cholmod_dep, fftw_dep, fftw_threads_dep, thread_dep, m_dep])
core_libs += sr_sfg_lib

# io: file formats (npy, ply, obj; atomic writes) and the triangle mesh;
# meshcmp: nearest-triangle search (BVH), Hausdorff distances, ICP. Owner: io.
sr_io_sources = files('fileio.c', 'npy.c', 'mesh.c', 'ply.c', 'obj.c')
sr_io_lib = static_library('sr_io', sr_io_sources, dependencies : [m_dep],
  pic : true)
sr_io_dep = declare_dependency(link_with : sr_io_lib,
  include_directories : core_inc, dependencies : [m_dep])
core_libs += sr_io_lib
sr_meshcmp_lib = static_library('sr_meshcmp', files('bvh.c', 'hausdorff.c',
    'icp.c'), link_with : [sr_io_lib], dependencies : [m_dep], pic : true)
sr_meshcmp_dep = declare_dependency(link_with : [sr_meshcmp_lib, sr_io_lib],
  include_directories : core_inc, dependencies : [m_dep])
core_libs += sr_meshcmp_lib
# haptics: rendering model (proxy, force shading, texture, friction, safety
# chain), device interface (sim, raw-HID protocol over hidapi), GPIO
# footswitch and vibro line (libgpiod v1), servo-side buffers. Owner: haptic.
sr_haptics_lib = static_library('sr_haptics', files('haptics.c',
    'haptic_device.c', 'hid_protocol.c', 'gpio.c', 'triple_buffer.c',
    'log_ring.c', 'haptic_servo.c'),
  dependencies : [hidapi_dep, gpiod_dep, thread_dep, m_dep], pic : true)
sr_haptics_dep = declare_dependency(link_with : sr_haptics_lib,
  include_directories : core_inc,
  dependencies : [hidapi_dep, gpiod_dep, thread_dep, m_dep])
core_libs += sr_haptics_lib
#@MODULES@

skinrough_core_dep = declare_dependency(
  include_directories : core_inc,
  link_with : core_libs,
  dependencies : [opencv_dep, cholmod_dep, openblas_dep, fftw_dep, fftwf_dep,
                  fftw_threads_dep, gpiod_dep, hidapi_dep, thread_dep, m_dep])
