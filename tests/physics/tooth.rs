//! Stiffness from the teeth: ROSS's published regression values (`petrobras/ross`,
//! `ross/tests/test_gear_element.py`, fixtures `gear_tvms` and `mesh`), and the limits of
//! the potential-energy model.

use approx::assert_relative_eq;
use geardyn::{
    DEFAULT_ZONE_POINTS, Flank, GearBlank, GearGeometry, MAX_ZONE_POINTS, Material, MeshStiffness,
    PotentialEnergyStiffness, ToothProfile, hertzian_stiffness,
};

/// ROSS's fixture: 62 teeth, module 2 mm, 20 degrees, 20 mm wide, 35 mm bore, E = 206 GPa,
/// nu = 0.3, rho = 7810 kg/m^3.
fn ross_tooth() -> ToothProfile {
    let blank = GearBlank::new(0.020, 0.035).unwrap();
    ToothProfile::new(
        2e-3,
        62,
        20f64.to_radians(),
        1.0,
        &blank,
        &Material::steel(),
    )
    .unwrap()
}

fn ross_geometry() -> GearGeometry {
    GearGeometry::new(2e-3, 62, 62, 20f64.to_radians(), 1.0).unwrap()
}

/// ROSS's printed digits agree with ours to this relative tolerance (they are the same
/// closed forms; the last digits differ by floating-point ordering).
const SAME_FORMULA: f64 = 1e-13;

#[test]
fn ross_blank_mass_and_inertias() {
    let blank = GearBlank::new(0.020, 0.035).unwrap();
    let (steel, d) = (Material::steel(), 0.124);
    assert_relative_eq!(
        blank.mass(&steel, d),
        1.7360332618790646,
        max_relative = SAME_FORMULA
    );
    assert_relative_eq!(
        blank.polar_inertia(&steel, d),
        0.0036024860225567935,
        max_relative = SAME_FORMULA
    );
    assert_relative_eq!(
        blank.diametral_inertia(&steel, d),
        0.0018591107866743656,
        max_relative = SAME_FORMULA
    );
}

#[test]
fn ross_tooth_radii_and_angles() {
    let t = ross_tooth();
    let g = ross_geometry();
    assert_relative_eq!(
        t.base_radius(),
        0.05826094248872632,
        max_relative = SAME_FORMULA
    );
    assert_relative_eq!(
        g.pinion_base_radius(),
        0.05826094248872632,
        max_relative = SAME_FORMULA
    );
    assert_relative_eq!(t.pitch_radius(), 0.062, max_relative = SAME_FORMULA);
    assert_relative_eq!(t.tip_radius(), 0.064, max_relative = SAME_FORMULA);
    assert_relative_eq!(t.root_radius(), 0.0595, max_relative = SAME_FORMULA);
    assert_relative_eq!(
        t.cutter_tip_radius(),
        0.0007599016822903686,
        max_relative = SAME_FORMULA
    );
    assert_relative_eq!(
        t.root_angle(),
        0.0456584787349235,
        max_relative = SAME_FORMULA
    );
    assert_relative_eq!(
        t.base_angle(),
        0.04023980849306058,
        max_relative = SAME_FORMULA
    );
    let (a, b) = t.fillet_constants();
    assert_relative_eq!(a, 0.0017400983177096314, max_relative = SAME_FORMULA);
    assert_relative_eq!(b, 0.0030128107986983586, max_relative = SAME_FORMULA);
    assert_relative_eq!(
        t.tip_pressure_angle(),
        0.42672233774374957,
        max_relative = SAME_FORMULA
    );
    assert_relative_eq!(
        t.start_pressure_angle(),
        0.2577380345253824,
        max_relative = SAME_FORMULA
    );
    assert!(!t.body_fit_extrapolated());
}

#[test]
fn ross_contact_ratio_and_hertz() {
    let g = ross_geometry();
    assert_relative_eq!(
        g.contact_ratio(),
        1.7897798668330458,
        max_relative = SAME_FORMULA
    );
    let steel = Material::steel();
    assert_relative_eq!(
        hertzian_stiffness(0.020, &steel, &steel),
        3555868607.9093266,
        max_relative = SAME_FORMULA
    );
}

