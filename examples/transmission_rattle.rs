//! Idle rattle of a manual transmission's countershaft.
//!
//! Models a five-speed-style countershaft: the engine drives the input shaft at 800 rpm
//! idle with a speed fluctuation at the firing frequency of a four-cylinder engine
//! (26.7 Hz); the input constant-mesh pair (21/37 teeth) carries the countershaft's drag
//! (oil churning, bearings), and three unselected speed pairs on the countershaft drive
//! loose gears that idle on the main shaft with their own backlash (40 um), drag and
//! meshing phase. As the fluctuation amplitude rises, the loose gears leave their drive
//! flanks one after the other and rattle. The example prints per-mesh rattle metrics for
//! each amplitude and which mesh rattles first, and draws every mesh's dynamic
//! transmission error (DTE) and its spectrum with the train's natural frequencies.
//!
//! ```sh
//! cargo run --release --example transmission_rattle
//! ```
//!
//! Writes under `out/transmission_rattle/`: `metrics.csv` (one row per
//! amplitude and mesh), `modes.csv`, `campbell.csv`, `dte.svg` and `spectra.svg`, and the
//! per-mesh responses of the largest amplitude, `mesh_<name>.csv`.

#[path = "support/plot.rs"]
mod plot;
#[path = "support/transmission.rs"]
mod transmission;

use std::path::Path;

use geardyn::analysis::RattleMetrics;
use geardyn::pair::Linearization;
use geardyn::signal::SpectrumAnalyzer;
use geardyn::train::{GearTrain, TrainResponse, campbell};
use geardyn::{Flank, Simulation};
use plotters::prelude::IntoLogRange;
use transmission::{FIRING_HZ, transmission};

/// Fluctuation amplitudes of the engine speed [rad/s^2].
const AMPLITUDES: [f64; 9] = [10.0, 25.0, 50.0, 100.0, 200.0, 400.0, 800.0, 1600.0, 3200.0];
/// Simulated time and the transient left out [s].
const T_END: f64 = 0.4;
const T_FROM: f64 = 0.1;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = Path::new("out/transmission_rattle");
    std::fs::create_dir_all(dir)?;
    let started = std::time::Instant::now();
    let names = transmission(0.0)?
        .mesh_names()
        .iter()
        .map(|s| s.to_string())
        .collect::<Vec<_>>();
    let mut csv = csv::Writer::from_path(dir.join("metrics.csv"))?;
    csv.write_record([
        "amplitude_rad_s2",
        "mesh",
        "drive_impacts",
        "coast_impacts",
        "impacts_per_cycle",
        "side_changes",
        "rattle_index_rad_s2",
        "coast_contact_fraction",
    ])?;
    let mut first: Vec<Option<f64>> = vec![None; names.len()];
    let mut last = None;
    println!("amplitude   mesh      impacts d/c   per cycle   side changes   rattle index");
    for &a in &AMPLITUDES {
        let train = transmission(a)?;
        let r = train.simulate(&Simulation::new(T_END).sample_rate(20e3))?;
        for (m, name) in names.iter().enumerate() {
            let metrics =
                RattleMetrics::new(r.mesh(m), train.mesh_impact_mass(m), FIRING_HZ, T_FROM)?;
            let rattles = metrics.impacts[1] > 0;
            if rattles && first[m].is_none() {
                first[m] = Some(a);
            }
            println!(
                "{a:7.0}     {name:8}  {:5} / {:<5}  {:8.2}   {:8}      {:10.1}",
                metrics.impacts[0],
                metrics.impacts[1],
                metrics.total_impacts_per_cycle(),
                metrics.side_changes,
                metrics.rattle_index
            );
            csv.write_record([
                a.to_string(),
                name.clone(),
                metrics.impacts[0].to_string(),
                metrics.impacts[1].to_string(),
                metrics.total_impacts_per_cycle().to_string(),
                metrics.side_changes.to_string(),
                metrics.rattle_index.to_string(),
                metrics.contact_fraction[1].to_string(),
            ])?;
        }
        last = Some((train, r));
    }
    csv.flush()?;
    let mut order: Vec<usize> = (0..names.len()).collect();
    order.sort_by(|&i, &j| {
        first[i]
            .unwrap_or(f64::INFINITY)
            .total_cmp(&first[j].unwrap_or(f64::INFINITY))
    });
    println!("rattle onset (first coast-flank impact after the transient), first to last:");
    for &m in &order {
        match first[m] {
            Some(a) => println!("  {:8} at A = {a} rad/s^2", names[m]),
            None => println!(
                "  {:8} does not rattle up to A = {} rad/s^2",
                names[m],
                AMPLITUDES[AMPLITUDES.len() - 1]
            ),
        }
    }
    let (train, response) = last.expect("at least one amplitude");
    for (m, name) in names.iter().enumerate() {
        response
            .mesh(m)
            .write_csv(dir.join(format!("mesh_{name}.csv")))?;
    }
    let natural = modes(&train, dir)?;
    plot_dte(&train, &response, &dir.join("dte.svg"))?;
    plot_spectra(&train, &response, &natural, &dir.join("spectra.svg"))?;
    println!(
        "done in {:.1} s; wrote metrics.csv, modes.csv, campbell.csv, dte.svg, spectra.svg and mesh_*.csv to {}",
        started.elapsed().as_secs_f64(),
        dir.display()
    );
    Ok(())
}

