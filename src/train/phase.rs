//! The meshing phase of two meshes on one gear (`docs/theory.md` section 11).

use std::f64::consts::PI;

use crate::geometry::GearGeometry;

/// One of two meshes on a shared gear, as the phase calculation sees it.
#[derive(Debug, Clone, Copy)]
pub struct MeshOnGear<'a> {
    /// The mesh's geometry.
    pub geometry: &'a GearGeometry,
    /// Whether the shared gear is this mesh's pinion (else its gear).
    pub is_pinion: bool,
    /// The mesh's centre-line angle, pinion centre to gear centre, in the global frame
    /// \[rad\].
    pub centre_line_angle: f64,
}

/// The meshing phase of mesh `b` minus that of mesh `a` \[cycles, in `[0, 1)`\], two
/// meshes on one gear turning forward in the global sense `sense` (+1 counter-clockwise,
/// -1 clockwise):
///
/// `gamma_b - gamma_a = (L_ap,b - L_ap,a) / lambda - sense z (psi'_b - psi'_a) / (2 pi)
/// + (e_b - e_a) / 4  (mod 1)`,
///
/// where `z` is the gear's tooth count, `lambda` its base pitch, `L_ap` each mesh's
/// distance from the start of contact to the pitch point, `psi'` the direction from the
/// gear's centre to the mating gear's centre, and `e` is `+1` where the gear is the mesh's
/// pinion (its teeth touch with their leading faces on the drive flank) and `-1` where it
/// is the mesh's gear (trailing faces); standard teeth are half a pitch thick on the pitch
/// circle, so the two faces are a quarter cycle either side of a tooth's centre line.
///
/// # Examples
/// Two identical pinions half a tooth pitch apart around a 40-tooth gear mesh half a cycle
/// apart:
/// ```
/// use geardyn::GearGeometry;
/// use geardyn::train::{MeshOnGear, relative_phase};
/// let g = GearGeometry::new(2e-3, 19, 40, 20f64.to_radians(), 1.0)?;
/// let at = |psi: f64| MeshOnGear { geometry: &g, is_pinion: false, centre_line_angle: psi };
/// let pitch = 2.0 * std::f64::consts::PI / 40.0;
/// let d = relative_phase(-1.0, &at(0.0), &at(0.5 * pitch));
/// assert!((d - 0.5).abs() < 1e-12);
/// # Ok::<(), geardyn::Error>(())
/// ```
pub fn relative_phase(sense: f64, a: &MeshOnGear<'_>, b: &MeshOnGear<'_>) -> f64 {
    let side = |m: &MeshOnGear<'_>| -> (f64, f64, f64, f64) {
        let g = m.geometry;
        let (z, psi, e) = if m.is_pinion {
            (g.pinion_teeth(), m.centre_line_angle, 1.0)
        } else {
            (g.gear_teeth(), m.centre_line_angle + PI, -1.0)
        };
        (
            f64::from(z),
            psi,
            e,
            g.pitch_point_from_start() / g.base_pitch(),
        )
    };
    let (z, psi_a, e_a, l_a) = side(a);
    let (_, psi_b, e_b, l_b) = side(b);
    let d = (l_b - l_a) - sense * z * (psi_b - psi_a) / (2.0 * PI) + (e_b - e_a) / 4.0;
    d - d.floor()
}
