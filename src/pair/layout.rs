//! The pair's coordinates, state indices and the small value types its methods return.

use crate::geometry::Flank;

/// Index of each generalized coordinate in `q = [theta_p, theta_g, x_p, x_g, y_p, y_g]`.
pub mod coord {
    /// Pinion rotation \[rad\].
    pub const THETA_P: usize = 0;
    /// Gear rotation \[rad\], positive in the driven sense.
    pub const THETA_G: usize = 1;
    /// Pinion displacement perpendicular to the drive line of action \[m\].
    pub const X_P: usize = 2;
    /// Gear displacement perpendicular to the drive line of action \[m\].
    pub const X_G: usize = 3;
    /// Pinion displacement along the drive line of action \[m\].
    pub const Y_P: usize = 4;
    /// Gear displacement along the drive line of action \[m\].
    pub const Y_G: usize = 5;
}

/// Index of each position in the integrated state (see [`GearPair`](super::GearPair)'s state layout); the
/// rate of position `i` is at `i + GearPair::positions()`.
pub mod state {
    /// The gear's lag behind its rigid kinematic position, `z = R_gb theta_g - R_pb theta_p`
    /// \[m\].
    pub const Z: usize = 0;
    /// Pinion x \[m\].
    pub const X_P: usize = 1;
    /// Gear x \[m\].
    pub const X_G: usize = 2;
    /// Pinion y \[m\].
    pub const Y_P: usize = 3;
    /// Gear y \[m\].
    pub const Y_G: usize = 4;
    /// Pinion angle \[rad\], present only when the pinion is torque-driven.
    pub const THETA_P: usize = 5;
}

/// Absolute generalized coordinates and velocities of the pair at one instant.
///
/// `q = [theta_p, theta_g, x_p, x_g, y_p, y_g]` (\[rad\] and \[m\]); see [`coord`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coordinates {
    /// Generalized coordinates `q` [rad, rad, m, m, m, m].
    pub q: [f64; 6],
    /// Generalized velocities `qdot` [rad/s, rad/s, m/s, m/s, m/s, m/s].
    pub qdot: [f64; 6],
}

/// The mesh's contribution at one instant: contact and friction on both flanks.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct MeshForce {
    /// Signed normal force `N_f` of each flank, `[drive, coast]` \[N\].
    pub normal: [f64; 2],
    /// Each flank's mesh stiffness at this pinion angle, in contact or not \[N/m\].
    pub stiffness: [f64; 2],
    /// Generalized force of contact and friction on `q` [N m, N m, N, N, N, N].
    pub generalized: [f64; 6],
}

/// The pair's mechanical energy split by store \[J\].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Energy {
    /// Kinetic energy of the two rotations and the four lateral motions \[J\].
    pub kinetic: f64,
    /// Elastic energy stored in the four bearing springs \[J\].
    pub bearings: f64,
    /// Elastic energy stored in each flank's contact, `[drive, coast]` \[J\].
    pub contact: [f64; 2],
}

impl Energy {
    /// Kinetic plus all potential energy \[J\].
    pub fn total(&self) -> f64 {
        self.kinetic + self.bearings + self.contact[0] + self.contact[1]
    }
}

/// What one of the pair's event functions marks (see [`GearPair::event_map`](super::GearPair::event_map)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum PairEvent {
    /// `flank`'s penetration crosses the contact law's zone boundary number `boundary`
    /// (an index into [`ContactLaw::zone_boundaries`](crate::contact::ContactLaw::zone_boundaries); boundary 0 is contact onset).
    Contact {
        /// The flank.
        flank: Flank,
        /// Index of the zone boundary.
        boundary: usize,
    },
    /// `flank`'s force law jumps (a stiffness jump, or a tooth pair entering or leaving
    /// the contact path with friction) at the pinion angle number `index` of the flank's
    /// jump angles; an event only when the pinion is torque-driven (with prescribed motion
    /// the jumps are stop times).
    Jump {
        /// The flank.
        flank: Flank,
        /// Index of the jump angle within one mesh cycle.
        index: usize,
    },
}

impl PairEvent {
    /// Whether the event is a contact-zone boundary.
    pub fn is_contact(self) -> bool {
        matches!(self, PairEvent::Contact { .. })
    }

    /// The flank whose contact begins at this event, if it is a contact onset.
    pub fn onset(self) -> Option<Flank> {
        match self {
            PairEvent::Contact { flank, boundary: 0 } => Some(flank),
            _ => None,
        }
    }
}