/// ROSS's `Mesh.stiffness_range[:5]`: ROSS places the pairs linearly in pressure angle
/// from the driving tooth's involute start (`alpha_1 = alpha_c + d`, `alpha_2 = alpha_a -
/// d`, `d = i (alpha_a - alpha_c) / (cr (n - 1))`, `n = 1000`), a second pair at `d +
/// (alpha_a - alpha_c) / cr` while `d <= (cr - 1)` times that step. Our tooth compliances
/// evaluated at ROSS's angles reproduce its samples; our mesh places the pairs by the
/// kinematics instead (see `docs/validation.md`, section 11).
#[test]
fn ross_first_pe_samples_at_ross_angles() {
    let t = ross_tooth();
    let steel = Material::steel();
    let kh = hertzian_stiffness(0.020, &steel, &steel);
    let cr = ross_geometry().contact_ratio();
    let (ac, aa) = (t.start_pressure_angle(), t.tip_pressure_angle());
    let step = (aa - ac) / cr;
    let pair =
        |d: f64| 1.0 / (1.0 / kh + t.compliance(ac + d).total() + t.compliance(aa - d).total());
    let ross = [
        396622921.3581085,
        396738680.0375346,
        396854147.2919756,
        396969323.136738,
        397084207.5865779,
    ];
    for (i, &expected) in ross.iter().enumerate() {
        let d = step * i as f64 / 999.0;
        let k = pair(d) + pair(d + step);
        assert_relative_eq!(k, expected, max_relative = 1e-9);
    }
}

/// ROSS's `Mesh.stiffness` is the largest of its 1000 samples over one mesh cycle.
#[test]
fn ross_peak_mesh_stiffness_at_ross_angles() {
    let t = ross_tooth();
    let steel = Material::steel();
    let kh = hertzian_stiffness(0.020, &steel, &steel);
    let cr = ross_geometry().contact_ratio();
    let (ac, aa) = (t.start_pressure_angle(), t.tip_pressure_angle());
    let step = (aa - ac) / cr;
    let pair =
        |d: f64| 1.0 / (1.0 / kh + t.compliance(ac + d).total() + t.compliance(aa - d).total());
    let peak = (0..1000)
        .map(|i| {
            let d = step * i as f64 / 999.0;
            pair(d)
                + if d <= step * (cr - 1.0) {
                    pair(d + step)
                } else {
                    0.0
                }
        })
        .fold(0.0, f64::max);
    assert_relative_eq!(peak, 419569438.98401976, max_relative = 1e-9);
}

fn paper_blanks() -> [GearBlank; 2] {
    [
        GearBlank::new(0.020, 0.016).unwrap(),
        GearBlank::new(0.020, 0.040).unwrap(),
    ]
}

fn paper_pe() -> PotentialEnergyStiffness {
    PotentialEnergyStiffness::new(
        &GearGeometry::table1(),
        paper_blanks(),
        [Material::steel(); 2],
    )
    .unwrap()
}

/// Our own mesh of ROSS's fixture, pairs placed by the kinematics (contact from `s_a`,
/// where the mate's tip meets the flank, not from the involute start): pinned values.
#[test]
fn ross_fixture_mesh_with_kinematic_placement() {
    let g = ross_geometry();
    let blank = GearBlank::new(0.020, 0.035).unwrap();
    let k = PotentialEnergyStiffness::new(&g, [blank; 2], [Material::steel(); 2]).unwrap();
    let start = k.mesh_exact(0.0);
    let single = k.mesh_exact(0.5 * (g.double_contact_angle() + g.mesh_angle()));
    assert_relative_eq!(start, 3.861_446_8e8, max_relative = 1e-6);
    assert_relative_eq!(single, 2.208_640_9e8, max_relative = 1e-6);
}

