#!/bin/bash
# Leave-one-out ablation of the fidelity changes (docs/FIDELITY.md): copy the sources, revert one
# change in the copy's model, delay or planner file, then walk the reference vector 20 s and the
# 98 original basis gaits 20 s each. Run from a shell with ros2_ws/env.sh sourced.
#   bench/fidelity_ablation.sh all|contact_mujoco|tick_1ms|tick_0.25ms|tick_0.125ms|spindle_group|trunk_com_described|trunk_roll_rigid|push_com
# (tick_0.25ms, tick_0.125ms: not a reverted change but a convergence check, every loop's total
# delay kept, the one-tick links at the finer tick: how far is the 0.5 ms tick from the continuous model?)
# Sensitivity probes, not model changes (the calibration rule forbids tuning the original's parameters;
# these locate the gap): probe_propulsion_xF (a_x times F in the stance inverse model), probe_swing_torque_xF
# (the swing inverse dynamics' torques times F), probe_contact_damping_xF, probe_kv0 (no stretch-velocity
# term), probe_no_measured_acc (the minimal-jerk plans start from zero acceleration), probe_sign_d,
# probe_sign_pitch, probe_sign_stance, probe_sign_stance_ankle, probe_foot_pitch_neg, probe_foot_pitch_zero,
# probe_no_stance_dorsiflexion (the stance ankle's propulsion torque kept >= 0: no tibialis drive).
set -e
name=$1; root=$(cd "$(dirname "$0")/.." && pwd); src=$root/src; dst=${TMPDIR:-/tmp}/flexgait-ablation/$name
rm -rf $dst; mkdir -p $dst; cp -r $src $dst/src
S=$dst/src/flexgait_sim/flexgait_sim; Y=$S/models/human_3d.yaml; PW=$dst/src/flexgait_common/flexgait_common/config/pathways.yaml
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
  tick_0.25ms|tick_0.125ms) python3 - "$Y" "$PW" "$PL" "${name#tick_}" <<'PY'
import re, sys
y, pw, pl, t = sys.argv[1:]
dt = float(t.rstrip("ms")) * 1e-3
s = open(y).read(); s = re.sub(r"^  timestep_s: [0-9.e-]+", f"  timestep_s: {dt!r}", s, flags=re.M); open(y, "w").write(s)
s = open(pw).read()
s = re.sub(r"^tick_s: [0-9.e-]+", f"tick_s: {dt!r}", s, flags=re.M)
s = re.sub(r"^    delay_s: 0\.0005$", f"    delay_s: {dt!r}", s, flags=re.M)
s = s.replace("{hip: 0.002, knee: 0.0045, ankle: 0.0095}",
              "{hip: %r, knee: %r, ankle: %r}" % (0.0025 - dt, 0.005 - dt, 0.01 - dt))
s = re.sub(r"_delay_s: 0\.0005$", f"_delay_s: {dt!r}", s, flags=re.M)
open(pw, "w").write(s)
s = open(pl).read(); s = re.sub(r"^  planner_period_s: [0-9.e-]+", f"  planner_period_s: {dt!r}", s, flags=re.M); open(pl, "w").write(s)
PY
  ;;
  probe_*) python3 - "$dst/src" "$name" <<'PY'
import sys
src, name = sys.argv[1:]
PLN = src + "/flexgait_supraspinal/flexgait_supraspinal/planner.py"
MOD = src + "/flexgait_sim/flexgait_sim/models/human_3d.yaml"
SPI = src + "/flexgait_spinal/flexgait_spinal/config/spinal_reference.yaml"
kind, sep, factor = name[len("probe_"):].rpartition("_x")
if not sep:
    factor = ""
edits = {
    "propulsion": (PLN, "_propulsion_torques(jacp, jacr, M, par[18],", f"_propulsion_torques(jacp, jacr, M, par[18] * {factor},"),
    "swing_torque": (PLN, "tau[sw, k] = sw_qfrc_inverse[sw_dadr[k]] * sw_sign[k]", f"tau[sw, k] = {factor} * sw_qfrc_inverse[sw_dadr[k]] * sw_sign[k]"),
    "contact_damping": (MOD, "normal_damping_n_s_m: 1765.8", f"normal_damping_n_s_m: {1765.8 * float(factor or 1)!r}"),
}
if not factor:
    kind = name[len("probe_"):]
    edits = {"kv0": (SPI, "K_v_s_per_m: 0.03 ", "K_v_s_per_m: 0.0 "),
             "no_measured_acc": (PLN, "minjerk_step(a[o_phi + j], a[o_phidot + j], a[o_phiddot + j],", "minjerk_step(a[o_phi + j], a[o_phidot + j], 0.0,"),
             "sign_d": (PLN, "    d = dx * f0 + dy * f1\n", "    d = -(dx * f0 + dy * f1)\n"),
             "sign_pitch": (PLN, "hip_in = math.pi - (par[9] + cv * v + cd * d) + phi_sag", "hip_in = math.pi - (par[9] + cv * v + cd * d) - phi_sag"),
             "sign_stance": (PLN, "        out[k] = tau[leg_dof[k]] * st_sign[k]\n", "        out[k] = -tau[leg_dof[k]] * st_sign[k]\n"),
             "sign_stance_ankle": (PLN, "        out[k] = tau[leg_dof[k]] * st_sign[k]\n", "        out[k] = tau[leg_dof[k]] * st_sign[k] * (-1.0 if k == 3 else 1.0)\n"),
             "foot_pitch_neg": (PLN, "    ch_qpos[0] = foot_pitch\n", "    ch_qpos[0] = -foot_pitch\n"),
             "foot_pitch_zero": (PLN, "    ch_qpos[0] = foot_pitch\n", "    ch_qpos[0] = 0.0 * foot_pitch\n"),
             "no_stance_dorsiflexion": (PLN, "        out[k] = tau[leg_dof[k]] * st_sign[k]\n",
                                        "        out[k] = tau[leg_dof[k]] * st_sign[k]\n        if k == 3 and out[k] < 0.0:\n            out[k] = 0.0\n")}
if kind not in edits:
    sys.exit(f"unknown probe {name}")
path, old, new = edits[kind]
text = open(path).read()
assert old in text, (path, old)
open(path, "w").write(text.replace(old, new))
PY
  ;;
  spindle_group) sed -i '/^    spindle_delay_s:/d; /^    joint_delay_s:/d' $PW ;;
  trunk_com_described) sed -i 's/^    com_m: \[0.0, 0.0, 0.0\]$/    com_m: [0.0, 0.0, -0.05]/; s/^    source_inertia_kg_m2: .*$/    source_inertia_kg_m2: [3.5, 2.5, 1.0]/' $Y
    grep -q '^    com_m: \[0.0, 0.0, -0.05\]$' $Y ;;
  trunk_roll_rigid) sed -i 's/^    source_inertia_kg_m2: .*$/    source_inertia_kg_m2: [3.5, 2.5, 1.0]/' $Y ;;
  push_com) sed -i 's/^    applied_at: trunk_reference/    applied_at: trunk_com/' $Y ;;
  *) echo "unknown variant $name"; exit 2 ;;
esac
export PYTHONPATH=$dst/src/flexgait_common:$dst/src/flexgait_sim:$dst/src/flexgait_spinal:$dst/src/flexgait_supraspinal:$dst/src/flexgait_bringup:$PYTHONPATH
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
