//! Gear-train benchmarks: one right-hand-side evaluation per mesh against the single pair's
//! (criterion's throughput counts meshes, so its time per element is the cost per mesh),
//! and the `transmission_rattle` case (four meshes, A = 800 rad/s^2) for 0.05 s, whose
//! time gives the simulated seconds per second. Before the groups it prints the same
//! per-mesh ratios from the fastest of interleaved batches, which a shared machine's
//! changing load does not skew.

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use geardyn::ode::OdeSystem;
use geardyn::train::{Body, GearTrain, Mesh};
use geardyn::{CoulombFriction, GearPair, Simulation};

#[path = "../examples/support/transmission.rs"]
mod transmission;

/// The two-gear train of `pair` (as in `tests/train/common.rs`).
fn train_of(pair: &GearPair) -> GearTrain {
    let [jp, jg] = pair.inertia();
    let [mp, mg] = pair.masses();
    let (k, c) = (pair.bearing_stiffness(), pair.bearing_damping());
    GearTrain::builder()
        .body(Body::new("pinion", jp).lateral_each(mp, [k[0], k[2]], [c[0], c[2]]))
        .body(
            Body::new("gear", jg)
                .lateral_each(mg, [k[1], k[3]], [c[1], c[3]])
                .drag_torque(pair.drag_torque())
                .viscous_drag(pair.shaft_damping()),
        )
        .mesh(Mesh::from_pair("pinion", "gear", pair))
        .drive("pinion", pair.drive().clone())
        .build()
        .unwrap()
}

/// Every mesh's drive flank engaged 2 um deep, closing at 1 mm/s; lateral motion non-zero.
fn engaged(system: &impl OdeSystem, meshes: usize, eta: f64) -> Vec<f64> {
    let n = system.dim() / 2;
    let mut y = vec![0.0; 2 * n];
    for i in 0..meshes {
        y[i] = -(eta + 2e-6);
        y[n + i] = -1e-3;
    }
    y[meshes] = 1e-7;
    y[n + meshes] = 1e-4;
    y
}

/// The fastest of `rounds` interleaved batches of right-hand-side evaluations of each
/// system [ns per evaluation]: on a shared machine the minimum of alternating batches
/// compares the systems under the same load, where criterion's estimates of benchmarks run
/// one after another may each meet a different one.
fn interleaved_minimum(systems: &[(&dyn OdeSystem, &[f64])], rounds: usize) -> Vec<f64> {
    const BATCH: u32 = 2000;
    let mut best = vec![f64::INFINITY; systems.len()];
    for _ in 0..rounds {
        for (b, (system, y)) in best.iter_mut().zip(systems) {
            let mut dy = vec![0.0; y.len()];
            let start = Instant::now();
            for _ in 0..BATCH {
                system.rhs(black_box(0.0123), black_box(y), &mut dy);
                black_box(&dy);
            }
            *b = b.min(start.elapsed().as_secs_f64() * 1e9 / f64::from(BATCH));
        }
    }
    best
}

/// Prints the per-mesh cost of each train against the pair from interleaved batches.
fn print_interleaved() {
    let transmission = transmission::transmission(800.0).unwrap();
    let meshes = transmission.mesh_count();
    let y_tx = engaged(
        &transmission,
        meshes,
        transmission.mesh_pair(0).half_backlash(),
    );
    for (name, friction) in [
        ("mu=0", CoulombFriction::none()),
        ("mu=0.06", CoulombFriction::paper()),
    ] {
        let pair = GearPair::builder().friction(friction).build().unwrap();
        let train = train_of(&pair);
        let y = engaged(&pair, 1, pair.half_backlash());
        let t = interleaved_minimum(&[(&pair, &y), (&train, &y), (&transmission, &y_tx)], 400);
        print!(
            "interleaved minimum, {name}: pair {:.1} ns, two-gear train {:.1} ns ({:.2}x)",
            t[0],
            t[1],
            t[1] / t[0]
        );
        // The transmission's meshes have the paper's friction.
        if friction.coefficient() > 0.0 {
            let per_mesh = t[2] / meshes as f64;
            print!(
                ", transmission {per_mesh:.1} ns per mesh ({:.2}x)",
                per_mesh / t[0]
            );
        }
        println!();
    }
}

fn rhs(c: &mut Criterion) {
    print_interleaved();
    let mut group = c.benchmark_group("train_rhs_per_mesh");
    for (name, friction) in [
        ("mu=0", CoulombFriction::none()),
        ("mu=0.06", CoulombFriction::paper()),
    ] {
        let pair = GearPair::builder().friction(friction).build().unwrap();
        let train = train_of(&pair);
        let eta = pair.half_backlash();
        group.throughput(Throughput::Elements(1));
        let y = engaged(&pair, 1, eta);
        let mut dy = vec![0.0; y.len()];
        group.bench_function(format!("pair_{name}"), |b| {
            b.iter(|| {
                pair.rhs(black_box(0.0123), black_box(&y), &mut dy);
                black_box(&dy);
            })
        });
        group.bench_function(format!("two_gear_train_{name}"), |b| {
            b.iter(|| {
                train.rhs(black_box(0.0123), black_box(&y), &mut dy);
                black_box(&dy);
            })
        });
    }
    let train = transmission::transmission(800.0).unwrap();
    let meshes = train.mesh_count();
    let y = engaged(&train, meshes, train.mesh_pair(0).half_backlash());
    let mut dy = vec![0.0; y.len()];
    group.throughput(Throughput::Elements(meshes as u64));
    group.bench_function("transmission_4_meshes_mu=0.06", |b| {
        b.iter(|| {
            train.rhs(black_box(0.0123), black_box(&y), &mut dy);
            black_box(&dy);
        })
    });
    group.finish();
}

fn transmission_case(c: &mut Criterion) {
    let train = transmission::transmission(800.0).unwrap();
    let sim = Simulation::new(0.05);
    let r = train.simulate(&sim).unwrap();
    println!(
        "transmission_rattle, A = 800 rad/s^2, 0.05 s: {} rhs evaluations, {} steps, {} events",
        r.stats().rhs_evals,
        r.stats().steps,
        r.stats().events
    );
    let mut group = c.benchmark_group("train_simulate");
    group.sample_size(10);
    group.bench_function("transmission_rattle_0.05s", |b| {
        b.iter(|| black_box(train.simulate(black_box(&sim)).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, rhs, transmission_case);
criterion_main!(benches);
