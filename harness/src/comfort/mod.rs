//! Ride comfort beyond the plain RMS (J5): the EN 12299 / ISO 2631-1 `W_d`
//! weighted lateral acceleration and Sperling's ride index `W_z`, each from
//! a sampled time series and from a one-sided PSD (for the spectral
//! evaluator), and EN 12299's continuous comfort and 95th-percentile
//! lateral index ([`en12299`]).
//!
//! Accelerations are in m/s², frequencies in Hz, PSDs in (m/s²)²/Hz.

pub mod en12299;
pub mod sperling;
pub mod wd;

use std::fmt;

pub use sperling::{plan_sperling, sperling_weighting, sperling_wz, sperling_wz_from_psd, sperling_wz_sine, Direction, SPERLING_BAND};
pub use wd::{wd_gain, wd_response, wd_rms, wd_rms_from_psd, wd_weighted, WdFilter};

/// Why a comfort value could not be computed.
#[derive(Debug, Clone, PartialEq)]
pub enum ComfortError {
    SampleRate(f64),
    /// Fewer samples than the measure needs.
    TooFewSamples {
        found: usize,
        needed: usize,
    },
    /// A sample that is NaN or infinite.
    NotFinite {
        index: usize,
    },
    PsdLength {
        frequency: usize,
        density: usize,
    },
    /// A frequency that is negative, non-finite or not above the previous one.
    PsdFrequency {
        index: usize,
        value: f64,
    },
    /// A density that is negative or non-finite.
    PsdDensity {
        index: usize,
        value: f64,
    },
}

impl fmt::Display for ComfortError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ComfortError::SampleRate(r) => write!(f, "sample rate {r} Hz must be finite and positive"),
            ComfortError::TooFewSamples { found, needed } => {
                write!(f, "{found} samples given; this comfort measure needs at least {needed}")
            }
            ComfortError::NotFinite { index } => write!(f, "sample {index} is not a finite number"),
            ComfortError::PsdLength { frequency, density } => {
                write!(f, "PSD has {frequency} frequencies but {density} densities; it needs equally many, at least 2")
            }
            ComfortError::PsdFrequency { index, value } => write!(
                f,
                "PSD frequency {index} is {value} Hz; frequencies must be finite, non-negative and strictly increasing"
            ),
            ComfortError::PsdDensity { index, value } => {
                write!(f, "PSD density {index} is {value}; densities must be finite and non-negative")
            }
        }
    }
}

impl std::error::Error for ComfortError {}

/// At least `needed` samples (and one), all finite.
fn check_samples(samples: &[f64], needed: usize) -> Result<(), ComfortError> {
    let needed = needed.max(1);
    if samples.len() < needed {
        return Err(ComfortError::TooFewSamples { found: samples.len(), needed });
    }
    match samples.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(ComfortError::NotFinite { index }),
        None => Ok(()),
    }
}

/// Equal lengths ≥ 2, frequencies finite, ≥ 0, strictly increasing, densities finite, ≥ 0.
fn check_psd(frequency: &[f64], density: &[f64]) -> Result<(), ComfortError> {
    if frequency.len() != density.len() || frequency.len() < 2 {
        return Err(ComfortError::PsdLength { frequency: frequency.len(), density: density.len() });
    }
    for (index, &value) in frequency.iter().enumerate() {
        if !value.is_finite() || value < 0.0 || (index > 0 && value <= frequency[index - 1]) {
            return Err(ComfortError::PsdFrequency { index, value });
        }
    }
    match density.iter().position(|g| !g.is_finite() || *g < 0.0) {
        Some(index) => Err(ComfortError::PsdDensity { index, value: density[index] }),
        None => Ok(()),
    }
}

/// Trapezoidal `∫ g df` over the grid, restricted to `band` when given
/// (the integrand interpolated linearly at the band edges).
fn integrate_psd(frequency: &[f64], g: &[f64], band: Option<(f64, f64)>) -> f64 {
    let (lo, hi) = band.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
    let mut sum = 0.0;
    for i in 0..frequency.len() - 1 {
        let (f0, f1) = (frequency[i], frequency[i + 1]);
        let (a, b) = (f0.max(lo), f1.min(hi));
        if a >= b {
            continue;
        }
        let at = |f: f64| g[i] + (g[i + 1] - g[i]) * (f - f0) / (f1 - f0);
        sum += 0.5 * (at(a) + at(b)) * (b - a);
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn band_limited_trapezoid_is_exact_for_linear_integrands() {
        let f = [0.0, 1.0, 2.0, 4.0];
        let g: Vec<f64> = f.iter().map(|x| 3.0 * x + 1.0).collect();
        // ∫_{0.5}^{3} (3f + 1) df = 1.5 (9 − 0.25) + 2.5.
        let exact = 1.5 * (9.0 - 0.25) + 2.5;
        assert!((integrate_psd(&f, &g, Some((0.5, 3.0))) - exact).abs() < 1e-12);
        assert!((integrate_psd(&f, &g, None) - (1.5 * 16.0 + 4.0)).abs() < 1e-12);
    }

    #[test]
    fn bad_psds_are_refused() {
        assert_eq!(check_psd(&[0.0], &[1.0]), Err(ComfortError::PsdLength { frequency: 1, density: 1 }));
        assert_eq!(check_psd(&[0.0, 0.0], &[1.0, 1.0]), Err(ComfortError::PsdFrequency { index: 1, value: 0.0 }));
        assert_eq!(check_psd(&[0.0, 1.0], &[1.0, -1.0]), Err(ComfortError::PsdDensity { index: 1, value: -1.0 }));
    }
}
