//! Online estimation of the leg's model (beyond the paper; see docs/paper-flaws.md, "any leg").
//!
//! The reference term of Eq 3, M(q)·q̈_ref + C(q, q̇)·q̇_ref + G(q), is linear in the base
//! parameters of the 2-DOF leg. Written as Y(q, q̇, q̇_ref, q̈_ref)·θ and extended by joint
//! viscous friction and a passive joint moment (stiffness and offset per joint), it is the
//! Slotine–Li form, and the estimate θ̂ follows
//!
//!   θ̂̇ = Γ·Yᵀ·s,   s = q̇_ref − q̇  (Eq 3's sign of s; Slotine–Li write −Γ·Yᵀ·(q̇ − q̇_ref)),
//!
//! projected onto physical bounds after every sample. With the Lyapunov function of Eq 31
//! plus ½·θ̃ᵀΓ⁻¹θ̃ the parameter error term cancels, so the stability argument of the paper
//! carries over to a leg whose parameters are unknown within the bounds.
//!
//! The parameters, for masses m, lengths l, centres of mass lc, inertias about the centres
//! of mass I_c and gravity g:
//!
//! | θ  | value                                   | regressor column (joint 1; joint 2)             |
//! |----|-----------------------------------------|-------------------------------------------------|
//! | 1  | I1c + m1·lc1² + I2c + m2·(l1² + lc2²)    | q̈r1; 0                                          |
//! | 2  | m2·l1·lc2                               | c2(2q̈r1 + q̈r2) − s2(q̇2·q̇r1 + (q̇1+q̇2)·q̇r2); c2·q̈r1 + s2·q̇1·q̇r1 |
//! | 3  | I2c + m2·lc2²                           | q̈r2; q̈r1 + q̈r2                                  |
//! | 4  | (m1·lc1 + m2·l1)·g                      | cos q1; 0                                       |
//! | 5  | m2·lc2·g                                | cos(q1+q2); cos(q1+q2)                          |
//! | 6, 7 | viscous friction b1, b2               | q̇r1; 0  and  0; q̇r2                              |
//! | 8, 9 | passive stiffness k1, k2              | q1; 0  and  0; q2                                |
//! | 10, 11 | constant joint torques o1, o2       | 1; 0  and  0; 1                                  |
//!
//! Friction takes q̇_ref rather than q̇ (the Slotine–Li choice: the difference b·s only adds
//! damping), stiffness the measured q. θ 8–11 together model a passive moment −k·(q − q_rest)
//! and any constant torque the model lacks; in a hold they are the integral action.

use crate::dynamics::{Posture, Robot};
use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

/// Number of estimated parameters.
pub const N: usize = 11;

/// The estimate θ̂, in the order of the module table.
pub type Theta = [f64; N];

/// Which group of the module table a parameter belongs to: each has its own gain and bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    Inertia,
    Gravity,
    Friction,
    Stiffness,
    Offset,
}

/// Each parameter's group, unit and meaning, in θ order (the FMU's `theta_hat1..11`).
pub const PARAMETERS: [(Group, &str, &str); N] = [
    (
        Group::Inertia,
        "kg.m2",
        "I1c + m1 lc1^2 + I2c + m2 (l1^2 + lc2^2)",
    ),
    (Group::Inertia, "kg.m2", "m2 l1 lc2 (inertial coupling)"),
    (Group::Inertia, "kg.m2", "I2c + m2 lc2^2"),
    (Group::Gravity, "N.m", "(m1 lc1 + m2 l1) g (gravity, hip)"),
    (Group::Gravity, "N.m", "m2 lc2 g (gravity, knee)"),
    (Group::Friction, "N.m.s/rad", "viscous friction b1, hip"),
    (Group::Friction, "N.m.s/rad", "viscous friction b2, knee"),
    (
        Group::Stiffness,
        "N.m/rad",
        "passive joint stiffness k1, hip",
    ),
    (
        Group::Stiffness,
        "N.m/rad",
        "passive joint stiffness k2, knee",
    ),
    (Group::Offset, "N.m", "constant joint torque o1, hip"),
    (Group::Offset, "N.m", "constant joint torque o2, knee"),
];

/// The parameters of a leg model: the controller's nominal robot gives the initial estimate,
/// a test's leg gives the truth it should converge to.
pub fn parameters(r: &Robot) -> Theta {
    let mut th = [0.0; N];
    th[0] = r.i1c + r.m1 * r.lc1 * r.lc1 + r.i2c + r.m2 * (r.l1 * r.l1 + r.lc2 * r.lc2);
    th[1] = r.m2 * r.l1 * r.lc2;
    th[2] = r.i2c + r.m2 * r.lc2 * r.lc2;
    th[3] = (r.m1 * r.lc1 + r.m2 * r.l1) * r.g;
    th[4] = r.m2 * r.lc2 * r.g;
    th
}

