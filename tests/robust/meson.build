# tests/robust/: odd and hostile input, renegotiation, state changes and
# threads, haptic faults, tool failures, the fuzz targets for caps and HID
# reports, and the short soak. Owner: robust. See docs/reliability.md.
element_tests += [['test_robust_elements', files('test_robust_elements.c'), []]]

# Fuzz targets in tests/fuzz/ (the driver of tests/io/meson.build): short
# deterministic runs in the suite 'fuzz'.
robust_fuzz_dir = meson.project_source_root() / 'tests' / 'fuzz'
fuzz_caps_driver = executable('fuzz_caps_driver',
  [files('../fuzz/fuzz_caps.c'), files('../fuzz/driver.c')],
  dependencies : [gst_dep, gstvideo_dep, gstcheck_dep, plugin_common_dep])
test('fuzz_caps_short', fuzz_caps_driver,
  args : [robust_fuzz_dir / 'corpus' / 'caps', '10000', '1'],
  env : test_env, timeout : 600, suite : 'fuzz', depends : [gstskinrough])
fuzz_hid_driver = executable('fuzz_hid_driver',
  [files('../fuzz/fuzz_hid.c'), files('../fuzz/driver.c')],
  dependencies : [sr_haptics_dep])
test('fuzz_hid_short', fuzz_hid_driver,
  args : [robust_fuzz_dir / 'corpus' / 'hid', '20000', '1'],
  env : test_env, timeout : 300, suite : 'fuzz')

# -Dfuzzing=true with clang: libFuzzer binaries. fuzz_caps has the plugin
# compiled in (registered statically), so the element glue is instrumented.
if get_option('fuzzing')
  robust_fuzz_flags = ['-fsanitize=fuzzer,address,undefined',
    '-fno-sanitize-recover=undefined', '-fno-omit-frame-pointer', '-g']
  executable('fuzz_caps',
    [files('../fuzz/fuzz_caps.c')] + plugin_sources + plugin_common_sources,
    c_args : robust_fuzz_flags + plugin_c_args + ['-DSR_FUZZ_STATIC_PLUGIN',
      '-DGST_PLUGIN_BUILD_STATIC'],
    link_args : robust_fuzz_flags,
    include_directories : include_directories('../../gst-plugins'),
    dependencies : [gst_dep, gstbase_dep, gstvideo_dep, gstcheck_dep,
      skinrough_core_dep])
  executable('fuzz_hid',
    files('../fuzz/fuzz_hid.c', '../../core/hid_protocol.c',
      '../../core/haptic_device.c', '../../core/haptics.c'),
    c_args : robust_fuzz_flags, link_args : robust_fuzz_flags,
    include_directories : core_inc,
    dependencies : [hidapi_dep, thread_dep, m_dep])
endif
element_tests += [['test_robust_pipeline', files('test_robust_pipeline.c'),
  [gstapp_dep]]]
core_tests += [['test_robust_haptic', files('test_robust_haptic.c'), [sr_haptics_dep]]]
script_tests += [['tools_badinput', files('tools_badinput.sh'),
  [skinrough_tool, skincompare, skineval_helper]]]
# the short soak: 500 frames; a leak of one 65x49 surface (37 KiB) a frame
# would be about 37000 KiB per 1000 frames
test('soak_short', skinsoak,
  args : ['--frames', '500', '--every', '25', '--max-slope', '3000', '--quiet'],
  env : test_env, timeout : 600, suite : 'scripts', depends : [gstskinrough])
