//! Linear analysis of a train: assembled mass, damping and stiffness matrices for a chosen
//! contact state of every mesh, the modes of the generalised symmetric eigenproblem and a
//! Campbell table of mesh orders against the natural frequencies.

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};

use super::model::GearTrain;
use crate::error::{Error, Result};
use crate::geometry::Flank;
use crate::numerics::diagonal_mass_modes;
use crate::pair::{Linearization, PinionDrive};

/// The train linearised about one contact state per mesh: `M q'' + C q' + K q = 0` on the
/// perturbation of `q = [theta_r for every rotor, X_l, Y_l for every laterally free
/// body]` (rotors in their forward senses, in the order of their first body; lateral
/// bodies in body order, all `X` first).
#[derive(Debug, Clone, PartialEq)]
pub struct LinearizedTrain {
    /// Mass matrix (diagonal) [kg m^2, kg].
    pub mass: DMatrix<f64>,
    /// Stiffness matrix: shaft segments, bearings and `k_t G^T G` of every closed flank.
    pub stiffness: DMatrix<f64>,
    /// Damping matrix: shaft segments, viscous drag, bearings and `c_t G^T G`.
    pub damping: DMatrix<f64>,
    /// Indices into `q` of the free coordinates (the prescribed drive's rotor is not).
    pub free: Vec<usize>,
    /// For each rotor coordinate, the bodies on it.
    pub rotor_bodies: Vec<Vec<usize>>,
}

/// One mode of a [`LinearizedTrain`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct TrainMode {
    /// Natural frequency \[Hz\]; 0 for a rigid-body mode.
    pub frequency: f64,
    /// Undamped angular frequency \[rad/s\].
    pub angular_frequency: f64,
    /// Modal damping ratio `phi^T C phi / (2 omega)`; `None` for a rigid-body mode.
    pub damping_ratio: Option<f64>,
    /// Mass-normalised shape on `q` (0 on constrained coordinates), signed so that its
    /// largest mass-weighted component is positive.
    pub shape: DVector<f64>,
}

/// The modes of a train, by increasing frequency.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct TrainModes {
    /// The modes.
    pub modes: Vec<TrainMode>,
}

impl TrainModes {
    /// Natural frequencies \[Hz\], ascending.
    pub fn frequencies(&self) -> Vec<f64> {
        self.modes.iter().map(|m| m.frequency).collect()
    }
}

impl LinearizedTrain {
    /// Natural frequencies, damping ratios and mass-normalised shapes of the free
    /// coordinates: `K phi = omega^2 M phi` solved as the symmetric `M^(-1/2) K M^(-1/2)`
    /// (`M` is diagonal and positive).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `stiffness` if the eigensolver does not converge.
    pub fn modes(&self) -> Result<TrainModes> {
        let modes = diagonal_mass_modes(
            self.mass.nrows(),
            &self.free,
            |i| self.mass[(i, i)],
            |i, j| self.stiffness[(i, j)],
            self.stiffness.amax(),
        )?
        .into_iter()
        .map(|(omega, shape)| {
            let modal = (shape.transpose() * &self.damping * &shape)[(0, 0)];
            TrainMode {
                frequency: omega / (2.0 * PI),
                angular_frequency: omega,
                damping_ratio: (omega > 0.0).then(|| modal / (2.0 * omega)),
                shape,
            }
        })
        .collect();
        Ok(TrainModes { modes })
    }
}

impl GearTrain {
    /// Size of the linearisation's coordinate vector `q`.
    fn q_len(&self) -> usize {
        self.rotors.len() + 2 * self.lateral.len()
    }

