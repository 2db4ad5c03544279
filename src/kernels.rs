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

/// Rows of the update kernel: the largest model's states.
pub const ROWS: usize = 18;
/// Rows of the quadratic form handled together (four SSE2 registers).
const BLOCK: usize = 8;

/// `[Φ | Γ0 | Γ1]` of `n ≤ ROWS` states, by columns (padded with zeros) and by rows.
#[derive(Debug, Clone)]
pub struct Update {
    columns: Vec<[f64; ROWS]>,
    /// Row-major, `n × width`: the full sums of rows that come out zero.
    rows: Vec<f64>,
    width: usize,
    skip_zeros: bool,
}

impl Update {
    pub fn new(rows: Vec<f64>, n: usize, width: usize) -> Update {
        assert!(n <= ROWS && rows.len() == n * width, "an n × width matrix, n ≤ {ROWS}");
        let columns = (0..width).map(|j| std::array::from_fn(|i| if i < n { rows[i * width + j] } else { 0.0 })).collect();
        let skip_zeros = rows.iter().all(|v| v.is_finite());
        Update { columns, rows, width, skip_zeros }
    }

    /// `next = M z` over the first `z.len()` columns.
    pub fn apply(&self, z: &[f64], next: &mut [f64]) {
        let mut acc = [-0.0; ROWS];
        for (&zj, column) in z.iter().zip(&self.columns) {
            if zj == 0.0 && self.skip_zeros {
                continue;
            }
            for (a, c) in acc.iter_mut().zip(column) {
                *a += c * zj;
            }
        }
        let m = z.len();
        for (i, (out, &a)) in next.iter_mut().zip(&acc).enumerate() {
            *out = if a == 0.0 && self.skip_zeros { dot(&self.rows[i * self.width..i * self.width + m], z) } else { a };
        }
    }
}

/// `W` of the quadratic form, from its packed upper triangle (row `i`:
/// `W_ii, 2 W_i,i+1, …`), by blocks of [`BLOCK`] rows: block `b` holds, for
/// each column `j ≥ 8b`, the coefficients of rows `8b … 8b + 7` (zero left of
/// the diagonal and past the last row).
#[derive(Debug, Clone)]
pub struct Gram {
    blocks: Vec<Vec<[f64; BLOCK]>>,
    skip_zeros: bool,
}

impl Gram {
    /// `coefficient(i, j)` for `i ≤ j < m`.
    pub fn new(m: usize, coefficient: impl Fn(usize, usize) -> f64) -> Gram {
        let blocks: Vec<Vec<[f64; BLOCK]>> = (0..m.div_ceil(BLOCK))
            .map(|b| {
                let r0 = b * BLOCK;
                (r0..m).map(|j| std::array::from_fn(|k| if r0 + k <= j { coefficient(r0 + k, j) } else { 0.0 })).collect()
            })
            .collect();
        let skip_zeros = blocks.iter().flatten().flatten().all(|v| v.is_finite());
        Gram { blocks, skip_zeros }
    }

    /// `zᵀ W z` over the first `z.len()` rows and columns: the same sum as
    /// `Σ_i z_i (Σ_{j ≥ i} coefficient(i, j) z_j)`, in that order.
    pub fn form(&self, z: &[f64]) -> f64 {
        let m = z.len();
        let mut integral = 0.0;
        for (b, block) in self.blocks.iter().enumerate() {
            let r0 = b * BLOCK;
            if r0 >= m {
                break;
            }
            let mut acc = [-0.0; BLOCK];
            for (&zj, column) in z[r0..].iter().zip(block) {
                if zj == 0.0 && self.skip_zeros {
                    continue;
                }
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
                    u.apply(&z, &mut next);
                    assert_eq!(bits(&next), bits(&naive_update(&rows, width, &z, n)), "n = {n}, m = {m}, seed {seed}");
                    // All zero, of mixed signs: every row is a signed zero, recomputed in full.
                    let zeros: Vec<f64> = (0..m).map(|j| if (j * 7 + seed) % 3 == 0 { 0.0 } else { -0.0 }).collect();
                    u.apply(&zeros, &mut next);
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
                    let form = g.form(&z);
                    assert_eq!(form.to_bits(), naive_form(m_full, &c, &z).to_bits(), "m = {m}, seed {seed}");
                }
            }
        }
    }

    #[test]
    fn nothing_is_skipped_with_a_non_finite_entry() {
        let rows = vec![f64::INFINITY, 1.0, 2.0, 3.0];
        let u = Update::new(rows, 2, 2);
        let mut next = [0.0; 2];
        u.apply(&[0.0, 1.0], &mut next);
        assert!(next[0].is_nan(), "∞ · 0 is NaN, as in the full sum");
        assert_eq!(next[1], 3.0);
        let g = Gram::new(2, |i, j| if (i, j) == (0, 1) { f64::INFINITY } else { 1.0 });
        assert!(g.form(&[1.0, 0.0]).is_nan());
    }
}
