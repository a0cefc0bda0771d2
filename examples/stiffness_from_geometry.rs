//! Mesh stiffness computed from the teeth (`docs/theory.md` section 10), for the paper's
//! 19/48-tooth gears (Chen, Shao & Lim 2012, Table 1; steel, 20 mm wide, bores 16 and 40
//! mm) and a 25/40-tooth, module 3 mm, 25 degree pair (30 mm wide): the potential-energy
//! (PE) and ISO 6336-1 stiffness (rectangular, and with ramps a tenth of the mesh cycle
//! wide in place of its jumps) of both flanks over two mesh cycles beside the paper's
//! rectangular model; then the paper's idling case run with the PE table (face width
//! scaled so that its cycle mean is Table 1's `K_mean`) next to the rectangle: DTE and
//! spectrum.
//!
//! Prints the contact ratios, the zone means and the ISO values; writes SVG plots and CSV
//! files under `out/stiffness_from_geometry/`.
//!
//! Run with `cargo run --release --example stiffness_from_geometry`.

#[path = "support/plot.rs"]
mod plot;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use geardyn::analysis::loaded_transmission_error;
use geardyn::signal::{Window, amplitude_spectrum};
use geardyn::{
    Flank, GearBlank, GearGeometry, GearPair, Iso6336Stiffness, Material, MeshStiffness,
    PotentialEnergyStiffness, RectangularStiffness, ReliefShape, Response, Simulation, TipRelief,
};
use plot::{Area, PlotResult};

const OUT_DIR: &str = "out/stiffness_from_geometry";
const WIDTH: u32 = 1000;
const PANEL_HEIGHT: u32 = 330;

/// A named curve: label, colour index, points.
type Curve = (String, usize, Vec<(f64, f64)>);

struct Case {
    name: &'static str,
    geometry: GearGeometry,
    blanks: [GearBlank; 2],
    rectangle: Option<RectangularStiffness>,
}

fn cases() -> Result<Vec<Case>, geardyn::Error> {
    Ok(vec![
        Case {
            name: "paper_19_48",
            geometry: GearGeometry::table1(),
            blanks: [GearBlank::new(0.020, 0.016)?, GearBlank::new(0.020, 0.040)?],
            rectangle: Some(RectangularStiffness::table1()),
        },
        Case {
            name: "other_25_40",
            geometry: GearGeometry::new(3e-3, 25, 40, 25f64.to_radians(), 1.0)?,
            blanks: [GearBlank::new(0.030, 0.030)?, GearBlank::new(0.030, 0.050)?],
            rectangle: None,
        },
    ])
}

fn panel(area: &Area, title: &str, x_desc: &str, y_desc: &str, curves: Vec<Curve>) -> PlotResult {
    let x = plot::padded_range(curves.iter().flat_map(|c| c.2.iter().map(|p| p.0)));
    let y = plot::padded_range(curves.iter().flat_map(|c| c.2.iter().map(|p| p.1)));
    let mut chart = plot::chart(area, title, x.clone(), y.clone(), 20)?;
    plot::mesh(
        &mut chart,
        x_desc,
        y_desc,
        &plot::ticks(&x, true),
        &plot::ticks(&y, false),
    )?;
    for (name, color, points) in curves {
        plot::legend_entry(&mut chart, &name, plot::series_style(color), false)?;
        plot::draw_line(&mut chart, points, plot::series_style(color), plot::linear)?;
    }
    plot::legend(&mut chart)
}

fn figure(
    name: &str,
    title: &str,
    panels: Vec<(String, &str, &str, Vec<Curve>)>,
    written: &mut Vec<PathBuf>,
) -> PlotResult {
    let path = Path::new(OUT_DIR).join(name);
    let n = panels.len() as u32;
    plot::figure(
        &path,
        (WIDTH, plot::TITLE_HEIGHT + n * PANEL_HEIGHT),
        title,
        n as usize,
        |areas| {
            for (area, (t, xd, yd, curves)) in areas.iter().zip(panels) {
                panel(area, &t, xd, yd, curves)?;
            }
            Ok(())
        },
    )?;
    written.push(path);
    Ok(())
}

