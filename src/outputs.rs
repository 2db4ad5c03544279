//! Outputs at a state (MODEL.md, "Contact outputs").

use crate::inputs::Inputs;
use crate::params::Param;
use crate::vehicle::{wheelset_sign, Vehicle, NP, NQ, NU};

/// Kinematics of one body.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BodyMotion {
    /// Lateral displacement [m].
    pub y: f64,
    /// Yaw angle [rad].
    pub yaw: f64,
    /// Lateral velocity [m/s].
    pub vy: f64,
    /// Yaw rate [rad/s].
    pub yaw_rate: f64,
    /// Lateral acceleration [m/s²].
    pub ay: f64,
    /// Yaw acceleration [rad/s²].
    pub yaw_acceleration: f64,
}

/// Creepages, creep forces (rail on wheel, vehicle axes) and wear number of one wheel.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Wheel {
    pub creep_x: f64,
    pub creep_y: f64,
    pub creep_spin: f64,
    /// Longitudinal creep force [N].
    pub fx: f64,
    /// Lateral creep force [N].
    pub fy: f64,
    /// Wear number `Tγ` [N].
    pub tgamma: f64,
}

/// Everything about one wheelset.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Wheelset {
    pub motion: BodyMotion,
    /// The `+y` (outer-rail) wheel.
    pub left: Wheel,
    pub right: Wheel,
    /// Total lateral force of both axleboxes' lateral networks on the wheelset (+y) [N].
    pub suspension_force: f64,
    /// Total yaw moment of both longitudinal networks on the wheelset, including
    /// the curving pre-deflection of `Kx` [N·m].
    pub suspension_moment: f64,
    /// Lateral suspension deflection `δ_i = yv + s_i lwx ψv − y_i` [m]
    /// (carbody relative to wheelset, at the wheelset).
    pub deflection: f64,
    /// `δ̇_i` [m/s].
    pub deflection_rate: f64,
}

/// Lateral motion of a point of the carbody.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PointMotion {
    /// Lateral displacement [m].
    pub y: f64,
    /// Lateral velocity [m/s].
    pub vy: f64,
}

/// All outputs of the vehicle at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Outputs {
    pub wheelsets: [Wheelset; 2],
    pub carbody: BodyMotion,
    /// The carbody's front end, `x = +Lc`: `yv + Lc ψv`, `ẏv + Lc ψ̇v`.
    pub carbody_front: PointMotion,
    /// The carbody's rear end, `x = −Lc`: `yv − Lc ψv`, `ẏv − Lc ψ̇v`.
    pub carbody_rear: PointMotion,
    /// Mean `Tγ` of the four wheels [N].
    pub tgamma: f64,
}

impl Outputs {
    /// Number of values in [`Outputs::to_array`].
    pub const LEN: usize = 2 * 22 + 6 + 2 + 2 + 1;

    /// Every value, in one fixed order (the inverse of [`Outputs::from_array`]):
    /// a master that reads many outputs indexes this once per step.
    #[inline(always)]
    pub fn to_array(&self) -> [f64; Outputs::LEN] {
        let mut a = [0.0; Outputs::LEN];
        let mut k = 0;
        let mut put = |v: f64| {
            a[k] = v;
            k += 1;
        };
        let motion = |m: &BodyMotion, put: &mut dyn FnMut(f64)| [m.y, m.yaw, m.vy, m.yaw_rate, m.ay, m.yaw_acceleration].into_iter().for_each(put);
        let wheel = |w: &Wheel, put: &mut dyn FnMut(f64)| [w.creep_x, w.creep_y, w.creep_spin, w.fx, w.fy, w.tgamma].into_iter().for_each(put);
        for w in &self.wheelsets {
            motion(&w.motion, &mut put);
            wheel(&w.left, &mut put);
            wheel(&w.right, &mut put);
            [w.suspension_force, w.suspension_moment, w.deflection, w.deflection_rate].into_iter().for_each(&mut put);
        }
        motion(&self.carbody, &mut put);
        [self.carbody_front.y, self.carbody_front.vy, self.carbody_rear.y, self.carbody_rear.vy, self.tgamma].into_iter().for_each(&mut put);
        a
    }

