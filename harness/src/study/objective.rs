//! The spectral J5 objective: the steady RMS carbody lateral acceleration on
//! a stationary track spectrum, from the model's frequency response
//! (`railvehicle::spectral`), in a fraction of a millisecond per vehicle.
//!
//! The band is the spectrum's spatial waveband seen at the vehicle's speed:
//! wavelengths `[λ_min, λ_max]` become `[V/λ_max, V/λ_min]` Hz, and the
//! spatial PSD `S_f` becomes `S_t(f) = S_f(f/V)/V` (TRACK.md). A time-domain
//! run on a record synthesised from the same spectrum converges to it.

use railvehicle::spectral::{Accuracy, FrequencyResponse, SpectralError};
use railvehicle::stability::{max_real_eigenvalue, INSTABILITY_THRESHOLD};
use railvehicle::{Parameters, Vehicle};

use super::criterion::Measure;
use crate::comfort::wd::wd_gain;
use crate::reproduce::steady_tgamma_in;
use crate::track::TrackSpectrum;

/// J5 of a vehicle on a band-limited track spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpectralJ5 {
    pub track: TrackSpectrum,
    pub accuracy: Accuracy,
}

impl SpectralJ5 {
    /// At the default quadrature accuracy (1e-7 relative on J5²).
    pub fn new(track: TrackSpectrum) -> SpectralJ5 {
        SpectralJ5 { track, accuracy: Accuracy::default() }
    }

    /// J5 [m/s²] of the vehicle `p` at its speed; an unstable vehicle is an error.
    pub fn j5(&self, p: &Parameters) -> Result<f64, SpectralError> {
        // Times 1.0: exact, so J5 is the unweighted integral to the bit.
        self.weighted_rms(p, |_| 1.0)
    }

    /// The EN 12299 lateral comfort [m/s²]: the RMS of `carbody.ay` weighted
    /// with `W_d` (ISO 2631-1, the filter of [`crate::comfort::wd`]), from
    /// the same frequency response with the PSD times `|W_d(f)|²`.
    pub fn wd_rms(&self, p: &Parameters) -> Result<f64, SpectralError> {
        self.weighted_rms(p, |f| wd_gain(f).powi(2))
    }

    /// The RMS of `carbody.ay` with its PSD times `weight(f)` (f in Hz).
    fn weighted_rms(&self, p: &Parameters, weight: impl Fn(f64) -> f64) -> Result<f64, SpectralError> {
        let vehicle = Vehicle::new(p);
        let response = FrequencyResponse::carbody_acceleration(&vehicle)?;
        let v = p.speed();
        let (f_lo, f_hi) = self.track.band.time_frequencies(v);
        // The uncut spectrum inside the band: the quadrature never leaves it,
        // and the band test at its very edges would only add round-off doubt.
        let spectrum = self.track.spectrum;
        let psd = |f: f64| spectrum.time_density(f, v) * weight(f);
        Ok(response.mean_square(psd, f_lo, f_hi, &self.accuracy)?.rms())
    }

    /// The optimiser's cost: J5, or `+∞` for a vehicle without one (unstable).
    /// It screens stability itself (the Schur form it needs anyway gives the
    /// eigenvalues), so an optimisation with it can skip the separate screen.
    pub fn cost(&self, p: &Parameters) -> f64 {
        self.j5(p).unwrap_or(f64::INFINITY)
    }
}

/// The measures of [`super::criterion::Measure`] without a time-domain run:
/// J5 and the EN 12299 comfort on a track spectrum, Tγ steady in a curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpectralMeasures {
    pub j5: SpectralJ5,
    /// The curve of the Tγ measure: radius [m], cant [rad].
    pub curve: (f64, f64),
}

impl SpectralMeasures {
    /// The measure of `p`; NaN (no cost) for an unstable vehicle or one without a steady curving state.
    pub fn measure(&self, p: &Parameters, m: Measure) -> f64 {
        let value = match m {
            Measure::J5 => self.j5.j5(p),
            Measure::En12299 => self.j5.wd_rms(p),
            Measure::Tgamma => {
                // Steady Tγ exists for an unstable vehicle too: screen it, as the other measures do.
                return match max_real_eigenvalue(&Vehicle::new(p)) {
                    Ok(l) if l <= INSTABILITY_THRESHOLD => steady_tgamma_in(p, self.curve.0, self.curve.1),
                    _ => f64::NAN,
                };
            }
        };
        value.unwrap_or(f64::NAN)
    }
}
