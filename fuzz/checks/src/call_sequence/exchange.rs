//! The Model Exchange calls of `call_sequence` and their checks against
//! expectations the host has of its own: the model crate's right-hand side
//! and matrices ([`super::reference`]), the states it set, the nominals of
//! `railvehicle::continuous::SLOTS`, an event-free FMU's flags.

use std::ptr;

use fmi_sys::fmi2::*;
use railvehicle::continuous::{AY_INTEGRAL, N_SLOTS, SLOTS};

use super::ops::*;
use super::reference::{self, Reference};
use super::run::{assert_reason, Expect, Run};
use super::shadow::{St, F};
use crate::host::{Instance, ERROR, OK};
use crate::observe::Observed;
use crate::table::table;

/// `numberOfContinuousStates`.
const NX: usize = N_SLOTS;

/// Written into output buffers first: a value the FMU never produces.
const SENTINEL: f64 = -7.25e-301;

/// What an array getter of length `nx` returns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Vector {
    States,
    Derivatives,
    Nominals,
}

/// The continuous states in `o` (the state variables, read with fmi2GetReal).
fn states_of(o: &Observed) -> [f64; NX] {
    let mut x = [0.0; NX];
    for (k, &vr) in table().states.iter().enumerate() {
        x[k] = reference::value(o, vr).expect("a state variable");
    }
    x
}

