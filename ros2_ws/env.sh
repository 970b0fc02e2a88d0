# Source this file (bash or zsh): `source ros2_ws/env.sh`.
# It gives a shell where the flexgait packages import, the node executables (`plant`,
# `spinal_cord`, `supraspinal`) and the `flexgait` command are on PATH, and DDS stays on loopback.
# Run ros2_ws/setup.sh first.
if [ -n "${BASH_SOURCE[0]:-}" ]; then _fg_ws="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"; else _fg_ws="$(cd "$(dirname "$0")" && pwd)"; fi
if [ ! -f "$_fg_ws/install/setup.sh" ]; then
  echo "flexgait: ros2_ws/install is missing; run ros2_ws/setup.sh first" >&2
  unset _fg_ws
  return 1 2>/dev/null || exit 1
fi
# colcon's and ament's setup scripts read unset variables: sourced from a `set -u` shell (a
# strict script, ros2_ws/setup.sh itself) they would abort it, so nounset is off while they run
case $- in *u*) _fg_nounset=1; set +u ;; *) _fg_nounset= ;; esac
export FLEXGAIT_WS="$_fg_ws"
export FLEXGAIT_ROOT="$(cd "$_fg_ws/.." && pwd)"
# the venv (ROS wheels and every pinned tool) is the underlay; install/setup.sh chains it
. "$_fg_ws/venv/local_setup.sh"
COLCON_CURRENT_PREFIX="$_fg_ws/install" . "$_fg_ws/install/setup.sh"
export VIRTUAL_ENV="$_fg_ws/venv"
# console scripts live in install/<pkg>/lib/<pkg> (the `ros2 run` layout); put them on PATH too
for _fg_d in "$_fg_ws"/install/*/lib/flexgait_*; do
  [ -d "$_fg_d" ] && case ":$PATH:" in *":$_fg_d:"*) ;; *) PATH="$_fg_d:$PATH";; esac
done
export PATH
export COLCON_DEFAULTS_FILE="$_fg_ws/colcon_defaults.yaml"
export COLCON_LOG_PATH="$_fg_ws/log"
# DDS on loopback only, in every process of the project (tests set their own ROS_DOMAIN_ID)
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export RMW_IMPLEMENTATION=rmw_fastrtps_cpp
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-42}"
# compiled model kernels (numba) cache next to the sources
export FLEXGAIT_NUMBA_CACHE="${FLEXGAIT_NUMBA_CACHE:-$_fg_ws/.numba_cache}"
export MUJOCO_GL="${MUJOCO_GL:-egl}"
[ -n "$_fg_nounset" ] && set -u
unset _fg_ws _fg_d _fg_nounset