/// M(q) of an estimate (the inertial part of the module table).
pub fn mass(th: &Theta, q: &Vector2<f64>) -> Matrix2<f64> {
    mass_at(th, libm::cos(q[1]))
}

/// M of an estimate at a posture whose cos q2 is known.
pub fn mass_at(th: &Theta, c2: f64) -> Matrix2<f64> {
    let m12 = th[2] + th[1] * c2;
    Matrix2::new(th[0] + 2.0 * th[1] * c2, m12, m12, th[2])
}

/// Y(q, q̇, q̇_ref, q̈_ref): two rows of N columns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Regressor {
    pub rows: [[f64; N]; 2],
}

impl Regressor {
    pub fn new(
        q: &Vector2<f64>,
        dq: &Vector2<f64>,
        dq_ref: &Vector2<f64>,
        ddq_ref: &Vector2<f64>,
    ) -> Regressor {
        Self::at(&Posture::new(q), q, dq, dq_ref, ddq_ref)
    }

    /// Y at a posture whose sines and cosines are known.
    pub fn at(
        a: &Posture,
        q: &Vector2<f64>,
        dq: &Vector2<f64>,
        dq_ref: &Vector2<f64>,
        ddq_ref: &Vector2<f64>,
    ) -> Regressor {
        let (s2, c2, c1, c12) = (a.s2, a.c2, a.c1, a.c12);
        let (a1, a2) = (ddq_ref[0], ddq_ref[1]);
        let (v1, v2) = (dq_ref[0], dq_ref[1]);
        let mut r = [[0.0; N]; 2];
        r[0][0] = a1;
        r[0][1] = c2 * (2.0 * a1 + a2) - s2 * (dq[1] * v1 + (dq[0] + dq[1]) * v2);
        r[0][2] = a2;
        r[0][3] = c1;
        r[0][4] = c12;
        r[0][5] = v1;
        r[0][7] = q[0];
        r[0][9] = 1.0;
        r[1][1] = c2 * a1 + s2 * dq[0] * v1;
        r[1][2] = a1 + a2;
        r[1][4] = c12;
        r[1][6] = v2;
        r[1][8] = q[1];
        r[1][10] = 1.0;
        Regressor { rows: r }
    }

    /// Y·θ, N·m.
    pub fn torque(&self, th: &Theta) -> Vector2<f64> {
        let dot = |row: &[f64; N]| row.iter().zip(th).map(|(y, t)| y * t).sum::<f64>();
        Vector2::new(dot(&self.rows[0]), dot(&self.rows[1]))
    }
}

/// The adaptation gains Γ (diagonal, one value per group) and the bounds of the projection.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AdaptParams {
    /// Γ of the inertial parameters θ 1–3, N·m·s⁴/rad³
    pub gain_inertia: f64,
    /// Γ of the gravity parameters θ 4–5, N·m/rad
    pub gain_gravity: f64,
    /// Γ of the viscous friction θ 6–7, N·m·s/rad³
    pub gain_friction: f64,
    /// Γ of the stiffness θ 8–9, N·m/rad³
    pub gain_stiffness: f64,
    /// Γ of the constant torques θ 10–11, N·m/rad
    pub gain_offset: f64,
    /// θ 1–5 stay within [ratio_min, ratio_max] times their nominal values
    pub ratio_min: f64,
    pub ratio_max: f64,
    /// θ 6–7 stay within [0, friction_max], N·m·s/rad
    pub friction_max: f64,
    /// θ 8–9 stay within [0, stiffness_max], N·m/rad
    pub stiffness_max: f64,
    /// θ 10–11 stay within [−offset_max, offset_max], N·m
    pub offset_max: f64,
}

impl Default for AdaptParams {
    fn default() -> Self {
        AdaptParams {
            gain_inertia: 0.5,
            gain_gravity: 800.0,
            gain_friction: 20.0,
            gain_stiffness: 10.0,
            gain_offset: 50.0,
            ratio_min: 0.5,
            ratio_max: 2.0,
            friction_max: 5.0,
            stiffness_max: 50.0,
            offset_max: 30.0,
        }
    }
}

impl AdaptParams {
    /// The same bounds with every gain Γ times `k` (loop_gains.rs).
    pub fn scaled(&self, k: f64) -> AdaptParams {
        AdaptParams {
            gain_inertia: self.gain_inertia * k,
            gain_gravity: self.gain_gravity * k,
            gain_friction: self.gain_friction * k,
            gain_stiffness: self.gain_stiffness * k,
            gain_offset: self.gain_offset * k,
            ..*self
        }
    }

