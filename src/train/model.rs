//! `GearTrain`: the assembled model, its coordinates and the kinematics shared by the
//! right-hand side, the events and the output.

use std::cell::RefCell;
use std::fmt;

use super::rhs::{Kernel, SIZED_LATERAL, Step};
use super::spec::Body;
use crate::contact::ContactLaw;
use crate::geometry::Flank;
use crate::pair::{GearPair, PairEvent, PinionDrive};
use crate::stiffness::MeshStiffness;

/// A rotor: the bodies that turn as one (joined by rigid shaft segments).
#[derive(Debug, Clone)]
pub(crate) struct Rotor {
    pub(crate) bodies: Vec<usize>,
    pub(crate) inertia: f64,
    pub(crate) inv_inertia: f64,
    pub(crate) drag_torque: f64,
    pub(crate) viscous_drag: f64,
    /// Forward rotation sense in the global frame: +1 counter-clockwise, -1 clockwise.
    pub(crate) sense: f64,
    /// Rigid kinematic speed ratio to the drive rotor, `omega_r / omega_root` (positive).
    pub(crate) ratio: f64,
}

/// One mesh as the train uses it.
#[derive(Debug, Clone)]
pub(crate) struct MeshData {
    pub(crate) name: String,
    /// The mesh's models (its inertias, bearings, loads and drive are unused).
    pub(crate) pair: GearPair,
    /// Pinion and gear body.
    pub(crate) bodies: [usize; 2],
    /// Pinion and gear rotor.
    pub(crate) rotors: [usize; 2],
    /// Index of pinion and gear among the laterally free bodies.
    pub(crate) lateral: [Option<usize>; 2],
    pub(crate) rpb: f64,
    pub(crate) rgb: f64,
    pub(crate) inv_rgb: f64,
    pub(crate) inv_rpb: f64,
    /// The mesh frame's unit vectors `e_x`, `e_y` in the global frame.
    pub(crate) frame: [[f64; 2]; 2],
    /// Each flank's gap gradient in the global lateral coordinates `[X_p, X_g, Y_p, Y_g]`
    /// (the pair's lateral gradient through the frame).
    pub(crate) gap_gradient: [[f64; 4]; 2],
    /// Centre-line angle in the global frame \[rad\].
    pub(crate) centre_line_angle: f64,
    /// Meshing phase at t = 0, a fraction of the mesh cycle in `[0, 1)`.
    pub(crate) phase: f64,
    /// `phase * theta_m` \[rad\] of pinion angle.
    pub(crate) phase_angle: f64,
    /// The pinion rotor's kinematic ratio to the drive: the stiffness angle is
    /// `angle_ratio * theta_drive + phase_angle`.
    pub(crate) angle_ratio: f64,
    /// Position index of the mesh's relative coordinate `z` if it is a tree edge.
    pub(crate) tree: Option<usize>,
    /// Each flank's gap gradient in the global `X` (`[f][0]`) and `Y` (`[f][1]`) of every
    /// laterally free body of a train with at most [`SIZED_LATERAL`] of them, zero for the
    /// bodies the mesh does not touch (the sized right-hand side reads it).
    pub(crate) dense_gradient: [[[f64; SIZED_LATERAL]; 2]; 2],
}

impl MeshData {
    /// The global vector `(u, w)` in the mesh frame.
    #[inline(always)]
    pub(crate) fn to_mesh_frame(&self, u: f64, w: f64) -> (f64, f64) {
        let [ex, ey] = self.frame;
        (ex[0] * u + ex[1] * w, ey[0] * u + ey[1] * w)
    }

    /// The mesh-frame vector `(a, c)` in the global frame.
    #[inline(always)]
    pub(crate) fn to_global(&self, a: f64, c: f64) -> (f64, f64) {
        let [ex, ey] = self.frame;
        (a * ex[0] + c * ey[0], a * ex[1] + c * ey[1])
    }
}

/// A torsional shaft segment between two rotors.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Twist {
    pub(crate) rotors: [usize; 2],
    pub(crate) bodies: [usize; 2],
    pub(crate) stiffness: f64,
    pub(crate) damping: f64,
    pub(crate) tree: Option<usize>,
}

/// A laterally free body.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LateralBody {
    pub(crate) mass: f64,
    pub(crate) inv_mass: f64,
    pub(crate) stiffness: [f64; 2],
    pub(crate) damping: [f64; 2],
}

