//! One interval type for every range check of the crate (controls, sweeps, windows, limits).

use std::fmt;

use serde::{Deserialize, Serialize};

/// A closed or open end of a [`Range`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum End {
    /// The bound itself is allowed (`[` or `]`).
    Closed,
    /// The bound itself is not allowed (`(` or `)`).
    Open,
}

/// An interval of allowed values, e.g. `[0, 20]` or `(0, 1e-2]`. Only finite values are ever
/// inside, whatever the bounds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Range {
    /// Lower bound.
    pub low: f64,
    /// Whether `low` itself is allowed.
    pub low_end: End,
    /// Upper bound.
    pub high: f64,
    /// Whether `high` itself is allowed.
    pub high_end: End,
}

/// A value outside its [`Range`]: the value and the range, for a one-line message.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutOfRange {
    /// The rejected value.
    pub value: f64,
    /// The range it missed.
    pub range: Range,
}

impl fmt::Display for OutOfRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} is outside the allowed range {}",
            self.value, self.range
        )
    }
}

impl std::error::Error for OutOfRange {}

impl Range {
    /// `[low, high]`.
    pub const fn closed(low: f64, high: f64) -> Self {
        Self {
            low,
            low_end: End::Closed,
            high,
            high_end: End::Closed,
        }
    }

    /// `(low, high]`.
    pub const fn open_closed(low: f64, high: f64) -> Self {
        Self {
            low,
            low_end: End::Open,
            high,
            high_end: End::Closed,
        }
    }

    /// `(low, high)`.
    pub const fn open(low: f64, high: f64) -> Self {
        Self {
            low,
            low_end: End::Open,
            high,
            high_end: End::Open,
        }
    }

    /// `[low, high]` over counts (integers are exact in f64 up to 2^53).
    pub const fn counts(low: usize, high: usize) -> Self {
        Self::closed(low as f64, high as f64)
    }

    /// Whether `value` is finite and inside.
    pub fn contains(&self, value: f64) -> bool {
        let above = match self.low_end {
            End::Closed => value >= self.low,
            End::Open => value > self.low,
        };
        let below = match self.high_end {
            End::Closed => value <= self.high,
            End::Open => value < self.high,
        };
        value.is_finite() && above && below
    }

    /// `value` if inside, else the error naming value and range.
    pub fn check(&self, value: f64) -> Result<f64, OutOfRange> {
        if self.contains(value) {
            Ok(value)
        } else {
            Err(OutOfRange {
                value,
                range: *self,
            })
        }
    }

    /// A count if inside (counts are compared as f64; exact below 2^53).
    pub fn check_count(&self, count: usize) -> Result<usize, OutOfRange> {
        self.check(count as f64).map(|_| count)
    }
}

impl fmt::Display for Range {
    /// `[0, 20]`, `(0, 5]`, … (bounds in Rust's shortest round-trip form).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let open = match self.low_end {
            End::Closed => '[',
            End::Open => '(',
        };
        let close = match self.high_end {
            End::Closed => ']',
            End::Open => ')',
        };
        write!(f, "{open}{}, {}{close}", self.low, self.high)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_are_respected() {
        let r = Range::open_closed(0.0, 5.0);
        assert!(!r.contains(0.0));
        assert!(r.contains(1e-300));
        assert!(r.contains(5.0));
        assert!(!r.contains(5.0 + 1e-12));
        let c = Range::closed(0.0, 20.0);
        assert!(c.contains(0.0) && c.contains(20.0));
        assert!(!c.contains(-1e-300));
    }

    #[test]
    fn non_finite_values_are_never_inside() {
        let all = Range::closed(f64::NEG_INFINITY, f64::INFINITY);
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(!all.contains(v), "{v}");
            assert!(all.check(v).is_err());
        }
    }

    #[test]
    fn display_shows_the_ends() {
        assert_eq!(Range::open_closed(0.0, 5.0).to_string(), "(0, 5]");
        assert_eq!(Range::closed(0.05, 5.0).to_string(), "[0.05, 5]");
        assert_eq!(
            Range::closed(0.0, 1.0).check(2.0).unwrap_err().to_string(),
            "2 is outside the allowed range [0, 1]"
        );
        assert_eq!(Range::counts(8, 65_536).check_count(8), Ok(8));
        assert!(Range::counts(8, 65_536).check_count(7).is_err());
    }
}
