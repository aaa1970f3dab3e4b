//! Routes and A* at any positive finite costs: K_L from 1e-12 to 1e12 and K_D / K_L from
//! 0.3 to 3, against a Dijkstra over real costs written here.

use crate::support::{case, config, plan_on, Case, Palette};
use caplan::astar::astar;
use caplan::{
    diffuse_goal_distance, extract_route, Costs, Diffusion, DiffusionOptions, Grid, PlanOptions,
    Point, Variant,
};
use proptest::prelude::*;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

fn open(codes: &[u8], width: usize, (x, y): Point) -> bool {
    matches!(codes[y * width + x], 0 | 5 | 6)
}

/// A heap entry, cheapest first.
struct Entry(f64, Point);

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.0 == other.0
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0)
    }
}

/// Cheapest-path costs to the goal of every cell of `case` (`inf` where unreachable),
/// moves of cost `lateral` and `diagonal`, the Moving AI rule when corners may not be
/// cut.
pub fn dijkstra(case: &Case, (lateral, diagonal): (f64, f64), corner_cutting: bool) -> Vec<f64> {
    let (width, height) = (case.width, case.height);
    let mut costs = vec![f64::INFINITY; width * height];
    let goal = case.goal().expect("goal placed");
    let mut heap = BinaryHeap::from([Entry(0.0, goal)]);
    costs[goal.1 * width + goal.0] = 0.0;
    while let Some(Entry(cost, (x, y))) = heap.pop() {
        if cost > costs[y * width + x] {
            continue;
        }
        for (dx, dy) in (-1i64..=1).flat_map(|dy| (-1i64..=1).map(move |dx| (dx, dy))) {
            let (nx, ny) = (x as i64 + dx, y as i64 + dy);
            if (dx, dy) == (0, 0) || nx < 0 || ny < 0 || nx >= width as i64 || ny >= height as i64 {
                continue;
            }
            let next = (nx as usize, ny as usize);
            let diagonal_move = dx != 0 && dy != 0;
            let squeezes = diagonal_move
                && !(open(&case.codes, width, (next.0, y))
                    && open(&case.codes, width, (x, next.1)));
            if !open(&case.codes, width, next) || (squeezes && !corner_cutting) {
                continue;
            }
            let through = cost + if diagonal_move { diagonal } else { lateral };
            if through < costs[next.1 * width + next.0] {
                costs[next.1 * width + next.0] = through;
                heap.push(Entry(through, next));
            }
        }
    }
    costs
}

/// K_L log-uniform from 1e-12 to 1e12, and K_D / K_L from 0.3 to 3: ratios the wave
/// takes (ticks) and ratios that need Dijkstra.
pub fn scaled_costs() -> impl Strategy<Value = (f64, f64)> {
    let ratio = prop_oneof![
        Just(1.5),
        Just(1.0),
        Just(0.75),
        Just(0.5),
        Just(3.0),
        Just(std::f64::consts::SQRT_2),
        Just(0.3),
        0.3f64..3.0,
    ];
    (-12.0f64..12.0, ratio).prop_map(|(exponent, ratio)| {
        let lateral = 10f64.powf(exponent);
        (lateral, lateral * ratio)
    })
}

/// Whether two costs agree to a relative 1e-9 (both infinite counts as agreeing).
pub fn agree(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// The cost of a chain of moves, checking it runs over traversable cells by moves.
pub fn route_cost(case: &Case, cells: &[Point], (lateral, diagonal): (f64, f64)) -> f64 {
    let mut cost = 0.0;
    for pair in cells.windows(2) {
        let (dx, dy) = (pair[1].0.abs_diff(pair[0].0), pair[1].1.abs_diff(pair[0].1));
        assert!(dx <= 1 && dy <= 1 && dx + dy > 0, "{pair:?} is not a move");
        assert!(
            open(&case.codes, case.width, pair[1]),
            "{pair:?} enters a blocked cell"
        );
        cost += if dx + dy == 2 { diagonal } else { lateral };
    }
    cost
}

proptest! {
    #![proptest_config(config(256))]

    /// At any scale and ratio the exact field is the cheapest cost, the route walks to
    /// the goal at GD(start) (never cycling on a tolerance wider than a step), and A*
    /// and the stopped plan find that cost too.
    #[test]
    fn routes_and_astar_are_cheapest_at_any_scale(
        case in case(Palette::Map, true),
        (lateral, diagonal) in scaled_costs(),
        corner_cutting in any::<bool>(),
    ) {
        let costs = Costs::new(lateral, diagonal).expect("positive costs");
        let options = DiffusionOptions { corner_cutting, ..DiffusionOptions::exact(costs) };
        let lattice = case.lattice();
        let field = diffuse_goal_distance(&lattice, &options).expect("a goal");
        let expected = dijkstra(&case, (lateral, diagonal), corner_cutting);
        let context = format!("K_L {lateral:e}, K_D {diagonal:e}, corner cutting {corner_cutting}");
        for (index, (&got, &want)) in field.values().iter().zip(&expected).enumerate() {
            prop_assert!(agree(got, want), "{}: cell {}: {} against {}", context, index, got, want);
        }
        let (start, goal) = (case.start().expect("start"), case.goal().expect("goal"));
        let optimum = expected[start.1 * case.width + start.0];
        let route = extract_route(&lattice, &field, &options);
        prop_assert_eq!(route.is_some(), optimum.is_finite(), "{}", context);
        if let Some(route) = route {
            prop_assert_eq!(route.cells.first(), Some(&start));
            prop_assert_eq!(route.cells.last(), Some(&goal));
            let cost = route_cost(&case, &route.cells, (lateral, diagonal));
            prop_assert!(agree(cost, optimum), "{}: route cost {} against {}", context, cost, optimum);
        }
        let plan_options = PlanOptions {
            inflate: 0,
            lateral_cost: Some(lateral),
            diagonal_cost: Some(diagonal),
            corner_cutting,
            diffusion: Diffusion::StopAtStart,
            ..PlanOptions::of(Variant::PathpD)
        };
        let map = case.map();
        let grid = Grid::new(case.width, case.height, &map).expect("a map");
        let found = astar(&grid, start, goal, &plan_options).expect("free endpoints");
        let stopped = plan_on((case.width, case.height, &map), (start, goal), Variant::PathpD, &plan_options)
            .expect("free endpoints");
        for (what, metrics) in [("A*", found.metrics), ("stopped plan", stopped.metrics)] {
            prop_assert_eq!(metrics.is_some(), optimum.is_finite(), "{}: {}", context, what);
            if let Some(metrics) = metrics {
                prop_assert!(agree(metrics.cost, optimum), "{}: {} cost {} against {}",
                    context, what, metrics.cost, optimum);
            }
        }
    }
}
