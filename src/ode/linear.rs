//! The linear part `L` of a system, `f = L y + N(t, y)`, as the additive method uses it:
//! products `L z` and solves with `I - c L` for the step's `c = h gamma`.
//!
//! `L` is kept as its non-zero entries, and `I - c L` is factorised block by block: the
//! state's components fall into the connected groups of `L`'s sparsity (a spring and its
//! damper couple a position with its rate, and nothing else), each group is an LU with
//! partial pivoting of its own, and the components `L` does not touch are left alone. For
//! the gear pair that makes a factorisation a handful of 2 x 2 blocks, cheap enough to
//! redo on every change of the step size. Everything is allocated once, when the solve
//! starts.

// Dense LU loops over rows and columns read clearer as index loops.
#![allow(clippy::needless_range_loop)]

use super::system::OdeSystem;
use crate::error::IntegrationError;
use num_traits::Float;

/// One connected group of components: its LU factors of `I - c L` restricted to it.
#[derive(Debug, Clone)]
struct Block<T> {
    /// The state components of the group, ascending.
    idx: Vec<usize>,
    /// `L`'s entries within the group: (local row, local column, value).
    entries: Vec<(usize, usize, T)>,
    /// LU factors, row-major `m x m` (unit lower part below the diagonal).
    lu: Vec<T>,
    /// Row interchanges: at elimination step `k` rows `k` and `piv[k]` were swapped.
    piv: Vec<usize>,
    /// Right-hand side in local order.
    rhs: Vec<T>,
}

/// The linear part of a system and the factorisation of `I - c L` for the last `c`.
#[derive(Debug, Clone)]
pub(crate) struct LinearPart<T> {
    /// Non-zero entries of `L`: (row, column, value).
    entries: Vec<(usize, usize, T)>,
    blocks: Vec<Block<T>>,
    /// `L`'s diagonal (empty if `L` is zero).
    diagonal: Vec<T>,
    /// The `c` of the factors held; NaN before the first factorisation.
    factored: T,
}

impl<T: Float> LinearPart<T> {
    /// Reads the system's linear part (none: an empty `L`).
    ///
    /// # Errors
    ///
    /// [`IntegrationError::InvalidSetting`] naming `linear_part` if an entry is not finite.
    pub fn of<S: OdeSystem<T> + ?Sized>(sys: &S, n: usize) -> Result<Self, IntegrationError> {
        let mut dense = vec![T::zero(); n * n];
        let mut entries = Vec::new();
        if sys.linear_part(&mut dense) {
            for (k, &v) in dense.iter().enumerate() {
                if !v.is_finite() {
                    return Err(IntegrationError::InvalidSetting {
                        name: "linear_part",
                        value: v.to_f64().unwrap_or(f64::NAN).into(),
                        reason: format!("entry ({}, {}) must be finite", k / n, k % n),
                    });
                }
                if v != T::zero() {
                    entries.push((k / n, k % n, v));
                }
            }
        }
        Ok(Self::from_entries(n, entries))
    }

