//! The one Runge-Kutta engine: runs any [`Tableau`] on flat, preallocated buffers.
//!
//! The engine takes single steps, estimates their error with Hairer's norm, and builds the
//! dense output on demand; the loop around it (step-size decisions, stop times, events,
//! statistics) lives in the driver.

// Several arrays indexed by component side by side read clearer as index loops.
#![allow(clippy::needless_range_loop)]

use super::system::OdeSystem;
use super::tableau::{ErrorEstimator, Scheme};
use num_traits::Float;
use std::marker::PhantomData;

/// Converts an `f64` constant to the scalar type.
#[inline]
pub(crate) fn cst<T: Float>(x: f64) -> T {
    T::from(x).unwrap_or_else(T::nan)
}

/// Absolute tolerance: one value or one per component.
#[derive(Debug, Clone)]
pub(crate) enum Atol<T> {
    Scalar(T),
    PerComponent(Vec<T>),
}

impl<T: Float> Atol<T> {
    #[inline]
    fn get(&self, i: usize) -> T {
        match self {
            Atol::Scalar(a) => *a,
            Atol::PerComponent(v) => v[i],
        }
    }
}

/// Workspace of one solve, allocated once; the coefficients are the constants of the
/// method `M`, so the stage loops are specialised per method at compile time.
pub(crate) struct Engine<T, M> {
    n: usize,
    /// Stage derivatives, stage `j` at `k[j*n..(j+1)*n]`; stage 0 is `f(t, y)`.
    pub k: Vec<T>,
    /// Stage state scratch.
    ytmp: Vec<T>,
    scratch2: Vec<T>,
    /// Proposed solution at the end of the last attempted step.
    pub y_new: Vec<T>,
    /// Dense-output coefficients, `n_cont` blocks of `n`.
    pub cont: Vec<T>,
    /// Number of dense-output coefficient blocks.
    pub n_cont: usize,
    rtol: T,
    atol: Atol<T>,
    method: PhantomData<M>,
}

impl<T: Float, M: Scheme> Engine<T, M> {
    pub fn new(n: usize, rtol: T, atol: Atol<T>) -> Self {
        let tab = &M::TAB;
        let n_cont = 4 + tab.dense_rows.len();
        Engine {
            n,
            k: vec![T::zero(); tab.n_stages() * n],
            ytmp: vec![T::zero(); n],
            scratch2: vec![T::zero(); n],
            y_new: vec![T::zero(); n],
            cont: vec![T::zero(); n_cont * n],
            n_cont,
            rtol,
            atol,
            method: PhantomData,
        }
    }

    /// Evaluations one step attempt costs (stage 0 is reused).
    pub fn evals_per_attempt(&self) -> usize {
        M::TAB.n_main - 1
    }

    /// Whether `f(t + h, y_new)` needs an evaluation of its own after acceptance.
    pub fn fsal_after_accept(&self) -> bool {
        !M::TAB.fsal_in_main
    }

    /// Evaluations building the dense output costs.
    pub fn dense_evals(&self) -> usize {
        M::TAB.n_dense_extra
    }

    /// Error weight of component `i` for states `y0`, `y1`.
    #[inline]
    fn sk(&self, i: usize, y0: T, y1: T) -> T {
        self.atol.get(i) + self.rtol * y0.abs().max(y1.abs())
    }

    /// `out = sum row_j k_j`, each component summed in the order of the row (Hairer's
    /// order). Four components are accumulated at once so that their sums run in parallel.
    #[inline(always)]
    fn lincomb(k: &[T], n: usize, row: &[(usize, f64)], out: &mut [T]) {
        let zero = T::zero();
        let mut i = 0;
        while i + 4 <= n {
            let (mut a0, mut a1, mut a2, mut a3) = (zero, zero, zero, zero);
            for &(j, c) in row {
                let c = cst::<T>(c);
                let kj = &k[j * n + i..j * n + i + 4];
                a0 = a0 + c * kj[0];
                a1 = a1 + c * kj[1];
                a2 = a2 + c * kj[2];
                a3 = a3 + c * kj[3];
            }
            let o = &mut out[i..i + 4];
            o[0] = a0;
            o[1] = a1;
            o[2] = a2;
            o[3] = a3;
            i += 4;
        }
        if i + 2 <= n {
            let (mut a0, mut a1) = (zero, zero);
            for &(j, c) in row {
                let c = cst::<T>(c);
                let kj = &k[j * n + i..j * n + i + 2];
                a0 = a0 + c * kj[0];
                a1 = a1 + c * kj[1];
            }
            out[i] = a0;
            out[i + 1] = a1;
            i += 2;
        }
        if i < n {
            let mut acc = zero;
            for &(j, c) in row {
                acc = acc + cst::<T>(c) * k[j * n + i];
            }
            out[i] = acc;
        }
    }

    /// `out = y + h * sum row_j k_j`, the sum taken first as in Hairer's codes.
    #[inline(always)]
    fn combine(k: &[T], n: usize, y: &[T], h: T, row: &[(usize, f64)], out: &mut [T]) {
        Self::lincomb(k, n, row, out);
        for (o, &yi) in out.iter_mut().zip(y) {
            *o = yi + h * *o;
        }
    }

