//! Quasi-static loaded transmission error over one mesh cycle.

use crate::error::{Error, Result};
use crate::geometry::Flank;
use crate::stiffness::{
    PotentialEnergyStiffness, StaticTransmissionError, TabulatedStiffness, TipRelief,
    pair_separation,
};

/// One point of a quasi-static loaded transmission error curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadedTe {
    /// Flank phase angle `theta_f` \[rad\].
    pub angle: f64,
    /// Loaded transmission error: the approach `delta` along the line of action \[m\].
    pub te: f64,
    /// Tangent mesh stiffness `dF / d delta` there: the sum over the loaded pairs [N/m].
    pub stiffness: f64,
    /// Number of tooth pairs carrying load.
    pub loaded_pairs: usize,
}

/// The quasi-static loaded transmission error over one mesh cycle of `flank`, at `points`
/// phase angles `theta_f = i theta_m / points`, under the pinion torque `torque` \[N m\]
/// (normal force `F = T / R_pb`), for the PE mesh `model` with the tip reliefs `[pinion,
/// gear]`.
///
/// At each angle the pairs in contact have stiffnesses `k_i` and unloaded separations `e_i`
/// (from the reliefs); the approach `delta` solves `sum k_i max(delta - e_i, 0) = F`. Without
/// relief it is `F / k(theta)`. Both flanks have the same curve over their own phase angle
/// (the teeth are symmetric); `flank` is kept in the result's meaning only.
///
/// # Errors
///
/// [`Error::InvalidParameter`] named `torque` when not positive and finite, `points` when
/// zero; `relief_extent` when a relief is longer than the active profile.
///
/// # Examples
///
/// ```
/// use geardyn::analysis::loaded_transmission_error;
/// use geardyn::{Flank, GearBlank, GearGeometry, Material, PotentialEnergyStiffness};
///
/// let g = GearGeometry::table1();
/// let blank = GearBlank::new(0.020, 0.016)?;
/// let pe = PotentialEnergyStiffness::new(&g, [blank; 2], [Material::steel(); 2])?;
/// let te = loaded_transmission_error(&pe, [None, None], Flank::Drive, 10.0, 50)?;
/// let f = 10.0 / g.pinion_base_radius();
/// assert!((te[10].te * pe.mesh_exact(te[10].angle) / f - 1.0).abs() < 1e-12);
/// # Ok::<(), geardyn::Error>(())
/// ```
pub fn loaded_transmission_error(
    model: &PotentialEnergyStiffness,
    reliefs: [Option<&TipRelief>; 2],
    flank: Flank,
    torque: f64,
    points: usize,
) -> Result<Vec<LoadedTe>> {
    let _ = flank;
    if !(torque > 0.0 && torque.is_finite()) {
        return Err(Error::invalid(
            "torque",
            torque,
            "expected a positive, finite torque [N m]",
        ));
    }
    if points == 0 {
        return Err(Error::invalid("points", 0.0, "expected at least one point"));
    }
    let g = crate::stiffness::MeshStiffness::geometry(model).expect("the PE model has a geometry");
    for r in reliefs.iter().flatten() {
        r.check_fits(g)?;
    }
    let force = torque / g.pinion_base_radius();
    let tm = g.mesh_angle();
    Ok((0..points)
        .map(|i| {
            let angle = tm * i as f64 / points as f64;
            let pairs = g.contact_pairs(angle);
            let mut kv: Vec<(f64, f64)> = pairs
                .positions()
                .iter()
                .map(|&s| (model.single_pair(s), pair_separation(g, reliefs, s)))
                .collect();
            kv.sort_by(|a, b| a.1.total_cmp(&b.1));
            // engage the pairs from the least separated; drop the last while it stays open
            let mut n = kv.len();
            loop {
                let (k, ke) = kv[..n]
                    .iter()
                    .fold((0.0, 0.0), |(k, ke), p| (k + p.0, ke + p.0 * p.1));
                let delta = (force + ke) / k;
                if n == 1 || delta > kv[n - 1].1 {
                    return LoadedTe {
                        angle,
                        te: delta,
                        stiffness: k,
                        loaded_pairs: n,
                    };
                }
                n -= 1;
            }
        })
        .collect())
}

/// The mesh of a tip-relieved PE pair linearised at a nominal pinion torque, for the
/// dynamic model: the tangent stiffness `K_t(theta)` of the loaded pairs as a
/// [`TabulatedStiffness`] and the excitation `e(theta) = delta(theta) - F / K_t(theta)`
/// as a [`StaticTransmissionError`], both over `points + 1` angles of one mesh cycle, so
/// that `K_t (delta - e) = F` at the nominal load. Without relief `e = 0` and `K_t` is the
/// PE curve.
///
/// # Errors
///
/// As [`loaded_transmission_error`]; the tables' errors.
pub fn relieved_mesh(
    model: &PotentialEnergyStiffness,
    reliefs: [Option<&TipRelief>; 2],
    torque: f64,
    points: usize,
) -> Result<(TabulatedStiffness, StaticTransmissionError)> {
    let mut te = loaded_transmission_error(model, reliefs, Flank::Drive, torque, points)?;
    let g = crate::stiffness::MeshStiffness::geometry(model).expect("the PE model has a geometry");
    let mut last = te[0];
    last.angle = g.mesh_angle();
    te.push(last);
    let force = torque / g.pinion_base_radius();
    let angles: Vec<f64> = te.iter().map(|p| p.angle).collect();
    let k: Vec<f64> = te.iter().map(|p| p.stiffness).collect();
    let e: Vec<f64> = te.iter().map(|p| p.te - force / p.stiffness).collect();
    Ok((
        TabulatedStiffness::new(g, angles.clone(), k)?,
        StaticTransmissionError::from_table(g, angles, e)?,
    ))
}
