//! One FMU's description: its identity, capabilities and variable table. The
//! table is the single source of the XML, the value-reference dispatch, the
//! GUID and the documentation.

use std::fmt;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    /// A continuous state or a state derivative (Model Exchange): read, never set.
    Local,
}

impl Causality {
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Type {
    Real,
    Integer,
    Boolean,
    /// Parameters only: text, set whole with `fmi2SetString`.
    String,
}

impl Type {
    pub fn as_str(self) -> &'static str {
        match self {
            Type::Real => "Real",
            Type::Integer => "Integer",
            Type::Boolean => "Boolean",
            Type::String => "String",
        }
    }
}

/// Values a parameter allows; the shell refuses others before the model sees them.
///
/// Every bound is inclusive and declared in the XML, as FMI 2.0 reads `min`
/// and `max`: what is declared is exactly what is accepted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    /// `lo ≤ v < ∞`: for a quantity that must be positive, `lo` is its
    /// smallest accepted value (FMI 2.0 has no exclusive bound).
    AtLeast(f64),
    /// `0 ≤ v < ∞`
    NonNegative,
    /// any finite value
    Finite,
    /// `lo ≤ v ≤ hi`
    Closed(f64, f64),
    /// an integer in `lo..=hi`
    Integer(i64, i64),
}

impl Range {
    pub fn contains(self, v: f64) -> bool {
        match self {
            Range::AtLeast(lo) => v >= lo && v.is_finite(),
            Range::NonNegative => v >= 0.0 && v.is_finite(),
            Range::Finite => v.is_finite(),
            Range::Closed(lo, hi) => v >= lo && v <= hi,
            Range::Integer(lo, hi) => v.fract() == 0.0 && v >= lo as f64 && v <= hi as f64,
        }
    }

    /// The declared (inclusive) bounds; `None` for none.
    pub fn bounds(self) -> (Option<f64>, Option<f64>) {
        match self {
            Range::AtLeast(lo) => (Some(lo), None),
            Range::NonNegative => (Some(0.0), None),
            Range::Finite => (None, None),
            Range::Closed(lo, hi) => (Some(lo), Some(hi)),
            Range::Integer(lo, hi) => (Some(lo as f64), Some(hi as f64)),
        }
    }

    /// `min`/`max` attributes of the XML type element.
    pub fn xml_attributes(self) -> String {
        match self {
            Range::Integer(lo, hi) => format!(" min=\"{lo}\" max=\"{hi}\""),
            _ => {
                let (lo, hi) = self.bounds();
                let attribute = |name: &str, v: Option<f64>| v.map(|v| format!(" {name}=\"{}\"", crate::xml::double(v))).unwrap_or_default();
                attribute("min", lo) + &attribute("max", hi)
            }
        }
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Range::AtLeast(lo) => write!(f, "{lo:?} <= value < inf"),
            Range::NonNegative => f.write_str("0 <= value < inf"),
            Range::Finite => f.write_str("any finite value"),
            Range::Closed(lo, hi) => write!(f, "{lo:?} <= value <= {hi:?}"),
            Range::Integer(lo, hi) => write!(f, "an integer from {lo} to {hi}"),
        }
    }
}

/// One row of the table. `B` says what the variable is bound to in the model.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable<B> {
    pub name: String,
    pub value_reference: u32,
    pub causality: Causality,
    pub ty: Type,
    /// SI unit, `"1"` for dimensionless, `""` for none (Integer and Boolean variables).
    pub unit: &'static str,
    pub display_unit: Option<&'static str>,
    pub description: String,
    /// Start value of parameters and inputs (`None`: calculated, or a String).
    pub start: Option<f64>,
    /// Start value of a String parameter.
    pub text_start: Option<String>,
    /// Checked by the shell on every set (`None`: the model checks, or anything finite for inputs).
    pub range: Option<Range>,
    /// A state derivative: the value reference of its state (Model Exchange).
    pub derivative_of: Option<u32>,
    /// `nominal` of a continuous state (Model Exchange; solvers scale by it).
    pub nominal: Option<f64>,
    pub binding: B,
}

impl<B> Variable<B> {
    /// `fixed` for parameters and calculated parameters, `continuous` for signals.
    pub fn variability(&self) -> &'static str {
        match self.causality {
            Causality::Parameter | Causality::CalculatedParameter => "fixed",
            Causality::Input | Causality::Output | Causality::Local => "continuous",
        }
    }
}

