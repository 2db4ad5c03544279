//! Vehicle parameters: Table 1 of the paper, the suspension layouts and the
//! network elements, each with its name, SI unit, description and allowed range.
//!
//! [`Param`] is the single source of these facts: validation errors, the FMU's
//! variable table and the harness all read them from here.

use std::fmt;

/// Lateral primary suspension layout (MODEL.md, "Suspension networks").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LateralLayout {
    /// `Ky/s + csy`: the default spring–damper.
    Ly1 = 1,
    /// Ly1 with a parallel inerter `bsyp`.
    Ly2 = 2,
    /// `Ky` in parallel with the series pair `ksy`–`csy`.
    Ly3 = 3,
    /// Ly3 with a parallel inerter `bsyp`.
    Ly4 = 4,
    /// `Ky` in parallel with the series chain `ksy`–`csy`–`bsy`.
    Ly5 = 5,
    /// Ly5 with a parallel inerter `bsyp`.
    Ly6 = 6,
}

/// Longitudinal (yaw) primary suspension layout.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LongitudinalLayout {
    /// `Kx` in parallel with `csx`.
    Lx1 = 1,
    /// Hall-Bush: `Kx` in parallel with the series pair `ksx`–`csx`.
    Lx2 = 2,
}

impl LateralLayout {
    pub const ALL: [LateralLayout; 6] = [Self::Ly1, Self::Ly2, Self::Ly3, Self::Ly4, Self::Ly5, Self::Ly6];

    pub fn from_index(i: i64) -> Option<Self> {
        Self::ALL.get(usize::try_from(i).ok()?.checked_sub(1)?).copied()
    }
    pub fn index(self) -> i64 {
        self as i64
    }
    /// Whether the layout has the parallel inerter `bsyp`.
    pub fn has_parallel_inerter(self) -> bool {
        matches!(self, Self::Ly2 | Self::Ly4 | Self::Ly6)
    }
    /// Whether the series branch has the spring `ksy`.
    pub fn has_series_spring(self) -> bool {
        matches!(self, Self::Ly3 | Self::Ly4 | Self::Ly5 | Self::Ly6)
    }
    /// Whether the series branch has the inerter `bsy`.
    pub fn has_series_inerter(self) -> bool {
        matches!(self, Self::Ly5 | Self::Ly6)
    }
    /// The parameters the layout uses besides `Ky` (the free ones of the optimisation).
    pub fn network_params(self) -> &'static [Param] {
        match self {
            Self::Ly1 => &[Param::Csy],
            Self::Ly2 => &[Param::Csy, Param::Bsyp],
            Self::Ly3 => &[Param::Ksy, Param::Csy],
            Self::Ly4 => &[Param::Ksy, Param::Csy, Param::Bsyp],
            Self::Ly5 => &[Param::Ksy, Param::Csy, Param::Bsy],
            Self::Ly6 => &[Param::Ksy, Param::Csy, Param::Bsy, Param::Bsyp],
        }
    }
}

impl LongitudinalLayout {
    pub const ALL: [LongitudinalLayout; 2] = [Self::Lx1, Self::Lx2];

    pub fn from_index(i: i64) -> Option<Self> {
        Self::ALL.get(usize::try_from(i).ok()?.checked_sub(1)?).copied()
    }
    pub fn index(self) -> i64 {
        self as i64
    }
    /// The parameters the layout uses besides `Kx`.
    pub fn network_params(self) -> &'static [Param] {
        match self {
            Self::Lx1 => &[Param::Csx],
            Self::Lx2 => &[Param::Ksx, Param::Csx],
        }
    }
}

impl fmt::Display for LateralLayout {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Ly{}", self.index())
    }
}
impl fmt::Display for LongitudinalLayout {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Lx{}", self.index())
    }
}

/// A series element (`ksy`, `bsy`, `ksx`) of this value or more is rigid: the
/// network is built without it. `+∞` is rigid too, but importers refuse a
/// non-finite value (OMSimulator: "getReal returned ±inf"), so the FMU
/// declares `0 ≤ v ≤ RIGID` and starts at `RIGID`; far beyond any real
/// suspension (1e30 N/m, 1e30 kg), it is easy to say and exactly rigid.
pub const RIGID: f64 = 1e30;

