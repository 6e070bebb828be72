# haptics/devices/: the device interface with its sim and hid backends, the
# raw-HID report protocol over hidapi, the GPIO footswitch and vibro line
# over libgpiod v1. hidapi and libgpiod are optional (meson_options.txt):
# a backend that was not built says so when it is opened.
sr_haptic_devices_sources = files('device.c', 'hid_protocol.c', 'gpio.c')
sr_haptic_devices_lib = static_library('sr_haptic_devices',
  sr_haptic_devices_sources,
  include_directories : core_inc,
  dependencies : [sr_common_dep, hidapi_dep, gpiod_dep], pic : true)
sr_haptic_devices_dep = declare_dependency(link_with : sr_haptic_devices_lib,
  include_directories : core_inc,
  dependencies : [sr_common_dep, hidapi_dep, gpiod_dep])
