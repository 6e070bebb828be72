# tools/: command-line programs. Each adds its executable here.
bench_rough = executable('bench-rough', 'bench-rough.c',
  dependencies : [sr_rough_dep, sr_annotate_dep, m_dep])
skincompare = executable('skincompare', 'skincompare.c',
  dependencies : [sr_meshcmp_dep, sr_rough_dep, m_dep], install : true)
# skinsynth and skinrough share a few helpers (JSON, parsing, atomic PNG).
sr_toolio_lib = static_library('sr_toolio', 'toolio.c',
  link_with : [sr_cv_lib], include_directories : core_inc,
  dependencies : [glib_dep, opencv_dep, m_dep])
sr_toolio_dep = declare_dependency(link_with : [sr_toolio_lib, sr_cv_lib],
  include_directories : [core_inc, include_directories('.')],
  dependencies : [glib_dep, opencv_dep, m_dep])
skinsynth = executable('skinsynth', 'skinsynth.c',
  dependencies : [sr_toolio_dep, sr_synth_dep, sr_rough_dep, sr_io_dep],
  install : true)
bench_pre_deps = [sr_pre_dep, m_dep]
bench_pre_args = ['-DSR_PLUGIN_DIR="@0@"'.format(plugin_dir)]
if gstcheck_dep.found()
  bench_pre_deps += [gst_dep, gstcheck_dep]
  bench_pre_args += ['-DSR_HAVE_GSTCHECK']
endif
bench_pre = executable('bench-pre', 'bench-pre.c',
  dependencies : bench_pre_deps, c_args : bench_pre_args)
gstapp_dep = dependency('gstreamer-app-1.0', version : gst_req)
skinrough_tool = executable('skinrough', 'skinrough.c',
  c_args : ['-DSR_BUILD_TOOLS_DIR="@0@"'.format(meson.current_build_dir()),
            '-DSR_BUILD_PLUGIN_DIR="@0@"'.format(plugin_dir)],
  include_directories : include_directories('../gst-plugins'),
  dependencies : [sr_toolio_dep, sr_io_dep, gst_dep, gstvideo_dep, gstapp_dep],
  install : true)
bench_sfg = executable('bench-sfg', 'bench-sfg.c',
  dependencies : [sr_sfg_dep, openblas_dep, m_dep])
# haptics: the HID firmware check and the servo timing benchmark. Owner: haptic.
skinhidtest = executable('skinhidtest', 'hidtest.c',
  dependencies : [sr_haptics_dep], install : true)
skinhapticbench = executable('skinhapticbench', 'hapticbench.c',
  c_args : ['-DSR_BUILD_PLUGIN_DIR="@0@"'.format(plugin_dir)],
  dependencies : [gst_dep])
skinlaunch = executable('skinlaunch', 'skinlaunch.c',
  c_args : ['-DSR_BUILD_TOOLS_DIR="@0@"'.format(meson.current_build_dir()),
            '-DSR_BUILD_PLUGIN_DIR="@0@"'.format(plugin_dir)],
  dependencies : [gst_dep, sr_toolio_dep], install : true)
# the whole chain in a pipeline, and the one-command benchmark. Owner: bench.
bench_chain = executable('bench-chain', 'bench-chain.c',
  c_args : ['-DSR_PLUGIN_DIR="@0@"'.format(plugin_dir)],
  dependencies : [gst_dep, gstapp_dep, sr_pre_dep, m_dep])
configure_file(input : 'skinbench.py', output : 'skinbench',
  configuration : {'SR_TOOLS_DIR' : meson.current_build_dir()})
# the study's experiments on the synthetic set, one command. Owner: eval.
skineval_helper = executable('skineval-helper', 'skineval-helper.c',
  dependencies : [sr_sfg_dep, sr_rough_dep, sr_io_dep, glib_dep, m_dep])
skineval_plot = executable('skineval-plot', 'skineval-plot.c',
  dependencies : [sr_toolio_dep, sr_io_dep])
configure_file(input : 'skineval.py', output : 'skineval',
  configuration : {'SR_TOOLS_DIR' : meson.current_build_dir()})
# soak: 10,000 frames through the chain, RSS slope and frame counts. Owner:
# robust (docs/reliability.md).
skinsoak = executable('skinsoak', 'soak.c',
  c_args : ['-DSR_BUILD_PLUGIN_DIR="@0@"'.format(plugin_dir)],
  dependencies : [gst_dep])
# the SIMD bilateral filter against cv::bilateralFilter. Owner: simd.
bench_bilateral = executable('bench-bilateral', 'bench-bilateral.c',
  dependencies : [sr_bilateral_simd_dep, sr_pre_dep, m_dep])
#@TOOLS@