#[test]
fn stiffness_is_linear_in_face_width() {
    let g = GearGeometry::table1();
    let wide = [
        GearBlank::new(0.040, 0.016).unwrap(),
        GearBlank::new(0.040, 0.040).unwrap(),
    ];
    let k1 = paper_pe();
    let k2 = PotentialEnergyStiffness::new(&g, wide, [Material::steel(); 2]).unwrap();
    for i in 0..10 {
        let s =
            g.start_of_contact() + (g.end_of_contact() - g.start_of_contact()) * f64::from(i) / 9.0;
        assert_relative_eq!(
            k2.single_pair(s),
            2.0 * k1.single_pair(s),
            max_relative = 1e-12
        );
    }
}

#[test]
fn identical_gears_give_a_symmetric_single_pair_curve() {
    let g = ross_geometry();
    let blank = GearBlank::new(0.020, 0.035).unwrap();
    let k = PotentialEnergyStiffness::new(&g, [blank; 2], [Material::steel(); 2]).unwrap();
    let (sa, sd) = (g.start_of_contact(), g.end_of_contact());
    for i in 0..10 {
        let u = (sd - sa) * f64::from(i) / 20.0;
        assert_relative_eq!(
            k.single_pair(sa + u),
            k.single_pair(sd - u),
            max_relative = 1e-10
        );
    }
}

#[test]
fn single_pair_curve_is_continuous_and_mesh_jumps_where_the_contact_ratio_says() {
    let k = paper_pe();
    let g = GearGeometry::table1();
    let (sa, sd) = (g.start_of_contact(), g.end_of_contact());
    let n = 2000;
    let ks: Vec<f64> = (0..=n)
        .map(|i| k.single_pair(sa + (sd - sa) * f64::from(i) / f64::from(n)))
        .collect();
    let largest_step = ks
        .windows(2)
        .map(|w| (w[1] - w[0]).abs() / w[0])
        .fold(0.0, f64::max);
    assert!(largest_step < 2e-3, "largest relative step {largest_step}");
    let dz = g.double_contact_angle();
    let eps = 1e-9;
    let (before, after) = (k.mesh_exact(dz - eps), k.mesh_exact(dz + eps));
    assert!(
        before > 1.4 * after,
        "{before} vs {after} at the end of the double zone"
    );
    let tm = g.mesh_angle();
    let (end, start) = (k.mesh_exact(tm - eps), k.mesh_exact(eps));
    assert!(start > 1.4 * end);
    // and nowhere else: inside each zone successive samples differ little
    for zone in [(eps, dz - eps), (dz + eps, tm - eps)] {
        let v: Vec<f64> = (0..=200)
            .map(|i| k.mesh_exact(zone.0 + (zone.1 - zone.0) * f64::from(i) / 200.0))
            .collect();
        assert!(v.windows(2).all(|w| (w[1] / w[0] - 1.0).abs() < 5e-3));
    }
    assert_eq!(k.jump_angles(Flank::Drive), vec![0.0, dz]);
}

/// The Hertz term alone, by hand: `k_h = pi b / (2 ((1 - nu_1^2) / E_1 + (1 - nu_2^2) /
/// E_2))`. Steel on steel, 20 mm: `pi 206e9 0.02 / (4 0.91) = 3.5558686e9 N/m` (Yang &
/// Lin's `pi E b / (4 (1 - nu^2))`); steel (`0.91 / 206e9 = 4.4174757e-12`) on aluminium
/// (`E = 70 GPa`, `nu = 0.33`: `0.8911 / 70e9 = 1.273e-11`), 20 mm: `0.0628319 /
/// 3.4295e-11 = 1.8321021e9 N/m`. In a pair the Hertz part is the same at every contact
/// point, and what is left of the pair's compliance once the two teeth's parts (evaluated
/// here at the pair's pressure angles) are taken off is exactly `1 / k_h`.
#[test]
fn hertz_term_alone_by_hand() {
    let steel = Material::steel();
    let aluminium = Material::new(70e9, 0.33, 2700.0).unwrap();
    assert_relative_eq!(
        hertzian_stiffness(0.020, &steel, &steel),
        3.555_868_6e9,
        max_relative = 1e-7
    );
    let kh = hertzian_stiffness(0.020, &steel, &aluminium);
    assert_relative_eq!(kh, 1.832_102_1e9, max_relative = 1e-7);
    assert_relative_eq!(kh, hertzian_stiffness(0.020, &aluminium, &steel));
    let g = GearGeometry::table1();
    let k = PotentialEnergyStiffness::new(&g, paper_blanks(), [steel, aluminium]).unwrap();
    assert_relative_eq!(k.hertzian(), kh, max_relative = 1e-15);
    let (sa, sd) = (g.start_of_contact(), g.end_of_contact());
    for i in 0..=8 {
        let s = sa + (sd - sa) * f64::from(i) / 8.0;
        let ap = (s / g.pinion_base_radius()).atan();
        let ag = ((g.line_of_action_length() - s) / g.gear_base_radius()).atan();
        let teeth = k.pinion_tooth().compliance(ap).total() + k.gear_tooth().compliance(ag).total();
        let hertz_alone = 1.0 / k.single_pair(s) - teeth;
        assert_relative_eq!(hertz_alone, 1.0 / kh, max_relative = 1e-9);
        assert_relative_eq!(k.pair_compliance(s).hertz, 1.0 / kh, max_relative = 1e-15);
        assert!(k.single_pair(s) < 0.5 * kh);
    }
}

