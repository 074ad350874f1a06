"""PyLeg: a 2-DOF leg FMU built with pythonfmu, written from the interface contract and the
paper's Eq 55-56 alone (not from the Rust sources), to test RehabController against a leg
that another tool built.

- Dynamics: the thigh and calf as point masses m1, m2 at lc1, lc2 from the hip and the knee
  (angles from the horizontal, q2 relative to the thigh). Each mass i at p_i(q) moves with
  p_i'' = J_i q'' + b_i(q, q'); virtual work gives
      sum_i m_i J_i^T (J_i q'' + b_i + g e_y) = tau + J^T F_h,
  with J the Jacobian of the foot x = l1 (cos q1, sin q1) + l2 (cos q12, sin q12).
- Integrator: Heun's method (explicit trapezoidal rule, 2nd order) on `substeps` equal
  sub-steps of each communication step.
- Patient: a spring-damper that pulls the foot towards the target it is shown,
      F_h = k_p (x_d - x) + d_p (x_d' - x'),  x_d = foot(q_des),
  sampled at each communication point and held over the step (so the controller reads the
  force the leg feels). k_p = d_p = 0 is a passive patient.

The contract's names are the default; a subclass can rename every variable through NAMES.
"""

import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real
from pythonfmu.default_experiment import DefaultExperiment

INPUTS = ["tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2"]
OUTPUTS = ["q1", "q2", "dq1", "dq2", "Fh_x", "Fh_y", "x", "y"]
PARAMETERS = [
    "m1",
    "m2",
    "l1",
    "l2",
    "lc1",
    "lc2",
    "g",
    "q1_0",
    "q2_0",
    "k_p",
    "d_p",
    "substeps",
]