/// The train's modes with every mesh closed on its drive flank (the loaded state), written
/// to `modes.csv`, and a Campbell table of the mesh orders 1-3 over 500-3000 rpm.
fn modes(train: &GearTrain, dir: &Path) -> Result<Vec<f64>, Box<dyn std::error::Error>> {
    let at = vec![Linearization::closed(Flank::Drive); train.mesh_count()];
    let modes = train.modes(&at, false)?;
    let mut csv = csv::Writer::from_path(dir.join("modes.csv"))?;
    csv.write_record(["mode", "frequency_hz", "damping_ratio"])?;
    println!("natural frequencies (all meshes closed on the drive flank):");
    for (i, m) in modes.modes.iter().enumerate() {
        let zeta = m.damping_ratio.map_or(String::new(), |z| format!("{z:.4}"));
        csv.write_record([i.to_string(), m.frequency.to_string(), zeta.clone()])?;
        if m.frequency < 6000.0 {
            println!("  {:8.1} Hz  zeta = {zeta}", m.frequency);
        }
    }
    csv.flush()?;
    let speeds: Vec<f64> = (0..=50)
        .map(|i| (500.0 + 50.0 * i as f64) * std::f64::consts::PI / 30.0)
        .collect();
    let table = campbell(train, &modes, &speeds, 3)?;
    let mut csv = csv::Writer::from_path(dir.join("campbell.csv"))?;
    csv.write_record(["mesh", "order", "mode_hz", "crossing_rpm"])?;
    for c in &table.crossings {
        csv.write_record([
            train.mesh_names()[c.mesh].to_string(),
            c.order.to_string(),
            c.frequency.to_string(),
            (c.speed * 30.0 / std::f64::consts::PI).to_string(),
        ])?;
    }
    csv.flush()?;
    Ok(table.natural)
}

/// Every mesh's DTE over the last 0.1 s, with the backlash limits.
fn plot_dte(train: &GearTrain, r: &TrainResponse, path: &Path) -> plot::PlotResult {
    let n = train.mesh_count();
    let title = format!(
        "DTE of every mesh, A = {} rad/s²",
        AMPLITUDES[AMPLITUDES.len() - 1]
    );
    plot::figure(path, (960, 220 * n as u32 + 40), &title, n, |panels| {
        for (m, area) in panels.iter().enumerate() {
            let mesh = r.mesh(m);
            let eta = train.mesh_pair(m).half_backlash() * 1e6;
            let start = mesh.t().iter().position(|&t| t >= T_END - 0.1).unwrap_or(0);
            let points: Vec<(f64, f64)> = mesh.t()[start..]
                .iter()
                .zip(&mesh.dte()[start..])
                .map(|(&t, &d)| (t, d * 1e6))
                .collect();
            let x = (T_END - 0.1)..T_END;
            let y = plot::padded_range(points.iter().map(|p| p.1).chain([-eta, eta]));
            let mut chart = plot::chart(
                area,
                &format!("mesh {}", train.mesh_names()[m]),
                x.clone(),
                y.clone(),
                20,
            )?;
            plot::mesh(
                &mut chart,
                "t [s]",
                "DTE [µm]",
                &plot::ticks(&x, true),
                &plot::ticks(&y, false),
            )?;
            plot::draw_line(&mut chart, points, plot::series_style(0), plot::linear)?;
            for level in [eta, -eta] {
                plot::draw_level(&mut chart, level, plot::line_style(plot::REFERENCE, 1.0))?;
            }
        }
        Ok(())
    })
}

/// Every mesh's DTE amplitude spectrum (after the transient) with the train's natural
/// frequencies as dashed lines.
fn plot_spectra(
    train: &GearTrain,
    r: &TrainResponse,
    natural: &[f64],
    path: &Path,
) -> plot::PlotResult {
    let n = train.mesh_count();
    let f_max = 4000.0;
    plot::figure(
        path,
        (960, 220 * n as u32 + 40),
        "DTE spectra and the train's natural frequencies (dashed)",
        n,
        |panels| {
            for (m, area) in panels.iter().enumerate() {
                let mesh = r.mesh(m);
                let start = mesh.t().iter().position(|&t| t >= T_FROM).unwrap_or(0);
                let spectrum =
                    SpectrumAnalyzer::new().analyze(&mesh.dte()[start..], mesh.sample_rate())?;
                let points: Vec<(f64, f64)> = spectrum
                    .frequencies()
                    .iter()
                    .zip(spectrum.amplitudes())
                    .filter(|(f, a)| **f > 0.0 && **f <= f_max && **a > 0.0)
                    .map(|(&f, &a)| (f, a * 1e6))
                    .collect();
                let top = points.iter().fold(1e-6_f64, |m, p| m.max(p.1)) * 2.0;
                let x = 0.0..f_max;
                let y = (top * 1e-6)..top;
                let mut chart = plot::chart(
                    area,
                    &format!("mesh {}", train.mesh_names()[m]),
                    x.clone(),
                    y.log_scale(),
                    20,
                )?;
                plot::mesh(
                    &mut chart,
                    "frequency [Hz]",
                    "DTE amplitude [µm]",
                    &plot::ticks(&x, true),
                    &plot::decade_ticks,
                )?;
                plot::draw_line(&mut chart, points, plot::series_style(0), f64::log10)?;
                for &f in natural.iter().filter(|f| **f < f_max) {
                    chart.draw_series(plotters::prelude::DashedLineSeries::new(
                        [(f, top * 1e-6), (f, top)],
                        plot::px(6),
                        plot::px(4),
                        plot::line_style(plot::COLORS[3], 1.0),
                    ))?;
                }
            }
            Ok(())
        },
    )
}
