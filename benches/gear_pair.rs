//! Gear-pair benchmarks: one right-hand-side evaluation (independent calls, and chained
//! calls that measure its latency), and the paper's idling case
//! (Table 1, mu = 0, 1000 rpm, A = 1000 rad/s^2, f_e = 30 Hz) for 0.2 s at rtol = 1e-6.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use geardyn::ode::OdeSystem;
use geardyn::{CoulombFriction, GearPair, Simulation};
use geardyn::{GearBlank, GearGeometry, Material, PotentialEnergyStiffness};

fn paper_pair(friction: CoulombFriction) -> GearPair {
    GearPair::builder().friction(friction).build().unwrap()
}

fn rhs(c: &mut Criterion) {
    let mut group = c.benchmark_group("gear_pair_rhs");
    // Drive flank engaged 2 um deep (beyond Dion's 1 um smoothing zone), or 0.5 um deep
    // (inside it, where the smoothing weight is evaluated), closing at 1 mm/s, lateral
    // motion non-zero.
    for (name, friction, depth) in [
        ("mu=0", CoulombFriction::none(), 2e-6),
        ("mu=0.06", CoulombFriction::paper(), 2e-6),
        ("mu=0_smoothing", CoulombFriction::none(), 0.5e-6),
    ] {
        let pair = paper_pair(friction);
        let mut y = pair.initial_state();
        y[0] = -(pair.half_backlash() + depth);
        y[3] = 1e-7;
        y[5] = -1e-3;
        y[6] = 1e-4;
        let mut dy = vec![0.0; y.len()];
        group.bench_function(name, |b| {
            b.iter(|| {
                pair.rhs(black_box(0.0123), black_box(&y), &mut dy);
                black_box(&dy);
            })
        });
        if name == "mu=0" {
            // The same evaluation as a solve sees it: each call's state waits for the
            // previous call's derivative (`y + 0 * f`, which the compiler may not fold),
            // so consecutive calls cannot overlap and the time is the latency.
            let mut z = y.clone();
            group.bench_function("mu=0_chained", |b| {
                b.iter(|| {
                    pair.rhs(black_box(0.0123), &z, &mut dy);
                    for ((zi, yi), di) in z.iter_mut().zip(&y).zip(&dy) {
                        *zi = yi + 0.0 * di;
                    }
                })
            });
            black_box(&z);
        }
    }
    // The same state with the PE stiffness table (the paper case of `paper_case_pe_table`).
    let pe = GearPair::builder()
        .stiffness(pe_table())
        .friction(CoulombFriction::none())
        .build()
        .unwrap();
    let mut y = pe.initial_state();
    y[0] = -(pe.half_backlash() + 2e-6);
    y[3] = 1e-7;
    y[5] = -1e-3;
    y[6] = 1e-4;
    let mut dy = vec![0.0; y.len()];
    group.bench_function("mu=0_pe_table", |b| {
        b.iter(|| {
            pe.rhs(black_box(0.0123), black_box(&y), &mut dy);
            black_box(&dy);
        })
    });
    group.finish();
}

/// The PE stiffness of the paper's gears, 46.4 mm wide (cycle mean = Table 1's `K_mean`).
fn pe_table() -> PotentialEnergyStiffness {
    let width = 0.0464;
    let blanks = [
        GearBlank::new(width, 0.016).unwrap(),
        GearBlank::new(width, 0.040).unwrap(),
    ];
    PotentialEnergyStiffness::new(&GearGeometry::table1(), blanks, [Material::steel(); 2]).unwrap()
}

fn paper_case(c: &mut Criterion) {
    let pair = paper_pair(CoulombFriction::none());
    let sim = Simulation::new(0.2).rtol(1e-6).atol(1e-12);
    let r = pair.simulate(&sim).unwrap();
    println!(
        "paper case 0.2 s, rtol 1e-6: {} rhs evaluations, {} steps ({} accepted, {} rejected), {} events",
        r.stats().rhs_evals,
        r.stats().steps,
        r.stats().accepted,
        r.stats().rejected,
        r.stats().events
    );
    let mut group = c.benchmark_group("gear_pair_simulate");
    group.sample_size(20);
    group.bench_function("paper_0.2s_rtol1e-6", |b| {
        b.iter(|| black_box(pair.simulate(black_box(&sim)).unwrap()))
    });
    let streamed = sim.clone();
    group.bench_function("paper_0.2s_rtol1e-6_streamed", |b| {
        b.iter(|| {
            let mut max = 0.0f64;
            let summary = pair
                .simulate_with(&streamed, &mut |s: &geardyn::Sample| max = max.max(s.dte))
                .unwrap();
            black_box((max, summary))
        })
    });
    group.finish();
}

/// The paper case with the potential-energy stiffness table in place of the rectangle
/// (46.4 mm face width, so that its cycle mean is Table 1's `K_mean`), against the
/// rectangular model: the table lookup must cost about what the rectangle costs.
fn paper_case_pe_table(c: &mut Criterion) {
    let pe_pair = GearPair::builder()
        .stiffness(pe_table())
        .friction(CoulombFriction::none())
        .build()
        .unwrap();
    let rect_pair = paper_pair(CoulombFriction::none());
    let sim = Simulation::new(0.2).rtol(1e-6).atol(1e-12);
    for (name, pair) in [("rectangular", &rect_pair), ("pe_table", &pe_pair)] {
        let r = pair.simulate(&sim).unwrap();
        println!(
            "paper case, {name}: {} rhs evaluations, {} steps, {} events",
            r.stats().rhs_evals,
            r.stats().steps,
            r.stats().events
        );
    }
    let mut group = c.benchmark_group("stiffness_from_teeth");
    group.sample_size(10);
    group.bench_function("paper_0.2s_rectangular", |b| {
        b.iter(|| black_box(rect_pair.simulate(black_box(&sim)).unwrap()))
    });
    group.bench_function("paper_0.2s_pe_table", |b| {
        b.iter(|| black_box(pe_pair.simulate(black_box(&sim)).unwrap()))
    });
    group.finish();
}

/// Writing the paper case's response (4001 rows, 21 columns) into memory, as CSV and as
/// `.npy`: the writers' throughput in bytes of output per second.
fn response_write(c: &mut Criterion) {
    let pair = paper_pair(CoulombFriction::none());
    let r = pair
        .simulate(&Simulation::new(0.2).rtol(1e-6).atol(1e-12))
        .unwrap();
    let mut group = c.benchmark_group("response_write");
    let mut out = Vec::new();
    #[cfg(feature = "csv")]
    {
        r.write_csv_to(&mut out).unwrap();
        group.throughput(Throughput::Bytes(out.len() as u64));
        group.bench_function("csv_paper_0.2s", |b| {
            b.iter(|| {
                out.clear();
                r.write_csv_to(&mut out).unwrap();
                black_box(out.len())
            })
        });
    }
    out.clear();
    r.write_npy_to(&mut out).unwrap();
    group.throughput(Throughput::Bytes(out.len() as u64));
    group.bench_function("npy_paper_0.2s", |b| {
        b.iter(|| {
            out.clear();
            r.write_npy_to(&mut out).unwrap();
            black_box(out.len())
        })
    });
    group.finish();
}

criterion_group!(
    benches,
    rhs,
    paper_case,
    paper_case_pe_table,
    response_write
);
criterion_main!(benches);
