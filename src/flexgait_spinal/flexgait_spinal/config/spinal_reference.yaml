# The reference spinal parameter set of flexgait: the 27 spinal parameters of Ramadan, Meischein &
# Reimann (2022) with the values of the authors' assign_parameters.m (indices 1..27), and the
# constants of the spinal cord that are not optimized.
#
# Source: ../shared/reference/reference_parameters.json (values, names, indices) and
# MODEL_REFERENCE.md section 4 (structure, units, filters); the parameter names are the
# reference's. The values were optimized with the original (Simulink) form of the spinal cord,
# which is flexgait_spinal's default form (docs/SPINAL.md).
#
# Each parameter: index (position in the optimizer's vector, = assign_parameters.m index), name,
# value, unit, lower/upper (the optimizer's search box), meaning. The box is chosen by one rule
# per kind of parameter:
#   * basis stimulations (1-11): [0, 0.1]. The stance sum is clipped below at 0.01, so small values
#     act alike; 0.1 is three times the largest reference value (VAS, 0.033).
#   * gains (12-16, 18, 20-27): non-negative, from 0 to about five times the reference value
#     (5 x value, rounded to two significant digits).
#   * thresholds (17, 19): from 0.5 to 1.5 times the reference value (three significant digits).
# The flexgait_spinal.parameters loader checks that every value lies inside its box.
#
# Units of the knee-overextension thresholds and gains depend on the form of the spinal cord:
# the original compares the normalized BFSH fibre length l_ce/l_opt, the paper / Song & Geyer form
# the internal knee angle [rad] (MODEL_REFERENCE 4.2).

name: reference
version: 1

