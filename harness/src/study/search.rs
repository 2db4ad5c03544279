//! A derivative-free, bounded minimiser on the unit box `[0, 1]^d`, global
//! then local, as MATLAB's `patternsearch` (the paper's optimiser) with a
//! multi-start front end:
//!
//! 1. **Sample**: a seeded Latin hypercube of `samples_per_dim · d` points.
//! 2. **Explore**: the samples that are best within their neighbourhood
//!    (no better sample within `radius`, the multi-level single-linkage
//!    rule: one per basin, however shallow), best first, up to
//!    `explore_starts` of them plus the caller's starts, each get a coarse
//!    pattern search down to `coarse_mesh`.
//! 3. **Refine**: the best `refine_starts` distinct coarse results are
//!    searched on down to `min_mesh`.
//!
//! Why: J5 landscapes have narrow valleys walled by instability (Ly5 with a
//! soft series spring, say) beside broad ones; ranking samples by cost alone
//! sends every start into the broad valley.
//!
//! Why a pattern search: the cost (J5) is smooth but may be `+∞` (an
//! unstable vehicle), and the optimum may sit on a face of the box (a rigid
//! element). Polling `x ± Δ e_i` projected onto the box lands exactly on the
//! face, so `t = 1` (rigid) is found exactly, not approached; `+∞` is simply
//! "no improvement". The mesh doubles after a success (opportunistic poll,
//! the successful direction polled first next time) and halves after a
//! failure; a failed coordinate poll is followed by one along a random
//! orthogonal basis before the mesh shrinks, as in OrthoMADS, so that a
//! descent along a boundary not parallel to an axis (a stability limit) is
//! not missed.

use std::collections::HashMap;

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Costs at or above this mark a point that breaks a constraint, ranked by
/// how far (`PENALTY · (1 + violation)`): a search that starts infeasible
/// descends into the feasible region first (a feasibility phase for free),
/// and any feasible cost, however large, beats any infeasible one.
pub const PENALTY: f64 = 1e100;

/// How hard to search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchOptions {
    /// Seed of the samples and poll directions (same seed, same result).
    pub seed: u64,
    /// Latin-hypercube samples per dimension.
    pub samples_per_dim: usize,
    /// Coarse local searches from the best basin representatives.
    pub explore_starts: usize,
    /// Coarse searches end at this mesh.
    pub coarse_mesh: f64,
    /// Coarse results refined to `min_mesh`.
    pub refine_starts: usize,
    /// First mesh size of each local search.
    pub initial_mesh: f64,
    /// A local search stops when its mesh falls below this.
    pub min_mesh: f64,
    /// Stop everything after this many cost evaluations.
    pub max_evaluations: usize,
}

impl Default for SearchOptions {
    /// Thorough: for cheap costs (the spectral J5, ~0.2 ms), 2,000–35,000
    /// evaluations per layout; parameters resolved to ~0.1 %. 200 samples
    /// per dimension, not 100: with 100, one seed in eight stopped 0.7 %
    /// above the best Ly6/Lx2 optimum at Kx = 3.5e6 on track110 (a basin
    /// no sample represented).
    fn default() -> Self {
        SearchOptions {
            seed: 1,
            samples_per_dim: 200,
            explore_starts: 30,
            coarse_mesh: 1.0 / 64.0,
            refine_starts: 2,
            initial_mesh: 0.25,
            min_mesh: 1e-4,
            max_evaluations: 50_000,
        }
    }
}

impl SearchOptions {
    /// For expensive costs (time-domain runs) and CI: a fifth of the
    /// samples, eight coarse searches, one refinement to ~1 %. It may miss
    /// a narrow basin that the default finds.
    pub fn quick() -> Self {
        SearchOptions {
            samples_per_dim: 20,
            explore_starts: 8,
            refine_starts: 1,
            min_mesh: 1e-3,
            max_evaluations: 5_000,
            ..Self::default()
        }
    }
}

/// The outcome of [`minimise`].
#[derive(Debug, Clone, PartialEq)]
pub struct Minimum {
    /// The best point found.
    pub x: Vec<f64>,
    /// Its cost (`+∞` if no finite cost was ever seen).
    pub cost: f64,
    /// Distinct points evaluated.
    pub evaluations: usize,
    /// Evaluations whose cost was `+∞`, NaN or a [`PENALTY`].
    pub infeasible: usize,
    /// Whether the refinements reached `min_mesh` (rather than the budget).
    pub converged: bool,
}

/// Memoised cost: the pattern search re-polls points it has seen.
struct Memo<F> {
    cost: F,
    seen: HashMap<Vec<u64>, f64>,
    infeasible: usize,
    budget: usize,
}

