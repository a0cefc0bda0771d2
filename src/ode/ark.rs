//! The additive (IMEX) Runge-Kutta method ARK4(3)6L\[2\]SA of Kennedy & Carpenter (2003):
//! the system's linear part `L` (see [`OdeSystem::linear_part`]) is integrated by the
//! L-stable, stiffly accurate ESDIRK half, the rest `N = f - L y` by the explicit half.
//!
//! A stage solves `(I - h gamma L) z_i = y + h sum_j<i (aE_ij N_j + aI_ij L z_j)`; the
//! factors of `I - h gamma L` are kept while the step size is unchanged (see
//! [`LinearPart`]). With `k_j = f(z_j)` the full derivative of stage `j` and
//! `l_j = L z_j`, the explicit term is `N_j = k_j - l_j`, so the stage sum is
//! `y + h sum_j (aE_ij k_j + (aI_ij - aE_ij) l_j)`. Both halves share the weights `b` and
//! the embedded weights `b^`, so the solution and the error estimate are the usual
//! `y + h sum b_j k_j` and `h sum (b_j - b^_j) k_j`. The derivative at the step's end is
//! evaluated after acceptance and is the next step's first stage. Five evaluations per
//! attempt, one more per accepted step.
//!
//! The dense output is a quartic: the cubic Hermite interpolant on `y`, `f` at both ends
//! plus a term `c4 s^2 (1 - s)^2` (`s` the fraction of the step), which leaves the ends and
//! their slopes alone and makes the slope at [`S_DENSE`] equal to `f` evaluated there, at
//! the cubic's state: one evaluation more on each step whose dense output is used. The
//! cubic's local error is `O(h^4)`, the quartic's `O(h^5)`, the steps' own order; on the gear
//! pair's long free-flight steps that makes the samples' DTE error about ten times smaller at
//! rtol 1e-4 to 1e-6 (docs/performance.md). A component with `h |L_ii| > 1` keeps the cubic:
//! there the slope at an interior point is dominated by the stiff term acting on the cubic's
//! own error, and correcting with it can amplify that error instead of removing it. If every
//! component keeps the cubic, the extra evaluation is not made.
//!
//! Coefficients: C. A. Kennedy, M. H. Carpenter, "Additive Runge-Kutta schemes for
//! convection-diffusion-reaction equations", Appl. Numer. Math. 44 (2003) 139-181,
//! tables of ARK4(3)6L\[2\]SA, as transcribed in SUNDIALS ARKODE
//! (`arkode_butcher_erk.def` / `arkode_butcher_dirk.def`, `ARK436L2SA_ERK_6_3_4` and
//! `ARK436L2SA_DIRK_6_3_4`).

// Stage arrays indexed by component side by side read clearer as index loops.
#![allow(clippy::needless_range_loop)]

use super::controller::ControlPolicy;
use super::engine::{Atol, cst, hinit};
use super::linear::LinearPart;
use super::stepper::{Attempt, Stepper};
use super::system::OdeSystem;
use super::tableau::Control;
use crate::error::IntegrationError;
use num_traits::Float;

/// Stages of the method.
const S: usize = 6;

/// Blocks of the dense output (a quartic in the fraction of the step).
const DENSE_BLOCKS: usize = 5;

/// The diagonal of the implicit half.
const GAMMA: f64 = 0.25;

/// Nodes.
const C: [f64; S] = [0.0, 0.5, 83.0 / 250.0, 31.0 / 50.0, 17.0 / 20.0, 1.0];

/// The explicit half's `a` (strictly lower triangular).
const AE: [[f64; S]; S] = [
    [0.0; S],
    [0.5, 0.0, 0.0, 0.0, 0.0, 0.0],
    [13861.0 / 62500.0, 6889.0 / 62500.0, 0.0, 0.0, 0.0, 0.0],
    [
        -116923316275.0 / 2393684061468.0,
        -2731218467317.0 / 15368042101831.0,
        9408046702089.0 / 11113171139209.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        -451086348788.0 / 2902428689909.0,
        -2682348792572.0 / 7519795681897.0,
        12662868775082.0 / 11960479115383.0,
        3355817975965.0 / 11060851509271.0,
        0.0,
        0.0,
    ],
    [
        647845179188.0 / 3216320057751.0,
        73281519250.0 / 8382639484533.0,
        552539513391.0 / 3454668386233.0,
        3354512671639.0 / 8306763924573.0,
        4040.0 / 17871.0,
        0.0,
    ],
];

