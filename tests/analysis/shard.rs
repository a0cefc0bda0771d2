//! Sharded sweeps: any number of shards, run on their own and merged, give exactly the
//! table of the unsharded sweep.

use std::f64::consts::PI;

use geardyn::analysis::rattle_metrics;
use geardyn::sweep::{Grid, Parallelism, Shard, linspace, merge_shards, sweep, sweep_grid};
use geardyn::{CoulombFriction, GearPair, PrescribedMotion, Simulation};

/// One row of the table: the rattle metrics of a short run at `(f_e, A)`, as bits so that
/// equality is exact.
fn row(p: &[f64]) -> Vec<u64> {
    let pair = GearPair::builder()
        .friction(CoulombFriction::none())
        .drive(PrescribedMotion::new(1000.0 * PI / 30.0, p[1], p[0], 0.0).unwrap())
        .build()
        .unwrap();
    let m = rattle_metrics(&pair, &Simulation::new(0.04), 0.02).unwrap();
    [
        m.impacts_per_cycle[0],
        m.impacts_per_cycle[1],
        m.mean_impact_velocity[0],
        m.rattle_index,
        m.mesh_force_rms[0],
        pair.rattle_threshold().unwrap(),
    ]
    .iter()
    .map(|v| v.to_bits())
    .collect()
}

#[test]
fn merged_shards_equal_the_unsharded_sweep_exactly() {
    let grid = Grid::new()
        .axis("f_e", vec![30.0, 60.0])
        .axis("A", linspace(0.0, 1000.0, 4).unwrap());
    let whole = sweep_grid(&grid, Parallelism::Threads(2), &|_, _| {}, row);
    // The table must not be trivially uniform, or equality would prove little.
    assert!(whole.iter().any(|r| r != &whole[0]));
    for count in [1, 2, 3, 5, 8, 11] {
        let mut rows = Vec::new();
        // Shards run in reverse, as the jobs of an array may finish in any order.
        for k in (0..count).rev() {
            let shard = Shard::new(k, count).unwrap();
            let indices: Vec<usize> = shard.indices(grid.len()).collect();
            let results = sweep(&indices, Parallelism::Sequential, &|_, _| {}, |&i| {
                row(grid.point(i).unwrap())
            });
            rows.extend(indices.into_iter().zip(results));
        }
        let merged = merge_shards(rows, grid.len()).unwrap();
        assert_eq!(merged, whole, "{count} shards");
    }
}

#[test]
fn a_missing_or_repeated_shard_is_named() {
    let total = 10;
    let rows = |shards: &[usize]| -> Vec<(usize, usize)> {
        shards
            .iter()
            .flat_map(|&k| Shard::new(k, 3).unwrap().indices(total).map(|i| (i, i)))
            .collect()
    };
    let missing = merge_shards(rows(&[0, 2]), total).unwrap_err().to_string();
    assert!(
        missing.contains("point") && missing.contains("missing"),
        "{missing}"
    );
    let twice = merge_shards(rows(&[0, 1, 1, 2]), total)
        .unwrap_err()
        .to_string();
    assert!(twice.contains("more than one"), "{twice}");
}