impl<F: FnMut(&[f64]) -> f64> Memo<F> {
    fn eval(&mut self, x: &[f64]) -> f64 {
        let key: Vec<u64> = x.iter().map(|v| v.to_bits()).collect();
        if let Some(&c) = self.seen.get(&key) {
            return c;
        }
        let c = (self.cost)(x);
        // NaN and −∞ are as useless as +∞ to a minimiser.
        let c = if c.is_nan() || c == f64::NEG_INFINITY { f64::INFINITY } else { c };
        if c >= PENALTY {
            self.infeasible += 1;
        }
        self.seen.insert(key, c);
        c
    }
    fn exhausted(&self) -> bool {
        self.seen.len() >= self.budget
    }
}

/// Minimises `cost` over `[0, 1]^d`. `starts` (e.g. a known vehicle) are
/// always explored, before the samples.
pub fn minimise(d: usize, starts: &[Vec<f64>], options: &SearchOptions, cost: impl FnMut(&[f64]) -> f64) -> Minimum {
    let mut memo = Memo { cost, seen: HashMap::new(), infeasible: 0, budget: options.max_evaluations.max(1) };
    if d == 0 {
        let c = memo.eval(&[]);
        return Minimum { x: vec![], cost: c, evaluations: 1, infeasible: memo.infeasible, converged: true };
    }
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);

    // 1. Sample.
    let n = (options.samples_per_dim * d).max(2);
    let mut samples: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n);
    for x in latin_hypercube(d, n, &mut rng) {
        if memo.exhausted() {
            break;
        }
        let c = memo.eval(&x);
        samples.push((x, c));
    }

    // 2. Explore from the caller's starts and the basin representatives.
    let mut explore: Vec<Vec<f64>> = starts.iter().map(|s| s.iter().map(|v| v.clamp(0.0, 1.0)).collect()).collect();
    explore.extend(basin_representatives(&samples, d).into_iter().take(options.explore_starts));
    let mut coarse: Vec<(Vec<f64>, f64)> = Vec::new();
    for x0 in explore {
        let (x, c, _) = pattern_search(&mut memo, x0, options.initial_mesh, options.coarse_mesh, &mut rng);
        if c.is_finite() {
            coarse.push((x, c));
        }
    }

    // 3. Refine the best distinct coarse results.
    coarse.sort_by(|a, b| a.1.total_cmp(&b.1));
    let mut refined: Vec<(Vec<f64>, f64)> = Vec::new();
    let mut converged = true;
    for (x0, _) in &coarse {
        if refined.len() == options.refine_starts.max(1) {
            break;
        }
        if refined.iter().any(|(y, _)| distance(x0, y) < 4.0 * options.coarse_mesh) {
            continue;
        }
        let (x, c, done) = pattern_search(&mut memo, x0.clone(), 2.0 * options.coarse_mesh, options.min_mesh, &mut rng);
        converged &= done;
        refined.push((x, c));
    }
    let best =
        refined.into_iter().chain(samples).min_by(|a, b| a.1.total_cmp(&b.1)).unwrap_or((vec![0.5; d], f64::INFINITY));
    Minimum { x: best.0, cost: best.1, evaluations: memo.seen.len(), infeasible: memo.infeasible, converged }
}

/// The finite samples with no better sample within the radius, best first.
/// The radius, `½ (2d/N)^{1/d}` in the ∞-norm, puts about `2d` samples in
/// each neighbourhood whatever the dimension.
fn basin_representatives(samples: &[(Vec<f64>, f64)], d: usize) -> Vec<Vec<f64>> {
    let radius = 0.5 * (2.0 * d as f64 / samples.len().max(1) as f64).powf(1.0 / d as f64);
    let mut reps: Vec<&(Vec<f64>, f64)> = samples
        .iter()
        .filter(|(x, c)| c.is_finite() && !samples.iter().any(|(y, e)| e < c && distance(x, y) < radius))
        .collect();
    reps.sort_by(|a, b| a.1.total_cmp(&b.1));
    reps.into_iter().map(|(x, _)| x.clone()).collect()
}

/// Generalised pattern search with the `±e_i` basis, projected onto the box.
/// When that poll fails, a second one along `±` the columns of a random
/// orthogonal (Householder) basis is tried before the mesh shrinks, as in
/// OrthoMADS: it finds descent along a boundary that is not parallel to an
/// axis (a stability limit), where the coordinate poll alone would stall.
/// Returns the point, its cost, and whether the mesh reached `min_mesh`.
fn pattern_search<F: FnMut(&[f64]) -> f64>(
    memo: &mut Memo<F>,
    x0: Vec<f64>,
    initial_mesh: f64,
    min_mesh: f64,
    rng: &mut ChaCha8Rng,
) -> (Vec<f64>, f64, bool) {
    let d = x0.len();
    let mut x = x0;
    let mut fx = memo.eval(&x);
    let mut mesh = initial_mesh;
    let mut order: Vec<usize> = (0..2 * d).collect();
    let axes: Vec<Vec<f64>> = (0..d).map(|i| (0..d).map(|j| if i == j { 1.0 } else { 0.0 }).collect()).collect();
    while mesh >= min_mesh {
        if memo.exhausted() {
            return (x, fx, false);
        }
        if let Some(k) = poll(memo, &mut x, &mut fx, &axes, &order, mesh) {
            // Poll the successful direction first next time.
            let dir = order.remove(k);
            order.insert(0, dir);
            mesh = (2.0 * mesh).min(1.0);
        } else if d > 1
            && poll(memo, &mut x, &mut fx, &householder(d, rng), &(0..2 * d).collect::<Vec<_>>(), mesh).is_some()
        {
            mesh = (2.0 * mesh).min(1.0);
        } else {
            mesh *= 0.5;
        }
    }
    (x, fx, true)
}