/// The implicit half's `a` below the diagonal (the diagonal is [`GAMMA`], `a_11 = 0`).
const AI: [[f64; S]; S] = [
    [0.0; S],
    [0.25, 0.0, 0.0, 0.0, 0.0, 0.0],
    [8611.0 / 62500.0, -1743.0 / 31250.0, 0.0, 0.0, 0.0, 0.0],
    [
        5012029.0 / 34652500.0,
        -654441.0 / 2922500.0,
        174375.0 / 388108.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        15267082809.0 / 155376265600.0,
        -71443401.0 / 120774400.0,
        730878875.0 / 902184768.0,
        2285395.0 / 8070912.0,
        0.0,
        0.0,
    ],
    [
        82889.0 / 524892.0,
        0.0,
        15625.0 / 83664.0,
        69875.0 / 102672.0,
        -2260.0 / 8211.0,
        0.0,
    ],
];

/// Weights of the propagated (4th-order) solution, both halves.
const B: [f64; S] = [
    82889.0 / 524892.0,
    0.0,
    15625.0 / 83664.0,
    69875.0 / 102672.0,
    -2260.0 / 8211.0,
    0.25,
];

/// Weights of the embedded (3rd-order) solution, both halves.
const BHAT: [f64; S] = [
    4586570599.0 / 29645900160.0,
    0.0,
    178811875.0 / 945068544.0,
    814220225.0 / 1159782912.0,
    -3700637.0 / 11593932.0,
    61727.0 / 225920.0,
];

/// Where the quartic dense output matches the slope: `(3 + sqrt 3) / 6`, where the
/// correction's shape `s^2 (1 - s)^2` has its steepest slope, so that the matching is best
/// conditioned (at `s = 1/2` that slope is zero).
const S_DENSE: f64 = 0.788_675_134_594_812_9;

/// The step-size control of the additive method: Hairer's PI controller with the
/// exponent of an embedded 3rd-order estimate and DOPRI5's other constants.
pub(crate) struct ArkPolicy;

impl ControlPolicy for ArkPolicy {
    const ADAPTIVE: bool = true;
    const CONTROL: Control = Control {
        safety: 0.9,
        fac1: 0.2,
        fac2: 10.0,
        beta: 0.04,
        expo_base: 0.25,
        beta_weight: 0.75,
        hinit_order: 4.0,
    };
}

/// Workspace of one solve with the additive method.
pub(crate) struct Ark<T> {
    n: usize,
    /// `k[j] = f(z_j)`; `k[S]` is `f` at the end of the accepted step.
    k: [Vec<T>; S + 1],
    /// `l[j] = L z_j`.
    l: [Vec<T>; S],
    ytmp: Vec<T>,
    y_new: Vec<T>,
    /// The error estimate of the last attempt (then scratch for the dense output).
    est: Vec<T>,
    /// Dense-output coefficients, [`DENSE_BLOCKS`] blocks of `n`.
    cont: Vec<T>,
    /// `f` at [`S_DENSE`] of the step, for the dense output.
    f_dense: Vec<T>,
    rtol: T,
    atol: Atol<T>,
    lin: LinearPart<T>,
}

impl<T: Float> Ark<T> {
    /// The workspace for `sys` (of dimension `n`), reading its linear part.
    ///
    /// # Errors
    ///
    /// [`IntegrationError::InvalidSetting`] if the linear part has a non-finite entry.
    pub fn new<Sys: OdeSystem<T> + ?Sized>(
        sys: &Sys,
        n: usize,
        rtol: T,
        atol: Atol<T>,
    ) -> Result<Self, IntegrationError> {
        let zeros = || vec![T::zero(); n];
        Ok(Ark {
            n,
            k: std::array::from_fn(|_| zeros()),
            l: std::array::from_fn(|_| zeros()),
            ytmp: zeros(),
            y_new: zeros(),
            est: zeros(),
            cont: vec![T::zero(); DENSE_BLOCKS * n],
            f_dense: zeros(),
            rtol,
            atol,
            lin: LinearPart::of(sys, n)?,
        })
    }

