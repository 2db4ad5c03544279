//! The vehicle as an ordinary differential equation for a solver outside
//! (FMI Model Exchange, 2.0 or 3.0): `ẋ = A x + B u + Bp p` on one fixed
//! state vector for every layout, plus the integral behind the running RMS,
//! with exact directional derivatives of the state derivatives and of the
//! outputs. Nothing here knows FMI.
//!
//! The model's own state count depends on the layout (12 to 18). The
//! solver's vector is always the full set, [`SLOTS`]: the six coordinates,
//! their rates, every series-branch state any layout has, and `∫ay² dt`. A
//! slot the layout does not use is constant 0 (its derivative is 0 and what
//! a solver sets there is ignored).

use crate::inputs::Inputs;
use crate::outputs::Outputs;
use crate::vehicle::{Vehicle, NQ};

/// One entry of the full state vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slot {
    /// The model's state name ([`Vehicle::state_names`]), or `ayIntegral`.
    pub name: &'static str,
    pub unit: &'static str,
    /// Unit of its time derivative.
    pub derivative_unit: &'static str,
    /// Its order of magnitude in a run (solvers scale error tolerances by it).
    pub nominal: f64,
    pub description: &'static str,
}

const fn slot(name: &'static str, unit: &'static str, derivative_unit: &'static str, nominal: f64, description: &'static str) -> Slot {
    Slot { name, unit, derivative_unit, nominal, description }
}

/// Number of slots: the largest model (Ly5/Ly6 with `ksy`, `bsy` finite, Lx2) has 18 states, plus the integral.
pub const N_SLOTS: usize = 19;

/// The integral's slot, last.
pub const AY_INTEGRAL: usize = N_SLOTS - 1;

/// The full state vector, in order.
pub const SLOTS: [Slot; N_SLOTS] = [
    slot("y1", "m", "m/s", 1e-3, "front wheelset lateral displacement"),
    slot("psi1", "rad", "rad/s", 1e-3, "front wheelset yaw angle"),
    slot("y2", "m", "m/s", 1e-3, "rear wheelset lateral displacement"),
    slot("psi2", "rad", "rad/s", 1e-3, "rear wheelset yaw angle"),
    slot("yv", "m", "m/s", 1e-3, "carbody lateral displacement"),
    slot("psiv", "rad", "rad/s", 1e-3, "carbody yaw angle"),
    slot("dy1", "m/s", "m/s2", 1e-2, "front wheelset lateral velocity"),
    slot("dpsi1", "rad/s", "rad/s2", 1e-2, "front wheelset yaw rate"),
    slot("dy2", "m/s", "m/s2", 1e-2, "rear wheelset lateral velocity"),
    slot("dpsi2", "rad/s", "rad/s2", 1e-2, "rear wheelset yaw rate"),
    slot("dyv", "m/s", "m/s2", 1e-2, "carbody lateral velocity"),
    slot("dpsiv", "rad/s", "rad/s2", 1e-2, "carbody yaw rate"),
    slot("lateral1.F", "N", "N/s", 1e2, "series-branch force of the front lateral struts (Ly3-Ly6 with ksy below rigid; else 0)"),
    slot("lateral1.w", "m/s", "m/s2", 1e-2, "series-inerter velocity of the front lateral struts (Ly5, Ly6 with bsy below rigid; else 0)"),
    slot("lateral2.F", "N", "N/s", 1e2, "series-branch force of the rear lateral struts (Ly3-Ly6 with ksy below rigid; else 0)"),
    slot("lateral2.w", "m/s", "m/s2", 1e-2, "series-inerter velocity of the rear lateral struts (Ly5, Ly6 with bsy below rigid; else 0)"),
    slot("yaw1.F", "N", "N/s", 1e2, "series-branch force of the front longitudinal struts (Lx2 with ksx below rigid; else 0)"),
    slot("yaw2.F", "N", "N/s", 1e2, "series-branch force of the rear longitudinal struts (Lx2 with ksx below rigid; else 0)"),
    slot("ayIntegral", "m2/s3", "m2/s4", 1e-3, "integral of the squared carbody lateral acceleration since the start (carbody.ayRms = sqrt(ayIntegral / t))"),
];

