//! Exact discretisation of `ẋ = A x + B u` over a step `h`, with the input held
//! (zero-order hold) or linear over the step (first-order hold), and the exact
//! integral of the squared carbody acceleration over the step.
//!
//! Both come from the autonomous augmented system `ż = F z`,
//! `z = [x, u, u̇]`, `F = [[A, B, 0], [0, 0, I], [0, 0, 0]]`:
//! `z(h) = e^{Fh} z(0)` gives `x(h) = Φ x + Γ0 u + Γ1 u̇`, and
//! `∫₀ʰ a_y² dt = z(0)ᵀ W z(0)` with `W = ∫₀ʰ e^{Fᵀt} cᵀc e^{Ft} dt`
//! (Van Loan, 1978), `a_y = c z` the carbody row of `A x + B u`.
//!
//! Large `h‖F‖` is handled by computing both at `h / 2^k` and doubling:
//! `Φ(2h) = Φ(h)²`, `W(2h) = W(h) + Φ(h)ᵀ W(h) Φ(h)`, so a step of 10⁶ s is as
//! exact as one of 1 ms. The doublings are bounded by [`MAX_HALVINGS`].
//!
//! The port inputs (`Bp`) have an exponential of their own, [`PortStep`], of
//! the system with every input, `z = [x, u, p, u̇, ṗ]`: only its port columns
//! are used (`Γp`, and the rows and columns of `W` that involve `p` and `ṗ`).
//! The track part is the exponential of `[x, u, u̇]` alone, so its bits do not
//! depend on the ports (more columns would change the balancing, the norm and
//! the number of doublings), and the port part is computed only once a port
//! is non-zero. By superposition, `x(h) = Φ x + Γ0 u + Γ1 u̇ + Γp0 p + Γp1 ṗ`
//! and `∫ a_y² = z_tᵀ W z_t + (2 z_t + z_p)ᵀ W z_p` with `z = z_t + z_p`.

use std::fmt;

use nalgebra::DMatrix;

use crate::kernels::{all_finite, dot, Gram, Support, Update, MAX_WIDTH, ROWS};
use crate::vehicle::{coord, Vehicle, NP, NQ, NU};

/// Augmented-state size for the largest model (18 states + u + u̇).
pub const MAX_AUGMENTED: usize = MAX_WIDTH;
/// The same with the ports (18 states + u + p + u̇ + ṗ).
const MAX_AUGMENTED_PORTS: usize = 18 + 2 * (NU + NP);

/// At most this many doublings, a step of up to 2^100 ≈ 1.3e30 times the
/// vehicle's fastest time scale (the balanced `1/‖F‖₁`). The default vehicle
/// (`‖F‖₁` ≈ 852 /s) needs 30 for a step of 10⁶ s; only parameters tens of decades from any
/// vehicle need more, and each doubling multiplies the round-off of the
/// step by up to two, so past this the result would be neither exact nor
/// cheap (a thousand doublings for norms near 1e300).
pub const MAX_HALVINGS: i32 = 100;

/// A step longer than the exact discretisation can span.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepTooLong {
    pub h: f64,
    /// `h ‖F‖₁` of the balanced augmented matrix: the step in units of the
    /// vehicle's fastest time scale (infinite when it overflows).
    pub scale: f64,
}

impl fmt::Display for StepTooLong {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "a step of h = {:e} s is {:.3e} times the vehicle's fastest time scale, more than the 2^{MAX_HALVINGS} the exact step can span: take shorter steps (or check the parameters: no vehicle is that stiff)",
            self.h, self.scale
        )
    }
}

/// The exact step of one vehicle for one step size.
#[derive(Debug, Clone)]
pub struct Discretisation {
    h: f64,
    n: usize,
    /// `[Φ | Γ0 | Γ1]`, `n × (n + 12)`.
    update: Update,
    /// `W`, from its packed upper triangle.
    gram: Gram,
    /// Computed when a step first has a non-zero port.
    ports: Option<PortStep>,
}

/// The port inputs' part of the exact step (module documentation).
#[derive(Debug, Clone)]
pub struct PortStep {
    /// `[Γp0 | Γp1]`, row-major, `n × 2 NP`.
    update: Vec<f64>,
    /// Columns of the full system's `W` for `[p, ṗ]`, row-major,
    /// `(n + 2 (NU + NP)) × 2 NP`.
    gram: Vec<f64>,
}