/// Whether a series element's value stands for a rigid element.
pub fn is_rigid(v: f64) -> bool {
    v >= RIGID
}

/// A parameter's value as the FMU shows it: `+∞` (rigid) as [`RIGID`], the
/// rest as is.
pub fn finite_encoding(v: f64) -> f64 {
    if v == f64::INFINITY {
        RIGID
    } else {
        v
    }
}

/// The set of values a parameter may take. Bounds are inclusive, as FMI 2.0
/// reads `min` and `max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    /// `lo ≤ v < ∞`: a quantity that must be positive, `lo` its smallest accepted value.
    AtLeast(f64),
    /// `0 ≤ v < ∞`
    NonNegative,
    /// `0 ≤ v ≤ +∞`: a series element, [`RIGID`] or more (or `+∞`) meaning rigid.
    NonNegativeOrInfinite,
    /// any finite value
    Finite,
    /// `lo ≤ v ≤ hi`
    Closed(f64, f64),
    /// an integer in `lo..=hi`
    Integer(i64, i64),
}

impl Range {
    pub fn contains(self, v: f64) -> bool {
        if v.is_nan() {
            return false;
        }
        match self {
            Range::AtLeast(lo) => v >= lo && v.is_finite(),
            Range::NonNegative => v >= 0.0 && v.is_finite(),
            Range::NonNegativeOrInfinite => v >= 0.0,
            Range::Finite => v.is_finite(),
            Range::Closed(lo, hi) => v >= lo && v <= hi,
            Range::Integer(lo, hi) => v.fract() == 0.0 && v >= lo as f64 && v <= hi as f64,
        }
    }

    /// Whether `+∞` is a legal value.
    pub fn allows_infinity(self) -> bool {
        matches!(self, Range::NonNegativeOrInfinite)
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Range::AtLeast(lo) => write!(f, "{lo:?} <= value < inf"),
            Range::NonNegative => f.write_str("0 <= value < inf"),
            Range::NonNegativeOrInfinite => write!(f, "0 <= value <= +inf ({RIGID:?} or more = rigid)"),
            Range::Finite => f.write_str("any finite value"),
            Range::Closed(lo, hi) => write!(f, "{lo:?} <= value <= {hi:?}"),
            Range::Integer(lo, hi) => write!(f, "an integer from {lo} to {hi}"),
        }
    }
}

/// Every parameter of the vehicle, named as in the paper and the FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Param {
    LateralLayout,
    LongitudinalLayout,
    V,
    Ky,
    Csy,
    Ksy,
    Bsy,
    Bsyp,
    Kx,
    Csx,
    Ksx,
    Mw,
    Iw,
    Mv,
    Iv,
    Lx,
    Lwx,
    Lwy,
    R0,
    Lambda,
    Lambda0,
    N,
    E,
    Nu,
    Ac,
    C11,
    C22,
    C23,
    G,
    CreepFactor,
    /// Half the carbody length: the lever arm of the carbody end ports (MODEL.md, "Ports").
    CarbodyHalfLength,
}

/// Static facts about one parameter.
#[derive(Debug, Clone, Copy)]
pub struct ParamInfo {
    pub name: &'static str,
    /// SI unit in FMI notation (`"N/m"`, `"kg.m2"`, `"1"` dimensionless, `""` for the integer layouts).
    pub unit: &'static str,
    pub description: &'static str,
    pub range: Range,
    /// Table 1 (or rigid/zero for the network elements Table 1 does not list).
    pub default: f64,
}

const fn info(name: &'static str, unit: &'static str, range: Range, default: f64, description: &'static str) -> ParamInfo {
    ParamInfo { name, unit, description, range, default }
}

impl Param {
    pub const ALL: [Param; 31] = [
        Param::LateralLayout,
        Param::LongitudinalLayout,
        Param::V,
        Param::Ky,
        Param::Csy,
        Param::Ksy,
        Param::Bsy,
        Param::Bsyp,
        Param::Kx,
        Param::Csx,
        Param::Ksx,
        Param::Mw,
        Param::Iw,
        Param::Mv,
        Param::Iv,
        Param::Lx,
        Param::Lwx,
        Param::Lwy,
        Param::R0,
        Param::Lambda,
        Param::Lambda0,
        Param::N,
        Param::E,
        Param::Nu,
        Param::Ac,
        Param::C11,
        Param::C22,
        Param::C23,
        Param::G,
        Param::CreepFactor,
        Param::CarbodyHalfLength,
    ];

