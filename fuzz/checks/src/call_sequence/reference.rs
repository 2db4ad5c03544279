//! The model crate's own answer for a Model Exchange instance: the vehicle
//! rebuilt from the parameters the host reads back, its right-hand side
//! (`railvehicle::continuous`) and its state-space matrices, so the FMU's
//! derivatives and directional derivatives are checked against a second
//! evaluation that shares no code with the FMU's FMI layer.

use model_description::{by_value_reference, variables, Binding, Type};
use railvehicle::continuous::{ContinuousVehicle, SlotMap, AY_INTEGRAL, N_SLOTS};
use railvehicle::{Inputs, Parameters, Vehicle, N_INPUTS, RIGID};

use crate::observe::Observed;
use crate::table::table;

pub struct Reference {
    vehicle: Vehicle,
    slots: SlotMap,
}

/// The value of `vr` in `o` (Real, Integer or Boolean).
pub fn value(o: &Observed, vr: u32) -> Option<f64> {
    let t = table();
    let at = |list: &[u32]| list.iter().position(|&v| v == vr);
    match by_value_reference(vr)?.ty {
        Type::Real => at(&t.reals).map(|k| o.reals[k]),
        Type::Integer => at(&t.integers).map(|k| f64::from(o.integers[k])),
        Type::Boolean => at(&t.booleans).map(|k| f64::from(o.booleans[k])),
    }
}

/// The model's input vector from the inputs in table order.
pub fn inputs(table_inputs: &[f64]) -> Inputs {
    let mut u = [0.0; N_INPUTS];
    for (&vr, &x) in table().inputs.iter().zip(table_inputs) {
        if let Some(Binding::Input(j)) = by_value_reference(vr).map(|v| v.binding) {
            u[j] = x;
        }
    }
    Inputs::from_vector(u)
}

impl Reference {
    /// The vehicle of the parameters in `o`; `None` when the FMU delays the
    /// rear inputs itself (a Co-Simulation state restored into this instance:
    /// its inputs are then not the master's) or the parameters give no vehicle.
    pub fn of(o: &Observed) -> Option<Reference> {
        let mut params = Parameters::default();
        for v in variables() {
            match v.binding {
                Binding::Parameter(p) => {
                    let x = value(o, v.value_reference)?;
                    // Rigid reads as RIGID (importers refuse infinity); the default is +inf.
                    let x = if x == RIGID && p.info().range.allows_infinity() { f64::INFINITY } else { x };
                    params.set(p, x).ok()?;
                }
                Binding::DelayRearInputs if value(o, v.value_reference)? != 0.0 => return None,
                _ => {}
            }
        }
        let vehicle = Vehicle::try_new(&params).ok()?;
        let slots = SlotMap::new(&vehicle);
        Some(Reference { vehicle, slots })
    }

    pub fn is_used(&self, slot: usize) -> bool {
        self.slots.is_used(slot)
    }

    /// `ẋ` on the full vector.
    pub fn derivatives(&self, full: &[f64; N_SLOTS], u: &Inputs) -> [f64; N_SLOTS] {
        ContinuousVehicle { vehicle: &self.vehicle, slots: &self.slots }.derivatives(full, u)
    }

    /// The directional derivative of `ẋ` along `(dfull, du)` from the matrices,
    /// `A dx + B du` (and `2 ay · d ay` for the integral), each entry with a
    /// bound of its round-off: `Σ |A_ij dx_j| + Σ |B_ij du_j|` (times the
    /// same for `ay` in the integral's row).
    pub fn along(&self, full: &[f64; N_SLOTS], u: &Inputs, dfull: &[f64; N_SLOTS], du: &Inputs) -> ([f64; N_SLOTS], [f64; N_SLOTS]) {
        let (a, b) = (self.vehicle.a(), self.vehicle.input_matrix());
        let n = self.vehicle.n_states();
        let (x, _) = self.slots.scatter(full);
        let (dx, _) = self.slots.scatter(dfull);
        let (uv, duv) = (u.to_vector(), du.to_vector());
        let row = |r: usize, x: &[f64], u: &[f64]| -> (f64, f64) {
            let terms = (0..n).map(|c| a[(r, c)] * x[c]).chain((0..N_INPUTS).map(|c| b[(r, c)] * u[c]));
            terms.fold((0.0, 0.0), |(s, m), t| (s + t, m + t.abs()))
        };
        let (mut d, mut bound) = (vec![0.0; n], vec![0.0; n]);
        for r in 0..n {
            (d[r], bound[r]) = row(r, &dx, &duv);
        }
        let mut out = self.slots.gather(&d, 0.0);
        let mut scale = self.slots.gather(&bound, 0.0);
        // ay is the carbody's lateral acceleration, row NQ + yv of the first-order form.
        let yv = railvehicle::vehicle::NQ + railvehicle::vehicle::coord::YV;
        let ((ay, ay_bound), (day, day_bound)) = (row(yv, &x, &uv), row(yv, &dx, &duv));
        out[AY_INTEGRAL] = 2.0 * ay * day;
        scale[AY_INTEGRAL] = 2.0 * (ay_bound * day_bound + ay.abs() * day_bound + ay_bound * day.abs());
        (out, scale)
    }
}
