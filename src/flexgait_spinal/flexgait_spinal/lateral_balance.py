"""Lateral trunk balance by the stance hip's abductors and adductors (MODEL_REFERENCE 4.2, 5.2).

Trunk roll phi_lat [rad] > 0 when the right hip is lower than the left. It is read from the
trunk orientation (unit quaternion w, x, y, z, trunk frame to world, MuJoCo convention): the
trunk's y axis (hip to hip, pointing left) has world z component sin(phi_lat).

For the stance leg, with phi and phi_dot sign-flipped for the left leg (MIRROR):

    S_HAB = [-(kp_HAB phi + kd_HAB phi_dot)]^+
    S_HAD = [  kp_HAD phi + kd_HAD phi_dot ]^+

so the swing side dropping (phi < 0 in right stance) drives the stance abductors.
"""
from __future__ import annotations

import math

from flexgait_common.compiled import kernel

PARAMETERS = ("lat_trunk_kp_HAB", "lat_trunk_kd_HAB", "lat_trunk_kp_HAD", "lat_trunk_kd_HAD")  # 24-27
MIRROR = (-1.0, 1.0)   # factor on phi and phi_dot for the left (0) and right (1) stance leg


@kernel(inline="always")
def _trunk_y_axis(qw, qx, qy, qz):
    # second column of the rotation matrix of the normalized quaternion
    n2 = qw * qw + qx * qx + qy * qy + qz * qz
    return (2.0 * (qx * qy - qw * qz) / n2, 1.0 - 2.0 * (qx * qx + qz * qz) / n2, 2.0 * (qy * qz + qw * qx) / n2)


@kernel
def trunk_roll(qw, qx, qy, qz):
    """phi_lat = asin(z component of the trunk's y axis) [rad]; > 0 when the right hip is lower."""
    _, _, yz = _trunk_y_axis(qw, qx, qy, qz)
    if yz > 1.0:        # rounding of a unit quaternion; NaN passes through
        yz = 1.0
    elif yz < -1.0:
        yz = -1.0
    return math.asin(yz)


@kernel
def trunk_roll_rate(qw, qx, qy, qz, wx, wy, wz):
    """d phi_lat/dt [rad/s] from the world-frame angular velocity: d(y_z)/dt = (omega x y)_z, divided
    by cos(phi_lat) = sqrt(y_x^2 + y_y^2)."""
    yx, yy, _ = _trunk_y_axis(qw, qx, qy, qz)
    c = math.sqrt(yx * yx + yy * yy)
    return (wx * yy - wy * yx) / max(c, 1e-12)


@kernel
def lateral_balance(phi_rad, phi_dot_rad_s, kp_HAB, kd_HAB, kp_HAD, kd_HAD):
    """(S_HAB, S_HAD) for a stance leg; phi and phi_dot already multiplied by the leg's MIRROR factor."""
    return (max(-(kp_HAB * phi_rad + kd_HAB * phi_dot_rad_s), 0.0),
            max(kp_HAD * phi_rad + kd_HAD * phi_dot_rad_s, 0.0))