/// Both flanks of PE, ISO (and the rectangle) over two mesh cycles; CSV and SVG.
fn stiffness_plots(
    case: &Case,
    written: &mut Vec<PathBuf>,
) -> Result<(), Box<dyn std::error::Error>> {
    let g = &case.geometry;
    let pe = PotentialEnergyStiffness::new(g, case.blanks, [Material::steel(); 2])?;
    let iso = Iso6336Stiffness::new(g, case.blanks, [Material::steel(); 2])?;
    // The ISO levels with ramps a tenth of the mesh cycle wide in place of the jumps
    // (`transition_fraction = 0.1` in a scenario file).
    let ramped = iso.trapezoidal(0.1 * g.mesh_angle())?;
    let (double, single, mean) = pe.means();
    println!(
        "{}: z = {}/{}, module {} mm, alpha {:.1} deg, contact ratio {:.6}",
        case.name,
        g.pinion_teeth(),
        g.gear_teeth(),
        g.module() * 1e3,
        g.pressure_angle().to_degrees(),
        g.contact_ratio()
    );
    println!(
        "  PE  means: double {double:.4e}, single {single:.4e}, cycle {mean:.4e} N/m (ratio {:.3})",
        double / single
    );
    println!(
        "  PE  body fit extrapolated: pinion {}, gear {}",
        pe.pinion_tooth().body_fit_extrapolated(),
        pe.gear_tooth().body_fit_extrapolated()
    );
    println!(
        "  ISO c'_th {:.4}, c' {:.4}, c_gamma_alpha {:.4} N/(mm um); K_d {:.4e}, K_s {:.4e}, mean {:.4e} N/m",
        iso.theoretical_single_tooth(),
        iso.single_tooth(),
        iso.mesh(),
        iso.rectangular().k_double(),
        iso.rectangular().k_single(),
        iso.rectangular().mean()
    );
    if let Some(r) = &case.rectangle {
        println!(
            "  Table 1 rectangle: K_d {:.4e}, K_s {:.4e}, mean {:.4e} N/m (ratio {:.3})",
            r.k_double(),
            r.k_single(),
            r.mean(),
            r.k_double() / r.k_single()
        );
    }
    let n = 2000;
    let tm = g.mesh_angle();
    let angles: Vec<f64> = (0..=n)
        .map(|i| 2.0 * tm * f64::from(i) / f64::from(n))
        .collect();
    let mut csv = String::from(
        "theta_p_rad,pe_drive,pe_coast,iso_drive,iso_coast,iso_ramped_drive,iso_ramped_coast,rect_drive,rect_coast\n",
    );
    for &t in &angles {
        let rect = |f| {
            case.rectangle
                .as_ref()
                .map_or(f64::NAN, |r| r.stiffness(f, t))
        };
        writeln!(
            csv,
            "{t},{},{},{},{},{},{},{},{}",
            pe.stiffness(Flank::Drive, t),
            pe.stiffness(Flank::Coast, t),
            iso.stiffness(Flank::Drive, t),
            iso.stiffness(Flank::Coast, t),
            ramped.stiffness(Flank::Drive, t),
            ramped.stiffness(Flank::Coast, t),
            rect(Flank::Drive),
            rect(Flank::Coast)
        )?;
    }
    let csv_path = Path::new(OUT_DIR).join(format!("{}_stiffness.csv", case.name));
    std::fs::write(&csv_path, csv)?;
    written.push(csv_path);
    let mut panels = Vec::new();
    for flank in Flank::BOTH {
        let curve = |m: &dyn MeshStiffness| -> Vec<(f64, f64)> {
            angles
                .iter()
                .map(|&t| (t.to_degrees(), m.stiffness(flank, t) / 1e8))
                .collect()
        };
        let mut curves = vec![
            ("potential energy".to_string(), 0, curve(&pe)),
            ("ISO 6336-1 (rectangular)".to_string(), 1, curve(&iso)),
            (
                "ISO 6336-1 (ramps of 0.1 cycle)".to_string(),
                3,
                curve(&ramped),
            ),
        ];
        if let Some(r) = &case.rectangle {
            curves.push(("paper Table 1".to_string(), 2, curve(r)));
        }
        let name = if flank == Flank::Drive {
            "drive"
        } else {
            "coast"
        };
        panels.push((
            format!("{name} flank"),
            "pinion angle [deg]",
            "K [1e8 N/m]",
            curves,
        ));
    }
    figure(
        &format!("{}_stiffness.svg", case.name),
        &format!("Mesh stiffness from the teeth: {}", case.name),
        panels,
        written,
    )?;
    Ok(())
}

