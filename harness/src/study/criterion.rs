//! What `railsim optimise --objective` minimises: one measure of the vehicle
//! (J5, the EN 12299 lateral comfort, Tγ), or a weighted sum of measures,
//! each divided by the baseline vehicle's value so that terms of different
//! units add up (`0.7*j5+0.3*tgamma`: 0.7 J5/J5₀ + 0.3 Tγ/Tγ₀).

use std::fmt;

/// A measure of a vehicle the optimiser can minimise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Measure {
    /// RMS carbody lateral acceleration [m/s²] (the paper's comfort index).
    J5,
    /// EN 12299 lateral comfort: the `W_d`-weighted RMS of `carbody.ay` [m/s²].
    En12299,
    /// Wear number Tγ [N]: steady in a curve (spectral), max |Tγ| over a run (time domain).
    Tgamma,
}

impl Measure {
    pub const ALL: [Measure; 3] = [Measure::J5, Measure::En12299, Measure::Tgamma];

    /// The name `--objective` takes.
    pub fn name(self) -> &'static str {
        match self {
            Measure::J5 => "j5",
            Measure::En12299 => "en12299",
            Measure::Tgamma => "tgamma",
        }
    }

    pub fn unit(self) -> &'static str {
        match self {
            Measure::J5 | Measure::En12299 => "m/s²",
            Measure::Tgamma => "N",
        }
    }

    fn named(name: &str) -> Option<Measure> {
        Measure::ALL.into_iter().find(|m| m.name().eq_ignore_ascii_case(name))
    }
}

impl fmt::Display for Measure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A parsed `--objective`: terms `weight * measure`.
#[derive(Debug, Clone, PartialEq)]
pub struct Criterion {
    pub terms: Vec<(f64, Measure)>,
    /// The expression as given (for the output).
    pub text: String,
}

fn allowed() -> String {
    let names: Vec<&str> = Measure::ALL.iter().map(|m| m.name()).collect();
    format!("allowed are {} or a weighted sum such as 0.7*j5+0.3*tgamma", names.join(", "))
}

impl Criterion {
    /// J5 alone, the paper's objective.
    pub fn j5() -> Criterion {
        Criterion { terms: vec![(1.0, Measure::J5)], text: "j5".into() }
    }

    /// Parses `j5`, `en12299`, `tgamma` or `W*NAME+W*NAME…` (weights finite
    /// and ≥ 0, not all 0; each measure at most once). Errors name the term.
    pub fn parse(text: &str) -> Result<Criterion, String> {
        let mut terms: Vec<(f64, Measure)> = Vec::new();
        if text.trim().is_empty() {
            return Err(format!("empty; {}", allowed()));
        }
        for raw in text.split('+') {
            let term = raw.trim();
            let (weight, name) = match term.split_once('*') {
                Some((w, n)) => {
                    let w = w.trim();
                    let weight = w.parse::<f64>().ok().filter(|w| w.is_finite() && *w >= 0.0).ok_or_else(|| format!("term \"{term}\": weight \"{w}\" is not a number ≥ 0; {}", allowed()))?;
                    (weight, n.trim())
                }
                None => (1.0, term),
            };
            let measure = Measure::named(name).ok_or_else(|| format!("term \"{term}\": \"{name}\" is no measure; {}", allowed()))?;
            if terms.iter().any(|(_, m)| *m == measure) {
                return Err(format!("term \"{term}\": {measure} appears twice; {}", allowed()));
            }
            terms.push((weight, measure));
        }
        if terms.iter().all(|(w, _)| *w == 0.0) {
            return Err(format!("every weight is 0: nothing to minimise; {}", allowed()));
        }
        Ok(Criterion { terms, text: text.trim().to_string() })
    }

    /// A single measure with weight 1 is minimised as it is (in its unit);
    /// anything else is a sum normalised by the baseline.
    pub fn single(&self) -> Option<Measure> {
        match self.terms[..] {
            [(w, m)] if w == 1.0 => Some(m),
            _ => None,
        }
    }

    /// The measures the criterion needs, in term order.
    pub fn measures(&self) -> Vec<Measure> {
        self.terms.iter().map(|&(_, m)| m).collect()
    }

    /// The criterion from the measures' `values` (in [`Self::measures`]
    /// order) and the baseline's: `Σ wᵢ vᵢ / bᵢ`, or the value itself for a
    /// single measure. A term of weight 0 is left out (its value may be
    /// anything, even missing).
    pub fn combine(&self, values: &[f64], baseline: &[f64]) -> f64 {
        if self.single().is_some() {
            return values[0];
        }
        self.terms.iter().zip(values.iter().zip(baseline)).filter(|((w, _), _)| *w != 0.0).map(|((w, _), (v, b))| w * v / b).sum()
    }

    /// The label of the table's value column.
    pub fn label(&self) -> String {
        match self.single() {
            Some(Measure::J5) => "J5 (m/s²)".into(),
            Some(Measure::En12299) => "EN 12299 Wd RMS (m/s²)".into(),
            Some(Measure::Tgamma) => "Tgamma (N)".into(),
            None => format!("{} (each term / baseline)", self.text),
        }
    }

    /// The column key of the CSV and JSON (`j5`, `en12299`, `tgamma`, `objective`).
    pub fn key(&self) -> &'static str {
        self.single().map_or("objective", Measure::name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sums_parse_and_normalise_by_the_baseline() {
        let c = Criterion::parse(" 0.7*j5 + 0.3*TGAMMA").unwrap();
        assert_eq!(c.terms, vec![(0.7, Measure::J5), (0.3, Measure::Tgamma)]);
        assert!((c.combine(&[0.2, 6.0], &[0.1, 3.0]) - 2.0).abs() < 1e-15);
        assert_eq!(Criterion::parse("en12299").unwrap().combine(&[0.05], &[0.1]), 0.05);
        // Weight 1 on one measure, 0 on another: the measure over its baseline, the other ignored.
        assert_eq!(Criterion::parse("1*j5+0*tgamma").unwrap().combine(&[0.2, f64::NAN], &[0.1, 3.0]), 2.0);
    }

    #[test]
    fn errors_name_the_term_and_the_allowed_names() {
        for (text, says) in [
            ("j6", "term \"j6\": \"j6\" is no measure; allowed are j5, en12299, tgamma"),
            ("0.5*j5+x*tgamma", "term \"x*tgamma\": weight \"x\""),
            ("-1*j5", "weight \"-1\""),
            ("j5+j5", "j5 appears twice"),
            ("0*j5", "every weight is 0"),
            ("j5+", "term \"\""),
            ("", "empty"),
        ] {
            let e = Criterion::parse(text).unwrap_err();
            assert!(e.contains(says), "{text}: {e}");
        }
    }
}
