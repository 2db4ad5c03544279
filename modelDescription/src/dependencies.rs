//! `ModelStructure` dependencies, found from the model itself. An output
//! depends on an input or a state when it moves with it within the same
//! instant: each output is evaluated with one unit input or one unit state
//! (everything else zero), which shows its row of `C` and `D` in
//! `y = C x + D u` (for the quadratic wear numbers, of their
//! linearisation's). A state derivative depends on what its row of `[A B]`
//! names; `d/dt ∫ay²` on what `carbody.ay` depends on. The lists follow the
//! model as it changes.

use railvehicle::continuous::{ContinuousVehicle, SlotMap, AY_INTEGRAL, N_SLOTS};
use railvehicle::{Inputs, LateralLayout, LongitudinalLayout, Param, Parameters, Vehicle, N_INPUTS};

use crate::variables::{variables, Binding, OutputQuantity, Variable};

/// Parameter sets whose union shows every structural path: the default vehicle
/// and the largest network with every element finite and non-zero.
fn probes() -> Vec<Parameters> {
    let largest = Parameters::default()
        .with_layouts(LateralLayout::Ly6, LongitudinalLayout::Lx2)
        .with(Param::Ksy, 3e5)
        .and_then(|p| p.with(Param::Bsy, 5e3))
        .and_then(|p| p.with(Param::Bsyp, 1e3))
        .and_then(|p| p.with(Param::Ksx, 5e6))
        .expect("valid probe parameters");
    vec![Parameters::default(), largest]
}

/// A unit change of one input or one state slot.
#[derive(Clone, Copy)]
enum Unit {
    Input(usize),
    Slot(usize),
}

/// The model state and inputs of `unit` for `vehicle` (`None`: a slot it lacks).
fn unit_point(vehicle: &Vehicle, unit: Unit) -> Option<(Vec<f64>, Inputs)> {
    let mut u = [0.0; N_INPUTS];
    let mut full = [0.0; N_SLOTS];
    match unit {
        Unit::Input(j) => u[j] = 1.0,
        Unit::Slot(k) => {
            if !SlotMap::new(vehicle).is_used(k) {
                return None;
            }
            full[k] = 1.0;
        }
    }
    Some((SlotMap::new(vehicle).scatter(&full).0, Inputs::from_vector(u)))
}

/// Inputs and states in table order, with their value references.
fn knowns() -> Vec<(u32, Unit)> {
    variables()
        .iter()
        .filter_map(|v| match v.binding {
            Binding::Input(j) => Some((v.value_reference, Unit::Input(j))),
            Binding::State(k) => Some((v.value_reference, Unit::Slot(k))),
            _ => None,
        })
        .collect()
}

/// Whether `q` moves with `unit` in any probe vehicle.
fn output_moves(vehicles: &[Vehicle], q: OutputQuantity, unit: Unit) -> bool {
    match q {
        // sqrt(∫ay² dt / t): the integral only.
        OutputQuantity::CarbodyAyRms => matches!(unit, Unit::Slot(AY_INTEGRAL)),
        _ => vehicles.iter().any(|veh| unit_point(veh, unit).is_some_and(|(x, u)| q.eval(&veh.outputs(&x, &u)).is_some_and(|y| y != 0.0))),
    }
}

/// For each output (in table order), the value references of the inputs and states it depends on.
pub fn output_dependencies() -> Vec<(&'static Variable, Vec<u32>)> {
    let vehicles: Vec<Vehicle> = probes().iter().map(Vehicle::new).collect();
    let knowns = knowns();
    variables()
        .iter()
        .filter_map(|v| match v.binding {
            Binding::Output(q) => Some((v, q)),
            _ => None,
        })
        .map(|(v, q)| (v, knowns.iter().filter(|(_, unit)| output_moves(&vehicles, q, *unit)).map(|(vr, _)| *vr).collect()))
        .collect()
}

/// For each state derivative (in table order), the value references of the inputs and states it depends on.
pub fn derivative_dependencies() -> Vec<(&'static Variable, Vec<u32>)> {
    let vehicles: Vec<Vehicle> = probes().iter().map(Vehicle::new).collect();
    let knowns = knowns();
    let ay = OutputQuantity::Motion(crate::variables::Body::Carbody, crate::variables::MotionQuantity::Ay);
    let moves = |k: usize, unit: Unit| {
        if k == AY_INTEGRAL {
            // d/dt ∫ay² = ay²: zero at a unit point, but it moves with all that ay moves with.
            return output_moves(&vehicles, ay, unit);
        }
        vehicles.iter().any(|veh| {
            let slots = SlotMap::new(veh);
            unit_point(veh, unit).is_some_and(|(x, u)| {
                let cv = ContinuousVehicle { vehicle: veh, slots: &slots };
                cv.derivatives(&slots.gather(&x, 0.0), &u)[k] != 0.0
            })
        })
    };
    variables()
        .iter()
        .filter_map(|v| match v.binding {
            Binding::Derivative(k) => Some((v, k)),
            _ => None,
        })
        .map(|(v, k)| (v, knowns.iter().filter(|(_, unit)| moves(k, *unit)).map(|(vr, _)| *vr).collect()))
        .collect()
}
