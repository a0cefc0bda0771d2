//! The meshing phase of two meshes on one gear, computed by the builder, against hand
//! calculations (`docs/theory.md` section 11):
//! `gamma_b = gamma_a + (L_ap,b - L_ap,a) / lambda - s z (psi'_b - psi'_a) / (2 pi)
//! + (e_b - e_a) / 4 (mod 1)`.

use std::f64::consts::PI;

use approx::assert_relative_eq;
use geardyn::train::{Body, GearTrain, Mesh, MeshPhase};
use geardyn::{GearGeometry, PrescribedMotion};

/// `L_ap / lambda` of a standard pair written out: `s_a = L_T - sqrt(R_ga^2 - R_gb^2)`,
/// `s_P = R_pp sin a`, `L_ap = s_P - s_a`, `lambda = pi m cos a`.
fn lap_over_lambda(m: f64, zp: f64, zg: f64, a: f64) -> f64 {
    let (rpp, rgp) = (m * zp / 2.0, m * zg / 2.0);
    let (rgb, rga) = (rgp * a.cos(), rgp + m);
    let lt = (rpp + rgp) * a.sin();
    let sa = lt - (rga * rga - rgb * rgb).sqrt();
    (rpp * a.sin() - sa) / (PI * m * a.cos())
}

fn frac(x: f64) -> f64 {
    x - x.floor()
}

/// Case 1: an idler. P (19 teeth, the drive, counter-clockwise) drives G (40 teeth,
/// clockwise, s = -1) along psi_1 = 0; G drives H (60 teeth) along psi_2 = 100 deg. G is
/// the gear of mesh 1 (psi'_1 = psi_1 + pi, e = -1) and the pinion of mesh 2 (psi'_2 =
/// psi_2, e = +1), so `gamma_2 = gamma_1 + (L_2 - L_1) / lambda + 40 (psi_2 - pi) / (2 pi)
/// + 1/2`.
#[test]
fn idler_between_two_meshes() {
    let (m, a) = (2e-3, 20f64.to_radians());
    let psi2 = 100f64.to_radians();
    let gamma1 = 0.2;
    let train = GearTrain::builder()
        .body(Body::new("P", 1e-4))
        .body(Body::new("G", 3e-4))
        .body(Body::new("H", 8e-4))
        .mesh(
            Mesh::new("P", "G")
                .geometry(GearGeometry::new(m, 19, 40, a, 1.0).unwrap())
                .centre_line_angle(0.0)
                .phase(MeshPhase::Given(gamma1)),
        )
        .mesh(
            Mesh::new("G", "H")
                .geometry(GearGeometry::new(m, 40, 60, a, 1.0).unwrap())
                .centre_line_angle(psi2)
                .phase(MeshPhase::From("P-G".into())),
        )
        .drive("P", PrescribedMotion::paper())
        .build()
        .unwrap();
    assert_eq!(train.rotation_sense(1), -1.0);
    let (l1, l2) = (
        lap_over_lambda(m, 19.0, 40.0, a),
        lap_over_lambda(m, 40.0, 60.0, a),
    );
    let hand = frac(gamma1 + (l2 - l1) + 40.0 * (psi2 - PI) / (2.0 * PI) + 0.5);
    assert_relative_eq!(train.mesh_phase(0), gamma1, max_relative = 1e-15);
    assert_relative_eq!(train.mesh_phase(1), hand, max_relative = 1e-12);
}

/// Case 2: one gear C (48 teeth, clockwise: s = -1) driven by the drive pinion and driving
/// two identical 19-tooth idlers as the gear of both idler meshes... here C is the
/// *pinion* of two meshes to 30-tooth gears at psi_a = 10 deg and psi_b = 10 deg + 7.5
/// pitches. Same role, same geometry: `gamma_b - gamma_a = -s 48 (7.5 / 48) = 7.5 = 0.5
/// (mod 1)`; at a whole number of pitches the two are in phase.
#[test]
fn two_meshes_on_one_gear_a_whole_or_half_number_of_pitches_apart() {
    let pitch = 2.0 * PI / 48.0;
    for (pitches, expected) in [(7.5, 0.5), (12.0, 0.0), (3.25, 0.25)] {
        let g = |z1, z2| GearGeometry::new(2.5e-3, z1, z2, 20f64.to_radians(), 1.0).unwrap();
        let psi_a = 10f64.to_radians();
        let train = GearTrain::builder()
            .body(Body::new("in", 1e-4))
            .body(Body::new("C", 1e-3))
            .body(Body::new("A", 2e-4))
            .body(Body::new("B", 2e-4))
            .mesh(
                Mesh::new("in", "C")
                    .geometry(g(19, 48))
                    .centre_line_angle(PI),
            )
            .mesh(
                Mesh::new("C", "A")
                    .geometry(g(48, 30))
                    .centre_line_angle(psi_a),
            )
            .mesh(
                Mesh::new("C", "B")
                    .geometry(g(48, 30))
                    .centre_line_angle(psi_a + pitches * pitch)
                    .phase(MeshPhase::From("C-A".into())),
            )
            .drive("in", PrescribedMotion::paper())
            .build()
            .unwrap();
        // -s z dpsi / (2 pi) = +48 * pitches * pitch / (2 pi) = pitches.
        let got = train.mesh_phase(2);
        let d = (got - expected).abs();
        assert!(d < 1e-9 || (1.0 - d) < 1e-9, "{pitches}: {got}");
    }
}
