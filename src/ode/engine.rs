//! The one Runge-Kutta engine: runs any [`Tableau`](super::tableau::Tableau) on flat, preallocated buffers.
//!
//! The engine takes single steps, estimates their error with Hairer's norm, and builds the
//! dense output on demand; the loop around it (step-size decisions, stop times, events,
//! statistics) lives in the driver, which sees the engine through the
//! [`Stepper`](super::stepper::Stepper) interface.

// Several arrays indexed by component side by side read clearer as index loops.
#![allow(clippy::needless_range_loop)]

use super::system::OdeSystem;
use super::tableau::{ErrorEstimator, Row, Scheme};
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
    pub(crate) fn get(&self, i: usize) -> T {
        match self {
            Atol::Scalar(a) => *a,
            Atol::PerComponent(v) => v[i],
        }
    }
}

/// The step a stage belongs to: from `(t, y)` with size `h`; stages with node 1 are
/// evaluated at `t_c1`.
#[derive(Clone, Copy)]
struct StepFrom<'a, T> {
    t: T,
    y: &'a [T],
    h: T,
    t_c1: T,
}

/// Most stage buffers a method has (DOP853: 12 main, 1 FSAL, 3 dense-only).
pub(crate) const MAX_STAGES: usize = 16;

/// The stage derivatives of one step as slices of length `n` each (empty beyond the
/// method's stages). Taken once per step, so that the inner loops index slices whose
/// length the compiler knows to be `n` and need no bounds checks.
type Stages<'a, T> = [&'a mut [T]; MAX_STAGES];

/// The error weights `sk_i = atol_i + rtol max(|y_i|, |y_new_i|)`'s tolerances.
#[derive(Clone, Copy)]
struct Weights<'a, T> {
    rtol: T,
    atol: &'a Atol<T>,
}

/// Where DOP853's end of an attempt writes: the new state, `b.k` and `e5.k`.
struct Dop853Out<'a, T> {
    y_new: &'a mut [T],
    b_sum: &'a mut [T],
    e5_sum: &'a mut [T],
}

/// Workspace of one solve, allocated once; the coefficients are the constants of the
/// method `M`, so the stage loops are specialised per method at compile time.
pub(crate) struct Engine<T, M> {
    n: usize,
    /// Stage derivatives, stage `j` in `k[j]` (`n` values; empty beyond the method's
    /// stages); stage 0 is `f(t, y)`.
    pub k: [Vec<T>; MAX_STAGES],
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
        const { assert!(M::TAB.n_stages() <= MAX_STAGES) };
        let n_cont = 4 + tab.dense_rows.len();
        Engine {
            n,
            k: std::array::from_fn(|s| {
                if s < tab.n_stages() {
                    vec![T::zero(); n]
                } else {
                    Vec::new()
                }
            }),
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

    /// The method's stage buffers as slices of length exactly `n` (written out, so that
    /// the array is built in registers with no loop).
    #[inline(always)]
    fn stages(k: &mut [Vec<T>; MAX_STAGES], n: usize) -> Stages<'_, T> {
        #[inline(always)]
        fn take<T, M: Scheme>(v: &mut [T], s: usize, n: usize) -> &mut [T] {
            if s < M::TAB.n_stages() {
                &mut v[..n]
            } else {
                &mut []
            }
        }
        let [
            k0,
            k1,
            k2,
            k3,
            k4,
            k5,
            k6,
            k7,
            k8,
            k9,
            k10,
            k11,
            k12,
            k13,
            k14,
            k15,
        ] = k;
        [
            take::<T, M>(k0, 0, n),
            take::<T, M>(k1, 1, n),
            take::<T, M>(k2, 2, n),
            take::<T, M>(k3, 3, n),
            take::<T, M>(k4, 4, n),
            take::<T, M>(k5, 5, n),
            take::<T, M>(k6, 6, n),
            take::<T, M>(k7, 7, n),
            take::<T, M>(k8, 8, n),
            take::<T, M>(k9, 9, n),
            take::<T, M>(k10, 10, n),
            take::<T, M>(k11, 11, n),
            take::<T, M>(k12, 12, n),
            take::<T, M>(k13, 13, n),
            take::<T, M>(k14, 14, n),
            take::<T, M>(k15, 15, n),
        ]
    }