    /// Assembles `M`, `C` and `K` about the contact state of every mesh, `at[i]` for mesh `i`
    /// (the pair's [`Linearization`]: contact state, penetration, mesh stiffness or the
    /// stiffness angle, which is the mesh's own pinion angle, phase included; its
    /// `pinion_fixed` and `rigid_bearings` settings are ignored). With `rigid_bearings`
    /// the lateral coordinates are constrained. The prescribed drive's rotor is
    /// constrained, a torque-driven one free.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `at` if its length is not the number of meshes,
    /// and the errors of [`GearPair::linearize`](crate::GearPair::linearize) per mesh.
    ///
    /// # Examples
    /// ```
    /// use geardyn::train::{Body, GearTrain, Mesh};
    /// use geardyn::pair::Linearization;
    /// use geardyn::{Flank, PrescribedMotion};
    /// let train = GearTrain::builder()
    ///     .body(Body::new("p", 1.0e-4))
    ///     .body(Body::new("g", 2.3e-3))
    ///     .mesh(Mesh::new("p", "g"))
    ///     .drive("p", PrescribedMotion::paper())
    ///     .build()?;
    /// let lin = train.linearize(&[Linearization::closed(Flank::Drive)], false)?;
    /// let modes = lin.modes()?;
    /// assert_eq!(modes.modes.len(), 1); // the gear's rotation against the fixed pinion
    /// # Ok::<(), geardyn::Error>(())
    /// ```
    pub fn linearize(&self, at: &[Linearization], rigid_bearings: bool) -> Result<LinearizedTrain> {
        if at.len() != self.meshes.len() {
            return Err(Error::invalid(
                "at",
                at.len(),
                format!("one linearisation per mesh: {} expected", self.meshes.len()),
            ));
        }
        let (nr, nl) = (self.rotors.len(), self.lateral.len());
        let nq = self.q_len();
        let mut mass = DMatrix::zeros(nq, nq);
        let mut stiffness = DMatrix::zeros(nq, nq);
        let mut damping = DMatrix::zeros(nq, nq);
        for (r, rotor) in self.rotors.iter().enumerate() {
            mass[(r, r)] = rotor.inertia;
            damping[(r, r)] = rotor.viscous_drag;
        }
        for (l, b) in self.lateral.iter().enumerate() {
            for d in 0..2 {
                let j = nr + d * nl + l;
                mass[(j, j)] = b.mass;
                stiffness[(j, j)] = b.stiffness[d];
                damping[(j, j)] = b.damping[d];
            }
        }
        for tw in &self.twists {
            let [a, b] = tw.rotors;
            for (m, v) in [(&mut stiffness, tw.stiffness), (&mut damping, tw.damping)] {
                m[(a, a)] += v;
                m[(b, b)] += v;
                m[(a, b)] -= v;
                m[(b, a)] -= v;
            }
        }
        for (i, lin) in at.iter().enumerate() {
            let mesh = &self.meshes[i];
            let local = mesh.pair.linearize(lin)?;
            for flank in Flank::BOTH {
                if !lin.contact_state().engages(flank) {
                    continue;
                }
                let g = self.global_gradient(i, flank);
                let outer = &g * g.transpose();
                stiffness += &outer * local.tangent_stiffness(flank);
                damping += &outer * local.tangent_damping(flank);
            }
        }
        let fixed_root = matches!(self.drive, PinionDrive::Prescribed(_));
        let free = (0..nq)
            .filter(|&j| !(fixed_root && j == self.root))
            .filter(|&j| !(rigid_bearings && j >= nr))
            .collect();
        Ok(LinearizedTrain {
            mass,
            stiffness,
            damping,
            free,
            rotor_bodies: self.rotors.iter().map(|r| r.bodies.clone()).collect(),
        })
    }

    /// The gap gradient of `flank` of mesh `i` on the linearisation's `q`.
    fn global_gradient(&self, i: usize, flank: Flank) -> DVector<f64> {
        let m = &self.meshes[i];
        let (nr, nl) = (self.rotors.len(), self.lateral.len());
        let g = m.pair.geometry.gap_gradient(flank);
        let mut out = DVector::zeros(self.q_len());
        out[m.rotors[0]] += g[0];
        out[m.rotors[1]] += g[1];
        for role in 0..2 {
            if let Some(l) = m.lateral[role] {
                let (gx, gy) = m.to_global(g[2 + role], g[4 + role]);
                out[nr + l] += gx;
                out[nr + nl + l] += gy;
            }
        }
        out
    }

