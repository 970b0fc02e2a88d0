#!/bin/bash
# Leave-one-out ablation of the fidelity changes (docs/FIDELITY.md): copy the sources, revert one
# change in the copy's model, delay or planner file, then walk the reference vector 20 s and the
# 98 original basis gaits 20 s each. Run from a shell with ros2_ws/env.sh sourced.
#   bench/fidelity_ablation.sh all|contact_mujoco|tick_1ms|spindle_group|stance_trunk_body|push_com
set -e
name=$1; root=$(cd "$(dirname "$0")/.." && pwd); src=$root/src; dst=${TMPDIR:-/tmp}/flexgait-ablation/$name
rm -rf $dst; mkdir -p $dst; cp -r $src $dst/src
S=$dst/src/flexgait_sim/flexgait_sim; Y=$S/models/human_3d.yaml; PW=$S/config/pathways.yaml
PL=$dst/src/flexgait_supraspinal/flexgait_supraspinal/config/planner_reference.yaml
case $name in
  all) ;;
  contact_mujoco) sed -i 's/^  model: simscape/  model: mujoco/' $Y ;;
  tick_1ms) python3 - "$Y" "$PW" "$PL" <<'PY'
import re, sys
y, pw, pl = sys.argv[1:]
s = open(y).read(); s = re.sub(r"^  timestep_s: [0-9.e-]+", "  timestep_s: 0.001", s, flags=re.M); open(y, "w").write(s)
s = open(pw).read()
s = re.sub(r"^tick_s: [0-9.e-]+", "tick_s: 0.001", s, flags=re.M)
s = re.sub(r"^    delay_s: 0\.0005$", "    delay_s: 0.001", s, flags=re.M)
s = s.replace("{hip: 0.002, knee: 0.0045, ankle: 0.0095}", "{hip: 0.002, knee: 0.004, ankle: 0.009}")
s = re.sub(r"_delay_s: 0\.0005$", "_delay_s: 0.001", s, flags=re.M)
s = s.replace("trunk_roll: 0.0175", "trunk_roll: 0.018").replace("trunk_roll_rate: 0.0025", "trunk_roll_rate: 0.003")
open(pw, "w").write(s)
s = open(pl).read(); s = re.sub(r"^  planner_period_s: [0-9.e-]+", "  planner_period_s: 0.001", s, flags=re.M); open(pl, "w").write(s)
PY
  ;;
  spindle_group) sed -i '/^    spindle_delay_s:/d; /^    joint_delay_s:/d' $PW ;;
  stance_trunk_body) sed -i 's/^    com_m: \[0.0, 0.0, 0.0\]/    com_m: [0.0, 0.0, -0.05]/' $Y ;;
  push_com) sed -i 's/^    applied_at: trunk_reference/    applied_at: trunk_com/' $Y ;;
  *) echo "unknown variant $name"; exit 2 ;;
esac
export PYTHONPATH=$dst/src/flexgait_sim:$dst/src/flexgait_spinal:$dst/src/flexgait_supraspinal:$dst/src/flexgait_bringup:$PYTHONPATH
export FLEXGAIT_NUMBA_CACHE=$dst/.numba_cache
ref=$(python - <<'PY'
from flexgait_bringup.inprocess import InProcessRunner
from flexgait_bringup.parameter_set import ParameterSet
s = InProcessRunner(ParameterSet.reference()).run(20.0).summary()
print(f"reference: {'falls at %.2f s' % s['fall_time_s'] if s['fell'] else 'walks 20 s'}, "
      f"{s['cadence_steps_per_min']:.1f} steps/min, {s['step_length_m']:.3f} m, {s['speed_m_s']:.2f} m/s")
PY
)
tr=$(flexgait experiment transfer --library original --duration 20 --out $dst/out 2>&1 | tail -1)
echo "$name | $ref | $tr"