    /// Quantities that must be positive declare their smallest accepted value
    /// (FMI 2.0 has no exclusive bound): 0.1 m/s, 1 kg, 1 kg.m2, 1 mm, 1 N and
    /// 1e6 Pa are below any vehicle yet keep the state-space matrices finite
    /// (at 0 the mass matrix is singular, the creep damping f/V infinite and
    /// the contact patch void). `nu = 0.5` (incompressible) is accepted: the
    /// Hertz patch needs only `1 - nu^2 > 0`.
    pub fn info(self) -> ParamInfo {
        use Range::*;
        const INF: f64 = f64::INFINITY;
        match self {
            Param::LateralLayout => info("lateralLayout", "", Integer(1, 6), 1.0, "Lateral primary suspension layout Ly1..Ly6"),
            Param::LongitudinalLayout => info("longitudinalLayout", "", Integer(1, 2), 1.0, "Longitudinal primary suspension layout: 1 = Kx || csx, 2 = Hall-Bush Kx || (ksx - csx)"),
            Param::V => info("V", "m/s", AtLeast(0.1), 31.0, "Vehicle forward speed"),
            Param::Ky => info("Ky", "N/m", NonNegative, 2.555e5, "Static lateral stiffness per axlebox"),
            Param::Csy => info("csy", "N.s/m", NonNegative, 1.51e4, "Lateral damping per axlebox"),
            Param::Ksy => info("ksy", "N/m", NonNegativeOrInfinite, INF, "Lateral series spring per axlebox (Ly3-Ly6; 1e30 = rigid)"),
            Param::Bsy => info("bsy", "kg", NonNegativeOrInfinite, INF, "Lateral series inerter per axlebox (Ly5, Ly6; 1e30 = rigid)"),
            Param::Bsyp => info("bsyp", "kg", NonNegative, 0.0, "Lateral parallel inerter per axlebox (Ly2, Ly4, Ly6)"),
            Param::Kx => info("Kx", "N/m", NonNegative, 1e6, "Static longitudinal (yaw) stiffness per axlebox"),
            Param::Csx => info("csx", "N.s/m", NonNegative, 4e3, "Longitudinal damping per axlebox"),
            Param::Ksx => info("ksx", "N/m", NonNegativeOrInfinite, INF, "Hall-Bush dynamic stiffness per axlebox (Lx2; 1e30 = rigid)"),
            Param::Mw => info("mw", "kg", AtLeast(1.0), 1.25e3, "Wheelset mass"),
            Param::Iw => info("Iw", "kg.m2", AtLeast(1.0), 700.0, "Wheelset yaw inertia"),
            Param::Mv => info("mv", "kg", AtLeast(1.0), 3e4, "Carbody mass"),
            Param::Iv => info("Iv", "kg.m2", AtLeast(1.0), 5.58e5, "Carbody yaw inertia"),
            Param::Lx => info("lx", "m", AtLeast(1e-3), 1.0, "Semi-lateral spacing of the longitudinal suspension connections"),
            Param::Lwx => info("lwx", "m", AtLeast(1e-3), 4.5, "Half the wheelset spacing"),
            Param::Lwy => info("lwy", "m", AtLeast(1e-3), 0.7, "Half the gauge"),
            Param::R0 => info("r0", "m", AtLeast(1e-3), 0.45, "Nominal wheel rolling radius"),
            Param::Lambda => info("lambda", "1", NonNegative, 0.2, "Wheel conicity"),
            Param::Lambda0 => info("lambda0", "1", NonNegative, 0.05, "Base cone profile angle"),
            Param::N => info("N", "N", AtLeast(1.0), 7.971e4, "Nominal normal force per contact patch"),
            Param::E => info("E", "Pa", AtLeast(1e6), 2e11, "Young's modulus of steel"),
            Param::Nu => info("nu", "1", Closed(0.0, 0.5), 0.3, "Poisson's ratio of steel"),
            Param::Ac => info("Ac", "1", Finite, 50.7, "Contact angle constant (epsilon = Ac (lambda - lambda0)); its sign sets the sign of the gravitational stiffness"),
            Param::C11 => info("C11", "1", NonNegative, 1.65, "Longitudinal Kalker coefficient"),
            Param::C22 => info("C22", "1", NonNegative, 1.43, "Lateral Kalker coefficient"),
            Param::C23 => info("C23", "1", NonNegative, 0.579, "Spin Kalker coefficient"),
            Param::G => info("g", "m/s2", NonNegative, 9.81, "Gravitational acceleration"),
            Param::CreepFactor => info("creepFactor", "1", NonNegative, 1.0, "Scale of f11, f22, f23 (1 = full creep, 0.5 = the paper's half creep)"),
            Param::CarbodyHalfLength => info(
                "carbodyHalfLength",
                "m",
                AtLeast(1e-3),
                7.0,
                "Half the carbody length Lc: carbody.front.* and carbody.rear.* act and are measured at x = +Lc and x = -Lc",
            ),
        }
    }

    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// Looks a parameter up by its (FMU) name.
    pub fn from_name(name: &str) -> Option<Param> {
        Param::ALL.into_iter().find(|p| p.name() == name)
    }
}