impl Discretisation {
    /// Refused when `h ‖F‖₁` (balanced) overflows or exceeds `2^MAX_HALVINGS`:
    /// no step that long can be computed exactly. `h` must be positive and finite.
    pub fn new(vehicle: &Vehicle, h: f64) -> Result<Discretisation, StepTooLong> {
        let n = vehicle.n_states();
        let m = n + 2 * NU;
        let (phi, w) = exponential_and_gram(vehicle.a(), vehicle.b(), h)?;

        let mut rows = Vec::with_capacity(n * m);
        for i in 0..n {
            rows.extend(phi.row(i).iter());
        }
        let update = Update::new(rows, n, m);
        // Row i of the packed triangle: W_ii, 2 W_i,i+1, … (W is symmetric).
        let gram = Gram::new(m, |i, j| if i == j { w[(i, i)] } else { w[(i, j)] + w[(j, i)] });
        Ok(Discretisation { h, n, update, gram, ports: None })
    }

    /// The port part, computed on first use.
    fn ports(&mut self, vehicle: &Vehicle) -> Result<&PortStep, StepTooLong> {
        if self.ports.is_none() {
            let n = self.n;
            let (phi, w) = exponential_and_gram(vehicle.a(), &vehicle.input_matrix(), self.h)?;
            let columns: Vec<usize> = port_columns(n).collect();
            let mut update = Vec::with_capacity(n * columns.len());
            for i in 0..n {
                update.extend(columns.iter().map(|&j| phi[(i, j)]));
            }
            let mut gram = Vec::with_capacity(w.nrows() * columns.len());
            for i in 0..w.nrows() {
                gram.extend(columns.iter().map(|&j| w[(i, j)]));
            }
            self.ports = Some(PortStep { update, gram });
        }
        Ok(self.ports.as_ref().expect("computed above"))
    }

    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// Advances `x` by one step; returns `∫ a_y² dt` over it. With `slope`
    /// `None` the input is held (ZOH), otherwise `u(t) = u + (t − t0) slope`.
    /// If the new state or the integral would not be finite (an unstable
    /// vehicle over a very long step), `x` is left as it was and `None` returned.
    pub fn advance(&self, x: &mut [f64], u: &[f64; NU], slope: Option<&[f64; NU]>) -> Option<f64> {
        self.advance_adding(x, u, slope, 0.0)
    }

    /// [`Discretisation::advance`] adding the step's integral to `running`
    /// (the integral so far): returns the sum, and refuses the step (`x`
    /// untouched) when that sum would not be finite either, so that the
    /// caller needs no copy of `x` to undo it.
    pub fn advance_adding(&self, x: &mut [f64], u: &[f64; NU], slope: Option<&[f64; NU]>, running: f64) -> Option<f64> {
        let n = self.n;
        let full = n + 2 * NU;
        let m = if slope.is_some() { full } else { n + NU };
        // z = [x, u, u̇]; the states are taken whatever their value (kernels::Support).
        let support = Support::build(n, |z| {
            z[..n].copy_from_slice(x);
            z[n..n + NU].copy_from_slice(u);
            if let Some(du) = slope {
                z[n + NU..full].copy_from_slice(du);
            }
        });
        let z = &support.values()[..m];

        let integral = gram_integral(&self.gram, z, &support);
        let mut next = [0.0; ROWS];
        propagate(&self.update, z, &support, &mut next[..n]);
        let total = running + integral.max(0.0);
        if !(integral.is_finite() && total.is_finite() && all_finite(&next[..n])) {
            return None;
        }
        x.copy_from_slice(&next[..n]);
        Some(total)
    }