    /// Stage `i` from `(t, y)` with step `h`, evaluated at `ts`: the stage state into
    /// `ytmp`, `l[i]` and `k[i]`.
    #[inline(always)]
    fn stage<Sys: OdeSystem<T> + ?Sized>(&mut self, sys: &Sys, i: usize, y: &[T], h: T, ts: T) {
        let n = self.n;
        let z = &mut self.ytmp[..n];
        z.copy_from_slice(&y[..n]);
        let implicit = !self.lin.is_empty();
        for j in 0..i {
            let ce = h * cst::<T>(AE[i][j]);
            let kj = &self.k[j][..n];
            if implicit {
                let cl = h * cst::<T>(AI[i][j] - AE[i][j]);
                let lj = &self.l[j][..n];
                for c in 0..n {
                    z[c] = z[c] + ce * kj[c] + cl * lj[c];
                }
            } else {
                for c in 0..n {
                    z[c] = z[c] + ce * kj[c];
                }
            }
        }
        if implicit {
            self.lin.solve(z);
            self.lin.apply(z, &mut self.l[i]);
        }
        sys.rhs(ts, z, &mut self.k[i]);
    }
}

impl<T: Float> Stepper<T> for Ark<T> {
    type Policy = ArkPolicy;

    #[inline]
    fn restart<Sys: OdeSystem<T> + ?Sized>(&mut self, sys: &Sys, t: T, y: &[T]) -> bool {
        sys.rhs(t, y, &mut self.k[0]);
        self.k[0].iter().all(|v| v.is_finite())
    }

    fn initial_step<Sys: OdeSystem<T> + ?Sized>(
        &mut self,
        sys: &Sys,
        t: T,
        y: &[T],
        hmax: T,
    ) -> (T, usize) {
        let (k0, rest) = self.k.split_at_mut(1);
        let scratch = (&mut self.ytmp[..], &mut rest[0][..]);
        let order = cst(ArkPolicy::CONTROL.hinit_order);
        let h = hinit(
            sys,
            (t, y, &k0[0]),
            scratch,
            (self.rtol, &self.atol),
            order,
            hmax,
        );
        (h, 1)
    }

    fn attempt<Sys: OdeSystem<T> + ?Sized>(
        &mut self,
        sys: &Sys,
        t: T,
        y: &[T],
        h: T,
        t_c1: T,
    ) -> Attempt<T> {
        let n = self.n;
        let y = &y[..n];
        if !self.lin.is_empty() {
            if !self.lin.factor(h * cst(GAMMA)) {
                return Attempt {
                    err: T::infinity(),
                    finite: false,
                    evals: 0,
                };
            }
            self.lin.apply(y, &mut self.l[0]);
        }
        for i in 1..S {
            let ts = if C[i] == 1.0 {
                t_c1
            } else {
                t + cst::<T>(C[i]) * h
            };
            self.stage(sys, i, y, h, ts);
        }
        let mut finite = true;
        let y_new = &mut self.y_new[..n];
        let est = &mut self.est[..n];
        for c in 0..n {
            // The weights of the error sum to zero: summed against `k_j - k_0`, the
            // estimate is exactly zero where the stages agree (no round-off floor).
            let k0 = self.k[0][c];
            let (mut acc, mut e) = (cst::<T>(B[0]) * k0, T::zero());
            for j in 1..S {
                let kj = self.k[j][c];
                acc = acc + cst::<T>(B[j]) * kj;
                e = e + cst::<T>(B[j] - BHAT[j]) * (kj - k0);
            }
            let yn = y[c] + h * acc;
            y_new[c] = yn;
            finite &= yn.is_finite();
            est[c] = h * e;
        }
        // The estimate is left unfiltered: filtering it through (I - h gamma L)^-1 (as
        // stiff codes do) would hide the order reduction of the explicit forcing of stiff
        // components, which this estimate sees and the tolerance then bounds.
        let mut err = T::zero();
        for c in 0..n {
            let sk = self.atol.get(c) + self.rtol * y[c].abs().max(y_new[c].abs());
            let ec = est[c] / sk;
            err = err + ec * ec;
        }
        let err = (err / cst(n as f64)).sqrt();
        let stages_finite = || self.k[1..S].iter().all(|k| k.iter().all(|v| v.is_finite()));
        let finite = finite && !err.is_nan() && (err.is_finite() || stages_finite());
        Attempt {
            err,
            finite,
            evals: S - 1,
        }
    }

    #[inline]
    fn accept<Sys: OdeSystem<T> + ?Sized>(&mut self, sys: &Sys, t_c1: T) -> (bool, usize) {
        sys.rhs(t_c1, &self.y_new, &mut self.k[S]);
        (self.k[S].iter().all(|v| v.is_finite()), 1)
    }