/// A tree edge of the rotor graph: it owns one relative coordinate.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Edge {
    /// Mesh `mesh`; `child_is_gear` if the child rotor carries the mesh's gear.
    Mesh { mesh: usize, child_is_gear: bool },
    /// Torsional segment `twist` (oriented parent -> child).
    Twist { twist: usize },
}

/// A tree edge with the rotors it joins.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TreeEdge {
    pub(crate) edge: Edge,
    pub(crate) parent: usize,
    pub(crate) child: usize,
}

/// What one of the train's event functions marks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub struct TrainEvent {
    /// Index of the mesh.
    pub mesh: usize,
    /// What it marks on that mesh, as for a [`GearPair`] (see [`PairEvent`]).
    pub event: PairEvent,
}

/// A train of rotating bodies on shafts, coupled by external spur meshes.
///
/// Build one with [`GearTrain::builder`]. The model, its frames and sign conventions are
/// in `docs/theory.md` section 11; in short:
///
/// - every body turns about a fixed axis; bodies joined by rigid shaft segments form one
///   *rotor*; each rotor's angle is counted positive in its *forward* sense, which is
///   counter-clockwise in the global frame for the drive's rotor and flips across every
///   external mesh (a mesh graph with an odd loop is rejected);
/// - the integrated state holds, besides the drive's angle when it is torque-driven, one
///   *relative* coordinate per edge of a spanning tree of the rotor graph rooted at the
///   drive: a mesh's `z = R_gb theta_g - R_pb theta_p` \[m\] (the pair's) or a torsional
///   segment's twist \[rad\]; then the global `X` of every laterally free body, then their
///   global `Y`; the rates follow in the same order;
/// - each mesh is a [`GearPair`] mesh in its own frame (y along its drive line of action):
///   the pair's gaps, contact law, stiffness and friction code act on the bodies' angles and
///   on their lateral displacements projected on that frame.
///
/// # When to use which
///
/// A train of two gears and one mesh with the pair's parameters and the centre line at the
/// pressure angle is the pair: the same state, the same right-hand side to the last bit in
/// the cases tested (`tests/train/reduction.rs`). Use [`GearPair`] for one pair (it has the
/// pair's rattle threshold, Poincaré sections and sweeps), `GearTrain` as soon as a second
/// mesh or a shaft stiffness matters.
#[derive(Clone)]
pub struct GearTrain {
    pub(crate) bodies: Vec<Body>,
    pub(crate) body_rotor: Vec<usize>,
    pub(crate) body_lateral: Vec<Option<usize>>,
    pub(crate) rotors: Vec<Rotor>,
    pub(crate) meshes: Vec<MeshData>,
    pub(crate) twists: Vec<Twist>,
    pub(crate) lateral: Vec<LateralBody>,
    pub(crate) edges: Vec<TreeEdge>,
    /// The tree edges' constants for the right-hand side, in the order of `edges`.
    pub(crate) steps: Vec<Step>,
    pub(crate) root: usize,
    pub(crate) drive_body: usize,
    pub(crate) drive: PinionDrive,
    pub(crate) event_map: Vec<TrainEvent>,
    pub(crate) positions: usize,
    /// Whether a mesh or a shaft segment closes a loop (then the rotors' deviations from
    /// the rigid kinematics are computed as well).
    pub(crate) has_loops: bool,
    /// The right-hand side chosen for the train's size and shape.
    pub(crate) kernel: Kernel,
}

impl fmt::Debug for GearTrain {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("GearTrain")
            .field("bodies", &self.bodies)
            .field("meshes", &self.mesh_names())
            .field("rotors", &self.rotors.len())
            .field("drive_body", &self.bodies[self.drive_body].name)
            .field("drive", &self.drive)
            .field("kernel", &self.kernel.kind)
            .finish()
    }
}

/// Angles and speeds of every rotor at one instant, absolute and as deviations from the
/// rigid kinematics, and the accumulated loads.
#[derive(Debug, Clone, Default)]
pub(crate) struct Scratch {
    pub(crate) theta: Vec<f64>,
    pub(crate) omega: Vec<f64>,
    pub(crate) eps: Vec<f64>,
    pub(crate) eps_rate: Vec<f64>,
    pub(crate) torque: Vec<f64>,
    pub(crate) alpha: Vec<f64>,
    /// `[F_X, F_Y]` of every laterally free body.
    pub(crate) force: Vec<[f64; 2]>,
}

