//! The parts a [`GearTrain`](super::GearTrain) is built from: bodies, meshes and shafts,
//! each named so that meshes and shafts can refer to the bodies they join.

use crate::contact::ContactModel;
use crate::friction::{CoulombFriction, SharingModel};
use crate::geometry::GearGeometry;
use crate::pair::GearPair;
use crate::stiffness::StiffnessModel;

/// The lateral support of a body: its mass and the bearing stiffness and damping in the
/// global `X` and `Y` directions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Lateral {
    pub(crate) mass: f64,
    pub(crate) stiffness: [f64; 2],
    pub(crate) damping: [f64; 2],
}

/// A rotating body of the train: a gear or a plain inertia.
///
/// A body has a polar moment of inertia and, optionally ([`Body::lateral`]), a mass on a
/// bearing of its own in the two directions of the global frame; without one its centre
/// is fixed. Its loads are a constant drag torque and a viscous drag to ground, both
/// resisting forward rotation (the pair's `T_s` and `C_s`). Which gear it is (its teeth)
/// is set by the meshes it takes part in.
///
/// # Examples
/// ```
/// use geardyn::train::Body;
/// let idler = Body::new("idler", 2e-4).drag_torque(0.05).viscous_drag(1e-4);
/// assert_eq!(idler.name(), "idler");
/// ```
#[derive(Debug, Clone, PartialEq)]
#[must_use]
pub struct Body {
    pub(crate) name: String,
    pub(crate) inertia: f64,
    pub(crate) lateral: Option<Lateral>,
    pub(crate) drag_torque: f64,
    pub(crate) viscous_drag: f64,
}

impl Body {
    /// A body named `name` with polar moment of inertia `inertia` \[kg m^2\], no lateral
    /// freedom and no loads.
    pub fn new(name: impl Into<String>, inertia: f64) -> Self {
        Body {
            name: name.into(),
            inertia,
            lateral: None,
            drag_torque: 0.0,
            viscous_drag: 0.0,
        }
    }

    /// Lateral freedom: mass \[kg\], bearing stiffness \[N/m\] and damping \[N s/m\] the same in
    /// both global directions.
    pub fn lateral(self, mass: f64, stiffness: f64, damping: f64) -> Self {
        self.lateral_each(mass, [stiffness; 2], [damping; 2])
    }

    /// Lateral freedom with bearing stiffness `[k_X, k_Y]` \[N/m\] and damping `[c_X, c_Y]`
    /// \[N s/m\] per global direction.
    pub fn lateral_each(mut self, mass: f64, stiffness: [f64; 2], damping: [f64; 2]) -> Self {
        self.lateral = Some(Lateral {
            mass,
            stiffness,
            damping,
        });
        self
    }

    /// Constant drag torque \[N m\], resisting forward rotation.
    pub fn drag_torque(mut self, torque: f64) -> Self {
        self.drag_torque = torque;
        self
    }

    /// Viscous drag to ground \[N m s/rad\]: a torque `-c omega`.
    pub fn viscous_drag(mut self, damping: f64) -> Self {
        self.viscous_drag = damping;
        self
    }

    /// The body's name.
    pub fn name(&self) -> &str {
        &self.name
    }
}

/// Where a mesh is in its mesh cycle at `t = 0`.
#[derive(Debug, Clone, PartialEq)]
pub enum MeshPhase {
    /// This fraction of a mesh cycle (any real number; only its fractional part counts):
    /// the mesh's stiffness is evaluated at its pinion's angle plus `fraction theta_m`.
    Given(f64),
    /// Computed from the named mesh, which shares one gear with this one, from the gear's
    /// tooth count and the two centre-line angles (`docs/theory.md` section 11).
    From(String),
}

/// An external spur mesh between two bodies of a train: everything a [`GearPair`] mesh has
/// (geometry, stiffness model, contact law with its backlash, friction, load sharing),
/// its orientation in the global frame and its meshing phase.
///
/// The first body is the mesh's pinion, the second its gear, as in [`GearPair`]: the drive
/// flank is the one on which the pinion pushes the gear forward. Defaults are the pair's
/// (Table 1 geometry, rectangular stiffness, Dion's law, the paper's friction, uniform sharing),
/// the centre line at the pressure angle (the pair's own frame), phase 0.
///
/// # Examples
/// ```
/// use geardyn::train::Mesh;
/// use geardyn::{CoulombFriction, DionContact};
/// let m = Mesh::new("input", "counter")
///     .contact(DionContact::paper())
///     .friction(CoulombFriction::paper())
///     .centre_line_angle(0.3);
/// assert_eq!(m.name(), "input-counter");
/// ```
#[derive(Debug, Clone)]
#[must_use]
pub struct Mesh {
    pub(crate) name: String,
    pub(crate) pinion: String,
    pub(crate) gear: String,
    pub(crate) geometry: GearGeometry,
    pub(crate) stiffness: Option<StiffnessModel>,
    pub(crate) contact: ContactModel,
    pub(crate) friction: CoulombFriction,
    pub(crate) sharing: SharingModel,
    pub(crate) centre_line_angle: Option<f64>,
    pub(crate) phase: MeshPhase,
}