    /// Evaluates stage `s` at time `ts` from the state in `ytmp`.
    #[inline]
    fn eval_stage<S: OdeSystem<T> + ?Sized>(&mut self, sys: &S, s: usize, ts: T) {
        let n = self.n;
        sys.rhs(ts, &self.ytmp, &mut self.k[s * n..(s + 1) * n]);
    }

    /// Main stage `s` of a step (nothing if the method has fewer stages).
    #[inline(always)]
    fn stage<S: OdeSystem<T> + ?Sized>(&mut self, sys: &S, s: usize, t: T, y: &[T], h: T, t_c1: T) {
        let tab = &M::TAB;
        if s >= tab.n_main {
            return;
        }
        let n = self.n;
        let ts = if tab.c[s] == 1.0 {
            t_c1
        } else {
            t + cst::<T>(tab.c[s]) * h
        };
        if tab.fsal_in_main && s == tab.fsal_index() {
            Self::combine(&self.k, n, y, h, tab.b, &mut self.y_new);
            sys.rhs(ts, &self.y_new, &mut self.k[s * n..(s + 1) * n]);
        } else {
            Self::combine(&self.k, n, y, h, tab.a[s], &mut self.ytmp);
            self.eval_stage(sys, s, ts);
        }
    }

    /// Computes the main stages of a step of size `h` from `(t, y)` (with `k[0] = f(t, y)`)
    /// and the proposed `y_new`; stages with node 1 are evaluated at `t_c1`. Returns the
    /// error norm (`0` for fixed-step methods) and whether everything stayed finite.
    pub fn attempt<S: OdeSystem<T> + ?Sized>(
        &mut self,
        sys: &S,
        t: T,
        y: &[T],
        h: T,
        t_c1: T,
    ) -> (T, bool) {
        let n = self.n;
        let one = T::one();
        let tab = &M::TAB;
        // Stages written out one by one: with a constant stage index the row is a constant
        // and its loop unrolls with the coefficients folded in.
        self.stage(sys, 1, t, y, h, t_c1);
        self.stage(sys, 2, t, y, h, t_c1);
        self.stage(sys, 3, t, y, h, t_c1);
        self.stage(sys, 4, t, y, h, t_c1);
        self.stage(sys, 5, t, y, h, t_c1);
        self.stage(sys, 6, t, y, h, t_c1);
        self.stage(sys, 7, t, y, h, t_c1);
        self.stage(sys, 8, t, y, h, t_c1);
        self.stage(sys, 9, t, y, h, t_c1);
        self.stage(sys, 10, t, y, h, t_c1);
        self.stage(sys, 11, t, y, h, t_c1);
        const { assert!(M::TAB.n_main <= 12) };
        let k = &self.k;
        let mut finite = true;
        match tab.error {
            ErrorEstimator::None => {
                Self::combine(k, n, y, h, tab.b, &mut self.y_new);
                for &v in self.y_new.iter().chain(&k[..tab.n_main * n]) {
                    finite &= v.is_finite();
                }
                (T::zero(), finite)
            }
            ErrorEstimator::Embedded(e) => {
                // DOPRI5: err = sqrt(sum (h e.k / sk)^2 / n).
                Self::lincomb(k, n, e, &mut self.ytmp);
                let mut err = T::zero();
                for i in 0..n {
                    let ei = self.ytmp[i] * h;
                    let yn = self.y_new[i];
                    finite &= yn.is_finite();
                    let sk = self.sk(i, y[i], yn);
                    err = err + (ei / sk) * (ei / sk);
                }
                let err = (err / cst(n as f64)).sqrt();
                (err, finite && err.is_finite())
            }
            ErrorEstimator::Dop853 { e5, bhh } => {
                // DOP853: the 5th- and 3rd-order estimators, combined.
                Self::lincomb(k, n, tab.b, &mut self.ytmp);
                Self::lincomb(k, n, e5, &mut self.scratch2);
                let mut err = T::zero();
                let mut err2 = T::zero();
                for i in 0..n {
                    let incr = self.ytmp[i];
                    let yn = y[i] + h * incr;
                    self.y_new[i] = yn;
                    finite &= yn.is_finite();
                    let sk = self.sk(i, y[i], yn);
                    // K4 - BHH1 K1 - BHH2 K9 - BHH3 K12, term by term as in DOP853.
                    let mut e3 = incr;
                    for &(j, c) in bhh {
                        e3 = e3 - cst::<T>(c) * k[j * n + i];
                    }
                    err2 = err2 + (e3 / sk) * (e3 / sk);
                    let e = self.scratch2[i];
                    err = err + (e / sk) * (e / sk);
                }
                let mut deno = err + cst::<T>(0.01) * err2;
                if deno <= T::zero() {
                    deno = one;
                }
                let err = h.abs() * err * (one / (cst::<T>(n as f64) * deno)).sqrt();
                (err, finite && err.is_finite())
            }
        }
    }