    fn build_dense<Sys: OdeSystem<T> + ?Sized>(&mut self, sys: &Sys, t: T, y: &[T], h: T) -> usize {
        let n = self.n;
        let y = &y[..n];
        let (c0, rest) = self.cont.split_at_mut(n);
        let (c1, rest) = rest.split_at_mut(n);
        let (c2, rest) = rest.split_at_mut(n);
        let (c3, c4) = rest.split_at_mut(n);
        let (k0, kf, y_new) = (&self.k[0][..n], &self.k[S][..n], &self.y_new[..n]);
        // The cubic Hermite interpolant `c0 + s (c1 + (1 - s) (c2 + s c3))`, its state at
        // `S_DENSE` into `ytmp` and its slope there (times `h`) into `est`.
        let sd = cst::<T>(S_DENSE);
        let sd1 = T::one() - sd;
        let slope1 = T::one() - sd - sd;
        let slope3 = sd * (cst::<T>(2.0) - cst::<T>(3.0) * sd);
        let (ym, dm) = (&mut self.ytmp[..n], &mut self.est[..n]);
        for i in 0..n {
            let ydiff = y_new[i] - y[i];
            let bspl = h * k0[i] - ydiff;
            let c3i = ydiff - h * kf[i] - bspl;
            c0[i] = y[i];
            c1[i] = ydiff;
            c2[i] = bspl;
            c3[i] = c3i;
            ym[i] = y[i] + sd * (ydiff + sd1 * (bspl + sd * c3i));
            dm[i] = ydiff + slope1 * bspl + slope3 * c3i;
        }
        // A stiff component keeps the cubic (module docs), and so does one whose `f` is not
        // finite at the cubic's state: the step's own values were, and the output stays so.
        let diag = self.lin.diagonal();
        let stiff = |i: usize| !diag.is_empty() && h.abs() * diag[i].abs() > T::one();
        if (0..n).all(stiff) {
            c4.iter_mut().for_each(|c| *c = T::zero());
            return 0;
        }
        sys.rhs(t + sd * h, ym, &mut self.f_dense);
        // The slope of `s^2 (1 - s)^2` at `S_DENSE`.
        let bubble = cst::<T>(2.0) * sd * sd1 * slope1;
        for i in 0..n {
            let c = (h * self.f_dense[i] - dm[i]) / bubble;
            c4[i] = if stiff(i) || !c.is_finite() {
                T::zero()
            } else {
                c
            };
        }
        1
    }

    #[inline]
    fn dense(&self) -> (&[T], usize) {
        (&self.cont, DENSE_BLOCKS)
    }

    #[inline]
    fn y_new(&self) -> &[T] {
        &self.y_new
    }

    #[inline]
    fn advance(&mut self, y: &mut Vec<T>) {
        std::mem::swap(y, &mut self.y_new);
        self.k.swap(0, S);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_halves_are_consistent() {
        for i in 1..S {
            let se: f64 = AE[i].iter().sum();
            let si: f64 = AI[i].iter().sum::<f64>() + GAMMA;
            assert!((se - C[i]).abs() < 1e-12, "explicit row {i}: {se}");
            assert!((si - C[i]).abs() < 1e-12, "implicit row {i}: {si}");
        }
        assert!((B.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        assert!((BHAT.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        // Stiffly accurate: the implicit half's last row is b.
        for j in 0..S - 1 {
            assert_eq!(AI[S - 1][j], B[j]);
        }
        assert_eq!(GAMMA, B[S - 1]);
    }

    #[test]
    fn order_conditions_hold_to_fourth_order_for_b_and_third_for_bhat() {
        // Conditions of the explicit half: sum b c^(q-1) = 1/q, and b A c = 1/6, etc.
        let dot = |w: &[f64; S], v: &[f64; S]| w.iter().zip(v).map(|(a, b)| a * b).sum::<f64>();
        let pow = |q: i32| C.map(|c| c.powi(q));
        let ac = {
            let mut r = [0.0; S];
            for i in 0..S {
                r[i] = (0..S).map(|j| AE[i][j] * C[j]).sum();
            }
            r
        };
        for (w, p) in [(&B, 4), (&BHAT, 3)] {
            for q in 1..=p {
                let v = dot(w, &pow(q - 1));
                assert!((v - 1.0 / q as f64).abs() < 1e-12, "order {q}: {v}");
            }
            assert!((dot(w, &ac) - 1.0 / 6.0).abs() < 1e-12);
        }
    }
}
