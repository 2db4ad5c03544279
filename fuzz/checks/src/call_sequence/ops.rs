//! The fuzzer's vocabulary: FMI calls with arguments decoded from bytes
//! ([`crate::wire`]), biased towards the values that break numerical code —
//! NaN, ±∞, huge, tiny, zero, negative — and towards the variable's own start
//! value, so that both refusals and deep valid runs are reached.

use model_description::variables;

use crate::{wire_enum, wire_struct};

/// Which of the two instances an operation acts on.
pub type Slot = bool;

/// Which of an instance's two FMU-state slots.
pub type StateSlot = bool;

#[derive(Debug, Clone)]
pub enum Op {
    Instantiate { slot: Slot, args: Instantiation },
    Free { slot: Slot },
    /// A function called with a NULL component (must not crash; fmi2Error).
    NullComponent { function: u8 },
    SetDebugLogging { slot: Slot, on: bool, categories: Vec<Category>, null_array: bool },
    SetupExperiment { slot: Slot, tolerance: Option<Real>, start: Real, stop: Option<Real> },
    EnterInitializationMode { slot: Slot },
    ExitInitializationMode { slot: Slot },
    /// Setup at `start`, enter and exit: the usual way to the stepComplete state.
    Initialize { slot: Slot, start: Real },
    Terminate { slot: Slot },
    Reset { slot: Slot },
    GetReal { slot: Slot, vrs: Vec<Vr>, arrays: Arrays },
    GetInteger { slot: Slot, vrs: Vec<Vr>, arrays: Arrays },
    GetBoolean { slot: Slot, vrs: Vec<Vr>, arrays: Arrays },
    GetString { slot: Slot, vrs: Vec<Vr>, arrays: Arrays },
    SetReal { slot: Slot, values: Vec<(Vr, Real)>, arrays: Arrays },
    SetInteger { slot: Slot, values: Vec<(Vr, i32)>, arrays: Arrays },
    SetBoolean { slot: Slot, values: Vec<(Vr, i8)>, arrays: Arrays },
    SetString { slot: Slot, vrs: Vec<Vr>, arrays: Arrays },
    SetRealInputDerivatives { slot: Slot, values: Vec<(Vr, i8, Real)>, arrays: Arrays },
    GetRealOutputDerivatives { slot: Slot, vrs: Vec<Vr>, order: i8 },
    GetDirectionalDerivative { slot: Slot },
    DoStep { slot: Slot, current: Current, h: Step, no_set_prior: bool },
    /// Up to 16 steps of `h` from the FMU's own time.
    Steps { slot: Slot, h: Step, count: u8 },
    CancelStep { slot: Slot },
    Status { slot: Slot, function: u8, kind: i8, null_value: bool },
    GetFmuState { slot: Slot, k: StateSlot, null_pointer: bool },
    SetFmuState { slot: Slot, k: StateSlot, null_state: bool },
    FreeFmuState { slot: Slot, k: StateSlot, null_pointer: bool },
    Serialize { slot: Slot, k: StateSlot, size_delta: i8 },
    Deserialize { slot: Slot, k: StateSlot, source: Source },
    // Model Exchange (appended: the tags of the calls above stay as they were).
    EnterEventMode { slot: Slot },
    NewDiscreteStates { slot: Slot, null_info: bool },
    EnterContinuousTimeMode { slot: Slot },
    CompletedIntegratorStep { slot: Slot, null_flags: bool },
    /// `fmi2SetTime(t + dt)` from the host's time `t`.
    SetTime { slot: Slot, dt: Step },
    SetContinuousStates { slot: Slot, x: States, count: Count },
    GetContinuousStates { slot: Slot, count: Count },
    GetDerivatives { slot: Slot, count: Count },
    GetNominals { slot: Slot, count: Count },
    GetEventIndicators { slot: Slot, ni: u8 },
    /// `fmi2GetDirectionalDerivative` with unknowns and seeded knowns.
    DirectionalDerivative { slot: Slot, unknowns: Vec<Pick>, knowns: Vec<(Pick, Real)>, arrays: Arrays },
    /// A solver's step: set time and states `x + h·ẋ` (explicit Euler), completed step.
    EulerSteps { slot: Slot, h: Step, count: u8 },
}

/// Continuous states for `fmi2SetContinuousStates`: a base vector, then up to
/// eight entries replaced by special values.
#[derive(Debug, Clone, Default)]
pub struct States {
    /// 0: the FMU's states now, 1: zeros, 2: the nominals times a pattern, 3: raw values only.
    pub base: u8,
    pub scale: Real,
    pub entries: Vec<(u8, Real)>,
}

/// The length argument of an array call: mostly right, sometimes off or with a NULL array.
#[derive(Debug, Clone, Copy, Default)]
pub struct Count(pub u8);