/// Loaded TE and tangent stiffness over two mesh cycles with and without tip relief.
fn relief_plots(case: &Case, written: &mut Vec<PathBuf>) -> Result<(), Box<dyn std::error::Error>> {
    let g = &case.geometry;
    let pe = PotentialEnergyStiffness::new(g, case.blanks, [Material::steel(); 2])?;
    let relief = TipRelief::new(
        5e-6,
        0.2 * (g.end_of_contact() - g.start_of_contact()),
        ReliefShape::Parabolic,
    )?;
    // a line load of 300 N/mm
    let torque = 3e5 * case.blanks[0].face_width() * g.pinion_base_radius();
    let n = 500;
    let plain = loaded_transmission_error(&pe, [None, None], Flank::Drive, torque, n)?;
    let relieved =
        loaded_transmission_error(&pe, [Some(&relief), Some(&relief)], Flank::Drive, torque, n)?;
    let mean =
        |v: &[geardyn::analysis::LoadedTe]| v.iter().map(|p| p.te).sum::<f64>() / v.len() as f64;
    let ptp = |v: &[geardyn::analysis::LoadedTe]| {
        let (lo, hi) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.te), hi.max(p.te))
            });
        hi - lo
    };
    println!(
        "  loaded TE at T_p = {torque:.1} N m: unmodified mean {:.3} um, peak-to-peak {:.3} um; \
        with {:.0} um x {:.2} mm parabolic tip relief mean {:.3} um, peak-to-peak {:.3} um",
        mean(&plain) * 1e6,
        ptp(&plain) * 1e6,
        relief.amount() * 1e6,
        relief.extent() * 1e3,
        mean(&relieved) * 1e6,
        ptp(&relieved) * 1e6
    );
    let tm = g.mesh_angle();
    let two = |v: &[geardyn::analysis::LoadedTe],
               f: fn(&geardyn::analysis::LoadedTe) -> f64|
     -> Vec<(f64, f64)> {
        (0..2)
            .flat_map(|c| {
                v.iter()
                    .map(move |p| ((p.angle + f64::from(c) * tm).to_degrees(), f(p)))
            })
            .collect()
    };
    let mut csv = String::from("theta_rad,te_plain_m,te_relieved_m,k_plain,k_relieved\n");
    for (a, b) in plain.iter().zip(&relieved) {
        writeln!(
            csv,
            "{},{},{},{},{}",
            a.angle, a.te, b.te, a.stiffness, b.stiffness
        )?;
    }
    let path = Path::new(OUT_DIR).join(format!("{}_relief.csv", case.name));
    std::fs::write(&path, csv)?;
    written.push(path);
    let panels = vec![
        (
            format!("loaded TE at T_p = {torque:.1} N m"),
            "phase angle [deg]",
            "TE [um]",
            vec![
                ("unmodified".to_string(), 0, two(&plain, |p| p.te * 1e6)),
                (
                    "parabolic tip relief".to_string(),
                    1,
                    two(&relieved, |p| p.te * 1e6),
                ),
            ],
        ),
        (
            "tangent mesh stiffness (loaded pairs)".to_string(),
            "phase angle [deg]",
            "K [1e8 N/m]",
            vec![
                (
                    "unmodified".to_string(),
                    0,
                    two(&plain, |p| p.stiffness / 1e8),
                ),
                (
                    "parabolic tip relief".to_string(),
                    1,
                    two(&relieved, |p| p.stiffness / 1e8),
                ),
            ],
        ),
    ];
    figure(
        &format!("{}_relief.svg", case.name),
        &format!("Tip relief: {}", case.name),
        panels,
        written,
    )?;
    Ok(())
}