fn inputs_of(o: &Observed) -> Vec<f64> {
    table().inputs.iter().map(|&vr| reference::value(o, vr).expect("an input")).collect()
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// A getter of `nx` values called directly (allowed in the state: checked by the caller).
fn read(i: &Instance, which: Vector) -> Vec<f64> {
    let mut out = vec![SENTINEL; NX];
    // SAFETY: `out` has room for NX values.
    let status = unsafe {
        match which {
            Vector::States => (i.api.get_continuous_states)(i.c, out.as_mut_ptr(), NX),
            Vector::Derivatives => (i.api.get_derivatives)(i.c, out.as_mut_ptr(), NX),
            Vector::Nominals => (i.api.get_nominals)(i.c, out.as_mut_ptr(), NX),
        }
    };
    assert_eq!(status, OK, "{which:?} of a Model Exchange instance refused in a state that allows it: {:?}", i.journal.take());
    out
}

/// The derivatives `dx` the FMU gave equal its derivative variables and,
/// bit for bit, the model crate's right-hand side at the states and inputs in `o`.
fn check_derivatives(o: &Observed, dx: &[f64], what: &str) {
    let from_variables: Vec<f64> = table().derivatives.iter().map(|&vr| reference::value(o, vr).expect("a derivative")).collect();
    assert_eq!(bits(dx), bits(&from_variables), "{what}: fmi2GetDerivatives {dx:?} differs from the derivative variables {from_variables:?}");
    if let Some(r) = Reference::of(o) {
        let want = r.derivatives(&states_of(o), &reference::inputs(&inputs_of(o)));
        assert_eq!(bits(dx), bits(&want), "{what}: fmi2GetDerivatives {dx:?}, the model crate's right-hand side {want:?}");
    }
}

impl Run {
    pub(super) fn apply_model_exchange(&mut self, op: &Op) {
        match op {
            Op::EnterEventMode { slot } => {
                self.call(*slot, F::EnterEventMode, "fmi2EnterEventMode", Expect::Ok, Some(St::EventMode), |i| {
                    // SAFETY: a live instance.
                    unsafe { (i.api.enter_event_mode)(i.c) }
                });
            }
            Op::EnterContinuousTimeMode { slot } => {
                self.call(*slot, F::EnterContinuousTimeMode, "fmi2EnterContinuousTimeMode", Expect::Ok, Some(St::ContinuousTime), |i| {
                    // SAFETY: a live instance.
                    unsafe { (i.api.enter_continuous_time_mode)(i.c) }
                });
            }
            Op::NewDiscreteStates { slot, null_info } => self.new_discrete_states(*slot, *null_info),
            Op::CompletedIntegratorStep { slot, null_flags } => {
                self.completed_integrator_step(*slot, *null_flags);
            }
            Op::SetTime { slot, dt } => {
                if let Some(t) = self.live(*slot).map(|l| l.time + dt.get()) {
                    self.set_time(*slot, t);
                }
            }
            Op::SetContinuousStates { slot, x, count } => {
                let Some(x) = self.states_to_set(*slot, x) else { return };
                self.set_states(*slot, x, *count);
            }
            Op::GetContinuousStates { slot, count } => self.get_vector(*slot, Vector::States, *count),
            Op::GetDerivatives { slot, count } => self.get_vector(*slot, Vector::Derivatives, *count),
            Op::GetNominals { slot, count } => self.get_vector(*slot, Vector::Nominals, *count),
            Op::GetEventIndicators { slot, ni } => {
                let ni = usize::from(*ni % 4);
                let mut out = [SENTINEL; 4];
                self.call(*slot, F::GetEventIndicators, "fmi2GetEventIndicators", Expect::ok_if(ni == 0), None, |i| {
                    // SAFETY: `out` has room for ni <= 3 values.
                    unsafe { (i.api.get_event_indicators)(i.c, out.as_mut_ptr(), ni) }
                });
                assert!(out.iter().all(|v| v.to_bits() == SENTINEL.to_bits()), "fmi2GetEventIndicators wrote indicators the FMU does not have: {out:?}");
            }
            Op::DirectionalDerivative { slot, unknowns, knowns, arrays } => self.directional(*slot, unknowns, knowns, *arrays),
            Op::EulerSteps { slot, h, count } => self.euler_steps(*slot, h.get(), *count),
            _ => unreachable!("{op:?} is not a Model Exchange call"),
        }
    }

    fn new_discrete_states(&mut self, slot: Slot, null_info: bool) {
        let mut info = fmi2EventInfo {
            newDiscreteStatesNeeded: 7,
            terminateSimulation: 7,
            nominalsOfContinuousStatesChanged: 7,
            valuesOfContinuousStatesChanged: 7,
            nextEventTimeDefined: 7,
            nextEventTime: SENTINEL,
        };
        let o = self.call(slot, F::NewDiscreteStates, "fmi2NewDiscreteStates", Expect::ok_if(!null_info), None, |i| {
            // SAFETY: NULL (refused) or a writable struct.
            unsafe { (i.api.new_discrete_states)(i.c, if null_info { ptr::null_mut() } else { &mut info }) }
        });
        if o.is_some_and(|o| o.status == OK) {
            // Event-free: no iteration, no end, nothing changed, no time event.
            let flags = [info.newDiscreteStatesNeeded, info.terminateSimulation, info.nominalsOfContinuousStatesChanged, info.valuesOfContinuousStatesChanged, info.nextEventTimeDefined];
            assert_eq!(flags, [0; 5], "fmi2NewDiscreteStates of an event-free FMU set flags {flags:?}");
        }
    }

    fn completed_integrator_step(&mut self, slot: Slot, null_flags: bool) -> Option<fmi2Status> {
        let (mut event, mut end) = (7, 7);
        let o = self.call(slot, F::CompletedIntegratorStep, "fmi2CompletedIntegratorStep", Expect::ok_if(!null_flags), None, |i| {
            let (e, t) = if null_flags { (ptr::null_mut(), ptr::null_mut()) } else { (&mut event as *mut fmi2Boolean, &mut end as *mut fmi2Boolean) };
            // SAFETY: NULL (refused) or writable flags.
            unsafe { (i.api.completed_integrator_step)(i.c, 1, e, t) }
        })?;
        if o.status == OK {
            assert_eq!((event, end), (0, 0), "fmi2CompletedIntegratorStep of an event-free FMU asked for an event or the end");
        }
        Some(o.status)
    }

    fn set_time(&mut self, slot: Slot, t: f64) -> Option<fmi2Status> {
        let (st, me) = self.live(slot).map(|l| (l.st, l.me))?;
        // A finite time may still be refused when the running RMS over it would not be finite.
        let expect = if t.is_finite() { Expect::Either } else { Expect::Error };
        let o = self.call(slot, F::SetTime, "fmi2SetTime", expect, None, |i| {
            // SAFETY: a live instance.
            unsafe { (i.api.set_time)(i.c, t) }
        })?;
        if t.is_finite() && o.status == ERROR && F::SetTime.allowed_in(st, me) {
            assert_reason(&o, "fmi2SetTime", &["beyond what the model can represent"]);
        }
        if o.status == OK {
            self.live(slot).expect("still live").time = t;
        }
        Some(o.status)
    }

    /// The vector an `Op::SetContinuousStates` describes.
    fn states_to_set(&mut self, slot: Slot, s: &States) -> Option<Vec<f64>> {
        let live = self.live(slot)?;
        let t = table();
        let now = if live.st.readable() { live.inst.get_real(&t.states).ok() } else { None };
        let scale = s.scale.get(u32::MAX);
        let mut x: Vec<f64> = match s.base % 4 {
            0 => now.unwrap_or_else(|| vec![0.0; NX]).iter().map(|v| v * scale).collect(),
            1 => vec![0.0; NX],
            2 => SLOTS.iter().enumerate().map(|(k, slot)| slot.nominal * scale * (k as f64 + 0.5).sin()).collect(),
            _ => vec![scale; NX],
        };
        for &(k, v) in &s.entries {
            let k = usize::from(k) % NX;
            x[k] = v.get(t.states[k]);
        }
        Some(x)
    }

    /// `fmi2SetContinuousStates`; on success the states read back and the
    /// derivatives are checked.
    fn set_states(&mut self, slot: Slot, mut x: Vec<f64>, count: Count) -> Option<fmi2Status> {
        let (n, null) = count.get(NX);
        x.resize(n.max(NX), 0.0);
        let valid = n == NX && !null && x.iter().take(NX).all(|v| v.is_finite());
        let (st, me) = self.live(slot).map(|l| (l.st, l.me))?;
        // Finite states may still be refused when the outputs they give are not finite.
        let expect = if valid { Expect::Either } else { Expect::Error };
        let o = self.call(slot, F::SetContinuousStates, "fmi2SetContinuousStates", expect, None, |i| {
            // SAFETY: NULL or `x`, which holds at least n values.
            unsafe { (i.api.set_continuous_states)(i.c, if null { ptr::null() } else { x.as_ptr() }, n) }
        })?;
        let live = self.live(slot).expect("still live");
        if valid && o.status == ERROR && F::SetContinuousStates.allowed_in(st, me) {
            assert_reason(&o, "fmi2SetContinuousStates", &["beyond what the model can represent"]);
        }
        if o.status == OK {
            let after = o.after.as_ref().expect("readable in continuous-time mode");
            let back = read(&live.inst, Vector::States);
            // A slot the layout lacks reads 0; the integral behind ayRms is kept at 0 or above.
            let reference = Reference::of(after);
            for k in 0..NX {
                let want = if k == AY_INTEGRAL {
                    if x[k] > 0.0 {
                        x[k]
                    } else {
                        0.0
                    }
                } else if reference.as_ref().is_none_or(|r| r.is_used(k)) {
                    x[k]
                } else {
                    0.0
                };
                let same = if want == 0.0 { back[k] == 0.0 } else { back[k].to_bits() == want.to_bits() };
                assert!(same, "fmi2SetContinuousStates({x:?}) reads back as {back:?}: slot {} ({}) is {}, not {want}", k, SLOTS[k].name, back[k]);
            }
            assert_eq!(bits(&back), bits(&states_of(after)), "fmi2GetContinuousStates differs from the state variables");
            let dx = read(&live.inst, Vector::Derivatives);
            check_derivatives(after, &dx, "after fmi2SetContinuousStates");
        }
        Some(o.status)
    }

    /// One getter of `nx` values with a length and pointer that may be wrong.
    fn get_vector(&mut self, slot: Slot, which: Vector, count: Count) {
        let (n, null) = count.get(NX);
        let mut out = vec![SENTINEL; n.max(NX) + 4];
        let (f, name) = match which {
            Vector::States => (F::GetContinuousStates, "fmi2GetContinuousStates"),
            Vector::Derivatives => (F::GetDerivatives, "fmi2GetDerivatives"),
            Vector::Nominals => (F::GetNominals, "fmi2GetNominalsOfContinuousStates"),
        };
        let Some(o) = self.call(slot, f, name, Expect::ok_if(n == NX && !null), None, |i| {
            let p = if null { ptr::null_mut() } else { out.as_mut_ptr() };
            // SAFETY: NULL (refused) or `out`, which has room for n values.
            unsafe {
                match which {
                    Vector::States => (i.api.get_continuous_states)(i.c, p, n),
                    Vector::Derivatives => (i.api.get_derivatives)(i.c, p, n),
                    Vector::Nominals => (i.api.get_nominals)(i.c, p, n),
                }
            }
        }) else {
            return;
        };
        if o.status != OK {
            assert!(out.iter().all(|v| v.to_bits() == SENTINEL.to_bits()), "a refused {name} wrote into the array");
            return;
        }
        assert!(out[NX..].iter().all(|v| v.to_bits() == SENTINEL.to_bits()), "{name} wrote past nx = {NX}");
        let values = &out[..NX];
        match (which, &o.after) {
            (Vector::Nominals, _) => {
                let want: Vec<f64> = SLOTS.iter().map(|s| s.nominal).collect();
                assert_eq!(bits(values), bits(&want), "{name} {values:?}, the model crate's nominals {want:?}");
            }
            (Vector::States, Some(after)) => assert_eq!(bits(values), bits(&states_of(after)), "{name} differs from the state variables"),
            (Vector::Derivatives, Some(after)) => check_derivatives(after, values, name),
            (_, None) => {}
        }
    }

    fn directional(&mut self, slot: Slot, unknowns: &[Pick], knowns: &[(Pick, Real)], arrays: Arrays) {
        let Some(me) = self.live(slot).map(|l| l.me) else { return };
        let kind = arrays.kind();
        let (unknowns, knowns): (&[Pick], &[(Pick, Real)]) = if kind == ArrayKind::Empty { (&[], &[]) } else { (unknowns, knowns) };
        let u_vrs: Vec<u32> = unknowns.iter().map(|p| p.get()).collect();
        let k_vrs: Vec<u32> = knowns.iter().map(|(p, _)| p.get()).collect();
        let seeds: Vec<f64> = knowns.iter().zip(&k_vrs).map(|((_, r), &vr)| r.get(vr)).collect();
        let t = table();
        let real = |vr: u32| model_description::by_value_reference(vr).is_some_and(|v| v.ty == model_description::Type::Real);
        let unknown_ok = |vr: u32| real(vr) && (t.outputs.contains(&vr) || (me && t.derivatives.contains(&vr)));
        let known_ok = |vr: u32| real(vr) && (t.inputs.contains(&vr) || (me && t.states.contains(&vr)));
        let null_unknowns = kind == ArrayKind::NullVr && !u_vrs.is_empty();
        let null_seeds = kind == ArrayKind::NullValues && !seeds.is_empty();
        let valid = !null_unknowns && !null_seeds && u_vrs.iter().all(|&v| unknown_ok(v)) && k_vrs.iter().all(|&v| known_ok(v)) && seeds.iter().all(|s| s.is_finite());
        let mut out = vec![SENTINEL; u_vrs.len()];
        let Some(o) = self.call(slot, F::GetDirectionalDerivative, "fmi2GetDirectionalDerivative", Expect::ok_if(valid), None, |i| {
            let or_null = |empty: bool, null: bool| empty || null;
            let up = if or_null(u_vrs.is_empty(), null_unknowns) { ptr::null() } else { u_vrs.as_ptr() };
            let kp = if k_vrs.is_empty() { ptr::null() } else { k_vrs.as_ptr() };
            let sp = if or_null(seeds.is_empty(), null_seeds) { ptr::null() } else { seeds.as_ptr() };
            let op = if out.is_empty() { ptr::null_mut() } else { out.as_mut_ptr() };
            // SAFETY: each non-NULL array holds its count of elements.
            unsafe { (i.api.get_directional_derivative)(i.c, up, u_vrs.len(), kp, k_vrs.len(), sp, op) }
        }) else {
            return;
        };
        if o.status != OK || !me {
            return;
        }
        // State derivatives against the model crate's matrices: A dx + B du (and 2 ay d ay).
        let Some(at) = o.before.as_ref() else { return };
        let Some(r) = Reference::of(at) else { return };
        let mut dfull = [0.0; NX];
        let mut du = vec![0.0; t.inputs.len()];
        for (&vr, &s) in k_vrs.iter().zip(&seeds) {
            if let Some(k) = t.states.iter().position(|&v| v == vr) {
                dfull[k] += s;
            } else if let Some(j) = t.inputs.iter().position(|&v| v == vr) {
                du[j] += s;
            }
        }
        let (want, bound) = r.along(&states_of(at), &reference::inputs(&inputs_of(at)), &dfull, &reference::inputs(&du));
        for (&vr, &got) in u_vrs.iter().zip(&out) {
            let Some(k) = t.derivatives.iter().position(|&v| v == vr) else { continue };
            if !(want[k].is_finite() && bound[k].is_finite() && got.is_finite()) {
                continue;
            }
            let tolerance = 1e-8 * bound[k];
            assert!(
                (got - want[k]).abs() <= tolerance,
                "fmi2GetDirectionalDerivative of {} along {:?} = {got}, the model's matrices give {} (round-off bound {tolerance:e})",
                SLOTS[k].name,
                k_vrs.iter().zip(&seeds).collect::<Vec<_>>(),
                want[k]
            );
        }
    }

    /// A solver's explicit Euler steps in continuous-time mode: the states
    /// and derivatives read, time and `x + h·ẋ` set, the step completed,
    /// each call checked as above.
    fn euler_steps(&mut self, slot: Slot, h: f64, count: u8) {
        for _ in 0..=(count % 8) {
            let Some(live) = self.live(slot) else { return };
            if !(live.me && live.st == St::ContinuousTime) {
                return;
            }
            let (x, dx) = (read(&live.inst, Vector::States), read(&live.inst, Vector::Derivatives));
            let t = live.time + h;
            if self.set_time(slot, t) != Some(OK) {
                return;
            }
            let next: Vec<f64> = x.iter().zip(&dx).map(|(x, d)| x + h * d).collect();
            if self.set_states(slot, next, Count(0)) != Some(OK) || self.completed_integrator_step(slot, false) != Some(OK) {
                return;
            }
        }
    }
}
