//! Out-of-range inputs to the analysis helpers: each gives a typed error naming the
//! parameter (never a panic, an abort, a hang or a non-finite value in an `Ok`), and
//! extreme but valid inputs give the closed-form values.

use geardyn::Error;
use geardyn::analysis::Grid;

/// The name and value of an [`Error::InvalidParameter`], or a panic with what came instead.
fn invalid<T: std::fmt::Debug>(result: geardyn::Result<T>) -> (&'static str, f64) {
    match result {
        Err(Error::InvalidParameter { name, value, .. }) => (name, value),
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

#[test]
fn grids_beyond_the_point_limit_are_errors_not_aborts() {
    let axis = vec![0.0; 1 << 22];
    let g = Grid::new().try_axis("a", axis.clone()).unwrap();
    assert_eq!(g.len(), 1 << 22);
    // 2^44 points: refused before anything is allocated for them.
    assert_eq!(
        invalid(g.clone().try_axis("b", axis.clone())),
        ("values", (1u64 << 22) as f64)
    );
    // A product that overflows usize is refused the same way.
    let small = Grid::new()
        .try_axis("a", vec![0.0; 1 << 12])
        .unwrap()
        .try_axis("b", vec![0.0; 1 << 12])
        .unwrap();
    assert_eq!(small.len(), Grid::MAX_POINTS);
    assert_eq!(invalid(small.try_axis("c", vec![0.0; 2])), ("values", 2.0));
    // Exactly at the limit is fine, an empty axis always is.
    let at_limit = Grid::new()
        .try_axis("a", vec![1.0; Grid::MAX_POINTS])
        .unwrap();
    assert_eq!(at_limit.len(), Grid::MAX_POINTS);
    assert!(at_limit.try_axis("b", vec![]).unwrap().is_empty());
    // A duplicate name is an error too, naming `name` with the existing axis' index.
    let two = Grid::new().axis("a", vec![1.0]).axis("b", vec![2.0, 3.0]);
    assert_eq!(invalid(two.clone().try_axis("b", vec![4.0])), ("name", 1.0));
    let three = two.try_axis("c", vec![5.0]).unwrap();
    assert_eq!(three.shape(), vec![1, 2, 1]);
    assert_eq!(three.point(1), Some(&[1.0, 3.0, 5.0][..]));
}

#[test]
#[should_panic(expected = "Grid::MAX_POINTS")]
fn the_infallible_axis_panics_on_an_oversized_grid_instead_of_aborting() {
    let axis = vec![0.0; 1 << 22];
    let _ = Grid::new()
        .axis("a", axis.clone())
        .axis("b", axis.clone())
        .axis("c", axis);
}
