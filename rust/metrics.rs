//! The measures of a route (docs/model.md §7).

use crate::costs::Costs;
use crate::route::Route;

/// Measures of one route.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Metrics {
    /// 1 per lateral and 1.5 per diagonal move, for every variant (the paper's unit).
    pub distance: f64,
    /// Cost under the planner's own K_L / K_D (= GD(start) in exact mode).
    pub cost: f64,
    /// Euclidean length (1 and √2 per move) times the cell size.
    pub length: f64,
    /// Moves (cells - 1).
    pub moves: usize,
    /// Lateral moves.
    pub lateral: usize,
    /// Diagonal moves.
    pub diagonal: usize,
    /// Heading changes along the route (the initial heading does not count).
    pub rotations: usize,
    /// Sum of the absolute heading changes, in degrees.
    pub turning_deg: f64,
}

/// Measures a route planned with `costs` on cells of `cell_size` metres (1 for lengths
/// in cells).
///
/// ```
/// use caplan::{measure, Costs, Route};
/// let route = Route { cells: vec![(0, 0), (1, 0), (2, 1), (3, 2)] };
/// let metrics = measure(&route, Costs::default(), 1.0);
/// assert_eq!((metrics.distance, metrics.rotations, metrics.turning_deg), (4.0, 1, 45.0));
/// ```
pub fn measure(route: &Route, costs: Costs, cell_size: f64) -> Metrics {
    let mut metrics = Metrics::default();
    let mut heading: Option<i64> = None;
    for pair in route.cells.windows(2) {
        let dx = pair[1].0 as i64 - pair[0].0 as i64;
        let dy = pair[1].1 as i64 - pair[0].1 as i64;
        debug_assert!(dx.abs() <= 1 && dy.abs() <= 1 && (dx, dy) != (0, 0));
        if dx != 0 && dy != 0 {
            metrics.diagonal += 1;
        } else {
            metrics.lateral += 1;
        }
        // Headings in eighths of a turn, counter-clockwise from east (y grows downwards).
        let eighth = match (dx, -dy) {
            (1, 0) => 0,
            (1, 1) => 1,
            (0, 1) => 2,
            (-1, 1) => 3,
            (-1, 0) => 4,
            (-1, -1) => 5,
            (0, -1) => 6,
            _ => 7,
        };
        if let Some(previous) = heading {
            let change = (eighth - previous).rem_euclid(8);
            let eighths = change.min(8 - change);
            if eighths != 0 {
                metrics.rotations += 1;
                metrics.turning_deg += 45.0 * eighths as f64;
            }
        }
        heading = Some(eighth);
    }
    let (lateral, diagonal) = (metrics.lateral as f64, metrics.diagonal as f64);
    metrics.moves = metrics.lateral + metrics.diagonal;
    metrics.distance = lateral + 1.5 * diagonal;
    metrics.cost = lateral * costs.lateral() + diagonal * costs.diagonal();
    metrics.length = (lateral + diagonal * std::f64::consts::SQRT_2) * cell_size;
    metrics
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_u_turn_is_one_rotation_of_180_degrees() {
        let route = Route {
            cells: vec![(0, 0), (1, 0), (0, 0)],
        };
        let metrics = measure(&route, Costs::new(1.0, 1.0).unwrap(), 0.07);
        assert_eq!((metrics.rotations, metrics.turning_deg), (1, 180.0));
        assert!((metrics.length - 0.14).abs() < 1e-12);
    }

    #[test]
    fn a_single_cell_route_has_zero_metrics() {
        let metrics = measure(
            &Route {
                cells: vec![(3, 3)],
            },
            Costs::default(),
            1.0,
        );
        assert_eq!(metrics, Metrics::default());
    }

    #[test]
    fn straight_routes_do_not_rotate() {
        let route = Route {
            cells: (0..5).map(|i| (i, i)).collect(),
        };
        let metrics = measure(&route, Costs::default(), 1.0);
        assert_eq!(
            (metrics.rotations, metrics.diagonal, metrics.cost),
            (0, 4, 6.0)
        );
    }
}