/// A rigid body gives the tooth-only stiffness: without Sainsot's fillet-foundation terms
/// the pair is Hertz and both teeth's bending, shear and axial parts in series, here summed
/// from the teeth at the pair's pressure angles; the foundation part itself is Sainsot's
/// closed form `cos^2(tau) / (E b) (L* u^2 + M* u + P* (1 + Q* tan^2 tau))`, `u = u_f /
/// S_f`, evaluated by hand from the tooth's public constants.
#[test]
fn rigid_body_gives_the_tooth_only_stiffness() {
    let k = paper_pe();
    let g = GearGeometry::table1();
    let (sa, sd) = (g.start_of_contact(), g.end_of_contact());
    for i in 0..=8 {
        let s = sa + (sd - sa) * f64::from(i) / 8.0;
        let ap = (s / g.pinion_base_radius()).atan();
        let ag = ((g.line_of_action_length() - s) / g.gear_base_radius()).atan();
        let (cp, cg) = (
            k.pinion_tooth().compliance(ap),
            k.gear_tooth().compliance(ag),
        );
        let parts = k.pair_compliance(s);
        assert_eq!((parts.pinion, parts.gear), (cp, cg));
        let tooth_only = 1.0
            / (1.0 / k.hertzian()
                + cp.bending
                + cp.shear
                + cp.axial
                + cg.bending
                + cg.shear
                + cg.axial);
        assert_relative_eq!(
            parts.rigid_body_stiffness(),
            tooth_only,
            max_relative = 1e-14
        );
        assert_relative_eq!(parts.stiffness(), k.single_pair(s), max_relative = 1e-14);
        // pinned: the bodies take 49-60 % of the pair's compliance for these gears (the
        // pinion's body fit extrapolates, theta_f = 0.149 rad), so a rigid body doubles it
        let share = (cp.foundation + cg.foundation) * k.single_pair(s);
        assert!((0.45..0.65).contains(&share), "body share {share}");
        for (tooth, alpha, c) in [(k.pinion_tooth(), ap, cp), (k.gear_tooth(), ag, cg)] {
            let tau = alpha.tan() - tooth.base_angle();
            let y = tooth.base_radius() * (alpha.tan() * tau.sin() + tau.cos());
            let u = (y - tooth.root_radius()) / (2.0 * tooth.root_radius() * tooth.root_angle());
            let [l, m, p, q] = tooth.body_coefficients();
            let by_hand = tau.cos().powi(2) / (206e9 * 0.020)
                * (l * u * u + m * u + p * (1.0 + q * tau.tan().powi(2)));
            assert_relative_eq!(c.foundation, by_hand, max_relative = 1e-12);
        }
    }
}

