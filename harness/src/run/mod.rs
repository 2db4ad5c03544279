//! Running scenarios: signals, the communication loop, results.

pub mod assess;
pub mod engine;
pub mod huge_page_vec;
pub mod results;
pub mod scenario;
pub mod signal;

pub use engine::{Plan, Slave, StepFailure};
pub use huge_page_vec::HugePageVec;
pub use results::{every, write_atomically, write_json, NewColumn, Recording, WriteError};
pub use scenario::{Assess, RearDelay, Scenario, ScenarioError, Stop, Track, Value, Written};
pub use signal::{CurveShape, LineSignal, PassageSignal, RecordSignal, Scaled, Signal, Table, Zero};