/// Where each of a vehicle's states sits in the full vector.
#[derive(Debug, Clone, PartialEq)]
pub struct SlotMap {
    /// `slot_of[k]`: the slot of model state `k`.
    slot_of: Vec<usize>,
}

impl SlotMap {
    /// From the struts' branches, in the order of the model's states
    /// (`q`, `q'`, then each strut's `F`, `w`): no names built on the solver's hot path.
    pub fn new(vehicle: &Vehicle) -> SlotMap {
        use crate::network::SeriesBranch;
        let mut slot_of: Vec<usize> = (0..2 * NQ).collect();
        // The F and w slots of lateral struts 1, 2 and yaw struts 1, 2 (yaw has no w).
        let slots = [(12, Some(13)), (14, Some(15)), (16, None), (17, None)];
        for (strut, (f, w)) in vehicle.struts().iter().zip(slots) {
            match strut.branch {
                SeriesBranch::SpringDamper { .. } => slot_of.push(f),
                SeriesBranch::DamperInerter { .. } => slot_of.push(w.expect("a yaw strut has no inerter")),
                SeriesBranch::SpringDamperInerter { .. } => slot_of.extend([f, w.expect("a yaw strut has no inerter")]),
                SeriesBranch::Open | SeriesBranch::Damper { .. } => {}
            }
        }
        SlotMap { slot_of }
    }

    /// Whether `slot` holds a state of this vehicle (the integral always does).
    pub fn is_used(&self, slot: usize) -> bool {
        slot == AY_INTEGRAL || self.slot_of.contains(&slot)
    }

    /// The full vector of the model state `x` and the integral.
    pub fn gather(&self, x: &[f64], ay_integral: f64) -> [f64; N_SLOTS] {
        let mut full = [0.0; N_SLOTS];
        for (k, &s) in self.slot_of.iter().enumerate() {
            full[s] = x[k];
        }
        full[AY_INTEGRAL] = ay_integral;
        full
    }

    /// The model state and the integral in a full vector (unused slots ignored).
    pub fn scatter(&self, full: &[f64; N_SLOTS]) -> (Vec<f64>, f64) {
        (self.slot_of.iter().map(|&s| full[s]).collect(), full[AY_INTEGRAL])
    }
}

/// The vehicle's right-hand side on the full vector.
pub struct ContinuousVehicle<'a> {
    pub vehicle: &'a Vehicle,
    pub slots: &'a SlotMap,
}

