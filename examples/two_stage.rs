//! A two-stage reduction gearbox with a torsionally compliant intermediate shaft.
//!
//! Models an input pinion (19 teeth) driven at a constant 1500 rpm, meshing with a 48-tooth
//! wheel on an intermediate shaft; a torsional shaft segment (2e4 N m/rad) joins that
//! wheel to the second-stage pinion (23 teeth), which drives the 61-tooth output gear
//! against a constant load of 40 N m. Both meshes have the time-varying, asymmetric
//! rectangular stiffness of their contact ratio; the gears sit on bearings of their own.
//! The example prints the mean and fluctuation of both stages' mesh forces and how much of
//! the first stage's mesh frequency appears in the second stage's force, with the first
//! stage's stiffness time-varying and, for comparison, held at its mean: the stiffness
//! jumps of stage 1 travel through the shaft into stage 2.
//!
//! ```sh
//! cargo run --release --example two_stage
//! ```
//!
//! Writes under `out/two_stage/`: `stage1.csv`, `stage2.csv` (the
//! meshes' responses) and `forces.svg` (both stages' drive-flank forces over a few mesh
//! cycles of stage 1, with its stiffness jumps marked).

#[path = "support/plot.rs"]
mod plot;

use std::f64::consts::PI;
use std::path::Path;

use geardyn::signal::SpectrumAnalyzer;
use geardyn::train::{Body, GearTrain, Mesh, Segment, Shaft, TrainResponse};
use geardyn::{ConstantStiffness, GearGeometry, PrescribedMotion, Simulation};

const RPM: f64 = 1500.0;
const T_END: f64 = 0.25;
const T_FROM: f64 = 0.1;

fn gearbox(time_varying_stage1: bool) -> geardyn::Result<GearTrain> {
    let alpha = 20f64.to_radians();
    let g1 = GearGeometry::new(2e-3, 19, 48, alpha, 1.0)?;
    let g2 = GearGeometry::new(3e-3, 23, 61, alpha, 1.0)?;
    let mut stage1 = Mesh::new("input", "wheel1")
        .name_as("stage1")
        .geometry(g1.clone())
        .centre_line_angle(0.0);
    if !time_varying_stage1 {
        let k_mean = geardyn::RectangularStiffness::new(&g1, 10.3e8, 6.2e8)?.mean();
        stage1 = stage1.stiffness(ConstantStiffness::new(k_mean)?);
    }
    GearTrain::builder()
        .body(Body::new("input", 1e-4).lateral(0.5, 1e8, 200.0))
        .body(
            Body::new("wheel1", 2.3e-3)
                .lateral(1.2, 1e8, 200.0)
                .viscous_drag(2e-3),
        )
        .body(Body::new("pinion2", 6e-4).lateral(1.0, 1e8, 200.0))
        .body(
            Body::new("output", 2e-2)
                .lateral(4.0, 2e8, 400.0)
                .drag_torque(40.0)
                .viscous_drag(1e-2),
        )
        .shaft(Shaft::new("wheel1").then(
            Segment::Torsional {
                stiffness: 2e4,
                damping: 0.5,
            },
            "pinion2",
        ))
        .mesh(stage1)
        .mesh(
            Mesh::new("pinion2", "output")
                .name_as("stage2")
                .geometry(g2)
                .centre_line_angle(0.4 * PI),
        )
        .drive(
            "input",
            PrescribedMotion::new(RPM * PI / 30.0, 0.0, 1.0, 0.0)?,
        )
        .build()
}

/// Mean and standard deviation of `x`.
fn mean_std(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    (
        mean,
        (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt(),
    )
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = Path::new("out/two_stage");
    std::fs::create_dir_all(dir)?;
    let sim = Simulation::new(T_END).sample_rate(100e3);
    let mut runs = Vec::new();
    for varying in [true, false] {
        let train = gearbox(varying)?;
        let r = train.simulate(&sim)?;
        let f_mesh1 = train.mesh_frequency_per_drive_speed(0) * RPM * PI / 30.0;
        let f_mesh2 = train.mesh_frequency_per_drive_speed(1) * RPM * PI / 30.0;
        let label = if varying {
            "stage-1 stiffness time-varying"
        } else {
            "stage-1 stiffness at its mean"
        };
        println!("{label}: mesh frequencies {f_mesh1:.1} Hz (stage 1), {f_mesh2:.1} Hz (stage 2)");
        for m in 0..2 {
            let mesh = r.mesh(m);
            let start = mesh.t().iter().position(|&t| t >= T_FROM).unwrap_or(0);
            let force = &mesh.force_drive()[start..];
            let (mean, std) = mean_std(force);
            let spectrum = SpectrumAnalyzer::new().analyze(force, mesh.sample_rate())?;
            let at1 = spectrum.band_amplitude(0.95 * f_mesh1, 1.05 * f_mesh1)?;
            let at2 = spectrum.band_amplitude(0.95 * f_mesh2, 1.05 * f_mesh2)?;
            println!(
                "  stage {}: force {mean:8.1} N mean, {std:6.1} N rms fluctuation; amplitude {at1:6.2} N at the stage-1 mesh frequency, {at2:6.2} N at stage 2's",
                m + 1
            );
        }
        runs.push((train, r));
    }
    let (train, r) = &runs[0];
    r.mesh(0).write_csv(dir.join("stage1.csv"))?;
    r.mesh(1).write_csv(dir.join("stage2.csv"))?;
    plot_forces(train, r, &dir.join("forces.svg"))?;
    println!(
        "wrote stage1.csv, stage2.csv and forces.svg to {}",
        dir.display()
    );
    Ok(())
}

/// Both stages' drive-flank forces over 8 ms after the transient, with the sample times at
/// which stage 1's drive-flank stiffness jumps as dashed lines.
fn plot_forces(train: &GearTrain, r: &TrainResponse, path: &Path) -> plot::PlotResult {
    let (t0, t1) = (0.2, 0.208);
    plot::figure(
        path,
        (960, 640),
        "Drive-flank forces; dashed: stage-1 stiffness jumps",
        2,
        |panels| {
            let s1 = r.mesh(0);
            let jumps: Vec<f64> = (1..s1.len())
                .filter(|&i| {
                    s1.t()[i] >= t0 && s1.t()[i] <= t1 && s1.k_drive()[i] != s1.k_drive()[i - 1]
                })
                .map(|i| s1.t()[i])
                .collect();
            for (m, area) in panels.iter().enumerate() {
                let mesh = r.mesh(m);
                let points: Vec<(f64, f64)> = mesh
                    .t()
                    .iter()
                    .zip(mesh.force_drive())
                    .filter(|(t, _)| **t >= t0 && **t <= t1)
                    .map(|(&t, &f)| (t * 1e3, f))
                    .collect();
                let x = (t0 * 1e3)..(t1 * 1e3);
                let y = plot::padded_range(points.iter().map(|p| p.1));
                let mut chart = plot::chart(area, train.mesh_names()[m], x.clone(), y.clone(), 20)?;
                plot::mesh(
                    &mut chart,
                    "t [ms]",
                    "drive-flank force [N]",
                    &plot::ticks(&x, true),
                    &plot::ticks(&y, false),
                )?;
                plot::draw_line(&mut chart, points, plot::series_style(m), plot::linear)?;
                for &t in &jumps {
                    chart.draw_series(plotters::prelude::DashedLineSeries::new(
                        [(t * 1e3, y.start), (t * 1e3, y.end)],
                        plot::px(6),
                        plot::px(4),
                        plot::line_style(plot::REFERENCE, 1.0),
                    ))?;
                }
            }
            Ok(())
        },
    )
}
