//! Fuzz target `call_sequence`: bytes decoded into up to [`MAX_OPS`] FMI calls
//! on two instances (both freshly instantiated at the start), with arbitrary arguments, in any order (see [`ops`]).
//!
//! The host tracks each instance's state with its own model of the standard's
//! state machines ([`shadow`]) and checks, after every call:
//! - the status is fmi2OK, fmi2Warning or fmi2Error, never fmi2Fatal (a
//!   panic inside the FMU) nor Discard/Pending;
//! - a call the standard does not allow in the state is refused, and a call
//!   whose arguments are invalid (unknown value reference, wrong type, value
//!   out of range, NaN input, `h <= 0`, …) is refused, while a valid get/set is
//!   accepted;
//! - every fmi2Error is logged (category `logStatusError`, text starting with
//!   the function's name), leaves every readable value exactly as it was, and
//!   puts the instance in the error state, where a further `fmi2DoStep` is refused;
//! - inputs and outputs are finite whenever the FMU returned fmi2OK;
//! - after `fmi2DoStep` the FMU's time is `currentCommunicationPoint + h`;
//! - a state restored with `fmi2SetFMUstate` (directly, or after a round trip
//!   through serialise / deserialise) gives back exactly the values seen when
//!   it was taken, and serialising a deserialised state gives the same bytes;
//!   corrupted or truncated bytes are refused;
//! - Model Exchange instances follow that interface's state machine, and
//!   their states, derivatives, nominals and directional derivatives are
//!   checked against the model crate ([`exchange`], [`reference`]).

pub mod ops;
pub mod reference;
pub mod shadow;

mod exchange;
mod run;

pub use run::Run;

use crate::wire::{read, Reader};
use ops::Op;

/// Calls per input: enough to reach deep states, few enough to stay fast.
pub const MAX_OPS: usize = 64;

/// Decodes `data` into calls and runs them with every invariant checked.
pub fn check(data: &[u8]) {
    let mut r = run::Run::new();
    for op in decode(data) {
        r.apply(&op);
    }
}

/// The calls `data` decodes to (for reading a crash artefact).
pub fn decode(data: &[u8]) -> Vec<Op> {
    let mut r = Reader::new(data);
    let mut out = Vec::new();
    while out.len() < MAX_OPS && !r.is_empty() {
        out.push(read::<Op>(&mut r));
    }
    out
}