    /// `out = sum row_j k_j`, or `out = y + sum (h row_j) k_j` with `axpy = Some((y, h))`,
    /// each component summed in the order of the row (stages ascending). Four components
    /// are accumulated at once so that their sums run in parallel.
    ///
    /// The sum starts from `y` and takes `h` into the coefficients rather than forming
    /// `y + h * (sum row_j k_j)` as Hairer's codes do: the stages are computed one after
    /// the other, and the newest stage, which everything waits for, then enters with one
    /// multiply and one add instead of three operations in a row. This shortens the
    /// dependency chain of every stage by two floating-point latencies, which is most of
    /// the integrator's own cost on small systems; the rounding differs from Hairer's in
    /// the last bits only, and his step counts on the Arenstorf orbit are still met.
    #[inline(always)]
    fn lincomb(ks: &Stages<'_, T>, n: usize, row: Row, axpy: Option<(&[T], T)>, out: &mut [T]) {
        let zero = T::zero();
        let out = &mut out[..n];
        let (y, h) = match axpy {
            Some((y, h)) => (&y[..n], h),
            None => (&[][..], T::one()),
        };
        let has_y = axpy.is_some();
        let init = |i: usize| if has_y { y[i] } else { zero };
        let mut i = 0;
        while i + 4 <= n {
            let (mut a0, mut a1, mut a2, mut a3) = (init(i), init(i + 1), init(i + 2), init(i + 3));
            for &(j, c) in row {
                let c = h * cst::<T>(c);
                let kj = &ks[j][i..i + 4];
                a0 = a0 + c * kj[0];
                a1 = a1 + c * kj[1];
                a2 = a2 + c * kj[2];
                a3 = a3 + c * kj[3];
            }
            out[i] = a0;
            out[i + 1] = a1;
            out[i + 2] = a2;
            out[i + 3] = a3;
            i += 4;
        }
        if i + 2 <= n {
            let (mut a0, mut a1) = (init(i), init(i + 1));
            for &(j, c) in row {
                let c = h * cst::<T>(c);
                let kj = &ks[j][i..i + 2];
                a0 = a0 + c * kj[0];
                a1 = a1 + c * kj[1];
            }
            out[i] = a0;
            out[i + 1] = a1;
            i += 2;
        }
        if i < n {
            let mut acc = init(i);
            for &(j, c) in row {
                acc = acc + h * cst::<T>(c) * ks[j][i];
            }
            out[i] = acc;
        }
    }

    /// Main stage `s` of the step `from` (nothing if the method has fewer stages).
    #[inline(always)]
    fn stage<S: OdeSystem<T> + ?Sized>(
        sys: &S,
        ks: &mut Stages<'_, T>,
        ytmp: &mut [T],
        y_new: &mut [T],
        s: usize,
        from: StepFrom<'_, T>,
    ) {
        let StepFrom { t, y, h, t_c1 } = from;
        let tab = &M::TAB;
        if s >= tab.n_main {
            return;
        }
        let n = y.len();
        let ts = if tab.c[s] == 1.0 {
            t_c1
        } else {
            t + cst::<T>(tab.c[s]) * h
        };
        if tab.fsal_in_main && s == tab.fsal_index() {
            Self::lincomb(ks, n, tab.b, Some((y, h)), y_new);
            sys.rhs(ts, y_new, ks[s]);
        } else {
            Self::lincomb(ks, n, tab.a[s], Some((y, h)), ytmp);
            sys.rhs(ts, ytmp, ks[s]);
        }
    }