    fn gain(&self, g: Group) -> f64 {
        match g {
            Group::Inertia => self.gain_inertia,
            Group::Gravity => self.gain_gravity,
            Group::Friction => self.gain_friction,
            Group::Stiffness => self.gain_stiffness,
            Group::Offset => self.gain_offset,
        }
    }

    /// Γ of every parameter, in θ order.
    fn gains(&self) -> Theta {
        let mut gain = [0.0; N];
        for i in 0..N {
            gain[i] = self.gain(PARAMETERS[i].0);
        }
        gain
    }

    /// Γ, and the lower and upper bounds, of every parameter, in θ order.
    fn table(&self, nominal: &Theta) -> (Theta, Theta, Theta) {
        let (mut gain, mut lo, mut hi) = ([0.0; N], [0.0; N], [0.0; N]);
        for i in 0..N {
            gain[i] = self.gain(PARAMETERS[i].0);
            (lo[i], hi[i]) = self.bounds(i, nominal);
        }
        (gain, lo, hi)
    }

    /// [lo, hi] of parameter i around the nominal estimate.
    pub fn bounds(&self, i: usize, nominal: &Theta) -> (f64, f64) {
        match PARAMETERS[i].0 {
            Group::Inertia | Group::Gravity => {
                (self.ratio_min * nominal[i], self.ratio_max * nominal[i])
            }
            Group::Friction => (0.0, self.friction_max),
            Group::Stiffness => (0.0, self.stiffness_max),
            Group::Offset => (-self.offset_max, self.offset_max),
        }
    }
}

/// M(q) of an estimate is positive definite for every q2 when θ1 > 2|θ2| and
/// θ1·θ3 − θ3² − θ2² > 0 (det M = θ1θ3 − θ3² − θ2²·cos²q2); the margin keeps it well
/// conditioned.
fn inertia_is_physical(th: &Theta, nominal: &Theta) -> bool {
    let det = th[0] * th[2] - th[2] * th[2] - th[1] * th[1];
    let det_nominal = nominal[0] * nominal[2] - nominal[2] * nominal[2] - nominal[1] * nominal[1];
    th[0] > 2.0 * th[1].abs() && det > 0.1 * det_nominal
}

/// The nominal estimate and the bounds of the projection around it: what [`update`] needs
/// beside Γ, and fixed while the parameters are, so that a controller can keep them rather
/// than compute them every sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub nominal: Theta,
    pub lo: Theta,
    pub hi: Theta,
}

impl Bounds {
    /// The bounds of `p` around the nominal estimate `nominal`.
    pub fn around(p: &AdaptParams, nominal: &Theta) -> Bounds {
        let (_, lo, hi) = p.table(nominal);
        Bounds {
            nominal: *nominal,
            lo,
            hi,
        }
    }
}

/// One sample of θ̂̇ = Γ·Yᵀ·s over h, projected onto the bounds. Returns the bitmask of the
/// parameters that sit on a bound afterwards.
pub fn update(
    th: &mut Theta,
    y: &Regressor,
    s: &Vector2<f64>,
    h: f64,
    p: &AdaptParams,
    nominal: &Theta,
) -> u16 {
    update_within(th, y, s, h, p, &Bounds::around(p, nominal))
}

