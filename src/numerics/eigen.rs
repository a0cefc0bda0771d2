//! The undamped modes of `K phi = omega^2 M phi` for a diagonal, positive `M`, as the
//! linearised pair and the gear train need them.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use crate::error::{Error, Result};

/// Eigenvalues of `M^(-1/2) K M^(-1/2)` below this fraction of the largest are rigid-body
/// modes, reported with frequency 0: the eigensolver resolves an eigenvalue only to about
/// `1e-15` of the largest, so a smaller one is round-off (frequencies below `1e-6` of the
/// highest).
const RIGID_BODY_TOLERANCE: f64 = 1e-12;

/// Iteration limit of the symmetric eigensolver.
pub(crate) const EIGEN_ITERATIONS: usize = 10_000;

/// The modes of the coordinates `free` of a system of `dim` coordinates, ascending in
/// frequency: each angular frequency (0 for a rigid-body mode) and its mass-normalised shape
/// over all `dim` coordinates (zero off `free`), signed so that its largest component is
/// positive. `mass(i)` is the diagonal of `M`, `stiffness(i, j)` an entry of `K`; solved as
/// the symmetric `M^(-1/2) K M^(-1/2)`.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `stiffness` (with `largest_stiffness`) if the
/// eigensolver does not converge.
pub(crate) fn diagonal_mass_modes(
    dim: usize,
    free: &[usize],
    mass: impl Fn(usize) -> f64,
    stiffness: impl Fn(usize, usize) -> f64,
    largest_stiffness: f64,
) -> Result<Vec<(f64, DVector<f64>)>> {
    let n = free.len();
    let root: Vec<f64> = free.iter().map(|&i| mass(i).sqrt()).collect();
    let a = DMatrix::from_fn(n, n, |r, c| {
        stiffness(free[r], free[c]) / (root[r] * root[c])
    });
    let eigen = SymmetricEigen::try_new(a, f64::EPSILON, EIGEN_ITERATIONS).ok_or_else(|| {
        Error::invalid(
            "stiffness",
            largest_stiffness,
            format!("the symmetric eigensolver did not converge in {EIGEN_ITERATIONS} iterations"),
        )
    })?;
    let largest = eigen.eigenvalues.iter().fold(0.0_f64, |m, &l| m.max(l));
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| eigen.eigenvalues[i].total_cmp(&eigen.eigenvalues[j]));
    Ok(order
        .into_iter()
        .map(|i| {
            let lambda = eigen.eigenvalues[i];
            let omega = if lambda > RIGID_BODY_TOLERANCE * largest {
                lambda.sqrt()
            } else {
                0.0
            };
            let psi = eigen.eigenvectors.column(i);
            let lead = psi
                .iter()
                .fold(0.0_f64, |m, &p| if p.abs() > m.abs() { p } else { m });
            let sign = if lead < 0.0 { -1.0 } else { 1.0 };
            let mut shape = DVector::zeros(dim);
            for (r, &j) in free.iter().enumerate() {
                shape[j] = sign * psi[r] / root[r];
            }
            (omega, shape)
        })
        .collect())
}
