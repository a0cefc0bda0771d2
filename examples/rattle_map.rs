//! Rattle map: where and how hard the idling gear rattles over the excitation range.
//!
//! Models the paper's spur pair (Chen, Shao & Lim 2012, Table 1: 19/48 teeth, module
//! 2 mm, 40 um backlash, time-varying stiffness, no tooth friction) idling at 1000 rpm
//! while the pinion's speed fluctuates with `thetaddot_p = A sin(2 pi f_e t)`, over a grid
//! of excitation frequencies f_e (10 to 100 Hz) and amplitudes A (0 to 1000 rad/s^2). For
//! each point the run's transient is left out and the rest reduced to rattle metrics:
//! impacts per excitation cycle (both flanks) and the rattle index, the RMS of the gear's
//! angular acceleration. Both are drawn as heat maps with the closed-form rattle threshold
//! `A_crit(f_e) = C_s Omega / sqrt(J_g^2 + (C_s / w)^2)` over them: below the line the
//! drive flank stays loaded and nothing hits.
//!
//! ```sh
//! cargo run --release --example rattle_map
//! ```
//!
//! Writes `out/rattle_map/rattle_map.svg` (drawn with `plotters`) and
//! `out/rattle_map/rattle_map.csv` (one row of metrics per grid point, with its index).
//!
//! On a job array, each job runs one shard of the grid and a last step merges them into
//! the same table (see `docs/cluster.md`):
//!
//! ```sh
//! cargo run --release --example rattle_map -- --shard 0/4   # ... up to 3/4; or from
//! #   SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT when run without arguments
//! cargo run --release --example rattle_map -- --merge       # -> rattle_map.csv, .svg
//! ```

#[path = "support/plot.rs"]
mod plot;

use std::f64::consts::PI;
use std::time::Instant;

use geardyn::analysis::{RattleMetrics, rattle_metrics};
use geardyn::sweep::{Grid, Parallelism, Shard, linspace, merge_shards, sweep};
use geardyn::{CoulombFriction, GearPair, PrescribedMotion, Simulation};
use indicatif::{ProgressBar, ProgressStyle};
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// Excitation frequencies [Hz] and amplitudes [rad/s^2] of the grid.
const F_MIN: f64 = 10.0;
const F_MAX: f64 = 100.0;
const FREQUENCIES: usize = 19;
const A_MAX: f64 = 1000.0;
const AMPLITUDES: usize = 21;
/// Transient left out [s], and the analysed window: at least this long [s] and this many
/// excitation periods.
const TRANSIENT: f64 = 0.15;
const MIN_WINDOW: f64 = 0.2;
const MIN_WINDOW_PERIODS: f64 = 4.0;
/// Mean pinion speed [rpm].
const RPM: f64 = 1000.0;

fn build(f_e: f64, a: f64) -> geardyn::Result<GearPair> {
    GearPair::builder()
        .friction(CoulombFriction::none())
        .drive(PrescribedMotion::new(RPM * PI / 30.0, a, f_e, 0.0)?)
        .build()
}

/// What one invocation does.
enum Mode {
    /// Every point, then the table and the figure.
    Whole,
    /// One shard of a job array: its rows only, to `shards/`.
    Shard(Shard),
    /// The shards' rows joined into the table and the figure.
    Merge,
}