    /// The error norm `sqrt(sum (e_i / sk_i)^2 / n)` terms, summed with the weight
    /// `sk_i = atol_i + rtol max(|y_i|, |y_new_i|)`; `atol_i` is given as a function so
    /// that the scalar case is a constant in the loop.
    #[inline(always)]
    fn sum_sq(
        y: &[T],
        y_new: &[T],
        rtol: T,
        atol_i: impl Fn(usize) -> T,
        mut term: impl FnMut(usize, T),
    ) {
        let n = y.len();
        let y_new = &y_new[..n];
        for i in 0..n {
            let sk = atol_i(i) + rtol * y[i].abs().max(y_new[i].abs());
            term(i, sk);
        }
    }

    /// Whether an error norm says the step stayed in the domain of `f`: a NaN norm does
    /// not; an infinite one does if every stage is finite (the weights were tiny against
    /// the error, as with a tolerance far below the state's scale: a rejection, not a
    /// failure of `f`).
    #[inline(always)]
    fn norm_ok(err: T, ks: &Stages<'_, T>) -> bool {
        if err.is_finite() {
            return true;
        }
        !err.is_nan()
            && ks[..M::TAB.n_main]
                .iter()
                .all(|kj| kj.iter().all(|v| v.is_finite()))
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
        let y = &y[..n];
        let tab = &M::TAB;
        let Engine {
            k,
            ytmp,
            scratch2,
            y_new,
            rtol,
            atol,
            ..
        } = self;
        let (ytmp, scratch2, y_new, rtol) =
            (&mut ytmp[..n], &mut scratch2[..n], &mut y_new[..n], *rtol);
        let mut ks = Self::stages(k, n);
        let from = StepFrom { t, y, h, t_c1 };
        // Stages written out one by one: with a constant stage index the row is a constant
        // and its loop unrolls with the coefficients folded in.
        Self::stage(sys, &mut ks, ytmp, y_new, 1, from);
        Self::stage(sys, &mut ks, ytmp, y_new, 2, from);
        Self::stage(sys, &mut ks, ytmp, y_new, 3, from);
        Self::stage(sys, &mut ks, ytmp, y_new, 4, from);
        Self::stage(sys, &mut ks, ytmp, y_new, 5, from);
        Self::stage(sys, &mut ks, ytmp, y_new, 6, from);
        Self::stage(sys, &mut ks, ytmp, y_new, 7, from);
        Self::stage(sys, &mut ks, ytmp, y_new, 8, from);
        Self::stage(sys, &mut ks, ytmp, y_new, 9, from);
        Self::stage(sys, &mut ks, ytmp, y_new, 10, from);
        Self::stage(sys, &mut ks, ytmp, y_new, 11, from);
        const { assert!(M::TAB.n_main <= 12) };
        match tab.error {
            ErrorEstimator::None => Self::fixed_step_end(&ks, y, h, y_new),
            ErrorEstimator::Embedded(e) => {
                Self::embedded_error(&ks, e, y, y_new, h, Weights { rtol, atol }, ytmp)
            }
            ErrorEstimator::Dop853 { e5, bhh } => {
                let out = Dop853Out {
                    y_new,
                    b_sum: ytmp,
                    e5_sum: scratch2,
                };
                Self::dop853_error(&ks, e5, bhh, y, h, Weights { rtol, atol }, out)
            }
        }
    }

    /// The end of a fixed-step attempt: `y_new` from the weights, a zero error and whether
    /// the new state and every stage are finite.
    #[inline(always)]
    fn fixed_step_end(ks: &Stages<'_, T>, y: &[T], h: T, y_new: &mut [T]) -> (T, bool) {
        let n = y.len();
        Self::lincomb(ks, n, M::TAB.b, Some((y, h)), y_new);
        let mut finite = true;
        for &v in y_new.iter() {
            finite &= v.is_finite();
        }
        for kj in &ks[..M::TAB.n_main] {
            for &v in kj.iter() {
                finite &= v.is_finite();
            }
        }
        (T::zero(), finite)
    }

