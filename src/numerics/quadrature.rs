//! Composite Gauss-Legendre quadrature for the smooth integrals of the tooth models.

use std::f64::consts::PI;

/// Nodes and weights of the `n`-point Gauss-Legendre rule on `[-1, 1]` (Newton's method on
/// the Legendre polynomial from the Chebyshev guesses; accurate to a few ulps for the
/// small `n` used here).
pub(crate) fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut nodes = vec![0.0; n];
    let mut weights = vec![0.0; n];
    let nf = n as f64;
    for i in 0..n {
        let mut x = (PI * (i as f64 + 0.75) / (nf + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let kf = k as f64;
                let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
                p0 = p1;
                p1 = p2;
            }
            dp = nf * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        nodes[i] = x;
        weights[i] = 2.0 / ((1.0 - x * x) * dp * dp);
    }
    (nodes, weights)
}

/// A composite Gauss-Legendre rule: `panels` equal panels of the `n`-point rule.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Quadrature {
    nodes: Vec<f64>,
    weights: Vec<f64>,
    panels: usize,
}

impl Quadrature {
    /// The composite rule with `panels` panels of `n` points.
    pub(crate) fn new(n: usize, panels: usize) -> Self {
        let (nodes, weights) = gauss_legendre(n);
        Quadrature {
            nodes,
            weights,
            panels: panels.max(1),
        }
    }

    /// `int_a^b f(x) dx` (with the sign of `b - a`).
    pub(crate) fn integrate(&self, a: f64, b: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
        let h = (b - a) / self.panels as f64;
        let mut sum = 0.0;
        for p in 0..self.panels {
            let mid = a + (p as f64 + 0.5) * h;
            for (x, w) in self.nodes.iter().zip(&self.weights) {
                sum += w * f(mid + 0.5 * h * x);
            }
        }
        0.5 * h * sum
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_polynomials_exactly_and_smooth_functions_closely() {
        let q = Quadrature::new(8, 1);
        // degree 15 is exact for 8 points
        let exact = (2f64.powi(16) - 1.0) / 16.0;
        assert!((q.integrate(1.0, 2.0, |x| x.powi(15)) - exact).abs() < 1e-10 * exact);
        let q = Quadrature::new(16, 4);
        assert!((q.integrate(0.0, PI, f64::sin) - 2.0).abs() < 1e-14);
        assert!((q.integrate(PI, 0.0, f64::sin) + 2.0).abs() < 1e-14);
    }
}
