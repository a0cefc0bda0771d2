//! The one Runge-Kutta engine: runs any [`Tableau`] on flat, preallocated buffers.
//!
//! The engine takes single steps, estimates their error with Hairer's norm, and builds the
//! dense output on demand; the loop around it (step-size decisions, stop times, events,
//! statistics) lives in the driver.

use super::system::OdeSystem;
use super::tableau::{ErrorEstimator, Tableau};
use num_traits::Float;

/// Converts an `f64` constant to the scalar type.
#[inline]
pub(crate) fn cst<T: Float>(x: f64) -> T {
    T::from(x).unwrap_or_else(T::nan)
}

type RowT<T> = Vec<(usize, T)>;

fn row_t<T: Float>(row: &[(usize, f64)]) -> RowT<T> {
    row.iter().map(|&(j, a)| (j, cst(a))).collect()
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

enum ErrT<T> {
    None,
    Embedded(RowT<T>),
    Dop853 { e5: RowT<T>, bhh: RowT<T> },
}

/// Workspace and coefficients of one solve, allocated once.
pub(crate) struct Engine<T> {
    n: usize,
    c: Vec<T>,
    a: Vec<RowT<T>>,
    b: RowT<T>,
    n_main: usize,
    fsal_in_main: bool,
    fsal: usize,
    n_dense_extra: usize,
    error: ErrT<T>,
    dense_rows: Vec<RowT<T>>,
    /// Stage derivatives, stage `j` at `k[j*n..(j+1)*n]`; stage 0 is `f(t, y)`.
    pub k: Vec<T>,
    /// Stage state scratch.
    ytmp: Vec<T>,
    /// Proposed solution at the end of the last attempted step.
    pub y_new: Vec<T>,
    /// Dense-output coefficients, `n_cont` blocks of `n`.
    pub cont: Vec<T>,
    /// Number of dense-output coefficient blocks.
    pub n_cont: usize,
    rtol: T,
    atol: Atol<T>,
}

impl<T: Float> Engine<T> {
    pub fn new(tab: &Tableau, n: usize, rtol: T, atol: Atol<T>) -> Self {
        let error = match tab.error {
            ErrorEstimator::None => ErrT::None,
            ErrorEstimator::Embedded(e) => ErrT::Embedded(row_t(e)),
            ErrorEstimator::Dop853 { e5, bhh } => ErrT::Dop853 {
                e5: row_t(e5),
                bhh: row_t(bhh),
            },
        };
        let n_cont = 4 + tab.dense_rows.len();
        Engine {
            n,
            c: tab.c.iter().map(|&c| cst(c)).collect(),
            a: tab.a.iter().map(|r| row_t(r)).collect(),
            b: row_t(tab.b),
            n_main: tab.n_main,
            fsal_in_main: tab.fsal_in_main,
            fsal: tab.fsal_index(),
            n_dense_extra: tab.n_dense_extra,
            error,
            dense_rows: tab.dense_rows.iter().map(|r| row_t(r)).collect(),
            k: vec![T::zero(); tab.n_stages() * n],
            ytmp: vec![T::zero(); n],
            y_new: vec![T::zero(); n],
            cont: vec![T::zero(); n_cont * n],
            n_cont,
            rtol,
            atol,
        }
    }

    /// Evaluations one step attempt costs (stage 0 is reused).
    pub fn evals_per_attempt(&self) -> usize {
        self.n_main - 1
    }

    /// Whether `f(t + h, y_new)` needs an evaluation of its own after acceptance.
    pub fn fsal_after_accept(&self) -> bool {
        !self.fsal_in_main
    }

    /// Evaluations building the dense output costs.
    pub fn dense_evals(&self) -> usize {
        self.n_dense_extra
    }

    /// Error weight of component `i` for states `y0`, `y1`.
    #[inline]
    fn sk(&self, i: usize, y0: T, y1: T) -> T {
        self.atol.get(i) + self.rtol * y0.abs().max(y1.abs())
    }

    /// `out = y + h * sum row_j k_j`, summed per component in the order of the row.
    #[inline]
    fn combine(k: &[T], n: usize, y: &[T], h: T, row: &[(usize, T)], out: &mut [T]) {
        for (i, (o, &yi)) in out.iter_mut().zip(y).enumerate() {
            let mut acc = T::zero();
            for &(j, a) in row {
                acc = acc + a * k[j * n + i];
            }
            *o = yi + h * acc;
        }
    }

    /// Evaluates stage `s` at time `ts` from the state in `ytmp`.
    #[inline]
    fn eval_stage<S: OdeSystem<T> + ?Sized>(&mut self, sys: &S, s: usize, ts: T) {
        let n = self.n;
        sys.rhs(ts, &self.ytmp, &mut self.k[s * n..(s + 1) * n]);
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
        for s in 1..self.n_main {
            let ts = if self.c[s] == one {
                t_c1
            } else {
                t + self.c[s] * h
            };
            if self.fsal_in_main && s == self.fsal {
                Self::combine(&self.k, n, y, h, &self.b, &mut self.y_new);
                self.ytmp.copy_from_slice(&self.y_new);
            } else {
                Self::combine(&self.k, n, y, h, &self.a[s], &mut self.ytmp);
            }
            self.eval_stage(sys, s, ts);
        }
        let k = &self.k;
        let mut finite = true;
        match &self.error {
            ErrT::None => {
                Self::combine(k, n, y, h, &self.b, &mut self.y_new);
                for &v in self.y_new.iter().chain(&k[..self.n_main * n]) {
                    finite &= v.is_finite();
                }
                (T::zero(), finite)
            }
            ErrT::Embedded(e) => {
                // DOPRI5: err = sqrt(sum (h e.k / sk)^2 / n).
                let mut err = T::zero();
                for i in 0..n {
                    let mut acc = T::zero();
                    for &(j, c) in e {
                        acc = acc + c * k[j * n + i];
                    }
                    let ei = acc * h;
                    let yn = self.y_new[i];
                    finite &= yn.is_finite();
                    let sk = self.sk(i, y[i], yn);
                    err = err + (ei / sk) * (ei / sk);
                }
                let err = (err / cst(n as f64)).sqrt();
                (err, finite && err.is_finite())
            }
            ErrT::Dop853 { e5, bhh } => {
                // DOP853: the 5th- and 3rd-order estimators, combined.
                let mut err = T::zero();
                let mut err2 = T::zero();
                for i in 0..n {
                    let mut incr = T::zero();
                    for &(j, c) in &self.b {
                        incr = incr + c * k[j * n + i];
                    }
                    let yn = y[i] + h * incr;
                    self.y_new[i] = yn;
                    finite &= yn.is_finite();
                    let sk = self.sk(i, y[i], yn);
                    let mut e3 = incr;
                    for &(j, c) in bhh {
                        e3 = e3 - c * k[j * n + i];
                    }
                    err2 = err2 + (e3 / sk) * (e3 / sk);
                    let mut e = T::zero();
                    for &(j, c) in e5 {
                        e = e + c * k[j * n + i];
                    }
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
        if !self.fsal_in_main {
            sys.rhs(
                t_c1,
                &self.y_new,
                &mut self.k[self.fsal * n..(self.fsal + 1) * n],
            );
        }
        self.k[self.fsal * n..(self.fsal + 1) * n]
            .iter()
            .all(|v| v.is_finite())
    }

    /// Builds the dense output of the accepted step `(t, y) -> (t + h, y_new)`
    /// (`CONT` of Hairer's codes), evaluating the dense-only stages first.
    pub fn prepare_dense<S: OdeSystem<T> + ?Sized>(&mut self, sys: &S, t: T, y: &[T], h: T) {
        let n = self.n;
        for s in self.fsal + 1..self.fsal + 1 + self.n_dense_extra {
            let ts = t + self.c[s] * h;
            Self::combine(&self.k, n, y, h, &self.a[s], &mut self.ytmp);
            self.eval_stage(sys, s, ts);
        }
        let (k, cont) = (&self.k, &mut self.cont);
        let kf = &k[self.fsal * n..(self.fsal + 1) * n];
        for i in 0..n {
            let ydiff = self.y_new[i] - y[i];
            let bspl = h * k[i] - ydiff;
            cont[i] = y[i];
            cont[n + i] = ydiff;
            cont[2 * n + i] = bspl;
            cont[3 * n + i] = ydiff - h * kf[i] - bspl;
        }
        for (r, row) in self.dense_rows.iter().enumerate() {
            let block = &mut cont[(4 + r) * n..(5 + r) * n];
            for (i, o) in block.iter_mut().enumerate() {
                let mut acc = T::zero();
                for &(j, d) in row {
                    acc = acc + d * k[j * n + i];
                }
                *o = h * acc;
            }
        }
    }

    /// Copies `f(t + h, y_new)` into stage 0 for the next step.
    pub fn advance_fsal(&mut self) {
        let n = self.n;
        self.k.copy_within(self.fsal * n..(self.fsal + 1) * n, 0);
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