    /// The weighted sum of [`sum_sq`](Self::sum_sq) for either kind of `atol`.
    #[inline(always)]
    fn weighted(y: &[T], y_new: &[T], tol: Weights<'_, T>, term: impl FnMut(usize, T)) {
        let Weights { rtol, atol } = tol;
        match atol {
            Atol::Scalar(a) => Self::sum_sq(y, y_new, rtol, |_| *a, term),
            Atol::PerComponent(v) => {
                let v = &v[..y.len()];
                Self::sum_sq(y, y_new, rtol, |i| v[i], term)
            }
        }
    }

    /// DOPRI5's error norm `sqrt(sum (h e.k / sk)^2 / n)` of an attempt whose `y_new` the
    /// FSAL stage formed (`scratch` receives `e.k`), and whether everything stayed finite.
    #[inline(always)]
    fn embedded_error(
        ks: &Stages<'_, T>,
        e: Row,
        y: &[T],
        y_new: &[T],
        h: T,
        tol: Weights<'_, T>,
        scratch: &mut [T],
    ) -> (T, bool) {
        let n = y.len();
        Self::lincomb(ks, n, e, None, scratch);
        let mut finite = true;
        for &yn in y_new.iter() {
            finite &= yn.is_finite();
        }
        let mut err = T::zero();
        let term = |i: usize, sk: T| {
            let ei = scratch[i] * h;
            err = err + (ei / sk) * (ei / sk);
        };
        Self::weighted(y, y_new, tol, term);
        let err = (err / cst(n as f64)).sqrt();
        (err, finite && Self::norm_ok(err, ks))
    }

    /// DOP853's end of an attempt: `y_new`, the 5th- and 3rd-order error estimators
    /// combined as in Hairer's code, and whether everything stayed finite.
    #[inline(always)]
    fn dop853_error(
        ks: &Stages<'_, T>,
        e5: Row,
        bhh: Row,
        y: &[T],
        h: T,
        tol: Weights<'_, T>,
        out: Dop853Out<'_, T>,
    ) -> (T, bool) {
        let n = y.len();
        let Dop853Out {
            y_new,
            b_sum,
            e5_sum,
        } = out;
        Self::lincomb(ks, n, M::TAB.b, None, b_sum);
        Self::lincomb(ks, n, e5, None, e5_sum);
        let mut finite = true;
        for i in 0..n {
            let yn = y[i] + h * b_sum[i];
            y_new[i] = yn;
            finite &= yn.is_finite();
        }
        let mut err = T::zero();
        let mut err2 = T::zero();
        let term = |i: usize, sk: T| {
            // K4 - BHH1 K1 - BHH2 K9 - BHH3 K12, term by term as in DOP853.
            let mut e3 = b_sum[i];
            for &(j, c) in bhh {
                e3 = e3 - cst::<T>(c) * ks[j][i];
            }
            err2 = err2 + (e3 / sk) * (e3 / sk);
            let e = e5_sum[i];
            err = err + (e / sk) * (e / sk);
        };
        Self::weighted(y, y_new, tol, term);
        if (err.is_infinite() || err2.is_infinite()) && !(err.is_nan() || err2.is_nan()) {
            // The sums overflowed (weights far below the error): a rejection, rather than
            // the NaN of inf / inf below.
            return (T::infinity(), finite && Self::norm_ok(T::infinity(), ks));
        }
        let mut deno = err + cst::<T>(0.01) * err2;
        if deno <= T::zero() {
            deno = T::one();
        }
        // Hairer's |h| err sqrt(1 / (n deno)), written so that a subnormal deno cannot
        // overflow the reciprocal.
        let err = h.abs() * err / (cst::<T>(n as f64) * deno).sqrt();
        (err, finite && Self::norm_ok(err, ks))
    }