    /// The linear part with the given non-zero entries, grouped into blocks.
    fn from_entries(n: usize, entries: Vec<(usize, usize, T)>) -> Self {
        // Union-find over the components coupled by an entry.
        let mut parent: Vec<usize> = (0..n).collect();
        fn root(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        let mut touched = vec![false; n];
        for &(r, c, _) in &entries {
            touched[r] = true;
            touched[c] = true;
            let (a, b) = (root(&mut parent, r), root(&mut parent, c));
            parent[a.max(b)] = a.min(b);
        }
        let mut blocks: Vec<Block<T>> = Vec::new();
        let mut block_of = vec![usize::MAX; n];
        let mut local = vec![0; n];
        for i in 0..n {
            if !touched[i] {
                continue;
            }
            let r = root(&mut parent, i);
            if block_of[r] == usize::MAX {
                block_of[r] = blocks.len();
                blocks.push(Block {
                    idx: Vec::new(),
                    entries: Vec::new(),
                    lu: Vec::new(),
                    piv: Vec::new(),
                    rhs: Vec::new(),
                });
            }
            let b = &mut blocks[block_of[r]];
            local[i] = b.idx.len();
            b.idx.push(i);
        }
        for &(r, c, v) in &entries {
            let b = &mut blocks[block_of[root(&mut parent, r)]];
            b.entries.push((local[r], local[c], v));
        }
        for b in &mut blocks {
            let m = b.idx.len();
            b.lu = vec![T::zero(); m * m];
            b.piv = vec![0; m];
            b.rhs = vec![T::zero(); m];
        }
        let mut diagonal = vec![T::zero(); if entries.is_empty() { 0 } else { n }];
        for &(r, c, v) in &entries {
            if r == c {
                diagonal[r] = v;
            }
        }
        LinearPart {
            entries,
            blocks,
            diagonal,
            factored: T::nan(),
        }
    }

    /// `L`'s diagonal, `L_ii` (empty if `L` is zero).
    #[inline]
    pub fn diagonal(&self) -> &[T] {
        &self.diagonal
    }

    /// Whether `L` is zero (the additive method is then its explicit part alone).
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// `out = L z`.
    #[inline]
    pub fn apply(&self, z: &[T], out: &mut [T]) {
        out.iter_mut().for_each(|o| *o = T::zero());
        for &(r, c, v) in &self.entries {
            out[r] = out[r] + v * z[c];
        }
    }

    /// Factorises `I - c L` unless the factors for this `c` are held already. Returns
    /// `false` if the matrix is singular (`c` times an eigenvalue of `L` is 1), so that
    /// the step is retried shorter.
    pub fn factor(&mut self, c: T) -> bool {
        if c == self.factored {
            return true;
        }
        self.factored = T::nan();
        for b in &mut self.blocks {
            let m = b.idx.len();
            b.lu.iter_mut().for_each(|a| *a = T::zero());
            for i in 0..m {
                b.lu[i * m + i] = T::one();
            }
            for &(r, col, v) in &b.entries {
                b.lu[r * m + col] = b.lu[r * m + col] - c * v;
            }
            if !lu_in_place(&mut b.lu, &mut b.piv, m) {
                return false;
            }
        }
        self.factored = c;
        true
    }

    /// Solves `(I - c L) x = b` in place with the factors of the last
    /// [`factor`](LinearPart::factor).
    #[inline]
    pub fn solve(&mut self, x: &mut [T]) {
        for b in &mut self.blocks {
            for (r, &i) in b.rhs.iter_mut().zip(&b.idx) {
                *r = x[i];
            }
            lu_solve(&b.lu, &b.piv, b.idx.len(), &mut b.rhs);
            for (r, &i) in b.rhs.iter().zip(&b.idx) {
                x[i] = *r;
            }
        }
    }
}

/// LU factorisation with partial pivoting of the row-major `m x m` matrix `a`, in place
/// (LAPACK's `getrf` convention: whole rows swapped). Returns `false` for a zero pivot.
fn lu_in_place<T: Float>(a: &mut [T], piv: &mut [usize], m: usize) -> bool {
    for k in 0..m {
        let mut p = k;
        for i in k + 1..m {
            if a[i * m + k].abs() > a[p * m + k].abs() {
                p = i;
            }
        }
        piv[k] = p;
        let pivot = a[p * m + k];
        if !(pivot != T::zero() && pivot.is_finite()) {
            return false;
        }
        if p != k {
            for j in 0..m {
                a.swap(k * m + j, p * m + j);
            }
        }
        for i in k + 1..m {
            let f = a[i * m + k] / pivot;
            a[i * m + k] = f;
            for j in k + 1..m {
                a[i * m + j] = a[i * m + j] - f * a[k * m + j];
            }
        }
    }
    true
}

/// Solves `A x = b` in place from the factors of [`lu_in_place`].
fn lu_solve<T: Float>(lu: &[T], piv: &[usize], m: usize, b: &mut [T]) {
    for k in 0..m {
        b.swap(k, piv[k]);
    }
    for i in 0..m {
        let mut s = b[i];
        for j in 0..i {
            s = s - lu[i * m + j] * b[j];
        }
        b[i] = s;
    }
    for i in (0..m).rev() {
        let mut s = b[i];
        for j in i + 1..m {
            s = s - lu[i * m + j] * b[j];
        }
        b[i] = s / lu[i * m + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    /// A 7-component `L` with a 3-block, a 2-block, a 1-block and an untouched component.
    fn sample() -> (usize, Vec<(usize, usize, f64)>) {
        let entries = vec![
            (0, 3, 1.0),
            (3, 0, -4.0),
            (3, 3, -2.5e5),
            (3, 5, 0.7),
            (5, 0, 3.0),
            (5, 5, -1.0),
            (1, 4, 1.0),
            (4, 1, -9.0),
            (4, 4, -3.0),
            (6, 6, -2.0),
        ];
        (7, entries)
    }

    #[test]
    fn blocks_follow_the_sparsity() {
        let (n, entries) = sample();
        let lin = LinearPart::from_entries(n, entries);
        let groups: Vec<&[usize]> = lin.blocks.iter().map(|b| &b.idx[..]).collect();
        assert_eq!(groups, vec![&[0, 3, 5][..], &[1, 4][..], &[6][..]]);
    }

    #[test]
    fn the_block_solve_agrees_with_nalgebras_lu() {
        let (n, entries) = sample();
        let mut lin = LinearPart::from_entries(n, entries.clone());
        let c = 1e-4;
        let mut a = DMatrix::<f64>::identity(n, n);
        for &(r, col, v) in &entries {
            a[(r, col)] -= c * v;
        }
        let b = DVector::from_fn(n, |i, _| (i as f64 + 1.0).sin());
        let expected = a.clone().lu().solve(&b).expect("regular");
        assert!(lin.factor(c));
        let mut x: Vec<f64> = b.iter().copied().collect();
        lin.solve(&mut x);
        for i in 0..n {
            assert!((x[i] - expected[i]).abs() < 1e-12 * (1.0 + expected[i].abs()));
        }
        // The product with L is the dense one.
        let mut dense = DMatrix::<f64>::zeros(n, n);
        for &(r, col, v) in &entries {
            dense[(r, col)] = v;
        }
        let mut out = vec![0.0; n];
        lin.apply(&x, &mut out);
        let want = dense * DVector::from_vec(x.clone());
        for i in 0..n {
            assert!((out[i] - want[i]).abs() < 1e-9 * (1.0 + want[i].abs()));
        }
    }

    #[test]
    fn a_singular_matrix_is_refused() {
        // L = 1 with c = 1: I - c L = 0.
        let mut lin = LinearPart::from_entries(1, vec![(0, 0, 1.0)]);
        assert!(!lin.factor(1.0));
        assert!(lin.factor(0.5));
    }
}
