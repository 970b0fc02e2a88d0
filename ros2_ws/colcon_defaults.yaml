# colcon defaults for flexgait; ros2_ws/setup.sh and ros2_ws/env.sh point COLCON_DEFAULTS_FILE here.
# Paths are relative to the repository root, where colcon is run.
build:
  base-paths: [src]
  build-base: ros2_ws/build
  install-base: ros2_ws/install
  symlink-install: true
  event-handlers: [console_cohesion-, summary+, status-, desktop_notification-, terminal_title-]
test:
  base-paths: [src]
  build-base: ros2_ws/build
  install-base: ros2_ws/install
list:
  base-paths: [src]
graph:
  base-paths: [src]
info:
  base-paths: [src]