    /// The outputs whose [`Outputs::to_array`] is `a`.
    pub fn from_array(a: [f64; Outputs::LEN]) -> Outputs {
        let mut values = a.into_iter();
        let mut next = || values.next().expect("LEN values");
        let motion = |next: &mut dyn FnMut() -> f64| BodyMotion { y: next(), yaw: next(), vy: next(), yaw_rate: next(), ay: next(), yaw_acceleration: next() };
        let wheel = |next: &mut dyn FnMut() -> f64| Wheel { creep_x: next(), creep_y: next(), creep_spin: next(), fx: next(), fy: next(), tgamma: next() };
        let wheelset = |next: &mut dyn FnMut() -> f64| Wheelset {
            motion: motion(next),
            left: wheel(next),
            right: wheel(next),
            suspension_force: next(),
            suspension_moment: next(),
            deflection: next(),
            deflection_rate: next(),
        };
        let wheelsets = [wheelset(&mut next), wheelset(&mut next)];
        let carbody = BodyMotion { y: next(), yaw: next(), vy: next(), yaw_rate: next(), ay: next(), yaw_acceleration: next() };
        let carbody_front = PointMotion { y: next(), vy: next() };
        let carbody_rear = PointMotion { y: next(), vy: next() };
        Outputs { wheelsets, carbody, carbody_front, carbody_rear, tgamma: next() }
    }

    /// The sum of every value: finite exactly when (though not only when)
    /// each value is finite, a cheap first check for masters of the outputs.
    pub fn sum(&self) -> f64 {
        let motion = |m: &BodyMotion| m.y + m.yaw + m.vy + m.yaw_rate + m.ay + m.yaw_acceleration;
        let wheel = |w: &Wheel| w.creep_x + w.creep_y + w.creep_spin + w.fx + w.fy + w.tgamma;
        let wheelset = |w: &Wheelset| motion(&w.motion) + wheel(&w.left) + wheel(&w.right) + w.suspension_force + w.suspension_moment + w.deflection + w.deflection_rate;
        let point = |p: &PointMotion| p.y + p.vy;
        wheelset(&self.wheelsets[0]) + wheelset(&self.wheelsets[1]) + motion(&self.carbody) + point(&self.carbody_front) + point(&self.carbody_rear) + self.tgamma
    }
}

/// The magnitude of state, inputs and coefficients below which
/// [`Vehicle::outputs_surely_finite`] vouches for finite outputs.
const SURELY_FINITE_LIMIT: f64 = 1e30;

/// Every entry at most [`SURELY_FINITE_LIMIT`] in magnitude (NaN is not),
/// without an early exit, so that the comparisons vectorise.
fn surely_small(values: &[f64]) -> bool {
    values.iter().fold(true, |ok, v| ok & (v.abs() <= SURELY_FINITE_LIMIT))
}

impl Vehicle {
    /// Outputs at state `x` with inputs `u` (accelerations need both).
    pub fn outputs(&self, x: &[f64], u: &Inputs) -> Outputs {
        self.outputs_inlined(x, u)
    }

    /// [`Vehicle::outputs`] as [`Outputs::to_array`], written into `out`: inlined
    /// both, so that the values go straight to `out` without the struct between.
    pub fn outputs_into(&self, x: &[f64], u: &Inputs, out: &mut [f64; Outputs::LEN]) {
        *out = self.outputs_inlined(x, u).to_array();
    }

    #[inline(always)]
    fn outputs_inlined(&self, x: &[f64], u: &Inputs) -> Outputs {
        let p = self.params();
        let qdd = self.accelerations(x, u);
        let u = u.as_array();
        let (q, qd) = (&x[..NQ], &x[NQ..2 * NQ]);
        let wheelsets = [self.wheelset_outputs(0, x, &qdd, &u), self.wheelset_outputs(1, x, &qdd, &u)];
        let tgamma = wheelsets.iter().map(|w| w.left.tgamma + w.right.tgamma).sum::<f64>() / 4.0;
        let carbody = body_motion(2, q, qd, &qdd);
        let lc = p.get(Param::CarbodyHalfLength);
        let end = |x: f64| PointMotion { y: carbody.y + x * carbody.yaw, vy: carbody.vy + x * carbody.yaw_rate };
        Outputs { wheelsets, carbody, carbody_front: end(lc), carbody_rear: end(-lc), tgamma }
    }