impl fmt::Display for Param {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A parameter value outside its allowed range.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterError {
    pub param: Param,
    pub value: f64,
    pub range: Range,
}

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "parameter {} = {} is out of range: allowed is {}", self.param.name(), self.value, self.range)
    }
}

impl std::error::Error for ParameterError {}

/// A complete, validated set of vehicle parameters.
///
/// Fields are private so that every value has passed [`Param::info`]'s range;
/// read them with the accessors or [`Parameters::get`].
#[derive(Debug, Clone, PartialEq)]
pub struct Parameters {
    values: [f64; Param::ALL.len()],
}

impl Default for Parameters {
    /// Table 1: the default vehicle (Ly1, Lx1), rigid series elements, no parallel inerter.
    fn default() -> Self {
        let mut values = [0.0; Param::ALL.len()];
        for p in Param::ALL {
            values[p as usize] = p.info().default;
        }
        Parameters { values }
    }
}

impl Parameters {
    pub fn get(&self, p: Param) -> f64 {
        self.values[p as usize]
    }

    /// Sets one parameter after checking its range; on error nothing changes.
    pub fn set(&mut self, p: Param, value: f64) -> Result<(), ParameterError> {
        let range = p.info().range;
        if !range.contains(value) {
            return Err(ParameterError { param: p, value, range });
        }
        self.values[p as usize] = value;
        Ok(())
    }

    /// Builder form of [`Parameters::set`].
    pub fn with(mut self, p: Param, value: f64) -> Result<Self, ParameterError> {
        self.set(p, value)?;
        Ok(self)
    }

    /// Sets a parameter by its FMU name.
    pub fn set_by_name(&mut self, name: &str, value: f64) -> Result<(), SetByNameError> {
        let p = Param::from_name(name).ok_or_else(|| SetByNameError::Unknown(name.to_owned()))?;
        self.set(p, value).map_err(SetByNameError::OutOfRange)
    }

    pub fn lateral_layout(&self) -> LateralLayout {
        LateralLayout::from_index(self.get(Param::LateralLayout) as i64).expect("validated on set")
    }
    pub fn longitudinal_layout(&self) -> LongitudinalLayout {
        LongitudinalLayout::from_index(self.get(Param::LongitudinalLayout) as i64).expect("validated on set")
    }
    pub fn with_layouts(mut self, ly: LateralLayout, lx: LongitudinalLayout) -> Self {
        self.values[Param::LateralLayout as usize] = ly.index() as f64;
        self.values[Param::LongitudinalLayout as usize] = lx.index() as f64;
        self
    }
    pub fn speed(&self) -> f64 {
        self.get(Param::V)
    }
}

/// Why [`Parameters::set_by_name`] refused a value.
#[derive(Debug, Clone, PartialEq)]
pub enum SetByNameError {
    Unknown(String),
    OutOfRange(ParameterError),
}

impl fmt::Display for SetByNameError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SetByNameError::Unknown(name) => {
                let names: Vec<&str> = Param::ALL.iter().map(|p| p.name()).collect();
                write!(f, "unknown parameter '{name}'; known parameters: {}", names.join(", "))
            }
            SetByNameError::OutOfRange(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for SetByNameError {}