fn coast_is_drive_shifted(geometry: &GearGeometry, blanks: [GearBlank; 2]) {
    let k = PotentialEnergyStiffness::new(geometry, blanks, [Material::steel(); 2]).unwrap();
    let (tm, pc) = (geometry.mesh_angle(), geometry.coast_phase());
    for i in 0..97 {
        let theta = tm * (f64::from(i) / 37.0 - 1.3);
        let coast = k.stiffness(Flank::Coast, theta);
        assert_relative_eq!(
            coast,
            k.stiffness(Flank::Drive, pc - theta),
            max_relative = 1e-12
        );
        // and it is what the teeth give at the coast contact points, to table accuracy
        let exact = k.mesh_exact(geometry.flank_angle(Flank::Coast, theta));
        assert_relative_eq!(coast, exact, max_relative = 1e-4);
    }
}

#[test]
fn coast_curve_is_the_drive_curve_shifted_by_the_coast_phase() {
    coast_is_drive_shifted(&GearGeometry::table1(), paper_blanks());
    let other = GearGeometry::new(3e-3, 25, 40, 25f64.to_radians(), 1.0).unwrap();
    let blanks = [
        GearBlank::new(0.030, 0.030).unwrap(),
        GearBlank::new(0.030, 0.050).unwrap(),
    ];
    coast_is_drive_shifted(&other, blanks);
}

/// One interpolating polynomial per zone at its Chebyshev-Lobatto points: the error falls
/// geometrically with the points. Stated accuracy (`PotentialEnergyStiffness::with_points`),
/// for the paper's gears: 8 points per zone below `1e-6` relative, the default 10 below
/// `5e-8`, 14 below `1e-9`; and 4 points are not enough for `1e-5` (the bound bites).
#[test]
fn table_accuracy_against_the_integrals() {
    let g = GearGeometry::table1();
    let (tm, dz) = (g.mesh_angle(), g.double_contact_angle());
    let worst_error = |points: usize| {
        let k = PotentialEnergyStiffness::with_points(
            &g,
            paper_blanks(),
            [Material::steel(); 2],
            points,
        )
        .unwrap();
        (0..1000)
            .map(|i| {
                let theta = (f64::from(i) + 0.5) / 1000.0 * tm;
                if (theta - dz).abs() < 1e-6 {
                    return 0.0;
                }
                (k.stiffness(Flank::Drive, theta) / k.mesh_exact(theta) - 1.0).abs()
            })
            .fold(0.0, f64::max)
    };
    for (points, bound) in [(8, 1e-6), (DEFAULT_ZONE_POINTS, 5e-8), (14, 1e-9)] {
        let worst = worst_error(points);
        assert!(
            worst < bound,
            "{points} points: worst relative error {worst}"
        );
    }
    assert!(worst_error(4) > 1e-5);
    assert_eq!(paper_pe().points(), DEFAULT_ZONE_POINTS);
    for points in [1, MAX_ZONE_POINTS + 1] {
        let e = PotentialEnergyStiffness::with_points(
            &g,
            paper_blanks(),
            [Material::steel(); 2],
            points,
        );
        assert!(matches!(
            e,
            Err(geardyn::Error::InvalidParameter { name: "points", .. })
        ));
    }
}

#[test]
fn paper_gears_levels_next_to_table1() {
    let k = paper_pe();
    let (double, single, mean) = k.means();
    eprintln!(
        "PAPERMEANS {double:.6e} {single:.6e} {mean:.6e} ratio {:.4}",
        double / single
    );
    // the paper's finite-element levels have K_d / K_s = 10.3 / 6.2 = 1.66
    assert!((1.5..1.9).contains(&(double / single)));
}

#[test]
fn bad_tooth_input_is_a_named_error() {
    let name = |e: geardyn::Error| match e {
        geardyn::Error::InvalidParameter { name, .. } => name,
        other => panic!("unexpected {other}"),
    };
    assert_eq!(name(GearBlank::new(0.0, 0.01).unwrap_err()), "face_width");
    assert_eq!(name(GearBlank::new(-0.01, 0.01).unwrap_err()), "face_width");
    assert_eq!(
        name(Material::new(2e11, 0.5, 7800.0).unwrap_err()),
        "poisson_ratio"
    );
    assert_eq!(
        name(Material::new(2e11, 0.0, 7800.0).unwrap_err()),
        "poisson_ratio"
    );
    assert_eq!(
        name(Material::new(2e11, -0.1, 7800.0).unwrap_err()),
        "poisson_ratio"
    );
    // the pinion's root circle is 33 mm across
    let big_bore = [
        GearBlank::new(0.02, 0.034).unwrap(),
        GearBlank::new(0.02, 0.04).unwrap(),
    ];
    let e =
        PotentialEnergyStiffness::new(&GearGeometry::table1(), big_bore, [Material::steel(); 2]);
    assert_eq!(name(e.unwrap_err()), "bore_diameter");
}

