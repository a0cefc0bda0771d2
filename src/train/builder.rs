//! `GearTrainBuilder`: the parts, the checks of the mesh graph and the assembly.

use super::model::{Edge, GearTrain, LateralBody, MeshData, Rotor, TrainEvent};
use super::rhs::{Kernel, SIZED_LATERAL, Step};
use super::spec::{Body, Mesh, Shaft};
use crate::error::{Error, Result};
use crate::geometry::Flank;
use crate::pair::{PairEvent, PinionDrive};

/// Builds a [`GearTrain`] from named bodies, meshes and shafts and one drive.
///
/// Defaults: no bodies, meshes or shafts, no drive (a drive is required). Bodies not on a
/// shaft turn on their own; a body in no mesh and on no shaft with the drive is an error.
///
/// # Examples
/// ```
/// use geardyn::train::{Body, GearTrain, Mesh};
/// use geardyn::PrescribedMotion;
///
/// let train = GearTrain::builder()
///     .body(Body::new("pinion", 1.0e-4))
///     .body(Body::new("gear", 2.3e-3).drag_torque(0.2))
///     .mesh(Mesh::new("pinion", "gear"))
///     .drive("pinion", PrescribedMotion::paper())
///     .build()?;
/// assert_eq!(train.mesh_count(), 1);
/// assert_eq!(train.rotation_sense(1), -1.0); // an external mesh reverses the sense
/// # Ok::<(), geardyn::Error>(())
/// ```
#[derive(Debug, Clone, Default)]
#[must_use]
pub struct GearTrainBuilder {
    pub(super) bodies: Vec<Body>,
    pub(super) meshes: Vec<Mesh>,
    pub(super) shafts: Vec<Shaft>,
    pub(super) drive: Option<(String, PinionDrive)>,
}

impl GearTrain {
    /// An empty builder (see [`GearTrainBuilder`] for the defaults).
    pub fn builder() -> GearTrainBuilder {
        GearTrainBuilder::default()
    }
}

impl GearTrainBuilder {
    /// Adds a body.
    pub fn body(mut self, body: Body) -> Self {
        self.bodies.push(body);
        self
    }
    /// Adds a mesh.
    pub fn mesh(mut self, mesh: Mesh) -> Self {
        self.meshes.push(mesh);
        self
    }
    /// Adds a shaft.
    pub fn shaft(mut self, shaft: Shaft) -> Self {
        self.shafts.push(shaft);
        self
    }
    /// The drive: a [`PrescribedMotion`](crate::PrescribedMotion) or a
    /// [`PinionDrive::torque`] applied to the body named `body`.
    pub fn drive(mut self, body: impl Into<String>, drive: impl Into<PinionDrive>) -> Self {
        self.drive = Some((body.into(), drive.into()));
        self
    }

    pub(super) fn body_index(&self, name: &str, what: &'static str) -> Result<usize> {
        self.bodies
            .iter()
            .position(|b| b.name == name)
            .ok_or_else(|| Error::invalid(what, name, "no body of this name was added with `body`"))
    }

    /// Validates the parts and the mesh graph and assembles the train.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming
    /// - `body` (two bodies with one name), `body.inertia`, `body.drag_torque`,
    ///   `body.viscous_drag`, `body.mass`, `body.bearing_stiffness`, `body.bearing_damping`;
    /// - `mesh.pinion` / `mesh.gear` / `shaft.body` / `drive` for an unknown body name;
    /// - `mesh` for a mesh of a body with itself or with a body on its own rigid rotor, a
    ///   gear whose tooth count or base radius differ between two of its meshes, and a
    ///   mesh that closes a loop with contradicting rotation senses (an odd number of
    ///   external meshes around the loop) or tooth ratios;
    /// - `shaft.body` for a body on two shafts, `shaft.stiffness`, `shaft.damping`, and
    ///   `shaft` for a torsional segment that closes a loop;
    /// - `body` for a body connected to the drive by no mesh or shaft;
    /// - `drive` if no drive was set;
    /// - `mesh.phase` for a phase that is not finite, or computed from a mesh that shares no
    ///   gear with it or from a chain of such references that loops;
    /// - `mesh.centre_line_angle` if not finite;
    /// - every error of [`GearPairBuilder::build`](crate::GearPairBuilder::build) for a
    ///   mesh's models.
    pub fn build(self) -> Result<GearTrain> {
        self.check_bodies()?;
        let (drive_name, drive) = self.drive.clone().ok_or_else(|| {
            Error::invalid(
                "drive",
                "none",
                "a train needs one drive: set it with `drive`",
            )
        })?;
        let drive_body = self.body_index(&drive_name, "drive")?;
        let (body_rotor, mut twists) = self.rotors()?;
        let mut mesh_bodies = Vec::new();
        for m in &self.meshes {
            let p = self.body_index(&m.pinion, "mesh.pinion")?;
            let g = self.body_index(&m.gear, "mesh.gear")?;
            if p == g {
                return Err(Error::invalid(
                    "mesh",
                    m.name.as_str(),
                    "a gear cannot mesh with itself",
                ));
            }
            if body_rotor[p] == body_rotor[g] {
                return Err(Error::invalid(
                    "mesh",
                    m.name.as_str(),
                    "the two bodies turn as one (a rigid shaft joins them): the mesh would lock",
                ));
            }
            mesh_bodies.push([p, g]);
        }
        let nr = body_rotor.iter().max().map_or(0, |m| m + 1);
        let root = body_rotor[drive_body];
        let graph = self.graph(&mesh_bodies, &body_rotor, &twists, nr);
        let (sense, ratio, edges) =
            self.spanning_tree(&graph, &mesh_bodies, &body_rotor, &mut twists, root, nr)?;
        let mut meshes = self.mesh_data(&mesh_bodies, &body_rotor, &sense)?;
        for (i, e) in edges.iter().enumerate() {
            match e.edge {
                Edge::Mesh { mesh, .. } => meshes[mesh].tree = Some(i),
                Edge::Twist { twist } => twists[twist].tree = Some(i),
            }
        }
        self.check_loops(&meshes, &twists, &ratio)?;
        self.resolve_phases(&mut meshes, &body_rotor, &sense)?;
        let (lateral, body_lateral) = self.lateral_bodies();
        for m in &mut meshes {
            m.lateral = m.bodies.map(|b| body_lateral[b]);
            m.dense_gradient = dense_gradient(m);
        }
        let rotors = self.rotor_list(&body_rotor, &sense, &ratio);
        for m in &mut meshes {
            m.angle_ratio = rotors[m.rotors[0]].ratio;
        }
        // Slots: the drive rotor 0, the child of edge `i` slot `i + 1` (parents first).
        let mut slot = vec![0; rotors.len()];
        for (i, e) in edges.iter().enumerate() {
            slot[e.child] = i + 1;
        }
        let steps = edges
            .iter()
            .map(|e| Step::new(e, slot[e.parent], &meshes, &rotors))
            .collect();
        let has_loops =
            meshes.iter().any(|m| m.tree.is_none()) || twists.iter().any(|t| t.tree.is_none());
        let event_map = event_map(&meshes, &drive);
        let positions =
            edges.len() + 2 * lateral.len() + usize::from(matches!(drive, PinionDrive::Torque(_)));
        let kernel = Kernel::choose(
            rotors.len(),
            lateral.len(),
            has_loops,
            matches!(drive, PinionDrive::Torque(_)),
        );
        Ok(GearTrain {
            bodies: self.bodies,
            body_rotor,
            body_lateral,
            rotors,
            meshes,
            twists,
            lateral,
            edges,
            steps,
            root,
            drive_body,
            drive,
            event_map,
            positions,
            has_loops,
            kernel,
        })
    }

