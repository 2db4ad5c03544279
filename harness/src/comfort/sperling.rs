//! Sperling's ride index `W_z` (ride comfort, "Wertungsziffer").
//!
//! For one sinusoid of amplitude `a` [cm/s²] at frequency `f` [Hz],
//! `W_z = (a³ B(f)³)^(1/10) = (a B(f))^0.3`, with the comfort weighting
//!
//! `B_vertical(f) = 0.588 · sqrt( (1.911 f² + (0.25 f²)²) / ((1 − 0.277 f²)² + (1.563 f − 0.0368 f³)²) )`
//!
//! and `B_lateral = 1.25 · B_vertical` (Sperling's horizontal weighting;
//! Garg & Dukkipati, *Dynamics of Railway Vehicle Systems*, Academic Press
//! 1984, ch. 12; Forstberg, *Ride comfort and motion sickness in tilting
//! trains*, KTH 2000). `B³` is the rational-function fit of Sperling's
//! original `0.896¹⁰ F(f)/f` (`W = 0.896 (b³ F(f)/f)^(1/10)`), so the two
//! forms agree; some codes round `1.25 · 0.588` to 0.737, 0.08 % in `W_z`.
//!
//! # Many frequencies: the quadratic ("energy") form
//!
//! A spectrum is rated as `W_z = (Σ_i a_i² B(f_i)²)^0.15`, i.e. from a
//! one-sided PSD `G` [(cm/s²)²/Hz], `W_z = (2 ∫ G B² df)^0.15` (the `2`
//! turns mean square into squared amplitude, as Sperling's `a` is an
//! amplitude), over 0.5–30 Hz. For one sine it is exactly the formula
//! above. The alternative cubic sum of per-line values, `(Σ a_i³ B_i³)^0.1`,
//! changes with the record length for a random signal (each line's
//! amplitude scales with the square root of the resolution, so the sum
//! with its 1.5th power), which is why PSD-based evaluations use the
//! quadratic form; it is the one used here for time series as well.

use std::collections::VecDeque;
use std::sync::{Arc, Mutex};

use realfft::{RealFftPlanner, RealToComplex};

use super::{check_psd, check_samples, integrate_psd, ComfortError};

/// The frequency band Sperling's index is evaluated over [Hz].
pub const SPERLING_BAND: (f64, f64) = (0.5, 30.0);

/// Which of Sperling's weightings applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// Lateral (horizontal) acceleration: `1.25 · B_vertical`.
    Lateral,
    /// Vertical acceleration.
    Vertical,
}

/// Sperling's comfort weighting `B(f)` at frequency `f` [Hz] (for
/// acceleration in cm/s²).
pub fn sperling_weighting(f: f64, direction: Direction) -> f64 {
    let f2 = f * f;
    let num = 1.911 * f2 + (0.25 * f2).powi(2);
    let den = (1.0 - 0.277 * f2).powi(2) + (1.563 * f - 0.0368 * f2 * f).powi(2);
    let vertical = 0.588 * (num / den).sqrt();
    match direction {
        Direction::Vertical => vertical,
        Direction::Lateral => 1.25 * vertical,
    }
}

/// `W_z` of one sinusoid of `amplitude` [m/s²] at `frequency` [Hz]: the
/// closed form `(100 a B(f))^0.3`.
pub fn sperling_wz_sine(amplitude: f64, frequency: f64, direction: Direction) -> f64 {
    (100.0 * amplitude.abs() * sperling_weighting(frequency, direction)).powf(0.3)
}

/// `W_z` of an acceleration record `samples` [m/s²] at `sample_rate` [Hz],
/// from its DFT over 0.5–30 Hz (cut at Nyquist when the rate is below
/// 60 Hz). The record must last at least 2 s, one period of 0.5 Hz.
pub fn sperling_wz(samples: &[f64], sample_rate: f64, direction: Direction) -> Result<f64, ComfortError> {
    if !(sample_rate.is_finite() && sample_rate > 0.0) {
        return Err(ComfortError::SampleRate(sample_rate));
    }
    let needed = (sample_rate / SPERLING_BAND.0).ceil() as usize;
    check_samples(samples, needed)?;
    let n = samples.len();
    let mean = samples.iter().sum::<f64>() / n as f64;
    let fft = forward_plan(n);
    let mut buffer: Vec<f64> = samples.iter().map(|x| x - mean).collect();
    let mut spectrum = fft.make_output_vec();
    fft.process(&mut buffer, &mut spectrum).expect("buffers are the plan's own");

    let df = sample_rate / n as f64;
    let mut sum = 0.0;
    for (k, c) in spectrum.iter().enumerate().skip(1) {
        let f = k as f64 * df;
        if f < SPERLING_BAND.0 || f > SPERLING_BAND.1 {
            continue;
        }
        // Amplitude of line k [cm/s²]: 2|X_k|/N, except at Nyquist (no twin).
        let twin = if n % 2 == 0 && k == n / 2 { 1.0 } else { 2.0 };
        let a = 100.0 * twin * c.norm() / n as f64;
        sum += (a * sperling_weighting(f, direction)).powi(2);
    }
    Ok(sum.powf(0.15))
}

