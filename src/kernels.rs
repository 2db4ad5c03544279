//! The exact step's two products, laid out so that the compiler vectorises
//! them: the update `x ← [Φ | Γ0 | Γ1] z` and the quadratic form `zᵀ W z`,
//! each skipping the entries of `z` that are zero (on straight track the
//! curvature and cant inputs, and their slopes).
//!
//! The results are bit for bit those of the row-by-row dot products:
//! - the vectors run across rows, never within a sum: each row's sum still
//!   adds its terms in column order, from −0 as `Iterator::sum` starts;
//! - a skipped term `a · 0` with `a` finite is ±0, and adding ±0 changes a
//!   partial sum only when that sum is zero, and then only its sign; the next
//!   non-zero term wipes that out. So a sum changes only when it comes out
//!   zero: such rows of the update are recomputed in full, and the quadratic
//!   form (`Σ z_i (W z)_i` from +0) never sees the sign of a zero `(W z)_i`;
//! - with a non-finite matrix entry nothing is skipped (`∞ · 0` is NaN).
//!
//! Both loops are compiled twice, for x86-64's baseline SSE2 (two rows per
//! instruction) and for AVX (four), and the processor's best is picked at
//! run time ([`multiversion`]). The two give the same bits: each row's sum is
//! the same sequence of IEEE multiplications and additions (Rust never fuses
//! them into FMAs), only more rows go through one instruction.

use multiversion::multiversion;

/// Rows of the update kernel: the largest model's states.
pub const ROWS: usize = 18;
/// The widest `z`: the largest model's states, `u` and `u̇`.
pub const MAX_WIDTH: usize = ROWS + 12;
/// Rows of the quadratic form handled together: four AVX registers (eight
/// SSE2), so that the 30 rows of the largest model take two passes over `z`.
const BLOCK: usize = 16;
/// Columns stored per matrix, a power of two ≥ [`MAX_WIDTH`]: a column index
/// masked with `SLOTS − 1` needs no bounds check, which would leave the
/// kernels' loops early and so spill their accumulators.
pub const SLOTS: usize = 32;

/// The entries of `z` the kernels add, as bits, with `z` padded to
/// [`SLOTS`]: every non-zero one, and the first `dense` whatever their value
/// (the states, rarely zero: testing them costs more than their terms). A
/// zero term added is one the row-by-row sum adds too, so any such superset
/// gives the same bits. Found once per step, so that the kernels' loops have
/// no test per column (one made the compiler move its accumulators through
/// memory at every column).
#[derive(Debug, Clone)]
pub struct Support {
    z: [f64; SLOTS],
    /// Bit `j` set for a term the kernels add: `j < dense`, or `z_j ≠ 0` (NaN included).
    mask: u32,
}

impl Support {
    /// Only the non-zero entries of `z`.
    #[cfg(test)]
    pub fn new(z: &[f64]) -> Support {
        assert!(z.len() <= MAX_WIDTH, "at most {MAX_WIDTH} entries");
        Support::build(0, |padded| padded[..z.len()].copy_from_slice(z))
    }

    /// The support of the `z` that `fill` writes (into zeros, in place: no
    /// copy of it), with its first `dense ≤ MAX_WIDTH` entries taken as they are.
    #[inline]
    pub fn build(dense: usize, fill: impl FnOnce(&mut [f64; SLOTS])) -> Support {
        assert!(dense <= MAX_WIDTH, "at most {MAX_WIDTH} entries");
        let mut support = Support { z: [0.0; SLOTS], mask: 0 };
        fill(&mut support.z);
        let tested = support.z[dense..MAX_WIDTH].iter().enumerate().fold(0u32, |mask, (j, &v)| mask | (u32::from(v != 0.0) << j));
        support.mask = ((1 << dense) - 1) | (tested << dense);
        support
    }

    /// `z`, padded.
    pub fn values(&self) -> &[f64; SLOTS] {
        &self.z
    }

    /// The terms `(j, z_j)` to add with `j ≥ first`, in column order.
    fn terms(&self, first: usize) -> Terms<'_> {
        Terms { z: &self.z, mask: self.mask & u32::MAX.checked_shl(first as u32).unwrap_or(0) }
    }
}

/// [`Support::terms`].
struct Terms<'a> {
    z: &'a [f64; SLOTS],
    mask: u32,
}

impl Iterator for Terms<'_> {
    type Item = (usize, f64);
    #[inline(always)]
    fn next(&mut self) -> Option<(usize, f64)> {
        if self.mask == 0 {
            return None;
        }
        let j = self.mask.trailing_zeros() as usize;
        self.mask &= self.mask - 1;
        // `j < 32 = SLOTS`: the mask only spares a bounds check.
        Some((j, self.z[j % SLOTS]))
    }
}