    /// Evaluates `f(t_c1, y_new)` into the FSAL stage when the method needs it after
    /// acceptance. Returns whether it is finite.
    pub fn finish_accepted<S: OdeSystem<T> + ?Sized>(&mut self, sys: &S, t_c1: T) -> bool {
        let n = self.n;
        let fsal = M::TAB.fsal_index();
        if !M::TAB.fsal_in_main {
            sys.rhs(t_c1, &self.y_new, &mut self.k[fsal * n..(fsal + 1) * n]);
        }
        self.k[fsal * n..(fsal + 1) * n]
            .iter()
            .all(|v| v.is_finite())
    }

    /// Builds the dense output of the accepted step `(t, y) -> (t + h, y_new)`
    /// (`CONT` of Hairer's codes), evaluating the dense-only stages first.
    pub fn prepare_dense<S: OdeSystem<T> + ?Sized>(&mut self, sys: &S, t: T, y: &[T], h: T) {
        let n = self.n;
        let tab = &M::TAB;
        let fsal = tab.fsal_index();
        for s in fsal + 1..fsal + 1 + tab.n_dense_extra {
            let ts = t + cst::<T>(tab.c[s]) * h;
            Self::combine(&self.k, n, y, h, tab.a[s], &mut self.ytmp);
            self.eval_stage(sys, s, ts);
        }
        let (k, cont) = (&self.k, &mut self.cont);
        let kf = &k[fsal * n..(fsal + 1) * n];
        for i in 0..n {
            let ydiff = self.y_new[i] - y[i];
            let bspl = h * k[i] - ydiff;
            cont[i] = y[i];
            cont[n + i] = ydiff;
            cont[2 * n + i] = bspl;
            cont[3 * n + i] = ydiff - h * kf[i] - bspl;
        }
        for (r, row) in tab.dense_rows.iter().enumerate() {
            let block = &mut cont[(4 + r) * n..(5 + r) * n];
            Self::lincomb(k, n, row, block);
            block.iter_mut().for_each(|o| *o = h * *o);
        }
    }

    /// Copies `f(t + h, y_new)` into stage 0 for the next step.
    pub fn advance_fsal(&mut self) {
        let n = self.n;
        let fsal = M::TAB.fsal_index();
        self.k.copy_within(fsal * n..(fsal + 1) * n, 0);
    }

    /// Hairer's `HINIT`: initial step-size guess for a method of order `iord`, with
    /// `k[0] = f(t, y)` already evaluated. Costs one evaluation.
    pub fn hinit<S: OdeSystem<T> + ?Sized>(
        &mut self,
        sys: &S,
        t: T,
        y: &[T],
        iord: T,
        hmax: T,
    ) -> T {
        let n = self.n;
        let mut dnf = T::zero();
        let mut dny = T::zero();
        for i in 0..n {
            let sk = self.atol.get(i) + self.rtol * y[i].abs();
            dnf = dnf + (self.k[i] / sk) * (self.k[i] / sk);
            dny = dny + (y[i] / sk) * (y[i] / sk);
        }
        let tiny = cst::<T>(1e-10);
        let mut h = if dnf <= tiny || dny <= tiny {
            cst(1e-6)
        } else {
            (dny / dnf).sqrt() * cst(0.01)
        };
        h = h.min(hmax);
        for i in 0..n {
            self.ytmp[i] = y[i] + h * self.k[i];
        }
        // Stage 1's buffer serves as F1.
        sys.rhs(t + h, &self.ytmp, &mut self.k[n..2 * n]);
        let mut der2 = T::zero();
        for i in 0..n {
            let sk = self.atol.get(i) + self.rtol * y[i].abs();
            let d = (self.k[n + i] - self.k[i]) / sk;
            der2 = der2 + d * d;
        }
        let der2 = der2.sqrt() / h;
        let der12 = der2.abs().max(dnf.sqrt());
        let h1 = if der12 <= cst(1e-15) {
            cst::<T>(1e-6).max(h.abs() * cst(1e-3))
        } else {
            (cst::<T>(0.01) / der12).powf(T::one() / iord)
        };
        let h = (cst::<T>(100.0) * h.abs()).min(h1).min(hmax);
        if h.is_finite() && h > T::zero() {
            h
        } else {
            cst::<T>(1e-6).min(hmax)
        }
    }
}

/// Evaluates the dense output `CONT` (`n_cont` blocks of `n`) of a step starting at
/// `t_prev` with size `h`, component `i`, at time `t`.
#[inline]
pub(crate) fn dense_eval<T: Float>(
    cont: &[T],
    n: usize,
    n_cont: usize,
    t_prev: T,
    h: T,
    i: usize,
    t: T,
) -> T {
    let s = (t - t_prev) / h;
    let s1 = T::one() - s;
    let mut acc = cont[(n_cont - 1) * n + i];
    for m in (0..n_cont - 1).rev() {
        let w = if m % 2 == 0 { s } else { s1 };
        acc = cont[m * n + i] + w * acc;
    }
    acc
}
