# tests/robust/: odd and hostile input, renegotiation, state changes and
# threads, haptic faults, tool failures, and the short soak (the fuzz
# targets are in tests/fuzz/). See docs/reliability.md.
element_tests += [['test_robust_elements', files('test_robust_elements.c'), []]]

element_tests += [['test_robust_pipeline', files('test_robust_pipeline.c'),
  [gstapp_dep]]]
core_tests += [['test_robust_haptic', files('test_robust_haptic.c'), [sr_haptics_dep]]]
script_tests += [['tools_badinput', files('tools_badinput.sh'),
  [skinrough_tool, skincompare, skineval_helper]]]
# the short soak: 3000 frames (about 1.5 s); a leak of one 65x49 surface
# (37 KiB) a frame would be about 37000 KiB per 1000 frames. With 500
# frames the slope over the second half (the allocator's arenas still
# settling) ranged from -170 to 3675 KiB per 1000 frames between runs of the
# same build; with 3000 it stays within -220 .. +10.
test('soak_short', skinsoak,
  args : ['--frames', '3000', '--every', '50', '--max-slope', '3000', '--quiet'],
  env : test_env, timeout : 600, suite : 'scripts', depends : [gstskinrough])