    /// [`Discretisation::advance_adding`] with the port inputs `p` (held, or
    /// linear with `p_slope`) added by superposition; `ports` is this step's
    /// [`PortStep`] ([`DiscretisationCache::get_with_ports`]).
    #[allow(clippy::too_many_arguments)]
    pub fn advance_with_ports(
        &self,
        ports: &PortStep,
        x: &mut [f64],
        u: &[f64; NU],
        slope: Option<&[f64; NU]>,
        p: &[f64; NP],
        p_slope: Option<&[f64; NP]>,
        running: f64,
    ) -> Option<f64> {
        let n = self.n;
        if ports.update.len() != n * 2 * NP {
            return None; // the port part of another vehicle's discretisation
        }
        let mut before = [0.0; MAX_AUGMENTED];
        before[..n].copy_from_slice(x);
        let before = &before[..n];
        let track = self.advance(x, u, slope)?;
        // z = [x, u, p, u̇, ṗ] of the full system, split into z_t (x, u, u̇) and z_p (p, ṗ).
        let m = n + 2 * (NU + NP);
        let mut zt = [0.0; MAX_AUGMENTED_PORTS];
        zt[..n].copy_from_slice(before);
        zt[n..n + NU].copy_from_slice(u);
        if let Some(du) = slope {
            zt[n + NU + NP..n + 2 * NU + NP].copy_from_slice(du);
        }
        let mut zp = [0.0; 2 * NP];
        zp[..NP].copy_from_slice(p);
        if let Some(dp) = p_slope {
            zp[NP..].copy_from_slice(dp);
        }
        let mut zp_full = [0.0; MAX_AUGMENTED_PORTS];
        for (j, col) in port_columns(n).enumerate() {
            zp_full[col] = zp[j];
        }
        // (2 z_t + z_p)ᵀ (W z_p): W z_p from the stored port columns of W.
        let mut cross = 0.0;
        for i in 0..m {
            let wz = dot(&ports.gram[i * 2 * NP..(i + 1) * 2 * NP], &zp);
            cross += (2.0 * zt[i] + zp_full[i]) * wz;
        }
        let mut next = [0.0; MAX_AUGMENTED_PORTS];
        for (i, xi) in next[..n].iter_mut().enumerate() {
            *xi = x[i] + dot(&ports.update[i * 2 * NP..(i + 1) * 2 * NP], &zp);
        }
        let integral = track + cross;
        let total = running + integral.max(0.0);
        if !(integral.is_finite() && total.is_finite() && all_finite(&next[..n])) {
            x.copy_from_slice(before);
            return None;
        }
        x.copy_from_slice(&next[..n]);
        Some(total)
    }
}

/// Indices of `p` and `ṗ` in the full augmented state `[x, u, p, u̇, ṗ]` of `n` states.
fn port_columns(n: usize) -> impl Iterator<Item = usize> {
    let p = n + NU;
    let dp = n + 2 * NU + NP;
    (p..p + NP).chain(dp..dp + NP)
}

/// `(e^{Fh}, W)` of the augmented `F = [[A, B, 0], [0, 0, I], [0, 0, 0]]`
/// (state `[x, u, u̇]` for the columns of `b`) with `a_y` the carbody row of
/// `A x + B u`, or why no exact step of length `h` exists.
fn exponential_and_gram(a: &DMatrix<f64>, b: &DMatrix<f64>, h: f64) -> Result<(DMatrix<f64>, DMatrix<f64>), StepTooLong> {
    if !(h > 0.0 && h.is_finite()) {
        return Err(StepTooLong { h, scale: f64::NAN });
    }
    let (n, k) = (a.nrows(), b.ncols());
    let m = n + 2 * k;
    let mut f = DMatrix::zeros(m, m);
    f.view_mut((0, 0), (n, n)).copy_from(a);
    f.view_mut((0, n), (n, k)).copy_from(b);
    f.view_mut((n, n + k), (k, k)).fill_with_identity();
    let ay_row = NQ + coord::YV;
    let mut c = DMatrix::zeros(1, m);
    c.view_mut((0, 0), (1, n)).copy_from(&a.row(ay_row));
    c.view_mut((0, n), (1, k)).copy_from(&b.row(ay_row));

    // The states mix metres, radians and newtons: balance first,
    // F = D F̃ D⁻¹ with D diagonal (powers of two, so exact), then
    // e^{Fh} = D e^{F̃h} D⁻¹ and W = D⁻¹ W̃ D⁻¹ with c̃ = c D.
    let d = crate::balancing::balance(&mut f);
    for (j, dj) in d.iter().enumerate() {
        c[(0, j)] *= dj;
    }
    let q = c.transpose() * &c;

    // Halve until ‖F̃ h₀‖₁ ≤ 1, where the Van Loan exponential is well scaled.
    let norm = f.column_iter().map(|col| col.abs().sum()).fold(0.0, f64::max);
    let scale = norm * h;
    if !scale.is_finite() || scale > 2f64.powi(MAX_HALVINGS) {
        return Err(StepTooLong { h, scale });
    }
    let halvings = if scale > 1.0 { scale.log2().ceil() as i32 } else { 0 };
    let h0 = h / 2f64.powi(halvings);
    let (mut phi, mut w) = van_loan(&f, &q, h0);
    for _ in 0..halvings {
        w = &w + phi.transpose() * &w * &phi;
        phi = &phi * &phi;
    }
    for i in 0..m {
        for j in 0..m {
            phi[(i, j)] *= d[i] / d[j];
            w[(i, j)] /= d[i] * d[j];
        }
    }
    Ok((phi, w))
}

