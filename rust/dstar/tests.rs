//! D* Lite's routes are optimal on the planner's lattice: their costs equal the exact
//! GD(start) of the whole plan after any sequence of changes and robot moves.

use super::DStarLite;
use crate::dynamic::tests::{nearest_free, sequence, width, Change, Sequence};
use crate::lattice::Point;
use crate::options::Diffusion;
use crate::planner::plan;
use crate::Grid;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

/// Checks every start of `case` after each change; returns the routes compared.
fn check(case: &Sequence) -> Result<usize, TestCaseError> {
    let options = crate::PlanOptions {
        diffusion: Diffusion::Exact,
        ..case.options
    };
    let (width, height) = (case.width, case.height);
    let mut map = case.map.clone();
    let grid = Grid::new(width, height, &map).unwrap();
    let goal = case.goal;
    let mut search = DStarLite::new(&grid, goal, &options).unwrap();
    let mut compared = 0;
    for step in 0..=case.changes.len() {
        if let Some(Change::Block(x, y, w, h, value)) =
            step.checked_sub(1).map(|k| &case.changes[k])
        {
            let cells: Vec<Point> = (*y..(y + h).min(height))
                .flat_map(|row| (*x..(x + w).min(width)).map(move |column| (column, row)))
                .collect();
            if search.set_cells(&cells, *value).is_ok() {
                for (column, row) in cells {
                    map[row * width + column] = *value;
                }
            }
        }
        if let Some(Change::Scatter(cells)) = step.checked_sub(1).map(|k| &case.changes[k]) {
            let mut next = map.clone();
            for &(x, y, value) in cells {
                next[y * width + x] = value;
            }
            if search.update(&next).is_ok() {
                map = next;
            }
        }
        prop_assert_eq!(search.cells(), &map[..]);
        let grid = Grid::new(width, height, &map).unwrap();
        for &start in &case.starts {
            let Some(start) = nearest_free(&map, width, start) else {
                continue;
            };
            let whole = plan(&grid, start, goal, &options).unwrap();
            let found = search.route(start).unwrap();
            prop_assert_eq!(
                found.route.is_some(),
                whole.route.is_some(),
                "start {:?}",
                start
            );
            prop_assert_eq!(found.shading_dropped, whole.shading_dropped);
            if let (Some(route), Some(metrics)) = (&found.route, whole.metrics) {
                let cost = found.metrics.unwrap().cost;
                prop_assert!(
                    (cost - metrics.cost).abs() <= 1e-9 * metrics.cost.max(1.0),
                    "D* Lite {} != GD(start) {} from {:?}",
                    cost,
                    metrics.cost,
                    start
                );
                // Every move is one the plan's lattice allows.
                prop_assert_eq!(route.cells.first(), Some(&start));
                prop_assert_eq!(route.cells.last(), Some(&goal));
                for pair in route.cells.windows(2) {
                    let allowed = crate::Direction::RING.into_iter().any(|dir| {
                        whole.lattice.step(pair[0], dir, options.corner_cutting) == Some(pair[1])
                    });
                    prop_assert!(allowed, "move {:?} -> {:?}", pair[0], pair[1]);
                }
            }
            compared += 1;
        }
    }
    Ok(compared)
}

proptest! {
    #![proptest_config(Config {
        cases: 1500,
        rng_seed: RngSeed::Fixed(0x0d57_a411),
        failure_persistence: None,
        ..Config::default()
    })]

    /// D* Lite's cost equals the planner's over random change sequences.
    #[test]
    fn d_star_lite_costs_equal_the_planners(case in sequence(width(), 8)) {
        check(&case)?;
    }
}
