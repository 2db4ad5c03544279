//! The state-space model `ẋ = A x + B u` assembled from MODEL.md's equations.
//!
//! State `x = [q, q̇, z]` with `q = [y1, ψ1, y2, ψ2, yv, ψv]` and `z` the
//! internal states of the series branches (lateral strut 1, lateral strut 2,
//! yaw strut 1, yaw strut 2, in that order). Track inputs
//! `u = [yt1, κ1, θ1, yt2, κ2, θ2]` and port inputs
//! `p = [Fa1, Fa2, τa1, τa2, Fe_f, Fe_r, Fe, Me]` (see [`crate::Inputs`]):
//! `ẋ = A x + B u + Bp p`.
//!
//! The generalised forces are written as `M q̈ = −K q − C q̇ + E z + Bq u + Bqp p`,
//! the branch states as `ż = Zv q̇ + Zz z`. `Bp` is kept apart from `B` so
//! that everything computed from `B` (the exact step of the track inputs,
//! frequency responses) is exactly what it was before the ports existed.

use nalgebra::{DMatrix, DVector};

use crate::derived::Derived;
use crate::network::{SeriesBranch, Strut};
use crate::params::{LateralLayout, LongitudinalLayout, Param, Parameters};

/// Number of generalised coordinates.
pub const NQ: usize = 6;
pub use crate::inputs::{NP, NU};

/// Indices into `q`.
pub mod coord {
    pub const Y1: usize = 0;
    pub const PSI1: usize = 1;
    pub const Y2: usize = 2;
    pub const PSI2: usize = 3;
    pub const YV: usize = 4;
    pub const PSIV: usize = 5;
}

/// The vehicle at one set of parameters: its struts and state-space matrices.
#[derive(Debug, Clone)]
pub struct Vehicle {
    params: Parameters,
    derived: Derived,
    /// Lateral struts of wheelsets 1, 2, then yaw struts of wheelsets 1, 2.
    struts: [Strut; 4],
    /// Offset of each strut's branch states in `z`.
    offsets: [usize; 4],
    mass: DMatrix<f64>,
    /// Static stiffness (suspension springs and contact).
    stiffness: DMatrix<f64>,
    /// `Bq`: generalised force per unit track input.
    input_forces: DMatrix<f64>,
    /// `Bqp`: generalised force per unit port input.
    port_forces: DMatrix<f64>,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    b_ports: DMatrix<f64>,
    /// Rows `NQ..2NQ` of `[A | B]`, row-major: `q̈` from `[x, u]` on the output hot path.
    acceleration_rows: Vec<f64>,
    /// The same by columns (`n + NU` of them), for the vectorised sums.
    acceleration_columns: Vec<[f64; NQ]>,
    /// Rows `NQ..2NQ` of `Bp`, row-major: the direct feedthrough of the ports into `q̈`.
    port_acceleration_rows: Vec<f64>,
    /// The largest coefficient of the outputs (`Vehicle::output_coefficient_bound`).
    output_coefficients: f64,
}

/// `s_i`: +1 for the front wheelset, −1 for the rear.
pub fn wheelset_sign(i: usize) -> f64 {
    if i == 0 {
        1.0
    } else {
        -1.0
    }
}

/// Parameters that are each in range but together give no usable model
/// (masses so small or large that the mass matrix cannot be inverted in
/// floating point, or matrices that overflow).
#[derive(Debug, Clone, PartialEq)]
pub struct AssemblyError(pub String);

impl std::fmt::Display for AssemblyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for AssemblyError {}

impl Vehicle {
    /// Assembles the model; panics where [`Vehicle::try_new`] fails, which
    /// needs parameters far outside any physical vehicle (e.g. subnormal masses).
    pub fn new(params: &Parameters) -> Vehicle {
        Vehicle::try_new(params).unwrap_or_else(|e| panic!("{e}"))
    }