/// `zᵀ W z` (kept apart so that profiles show it).
#[inline(never)]
fn gram_integral(gram: &Gram, z: &[f64], support: &Support) -> f64 {
    gram.form(z, support)
}

/// `next = [Φ | Γ0 | Γ1] z` (kept apart so that profiles show it).
#[inline(never)]
fn propagate(update: &Update, z: &[f64], support: &Support, next: &mut [f64]) {
    update.apply(z, support, next)
}


/// `(e^{Fh}, ∫₀ʰ e^{Fᵀt} Q e^{Ft} dt)` from one exponential of the block matrix
/// `[[−Fᵀ, Q], [0, F]] h` (its blocks are `e^{−Fᵀh}`, `e^{−Fᵀh} W` and `e^{Fh}`).
fn van_loan(f: &DMatrix<f64>, q: &DMatrix<f64>, h: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let m = f.nrows();
    // The W block is linear in Q: normalise it so that it does not drive the
    // exponential's scaling, and scale back afterwards.
    let q_scale = q.amax();
    let q_scale = if q_scale > 0.0 { q_scale } else { 1.0 };
    let mut big = DMatrix::zeros(2 * m, 2 * m);
    big.view_mut((0, 0), (m, m)).copy_from(&(-f.transpose() * h));
    big.view_mut((0, m), (m, m)).copy_from(&(q * (h / q_scale)));
    big.view_mut((m, m), (m, m)).copy_from(&(f * h));
    let e = big.exp();
    let phi = e.view((m, m), (m, m)).into_owned();
    let w = phi.transpose() * e.view((0, m), (m, m));
    // Symmetrise: W is symmetric; round-off is not.
    let w = (&w + w.transpose()) * (0.5 * q_scale);
    (phi, w)
}

/// A few discretisations keyed by step size, so a fixed-step master pays once
/// and a master that alternates between a handful of sizes pays once per size.
#[derive(Debug, Clone, Default)]
pub struct DiscretisationCache {
    entries: Vec<Discretisation>,
}

impl DiscretisationCache {
    const CAPACITY: usize = 8;

    /// The discretisation for `h`, or why there is none.
    pub fn get(&mut self, vehicle: &Vehicle, h: f64) -> Result<&Discretisation, StepTooLong> {
        self.front(vehicle, h)?;
        Ok(&self.entries[0])
    }

    /// The discretisation for `h` with its port part.
    pub fn get_with_ports(&mut self, vehicle: &Vehicle, h: f64) -> Result<(&Discretisation, &PortStep), StepTooLong> {
        self.front(vehicle, h)?;
        self.entries[0].ports(vehicle)?;
        let d = &self.entries[0];
        Ok((d, d.ports.as_ref().expect("computed above")))
    }

    /// Moves (or puts) the discretisation for `h` to the front.
    fn front(&mut self, vehicle: &Vehicle, h: f64) -> Result<(), StepTooLong> {
        if let Some(i) = self.entries.iter().position(|d| d.h.to_bits() == h.to_bits()) {
            // Most recently used first: a fixed-step run hits index 0.
            if i != 0 {
                let d = self.entries.remove(i);
                self.entries.insert(0, d);
            }
        } else {
            if self.entries.len() == Self::CAPACITY {
                self.entries.pop();
            }
            self.entries.insert(0, Discretisation::new(vehicle, h)?);
        }
        Ok(())
    }

    pub fn clear(&mut self) {
        self.entries.clear();
    }
}