parameters:
  - {index: 1, name: basis_stim_HAB, value: 0.008598263637539, unit: "1", lower: 0.0, upper: 0.1,
     meaning: "constant stance stimulation of HAB (original form only), added to the stance modules before the [0.01, 1] clip"}
  - {index: 2, name: basis_stim_HAD, value: 0.002560374076028, unit: "1", lower: 0.0, upper: 0.1,
     meaning: "constant stance stimulation of HAD (original form only)"}
  - {index: 3, name: basis_stim_HFL, value: 0.001620752260236, unit: "1", lower: 0.0, upper: 0.1,
     meaning: "constant stance stimulation of HFL (original form only)"}
  - {index: 4, name: basis_stim_GLU, value: 0.010359422514029, unit: "1", lower: 0.0, upper: 0.1,
     meaning: "constant stance stimulation of GLU (original form only)"}
  - {index: 5, name: basis_stim_HAM, value: 0.030408778236257, unit: "1", lower: 0.0, upper: 0.1,
     meaning: "constant stance stimulation of HAM (original form only)"}
  - {index: 6, name: basis_stim_RF, value: 0.000201178751375, unit: "1", lower: 0.0, upper: 0.1,
     meaning: "constant stance stimulation of RF (original form only)"}
  - {index: 7, name: basis_stim_VAS, value: 0.033382791982204, unit: "1", lower: 0.0, upper: 0.1,
     meaning: "constant stance stimulation of VAS (original form only)"}
  - {index: 8, name: basis_stim_BFSH, value: 0.002026679377026, unit: "1", lower: 0.0, upper: 0.1,
     meaning: "constant stance stimulation of BFSH (original form only)"}
  - {index: 9, name: basis_stim_GAS, value: 0.006818211291121, unit: "1", lower: 0.0, upper: 0.1,
     meaning: "constant stance stimulation of GAS (original form only)"}
  - {index: 10, name: basis_stim_SOL, value: 0.001141229105197, unit: "1", lower: 0.0, upper: 0.1,
     meaning: "constant stance stimulation of SOL (original form only)"}
  - {index: 11, name: basis_stim_TA, value: 0.023766444935868, unit: "1", lower: 0.0, upper: 0.1,
     meaning: "constant stance stimulation of TA (original form only)"}
  - {index: 12, name: cl_gain_GLU, value: 0.001030660225848, unit: "1/N", lower: 0.0, upper: 0.0052,
     meaning: "compliant leg: positive force feedback S_GLU += gain * F_GLU (hip pathway)"}
  - {index: 13, name: cl_gain_VAS, value: 0.000609163672865, unit: "1/N", lower: 0.0, upper: 0.003,
     meaning: "compliant leg: positive force feedback S_VAS += gain * F_VAS (knee pathway)"}
  - {index: 14, name: cl_gain_SOL, value: 0.000154152777915, unit: "1/N", lower: 0.0, upper: 0.00077,
     meaning: "compliant leg: positive force feedback S_SOL += gain * F_SOL (ankle pathway)"}
  - {index: 15, name: cl_lat_gain_HAB, value: 0.0001112412002620313, unit: "1/N", lower: 0.0, upper: 0.00056,
     meaning: "lateral compliant leg: positive force feedback S_HAB += gain * F_HAB (hip pathway)"}
  - {index: 16, name: pko_gain_HAM, value: 7.0084044639e-05, unit: "1/N", lower: 0.0, upper: 0.00035,
     meaning: "knee overextension: positive force feedback S_HAM += gain * F_HAM (hip pathway)"}
  - {index: 17, name: pko_lBFSH_offset_VAS, value: 5.080684947593116, unit: "1 (original) | rad (paper)", lower: 2.54, upper: 7.62,
     meaning: "knee overextension: threshold above which VAS is inhibited, S_VAS -= gain * [x - threshold]+, x = l_ce,BFSH/l_opt,BFSH (original; never reached, x is about 1) or the knee angle (paper; above the knee's range)"}
  - {index: 18, name: pko_gain_VAS, value: 0.09665841875031, unit: "1 (original) | 1/rad (paper)", lower: 0.0, upper: 0.48,
     meaning: "knee overextension: gain of the VAS inhibition"}
  - {index: 19, name: pko_lBFSH_offset_BFSH, value: 2.870300019986082, unit: "1 (original) | rad (paper)", lower: 1.44, upper: 4.31,
     meaning: "knee overextension: threshold above which BFSH is excited, S_BFSH += gain * [x - threshold]+ (original: never reached; paper: 164.5 deg of knee extension)"}
  - {index: 20, name: pko_gain_BFSH, value: 0.812585678592052, unit: "1 (original) | 1/rad (paper)", lower: 0.0, upper: 4.1,
     meaning: "knee overextension: gain of the BFSH excitation"}
  - {index: 21, name: pko_gain_GAS, value: 0.000977890689071, unit: "1/N", lower: 0.0, upper: 0.0049,
     meaning: "knee overextension: positive force feedback S_GAS += gain * F_GAS (ankle pathway)"}
  - {index: 22, name: fmch_gain_RF, value: 2.201963664035377, unit: "m/rad (original) | 1/(N rad) (paper)", lower: 0.0, upper: 11.0,
     meaning: "force-modulated compliant hip: S_RF = [gain * F_s * (theta_hip - theta_ref)]+ (hip more extended than the reference)"}
  - {index: 23, name: fmch_gain_HAM, value: 0.233171395293302, unit: "m/rad (original) | 1/(N rad) (paper)", lower: 0.0, upper: 1.2,
     meaning: "force-modulated compliant hip: S_HAM += [-gain * F_s * (theta_hip - theta_ref)]+ (hip more flexed than the reference)"}
  - {index: 24, name: lat_trunk_kp_HAB, value: 4.269296408336134, unit: "1/rad", lower: 0.0, upper: 21.0,
     meaning: "lateral trunk balance: S_HAB += [-(kp * phi + kd * phi_dot)]+ with the trunk roll phi mirrored for the left stance leg"}
  - {index: 25, name: lat_trunk_kd_HAB, value: 0.516492706663585, unit: "s/rad", lower: 0.0, upper: 2.6,
     meaning: "lateral trunk balance: roll-rate gain of HAB"}
  - {index: 26, name: lat_trunk_kp_HAD, value: 0.312203130963664, unit: "1/rad", lower: 0.0, upper: 1.6,
     meaning: "lateral trunk balance: S_HAD += [kp * phi + kd * phi_dot]+"}
  - {index: 27, name: lat_trunk_kd_HAD, value: 0.263275466881572, unit: "s/rad", lower: 0.0, upper: 1.3,
     meaning: "lateral trunk balance: roll-rate gain of HAD"}

stretch_reflex:              # MODEL_REFERENCE 4.1; shared by all muscles and by the inverse model (eq. 8)
  K_l_per_m: 5.0             # length gain K_l [1/m] (the original reuses mParams.muscles.K)
  K_v_s_per_m: 0.03          # velocity gain K_v [s/m]
  h: 0.0                     # resting level (paper eq. 12); the original has no such term, the paper gives no value

leg_load:                    # FMCH leg-load signal F_s (paper eq. 11, MODEL_REFERENCE 3.4)
  torque_to_force_m: 0.032   # F_s = (leg torque) / 0.032 m; the original divides the normalized torque by it

original_form:               # what only the original (Simulink) form uses (MODEL_REFERENCE 4.1-4.5, 13)
  stretch_filter_time_constant_s: 0.0025      # low-pass on l_ce, v_ce and lambda; filtered derivative of lambda
  fmch_hip_angle_filter_time_constant_s: 0.005
  leg_load_filter_time_constant_s: 0.005
  trunk_roll_rate_filter_time_constant_s: 0.015  # filtered derivative of the trunk roll
  stance_module_clip: [0.01, 1.0]             # clip(BasisStim + stance modules, 0.01, 1)
  output_clip: [0.001, 1.0]                   # clip(S_STR + stance part, 0.001, 1) and clip(S_STR, 0.001, 1)
