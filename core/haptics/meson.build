# haptics/: haptic rendering (proxy, force shading, texture, friction, the
# safety chain), one servo tick, and the servo runtime (servo.c: the
# real-time loop, the device I/O thread, the surface hand-over, statistics
# and the log) with its buffers; devices/ holds the device backends behind
# one interface.
subdir('devices')
sr_haptics_lib = static_library('sr_haptics', files('render.c',
    'servo_tick.c', 'servo.c', 'triple_buffer.c', 'log_ring.c'),
  include_directories : core_inc,
  dependencies : [sr_haptic_devices_dep, thread_dep, m_dep], pic : true)
sr_haptics_dep = declare_dependency(link_with : sr_haptics_lib,
  include_directories : core_inc,
  dependencies : [sr_haptic_devices_dep, thread_dep, m_dep])