    /// Wheelset `i`'s outputs at state `x` with accelerations `qdd` and track inputs `u`.
    // Inlined: called as a function it returned its 22 values through memory.
    #[inline(always)]
    fn wheelset_outputs(&self, i: usize, x: &[f64], qdd: &[f64; NQ], u: &[f64; NU]) -> Wheelset {
        let p = self.params();
        let d = self.derived();
        let (q, qd) = (&x[..NQ], &x[NQ..2 * NQ]);
        let (v, lwy, r0, lambda) = (p.speed(), p.get(Param::Lwy), p.get(Param::R0), p.get(Param::Lambda));
        let kx_moment = 2.0 * p.get(Param::Kx) * p.get(Param::Lx).powi(2) * p.get(Param::Lwx);
        let struts = self.struts();
        let m = body_motion(i, q, qd, qdd);
        let (yt, kappa) = (u[3 * i], u[3 * i + 1]);
        let e = m.y - yt;
        let vx = lwy * m.yaw_rate / v + lambda * e / r0 - lwy * kappa;
        let vy = m.vy / v - m.yaw;
        let vz = d.epsilon * e / (r0 * lwy);
        let fy = -(d.f22 * vy + d.f23 * vz);
        let tgamma = d.f11 * vx * vx + vy * (d.f22 * vy + d.f23 * vz);
        let wheel = |vx: f64| Wheel { creep_x: vx, creep_y: vy, creep_spin: vz, fx: d.f11 * vx, fy, tgamma };
        let (lat, yaw) = (&struts[i], &struts[2 + i]);
        let lat_force = lat.element_force(q, qd, qdd, self.branch_states(i, x));
        let yaw_force = yaw.element_force(q, qd, qdd, self.branch_states(2 + i, x));
        Wheelset {
            motion: m,
            left: wheel(vx),
            right: wheel(-vx),
            suspension_force: lat.count * lat_force,
            suspension_moment: yaw.count * p.get(Param::Lx) * yaw_force + wheelset_sign(i) * kx_moment * kappa,
            deflection: lat.deflection(q),
            deflection_rate: lat.deflection(qd),
        }
    }

    /// Whether [`Vehicle::outputs`] at `x`, `u` is surely finite, from
    /// magnitudes alone; `false` means "not known": compute them. In
    /// floating point a result of finite numbers is infinite only by overflow.
    /// With `K` ≥ 1 the largest coefficient ([`Vehicle::output_coefficient_bound`])
    /// and `Z` ≥ 1 the largest entry of `x` and `u`, every intermediate of the
    /// outputs is below `300 K⁵ Z²`: `q̈` (32 terms) ≤ `32 K Z`, a strut force
    /// ≤ `210 K³ Z` (its parallel inerter's `a · q̈`), the yaw moment `count·Lx·F`
    /// ≤ `210 K⁵ Z`, `Tγ` ≤ `24 K⁵ Z²`. With both at most 1e30 that is below
    /// 1e213, rounding included: far from `f64::MAX` (1.8e308).
    pub fn outputs_surely_finite(&self, x: &[f64], u: &Inputs) -> bool {
        self.output_coefficients() <= SURELY_FINITE_LIMIT && surely_small(x) & surely_small(&u.as_array()) & surely_small(&u.ports.as_array())
    }

    /// [`Vehicle::outputs_surely_finite`] with the inputs as their vector
    /// ([`Inputs::to_vector`]): the bound reads magnitudes only, so a caller
    /// that keeps the inputs as a vector needs no [`Inputs`] for it.
    pub fn outputs_surely_finite_vector(&self, x: &[f64], u: &[f64; crate::N_INPUTS]) -> bool {
        self.output_coefficients() <= SURELY_FINITE_LIMIT && surely_small(x) & surely_small(u)
    }

    /// The largest magnitude (at least 1) among the numbers [`Vehicle::outputs`]
    /// multiplies or divides by: the acceleration rows of `[A | B | Bp]`, the
    /// contact coefficients, lengths and their reciprocals, the struts'
    /// coefficients; `Kx Lx² Lwx` enters as `K⁴`. Infinite if one is not finite.
    pub(crate) fn output_coefficient_bound(&self) -> f64 {
        let p = self.params();
        let d = self.derived();
        let (v, lwy, r0) = (p.speed(), p.get(Param::Lwy), p.get(Param::R0));
        let scalars = [
            v,
            1.0 / v,
            lwy,
            r0,
            1.0 / r0,
            1.0 / (r0 * lwy),
            p.get(Param::Lambda),
            p.get(Param::Kx),
            p.get(Param::Lx),
            p.get(Param::Lwx),
            p.get(Param::CarbodyHalfLength),
            d.epsilon,
            d.f11,
            d.f22,
            d.f23,
        ];
        let struts = self.struts().iter().flat_map(|s| {
            let c = match s.branch {
                crate::network::SeriesBranch::Damper { c } | crate::network::SeriesBranch::DamperInerter { c, .. } => c,
                _ => 0.0,
            };
            s.a.into_iter().chain([s.count, s.stiffness, s.inertance, c])
        });
        let matrices = self.acceleration_columns().iter().flatten().chain(self.port_acceleration_rows());
        scalars.into_iter().chain(struts).chain(matrices.copied()).fold(1.0, |k: f64, c| if c.is_finite() { k.max(c.abs()) } else { f64::INFINITY })
    }

