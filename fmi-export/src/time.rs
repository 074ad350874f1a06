//! When two times are the same communication point, for both faces.

/// How far a communication point may lie from where the last step ended and still count as
/// the same instant. Masters compute points as `start + k·h` or by summing `h`; either way
/// the value differs from ours by a few ulps (≈ 2e-16 relative) per step, and since each
/// step adopts the master's own `t`, errors do not accumulate on our side. 1e-9 relative
/// (absolute below 1 s) leaves six orders of magnitude for that rounding, even for a master
/// that sums 10⁶ steps independently, and is still far below any step a master could skip
/// by mistake (at t = 280 s: 2.8e-7 s against h = 1e-3 s).
pub(crate) fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}
