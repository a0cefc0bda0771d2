//! The two flanks, the contact zone and the tooth pairs in contact.

/// One of the two flanks of the mesh, each with its own line of action.
///
/// The drive flank carries the load in forward drive (the pinion pushing the gear), the coast
/// flank when the gear pushes back on the pinion through the other side of the teeth.
///
/// # Examples
///
/// ```
/// use geardyn::Flank;
///
/// assert!((Flank::Drive.sign() - 1.0).abs() < 1e-15);
/// assert!((Flank::Coast.sign() + 1.0).abs() < 1e-15);
/// assert_eq!(Flank::BOTH, [Flank::Drive, Flank::Coast]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Flank {
    /// Forward contact: closes when the gap `delta_d` exceeds half the backlash.
    Drive,
    /// Backward contact: closes when the gap `delta_c` falls below minus half the backlash.
    Coast,
}

impl Flank {
    /// Both flanks, drive first.
    pub const BOTH: [Flank; 2] = [Flank::Drive, Flank::Coast];

    /// The flank's sign `s`: +1 for the drive flank, -1 for the coast flank. The normal
    /// force of a compressed flank has this sign.
    pub const fn sign(self) -> f64 {
        match self {
            Flank::Drive => 1.0,
            Flank::Coast => -1.0,
        }
    }

    /// Index of the flank (0 drive, 1 coast), for per-flank arrays.
    pub const fn index(self) -> usize {
        match self {
            Flank::Drive => 0,
            Flank::Coast => 1,
        }
    }
}

/// How many tooth pairs share a flank's load at a given phase angle.
///
/// With a contact ratio `1 < sigma < 2` one mesh cycle has a double-tooth zone (two pairs in
/// contact, the first `(sigma - 1) theta_m` of the cycle) and a single-tooth zone (the rest).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactZone {
    /// Two tooth pairs in contact.
    Double,
    /// One tooth pair in contact.
    Single,
}

/// The tooth pairs on a flank's line of action at one phase angle (at most two, since the
/// contact ratio lies in `(1, 2)`).
///
/// Built by [`GearGeometry::contact_pairs`](crate::GearGeometry::contact_pairs); positions are
/// measured along the flank's line of action from the pinion's tangency point, newest pair
/// (the one that entered contact last, `k = 0`) first.
///
/// # Examples
///
/// ```
/// use geardyn::{ContactZone, GearGeometry};
///
/// let g = GearGeometry::table1();
/// let pairs = g.contact_pairs(0.0); // a new pair enters at point a
/// assert_eq!(pairs.zone(), ContactZone::Double);
/// assert_eq!(pairs.len(), 2);
/// assert!((pairs.positions()[0] - g.start_of_contact()).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPairs {
    positions: [f64; 2],
    len: usize,
    newest_offset: f64,
}

impl ContactPairs {
    /// Builds the pairs; `older` is `Some` in the double zone.
    pub(crate) fn new(newest: f64, older: Option<f64>, newest_offset: f64) -> Self {
        match older {
            Some(s) => ContactPairs {
                positions: [newest, s],
                len: 2,
                newest_offset,
            },
            None => ContactPairs {
                positions: [newest, 0.0],
                len: 1,
                newest_offset,
            },
        }
    }

    /// The contact zone: [`ContactZone::Double`] with two pairs, else [`ContactZone::Single`].
    pub fn zone(&self) -> ContactZone {
        if self.len == 2 {
            ContactZone::Double
        } else {
            ContactZone::Single
        }
    }

    /// Positions `s_i` of the pairs in contact along the line of action, from the pinion's
    /// tangency point \[m\], newest pair first.
    pub fn positions(&self) -> &[f64] {
        &self.positions[..self.len]
    }

    /// Distance `d_new` of the newest pair from the start of contact a \[m\], in
    /// `[0, lambda)`.
    pub fn newest_offset(&self) -> f64 {
        self.newest_offset
    }

    /// Number of pairs in contact (1 or 2).
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always `false`: a flank in mesh has at least one pair on its line of action.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}