    /// Assembles the model, or says why these (valid) parameters give none.
    pub fn try_new(params: &Parameters) -> Result<Vehicle, AssemblyError> {
        let p = params;
        let d = Derived::new(p);
        let struts = struts(p);
        let mut offsets = [0; 4];
        let mut nz = 0;
        for (o, s) in offsets.iter_mut().zip(&struts) {
            *o = nz;
            nz += s.branch.n_states();
        }
        let n = 2 * NQ + nz;

        let mut mass = DMatrix::from_diagonal(&DVector::from_vec(vec![
            p.get(Param::Mw),
            p.get(Param::Iw),
            p.get(Param::Mw),
            p.get(Param::Iw),
            p.get(Param::Mv),
            p.get(Param::Iv),
        ]));
        let mut k = DMatrix::zeros(NQ, NQ);
        let mut c = DMatrix::zeros(NQ, NQ);
        let mut e = DMatrix::zeros(NQ, nz);
        let mut zv = DMatrix::zeros(nz, NQ);
        let mut zz = DMatrix::zeros(nz, nz);

        for (s, &o) in struts.iter().zip(&offsets) {
            let a = DVector::from_row_slice(&s.a);
            let aat = &a * a.transpose();
            k += &aat * (s.count * s.stiffness);
            mass += &aat * (s.count * s.inertance);
            match s.branch {
                SeriesBranch::Open => {}
                SeriesBranch::Damper { c: cb } => c += &aat * (s.count * cb),
                SeriesBranch::SpringDamper { k: kb, c: cb } => {
                    e.set_column(o, &(&a * -s.count));
                    zv.set_row(o, &(a.transpose() * kb));
                    zz[(o, o)] = -kb / cb;
                }
                SeriesBranch::DamperInerter { c: cb, b: bb } => {
                    c += &aat * (s.count * cb);
                    e.set_column(o, &(&a * (s.count * cb)));
                    zv.set_row(o, &(a.transpose() * (cb / bb)));
                    zz[(o, o)] = -cb / bb;
                }
                SeriesBranch::SpringDamperInerter { k: kb, c: cb, b: bb } => {
                    e.set_column(o, &(&a * -s.count));
                    zv.set_row(o, &(a.transpose() * kb));
                    zz[(o, o)] = -kb / cb;
                    zz[(o, o + 1)] = -kb;
                    zz[(o + 1, o)] = 1.0 / bb;
                }
            }
        }
        add_contact(p, &d, &mut k, &mut c);
        let bq = input_forces(p, &d);
        let bqp = port_forces(p);

        let minv = mass
            .clone()
            .cholesky()
            .map(|c| c.inverse())
            .filter(|m| m.iter().all(|v| v.is_finite()))
            .ok_or_else(|| AssemblyError(format!("the mass matrix (masses mw = {}, mv = {}, inertias Iw = {}, Iv = {}) cannot be inverted in floating point", p.get(Param::Mw), p.get(Param::Mv), p.get(Param::Iw), p.get(Param::Iv))))?;
        let mut a = DMatrix::zeros(n, n);
        let mut b = DMatrix::zeros(n, NU);
        a.view_mut((0, NQ), (NQ, NQ)).fill_with_identity();
        a.view_mut((NQ, 0), (NQ, NQ)).copy_from(&(-&minv * &k));
        a.view_mut((NQ, NQ), (NQ, NQ)).copy_from(&(-&minv * &c));
        a.view_mut((NQ, 2 * NQ), (NQ, nz)).copy_from(&(&minv * &e));
        a.view_mut((2 * NQ, NQ), (nz, NQ)).copy_from(&zv);
        a.view_mut((2 * NQ, 2 * NQ), (nz, nz)).copy_from(&zz);
        b.view_mut((NQ, 0), (NQ, NU)).copy_from(&(&minv * &bq));
        let mut b_ports = DMatrix::zeros(n, NP);
        b_ports.view_mut((NQ, 0), (NQ, NP)).copy_from(&(&minv * &bqp));
        let port_acceleration_rows: Vec<f64> = (NQ..2 * NQ).flat_map(|r| b_ports.row(r).iter().copied().collect::<Vec<_>>()).collect();

        let mut acceleration_rows = Vec::with_capacity(NQ * (n + NU));
        for r in NQ..2 * NQ {
            acceleration_rows.extend(a.row(r).iter().chain(b.row(r).iter()));
        }
        let width = n + NU;
        let acceleration_columns = (0..width).map(|j| std::array::from_fn(|r| acceleration_rows[r * width + j])).collect();
        if !a.iter().chain(b.iter()).all(|v| v.is_finite()) {
            return Err(AssemblyError("the parameters overflow the state-space matrices (a non-finite entry)".into()));
        }
        // `Bp` is not checked: a non-finite entry (absurd masses or lever arms)
        // only shows when that port is non-zero, and is refused there.
        let mut vehicle = Vehicle {
            params: p.clone(),
            derived: d,
            struts,
            offsets,
            mass,
            stiffness: k,
            input_forces: bq,
            port_forces: bqp,
            a,
            b,
            b_ports,
            acceleration_rows,
            acceleration_columns,
            port_acceleration_rows,
            output_coefficients: f64::INFINITY,
        };
        vehicle.output_coefficients = vehicle.output_coefficient_bound();
        Ok(vehicle)
    }