fn dte_um(r: &Response, from: f64) -> Vec<(f64, f64)> {
    r.t()
        .iter()
        .zip(r.dte())
        .filter(|(t, _)| **t >= from)
        .map(|(t, d)| (*t, d * 1e6))
        .collect()
}

/// The paper case with the PE table next to the rectangle.
fn paper_case(written: &mut Vec<PathBuf>) -> Result<(), Box<dyn std::error::Error>> {
    let g = GearGeometry::table1();
    let base = PotentialEnergyStiffness::new(&g, cases()?[0].blanks, [Material::steel(); 2])?;
    let width = 0.020 * RectangularStiffness::table1().mean() / base.means().2;
    let blanks = [GearBlank::new(width, 0.016)?, GearBlank::new(width, 0.040)?];
    let pe = PotentialEnergyStiffness::new(&g, blanks, [Material::steel(); 2])?;
    println!(
        "paper case: PE face width {:.2} mm gives cycle mean {:.4e} N/m (Table 1 K_mean {:.4e})",
        width * 1e3,
        pe.means().2,
        RectangularStiffness::table1().mean()
    );
    let sim = Simulation::new(0.2).rtol(1e-6).atol(1e-12);
    let rect = GearPair::builder().build()?.simulate(&sim)?;
    let ours = GearPair::builder().stiffness(pe).build()?.simulate(&sim)?;
    let mut csv = String::from("t_s,dte_rect_m,dte_pe_m\n");
    for i in 0..rect.len().min(ours.len()) {
        writeln!(csv, "{},{},{}", rect.t()[i], rect.dte()[i], ours.dte()[i])?;
    }
    let path = Path::new(OUT_DIR).join("paper_case_dte.csv");
    std::fs::write(&path, csv)?;
    written.push(path);
    let from = 0.1;
    let spec = |r: &Response| -> Result<Vec<(f64, f64)>, geardyn::Error> {
        let start = r.t().iter().position(|&t| t >= from).unwrap_or(0);
        let s = amplitude_spectrum(&r.dte()[start..], r.sample_rate(), Window::Hann, true)?;
        Ok(s.frequencies()
            .iter()
            .zip(s.amplitudes())
            .filter(|(f, _)| **f <= 3000.0)
            .map(|(f, a)| (*f, a * 1e6))
            .collect())
    };
    for (name, r) in [("rectangular", &rect), ("PE table", &ours)] {
        let rms = (r.dte().iter().map(|d| d * d).sum::<f64>() / r.len() as f64).sqrt();
        println!(
            "  {name}: {} drive / {} coast impacts, rms DTE {:.3} um, {} rhs evaluations",
            r.impacts_on(Flank::Drive).count(),
            r.impacts_on(Flank::Coast).count(),
            rms * 1e6,
            r.stats().rhs_evals
        );
    }
    let panels = vec![
        (
            "DTE, t > 0.1 s".to_string(),
            "t [s]",
            "DTE [um]",
            vec![
                ("rectangular (Table 1)".to_string(), 0, dte_um(&rect, from)),
                ("potential-energy table".to_string(), 1, dte_um(&ours, from)),
            ],
        ),
        (
            "DTE spectrum (Hann, t > 0.1 s)".to_string(),
            "f [Hz]",
            "amplitude [um]",
            vec![
                ("rectangular (Table 1)".to_string(), 0, spec(&rect)?),
                ("potential-energy table".to_string(), 1, spec(&ours)?),
            ],
        ),
    ];
    figure(
        "paper_case_dte.svg",
        "Paper case: PE stiffness table vs rectangular",
        panels,
        written,
    )?;
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    std::fs::create_dir_all(OUT_DIR)?;
    let mut written = Vec::new();
    for case in cases()? {
        stiffness_plots(&case, &mut written)?;
        relief_plots(&case, &mut written)?;
    }
    paper_case(&mut written)?;
    println!("wrote:");
    for p in &written {
        println!("  {}", p.display());
    }
    Ok(())
}
