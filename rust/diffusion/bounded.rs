//! The field a route needs, found like A* (docs/model.md §4, stop at start): bounded
//! waves around the start first, the whole field when no bound provably holds the
//! route.

use super::{
    bounded_wave_ticks, diffuse_goal_distance, diffuse_goal_distance_within, estimate_ticks,
    DiffusionOptions, DistanceField,
};
use crate::direction::Direction;
use crate::error::Error;
use crate::lattice::{Lattice, Point};

/// Bounds tried, in turn, by a diffusion that stops at the start: the start-goal
/// estimate times one plus each of these (the excess triples). A* settles only the
/// cells whose cost plus the estimate stays within the route's cost; the bounded wave
/// does the same once a bound holds the route, and the whole field decides when none
/// does. A bound that falls short costs its wave for nothing.
const BOUND_EXCESS: [f64; 3] = [0.04, 0.12, 0.36];

/// Lattices smaller than this many cells skip the bounds: their whole wave costs less
/// than the tries (a 100 × 100 room map: 0.085 ms for the wave, 0.157 ms with the
/// three bounds its route needs).
pub const BOUNDED_FROM_CELLS: usize = 1 << 16;

/// The field and the route (`extract` of the field) on `lattice` from `start`. A
/// diffusion that stops at the start, on a lattice of at least `bounded_from_cells`
/// cells, tries the bounds of [`BOUND_EXCESS`] first and keeps the first whose route
/// provably is the whole field's.
///
/// # Errors
/// Those of [`diffuse_goal_distance`].
pub fn field_and_route<R: AsRef<[Point]>>(
    lattice: &Lattice,
    diffusion: &DiffusionOptions,
    start: Point,
    bounded_from_cells: usize,
    mut extract: impl FnMut(&DistanceField) -> Option<R>,
) -> Result<(DistanceField, Option<R>), Error> {
    let large = lattice.width() * lattice.height() >= bounded_from_cells;
    let bounded = bounded_wave_ticks(diffusion).filter(|_| large);
    if let (Some(ticks), Some(goal)) = (bounded, lattice.goal()) {
        let unit = diffusion.costs.lateral() / ticks.0 as f64;
        let estimate = estimate_ticks(start.0.abs_diff(goal.0), start.1.abs_diff(goal.1), ticks);
        // A step's worth of slack, so that the cheapest paths' neighbours fit too.
        let slack = 2 * ticks.0.max(ticks.1);
        for excess in BOUND_EXCESS {
            let bound = (estimate as f64 * (1.0 + excess)).ceil() as u64 + slack;
            let Some(field) =
                diffuse_goal_distance_within(lattice, diffusion, bound as f64 * unit)?
            else {
                break;
            };
            if !field.get(start.0, start.1).is_finite() {
                // The start lies beyond this bound.
                continue;
            }
            let route = extract(&field);
            let holds = route.as_ref().is_some_and(|route| {
                route_holds_within(lattice, &field, route.as_ref(), start, (bound, ticks, unit))
            });
            if holds {
                return Ok((field, route));
            }
            // The route touches cells past the bound: only the whole field decides.
            break;
        }
    }
    let field = diffuse_goal_distance(lattice, diffusion)?;
    let route = extract(&field);
    Ok((field, route))
}

/// Whether `route`, extracted from a field bounded by `bound` ticks around `start`, is
/// the route of the whole field. Cells whose tick plus estimate is within the bound
/// hold their exact GD; any other cell costs more than the bound minus its estimate.
/// So the route is the same when its cells are within the bound and each neighbour of
/// a route cell is within it or costs more than that cell: no route rule picks it.
fn route_holds_within(
    lattice: &Lattice,
    field: &DistanceField,
    route: &[Point],
    start: Point,
    (bound, ticks, unit): (u64, (u64, u64), f64),
) -> bool {
    let estimate = |(x, y): Point| estimate_ticks(x.abs_diff(start.0), y.abs_diff(start.1), ticks);
    // The cell's tick, if the field holds one within the bound.
    let within = |(x, y): Point| {
        let value = field.get(x, y);
        let tick = (value / unit).round() as u64;
        (value.is_finite() && tick + estimate((x, y)) <= bound).then_some(tick)
    };
    let last = route.len().saturating_sub(1);
    route.iter().enumerate().all(|(index, &cell)| {
        let Some(tick) = within(cell) else {
            return false;
        };
        // The goal chooses nothing. Every traversable neighbour counts, whatever the
        // corner rule (the check covers more cells than the route may step to).
        index == last
            || Direction::RING
                .iter()
                .all(|&dir| match lattice.step(cell, dir, true) {
                    None => true,
                    Some(neighbour) => {
                        within(neighbour).is_some() || bound >= estimate(neighbour) + tick
                    }
                })
    })
}