impl Scratch {
    fn fit(&mut self, rotors: usize, lateral: usize) {
        if self.theta.len() != rotors {
            for v in [
                &mut self.theta,
                &mut self.omega,
                &mut self.eps,
                &mut self.eps_rate,
                &mut self.torque,
                &mut self.alpha,
            ] {
                v.resize(rotors, 0.0);
            }
        }
        if self.force.len() != lateral {
            self.force.resize(lateral, [0.0; 2]);
        }
    }
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

/// One mesh's kinematic state: gaps, gap rates, the local velocities and the stiffness
/// angle.
#[derive(Debug, Clone, Copy)]
pub(crate) struct MeshKinematics {
    pub(crate) gap: [f64; 2],
    pub(crate) rate: [f64; 2],
    /// `[omega_p, omega_g, xdot_p, xdot_g, ydot_p, ydot_g]` in the mesh frame.
    pub(crate) qdot: [f64; 6],
    /// `[x_p, x_g, y_p, y_g]` in the mesh frame \[m\].
    pub(crate) lateral: [f64; 4],
    /// The angle the stiffness and friction are evaluated at \[rad\].
    pub(crate) angle: f64,
}

impl GearTrain {
    /// Runs `f` with this thread's scratch space sized for the train (allocates only
    /// the first time a thread sees a train of a new size).
    pub(crate) fn with_scratch<R>(&self, f: impl FnOnce(&mut Scratch) -> R) -> R {
        SCRATCH.with(|s| match s.try_borrow_mut() {
            Ok(mut s) => {
                s.fit(self.rotors.len(), self.lateral.len());
                f(&mut s)
            }
            Err(_) => {
                let mut s = Scratch::default();
                s.fit(self.rotors.len(), self.lateral.len());
                f(&mut s)
            }
        })
    }

    /// Number of position components of the state (the rates follow).
    pub fn positions(&self) -> usize {
        self.positions
    }

    /// The drive rotor's angle, speed and acceleration (0 under a torque) at `(t, y)`.
    #[inline(always)]
    pub(crate) fn root_kinematics(&self, t: f64, y: &[f64]) -> (f64, f64, f64) {
        match &self.drive {
            PinionDrive::Prescribed(m) => m.kinematics(t),
            PinionDrive::Torque(_) => {
                let n = self.positions;
                (y[n - 1], y[2 * n - 1], 0.0)
            }
        }
    }

    /// Fills the rotors' angles, speeds and deviations from the rigid kinematics.
    #[inline]
    pub(crate) fn rotor_kinematics(&self, t: f64, y: &[f64], s: &mut Scratch) -> f64 {
        let n = self.positions;
        let (theta0, omega0, alpha0) = self.root_kinematics(t, y);
        let r = self.root;
        s.theta[r] = theta0;
        s.omega[r] = omega0;
        s.eps[r] = 0.0;
        s.eps_rate[r] = 0.0;
        for (i, e) in self.edges.iter().enumerate() {
            let (q, v) = (y[i], y[n + i]);
            let (a, c) = (e.parent, e.child);
            match e.edge {
                Edge::Mesh {
                    mesh,
                    child_is_gear,
                } => {
                    let m = &self.meshes[mesh];
                    if child_is_gear {
                        s.theta[c] = (q + m.rpb * s.theta[a]) * m.inv_rgb;
                        s.omega[c] = (v + m.rpb * s.omega[a]) * m.inv_rgb;
                        if self.has_loops {
                            s.eps[c] = (q + m.rpb * s.eps[a]) * m.inv_rgb;
                            s.eps_rate[c] = (v + m.rpb * s.eps_rate[a]) * m.inv_rgb;
                        }
                    } else {
                        s.theta[c] = (m.rgb * s.theta[a] - q) * m.inv_rpb;
                        s.omega[c] = (m.rgb * s.omega[a] - v) * m.inv_rpb;
                        if self.has_loops {
                            s.eps[c] = (m.rgb * s.eps[a] - q) * m.inv_rpb;
                            s.eps_rate[c] = (m.rgb * s.eps_rate[a] - v) * m.inv_rpb;
                        }
                    }
                }
                Edge::Twist { .. } => {
                    s.theta[c] = s.theta[a] + q;
                    s.omega[c] = s.omega[a] + v;
                    if self.has_loops {
                        s.eps[c] = s.eps[a] + q;
                        s.eps_rate[c] = s.eps_rate[a] + v;
                    }
                }
            }
        }
        alpha0
    }