/// Plans kept for [`forward_plan`]: studies rate run after run of one length.
const PLANS_KEPT: usize = 4;

/// The real FFT of length `n`, from the few last planned. Planning is most of
/// the work for lengths with a large prime factor (a run of 161,290 steps has
/// 161,291 = 13 · 19 · 653 samples: 3x the transform itself), and a study's
/// runs all have one length.
fn forward_plan(n: usize) -> Arc<dyn RealToComplex<f64>> {
    static PLANS: Mutex<VecDeque<Arc<dyn RealToComplex<f64>>>> = Mutex::new(VecDeque::new());
    // A panic elsewhere while holding the lock leaves the plans as they were: still usable.
    let mut plans = PLANS.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some(i) = plans.iter().position(|p| p.len() == n) {
        let plan = plans.remove(i).expect("found above");
        plans.push_front(plan.clone());
        return plan;
    }
    let plan = RealFftPlanner::<f64>::new().plan_fft_forward(n);
    plans.truncate(PLANS_KEPT - 1);
    plans.push_front(plan.clone());
    plan
}

/// Plans the FFT [`sperling_wz`] takes of a record of `samples`, ahead of
/// the record (on another core while a run computes it).
pub fn plan_sperling(samples: usize) {
    forward_plan(samples);
}

/// `W_z` of a stationary acceleration given by its one-sided PSD `density`
/// [(m/s²)²/Hz] on the grid `frequency` [Hz]: `(2 ∫ G B² df)^0.15` over
/// 0.5–30 Hz (G in (cm/s²)²/Hz), trapezoidal with the band edges interpolated.
pub fn sperling_wz_from_psd(frequency: &[f64], density: &[f64], direction: Direction) -> Result<f64, ComfortError> {
    check_psd(frequency, density)?;
    let weighted: Vec<f64> =
        frequency.iter().zip(density).map(|(&f, &g)| 1e4 * g * sperling_weighting(f, direction).powi(2)).collect();
    Ok((2.0 * integrate_psd(frequency, &weighted, Some(SPERLING_BAND))).powf(0.15))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A kept plan gives the bits of a fresh one, whichever lengths came between.
    #[test]
    fn kept_plans_give_the_bits_of_fresh_ones() {
        let record = |n: usize| -> Vec<f64> { (0..n).map(|i| ((i * 7919 % 1013) as f64 - 506.0) * 1e-3).collect() };
        let fresh = |x: &[f64]| {
            let fft = RealFftPlanner::<f64>::new().plan_fft_forward(x.len());
            let (mut buffer, mut spectrum) = (x.to_vec(), fft.make_output_vec());
            fft.process(&mut buffer, &mut spectrum).unwrap();
            spectrum
        };
        for n in [2001, 2000, 3001, 2001, 4001, 5001, 6001, 2000, 2001] {
            let x = record(n);
            let fft = forward_plan(n);
            assert_eq!(fft.len(), n);
            let (mut buffer, mut spectrum) = (x.clone(), fft.make_output_vec());
            fft.process(&mut buffer, &mut spectrum).unwrap();
            assert_eq!(spectrum, fresh(&x), "n = {n}");
        }
        let x = record(2001);
        assert_eq!(sperling_wz(&x, 1000.0, Direction::Lateral), sperling_wz(&x, 1000.0, Direction::Lateral));
    }

    /// `B³ ≈ 0.896¹⁰ F(f)/f` with Sperling's vertical `F(f) = 0.325 f²` (0.5–5.9 Hz).
    #[test]
    fn weighting_fits_sperlings_correction_factor() {
        for f in [1.0, 2.0, 4.0] {
            let b3 = sperling_weighting(f, Direction::Vertical).powi(3);
            let sperling = 0.896_f64.powi(10) * 0.325 * f * f / f;
            assert!((b3 / sperling - 1.0).abs() < 0.1, "f = {f}: {b3} vs {sperling}");
        }
    }
}