    /// The modes about `at` (see [`GearTrain::linearize`]).
    ///
    /// # Errors
    /// As [`GearTrain::linearize`] and [`LinearizedTrain::modes`].
    pub fn modes(&self, at: &[Linearization], rigid_bearings: bool) -> Result<TrainModes> {
        self.linearize(at, rigid_bearings)?.modes()
    }
}

/// A Campbell diagram as a table: every mesh's frequency orders over a drive-speed grid,
/// the train's natural frequencies, and the drive speeds at which an order meets a mode.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct CampbellTable {
    /// Drive speeds \[rad/s\].
    pub speeds: Vec<f64>,
    /// `orders[m][k - 1][s]`: order `k` of mesh `m`'s mesh frequency at speed `s` \[Hz\].
    pub orders: Vec<Vec<Vec<f64>>>,
    /// The non-zero natural frequencies \[Hz\], ascending.
    pub natural: Vec<f64>,
    /// Every crossing of an order with a natural frequency inside the speed range.
    pub crossings: Vec<CampbellCrossing>,
}

/// Where order `order` of mesh `mesh`'s frequency equals natural frequency `mode`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct CampbellCrossing {
    /// Mesh index.
    pub mesh: usize,
    /// Harmonic order (1 = the mesh frequency).
    pub order: usize,
    /// Index into [`CampbellTable::natural`].
    pub mode: usize,
    /// Drive speed of the crossing \[rad/s\].
    pub speed: f64,
    /// The frequency \[Hz\].
    pub frequency: f64,
}

/// The Campbell table of `train` with its `modes` (their non-zero frequencies) for the
/// drive `speeds` \[rad/s\] and mesh orders `1..=max_order`; mesh `m`'s frequency is
/// `z_p ratio_p Omega / (2 pi)` ([`GearTrain::mesh_frequency_per_drive_speed`]).
///
/// # Errors
/// [`Error::InvalidParameter`] naming `speeds` if it is empty or holds a value that is not
/// finite and positive, or `max_order` if it is 0.
pub fn campbell(
    train: &GearTrain,
    modes: &TrainModes,
    speeds: &[f64],
    max_order: usize,
) -> Result<CampbellTable> {
    if speeds.is_empty() || speeds.iter().any(|s| !(*s > 0.0 && s.is_finite())) {
        return Err(Error::invalid(
            "speeds",
            speeds.len(),
            "need at least one finite, positive drive speed [rad/s]",
        ));
    }
    if max_order == 0 {
        return Err(Error::invalid("max_order", 0usize, "must be at least 1"));
    }
    let natural: Vec<f64> = modes
        .frequencies()
        .into_iter()
        .filter(|f| *f > 0.0)
        .collect();
    let (lo, hi) = speeds
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(a, b), &s| (a.min(s), b.max(s)));
    let mut orders = Vec::new();
    let mut crossings = Vec::new();
    for m in 0..train.mesh_count() {
        let per = train.mesh_frequency_per_drive_speed(m);
        orders.push(
            (1..=max_order)
                .map(|k| speeds.iter().map(|s| k as f64 * per * s).collect())
                .collect(),
        );
        for k in 1..=max_order {
            for (j, &f) in natural.iter().enumerate() {
                let speed = f / (k as f64 * per);
                if speed >= lo && speed <= hi {
                    crossings.push(CampbellCrossing {
                        mesh: m,
                        order: k,
                        mode: j,
                        speed,
                        frequency: f,
                    });
                }
            }
        }
    }
    crossings.sort_by(|a, b| a.speed.total_cmp(&b.speed));
    Ok(CampbellTable {
        speeds: speeds.to_vec(),
        orders,
        natural,
        crossings,
    })
}