    /// Gaps, rates, local velocities and the stiffness angle of mesh `i`.
    #[inline]
    pub(crate) fn mesh_kinematics(&self, i: usize, y: &[f64], s: &Scratch) -> MeshKinematics {
        let m = &self.meshes[i];
        let n = self.positions;
        let (ne, nl) = (self.edges.len(), self.lateral.len());
        let mut lat = [0.0; 4];
        let mut lat_v = [0.0; 4];
        for role in 0..2 {
            if let Some(l) = m.lateral[role] {
                let (px, py) = (y[ne + l], y[ne + nl + l]);
                let (vx, vy) = (y[n + ne + l], y[n + ne + nl + l]);
                (lat[role], lat[2 + role]) = m.to_mesh_frame(px, py);
                (lat_v[role], lat_v[2 + role]) = m.to_mesh_frame(vx, vy);
            }
        }
        let [rp, rg] = m.rotors;
        let (z, zdot) = match m.tree {
            Some(k) => (y[k], y[n + k]),
            None => (
                m.rgb * s.eps[rg] - m.rpb * s.eps[rp],
                m.rgb * s.eps_rate[rg] - m.rpb * s.eps_rate[rp],
            ),
        };
        let mut gap = [0.0; 2];
        let mut rate = [0.0; 2];
        for f in 0..2 {
            let g = &m.pair.gradient[f];
            gap[f] = -z + g[2] * lat[0] + g[3] * lat[1] + g[4] * lat[2] + g[5] * lat[3];
            rate[f] = -zdot + g[2] * lat_v[0] + g[3] * lat_v[1] + g[4] * lat_v[2] + g[5] * lat_v[3];
        }
        let root = s.theta[self.root];
        MeshKinematics {
            gap,
            rate,
            qdot: [
                s.omega[rp],
                s.omega[rg],
                lat_v[0],
                lat_v[1],
                lat_v[2],
                lat_v[3],
            ],
            lateral: lat,
            angle: m.angle_ratio * root + m.phase_angle,
        }
    }

    /// Adds mesh `i`'s contact and friction into the rotor torques and lateral forces;
    /// returns the normal forces and, if `want_stiffness`, both flanks' stiffness.
    #[inline]
    pub(crate) fn mesh_load(
        &self,
        i: usize,
        k: &MeshKinematics,
        want_stiffness: bool,
        s: &mut Scratch,
    ) -> ([f64; 2], [f64; 2]) {
        let m = &self.meshes[i];
        let mut f = [0.0; 6];
        let out = m
            .pair
            .mesh_into(k.angle, k.gap, k.rate, &k.qdot, want_stiffness, &mut f);
        s.torque[m.rotors[0]] += f[0];
        s.torque[m.rotors[1]] += f[1];
        for role in 0..2 {
            if let Some(l) = m.lateral[role] {
                let (fx, fy) = m.to_global(f[2 + role], f[4 + role]);
                s.force[l][0] += fx;
                s.force[l][1] += fy;
            }
        }
        out
    }

    /// Shaft twists, drag and bearings added into the scratch loads (after the meshes).
    #[inline]
    pub(crate) fn support_loads(&self, y: &[f64], s: &mut Scratch) {
        let n = self.positions;
        let (ne, nl) = (self.edges.len(), self.lateral.len());
        for tw in &self.twists {
            let [a, b] = tw.rotors;
            let (phi, rate) = match tw.tree {
                Some(k) => (y[k], y[n + k]),
                None => (s.eps[b] - s.eps[a], s.eps_rate[b] - s.eps_rate[a]),
            };
            let torque = tw.stiffness * phi + tw.damping * rate;
            s.torque[a] += torque;
            s.torque[b] -= torque;
        }
        for (r, rotor) in self.rotors.iter().enumerate() {
            s.torque[r] -= rotor.drag_torque + rotor.viscous_drag * s.omega[r];
        }
        for (l, b) in self.lateral.iter().enumerate() {
            for d in 0..2 {
                let (p, v) = (y[ne + d * nl + l], y[n + ne + d * nl + l]);
                s.force[l][d] -= b.stiffness[d] * p + b.damping[d] * v;
            }
        }
    }