class PyLeg(Fmi2Slave):
    author = "rehab-fmu tests"
    description = (
        "2-DOF leg (point masses, Heun integrator) with a spring-damper patient"
    )
    default_experiment = DefaultExperiment(
        start_time=0.0, stop_time=280.0, step_size=0.001
    )
    NAMES = {}  # contract name -> this model's name (identity when absent)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        # Table 1 and q0 of the paper.
        self.m1, self.m2, self.l1, self.l2, self.lc1, self.lc2, self.g = (
            8.0,
            8.0,
            0.5,
            0.6,
            0.3,
            0.4,
            9.81,
        )
        self.q1_0, self.q2_0 = 7 * math.pi / 36, -13 * math.pi / 36
        self.k_p, self.d_p = 30.0, 3.0
        self.substeps = 10.0
        self.q = [self.q1_0, self.q2_0]
        self.dq = [0.0, 0.0]
        # Inputs start where the contract says: the holding torque of q0, Eq 56 at t = 0.
        self.tau = list(self.gravity(self.q))
        self.q_des = [math.pi / 6 - math.pi / 12, -math.pi / 3]
        self.dq_des = [0.0, math.pi / 9 * 0.2 * math.pi]
        self.fh = self.patient_force()

        def real(
            contract, causality, get, set_=None, variability=Fmi2Variability.continuous
        ):
            self.register_variable(
                Real(
                    self.NAMES.get(contract, contract),
                    causality=causality,
                    variability=variability,
                    getter=get,
                    setter=set_,
                )
            )

        def setter(vector, i):
            return lambda v: vector.__setitem__(i, v)

        for i, name in enumerate(("tau1", "tau2")):
            real(
                name, Fmi2Causality.input, lambda i=i: self.tau[i], setter(self.tau, i)
            )
        for i, name in enumerate(("q_des1", "q_des2")):
            real(
                name,
                Fmi2Causality.input,
                lambda i=i: self.q_des[i],
                setter(self.q_des, i),
            )
        for i, name in enumerate(("dq_des1", "dq_des2")):
            real(
                name,
                Fmi2Causality.input,
                lambda i=i: self.dq_des[i],
                setter(self.dq_des, i),
            )
        out = Fmi2Causality.output
        real("q1", out, lambda: self.q[0])
        real("q2", out, lambda: self.q[1])
        real("dq1", out, lambda: self.dq[0])
        real("dq2", out, lambda: self.dq[1])
        real("Fh_x", out, lambda: self.fh[0])
        real("Fh_y", out, lambda: self.fh[1])
        real("x", out, lambda: self.foot(self.q)[0])
        real("y", out, lambda: self.foot(self.q)[1])
        for name in PARAMETERS:
            real(
                name,
                Fmi2Causality.parameter,
                lambda name=name: getattr(self, name),
                lambda v, name=name: setattr(self, name, v),
                Fmi2Variability.fixed,
            )

    # --- kinematics -------------------------------------------------------------------------
    def foot(self, q):
        q12 = q[0] + q[1]
        return (
            self.l1 * math.cos(q[0]) + self.l2 * math.cos(q12),
            self.l1 * math.sin(q[0]) + self.l2 * math.sin(q12),
        )

    def foot_velocity(self, q, dq):
        q12, w12 = q[0] + q[1], dq[0] + dq[1]
        return (
            -self.l1 * math.sin(q[0]) * dq[0] - self.l2 * math.sin(q12) * w12,
            self.l1 * math.cos(q[0]) * dq[0] + self.l2 * math.cos(q12) * w12,
        )

    def masses(self, q):
        """(m_i, J_i) of each point mass: J_i = d p_i / d q, rows x and y."""
        s1, c1 = math.sin(q[0]), math.cos(q[0])
        s12, c12 = math.sin(q[0] + q[1]), math.cos(q[0] + q[1])
        j1 = ((-self.lc1 * s1, 0.0), (self.lc1 * c1, 0.0))
        j2 = (
            (-self.l1 * s1 - self.lc2 * s12, -self.lc2 * s12),
            (self.l1 * c1 + self.lc2 * c12, self.lc2 * c12),
        )
        return (self.m1, j1), (self.m2, j2)

    def gravity(self, q):
        """Joint torques that hold the leg against gravity: sum_i m_i J_i^T (0, g)."""
        return [sum(m * j[1][k] * self.g for m, j in self.masses(q)) for k in range(2)]

    # --- dynamics ---------------------------------------------------------------------------
    def acceleration(self, q, dq):
        s1, c1 = math.sin(q[0]), math.cos(q[0])
        s12, c12 = math.sin(q[0] + q[1]), math.cos(q[0] + q[1])
        w1, w12 = dq[0], dq[0] + dq[1]
        # b_i = p_i'' - J_i q'': the centripetal part of each point's acceleration
        b1 = (-self.lc1 * c1 * w1 * w1, -self.lc1 * s1 * w1 * w1)
        b2 = (
            -self.l1 * c1 * w1 * w1 - self.lc2 * c12 * w12 * w12,
            -self.l1 * s1 * w1 * w1 - self.lc2 * s12 * w12 * w12,
        )
        # the patient's force at the foot, as joint torques J^T F_h
        jf = (
            (-self.l1 * s1 - self.l2 * s12, -self.l2 * s12),
            (self.l1 * c1 + self.l2 * c12, self.l2 * c12),
        )
        rhs = [
            self.tau[k] + jf[0][k] * self.fh[0] + jf[1][k] * self.fh[1]
            for k in range(2)
        ]
        mass = [[0.0, 0.0], [0.0, 0.0]]
        for (m, j), b in zip(self.masses(q), (b1, b2)):
            for r in range(2):
                rhs[r] -= m * (j[0][r] * b[0] + j[1][r] * (b[1] + self.g))
                for c in range(2):
                    mass[r][c] += m * (j[0][r] * j[0][c] + j[1][r] * j[1][c])
        det = mass[0][0] * mass[1][1] - mass[0][1] * mass[1][0]
        return (
            (rhs[0] * mass[1][1] - mass[0][1] * rhs[1]) / det,
            (mass[0][0] * rhs[1] - mass[1][0] * rhs[0]) / det,
        )

    def patient_force(self):
        xd, x = self.foot(self.q_des), self.foot(self.q)
        vd, v = self.foot_velocity(self.q_des, self.dq_des), self.foot_velocity(
            self.q, self.dq
        )
        return [self.k_p * (xd[k] - x[k]) + self.d_p * (vd[k] - v[k]) for k in range(2)]

    # --- FMI --------------------------------------------------------------------------------
    def exit_initialization_mode(self):
        self.q = [self.q1_0, self.q2_0]
        self.dq = [0.0, 0.0]
        self.fh = self.patient_force()

    def do_step(self, current_time, step_size):
        n = max(1, int(round(self.substeps)))
        dt = step_size / n
        q, dq = self.q, self.dq
        for _ in range(n):
            a = self.acceleration(q, dq)
            q_p = [q[k] + dt * dq[k] for k in range(2)]
            dq_p = [dq[k] + dt * a[k] for k in range(2)]
            a_p = self.acceleration(q_p, dq_p)
            q = [q[k] + 0.5 * dt * (dq[k] + dq_p[k]) for k in range(2)]
            dq = [dq[k] + 0.5 * dt * (a[k] + a_p[k]) for k in range(2)]
        self.q, self.dq = q, dq
        self.fh = self.patient_force()
        return True