    pub(crate) fn output_coefficients(&self) -> f64 {
        self.output_coefficients
    }

    pub fn params(&self) -> &Parameters {
        &self.params
    }
    pub fn derived(&self) -> &Derived {
        &self.derived
    }
    /// Number of states, 12 to 18.
    pub fn n_states(&self) -> usize {
        self.a.nrows()
    }
    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }
    /// Input matrix of the track inputs `[yt1, κ1, θ1, yt2, κ2, θ2]`.
    pub fn b(&self) -> &DMatrix<f64> {
        &self.b
    }
    /// Input matrix of the port inputs `[Fa1, Fa2, τa1, τa2, Fe_f, Fe_r, Fe, Me]`.
    pub fn b_ports(&self) -> &DMatrix<f64> {
        &self.b_ports
    }
    /// `[B | Bp]`: every input, in the order of [`crate::inputs::INPUT_NAMES`].
    pub fn input_matrix(&self) -> DMatrix<f64> {
        let n = self.n_states();
        let mut all = DMatrix::zeros(n, NU + NP);
        all.view_mut((0, 0), (n, NU)).copy_from(&self.b);
        all.view_mut((0, NU), (n, NP)).copy_from(&self.b_ports);
        all
    }
    /// Rows `NQ..2NQ` of `[A | B]`, row-major.
    pub(crate) fn acceleration_rows(&self) -> &[f64] {
        &self.acceleration_rows
    }
    /// Rows `NQ..2NQ` of `[A | B]` by columns.
    pub(crate) fn acceleration_columns(&self) -> &[[f64; NQ]] {
        &self.acceleration_columns
    }
    /// Rows `NQ..2NQ` of `Bp`, row-major.
    pub(crate) fn port_acceleration_rows(&self) -> &[f64] {
        &self.port_acceleration_rows
    }
    pub fn mass_matrix(&self) -> &DMatrix<f64> {
        &self.mass
    }
    /// Static stiffness of suspension springs and contact: `M q̈ = −K q + …`.
    pub fn stiffness_matrix(&self) -> &DMatrix<f64> {
        &self.stiffness
    }
    /// Generalised forces per unit track input.
    pub fn input_force_matrix(&self) -> &DMatrix<f64> {
        &self.input_forces
    }
    /// Generalised forces per unit port input.
    pub fn port_force_matrix(&self) -> &DMatrix<f64> {
        &self.port_forces
    }
    pub fn struts(&self) -> &[Strut; 4] {
        &self.struts
    }

    /// The branch states of strut `s` within the full state `x`.
    pub fn branch_states<'x>(&self, s: usize, x: &'x [f64]) -> &'x [f64] {
        let o = 2 * NQ + self.offsets[s];
        &x[o..o + self.struts[s].branch.n_states()]
    }

    /// Names of the states, for diagnostics and CSV headers.
    pub fn state_names(&self) -> Vec<String> {
        let q = ["y1", "psi1", "y2", "psi2", "yv", "psiv"];
        let mut names: Vec<String> = q.iter().map(|s| s.to_string()).collect();
        names.extend(q.iter().map(|s| format!("d{s}")));
        let strut = ["lateral1", "lateral2", "yaw1", "yaw2"];
        for (s, name) in self.struts.iter().zip(strut) {
            match s.branch {
                SeriesBranch::SpringDamper { .. } => names.push(format!("{name}.F")),
                SeriesBranch::DamperInerter { .. } => names.push(format!("{name}.w")),
                SeriesBranch::SpringDamperInerter { .. } => {
                    names.push(format!("{name}.F"));
                    names.push(format!("{name}.w"));
                }
                SeriesBranch::Open | SeriesBranch::Damper { .. } => {}
            }
        }
        names
    }

    /// Kinetic energy plus the energy in every suspension spring and inerter
    /// (contact terms excluded). Without creep and contact stiffness it can only fall.
    pub fn suspension_energy(&self, x: &[f64]) -> f64 {
        let q = DVector::from_row_slice(&x[..NQ]);
        let qd = DVector::from_row_slice(&x[NQ..2 * NQ]);
        let kinetic = 0.5 * qd.dot(&(&self.mass * &qd));
        let mut potential = 0.0;
        for (i, s) in self.struts.iter().enumerate() {
            let d = s.deflection(q.as_slice());
            potential += s.count * (0.5 * s.stiffness * d * d + s.branch.stored_energy(self.branch_states(i, x)));
        }
        kinetic + potential
    }
}

