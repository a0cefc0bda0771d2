//! Reference problems shared by the ODE tests (public API only).
#![allow(dead_code)]

use geardyn::ode::{Direction, Method, OdeSystem};

/// Every integrator, for the conformance harness.
pub fn all_methods() -> [Method; 4] {
    [
        Method::Rk4 { step: 1e-3 },
        Method::Dopri5,
        Method::Dop853,
        Method::Ark43,
    ]
}

/// Arenstorf orbit (Hairer, Nørsett & Wanner, section II.0), a closed orbit of the
/// restricted three-body problem.
pub struct Arenstorf;

pub const ARENSTORF_MU: f64 = 0.012277471;
#[allow(clippy::excessive_precision)] // the digits as Hairer publishes them
pub const ARENSTORF_Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.00158510637908252240537862224];
pub const ARENSTORF_PERIOD: f64 = 17.0652165601579625588917206249;

impl OdeSystem for Arenstorf {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&self, _t: f64, y: &[f64], f: &mut [f64]) {
        let mu = ARENSTORF_MU;
        let amu = 1.0 - mu;
        let r1 = (y[0] + mu) * (y[0] + mu) + y[1] * y[1];
        let r1 = r1 * r1.sqrt();
        let r2 = (y[0] - amu) * (y[0] - amu) + y[1] * y[1];
        let r2 = r2 * r2.sqrt();
        f[0] = y[2];
        f[1] = y[3];
        f[2] = y[0] + 2.0 * y[3] - amu * (y[0] + mu) / r1 - mu * (y[0] - amu) / r2;
        f[3] = y[1] - 2.0 * y[2] - amu * y[1] / r1 - mu * y[1] / r2;
    }
}

/// `y0' = cos(t) y0` and `y1' = -y1^2`: closed form `exp(sin t)` and `1 / (1 + t)` for
/// `y(0) = (1, 1)`; non-autonomous and non-linear.
pub struct ClosedForm;

impl ClosedForm {
    pub fn exact(t: f64) -> [f64; 2] {
        [t.sin().exp(), 1.0 / (1.0 + t)]
    }
}

impl OdeSystem for ClosedForm {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = t.cos() * y[0];
        f[1] = -y[1] * y[1];
    }
}

/// Harmonic oscillator `x'' = -omega^2 x`.
pub struct Oscillator {
    pub omega: f64,
}

impl Oscillator {
    /// Exact state for `x(0) = 1, x'(0) = 0`.
    pub fn exact(&self, t: f64) -> [f64; 2] {
        let w = self.omega;
        [(w * t).cos(), -w * (w * t).sin()]
    }
}

impl OdeSystem for Oscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = y[1];
        f[1] = -self.omega * self.omega * y[0];
    }
}

/// A ball falling under gravity; event 0 is `height` falling through zero.
pub struct Ball {
    pub gravity: f64,
}

impl OdeSystem for Ball {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = y[1];
        f[1] = -self.gravity;
    }
    fn event_count(&self) -> usize {
        1
    }
    fn events(&self, _t: f64, y: &[f64], g: &mut [f64]) {
        g[0] = y[0];
    }
    fn event_direction(&self, _index: usize) -> Direction {
        Direction::Falling
    }
}