/// Polls `x ± mesh · basis[i]` (direction `2i` is `+`, `2i + 1` is `−`) in
/// `order`, projected onto the box; moves to the first improvement and
/// returns its position in `order`.
fn poll<F: FnMut(&[f64]) -> f64>(
    memo: &mut Memo<F>,
    x: &mut Vec<f64>,
    fx: &mut f64,
    basis: &[Vec<f64>],
    order: &[usize],
    mesh: f64,
) -> Option<usize> {
    for (k, &dir) in order.iter().enumerate() {
        let sign = if dir % 2 == 0 { mesh } else { -mesh };
        let y: Vec<f64> = x.iter().zip(&basis[dir / 2]).map(|(xi, bi)| (xi + sign * bi).clamp(0.0, 1.0)).collect();
        if y == *x {
            continue;
        }
        let fy = memo.eval(&y);
        if fy < *fx {
            *x = y;
            *fx = fy;
            return Some(k);
        }
    }
    None
}

/// The columns of `I − 2 v vᵀ / |v|²` for a random `v`: an orthonormal basis.
fn householder(d: usize, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
    let v: Vec<f64> = (0..d).map(|_| uniform(rng) - 0.5).collect();
    let norm2: f64 = v.iter().map(|a| a * a).sum::<f64>().max(1e-300);
    (0..d).map(|j| (0..d).map(|i| if i == j { 1.0 } else { 0.0 } - 2.0 * v[i] * v[j] / norm2).collect()).collect()
}

fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
}

/// `n` points in `[0, 1]^d`, one in each of the `n` strata of every axis,
/// from a ChaCha8 stream (reproducible on every platform for a given seed).
fn latin_hypercube(d: usize, n: usize, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
    let mut points = vec![vec![0.0; d]; n];
    for axis in 0..d {
        let mut strata: Vec<usize> = (0..n).collect();
        // Fisher–Yates.
        for i in (1..n).rev() {
            let j = ((uniform(rng) * (i + 1) as f64) as usize).min(i);
            strata.swap(i, j);
        }
        for (p, s) in points.iter_mut().zip(strata) {
            p[axis] = (s as f64 + uniform(rng)) / n as f64;
        }
    }
    points
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn latin_hypercube_fills_every_stratum_and_is_reproducible() {
        let lhs = |seed| latin_hypercube(3, 10, &mut ChaCha8Rng::seed_from_u64(seed));
        let pts = lhs(7);
        for axis in 0..3 {
            let mut strata: Vec<usize> = pts.iter().map(|p| (p[axis] * 10.0) as usize).collect();
            strata.sort();
            assert_eq!(strata, (0..10).collect::<Vec<_>>());
        }
        assert_eq!(pts, lhs(7));
        assert_ne!(pts, lhs(8));
    }

    #[test]
    fn finds_a_corner_exactly() {
        let m = minimise(2, &[], &SearchOptions::default(), |x| (1.0 - x[0]) + (x[1] - 0.3).powi(2));
        assert_eq!(m.x[0], 1.0);
        assert!((m.x[1] - 0.3).abs() < 2e-4, "{:?}", m.x);
    }

    #[test]
    fn infinite_costs_are_avoided() {
        // Infeasible beyond x0 + x1 > 1; the optimum lies on that boundary.
        let m = minimise(2, &[], &SearchOptions::default(), |x| {
            if x[0] + x[1] > 1.0 {
                f64::INFINITY
            } else {
                -(x[0] + 2.0 * x[1])
            }
        });
        assert!(m.cost.is_finite() && m.infeasible > 0);
        assert!(m.cost < -1.999, "{m:?}");
    }

    #[test]
    fn the_budget_is_respected() {
        let opts = SearchOptions { max_evaluations: 50, ..SearchOptions::default() };
        let m = minimise(3, &[], &opts, |x| x.iter().map(|v| (v - 0.37).powi(2)).sum());
        assert!(m.evaluations <= 51 && !m.converged, "{m:?}");
    }
}