/// `[Φ | Γ0 | Γ1]` of `n ≤ ROWS` states, by columns (padded with zeros) and by rows.
#[derive(Debug, Clone)]
pub struct Update {
    /// Column `j` at `j`, zero past `width`.
    columns: Box<[[f64; ROWS]; SLOTS]>,
    /// Row-major, `n × width`: the full sums of rows that come out zero.
    rows: Vec<f64>,
    width: usize,
    skip_zeros: bool,
}

impl Update {
    pub fn new(rows: Vec<f64>, n: usize, width: usize) -> Update {
        assert!(n <= ROWS && width <= MAX_WIDTH && rows.len() == n * width, "an n × width matrix, n ≤ {ROWS}, width ≤ {MAX_WIDTH}");
        let columns = Box::new(std::array::from_fn(|j| std::array::from_fn(|i| if i < n && j < width { rows[i * width + j] } else { 0.0 })));
        let skip_zeros = rows.iter().all(|v| v.is_finite());
        Update { columns, rows, width, skip_zeros }
    }

    /// `next = M z` over the first `z.len()` columns; `support` is `z`'s.
    pub fn apply(&self, z: &[f64], support: &Support, next: &mut [f64]) {
        let m = z.len();
        let row = |i: usize| &self.rows[i * self.width..i * self.width + m];
        if !self.skip_zeros {
            next.iter_mut().enumerate().for_each(|(i, out)| *out = dot(row(i), z));
            return;
        }
        let acc = update_sums(&self.columns, support);
        next.copy_from_slice(&acc[..next.len()]);
        // Rows that come out ±0 (rare: checked for all at once) take the full sum for its sign.
        if next.iter().fold(false, |zero, &a| zero | (a == 0.0)) {
            for (i, out) in next.iter_mut().enumerate().filter(|(_, a)| **a == 0.0) {
                *out = dot(row(i), z);
            }
        }
    }
}

/// `W` of the quadratic form, from its packed upper triangle (row `i`:
/// `W_ii, 2 W_i,i+1, …`), by blocks of [`BLOCK`] rows: block `b` holds, at
/// each column `j`, the coefficients of rows `16b … 16b + 15` (zero left of
/// the diagonal and past the last row and column).
#[derive(Debug, Clone)]
pub struct Gram {
    blocks: Vec<[[f64; BLOCK]; SLOTS]>,
    skip_zeros: bool,
}

impl Gram {
    /// `coefficient(i, j)` for `i ≤ j < m`.
    pub fn new(m: usize, coefficient: impl Fn(usize, usize) -> f64) -> Gram {
        assert!(m <= MAX_WIDTH, "at most {MAX_WIDTH} rows");
        let blocks: Vec<[[f64; BLOCK]; SLOTS]> = (0..m.div_ceil(BLOCK))
            .map(|b| {
                let r0 = b * BLOCK;
                std::array::from_fn(|j| std::array::from_fn(|k| if r0 + k <= j && j < m { coefficient(r0 + k, j) } else { 0.0 }))
            })
            .collect();
        let skip_zeros = blocks.iter().flatten().flatten().all(|v| v.is_finite());
        Gram { blocks, skip_zeros }
    }

    /// `zᵀ W z` over the first `z.len()` rows and columns: the same sum as
    /// `Σ_i z_i (Σ_{j ≥ i} coefficient(i, j) z_j)`, in that order; `support` is `z`'s.
    pub fn form(&self, z: &[f64], support: &Support) -> f64 {
        if self.skip_zeros {
            sparse_form(&self.blocks, z, support)
        } else {
            dense_form(&self.blocks, z)
        }
    }
}

/// `Σ_j column_j z_j` for every row at once over the terms `(j, z_j)`, from −0.
#[inline(always)]
fn column_sums<const R: usize>(columns: &[[f64; R]; SLOTS], terms: Terms<'_>) -> [f64; R] {
    let mut acc = [-0.0; R];
    for (j, zj) in terms {
        for (a, c) in acc.iter_mut().zip(&columns[j % SLOTS]) {
            *a += c * zj;
        }
    }
    acc
}

/// [`column_sums`] of the update, on the processor's widest vectors.
#[multiversion(targets("x86_64+avx"))]
fn update_sums(columns: &[[f64; ROWS]; SLOTS], support: &Support) -> [f64; ROWS] {
    column_sums(columns, support.terms(0))
}

