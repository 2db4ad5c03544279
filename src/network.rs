//! Suspension networks (MODEL.md, Fig. 3): a static spring in parallel with an
//! optional parallel inerter and a series branch spring–damper–inerter.
//!
//! A series element may be rigid ([`RIGID`](crate::params::RIGID) or more, `+∞` included); the branch is then built without it,
//! so the reductions Ly3 → Ly1, Ly5 → Ly3, Lx2 → Lx1 … are exact by
//! construction, not by a large number. A zero damper, spring or inerter in a
//! series branch carries no force, so the branch is open.

use crate::params::is_rigid;

/// The series branch of a strut, classified by which of its elements are rigid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SeriesBranch {
    /// Carries no force (a zero element in the chain).
    Open,
    /// Rigid spring and inerter: a plain damper, `F = c ḋ`.
    Damper { c: f64 },
    /// Spring and damper in series (Maxwell), state `F`: `Ḟ/k + F/c = ḋ`.
    SpringDamper { k: f64, c: f64 },
    /// Damper and inerter in series, state `w` (inerter velocity): `F = c (ḋ − w)`, `b ẇ = F`.
    DamperInerter { c: f64, b: f64 },
    /// The full chain, states `F` and `w`: `Ḟ/k + F/c + w = ḋ`, `b ẇ = F`.
    SpringDamperInerter { k: f64, c: f64, b: f64 },
}

impl SeriesBranch {
    /// The chain spring `k` – damper `c` – inerter `b`; `k` and `b` are rigid
    /// at [`RIGID`](crate::params::RIGID) or more (`+∞` included).
    pub fn new(k: f64, c: f64, b: f64) -> SeriesBranch {
        if k == 0.0 || c == 0.0 || b == 0.0 {
            return SeriesBranch::Open;
        }
        match (is_rigid(k), is_rigid(b)) {
            (true, true) => SeriesBranch::Damper { c },
            (false, true) => SeriesBranch::SpringDamper { k, c },
            (true, false) => SeriesBranch::DamperInerter { c, b },
            (false, false) => SeriesBranch::SpringDamperInerter { k, c, b },
        }
    }

    /// Number of internal states the branch adds.
    pub fn n_states(self) -> usize {
        match self {
            SeriesBranch::Open | SeriesBranch::Damper { .. } => 0,
            SeriesBranch::SpringDamper { .. } | SeriesBranch::DamperInerter { .. } => 1,
            SeriesBranch::SpringDamperInerter { .. } => 2,
        }
    }

    /// Branch force from the deflection rate and the branch's own states.
    pub fn force(self, deflection_rate: f64, z: &[f64]) -> f64 {
        match self {
            SeriesBranch::Open => 0.0,
            SeriesBranch::Damper { c } => c * deflection_rate,
            SeriesBranch::SpringDamper { .. } | SeriesBranch::SpringDamperInerter { .. } => z[0],
            SeriesBranch::DamperInerter { c, .. } => c * (deflection_rate - z[0]),
        }
    }

    /// Energy stored in the branch's spring and inerter.
    pub fn stored_energy(self, z: &[f64]) -> f64 {
        match self {
            SeriesBranch::Open | SeriesBranch::Damper { .. } => 0.0,
            SeriesBranch::SpringDamper { k, .. } => z[0] * z[0] / (2.0 * k),
            SeriesBranch::DamperInerter { b, .. } => 0.5 * b * z[0] * z[0],
            SeriesBranch::SpringDamperInerter { k, b, .. } => z[0] * z[0] / (2.0 * k) + 0.5 * b * z[1] * z[1],
        }
    }
}

/// One strut position of the vehicle: `count` identical axlebox elements that
/// all see the deflection `d = a · q`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Strut {
    /// Deflection row over `q = [y1, ψ1, y2, ψ2, yv, ψv]`.
    pub a: [f64; 6],
    /// Identical elements side by side (2 axleboxes per wheelset).
    pub count: f64,
    /// The static spring (`Ky` or `Kx`).
    pub stiffness: f64,
    /// The parallel inerter (`bsyp`, or 0).
    pub inertance: f64,
    pub branch: SeriesBranch,
}

impl Strut {
    pub fn deflection(&self, q: &[f64]) -> f64 {
        dot6(&self.a, q)
    }

    /// Force of one element (static spring + branch + parallel inerter), positive
    /// where the deflection is positive, on the body whose coordinate enters `a` with −1.
    #[inline]
    pub fn element_force(&self, q: &[f64], qd: &[f64], qdd: &[f64], z: &[f64]) -> f64 {
        self.stiffness * self.deflection(q) + self.branch.force(dot6(&self.a, qd), z) + self.inertance * dot6(&self.a, qdd)
    }
}

pub(crate) fn dot6(a: &[f64; 6], q: &[f64]) -> f64 {
    a.iter().zip(q).map(|(a, q)| a * q).sum()
}