fn mode() -> Result<Mode, Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let strs: Vec<&str> = args.iter().map(String::as_str).collect();
    Ok(match strs.as_slice() {
        [] => match Shard::from_slurm_env()? {
            Some(shard) => Mode::Shard(shard),
            None => Mode::Whole,
        },
        ["--shard", k_n] => Mode::Shard(k_n.parse()?),
        ["--merge"] => Mode::Merge,
        _ => {
            eprintln!("usage: rattle_map [--shard K/N | --merge]");
            eprintln!("  --shard K/N  run shard K (0-based) of N and write its rows to {SHARDS}/");
            eprintln!("               (default from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT)");
            eprintln!("  --merge      join the shards' rows into rattle_map.csv and the figure");
            std::process::exit(2);
        }
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::path::Path::new("out/rattle_map");
    std::fs::create_dir_all(dir)?;
    let frequencies = linspace(F_MIN, F_MAX, FREQUENCIES)?;
    let amplitudes = linspace(0.0, A_MAX, AMPLITUDES)?;
    let grid = Grid::new()
        .axis("f_e", frequencies.clone())
        .axis("A", amplitudes.clone());
    let rows = match mode()? {
        Mode::Shard(shard) if !shard.is_whole() => {
            let rows = run(&grid, shard)?;
            let shards = dir.join(SHARDS);
            std::fs::create_dir_all(&shards)?;
            let path = shards.join(format!(
                "rattle_map.{}-of-{}.csv",
                shard.index(),
                shard.count()
            ));
            write_rows(&path, &rows)?;
            println!(
                "wrote {} ({} of {} points)",
                path.display(),
                rows.len(),
                grid.len()
            );
            return Ok(());
        }
        Mode::Whole | Mode::Shard(_) => run(&grid, Shard::default())?,
        Mode::Merge => read_shards(&dir.join(SHARDS), grid.len())?,
    };
    let csv_path = dir.join("rattle_map.csv");
    write_rows(&csv_path, &rows)?;
    println!("wrote {}", csv_path.display());
    let svg_path = dir.join("rattle_map.svg");
    draw(&svg_path, &frequencies, &amplitudes, &rows)?;
    println!("wrote {}", svg_path.display());
    Ok(())
}

/// Folder of the shards' rows, under the output folder.
const SHARDS: &str = "shards";

/// The rows of `shard`'s points, in point order.
fn run(grid: &Grid, shard: Shard) -> Result<Vec<Row>, Box<dyn std::error::Error>> {
    let indices: Vec<usize> = shard.indices(grid.len()).collect();
    let parallelism = Parallelism::available();
    eprintln!(
        "rattle_map: shard {shard}, {} of {} points on {} thread(s)",
        indices.len(),
        grid.len(),
        parallelism.threads()
    );
    let started = Instant::now();
    let bar = ProgressBar::new(indices.len() as u64).with_style(ProgressStyle::with_template(
        "  {bar:40} {pos}/{len} points, {elapsed}, about {eta} left",
    )?);
    // Called from the sweep's threads, one call at a time.
    let progress = |done: usize, _total: usize| bar.set_position(done as u64);
    let results = sweep(&indices, parallelism, &progress, |&i| {
        let p = grid.point(i).expect("shard indices lie in the grid");
        let (f_e, a) = (p[0], p[1]);
        let pair = build(f_e, a)?;
        let window = MIN_WINDOW.max(MIN_WINDOW_PERIODS / f_e);
        let metrics = rattle_metrics(&pair, &Simulation::new(TRANSIENT + window), TRANSIENT)?;
        Ok::<_, geardyn::Error>(Row::new(i, f_e, a, pair.rattle_threshold()?, &metrics))
    });
    bar.finish_and_clear();
    println!(
        "{} points in {:.1} s",
        indices.len(),
        started.elapsed().as_secs_f64()
    );
    Ok(results.into_iter().collect::<geardyn::Result<Vec<Row>>>()?)
}

fn write_rows(path: &std::path::Path, rows: &[Row]) -> Result<(), Box<dyn std::error::Error>> {
    let mut csv = csv::Writer::from_path(path)?;
    for row in rows {
        csv.serialize(row)?;
    }
    csv.flush()?;
    Ok(())
}

/// Every shard file in `dir`, merged into point order (each point exactly once).
fn read_shards(
    dir: &std::path::Path,
    total: usize,
) -> Result<Vec<Row>, Box<dyn std::error::Error>> {
    let mut rows = Vec::with_capacity(total);
    let mut files = 0;
    for entry in std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))? {
        let path = entry?.path();
        if path.extension().is_some_and(|e| e == "csv") {
            for row in csv::Reader::from_path(&path)?.deserialize::<Row>() {
                let row = row?;
                rows.push((row.point, row));
            }
            files += 1;
        }
    }
    eprintln!(
        "rattle_map: merging {} rows from {files} shard file(s) in {}",
        rows.len(),
        dir.display()
    );
    Ok(merge_shards(rows, total)?)
}

