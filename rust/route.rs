//! Phase 4 (docs/model.md §5): the route descends the goal distance from the start to the goal.

use crate::diffusion::{DiffusionOptions, DistanceField, Levels};
use crate::direction::Direction;
use crate::lattice::{Lattice, Point};

/// The tie order of the route's last rule (docs/model.md §5).
const TIE_ORDER: [Direction; 8] = [
    Direction::NW,
    Direction::W,
    Direction::SW,
    Direction::N,
    Direction::S,
    Direction::NE,
    Direction::E,
    Direction::SE,
];

/// A route: every cell from the start to the goal, both included.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Route {
    /// The cells, start first, goal last.
    pub cells: Vec<Point>,
}

impl AsRef<[Point]> for Route {
    fn as_ref(&self) -> &[Point] {
        &self.cells
    }
}

/// Walks from the lattice's start to its goal, each step to the neighbour that lies on
/// a cheapest path (literal mode: any neighbour with a lower GD) with the lowest GD,
/// then the smallest Euclidean distance to the goal, then the first in the order
/// NW, W, SW, N, S, NE, E, SE. `None` when the start has no GD.
///
/// Goal distances are compared in the units the field was built in ([`Levels`]): the
/// wave's integer ticks, exactly, when the costs have a small integer ratio, so the walk
/// is exact at any positive finite costs. Every step goes to a strictly lower GD, so the
/// walk ends. Should rounding leave no neighbour on a cheapest path (sums of costs of
/// very different sizes), the walk takes the lower neighbour that the rule comes
/// nearest to.
///
/// ```
/// use caplan::{diffuse_goal_distance, extract_route, DiffusionOptions, Lattice};
/// let lattice = Lattice::from_ascii("S..\n...\n..G").unwrap();
/// let options = DiffusionOptions::default();
/// let field = diffuse_goal_distance(&lattice, &options).unwrap();
/// let route = extract_route(&lattice, &field, &options).unwrap();
/// assert_eq!(route.cells, vec![(0, 0), (1, 1), (2, 2)]);
/// ```
pub fn extract_route(
    lattice: &Lattice,
    field: &DistanceField,
    options: &DiffusionOptions,
) -> Option<Route> {
    let (start, goal) = (lattice.start()?, lattice.goal()?);
    if !field.get(start.0, start.1).is_finite() {
        return None;
    }
    let levels = Levels::of(options.costs);
    let mut cells = vec![start];
    let mut current = start;
    // The GD strictly decreases along the route, so it visits each cell at most once.
    let limit = lattice.width() * lattice.height();
    while current != goal {
        if cells.len() > limit {
            return None;
        }
        let here = levels.level(field.get(current.0, current.1));
        // (cell, level, squared distance to the goal) of the best candidate, and of
        // the nearest to the cheapest-path rule among the lower neighbours.
        let mut best: Option<(Point, f64, usize)> = None;
        let mut nearest: Option<(Point, f64)> = None;
        for dir in TIE_ORDER {
            let Some(next) = lattice.step(current, dir, options.corner_cutting) else {
                continue;
            };
            let value = field.get(next.0, next.1);
            if !value.is_finite() {
                continue;
            }
            let there = levels.level(value);
            if there >= here || levels.same(there, here) {
                continue;
            }
            let through = there + levels.level(options.cost(dir));
            if !nearest.is_some_and(|(_, gap)| (through - here).abs() >= gap) {
                nearest = Some((next, (through - here).abs()));
            }
            if !options.literal && !levels.same(through, here) {
                continue;
            }
            let to_goal = squared_distance(next, goal);
            let better = match best {
                None => true,
                Some((_, best_level, best_to_goal)) => {
                    if levels.same(there, best_level) {
                        to_goal < best_to_goal
                    } else {
                        there < best_level
                    }
                }
            };
            if better {
                best = Some((next, there, to_goal));
            }
        }
        let next = match (best, nearest) {
            (Some((next, _, _)), _) | (None, Some((next, _))) => next,
            (None, None) => return None,
        };
        cells.push(next);
        current = next;
    }
    Some(Route { cells })
}

fn squared_distance(a: Point, b: Point) -> usize {
    let dx = a.0.abs_diff(b.0);
    let dy = a.1.abs_diff(b.1);
    dx * dx + dy * dy
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diffusion::diffuse_goal_distance;

    fn route(text: &str, options: DiffusionOptions) -> Option<Vec<Point>> {
        let lattice = Lattice::from_ascii(text).unwrap();
        let field = diffuse_goal_distance(&lattice, &options).unwrap();
        extract_route(&lattice, &field, &options).map(|route| route.cells)
    }

    #[test]
    fn unit_costs_break_ties_by_distance_to_goal() {
        // With 1/1 costs every first step east, north-east or south-east is on a cheapest
        // path; the one nearest the goal wins.
        let options = DiffusionOptions::exact(crate::Costs::new(1.0, 1.0).unwrap());
        let cells = route(".....\nS...G\n.....", options).unwrap();
        assert_eq!(cells, vec![(0, 1), (1, 1), (2, 1), (3, 1), (4, 1)]);
    }

    #[test]
    fn lower_gd_prefers_the_diagonal_on_cheapest_paths() {
        let cells = route("S..\n...\n..G", DiffusionOptions::default()).unwrap();
        assert_eq!(cells, vec![(0, 0), (1, 1), (2, 2)]);
    }

    #[test]
    fn tie_order_decides_between_equal_candidates() {
        // Goal straight below: W-side and E-side detours are symmetric; NW/W/SW come first.
        let options = DiffusionOptions::exact(crate::Costs::new(1.0, 1.0).unwrap());
        let cells = route("...\n.S.\n.#.\n.G.", options).unwrap();
        assert_eq!(cells, vec![(1, 1), (0, 2), (1, 3)]);
    }

    #[test]
    fn no_gd_at_the_start_means_no_route() {
        assert_eq!(route("S#G", DiffusionOptions::default()), None);
    }

    #[test]
    fn start_equal_to_goal_is_a_one_cell_route() {
        let lattice = {
            let mut lattice = Lattice::from_ascii("G..").unwrap();
            lattice.set_start((0, 0));
            lattice
        };
        let options = DiffusionOptions::default();
        let field = diffuse_goal_distance(&lattice, &options).unwrap();
        assert_eq!(
            extract_route(&lattice, &field, &options).unwrap().cells,
            vec![(0, 0)]
        );
    }
}