impl ContinuousVehicle<'_> {
    /// `ẋ = A x + B u + Bp p` (unused slots 0) and `d/dt ∫ay² = ay²`.
    pub fn derivatives(&self, full: &[f64; N_SLOTS], u: &Inputs) -> [f64; N_SLOTS] {
        let (x, _) = self.slots.scatter(full);
        let (xdot, qdd) = self.linear_part(&x, u);
        let ay = qdd[crate::vehicle::coord::YV];
        let mut d = self.slots.gather(&xdot, 0.0);
        d[AY_INTEGRAL] = ay * ay;
        d
    }

    /// `A dx + B du + Bp dp`, and `2 ay d(ay)` for the integral: the exact
    /// derivative of [`Self::derivatives`] at `(full, u)` along `(dfull, du)`.
    pub fn derivatives_along(&self, full: &[f64; N_SLOTS], u: &Inputs, dfull: &[f64; N_SLOTS], du: &Inputs) -> [f64; N_SLOTS] {
        let (x, _) = self.slots.scatter(full);
        let (dx, _) = self.slots.scatter(dfull);
        let (dxdot, dqdd) = self.linear_part(&dx, du);
        let mut d = self.slots.gather(&dxdot, 0.0);
        let yv = crate::vehicle::coord::YV;
        d[AY_INTEGRAL] = 2.0 * self.vehicle.accelerations(&x, u)[yv] * dqdd[yv];
        d
    }

    /// The outputs' exact derivative at `(x, u)` along `(dx, du)` (model
    /// states): every output but the wear numbers is linear in `(x, u)`, so
    /// its derivative is the output at the direction; a wear number
    /// `f11 νx² + νy (f22 νy + f23 νφ)` is quadratic in the creepages, which
    /// are linear.
    pub fn outputs_along(&self, x: &[f64], u: &Inputs, dx: &[f64], du: &Inputs) -> Outputs {
        let at = self.vehicle.outputs(x, u);
        let mut along = self.vehicle.outputs(dx, du);
        let d = self.vehicle.derived();
        for (w, dw) in at.wheelsets.iter().zip(along.wheelsets.iter_mut()) {
            for (wheel, dwheel) in [(&w.left, &mut dw.left), (&w.right, &mut dw.right)] {
                let (vx, vy, vz) = (wheel.creep_x, wheel.creep_y, wheel.creep_spin);
                let (dvx, dvy, dvz) = (dwheel.creep_x, dwheel.creep_y, dwheel.creep_spin);
                dwheel.tgamma = 2.0 * d.f11 * vx * dvx + dvy * (d.f22 * vy + d.f23 * vz) + vy * (d.f22 * dvy + d.f23 * dvz);
            }
        }
        along.tgamma = along.wheelsets.iter().map(|w| w.left.tgamma + w.right.tgamma).sum::<f64>() / 4.0;
        along
    }

    /// `A x + B u + Bp p` on the model's own states, and the accelerations
    /// `q''` in it (the caller's `ay` is one of them: not computed twice).
    fn linear_part(&self, x: &[f64], u: &Inputs) -> (Vec<f64>, [f64; NQ]) {
        let n = x.len();
        let v = self.vehicle;
        let (track, ports) = (u.as_array(), u.ports.as_array());
        let qdd = v.accelerations(x, u);
        let xdot = (0..n)
            .map(|r| {
                if r < NQ {
                    x[NQ + r]
                } else if r < 2 * NQ {
                    qdd[r - NQ]
                } else {
                    let a = (0..n).map(|c| v.a()[(r, c)] * x[c]).sum::<f64>();
                    let b = (0..track.len()).map(|c| v.b()[(r, c)] * track[c]).sum::<f64>();
                    let p = (0..ports.len()).map(|c| v.b_ports()[(r, c)] * ports[c]).sum::<f64>();
                    a + b + p
                }
            })
            .collect();
        (xdot, qdd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{LateralLayout, LongitudinalLayout, Param, Parameters};

    fn largest() -> Vehicle {
        let p = Parameters::default()
            .with_layouts(LateralLayout::Ly6, LongitudinalLayout::Lx2)
            .with(Param::Ksy, 3e5)
            .and_then(|p| p.with(Param::Bsy, 5e3))
            .and_then(|p| p.with(Param::Ksx, 5e6))
            .unwrap();
        Vehicle::new(&p)
    }

    fn sample(n: usize, seed: f64) -> Vec<f64> {
        (0..n).map(|k| 1e-3 * ((k as f64 + seed) * 1.7).sin()).collect()
    }

    fn inputs(seed: f64) -> Inputs {
        let v = sample(crate::N_INPUTS, seed);
        let mut a = [0.0; crate::N_INPUTS];
        a.copy_from_slice(&v);
        a[6..].iter_mut().for_each(|p| *p *= 1e6);
        Inputs::from_vector(a)
    }

    /// Each model state sits in the slot of its name, in every layout.
    #[test]
    fn slots_follow_the_state_names() {
        for ly in crate::params::LateralLayout::ALL {
            for lx in crate::params::LongitudinalLayout::ALL {
                for bsy in [5e3, crate::RIGID] {
                    let p = Parameters::default().with_layouts(ly, lx).with(Param::Ksy, 3e5).and_then(|p| p.with(Param::Bsy, bsy)).and_then(|p| p.with(Param::Ksx, 5e6)).unwrap();
                    let v = Vehicle::new(&p);
                    let names: Vec<&str> = SlotMap::new(&v).slot_of.iter().map(|&s| SLOTS[s].name).collect();
                    assert_eq!(names, v.state_names(), "{ly:?} {lx:?} bsy = {bsy}");
                }
            }
        }
    }

    /// The largest model fills every slot; the default vehicle the twelve of `q`, `q̇`.
    #[test]
    fn the_full_vector_holds_every_layout() {
        assert_eq!(largest().n_states() + 1, N_SLOTS);
        let map = SlotMap::new(&largest());
        assert!((0..N_SLOTS).all(|s| map.is_used(s)));
        let map = SlotMap::new(&Vehicle::new(&Parameters::default()));
        assert_eq!((0..N_SLOTS).filter(|&s| map.is_used(s)).count(), 13);
    }

    /// The derivatives are `A x + B u + Bp p` of the state-space matrices.
    #[test]
    fn derivatives_are_the_state_space_equation() {
        for vehicle in [largest(), Vehicle::new(&Parameters::default())] {
            let map = SlotMap::new(&vehicle);
            let x = sample(vehicle.n_states(), 0.3);
            let u = inputs(0.9);
            let full = map.gather(&x, 0.5);
            let d = ContinuousVehicle { vehicle: &vehicle, slots: &map }.derivatives(&full, &u);
            let xv = nalgebra::DVector::from_column_slice(&x);
            let uv = nalgebra::DVector::from_column_slice(&u.to_vector());
            let expected = vehicle.a() * xv + vehicle.input_matrix() * uv;
            let (got, _) = map.scatter(&d);
            for (g, e) in got.iter().zip(expected.iter()) {
                assert!((g - e).abs() <= 1e-12 * e.abs().max(1e-6), "{g} vs {e}");
            }
            let ay = vehicle.outputs(&x, &u).carbody.ay;
            assert_eq!(d[AY_INTEGRAL], ay * ay);
        }
    }

    /// Directional derivatives against central differences (the outputs are
    /// at most quadratic: central differences are exact up to rounding).
    #[test]
    fn directions_match_central_differences() {
        let vehicle = largest();
        let map = SlotMap::new(&vehicle);
        let cv = ContinuousVehicle { vehicle: &vehicle, slots: &map };
        let (x, u) = (sample(vehicle.n_states(), 0.1), inputs(0.2));
        let (dx, du) = (sample(vehicle.n_states(), 2.0), inputs(3.0));
        let h = 1e-3;
        let shift = |s: f64| {
            let xs: Vec<f64> = x.iter().zip(&dx).map(|(a, b)| a + s * b).collect();
            let us: Vec<f64> = u.to_vector().iter().zip(du.to_vector()).map(|(a, b)| a + s * b).collect();
            (xs, Inputs::from_vector(us.try_into().unwrap()))
        };
        let ((xp, up), (xm, um)) = (shift(h), shift(-h));
        let along = cv.outputs_along(&x, &u, &dx, &du);
        let (p, m) = (vehicle.outputs(&xp, &up), vehicle.outputs(&xm, &um));
        let fd = |a: f64, b: f64| (a - b) / (2.0 * h);
        let close = |got: f64, want: f64| (got - want).abs() <= 1e-6 * want.abs().max(1e-9);
        assert!(close(along.tgamma, fd(p.tgamma, m.tgamma)), "{} {}", along.tgamma, fd(p.tgamma, m.tgamma));
        assert!(close(along.wheelsets[1].left.tgamma, fd(p.wheelsets[1].left.tgamma, m.wheelsets[1].left.tgamma)));
        assert!(close(along.carbody.ay, fd(p.carbody.ay, m.carbody.ay)));
        assert!(close(along.wheelsets[0].suspension_force, fd(p.wheelsets[0].suspension_force, m.wheelsets[0].suspension_force)));
        let (fp, fm) = (map.gather(&xp, 0.0), map.gather(&xm, 0.0));
        let d = cv.derivatives_along(&map.gather(&x, 0.0), &u, &map.gather(&dx, 0.0), &du);
        let (dp, dm) = (cv.derivatives(&fp, &up), cv.derivatives(&fm, &um));
        for s in 0..N_SLOTS {
            assert!(close(d[s], fd(dp[s], dm[s])), "slot {}: {} vs {}", SLOTS[s].name, d[s], fd(dp[s], dm[s]));
        }
    }
}