    /// The twist and its rate of torsional segment `k`.
    pub(crate) fn twist_of(&self, k: usize, y: &[f64], s: &Scratch) -> (f64, f64) {
        let tw = &self.twists[k];
        let [a, b] = tw.rotors;
        match tw.tree {
            Some(i) => (y[i], y[self.positions + i]),
            None => (s.eps[b] - s.eps[a], s.eps_rate[b] - s.eps_rate[a]),
        }
    }

    /// The names of the meshes, in order.
    pub fn mesh_names(&self) -> Vec<&str> {
        self.meshes.iter().map(|m| m.name.as_str()).collect()
    }

    /// The names of the bodies, in order.
    pub fn body_names(&self) -> Vec<&str> {
        self.bodies.iter().map(|b| b.name.as_str()).collect()
    }

    /// Index of the mesh named `name`.
    pub fn mesh_index(&self, name: &str) -> Option<usize> {
        self.meshes.iter().position(|m| m.name == name)
    }

    /// Index of the body named `name`.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// Number of meshes.
    pub fn mesh_count(&self) -> usize {
        self.meshes.len()
    }

    /// Number of bodies.
    pub fn body_count(&self) -> usize {
        self.bodies.len()
    }

    /// Mesh `i` as a [`GearPair`]: its geometry, stiffness, contact, friction and load
    /// sharing (its inertias, bearings, loads and drive are the pair's defaults, not the
    /// train's).
    ///
    /// # Panics
    /// If `i >= self.mesh_count()`.
    pub fn mesh_pair(&self, i: usize) -> &GearPair {
        &self.meshes[i].pair
    }

    /// Meshing phase of mesh `i` at `t = 0`, as a fraction of its mesh cycle in `[0, 1)`.
    ///
    /// # Panics
    /// If `i >= self.mesh_count()`.
    pub fn mesh_phase(&self, i: usize) -> f64 {
        self.meshes[i].phase
    }

    /// The pinion and gear body of mesh `i`.
    ///
    /// # Panics
    /// If `i >= self.mesh_count()`.
    pub fn mesh_bodies(&self, i: usize) -> [usize; 2] {
        self.meshes[i].bodies
    }

    /// Forward rotation sense of body `b` in the global frame: `1.0` counter-clockwise,
    /// `-1.0` clockwise.
    ///
    /// # Panics
    /// If `b >= self.body_count()`.
    pub fn rotation_sense(&self, b: usize) -> f64 {
        self.rotors[self.body_rotor[b]].sense
    }

    /// Rigid kinematic speed ratio of body `b` to the drive, `omega_b / omega_drive` (both in
    /// their forward senses, so always positive).
    ///
    /// # Panics
    /// If `b >= self.body_count()`.
    pub fn speed_ratio(&self, b: usize) -> f64 {
        self.rotors[self.body_rotor[b]].ratio
    }

    /// Mesh frequency of mesh `i` per unit drive speed: `z_p ratio_p / (2 pi)` \[Hz per
    /// rad/s\].
    ///
    /// # Panics
    /// If `i >= self.mesh_count()`.
    pub fn mesh_frequency_per_drive_speed(&self, i: usize) -> f64 {
        let m = &self.meshes[i];
        let z = f64::from(m.pair.geometry.pinion_teeth());
        z * self.rotors[m.rotors[0]].ratio / (2.0 * std::f64::consts::PI)
    }

    /// The mass \[kg\] a tooth impact of mesh `i` stops, for the rattle metrics'
    /// impact energies ([`RattleMetrics::new`](crate::analysis::RattleMetrics::new)): the
    /// inertia of the gear's rotor over its base radius squared, `J_g / R_gb^2`, the pair's
    /// [`impact_mass`](crate::analysis::impact_mass) under a prescribed pinion motion (the
    /// rest of the train is taken as a motion source).
    ///
    /// # Panics
    /// If `i >= self.mesh_count()`.
    pub fn mesh_impact_mass(&self, i: usize) -> f64 {
        let m = &self.meshes[i];
        self.rotors[m.rotors[1]].inertia / (m.rgb * m.rgb)
    }

