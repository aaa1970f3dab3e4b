//! Exact diffusion against an independent Dijkstra (the `pathfinding` crate), and
//! the validity of every route the crate returns.

use crate::support::{
    case, config, costs_are_exact, diagonal_cost, diffusion, plan_on, same_value, Case, Palette,
};
use caplan::{diffuse_goal_distance, extract_route, DiffusionOptions, PlanOptions, Point, Variant};
use pathfinding::prelude::dijkstra_all;
use proptest::prelude::*;

fn open(codes: &[u8], width: usize, x: usize, y: usize) -> bool {
    matches!(codes[y * width + x], 0 | 5 | 6)
}

/// The eight moves of a cell with integer costs, under the Moving AI rule when
/// corner cutting is off.
fn successors(
    codes: &[u8],
    width: usize,
    height: usize,
    (x, y): Point,
    (lateral, diagonal): (u64, u64),
    corner_cutting: bool,
) -> Vec<(Point, u64)> {
    let mut moves = Vec::with_capacity(8);
    for dy in -1i64..=1 {
        for dx in -1i64..=1 {
            let (nx, ny) = (x as i64 + dx, y as i64 + dy);
            if (dx, dy) == (0, 0) || nx < 0 || ny < 0 || nx >= width as i64 || ny >= height as i64 {
                continue;
            }
            let (nx, ny) = (nx as usize, ny as usize);
            if !open(codes, width, nx, ny) {
                continue;
            }
            let is_diagonal = dx != 0 && dy != 0;
            if is_diagonal
                && !corner_cutting
                && !(open(codes, width, nx, y) && open(codes, width, x, ny))
            {
                continue;
            }
            moves.push(((nx, ny), if is_diagonal { diagonal } else { lateral }));
        }
    }
    moves
}

/// Cheapest-path costs to the goal, in integer units, `None` where unreachable.
/// Every move is reversible at the same cost, so costs from the goal are costs to it.
fn dijkstra_costs(case: &Case, unit_costs: (u64, u64), corner_cutting: bool) -> Vec<Option<u64>> {
    let goal = case.goal().expect("goal placed");
    let reached = dijkstra_all(&goal, |&point| {
        successors(
            &case.codes,
            case.width,
            case.height,
            point,
            unit_costs,
            corner_cutting,
        )
    });
    let mut costs = vec![None; case.width * case.height];
    costs[goal.1 * case.width + goal.0] = Some(0);
    for (point, (_, cost)) in reached {
        costs[point.1 * case.width + point.0] = Some(cost);
    }
    costs
}

/// K_D with integer costs that are twice (1.5) or once (1) the GD units.
fn integer_costs() -> impl Strategy<Value = (f64, (u64, u64), f64)> {
    prop_oneof![Just((1.5, (2, 3), 0.5)), Just((1.0, (1, 1), 1.0))]
}

/// The moves of a route: consecutive cells are distinct Moore neighbours, every
/// cell is traversable, and without corner cutting no diagonal passes a blocked
/// orthogonal cell. Returns the route's cost under 1 / `diagonal`.
fn check_route(
    codes: &[u8],
    width: usize,
    cells: &[Point],
    start: Point,
    goal: Point,
    diagonal: f64,
    corner_cutting: bool,
) -> Result<f64, String> {
    if cells.first() != Some(&start) || cells.last() != Some(&goal) {
        return Err(format!(
            "route {cells:?} does not run from {start:?} to {goal:?}"
        ));
    }
    let mut cost = 0.0;
    for &(x, y) in cells {
        if !open(codes, width, x, y) {
            return Err(format!("route enters the blocked cell ({x}, {y})"));
        }
    }
    for pair in cells.windows(2) {
        let ((x0, y0), (x1, y1)) = (pair[0], pair[1]);
        let (dx, dy) = (x1.abs_diff(x0), y1.abs_diff(y0));
        if dx > 1 || dy > 1 || (dx, dy) == (0, 0) {
            return Err(format!("({x0}, {y0}) -> ({x1}, {y1}) is not a move"));
        }
        if dx == 1 && dy == 1 {
            let cuts_corner = !open(codes, width, x1, y0) || !open(codes, width, x0, y1);
            if !corner_cutting && cuts_corner {
                return Err(format!("({x0}, {y0}) -> ({x1}, {y1}) cuts a corner"));
            }
            cost += diagonal;
        } else {
            cost += 1.0;
        }
    }
    Ok(cost)
}

fn options(
    diagonal: f64,
    corner_cutting: bool,
    literal: bool,
    start: Option<Point>,
) -> DiffusionOptions {
    diffusion(
        diagonal,
        corner_cutting,
        literal,
        if literal { start } else { None },
    )
}