/// The four strut positions with their networks, per the chosen layouts.
fn struts(p: &Parameters) -> [Strut; 4] {
    let (lwx, lx) = (p.get(Param::Lwx), p.get(Param::Lx));
    let ly = p.lateral_layout();
    let lateral_branch = SeriesBranch::new(
        if ly.has_series_spring() { p.get(Param::Ksy) } else { f64::INFINITY },
        p.get(Param::Csy),
        if ly.has_series_inerter() { p.get(Param::Bsy) } else { f64::INFINITY },
    );
    let bsyp = if ly.has_parallel_inerter() { p.get(Param::Bsyp) } else { 0.0 };
    let yaw_branch = SeriesBranch::new(
        match p.longitudinal_layout() {
            LongitudinalLayout::Lx1 => f64::INFINITY,
            LongitudinalLayout::Lx2 => p.get(Param::Ksx),
        },
        p.get(Param::Csx),
        f64::INFINITY,
    );
    let lateral = |a| Strut { a, count: 2.0, stiffness: p.get(Param::Ky), inertance: bsyp, branch: lateral_branch };
    let yaw = |a| Strut { a, count: 2.0, stiffness: p.get(Param::Kx), inertance: 0.0, branch: yaw_branch };
    // δ_i = yv + s_i lwx ψv − y_i ; each axlebox's yaw element sees lx (ψv − ψ_i).
    [
        lateral([-1.0, 0.0, 0.0, 0.0, 1.0, lwx]),
        lateral([0.0, 0.0, -1.0, 0.0, 1.0, -lwx]),
        yaw([0.0, -lx, 0.0, 0.0, 0.0, lx]),
        yaw([0.0, 0.0, 0.0, -lx, 0.0, lx]),
    ]
}

/// Wheel–rail contact: creep damping, creep coupling, contact-angle stiffness.
fn add_contact(p: &Parameters, d: &Derived, k: &mut DMatrix<f64>, c: &mut DMatrix<f64>) {
    let (v, lwy, r0, lambda) = (p.speed(), p.get(Param::Lwy), p.get(Param::R0), p.get(Param::Lambda));
    for i in 0..2 {
        let (y, psi) = (2 * i, 2 * i + 1);
        // m_w ÿ = … − (2 f22/V) ẏ + 2 f22 ψ + G y
        c[(y, y)] += 2.0 * d.f22 / v;
        k[(y, psi)] -= 2.0 * d.f22;
        k[(y, y)] -= d.gravitational_stiffness;
        // I_w ψ̈ = … − (2 f11 lwy²/V) ψ̇ − (2 f11 λ lwy / r0) y
        c[(psi, psi)] += 2.0 * d.f11 * lwy * lwy / v;
        k[(psi, y)] += 2.0 * d.f11 * lambda * lwy / r0;
    }
}