    /// The drive.
    pub fn drive(&self) -> &PinionDrive {
        &self.drive
    }

    /// The driven body.
    pub fn drive_body(&self) -> usize {
        self.drive_body
    }

    /// What each event function marks, in the order of
    /// [`OdeSystem::events`](crate::ode::OdeSystem::events): for each mesh, each flank's
    /// contact-zone boundaries; then, with a torque drive, every mesh's jumps.
    pub fn event_map(&self) -> &[TrainEvent] {
        &self.event_map
    }

    /// The default initial state: every mesh centred in its backlash, every shaft
    /// untwisted, every body at its rigid kinematic speed and laterally at rest; a
    /// torque-driven drive starts at angle and speed 0. All zeros.
    pub fn initial_state(&self) -> Vec<f64> {
        vec![0.0; 2 * self.positions]
    }

    /// The initial state with the drive turning at `speed` \[rad/s\] and every body at its
    /// rigid kinematic speed (only meaningful with a torque drive; under prescribed motion
    /// the drive's speed is the motion's).
    pub fn initial_state_at_speed(&self, speed: f64) -> Vec<f64> {
        let mut y = self.initial_state();
        if let PinionDrive::Torque(_) = self.drive {
            y[2 * self.positions - 1] = speed;
        }
        y
    }

    /// Body angles and speeds `(theta, omega)` at `(t, y)`, each body's in its forward
    /// sense \[rad, rad/s\].
    ///
    /// # Panics
    /// If `y` is not of the state's length.
    pub fn body_motion(&self, t: f64, y: &[f64]) -> (Vec<f64>, Vec<f64>) {
        assert_eq!(y.len(), 2 * self.positions, "state length");
        self.with_scratch(|s| {
            self.rotor_kinematics(t, y, s);
            let theta = self.body_rotor.iter().map(|&r| s.theta[r]).collect();
            let omega = self.body_rotor.iter().map(|&r| s.omega[r]).collect();
            (theta, omega)
        })
    }

    /// The gaps `[delta_d, delta_c]` \[m\] of every mesh at `(t, y)`.
    ///
    /// # Panics
    /// If `y` is not of the state's length.
    pub fn gaps(&self, t: f64, y: &[f64]) -> Vec<[f64; 2]> {
        assert_eq!(y.len(), 2 * self.positions, "state length");
        self.with_scratch(|s| {
            self.rotor_kinematics(t, y, s);
            (0..self.meshes.len())
                .map(|i| self.mesh_kinematics(i, y, s).gap)
                .collect()
        })
    }

    /// Mechanical energy at `(t, y)` \[J\]: kinetic (rotations and lateral motion), bearing
    /// springs, shaft twists and every flank's contact potential at its current stiffness.
    ///
    /// # Panics
    /// If `y` is not of the state's length.
    pub fn energy(&self, t: f64, y: &[f64]) -> f64 {
        assert_eq!(y.len(), 2 * self.positions, "state length");
        let n = self.positions;
        let (ne, nl) = (self.edges.len(), self.lateral.len());
        self.with_scratch(|s| {
            self.rotor_kinematics(t, y, s);
            let mut e = 0.0;
            for (r, rotor) in self.rotors.iter().enumerate() {
                e += 0.5 * rotor.inertia * s.omega[r] * s.omega[r];
            }
            for (l, b) in self.lateral.iter().enumerate() {
                for d in 0..2 {
                    let (p, v) = (y[ne + d * nl + l], y[n + ne + d * nl + l]);
                    e += 0.5 * (b.mass * v * v + b.stiffness[d] * p * p);
                }
            }
            for k in 0..self.twists.len() {
                let (phi, _) = self.twist_of(k, y, s);
                e += 0.5 * self.twists[k].stiffness * phi * phi;
            }
            for i in 0..self.meshes.len() {
                let k = self.mesh_kinematics(i, y, s);
                let pair = &self.meshes[i].pair;
                for (f, &flank) in Flank::BOTH.iter().enumerate() {
                    let stiffness = pair.stiffness.stiffness(flank, k.angle);
                    e += pair.contact.potential(flank, k.gap[f], stiffness);
                }
            }
            e
        })
    }
}
