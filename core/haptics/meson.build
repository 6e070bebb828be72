# haptics/: haptic rendering (proxy, force shading, texture, friction, the
# safety chain), the servo's buffers and log ring, one servo tick; devices/
# holds the device backends behind one interface.
subdir('devices')
sr_haptics_lib = static_library('sr_haptics', files('render.c',
    'servo_tick.c', 'triple_buffer.c', 'log_ring.c'),
  include_directories : core_inc,
  dependencies : [sr_haptic_devices_dep], pic : true)
sr_haptics_dep = declare_dependency(link_with : sr_haptics_lib,
  include_directories : core_inc, dependencies : [sr_haptic_devices_dep])
