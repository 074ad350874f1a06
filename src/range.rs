//! The values a parameter may take, as plain data: both the checks of a model's parameters and
//! the `min`/`max` of its modelDescription.xml read it.

use std::fmt;

/// One end of a [`Range`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    Unbounded,
    /// The value itself is allowed.
    Closed(f64),
    /// Only values beyond it are allowed.
    Open(f64),
}

/// The values a parameter may take; every parameter must also be a finite number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub lower: Bound,
    pub upper: Bound,
}

impl Range {
    /// Any finite number.
    pub const ANY: Range = Range {
        lower: Bound::Unbounded,
        upper: Bound::Unbounded,
    };

    /// (lo, ∞)
    pub const fn above(lo: f64) -> Range {
        Range {
            lower: Bound::Open(lo),
            upper: Bound::Unbounded,
        }
    }

    /// [lo, ∞)
    pub const fn at_least(lo: f64) -> Range {
        Range {
            lower: Bound::Closed(lo),
            upper: Bound::Unbounded,
        }
    }

    /// (lo, hi)
    pub const fn open(lo: f64, hi: f64) -> Range {
        Range {
            lower: Bound::Open(lo),
            upper: Bound::Open(hi),
        }
    }

    /// (lo, hi]
    pub const fn open_closed(lo: f64, hi: f64) -> Range {
        Range {
            lower: Bound::Open(lo),
            upper: Bound::Closed(hi),
        }
    }

    /// [lo, hi]
    pub const fn closed(lo: f64, hi: f64) -> Range {
        Range {
            lower: Bound::Closed(lo),
            upper: Bound::Closed(hi),
        }
    }

    pub fn contains(&self, v: f64) -> bool {
        let above = match self.lower {
            Bound::Unbounded => true,
            Bound::Closed(lo) => v >= lo,
            Bound::Open(lo) => v > lo,
        };
        let below = match self.upper {
            Bound::Unbounded => true,
            Bound::Closed(hi) => v <= hi,
            Bound::Open(hi) => v < hi,
        };
        v.is_finite() && above && below
    }

    /// The smallest value the range admits or approaches, as modelDescription.xml's `min`
    /// (which is inclusive: for an open end it is the weaker, still true, statement).
    pub const fn min(&self) -> Option<f64> {
        match self.lower {
            Bound::Unbounded => None,
            Bound::Closed(v) | Bound::Open(v) => Some(v),
        }
    }

    /// See [`Range::min`].
    pub const fn max(&self) -> Option<f64> {
        match self.upper {
            Bound::Unbounded => None,
            Bound::Closed(v) | Bound::Open(v) => Some(v),
        }
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.lower, self.upper) {
            (Bound::Unbounded, Bound::Unbounded) => write!(f, "must be finite"),
            (Bound::Open(lo), Bound::Unbounded) => write!(f, "must be a finite number > {lo}"),
            (Bound::Closed(lo), Bound::Unbounded) => write!(f, "must be a finite number >= {lo}"),
            (Bound::Unbounded, Bound::Open(hi)) => write!(f, "must be a finite number < {hi}"),
            (Bound::Unbounded, Bound::Closed(hi)) => write!(f, "must be a finite number <= {hi}"),
            (lo, hi) => {
                let (l, lv) = match lo {
                    Bound::Open(v) => ('(', v),
                    Bound::Closed(v) => ('[', v),
                    Bound::Unbounded => ('(', f64::NEG_INFINITY),
                };
                let (h, hv) = match hi {
                    Bound::Open(v) => (')', v),
                    Bound::Closed(v) => (']', v),
                    Bound::Unbounded => (')', f64::INFINITY),
                };
                write!(f, "must lie in {l}{lv}, {hv}{h}")
            }
        }
    }
}