    /// `q̈` at state `x` and inputs `u`: rows `NQ..2NQ` of `A x + B u + Bp p`.
    /// With the ports all zero their term is skipped, so that the result is
    /// bit for bit the one without ports (adding `+0` would turn a `−0` into `+0`).
    pub fn accelerations(&self, x: &[f64], u: &Inputs) -> [f64; NQ] {
        let rows = self.acceleration_rows();
        let track = u.as_array();
        let width = x.len() + track.len();
        // By columns, zero entries skipped (as in crate::kernels): the same
        // bits as the two sums per row below, which a row that comes out zero takes.
        let (cx, cu) = self.acceleration_columns().split_at(x.len());
        // The states are rarely zero: summed without the test per column (the same bits).
        let (sx, su) = (dense_column_sums(cx, x), column_sums(cu, &track));
        let mut qdd = [0.0; NQ];
        for (r, out) in qdd.iter_mut().enumerate() {
            *out = sx[r] + su[r];
            if *out == 0.0 {
                let row = &rows[r * width..(r + 1) * width];
                let (rx, ru) = row.split_at(x.len());
                *out = rx.iter().zip(x).map(|(a, b)| a * b).sum::<f64>() + ru.iter().zip(&track).map(|(a, b)| a * b).sum::<f64>();
            }
        }
        if !u.ports.is_zero() {
            let ports = u.ports.as_array();
            let rows = self.port_acceleration_rows();
            for (r, out) in qdd.iter_mut().enumerate() {
                *out += rows[r * NP..(r + 1) * NP].iter().zip(&ports).map(|(a, b)| a * b).sum::<f64>();
            }
        }
        qdd
    }
}

/// Body `i`'s kinematics (0, 1: the wheelsets, 2: the carbody).
fn body_motion(i: usize, q: &[f64], qd: &[f64], qdd: &[f64; NQ]) -> BodyMotion {
    BodyMotion { y: q[2 * i], yaw: q[2 * i + 1], vy: qd[2 * i], yaw_rate: qd[2 * i + 1], ay: qdd[2 * i], yaw_acceleration: qdd[2 * i + 1] }
}

/// `Σ_j column_j z_j` for every row at once, from −0: each row's sum in column
/// order, on the processor's widest vectors (the same bits on each, as in crate::kernels).
#[multiversion::multiversion(targets("x86_64+avx"))]
fn dense_column_sums(columns: &[[f64; NQ]], z: &[f64]) -> [f64; NQ] {
    let mut acc = [-0.0; NQ];
    for (&zj, column) in z.iter().zip(columns) {
        for (a, c) in acc.iter_mut().zip(column) {
            *a += c * zj;
        }
    }
    acc
}