/// The figure: both metrics as heat maps with the closed-form threshold over them.
fn draw(
    svg_path: &std::path::Path,
    frequencies: &[f64],
    amplitudes: &[f64],
    rows: &[Row],
) -> Result<(), Box<dyn std::error::Error>> {
    let impacts: Vec<f64> = rows
        .iter()
        .map(|r| r.impacts_per_cycle_drive + r.impacts_per_cycle_coast)
        .collect();
    let index: Vec<f64> = rows.iter().map(|r| r.rattle_index_rad_s2).collect();
    // The closed-form threshold on a fine frequency grid.
    let fine = linspace(F_MIN, F_MAX, 181)?;
    let threshold = fine
        .iter()
        .map(|&f| Ok((f, build(f, 0.0)?.rattle_threshold()?)))
        .collect::<geardyn::Result<Vec<(f64, f64)>>>()?;
    let map = |area: &plot::Area, z: &[f64], label: &str, title: &str| {
        let cells = Cells {
            x: frequencies,
            y: amplitudes,
            z,
        };
        heatmap_panel(area, title, &cells, label, &threshold)
    };
    let title = "Rattle of the Table 1 pair at 1000 rpm, μ = 0";
    plot::figure(svg_path, (960, 860), title, 2, |panels| {
        map(
            &panels[0],
            &impacts,
            "impacts per cycle",
            "tooth impacts per excitation cycle (both flanks)",
        )?;
        map(
            &panels[1],
            &index,
            "rattle index [rad/s²]",
            "rattle index: RMS gear angular acceleration",
        )
    })?;
    Ok(())
}

/// One row of `rattle_map.csv` (and of the shards' files): the point's index in the
/// grid, its coordinates and its metrics.
#[derive(Serialize, Deserialize)]
struct Row {
    point: usize,
    f_e_hz: f64,
    a_rad_s2: f64,
    a_crit_rad_s2: f64,
    impacts_per_cycle_drive: f64,
    impacts_per_cycle_coast: f64,
    mean_impact_velocity_drive_m_s: f64,
    mean_impact_velocity_coast_m_s: f64,
    impact_energy_per_cycle_j: f64,
    contact_fraction_drive: f64,
    contact_fraction_coast: f64,
    side_changes: usize,
    rattle_index_rad_s2: f64,
}

impl Row {
    fn new(point: usize, f_e: f64, a: f64, a_crit: f64, m: &RattleMetrics) -> Row {
        let cycles = f_e * m.duration;
        Row {
            point,
            f_e_hz: f_e,
            a_rad_s2: a,
            a_crit_rad_s2: a_crit,
            impacts_per_cycle_drive: m.impacts_per_cycle[0],
            impacts_per_cycle_coast: m.impacts_per_cycle[1],
            mean_impact_velocity_drive_m_s: m.mean_impact_velocity[0],
            mean_impact_velocity_coast_m_s: m.mean_impact_velocity[1],
            impact_energy_per_cycle_j: (m.impact_energy[0] + m.impact_energy[1]) / cycles,
            contact_fraction_drive: m.contact_fraction[0],
            contact_fraction_coast: m.contact_fraction[1],
            side_changes: m.side_changes,
            rattle_index_rad_s2: m.rattle_index,
        }
    }
}

/// Values `z` on the cells centred at `x` and `y`, the y index fastest:
/// `z[ix * y.len() + iy]` (a `Grid` with the axes (x, y)).
struct Cells<'a> {
    x: &'a [f64],
    y: &'a [f64],
    z: &'a [f64],
}