impl Count {
    /// `(n, null)` for an interface with `nx` entries.
    pub fn get(self, nx: usize) -> (usize, bool) {
        match self.0 {
            0..=223 => (nx, false),
            224..=231 => (nx, true),
            232..=239 => (0, false),
            240..=247 => (nx - 1, false),
            _ => (nx + usize::from(self.0 - 247), false),
        }
    }
}

/// A variable for a directional derivative: mostly a state, an input, a state
/// derivative or an output, sometimes any value reference.
#[derive(Debug, Clone, Copy, Default)]
pub struct Pick(pub u8, pub u8);

impl Pick {
    pub fn get(self) -> u32 {
        let t = crate::table::table();
        let of = |list: &[u32]| list[usize::from(self.1) % list.len()];
        match self.0 % 6 {
            0 => of(&t.states),
            1 => of(&t.inputs),
            2 => of(&t.derivatives),
            3 => of(&t.outputs),
            _ => Vr(u16::from(self.0) << 8 | u16::from(self.1)).get(),
        }
    }
}

#[derive(Debug, Clone)]
#[derive(Default)]
pub struct Instantiation {
    pub name: Name,
    pub fmu_type: FmuType,
    pub guid: Guid,
    pub resource: Resource,
    pub logger: Logger,
    pub null_functions: bool,
    pub logging_on: bool,
}

#[derive(Debug, Clone)]
pub enum Name {
    Plain,
    Empty,
    Null,
    /// printf conversions: the FMU must never use a name or message as a format.
    Format,
    Other { bytes: Vec<u8> },
}

#[derive(Debug, Clone, Copy)]
pub enum FmuType {
    CoSimulation,
    ModelExchange,
    Raw { value: i32 },
}

#[derive(Debug, Clone)]
pub enum Guid {
    Right,
    Null,
    Wrong { bytes: Vec<u8> },
    RightWithSuffix,
}

#[derive(Debug, Clone)]
pub enum Resource {
    Good,
    Null,
    Remote,
    Other { bytes: Vec<u8> },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Logger {
    Recording,
    Silent,
    Null,
}

/// A log category argument: one of the FMU's, an unknown name, or NULL.
#[derive(Debug, Clone, Copy)]
#[derive(Default)]
pub struct Category(pub u8);

impl Category {
    /// `Some(name)`, or `None` for a NULL entry.
    pub fn name(self) -> Option<&'static str> {
        const NAMES: [&str; 5] = ["logStatusWarning", "logStatusError", "logCalls", "logAll", ""];
        match self.0 % 7 {
            6 => None,
            i => Some(NAMES[usize::from(i) % NAMES.len()]),
        }
    }
}

/// How the arrays of a get/set call are passed.
#[derive(Debug, Clone, Copy)]
#[derive(Default)]
pub struct Arrays(pub u8);

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ArrayKind {
    Normal,
    NullVr,
    NullValues,
    /// `n = 0` with NULL pointers.
    Empty,
}

impl Arrays {
    pub fn kind(self) -> ArrayKind {
        match self.0 {
            0..=231 => ArrayKind::Normal,
            232..=239 => ArrayKind::NullVr,
            240..=247 => ArrayKind::NullValues,
            _ => ArrayKind::Empty,
        }
    }
}

/// A value reference: mostly a known one, sometimes one past the table or `u32::MAX`.
#[derive(Debug, Clone, Copy)]
#[derive(Default)]
pub struct Vr(pub u16);

impl Vr {
    pub fn get(self) -> u32 {
        let n = variables().len() as u32;
        match self.0 {
            0xFFFF => u32::MAX,
            v if v % 16 == 15 => n + u32::from(v >> 4),
            v => u32::from(v >> 4) % n,
        }
    }
}

/// Values that break numerical code.
pub const SPECIAL: [f64; 24] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    0.499_999_999_999_999_94,
    1e-3,
    1e-12,
    1e-300,
    5e-324,
    1e300,
    f64::MAX,
    -f64::MAX,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NAN,
    2.0,
    6.0,
    7.0,
    31.0,
    35.0,
    1e6,
    -1e-3,
    0.01,
];

/// Factors on a variable's start value.
const FACTORS: [f64; 10] = [1.0, 0.0, 0.5, 2.0, 10.0, 0.1, 1e-6, 1e6, -1.0, 1.000_000_1];

/// A real argument: a special value, a multiple of the variable's start value, or raw bits.
#[derive(Debug, Clone, Copy)]
#[derive(Default)]
pub struct Real(pub u8, pub f64);

impl Real {
    /// The value, relative to the start of the variable `vr` (if it has one).
    pub fn get(self, vr: u32) -> f64 {
        let start = variables().get(vr as usize).and_then(|v| v.start).filter(|s| s.is_finite() && *s != 0.0).unwrap_or(1.0);
        match self.0 % 4 {
            0 => self.1,
            1 | 2 => SPECIAL[usize::from(self.0 / 4) % SPECIAL.len()],
            _ => start * FACTORS[usize::from(self.0 / 4) % FACTORS.len()],
        }
    }
}

