//! Integration windows, in mesh periods.

use serde::{Deserialize, Serialize};

use crate::model::limits::{SAMPLED_PERIODS, STEPS_PER_PERIOD, TRANSIENT_PERIODS};
use crate::model::Range;

/// How long to integrate, in mesh periods T = 2π/Ω.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Window {
    /// Mesh periods discarded as transient before sampling.
    pub transient_periods: u32,
    /// Mesh periods sampled (Poincaré section, spectrum, LLE).
    pub sampled_periods: u32,
    /// RK4 steps per mesh period (the section is sampled exactly at τ = kT).
    pub steps_per_period: u32,
    /// Mesh periods of the waveform and phase portrait returned for drawing.
    pub waveform_periods: u32,
}

impl Default for Window {
    fn default() -> Self {
        Self {
            transient_periods: 300,
            sampled_periods: 100,
            steps_per_period: 256,
            waveform_periods: 20,
        }
    }
}

/// A window outside the limits of `model::limits`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WindowError {
    /// Steps per period outside [`STEPS_PER_PERIOD`].
    StepsPerPeriod(u32),
    /// Sampled periods outside [`SAMPLED_PERIODS`].
    SampledPeriods(u32),
    /// Transient periods outside [`TRANSIENT_PERIODS`].
    TransientPeriods(u32),
    /// More waveform periods than sampled ones.
    WaveformPeriods {
        /// Asked for.
        waveform: u32,
        /// Sampled.
        sampled: u32,
    },
}

impl std::fmt::Display for WindowError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            WindowError::StepsPerPeriod(n) => {
                write!(f, "steps per period must be in {STEPS_PER_PERIOD}, got {n}")
            }
            WindowError::SampledPeriods(n) => {
                write!(f, "sampled periods must be in {SAMPLED_PERIODS}, got {n}")
            }
            WindowError::TransientPeriods(n) => write!(
                f,
                "transient periods must be at most {}, got {n}",
                TRANSIENT_PERIODS.high
            ),
            WindowError::WaveformPeriods { waveform, sampled } => write!(
                f,
                "waveform periods ({waveform}) must not exceed sampled periods ({sampled})"
            ),
        }
    }
}

impl std::error::Error for WindowError {}

fn within(range: Range, n: u32) -> bool {
    range.contains(n as f64)
}

/// A value continued from the previous value's settled quasi-periodic or chaotic motion
/// discards this fraction, 1/3, of the transient ([`Window::continued_transient_periods`]).
pub const CONTINUED_TRANSIENT_DIVISOR: u32 = 3;

impl Window {
    /// Mesh periods discarded before sampling a value of a continuation that starts from the
    /// previous value's settled motion (one grid step of the swept parameter away): a third of
    /// [`transient_periods`](Self::transient_periods), rounded up. A start from rest, or from
    /// an orbit that ended or lost stability here, discards the whole transient.
    pub fn continued_transient_periods(&self) -> u32 {
        self.transient_periods.div_ceil(CONTINUED_TRANSIENT_DIVISOR)
    }

    /// Within `model::limits` ([`STEPS_PER_PERIOD`], [`SAMPLED_PERIODS`],
    /// [`TRANSIENT_PERIODS`]) and waveform ≤ sampled.
    pub fn validate(&self) -> Result<(), WindowError> {
        if !within(STEPS_PER_PERIOD, self.steps_per_period) {
            return Err(WindowError::StepsPerPeriod(self.steps_per_period));
        }
        if !within(SAMPLED_PERIODS, self.sampled_periods) {
            return Err(WindowError::SampledPeriods(self.sampled_periods));
        }
        if !within(TRANSIENT_PERIODS, self.transient_periods) {
            return Err(WindowError::TransientPeriods(self.transient_periods));
        }
        if self.waveform_periods > self.sampled_periods {
            return Err(WindowError::WaveformPeriods {
                waveform: self.waveform_periods,
                sampled: self.sampled_periods,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_are_the_named_ranges() {
        let ok = Window::default();
        assert_eq!(ok.validate(), Ok(()));
        let w = |steps, sampled, transient| Window {
            steps_per_period: steps,
            sampled_periods: sampled,
            transient_periods: transient,
            waveform_periods: 0,
        };
        assert!(w(8, 4, 0).validate().is_ok());
        assert!(w(65_536, 100_000, 1_000_000).validate().is_ok());
        assert_eq!(w(7, 4, 0).validate(), Err(WindowError::StepsPerPeriod(7)));
        assert_eq!(
            w(8, 3, 0).validate().unwrap_err().to_string(),
            "sampled periods must be in [4, 100000], got 3"
        );
        assert_eq!(
            w(8, 4, 1_000_001).validate().unwrap_err().to_string(),
            "transient periods must be at most 1000000, got 1000001"
        );
    }
}
