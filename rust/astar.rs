//! An optimal 8-connected A* on the enlarged lattice, with PATHP+D's costs: the
//! comparison the paper left for future work. It is not part of the CA model.

use crate::bits::Direction;
use crate::error::Error;
use crate::lattice::{Lattice, Point};
use crate::metrics::{measure, Metrics};
use crate::planner::{map_lattice, PlanOptions, Variant};
use crate::route::Route;
use crate::rules::enlarge;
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

/// Octile distance with costs K_L / K_D: a lower bound of the cost of any path,
/// and consistent (it changes by at most the cost of each move).
fn octile(a: Point, b: Point, lateral: f64, diagonal: f64) -> f64 {
    let (dx, dy) = (a.0.abs_diff(b.0) as f64, a.1.abs_diff(b.1) as f64);
    let (short, long) = (dx.min(dy), dx.max(dy));
    diagonal.min(2.0 * lateral) * short + lateral * (long - short)
}

/// Searches from the goal towards the start (so the closed cells' costs are goal
/// distances, like the CA field) on the lattice after `options.inflate` enlargement
/// steps, walls and obstacles distinct, no shading; costs K_L / K_D default to 1 / 1.5.
///
/// # Errors
/// Those of [`map_lattice`], and [`Error::InvalidParameter`] for a cost that is not
/// positive and finite.
pub fn astar(
    width: usize,
    height: usize,
    cells: &[u8],
    start: Point,
    goal: Point,
    options: &PlanOptions,
) -> Result<AStarPlan, Error> {
    let lateral = options
        .lateral_cost
        .unwrap_or(Variant::PathpD.lateral_cost());
    let diagonal = options
        .diagonal_cost
        .unwrap_or(Variant::PathpD.diagonal_cost());
    for (name, cost) in [("kl", lateral), ("kd", diagonal)] {
        if !(cost.is_finite() && cost > 0.0) {
            return Err(Error::InvalidParameter(format!(
                "{name} must be a positive finite cost, not {cost}"
            )));
        }
    }
    let clock = Instant::now();
    let mut lattice = map_lattice(width, height, cells, start, goal)?;
    enlarge(&mut lattice, options.inflate);
    let enlarge_seconds = clock.elapsed().as_secs_f64();

    let clock = Instant::now();
    let mut g = vec![f64::INFINITY; width * height];
    let mut closed = vec![false; width * height];
    let mut towards_goal = vec![usize::MAX; width * height];
    let mut heap = BinaryHeap::new();
    let index = |(x, y): Point| y * width + x;
    g[index(goal)] = 0.0;
    heap.push(Open {
        f: octile(goal, start, lateral, diagonal),
        g: 0.0,
        cell: index(goal),
    });
    let mut expanded = 0;
    while let Some(Open { g: cost, cell, .. }) = heap.pop() {
        if closed[cell] {
            continue;
        }
        closed[cell] = true;
        expanded += 1;
        let point = (cell % width, cell / width);
        if point == start {
            break;
        }
        for dir in Direction::RING {
            let Some(next) = lattice.step(point, dir, options.corner_cutting) else {
                continue;
            };
            let next_cell = index(next);
            let step = if dir.is_diagonal() { diagonal } else { lateral };
            let candidate = cost + step;
            if !closed[next_cell] && candidate < g[next_cell] {
                g[next_cell] = candidate;
                towards_goal[next_cell] = cell;
                heap.push(Open {
                    f: candidate + octile(next, start, lateral, diagonal),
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
    let metrics = route
        .as_ref()
        .map(|route| measure(route, lateral, diagonal, options.cell_size));
    let goal_distance = g
        .iter()
        .zip(&closed)
        .map(|(&value, &done)| if done { value } else { f64::INFINITY })
        .collect();
    Ok(AStarPlan {
        lattice,
        goal_distance,
        route,
        metrics,
        expanded,
        seconds: (enlarge_seconds, clock.elapsed().as_secs_f64()),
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
        let options = PlanOptions::default();
        for (start, goal) in [((2, 10), (27, 10)), ((1, 1), (28, 18)), ((20, 4), (20, 12))] {
            let found = astar(width, height, &cells, start, goal, &options).unwrap();
            let ca = plan(
                width,
                height,
                &cells,
                start,
                goal,
                Variant::PathpD,
                &options,
            )
            .unwrap();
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
        let options = PlanOptions {
            inflate: 0,
            ..PlanOptions::default()
        };
        let found = astar(3, 2, &cells, (0, 0), (2, 1), &options).unwrap();
        assert!(found.route.is_none());
    }

    #[test]
    fn heuristic_never_overestimates() {
        assert_eq!(octile((0, 0), (3, 1), 1.0, 1.5), 3.5);
        assert_eq!(octile((0, 0), (3, 3), 1.0, 3.0), 6.0);
    }
}
