//! ISO 6336-1 method B stiffness against hand calculations written out term by term.

use approx::assert_relative_eq;
use geardyn::{Flank, GearBlank, GearGeometry, Iso6336Stiffness, Material, MeshStiffness};

/// Hand calculation 1: the paper's gears, z = 19 / 48, x = 0, alpha = 20 deg, h_fP = 1.25 m.
///
/// q' = 0.04723 + 0.15551/19 + 0.25791/48
///    = 0.04723 + 0.0081847 + 0.0053731 = 0.0607878 mm um/N,  c'_th = 16.4507 N/(mm um)
/// C_M = 0.8, C_R = 1, C_B = (1 + 0.5 (1.2 - 1.25)) (1 - 0) = 0.975
/// c' = 16.4507 * 0.8 * 0.975 = 12.8316 N/(mm um)
/// c_gamma_alpha = 12.8316 * (0.75 * 1.645626 + 0.25) = 12.8316 * 1.484220 = 19.0449
/// 20 mm wide: K_s = 12.8316 * 20 = 256.63 N/um, K_d = 1.75 K_s = 449.11 N/um.
#[test]
fn paper_gears_by_hand() {
    let g = GearGeometry::table1();
    let blank = GearBlank::new(0.020, 0.016).unwrap();
    let iso = Iso6336Stiffness::new(&g, [blank; 2], [Material::steel(); 2]).unwrap();
    assert_relative_eq!(iso.theoretical_single_tooth(), 16.4507, max_relative = 1e-5);
    assert_eq!(iso.corrections()[0..2], [0.8, 1.0]);
    assert_relative_eq!(iso.corrections()[2], 0.975, max_relative = 1e-12);
    assert_relative_eq!(iso.single_tooth(), 12.8316, max_relative = 1e-5);
    assert_relative_eq!(iso.mesh(), 19.0449, max_relative = 1e-5);
    let single = iso.stiffness(Flank::Drive, 0.9 * g.mesh_angle());
    let double = iso.stiffness(Flank::Drive, 0.1 * g.mesh_angle());
    assert_relative_eq!(single, 256.63e6, max_relative = 1e-4);
    assert_relative_eq!(double, 449.11e6, max_relative = 1e-4);
    // the cycle mean is c_gamma_alpha b
    assert_relative_eq!(
        iso.rectangular().mean(),
        iso.mesh() * 1e9 * 0.020,
        max_relative = 1e-12
    );
}

/// Hand calculation 2: z = 20 / 40, x1 = +0.3, x2 = -0.3, alpha = 25 deg, h_fP = 1.25 m.
///
/// q' = 0.04723 + 0.15551/20 + 0.25791/40 - 0.00635*0.3 - 0.11654*0.3/20
///      - 0.00193*(-0.3) - 0.24188*(-0.3)/40 + 0.00529*0.09 + 0.00182*0.09
///    = 0.04723 + 0.0077755 + 0.00644775 - 0.001905 - 0.0017481
///      + 0.000579 + 0.0018141 + 0.0004761 + 0.0001638
///    = 0.06083315 mm um/N,  c'_th = 16.43842 N/(mm um)
/// C_B = (1 + 0.5 (1.2 - 1.25)) (1 - 0.02 (20 - 25)) = 0.975 * 1.1 = 1.0725
/// c' = 16.43842 * 0.8 * 1.0725 = 14.10417 N/(mm um)
#[test]
fn profile_shifted_pair_by_hand() {
    let g = GearGeometry::new(3e-3, 20, 40, 25f64.to_radians(), 1.0).unwrap();
    let p = GearBlank::new(0.030, 0.020)
        .unwrap()
        .with_profile_shift(0.3)
        .unwrap();
    let w = GearBlank::new(0.030, 0.040)
        .unwrap()
        .with_profile_shift(-0.3)
        .unwrap();
    let iso = Iso6336Stiffness::new(&g, [p, w], [Material::steel(); 2]).unwrap();
    let terms = [
        0.04723, 0.0077755, 0.00644775, -0.001905, -0.0017481, 0.000579, 0.0018141, 0.0004761,
        0.0001638,
    ];
    let q: f64 = terms.iter().sum();
    assert_relative_eq!(q, 0.06083315, max_relative = 1e-9);
    assert_relative_eq!(iso.theoretical_single_tooth(), 1.0 / q, max_relative = 1e-6);
    assert_relative_eq!(
        iso.theoretical_single_tooth(),
        16.43842,
        max_relative = 1e-5
    );
    assert_relative_eq!(iso.corrections()[2], 1.0725, max_relative = 1e-12);
    assert_relative_eq!(iso.single_tooth(), 14.10417, max_relative = 1e-5);
    let sigma = g.contact_ratio();
    assert_relative_eq!(
        iso.mesh(),
        14.10417 * (0.75 * sigma + 0.25),
        max_relative = 1e-5
    );
    // the shift matters: unshifted teeth are a different stiffness
    let plain = Iso6336Stiffness::new(
        &g,
        [
            GearBlank::new(0.030, 0.020).unwrap(),
            GearBlank::new(0.030, 0.040).unwrap(),
        ],
        [Material::steel(); 2],
    )
    .unwrap();
    assert!((plain.theoretical_single_tooth() / iso.theoretical_single_tooth() - 1.0).abs() > 1e-3);
}