/// Builds a table in value-reference order (value reference = index).
pub struct TableBuilder<B>(Vec<Variable<B>>);

impl<B> Default for TableBuilder<B> {
    fn default() -> Self {
        TableBuilder(Vec::new())
    }
}

impl<B> TableBuilder<B> {
    /// A Real input, start 0.
    pub fn input(&mut self, name: &str, unit: &'static str, description: &str, binding: B) -> &mut Self {
        self.push(name, Causality::Input, Type::Real, unit, description, Some(0.0), None, binding)
    }

    /// A fixed Real parameter.
    pub fn parameter(&mut self, name: &str, unit: &'static str, start: f64, range: Range, description: &str, binding: B) -> &mut Self {
        self.push(name, Causality::Parameter, Type::Real, unit, description, Some(start), Some(range), binding)
    }

    /// A fixed String parameter (checked by the model when set).
    pub fn string_parameter(&mut self, name: &str, start: &str, description: &str, binding: B) -> &mut Self {
        self.push(name, Causality::Parameter, Type::String, "", description, None, None, binding);
        self.0.last_mut().expect("just pushed").text_start = Some(start.to_owned());
        self
    }

    /// A continuous Real output.
    pub fn output(&mut self, name: &str, unit: &'static str, description: &str, binding: B) -> &mut Self {
        self.push(name, Causality::Output, Type::Real, unit, description, None, None, binding)
    }

    /// A continuous state (local, computed at initialisation) and its
    /// derivative, named `der(name)`, for Model Exchange.
    pub fn state(&mut self, name: &str, unit: &'static str, derivative_unit: &'static str, nominal: f64, description: &str, state: B, derivative: B) -> &mut Self {
        self.push(name, Causality::Local, Type::Real, unit, description, None, None, state);
        let state_vr = self.0.last().expect("just pushed").value_reference;
        self.0.last_mut().expect("just pushed").nominal = Some(nominal);
        self.push(&format!("der({name})"), Causality::Local, Type::Real, derivative_unit, &format!("Time derivative of {name}"), None, None, derivative);
        self.0.last_mut().expect("just pushed").derivative_of = Some(state_vr);
        self
    }

    #[allow(clippy::too_many_arguments)]
    pub fn push(&mut self, name: &str, causality: Causality, ty: Type, unit: &'static str, description: &str, start: Option<f64>, range: Option<Range>, binding: B) -> &mut Self {
        let value_reference = self.0.len() as u32;
        self.0.push(Variable { name: name.to_owned(), value_reference, causality, ty, unit, display_unit: None, description: description.to_owned(), start, text_start: None, range, derivative_of: None, nominal: None, binding });
        self
    }

    pub fn build(self) -> Vec<Variable<B>> {
        self.0
    }
}

/// Everything `modelDescription.xml` says besides the variables' dependencies.
#[derive(Debug, Clone)]
pub struct Description<B> {
    /// `modelIdentifier` and `modelName`; the shared library is `<identifier>.so`.
    pub model_identifier: &'static str,
    pub description: String,
    /// `version` and the version in `generationTool`.
    pub version: &'static str,
    /// `DefaultExperiment`: (stop time, step size).
    pub default_experiment: (f64, f64),
    /// `canInterpolateInputs`: the model takes first input derivatives (FOH).
    pub can_interpolate_inputs: bool,
    /// Eight bytes that open this FMU's serialised states.
    pub state_magic: [u8; 8],
    /// Format version of the serialised states (raise it when the layout changes).
    pub state_version: u32,
    /// Display units: `(unit, display name, factor)` with `display = factor · value`.
    pub display_units: Vec<(&'static str, &'static str, f64)>,
    /// The instantiation token; `None`: derived from the table ([`crate::guid_of`]).
    pub guid: Option<String>,
    pub variables: Vec<Variable<B>>,
}

/// Log categories, in the order of their bit in the filter.
pub const LOG_CATEGORIES: [(&str, &str); 3] = [
    ("logStatusWarning", "Warnings: suspicious values, unstable models"),
    ("logStatusError", "Errors: refused calls, bad values, illegal call sequences"),
    ("logCalls", "Every FMI function call with its arguments"),
];