/// The cell edges around the centres `c`: half-way between neighbours, half a step beyond
/// the outer ones.
fn edges(c: &[f64]) -> Vec<f64> {
    let n = c.len();
    if n < 2 {
        return c.iter().flat_map(|&v| [v - 0.5, v + 0.5]).collect();
    }
    let mut e = vec![c[0] - 0.5 * (c[1] - c[0])];
    e.extend(c.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
    e
}

/// Width of the colour bar with its labels [px].
const COLOR_BAR_WIDTH: u32 = 110;

/// A heat map of `cells` (viridis; non-finite values left blank) with a colour bar labelled
/// `label`, and the closed-form threshold `(f_e, A_crit)` over it as a white dashed line.
fn heatmap_panel(
    area: &plot::Area,
    title: &str,
    cells: &Cells,
    label: &str,
    threshold: &[(f64, f64)],
) -> plot::PlotResult {
    let (map_area, bar_area) =
        area.split_horizontally(area.dim_in_pixel().0 - plot::px(COLOR_BAR_WIDTH));
    let (xe, ye) = (edges(cells.x), edges(cells.y));
    let (x, y) = (xe[0]..xe[xe.len() - 1], ye[0]..ye[ye.len() - 1]);
    let finite = cells.z.iter().copied().filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    let (lo, hi) = if lo < hi {
        (lo, hi)
    } else {
        (lo - 1.0, lo + 1.0)
    };
    let color = |v: f64| ViridisRGB::get_color_normalized(v, lo, hi);

    let mut chart = plot::chart(&map_area, title, x.clone(), y.clone(), 10)?;
    plot::mesh(
        &mut chart,
        "excitation frequency f_e [Hz]",
        "amplitude A [rad/s²]",
        &plot::ticks(&x, true),
        &plot::ticks(&y, false),
    )?;
    let ny = cells.y.len();
    let values = cells.z.iter().enumerate().filter(|(_, v)| v.is_finite());
    chart.draw_series(values.flat_map(|(k, &v)| {
        let (ix, iy) = (k / ny, k % ny);
        cell([(xe[ix], ye[iy]), (xe[ix + 1], ye[iy + 1])], color(v))
    }))?;
    plot::frame(&mut chart)?;
    let style = plot::line_style(WHITE, 2.5);
    plot::legend_entry(&mut chart, "A_crit(f_e), closed form", style, true)?;
    let pieces = plot::clip(threshold.iter().copied(), (y.start, y.end), plot::linear);
    for piece in pieces {
        chart.draw_series(DashedLineSeries::new(
            piece,
            plot::px(6),
            plot::px(4),
            style,
        ))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .margin(plot::px(8))
        .legend_area_size(plot::px(30))
        .background_style(RGBColor(40, 40, 40).mix(0.6))
        .border_style(RGBColor(180, 180, 180).stroke_width(plot::px(1)))
        .label_font(plot::font(14).color(&WHITE))
        .draw()?;

    // The colour bar: the same top (caption) and bottom (label area) as the map.
    let mut bar = ChartBuilder::on(&bar_area)
        .caption(" ", plot::font(16))
        .margin_top(plot::px(6))
        .margin_bottom(plot::px(6))
        .margin_left(plot::px(6))
        .x_label_area_size(plot::px(42))
        .right_y_label_area_size(plot::px(80))
        .build_cartesian_2d(0.0..1.0, lo..hi)?;
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(label)
        .y_labels(plot::Y_LABELS)
        .y_label_formatter(&plot::ticks(&(lo..hi), false))
        .axis_style(BLACK.stroke_width(plot::px(1)))
        .set_all_tick_mark_size(plot::px(4))
        .label_style(plot::font(14))
        .axis_desc_style(plot::font(15))
        .draw()?;
    let steps = 100;
    let v = |i: usize| lo + (hi - lo) * i as f64 / steps as f64;
    bar.draw_series((0..steps).flat_map(|i| cell([(0.0, v(i)), (1.0, v(i + 1))], color(v(i)))))?;
    plot::frame(&mut bar)
}

/// A rectangle filled with `color`, outlined in it too so that neighbouring cells leave no
/// seam where a viewer anti-aliases their common edge.
fn cell(corners: [(f64, f64); 2], color: RGBColor) -> [Rectangle<(f64, f64)>; 2] {
    [
        Rectangle::new(corners, color.filled()),
        Rectangle::new(corners, color.stroke_width(plot::px(1))),
    ]
}