    /// Evaluates `f(t_c1, y_new)` into the FSAL stage when the method needs it after
    /// acceptance. Returns whether it is finite.
    pub fn finish_accepted<S: OdeSystem<T> + ?Sized>(&mut self, sys: &S, t_c1: T) -> bool {
        let fsal = M::TAB.fsal_index();
        if M::TAB.fsal_in_main {
            // The FSAL stage is a main stage that enters the error estimate with a nonzero
            // weight (DOPRI5's -1/40): `attempt` reported it non-finite already.
            return true;
        }
        sys.rhs(t_c1, &self.y_new, &mut self.k[fsal]);
        self.k[fsal].iter().all(|v| v.is_finite())
    }

    /// Builds the dense output of the accepted step `(t, y) -> (t + h, y_new)`
    /// (`CONT` of Hairer's codes), evaluating the dense-only stages first.
    pub fn prepare_dense<S: OdeSystem<T> + ?Sized>(&mut self, sys: &S, t: T, y: &[T], h: T) {
        let n = self.n;
        let y = &y[..n];
        let tab = &M::TAB;
        let fsal = tab.fsal_index();
        let Engine {
            k,
            ytmp,
            y_new,
            cont,
            ..
        } = self;
        let (ytmp, y_new) = (&mut ytmp[..n], &y_new[..n]);
        let ks = Self::stages(k, n);
        for s in fsal + 1..fsal + 1 + tab.n_dense_extra {
            let ts = t + cst::<T>(tab.c[s]) * h;
            Self::lincomb(&ks, n, tab.a[s], Some((y, h)), ytmp);
            sys.rhs(ts, ytmp, ks[s]);
        }
        let (c0, rest) = cont.split_at_mut(n);
        let (c1, rest) = rest.split_at_mut(n);
        let (c2, rest) = rest.split_at_mut(n);
        let (c3, rest) = rest.split_at_mut(n);
        let (k0, kf) = (&ks[0], &ks[fsal]);
        for i in 0..n {
            let ydiff = y_new[i] - y[i];
            let bspl = h * k0[i] - ydiff;
            c0[i] = y[i];
            c1[i] = ydiff;
            c2[i] = bspl;
            c3[i] = ydiff - h * kf[i] - bspl;
        }
        for (r, row) in tab.dense_rows.iter().enumerate() {
            let block = &mut rest[r * n..(r + 1) * n];
            Self::lincomb(&ks, n, row, None, block);
            block.iter_mut().for_each(|o| *o = h * *o);
        }
    }

    /// Makes `f(t + h, y_new)` stage 0 for the next step (swaps the buffers, no copy).
    pub fn advance_fsal(&mut self) {
        self.k.swap(0, M::TAB.fsal_index());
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
        let (k0, rest) = self.k.split_at_mut(1);
        // Stage 1's buffer serves as F1.
        let scratch = (&mut self.ytmp[..], &mut rest[0][..]);
        let tol = (self.rtol, &self.atol);
        hinit(sys, (t, y, &k0[0]), scratch, tol, iord, hmax)
    }
}

/// Hairer's `HINIT`: initial step-size guess at `(t, y)` with `f0 = f(t, y)` for a method of
/// order `iord`, at most `hmax`; `ytmp` and `f1` are scratch of the state's length. Costs
/// one evaluation.
pub(crate) fn hinit<T: Float, S: OdeSystem<T> + ?Sized>(
    sys: &S,
    (t, y, f0): (T, &[T], &[T]),
    (ytmp, f1): (&mut [T], &mut [T]),
    (rtol, atol): (T, &Atol<T>),
    iord: T,
    hmax: T,
) -> T {
    let n = y.len();
    let mut dnf = T::zero();
    let mut dny = T::zero();
    for i in 0..n {
        let sk = atol.get(i) + rtol * y[i].abs();
        dnf = dnf + (f0[i] / sk) * (f0[i] / sk);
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
        ytmp[i] = y[i] + h * f0[i];
    }
    sys.rhs(t + h, ytmp, f1);
    let mut der2 = T::zero();
    for i in 0..n {
        let sk = atol.get(i) + rtol * y[i].abs();
        let d = (f1[i] - f0[i]) / sk;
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
