//! An optimal 8-connected A* on the enlarged lattice, with the variant's costs: the
//! comparison the paper left for future work. It is not part of the CA model.

use crate::direction::Direction;
use crate::error::Error;
use crate::grid::Grid;
use crate::lattice::{Lattice, Point};
use crate::metrics::{measure, Metrics};
use crate::options::{Costs, PlanOptions};
use crate::route::Route;
use crate::variant::Variant;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::time::Instant;

/// The result of one A* search.
#[derive(Clone, Debug)]
pub struct AStarPlan {
    /// The lattice searched (after enlargement).
    pub lattice: Lattice,
    /// Cost to the goal of every cell the search closed (`inf` elsewhere).
    pub goal_distance: Vec<f64>,
    /// The route, start first, or `None` when the goal is unreachable.
    pub route: Option<Route>,
    /// Its metrics.
    pub metrics: Option<Metrics>,
    /// Cells expanded.
    pub expanded: usize,
    /// Seconds of the enlargement and of the search.
    pub seconds: (f64, f64),
}

/// An open-list entry: lowest f first, then the highest g (deeper nodes), then the
/// lowest cell index, so the search is deterministic.
#[derive(PartialEq)]
struct Open {
    f: f64,
    g: f64,
    cell: usize,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .f
            .total_cmp(&self.f)
            .then(self.g.total_cmp(&other.g))
            .then(other.cell.cmp(&self.cell))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Searches from the goal towards the start (so the closed cells' costs are goal
/// distances, like the CA field) on the lattice of PATHP+D after `options.inflate`
/// enlargement steps (walls and obstacles distinct, no shading), with the costs of
/// `options` and the estimate [`Costs::estimate`] as heuristic: admissible and
/// consistent for every positive cost pair, so the route is optimal.
///
/// # Errors
/// Those of [`Grid::lattice`], and [`Error::Parameter`] for a cost that is not positive
/// and finite.
pub fn astar(
    grid: &Grid<'_>,
    start: Point,
    goal: Point,
    options: &PlanOptions,
) -> Result<AStarPlan, Error> {
    let clock = Instant::now();
    let mut lattice = grid.lattice(Some(start), Some(goal))?;
    let costs: Costs = options.costs()?;
    Variant::PathpD.preprocess(&mut lattice, options.inflate);
    let enlarge_seconds = clock.elapsed().as_secs_f64();
    let clock = Instant::now();
    let found = search(&lattice, costs, options.corner_cutting)?;
    let metrics = found
        .route
        .as_ref()
        .map(|route| measure(route, costs, grid.cell_size()));
    Ok(AStarPlan {
        lattice,
        goal_distance: found.goal_distance,
        route: found.route,
        metrics,
        expanded: found.expanded,
        seconds: (enlarge_seconds, clock.elapsed().as_secs_f64()),
    })
}

/// What one search found.
#[derive(Clone, Debug)]
pub struct Search {
    /// Cost to the goal of every cell the search closed (`inf` elsewhere).
    pub goal_distance: Vec<f64>,
    /// The route, start first, or `None` when the goal is unreachable.
    pub route: Option<Route>,
    /// Cells expanded.
    pub expanded: usize,
}

/// A* from the lattice's goal to its start over its traversable cells, with `costs`
/// and the corner rule.
///
/// # Errors
/// [`Error::Parameter`] when the lattice lacks a start or a goal; [`Error::Cancelled`].
pub fn search(lattice: &Lattice, costs: Costs, corner_cutting: bool) -> Result<Search, Error> {
    let (Some(start), Some(goal)) = (lattice.start(), lattice.goal()) else {
        return Err(Error::Parameter("a search needs a start and a goal".into()));
    };
    let (width, height) = (lattice.width(), lattice.height());
    let octile =
        |from: Point, to: Point| costs.estimate(from.0.abs_diff(to.0), from.1.abs_diff(to.1));
    let mut g = vec![f64::INFINITY; width * height];
    let mut closed = vec![false; width * height];
    let mut towards_goal = vec![usize::MAX; width * height];
    let mut heap = BinaryHeap::new();
    let index = |(x, y): Point| y * width + x;
    g[index(goal)] = 0.0;
    heap.push(Open {
        f: octile(goal, start),
        g: 0.0,
        cell: index(goal),
    });
    let mut expanded = 0;
    while let Some(Open { g: cost, cell, .. }) = heap.pop() {
        if closed[cell] {
            continue;
        }
        if expanded % 65_536 == 0 {
            crate::cancel::check()?;
        }
        closed[cell] = true;
        expanded += 1;
        let point = (cell % width, cell / width);
        if point == start {
            break;
        }
        for dir in Direction::RING {
            let Some(next) = lattice.step(point, dir, corner_cutting) else {
                continue;
            };
            let next_cell = index(next);
            let candidate = cost + costs.of(dir);
            if !closed[next_cell] && candidate < g[next_cell] {
                g[next_cell] = candidate;
                towards_goal[next_cell] = cell;
                heap.push(Open {
                    f: candidate + octile(next, start),
                    g: candidate,
                    cell: next_cell,
                });
            }
        }
    }
    let route = closed[index(start)].then(|| {
        let mut cells = vec![start];
        let mut cell = index(start);
        while cell != index(goal) {
            cell = towards_goal[cell];
            cells.push((cell % width, cell / width));
        }
        Route { cells }
    });
    let goal_distance = g
        .iter()
        .zip(&closed)
        .map(|(&value, &done)| if done { value } else { f64::INFINITY })
        .collect();
    Ok(Search {
        goal_distance,
        route,
        expanded,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::plan;

    #[test]
    fn astar_cost_equals_the_exact_goal_distance() {
        let (width, height) = (30, 20);
        let mut cells = vec![0u8; width * height];
        for y in 3..17 {
            cells[y * width + 12] = 2;
        }
        for x in 18..28 {
            cells[8 * width + x] = 1;
        }
        let grid = Grid::new(width, height, &cells).unwrap();
        let options = PlanOptions::of(Variant::PathpD);
        for (start, goal) in [((2, 10), (27, 10)), ((1, 1), (28, 18)), ((20, 4), (20, 12))] {
            let found = astar(&grid, start, goal, &options).unwrap();
            let ca = plan(&grid, start, goal, &options).unwrap();
            let (a, b) = (found.metrics.unwrap(), ca.metrics.unwrap());
            assert_eq!(a.cost, b.cost, "{start:?} -> {goal:?}");
            let route = found.route.unwrap();
            assert_eq!(route.cells.first(), Some(&start));
            assert_eq!(route.cells.last(), Some(&goal));
            assert!(found.expanded <= width * height);
        }
    }

    #[test]
    fn unreachable_goal_has_no_route() {
        let cells = [0, 2, 0, 0, 2, 0];
        let grid = Grid::new(3, 2, &cells).unwrap();
        let options = PlanOptions {
            inflate: 0,
            ..PlanOptions::default()
        };
        let found = astar(&grid, (0, 0), (2, 1), &options).unwrap();
        assert!(found.route.is_none());
    }

    #[test]
    fn diagonals_cheaper_than_laterals_keep_the_route_optimal() {
        // A heuristic of octile form overestimates here (2.5 against 1.5).
        let cells = [0, 0, 0, 2, 0, 0, 0, 0];
        let grid = Grid::new(4, 2, &cells).unwrap();
        let options = PlanOptions {
            inflate: 0,
            lateral_cost: Some(1.0),
            diagonal_cost: Some(0.5),
            ..PlanOptions::default()
        };
        let found = astar(&grid, (0, 0), (3, 1), &options).unwrap();
        assert_eq!(found.metrics.unwrap().cost, 1.5);
    }
}