impl Mesh {
    /// A mesh of `pinion` driving `gear` (body names), named `"pinion-gear"`.
    pub fn new(pinion: impl Into<String>, gear: impl Into<String>) -> Self {
        let (pinion, gear) = (pinion.into(), gear.into());
        let pair = GearPair::table1();
        Mesh {
            name: format!("{pinion}-{gear}"),
            pinion,
            gear,
            geometry: pair.geometry,
            stiffness: None,
            contact: pair.contact,
            friction: pair.friction,
            sharing: pair.sharing,
            centre_line_angle: None,
            phase: MeshPhase::Given(0.0),
        }
    }

    /// A mesh with every mesh model of `pair` (geometry, stiffness, contact, friction,
    /// load sharing); the pair's inertias, bearings, loads and drive are not part of a mesh.
    pub fn from_pair(pinion: impl Into<String>, gear: impl Into<String>, pair: &GearPair) -> Self {
        let mut m = Mesh::new(pinion, gear);
        m.geometry = pair.geometry.clone();
        m.stiffness = Some(pair.stiffness.clone());
        m.contact = pair.contact.clone();
        m.friction = pair.friction;
        m.sharing = pair.sharing.clone();
        m
    }

    /// The mesh's name (used in errors and output file names).
    pub fn name_as(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }
    /// The gear geometry (pinion = the first body).
    pub fn geometry(mut self, geometry: GearGeometry) -> Self {
        self.geometry = geometry;
        self
    }
    /// The mesh stiffness model (default: the pair's rectangular `K_d = 10.3e8`,
    /// `K_s = 6.2e8 N/m` for this geometry).
    pub fn stiffness(mut self, model: impl Into<StiffnessModel>) -> Self {
        self.stiffness = Some(model.into());
        self
    }
    /// The contact law, which also sets the backlash.
    pub fn contact(mut self, law: impl Into<ContactModel>) -> Self {
        self.contact = law.into();
        self
    }
    /// Tooth friction.
    pub fn friction(mut self, friction: CoulombFriction) -> Self {
        self.friction = friction;
        self
    }
    /// Load sharing between the tooth pairs in contact.
    pub fn load_sharing(mut self, sharing: impl Into<SharingModel>) -> Self {
        self.sharing = sharing.into();
        self
    }
    /// Direction of the centre line, from the pinion's centre to the gear's, in the global
    /// frame \[rad\], counter-clockwise from `X`. Default: the pressure angle, for which a
    /// mesh whose pinion turns counter-clockwise has the pair's own frame.
    pub fn centre_line_angle(mut self, angle: f64) -> Self {
        self.centre_line_angle = Some(angle);
        self
    }
    /// The meshing phase (default `MeshPhase::Given(0.0)`).
    pub fn phase(mut self, phase: MeshPhase) -> Self {
        self.phase = phase;
        self
    }
    /// The mesh's name.
    pub fn name(&self) -> &str {
        &self.name
    }
}

/// A connection along a shaft between two neighbouring bodies on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Segment {
    /// The two bodies turn as one (one rotational coordinate).
    Rigid,
    /// A torsional spring \[N m/rad\] and damper \[N m s/rad\] between the two bodies.
    Torsional {
        /// Torsional stiffness \[N m/rad\].
        stiffness: f64,
        /// Torsional damping \[N m s/rad\].
        damping: f64,
    },
}

/// A shaft: bodies in order along it, each joined to the next by a [`Segment`].
///
/// # Examples
/// ```
/// use geardyn::train::{Segment, Shaft};
/// let counter = Shaft::new("counter")
///     .then(Segment::Rigid, "second")
///     .then(Segment::Torsional { stiffness: 2e4, damping: 0.1 }, "third");
/// assert_eq!(counter.bodies().len(), 3);
/// ```
#[derive(Debug, Clone, PartialEq)]
#[must_use]
pub struct Shaft {
    pub(crate) bodies: Vec<String>,
    pub(crate) segments: Vec<Segment>,
}

impl Shaft {
    /// A shaft starting at the body `first`.
    pub fn new(first: impl Into<String>) -> Self {
        Shaft {
            bodies: vec![first.into()],
            segments: Vec::new(),
        }
    }
    /// Adds the body `next`, joined to the last one by `segment`.
    pub fn then(mut self, segment: Segment, next: impl Into<String>) -> Self {
        self.segments.push(segment);
        self.bodies.push(next.into());
        self
    }
    /// The bodies on the shaft, in order.
    pub fn bodies(&self) -> &[String] {
        &self.bodies
    }
}
