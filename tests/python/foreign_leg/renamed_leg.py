"""RenamedLeg: PyLeg with every interface variable named as another tool might name it, to
test the example's --map option (contract name = this leg's name)."""

from pyleg import PyLeg

RENAMED = {
    "tau1": "hip_torque",
    "tau2": "knee_torque",
    "q_des1": "hip_target",
    "q_des2": "knee_target",
    "dq_des1": "hip_target_speed",
    "dq_des2": "knee_target_speed",
    "q1": "hip_angle",
    "q2": "knee_angle",
    "dq1": "hip_speed",
    "dq2": "knee_speed",
    "Fh_x": "force_x",
    "Fh_y": "force_y",
}


class RenamedLeg(PyLeg):
    NAMES = RENAMED