/// The ISO curve has the coast phase of the geometry: coast at `theta` is drive at
/// `phi_c - theta`.
#[test]
fn iso_coast_flank_is_placed_by_the_coast_phase() {
    let g = GearGeometry::table1();
    let blank = GearBlank::new(0.020, 0.016).unwrap();
    let iso = Iso6336Stiffness::new(&g, [blank; 2], [Material::steel(); 2]).unwrap();
    for i in 0..50 {
        let theta = 0.013 * f64::from(i) + 1e-4;
        assert_eq!(
            iso.stiffness(Flank::Coast, theta),
            iso.stiffness(Flank::Drive, g.coast_phase() - theta)
        );
    }
}

/// Trapezoidal transitions: the rectangle's levels between the ramps (and its values
/// there, at both flanks' own phase angles), the mid-level at each jump, linear ramps, the
/// cycle mean `c_gamma_alpha b` kept (midpoint rule over 100 000 samples), no jumps left;
/// a ramp that does not fit a zone is a named error.
#[test]
fn trapezoidal_transitions_keep_the_levels_the_mean_and_the_coast_phase() {
    let g = GearGeometry::table1();
    let blank = GearBlank::new(0.020, 0.016).unwrap();
    let iso = Iso6336Stiffness::new(&g, [blank; 2], [Material::steel(); 2]).unwrap();
    let rect = iso.rectangular();
    let (kd, ks) = (rect.k_double(), rect.k_single());
    let (tm, dz, pc) = (g.mesh_angle(), g.double_contact_angle(), g.coast_phase());
    let w = 0.1 * tm;
    let k = iso.trapezoidal(w).unwrap();
    let mid = 0.5 * (kd + ks);
    assert_relative_eq!(k.stiffness(Flank::Drive, 0.0), mid, max_relative = 1e-12);
    assert_relative_eq!(k.stiffness(Flank::Drive, dz), mid, max_relative = 1e-12);
    assert_relative_eq!(
        k.stiffness(Flank::Drive, dz + w / 4.0),
        0.5 * (mid + ks),
        max_relative = 1e-12
    );
    assert_relative_eq!(
        k.stiffness(Flank::Drive, tm - w / 4.0),
        0.5 * (mid + ks),
        max_relative = 1e-12
    );
    assert!(k.jump_angles(Flank::Drive).is_empty() && k.jump_angles(Flank::Coast).is_empty());
    let n = 100_000;
    let mean = (0..n)
        .map(|i| k.stiffness(Flank::Drive, (f64::from(i) + 0.5) / f64::from(n) * tm))
        .sum::<f64>()
        / f64::from(n);
    assert_relative_eq!(mean, rect.mean(), max_relative = 1e-9);
    assert_relative_eq!(rect.mean(), iso.mesh() * 1e9 * 0.020, max_relative = 1e-12);
    for i in 0..200 {
        let theta = (f64::from(i) + 0.5) / 200.0 * tm;
        for (flank, phase) in [(Flank::Drive, theta), (Flank::Coast, pc - theta)] {
            let r = phase.rem_euclid(tm);
            let near = [0.0, dz, tm]
                .iter()
                .any(|&j| (r - j).abs() < 0.5 * w + 1e-12);
            if !near {
                assert_eq!(k.stiffness(flank, theta), rect.stiffness(flank, theta));
            }
        }
        assert_eq!(
            k.stiffness(Flank::Coast, theta),
            k.stiffness(Flank::Drive, pc - theta)
        );
    }
    for bad in [0.0, -w, f64::NAN, dz.min(tm - dz)] {
        assert!(matches!(
            iso.trapezoidal(bad),
            Err(geardyn::Error::InvalidParameter {
                name: "transition",
                ..
            })
        ));
    }
}