proptest! {
    #![proptest_config(config(128))]

    /// Exact mode is the cheapest-path cost that Dijkstra finds.
    #[test]
    fn exact_field_equals_dijkstra(
        case in case(Palette::All, true),
        (diagonal, unit_costs, unit) in integer_costs(),
        corner_cutting in any::<bool>(),
    ) {
        let lattice = case.lattice();
        let field = diffuse_goal_distance(&lattice, &options(diagonal, corner_cutting, false, None))
            .expect("the lattice has a goal");
        let costs = dijkstra_costs(&case, unit_costs, corner_cutting);
        for (index, (&got, cost)) in field.values().iter().zip(&costs).enumerate() {
            let want = cost.map_or(f64::INFINITY, |cost| cost as f64 * unit);
            prop_assert_eq!(got, want, "({}, {}), K_D {}, corner cutting {}",
                index % case.width, index / case.width, diagonal, corner_cutting);
        }
    }

    /// Every route of the kernels is a chain of allowed moves over traversable cells
    /// from start to goal; a route exists exactly when Dijkstra reaches the start; in
    /// exact mode its cost is GD(start), in literal mode GD falls at every move.
    #[test]
    fn routes_are_valid(
        case in case(Palette::All, true),
        diagonal in diagonal_cost(),
        corner_cutting in any::<bool>(),
        literal in prop::bool::weighted(0.3),
    ) {
        let lattice = case.lattice();
        let (start, goal) = (case.start().expect("start"), case.goal().expect("goal"));
        let options = options(diagonal, corner_cutting, literal, Some(start));
        let field = diffuse_goal_distance(&lattice, &options).expect("the lattice has a goal");
        let route = extract_route(&lattice, &field, &options);
        let reachable = dijkstra_costs(&case, (1, 1), corner_cutting)[start.1 * case.width + start.0].is_some();
        prop_assert_eq!(route.is_some(), reachable, "K_D {}, corner cutting {}, literal {}", diagonal, corner_cutting, literal);
        if let Some(route) = route {
            let cost = check_route(&case.codes, case.width, &route.cells, start, goal, diagonal, corner_cutting);
            prop_assert!(cost.is_ok(), "{}", cost.unwrap_err());
            let cost = cost.unwrap_or_default();
            let gd_start = field.get(start.0, start.1);
            if literal {
                for pair in route.cells.windows(2) {
                    prop_assert!(field.get(pair[1].0, pair[1].1) < field.get(pair[0].0, pair[0].1));
                }
                let exact = diffuse_goal_distance(&lattice, &DiffusionOptions { literal: false, stop_at: None, ..options })
                    .expect("the lattice has a goal");
                let optimum = exact.get(start.0, start.1);
                prop_assert!(cost >= optimum || same_value(cost, optimum, false), "literal route cost {cost} below the optimum {optimum}");
            } else {
                prop_assert!(same_value(cost, gd_start, costs_are_exact(1.0, diagonal)),
                    "route cost {cost}, GD(start) {gd_start}");
            }
        }
    }
}

proptest! {
    #![proptest_config(config(64))]

    /// The routes of the whole pipeline are valid on its final lattice, cost GD(start),
    /// and PATHP+D+S never ends without a route when PATHP+D has one.
    #[test]
    fn plan_routes_are_valid(
        case in case(Palette::Map, true),
        inflate in 0usize..=2,
        corner_cutting in any::<bool>(),
    ) {
        let (start, goal) = (case.start().expect("start"), case.goal().expect("goal"));
        let map = case.map();
        let options = PlanOptions { inflate, corner_cutting, ..PlanOptions::default() };
        let mut found = Vec::new();
        for variant in [Variant::Pathp, Variant::PathpD, Variant::PathpDS] {
            let result = plan_on((case.width, case.height, &map), (start, goal), variant, &options)
                .expect("endpoints are free map cells");
            found.push(result.route.is_some());
            let diagonal = if variant == Variant::Pathp { 1.0 } else { 1.5 };
            if let Some(route) = &result.route {
                let codes = result.lattice.codes();
                let cost = check_route(&codes, case.width, &route.cells, start, goal, diagonal, corner_cutting);
                prop_assert!(cost.is_ok(), "{:?}: {}", variant, cost.unwrap_err());
                let cost = cost.unwrap_or_default();
                prop_assert_eq!(cost, result.field.get(start.0, start.1), "{:?}", variant);
                prop_assert_eq!(result.metrics.map(|metrics| metrics.cost), Some(cost));
            }
        }
        prop_assert_eq!(found[2], found[1], "PATHP+D found {}, PATHP+D+S {}", found[1], found[2]);
    }
}