/// `Σ_j column_j z_j` for every row at once, from −0, skipping `z_j = 0`
/// (the columns are finite: the vehicle refuses non-finite matrices).
fn column_sums(columns: &[[f64; NQ]], z: &[f64]) -> [f64; NQ] {
    let mut acc = [-0.0; NQ];
    for (&zj, column) in z.iter().zip(columns) {
        if zj == 0.0 {
            continue;
        }
        for (a, c) in acc.iter_mut().zip(column) {
            *a += c * zj;
        }
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values of ±`m` in a fixed pattern of signs.
    fn signed(n: usize, m: f64) -> Vec<f64> {
        (0..n).map(|k| if k % 3 == 1 { -m } else { m }).collect()
    }

    /// `outputs_into` gives the bits of `outputs(..).to_array()`, in every layout
    /// with and without series dampers, at a state where every output moves.
    #[test]
    fn outputs_into_writes_the_bits_of_the_array_of_outputs() {
        use crate::params::{LateralLayout, LongitudinalLayout, Param, Parameters};
        use crate::{Inputs, Ports};
        let mut compared = 0;
        for ly in LateralLayout::ALL {
            for lx in LongitudinalLayout::ALL {
                for bsy in [5e3, crate::RIGID] {
                    let p = Parameters::default().with_layouts(ly, lx).with(Param::Ksy, 3e5).and_then(|p| p.with(Param::Bsy, bsy)).and_then(|p| p.with(Param::Ksx, 5e6)).unwrap();
                    let vehicle = Vehicle::new(&p);
                    let x: Vec<f64> = (0..vehicle.n_states()).map(|k| 1e-3 * (k as f64 + 1.0).sin()).collect();
                    let u = Inputs { ports: Ports::from_array(std::array::from_fn(|k| 10.0 * (k as f64 + 0.5).cos())), ..Inputs::from_array([2e-3, 1e-3, -4e-3, -1e-3, 1e-3, 3e-3]) };
                    let expected = vehicle.outputs(&x, &u).to_array();
                    let mut out = [f64::NAN; Outputs::LEN];
                    vehicle.outputs_into(&x, &u, &mut out);
                    assert_eq!(out.map(f64::to_bits), expected.map(f64::to_bits), "{ly:?} {lx:?} bsy = {bsy}");
                    assert!(expected.iter().filter(|v| **v != 0.0).count() > Outputs::LEN / 2, "a state that moves the outputs");
                    compared += 1;
                }
            }
        }
        assert_eq!(compared, LateralLayout::ALL.len() * LongitudinalLayout::ALL.len() * 2);
    }

    #[test]
    fn surely_finite_outputs_are_finite_at_the_limit_for_vehicles_far_from_the_defaults() {
        use crate::params::{Param, Parameters};
        use crate::{Inputs, Ports};
        // The defaults, and each positive parameter a million times larger or smaller.
        let mut vehicles = vec![Parameters::default()];
        for p in Param::ALL {
            for f in [1e6, 1e-6] {
                let mut params = Parameters::default();
                let v = params.get(p) * f;
                if v > 0.0 && v.is_finite() && params.set(p, v).is_ok() {
                    vehicles.push(params);
                }
            }
        }
        let mut checked = 0;
        for params in &vehicles {
            let Ok(vehicle) = Vehicle::try_new(params) else { continue };
            // At the largest state and inputs the check accepts (an unchecked
            // Tγ of 1e30 m inputs is ~1e67 N: the bound is far from tight).
            let x = signed(vehicle.n_states(), 1e30);
            let u = Inputs { ports: Ports::from_array(signed(NP, 1e30).try_into().unwrap()), ..Inputs::from_array(signed(6, 1e30).try_into().unwrap()) };
            if vehicle.outputs_surely_finite(&x, &u) {
                let o = vehicle.outputs(&x, &u).to_array();
                assert!(o.iter().all(|v| v.is_finite()), "{params:?}: {o:?}");
                checked += 1;
            }
        }
        assert!(checked > vehicles.len() / 2, "the check accepts most vehicles: {checked} of {}", vehicles.len());
    }

    #[test]
    fn astronomical_values_are_not_surely_finite_and_overflow_the_wear_number() {
        let vehicle = Vehicle::new(&crate::params::Parameters::default());
        let x = vec![0.0; vehicle.n_states()];
        assert!(vehicle.outputs_surely_finite(&x, &Inputs::from_array([0.01, 1e-3, 0.1, 0.01, 1e-3, 0.1])));
        let far = Inputs::from_array([1e200, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert!(!vehicle.outputs_surely_finite(&x, &far));
        assert!(!vehicle.outputs(&x, &far).tgamma.is_finite(), "the case the full check is there for");
        let mut nan = x.clone();
        nan[0] = f64::NAN;
        assert!(!vehicle.outputs_surely_finite(&nan, &Inputs::default()));
    }

    #[test]
    fn the_bound_on_the_input_vector_is_the_bound_on_the_inputs() {
        let vehicle = Vehicle::new(&crate::params::Parameters::default());
        let x = vec![0.0; vehicle.n_states()];
        let ordinary = Inputs::from_array([0.01, 1e-3, 0.1, 0.01, 1e-3, 0.1]);
        assert!(vehicle.outputs_surely_finite_vector(&x, &ordinary.to_vector()));
        // Each entry in turn too large or NaN, the track's and the ports' alike.
        for k in 0..crate::N_INPUTS {
            for bad in [1e200, -1e31, f64::NAN, f64::INFINITY] {
                let mut v = ordinary.to_vector();
                v[k] = bad;
                assert!(!vehicle.outputs_surely_finite(&x, &Inputs::from_vector(v)), "{k}: {bad}");
                assert!(!vehicle.outputs_surely_finite_vector(&x, &v), "{k}: {bad}");
            }
        }
        let mut far = x.clone();
        far[3] = 1e31;
        assert!(!vehicle.outputs_surely_finite_vector(&far, &ordinary.to_vector()));
    }

    #[test]
    fn the_array_form_holds_every_value_once() {
        let a: [f64; Outputs::LEN] = std::array::from_fn(|k| k as f64);
        let o = Outputs::from_array(a);
        assert_eq!(o.to_array(), a);
        assert_eq!((o.wheelsets[1].deflection_rate, o.carbody.ay, o.carbody_rear.vy, o.tgamma), (43.0, 48.0, 53.0, 54.0));
        assert_eq!(o.sum(), (0..Outputs::LEN).sum::<usize>() as f64);
    }
}