    /// The laterally free bodies, and each body's index among them.
    fn lateral_bodies(&self) -> (Vec<LateralBody>, Vec<Option<usize>>) {
        let mut lateral = Vec::new();
        let mut body_lateral = vec![None; self.bodies.len()];
        for (b, body) in self.bodies.iter().enumerate() {
            if let Some(l) = &body.lateral {
                body_lateral[b] = Some(lateral.len());
                lateral.push(LateralBody {
                    mass: l.mass,
                    inv_mass: 1.0 / l.mass,
                    stiffness: l.stiffness,
                    damping: l.damping,
                });
            }
        }
        (lateral, body_lateral)
    }

    /// The rotors with their summed inertias and loads, senses and kinematic ratios.
    fn rotor_list(&self, body_rotor: &[usize], sense: &[f64], ratio: &[f64]) -> Vec<Rotor> {
        (0..sense.len())
            .map(|r| {
                let bodies: Vec<usize> = (0..self.bodies.len())
                    .filter(|&b| body_rotor[b] == r)
                    .collect();
                let sum = |f: &dyn Fn(&Body) -> f64| {
                    bodies.iter().map(|&b| f(&self.bodies[b])).sum::<f64>()
                };
                let inertia = sum(&|b| b.inertia);
                Rotor {
                    inertia,
                    inv_inertia: 1.0 / inertia,
                    drag_torque: sum(&|b| b.drag_torque),
                    viscous_drag: sum(&|b| b.viscous_drag),
                    sense: sense[r],
                    ratio: ratio[r],
                    bodies,
                }
            })
            .collect()
    }
}

/// The event map: contact boundaries of every mesh, then (torque drive) every jump.
fn event_map(meshes: &[MeshData], drive: &PinionDrive) -> Vec<TrainEvent> {
    let mut map = Vec::new();
    for (mesh, m) in meshes.iter().enumerate() {
        for flank in Flank::BOTH {
            for boundary in 0..m.pair.boundaries.len() {
                map.push(TrainEvent {
                    mesh,
                    event: PairEvent::Contact { flank, boundary },
                });
            }
        }
    }
    if let PinionDrive::Torque(_) = drive {
        for (mesh, m) in meshes.iter().enumerate() {
            for flank in Flank::BOTH {
                for index in 0..m.pair.jumps[flank.index()].len() {
                    map.push(TrainEvent {
                        mesh,
                        event: PairEvent::Jump { flank, index },
                    });
                }
            }
        }
    }
    map
}

/// Mesh `m`'s gap gradients spread over the laterally free bodies' slots (zero beyond
/// [`SIZED_LATERAL`] bodies, where the sized right-hand side is not used).
fn dense_gradient(m: &MeshData) -> [[[f64; SIZED_LATERAL]; 2]; 2] {
    let mut dense = [[[0.0; SIZED_LATERAL]; 2]; 2];
    for (f, g) in m.gap_gradient.iter().enumerate() {
        for role in 0..2 {
            if let Some(l) = m.lateral[role].filter(|&l| l < SIZED_LATERAL) {
                dense[f][0][l] = g[role];
                dense[f][1][l] = g[2 + role];
            }
        }
    }
    dense
}