/// [`Gram::form`] over the non-zero terms of `z`, block by block.
#[inline(always)]
fn form_terms(blocks: &[[[f64; BLOCK]; SLOTS]], z: &[f64], support: &Support) -> f64 {
    let m = z.len();
    let mut integral = 0.0;
    for (b, block) in blocks.iter().enumerate() {
        let r0 = b * BLOCK;
        if r0 >= m {
            break;
        }
        let acc = column_sums(block, support.terms(r0));
        for (&zi, &a) in z[r0..].iter().zip(&acc) {
            integral += zi * a;
        }
    }
    integral
}

/// [`form_terms`] on the processor's widest vectors.
#[multiversion(targets("x86_64+avx"))]
fn sparse_form(blocks: &[[[f64; BLOCK]; SLOTS]], z: &[f64], support: &Support) -> f64 {
    form_terms(blocks, z, support)
}

/// [`Gram::form`] with every term (a matrix with a non-finite entry).
fn dense_form(blocks: &[[[f64; BLOCK]; SLOTS]], z: &[f64]) -> f64 {
    let mut integral = 0.0;
    for (b, block) in blocks.iter().enumerate().take_while(|(b, _)| b * BLOCK < z.len()) {
        let r0 = b * BLOCK;
        let mut acc = [-0.0; BLOCK];
        for (&zj, column) in z[r0..].iter().zip(&block[r0..]) {
            for (a, c) in acc.iter_mut().zip(column) {
                *a += c * zj;
            }
        }
        for (&zi, &a) in z[r0..].iter().zip(&acc) {
            integral += zi * a;
        }
    }
    integral
}

/// Whether every entry is finite; without an early exit, so that the
/// comparisons vectorise.
#[inline]
pub(crate) fn all_finite(values: &[f64]) -> bool {
    values.iter().fold(true, |ok, v| ok & v.is_finite())
}