mod relief {
    use super::*;
    use geardyn::analysis::loaded_transmission_error;
    use geardyn::{ReliefShape, TipRelief};

    #[test]
    fn unmodified_loaded_te_is_force_over_stiffness() {
        let k = paper_pe();
        let g = GearGeometry::table1();
        let torque = 20.0;
        let f = torque / g.pinion_base_radius();
        let te = loaded_transmission_error(&k, [None, None], Flank::Drive, torque, 200).unwrap();
        assert_eq!(te.len(), 200);
        for p in &te {
            assert_relative_eq!(p.te, f / k.mesh_exact(p.angle), max_relative = 1e-12);
            assert_relative_eq!(p.stiffness, k.mesh_exact(p.angle), max_relative = 1e-12);
        }
    }

    #[test]
    fn tip_relief_softens_the_mesh_entry_and_raises_the_loaded_te() {
        let k = paper_pe();
        let g = GearGeometry::table1();
        let relief = TipRelief::new(10e-6, 1.0e-3, ReliefShape::Linear).unwrap();
        let reliefs = [Some(&relief), Some(&relief)];
        // light load: the entering pair (gear tip relieved 10 um) carries nothing yet
        let light = loaded_transmission_error(&k, reliefs, Flank::Drive, 5.0, 100).unwrap();
        let plain = loaded_transmission_error(&k, [None, None], Flank::Drive, 5.0, 100).unwrap();
        assert_eq!(light[0].loaded_pairs, 1);
        assert_eq!(plain[0].loaded_pairs, 2);
        assert!(light[0].stiffness < 0.7 * plain[0].stiffness);
        assert!(light[0].te > plain[0].te);
        // mid single zone, outside both reliefs' extents: unchanged
        let mid = 80;
        let s = g.contact_pairs(light[mid].angle).positions()[0];
        assert!(s - g.start_of_contact() > 1e-3 && g.end_of_contact() - s > 1e-3);
        assert_relative_eq!(light[mid].te, plain[mid].te, max_relative = 1e-12);
        // heavy load: every pair loaded, delta = (F + sum k e) / sum k
        let heavy = loaded_transmission_error(&k, reliefs, Flank::Drive, 2000.0, 100).unwrap();
        assert_eq!(heavy[0].loaded_pairs, 2);
        let pos = g.contact_pairs(0.0);
        let (s0, s1) = (pos.positions()[0], pos.positions()[1]);
        let f = 2000.0 / g.pinion_base_radius();
        let (k0, k1) = (k.single_pair(s0), k.single_pair(s1));
        let e0 = relief.deviation(s0 - g.start_of_contact());
        let e1 = relief.deviation(g.end_of_contact() - s1);
        assert_relative_eq!(
            heavy[0].te,
            (f + k0 * e0 + k1 * e1) / (k0 + k1),
            max_relative = 1e-12
        );
    }

    #[test]
    fn a_relief_longer_than_the_profile_is_a_named_error() {
        let k = paper_pe();
        let long = TipRelief::new(10e-6, 0.02, ReliefShape::Parabolic).unwrap();
        match loaded_transmission_error(&k, [Some(&long), None], Flank::Drive, 5.0, 10) {
            Err(geardyn::Error::InvalidParameter { name, .. }) => assert_eq!(name, "relief_extent"),
            other => panic!("expected relief_extent, got {other:?}"),
        }
        assert!(TipRelief::new(-1e-6, 1e-3, ReliefShape::Linear).is_err());
    }
}