/// Step sizes: mostly sensible, often 0, negative, tiny, huge or not finite.
#[derive(Debug, Clone, Copy)]
#[derive(Default)]
pub struct Step(pub u8, pub f64);

pub const STEPS: [f64; 20] = [
    1e-3,
    1e-3,
    2.5e-4,
    0.01,
    0.1,
    1.0,
    0.0,
    -0.0,
    -1e-3,
    1e-12,
    1e-300,
    5e-324,
    1e6,
    1e300,
    f64::MAX,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NAN,
    0.5,
    3.3e-3,
];

impl Step {
    pub fn get(self) -> f64 {
        match self.0 % 8 {
            0 => self.1,
            _ => STEPS[usize::from(self.0 / 8) % STEPS.len()],
        }
    }
}

/// `currentCommunicationPoint`: mostly the FMU's time, sometimes off or not finite.
#[derive(Debug, Clone, Copy)]
#[derive(Default)]
pub struct Current(pub u8, pub f64);

impl Current {
    pub fn get(self, time: f64, h: f64) -> f64 {
        match self.0 % 16 {
            0 => self.1,
            1 => time + 1e-6,
            2 => time - h,
            3 => f64::NAN,
            4 => time + 1e-12 * time.abs().max(1.0),
            _ => time,
        }
    }
}

/// Bytes for `fmi2DeSerializeFMUstate`.
#[derive(Debug, Clone)]
pub enum Source {
    /// A state serialised earlier in this run (index into the pool).
    Serialized { index: u8 },
    /// The same with one byte changed (must be refused: the checksum).
    Corrupted { index: u8, at: u16, xor: u8 },
    /// The same, cut short (must be refused).
    Truncated { index: u8, len: u16 },
    Raw { bytes: Vec<u8> },
    /// `size > 0` with a NULL pointer.
    Null,
    Empty,
}

macro_rules! wire_newtype {
    ($($ty:ident($($i:tt),*)),*) => {$(
        impl crate::wire::Wire for $ty {
            fn wire<I: crate::wire::Io>(&mut self, io: &mut I) {
                $( crate::wire::Wire::wire(&mut self.$i, io); )*
            }
        }
    )*};
}
wire_newtype!(Category(0), Arrays(0), Vr(0), Real(0, 1), Step(0, 1), Current(0, 1), Count(0), Pick(0, 1));
wire_struct!(States { base, scale, entries });

wire_struct!(Instantiation { name, fmu_type, guid, resource, logger, null_functions, logging_on });
wire_enum!(Name { Plain, Empty, Null, Format, Other { bytes } });
wire_enum!(FmuType { CoSimulation, ModelExchange, Raw { value } });
wire_enum!(Guid { Right, Null, Wrong { bytes }, RightWithSuffix });
wire_enum!(Resource { Good, Null, Remote, Other { bytes } });
wire_enum!(Logger { Recording, Silent, Null });
wire_enum!(Source { Serialized { index }, Corrupted { index, at, xor }, Truncated { index, len }, Raw { bytes }, Null, Empty });
wire_enum!(Op {
    Instantiate { slot, args },
    Free { slot },
    NullComponent { function },
    SetDebugLogging { slot, on, categories, null_array },
    SetupExperiment { slot, tolerance, start, stop },
    EnterInitializationMode { slot },
    ExitInitializationMode { slot },
    Initialize { slot, start },
    Terminate { slot },
    Reset { slot },
    GetReal { slot, vrs, arrays },
    GetInteger { slot, vrs, arrays },
    GetBoolean { slot, vrs, arrays },
    GetString { slot, vrs, arrays },
    SetReal { slot, values, arrays },
    SetInteger { slot, values, arrays },
    SetBoolean { slot, values, arrays },
    SetString { slot, vrs, arrays },
    SetRealInputDerivatives { slot, values, arrays },
    GetRealOutputDerivatives { slot, vrs, order },
    GetDirectionalDerivative { slot },
    DoStep { slot, current, h, no_set_prior },
    Steps { slot, h, count },
    CancelStep { slot },
    Status { slot, function, kind, null_value },
    GetFmuState { slot, k, null_pointer },
    SetFmuState { slot, k, null_state },
    FreeFmuState { slot, k, null_pointer },
    Serialize { slot, k, size_delta },
    Deserialize { slot, k, source },
    EnterEventMode { slot },
    NewDiscreteStates { slot, null_info },
    EnterContinuousTimeMode { slot },
    CompletedIntegratorStep { slot, null_flags },
    SetTime { slot, dt },
    SetContinuousStates { slot, x, count },
    GetContinuousStates { slot, count },
    GetDerivatives { slot, count },
    GetNominals { slot, count },
    GetEventIndicators { slot, ni },
    DirectionalDerivative { slot, unknowns, knowns, arrays },
    EulerSteps { slot, h, count },
});