#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a * b).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic values of both signs and magnitudes, with exact zeros
    /// (also −0) where `k % 5` says so.
    fn value(k: usize) -> f64 {
        match k % 5 {
            0 => 0.0,
            1 => -0.0,
            _ => ((k * 7919 % 1013) as f64 - 506.0) * 10f64.powi((k % 9) as i32 - 4),
        }
    }

    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    /// The support [`Discretisation::advance`](crate::stepping::Discretisation::advance) uses: the `n` states untested.
    fn with_dense_states(z: &[f64], n: usize) -> Support {
        Support::build(n, |padded| padded[..z.len()].copy_from_slice(z))
    }

    /// Row by row, as the step computed it before the kernels.
    fn naive_update(rows: &[f64], width: usize, z: &[f64], n: usize) -> Vec<f64> {
        (0..n).map(|i| dot(&rows[i * width..i * width + z.len()], z)).collect()
    }

    fn naive_form(m_full: usize, c: &dyn Fn(usize, usize) -> f64, z: &[f64]) -> f64 {
        let m = z.len();
        let mut integral = 0.0;
        for i in 0..m {
            let row: Vec<f64> = (i..m).map(|j| c(i, j)).collect();
            integral += z[i] * dot(&row, &z[i..]);
        }
        let _ = m_full;
        integral
    }

    #[test]
    fn update_is_the_row_by_row_sum_bit_for_bit_sign_of_zero_included() {
        for n in [12, 15, 18] {
            let width = n + 12;
            let rows: Vec<f64> = (0..n * width).map(|k| value(k + 3)).collect();
            let u = Update::new(rows.clone(), n, width);
            for seed in 0..40 {
                for m in [n + 6, width] {
                    // Whole zero stretches too (a state at rest, straight track), so rows come out ±0.
                    let z: Vec<f64> = (0..m).map(|j| if seed % 3 == 0 && j < n { -0.0 } else { value(j * 31 + seed) }).collect();
                    let mut next = vec![0.0; n];
                    u.apply(&z, &Support::new(&z), &mut next);
                    assert_eq!(bits(&next), bits(&naive_update(&rows, width, &z, n)), "n = {n}, m = {m}, seed {seed}");
                    // As the step calls it: the states taken whatever their value.
                    u.apply(&z, &with_dense_states(&z, n), &mut next);
                    assert_eq!(bits(&next), bits(&naive_update(&rows, width, &z, n)), "dense states, n = {n}, m = {m}, seed {seed}");
                    // All zero, of mixed signs: every row is a signed zero, recomputed in full.
                    let zeros: Vec<f64> = (0..m).map(|j| if (j * 7 + seed) % 3 == 0 { 0.0 } else { -0.0 }).collect();
                    u.apply(&zeros, &Support::new(&zeros), &mut next);
                    assert_eq!(bits(&next), bits(&naive_update(&rows, width, &zeros, n)), "zeros, n = {n}, m = {m}, seed {seed}");
                }
            }
        }
    }

    #[test]
    fn quadratic_form_is_the_row_by_row_sum_bit_for_bit() {
        for m_full in [24, 27, 30] {
            let c = |i: usize, j: usize| value(i * 37 + j * 11 + 2).abs() * if (i + j) % 4 == 0 { -1.0 } else { 1.0 };
            let g = Gram::new(m_full, c);
            for seed in 0..40 {
                for m in [m_full - 6, m_full] {
                    let z: Vec<f64> = (0..m).map(|j| value(j * 13 + seed)).collect();
                    let form = g.form(&z, &Support::new(&z));
                    assert_eq!(form.to_bits(), naive_form(m_full, &c, &z).to_bits(), "m = {m}, seed {seed}");
                    let form = g.form(&z, &with_dense_states(&z, m_full - 12));
                    assert_eq!(form.to_bits(), naive_form(m_full, &c, &z).to_bits(), "dense states, m = {m}, seed {seed}");
                }
            }
        }
    }

    #[test]
    fn the_avx_path_gives_the_bits_of_the_sse2_path() {
        // `column_sums` and `form_terms` called here are compiled for the
        // baseline (SSE2); `update_sums` and `sparse_form` run the processor's
        // widest version (AVX on the machines this project runs on).
        #[cfg(target_arch = "x86_64")]
        eprintln!("AVX available: {}", std::arch::is_x86_feature_detected!("avx"));
        for n in [12, 15, 18] {
            let width = n + 12;
            let rows: Vec<f64> = (0..n * width).map(|k| value(k + 1)).collect();
            let u = Update::new(rows, n, width);
            let g = Gram::new(width, |i, j| value(i * 29 + j * 17 + 4));
            for seed in 0..40 {
                let z: Vec<f64> = (0..width).map(|j| value(j * 23 + seed)).collect();
                let s = Support::new(&z);
                assert_eq!(bits(&update_sums(&u.columns, &s)), bits(&column_sums(&u.columns, s.terms(0))), "n = {n}, seed {seed}");
                assert_eq!(sparse_form(&g.blocks, &z, &s).to_bits(), form_terms(&g.blocks, &z, &s).to_bits(), "n = {n}, seed {seed}");
            }
        }
    }

    #[test]
    fn the_support_lists_the_non_zero_entries_in_order() {
        let z = [0.0, 1.5, -0.0, f64::NAN, 0.0, -2.0];
        let s = Support::new(&z);
        let terms: Vec<(usize, u64)> = s.terms(0).map(|(j, v)| (j, v.to_bits())).collect();
        assert_eq!(terms, [(1, 1.5f64.to_bits()), (3, f64::NAN.to_bits()), (5, (-2.0f64).to_bits())]);
        assert_eq!(s.terms(4).map(|(j, _)| j).collect::<Vec<_>>(), [5], "from a column on");
        assert_eq!(Support::new(&[1.0; MAX_WIDTH]).terms(0).map(|(j, _)| j).collect::<Vec<_>>(), (0..MAX_WIDTH).collect::<Vec<_>>());
        assert_eq!(Support::new(&[1.0; MAX_WIDTH]).terms(MAX_WIDTH).count(), 0);
        assert_eq!(Support::new(&[0.0; MAX_WIDTH]).terms(0).count(), 0);
        let dense: Vec<usize> = Support::build(3, |padded| padded[..6].copy_from_slice(&z)).terms(0).map(|(j, _)| j).collect();
        assert_eq!(dense, [0, 1, 2, 3, 5], "the first three whatever their value");
    }

    #[test]
    fn nothing_is_skipped_with_a_non_finite_entry() {
        let rows = vec![f64::INFINITY, 1.0, 2.0, 3.0];
        let u = Update::new(rows, 2, 2);
        let mut next = [0.0; 2];
        let z = [0.0, 1.0];
        u.apply(&z, &Support::new(&z), &mut next);
        assert!(next[0].is_nan(), "∞ · 0 is NaN, as in the full sum");
        assert_eq!(next[1], 3.0);
        let g = Gram::new(2, |i, j| if (i, j) == (0, 1) { f64::INFINITY } else { 1.0 });
        let z = [1.0, 0.0];
        assert!(g.form(&z, &Support::new(&z)).is_nan());
    }
}
