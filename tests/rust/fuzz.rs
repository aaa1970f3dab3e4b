//! The fuzz harness of the planner: random maps, costs and options, every result checked
//! against an independent Dijkstra and the route invariants.
//!
//! The number of cases comes from `CAPLAN_FUZZ_CASES` (default 400, what `cargo test`
//! runs) and the seed from `CAPLAN_FUZZ_SEED` (default fixed), so a long run is
//! `CAPLAN_FUZZ_CASES=1000000 CAPLAN_FUZZ_SEED=7 cargo test --release --test rust fuzz`.

use crate::scales::{agree, dijkstra, scaled_costs};
use crate::support::{case, Case, Palette};
use caplan::astar::astar;
use caplan::{Diffusion, Grid, PlanOptions, Point, Variant};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

/// The configuration of the environment's budget and seed.
fn budget() -> Config {
    let number = |name: &str, default: u64| {
        std::env::var(name)
            .ok()
            .and_then(|value| value.parse().ok())
            .unwrap_or(default)
    };
    Config {
        cases: number("CAPLAN_FUZZ_CASES", 400) as u32,
        rng_seed: RngSeed::Fixed(number("CAPLAN_FUZZ_SEED", 0xf022)),
        failure_persistence: None,
        ..Config::default()
    }
}

/// A lattice's codes as a case (to run the oracle on a plan's final lattice).
fn case_of(codes: Vec<u8>, width: usize, height: usize) -> Case {
    Case {
        width,
        height,
        codes,
    }
}

/// Checks that `cells` runs from `start` to `goal` by moves over traversable cells of
/// `codes`, keeping the corner rule; its cost under `costs`.
fn checked_cost(
    codes: &Case,
    cells: &[Point],
    (start, goal): (Point, Point),
    (lateral, diagonal): (f64, f64),
    corner_cutting: bool,
) -> Result<f64, String> {
    let open = |(x, y): Point| matches!(codes.codes[y * codes.width + x], 0 | 5 | 6);
    if cells.first() != Some(&start) || cells.last() != Some(&goal) {
        return Err(format!("the route does not run from {start:?} to {goal:?}"));
    }
    let mut cost = 0.0;
    for pair in cells.windows(2) {
        let ((x0, y0), (x1, y1)) = (pair[0], pair[1]);
        let (dx, dy) = (x1.abs_diff(x0), y1.abs_diff(y0));
        if dx > 1 || dy > 1 || dx + dy == 0 || !open(pair[1]) {
            return Err(format!("{pair:?} is not a move onto a free cell"));
        }
        if dx + dy == 2 {
            let passes_free_cells = open((x1, y0)) && open((x0, y1));
            if !(corner_cutting || passes_free_cells) {
                return Err(format!("{pair:?} cuts a corner"));
            }
            cost += diagonal;
        } else {
            cost += lateral;
        }
    }
    Ok(cost)
}

fn variant() -> impl Strategy<Value = Variant> {
    prop_oneof![
        Just(Variant::Pathp),
        Just(Variant::PathpD),
        Just(Variant::PathpDS)
    ]
}

fn diffusion() -> impl Strategy<Value = Diffusion> {
    prop_oneof![
        3 => Just(Diffusion::Exact),
        2 => Just(Diffusion::StopAtStart),
        1 => Just(Diffusion::Literal)
    ]
}

proptest! {
    #![proptest_config(budget())]

    /// A plan with any options on any map: its field is the cheapest cost on its own
    /// final lattice (exact mode), its route runs by allowed moves at GD(start) (at
    /// least the optimum in literal mode), shading never cuts a route off, and A* finds
    /// the same optimum.
    #[test]
    fn fuzz_plans_against_dijkstra(
        case in case(Palette::Map, true),
        variant in variant(),
        inflate in prop_oneof![3 => 0usize..=1, 1 => 2usize..=4],
        costs in prop_oneof![1 => Just(None), 2 => scaled_costs().prop_map(Some)],
        corner_cutting in any::<bool>(),
        diffusion in diffusion(),
    ) {
        let (start, goal) = (case.start().expect("start"), case.goal().expect("goal"));
        let map = case.map();
        let grid = Grid::new(case.width, case.height, &map).expect("a map");
        let options = PlanOptions {
            variant,
            inflate,
            lateral_cost: costs.map(|(lateral, _)| lateral),
            diagonal_cost: costs.map(|(_, diagonal)| diagonal),
            corner_cutting,
            diffusion,
        };
        let chosen = options.costs().expect("positive costs");
        let pair = (chosen.lateral(), chosen.diagonal());
        let context = format!("{options:?}");
        let plan = caplan::plan(&grid, start, goal, &options).expect("free endpoints");
        let final_lattice = case_of(plan.lattice.codes(), case.width, case.height);
        let expected = dijkstra(&final_lattice, pair, corner_cutting);
        let optimum = expected[start.1 * case.width + start.0];
        if diffusion == Diffusion::Exact {
            for (index, (&got, &want)) in plan.field.values().iter().zip(&expected).enumerate() {
                prop_assert!(agree(got, want), "{}: cell {}: {} against {}", context, index, got, want);
            }
        }
        prop_assert_eq!(plan.route.is_some(), optimum.is_finite(), "{}", context);
        if let Some(route) = &plan.route {
            let cost = checked_cost(&final_lattice, &route.cells, (start, goal), pair, corner_cutting);
            prop_assert!(cost.is_ok(), "{}: {}", context, cost.unwrap_err());
            let cost = cost.unwrap_or_default();
            let metrics = plan.metrics.expect("metrics with a route");
            prop_assert!(agree(metrics.cost, cost), "{}: metrics {} route {}", context, metrics.cost, cost);
            if diffusion == Diffusion::Literal {
                prop_assert!(cost >= optimum || agree(cost, optimum), "{}: {} below {}", context, cost, optimum);
            } else {
                prop_assert!(agree(cost, optimum), "{}: route {} optimum {}", context, cost, optimum);
            }
        }
        if plan.shading_dropped {
            prop_assert!(plan.route.is_some() && plan.lattice.shaded.count_ones() == 0);
        }
        if variant == Variant::PathpDS {
            let plain = caplan::plan(&grid, start, goal, &PlanOptions { variant: Variant::PathpD, ..options })
                .expect("free endpoints");
            prop_assert_eq!(plan.route.is_some(), plain.route.is_some(), "{}", context);
        }
        let found = astar(&grid, start, goal, &options).expect("free endpoints");
        let searched = case_of(found.lattice.codes(), case.width, case.height);
        let best = dijkstra(&searched, pair, corner_cutting)[start.1 * case.width + start.0];
        prop_assert_eq!(found.metrics.is_some(), best.is_finite(), "{}: A*", context);
        if let Some(metrics) = found.metrics {
            prop_assert!(agree(metrics.cost, best), "{}: A* {} optimum {}", context, metrics.cost, best);
        }
    }
}