/// `Bq`: the track's displacement (through `e_i = y_i − yt_i`), curvature and cant.
fn input_forces(p: &Parameters, d: &Derived) -> DMatrix<f64> {
    use coord::*;
    let (v, g) = (p.speed(), p.get(Param::G));
    let (mw, mv) = (p.get(Param::Mw), p.get(Param::Mv));
    let (lwy, r0, lambda) = (p.get(Param::Lwy), p.get(Param::R0), p.get(Param::Lambda));
    let kx_moment = 2.0 * p.get(Param::Kx) * p.get(Param::Lx).powi(2) * p.get(Param::Lwx);
    let mut bq = DMatrix::zeros(NQ, NU);
    for i in 0..2 {
        let (y, psi) = (2 * i, 2 * i + 1);
        let (yt, kappa, theta) = (3 * i, 3 * i + 1, 3 * i + 2);
        let s = wheelset_sign(i);
        bq[(y, yt)] = -d.gravitational_stiffness;
        bq[(y, kappa)] = mw * v * v;
        bq[(y, theta)] = -mw * g;
        bq[(psi, yt)] = 2.0 * d.f11 * lambda * lwy / r0;
        bq[(psi, kappa)] = 2.0 * d.f11 * lwy * lwy + s * kx_moment;
        bq[(YV, kappa)] = mv * v * v / 2.0;
        bq[(YV, theta)] = -mv * g / 2.0;
        bq[(PSIV, kappa)] = -s * kx_moment;
    }
    bq
}

/// `Bqp`: the ports of MODEL.md, "Ports for co-simulation". Actuator `i`
/// acts between wheelset `i` and the carbody at `x = s_i lwx`; the end
/// forces act at `x = ±Lc`.
fn port_forces(p: &Parameters) -> DMatrix<f64> {
    use coord::*;
    let (lwx, lc) = (p.get(Param::Lwx), p.get(Param::CarbodyHalfLength));
    // Columns of p = [Fa1, Fa2, τa1, τa2, Fe_f, Fe_r, Fe, Me].
    const FE_F: usize = 4;
    const FE_R: usize = 5;
    const FE: usize = 6;
    const ME: usize = 7;
    let mut bqp = DMatrix::zeros(NQ, NP);
    for i in 0..2 {
        let (y, psi) = (2 * i, 2 * i + 1);
        let (force, torque) = (i, 2 + i);
        bqp[(y, force)] = 1.0;
        bqp[(YV, force)] = -1.0;
        bqp[(PSIV, force)] = -wheelset_sign(i) * lwx;
        bqp[(psi, torque)] = 1.0;
        bqp[(PSIV, torque)] = -1.0;
    }
    bqp[(YV, FE_F)] = 1.0;
    bqp[(PSIV, FE_F)] = lc;
    bqp[(YV, FE_R)] = 1.0;
    bqp[(PSIV, FE_R)] = -lc;
    bqp[(YV, FE)] = 1.0;
    bqp[(PSIV, ME)] = 1.0;
    bqp
}

impl LateralLayout {
    /// Short description used in reports.
    pub fn describe(self) -> &'static str {
        match self {
            LateralLayout::Ly1 => "Ky || csy",
            LateralLayout::Ly2 => "Ky || csy || bsyp",
            LateralLayout::Ly3 => "Ky || (ksy - csy)",
            LateralLayout::Ly4 => "Ky || (ksy - csy) || bsyp",
            LateralLayout::Ly5 => "Ky || (ksy - csy - bsy)",
            LateralLayout::Ly6 => "Ky || (ksy - csy - bsy) || bsyp",
        }
    }
}