/// [`update`] with the bounds known: `b` must be `Bounds::around(p, nominal)` (Γ may be
/// scaled, for `AdaptParams::scaled` leaves the bounds as they are).
// Inlined always into the step's update of the estimate, its caller each sample (15
// instructions a sample).
#[inline(always)]
pub fn update_within(
    th: &mut Theta,
    y: &Regressor,
    s: &Vector2<f64>,
    h: f64,
    p: &AdaptParams,
    b: &Bounds,
) -> u16 {
    let (gain, lo, hi) = (p.gains(), &b.lo, &b.hi);
    let nominal = &b.nominal;
    // One loop per operation, each the same on every element and none depending on another
    // element: the compiler takes two parameters per vector instruction, and every value is
    // the one the operations give one parameter at a time.
    let mut next = [0.0; N];
    for i in 0..N {
        let grad = y.rows[0][i] * s[0] + y.rows[1][i] * s[1];
        next[i] = th[i] + h * gain[i] * grad;
    }
    for i in 0..N {
        // f64::clamp without its assertion that lo ≤ hi (every bound pair is, by
        // construction and Params::validate): the same value, NaN included (selects,
        // which compile without branches)
        let v = next[i];
        let v = if v < lo[i] { lo[i] } else { v };
        next[i] = if v > hi[i] { hi[i] } else { v };
    }
    let mut at_bound = 0u16;
    for i in 0..N {
        // a non-short-circuit `|`, without branches
        at_bound |= u16::from((next[i] <= lo[i]) | (next[i] >= hi[i])) << i;
    }
    // The box alone can combine inertias into an M that is not positive definite; such a
    // step of the inertial parameters is not taken (the estimate before it is physical).
    if !inertia_is_physical(&next, nominal) {
        next[..3].copy_from_slice(&th[..3]);
    }
    *th = next;
    at_bound
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> (Vector2<f64>, Vector2<f64>, Vector2<f64>, Vector2<f64>) {
        (
            Vector2::new(0.61, -1.13),
            Vector2::new(0.4, -0.7),
            Vector2::new(0.35, -0.6),
            Vector2::new(-0.9, 1.7),
        )
    }

    #[test]
    fn regressor_times_parameters_is_the_reference_term() {
        let r = Robot {
            i1c: 0.05,
            i2c: 0.08,
            ..Robot::default()
        };
        let (q, dq, vr, ar) = sample();
        let y = Regressor::new(&q, &dq, &vr, &ar);
        let expected = r.mass(&q) * ar + r.coriolis(&q, &dq) * vr + r.gravity(&q);
        let got = y.torque(&parameters(&r));
        assert!((got - expected).norm() < 1e-12, "{got} vs {expected}");
        assert!((mass(&parameters(&r), &q) - r.mass(&q)).norm() < 1e-12);
    }

    #[test]
    fn friction_stiffness_and_offset_columns() {
        let (q, dq, vr, ar) = sample();
        let y = Regressor::new(&q, &dq, &vr, &ar);
        let mut th = [0.0; N];
        th[5] = 0.3;
        th[6] = 0.2;
        th[7] = 4.0;
        th[8] = 2.0;
        th[9] = 1.5;
        th[10] = -0.5;
        let tau = y.torque(&th);
        assert!((tau[0] - (0.3 * vr[0] + 4.0 * q[0] + 1.5)).abs() < 1e-15);
        assert!((tau[1] - (0.2 * vr[1] + 2.0 * q[1] - 0.5)).abs() < 1e-15);
    }

    #[test]
    fn one_update_by_hand_and_the_projection() {
        let p = AdaptParams::default();
        let nominal = parameters(&Robot::default());
        let mut th = nominal;
        let (q, dq, vr, ar) = sample();
        let y = Regressor::new(&q, &dq, &vr, &ar);
        let s = Vector2::new(-0.01, -0.02);
        let bound = update(&mut th, &y, &s, 1e-3, &p, &nominal);
        assert_eq!(bound & 0b1_1111, 0, "nothing of θ1–5 on a bound: {bound:b}");
        // b1 starts at 0 and q̇r1 > 0 with s1 < 0 would take it below: clamped
        assert_eq!(th[5], 0.0);
        assert!(bound & (1 << 5) != 0);
        let g4 = 1e-3 * p.gain_gravity * (libm::cos(q[0]) * s[0]);
        assert!((th[3] - (nominal[3] + g4)).abs() < 1e-12);
        let g5 = 1e-3 * p.gain_gravity * (libm::cos(q[0] + q[1]) * (s[0] + s[1]));
        assert!((th[4] - (nominal[4] + g5)).abs() < 1e-12);
        // k2 starts at 0 and s2 < 0 with q2 < 0 pushes it up; q1 > 0 with s1 < 0 would take
        // k1 below 0: clamped
        assert!(th[8] > 0.0);
        assert_eq!(th[7], 0.0);
        assert!(bound & (1 << 7) != 0);

        // a huge step lands every parameter on a bound, and the inertia stays physical
        let s = Vector2::new(1e6, -1e6);
        let mut th = nominal;
        update(&mut th, &y, &s, 1.0, &p, &nominal);
        for (i, v) in th.iter().enumerate() {
            let (lo, hi) = p.bounds(i, &nominal);
            assert!(*v >= lo && *v <= hi, "θ{} = {v}", i + 1);
        }
        assert!(inertia_is_physical(&th, &nominal));
    }

    #[test]
    fn an_unphysical_inertia_step_is_not_taken() {
        let p = AdaptParams::default();
        let nominal = parameters(&Robot::default());
        // θ = (4.0, 1.8, 1.28): det M = 5.12 − 1.6384 − 3.24 > 0.1·det of the nominal
        let mut th = nominal;
        th[1] = 1.8;
        assert!(inertia_is_physical(&th, &nominal));
        // a step of +0.1 on θ2 (det < 0) and of +1 on θ4, within their boxes
        let mut rows = [[0.0; N]; 2];
        rows[0][1] = 1.0;
        rows[0][3] = 1.0;
        let y = Regressor { rows };
        let s = Vector2::new(0.1 / (1e-3 * p.gain_inertia), 0.0);
        let step = Vector2::new(s[0], 0.0);
        let before = th;
        update(&mut th, &y, &step, 1e-3, &p, &nominal);
        assert_eq!(th[..3], before[..3], "the inertial step is refused");
        assert!(th[3] > before[3], "the gravity parameter still adapts");
    }
}
