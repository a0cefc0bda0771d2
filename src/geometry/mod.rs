//! Involute spur-gear geometry: radii, base pitch, contact ratio, the contact path on each
//! flank's line of action, the coast-side phase angle, and the linear maps from the
//! generalized coordinates to each flank's gap and sliding velocities.
//!
//! The two flanks are named by [`Flank`]. A [`GearGeometry`] is built once (validated) and
//! then answers the hot-path questions of the dynamic model without allocating:
//! [`GearGeometry::contact_pairs`] (where the tooth pairs sit on the line of action and how
//! many are in contact), [`GearGeometry::gap_gradient`] and [`GearGeometry::slip_jacobian`].
//!
//! Generalized coordinates are always ordered `q = [theta_p, theta_g, x_p, x_g, y_p, y_g]`:
//! y along the drive line of action (from the pinion's tangency point T1 towards the gear's
//! T2), x perpendicular to it (from the pinion-centre side to the gear-centre side), and
//! `theta_g` positive in the driven sense, so that rigid forward rotation has
//! `R_pb theta_p = R_gb theta_g`. See `docs/theory.md`, sections 1, 3 and 5.
//!
//! # References
//!
//! Chen, Shao & Lim (2012), *Non-linear dynamic simulation of gear response under the idling
//! condition*, Int. J. Automotive Technology 13(4), eqs. 1, 3c, 5-7 and 13.

mod blank;
mod flank;
mod gear;

pub use blank::{GearBlank, Material};
pub use flank::{ContactPairs, ContactZone, Flank};
pub use gear::GearGeometry;
pub(crate) use gear::{check_teeth, check_tooth_form};
