//! Gear-train benchmarks: one right-hand-side evaluation per mesh against the single pair's
//! (criterion's throughput counts meshes, so its time per element is the cost per mesh),
//! and the `transmission_rattle` case (four meshes, A = 800 rad/s^2) for 0.05 s, whose
//! time gives the simulated seconds per second.

use std::hint::black_box;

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

fn rhs(c: &mut Criterion) {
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
