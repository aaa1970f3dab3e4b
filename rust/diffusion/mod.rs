//! Phase 3 (docs/model.md §4): rules GDLS and GDDS spread the goal distance (GD).
//!
//! Three kernels compute the two modes:
//! - **exact**, costs with a small rational ratio K_D/K_L (1/1.5, 1/1, …): [`wave`], a
//!   clock that counts cost units (1/1.5: a lateral step takes 2 ticks, a diagonal one
//!   3). A cell's first arrival is its exact cheapest cost. It runs on 8 × 8 tiles of
//!   cells, one `u64` each, and visits a tile only on the ticks the front crosses it,
//!   so the work is linear in the map size; [`ticks`] keeps each cell's tick.
//! - **exact**, any other positive costs (K_D = √2, …): [`dijkstra`] over cells, since
//!   no integer clock fits the costs.
//! - **literal**, the paper's wording: [`literal`], one CA step per ring of cells,
//!   values taken once and kept, until the start has a value.
//!
//! [`bounded`] stops an exact wave early around the start, as A* would, for plans that
//! only need the route.

pub mod bounded;
mod dijkstra;
mod literal;
mod ticks;
mod wave;

pub use crate::options::DiffusionOptions;

use crate::bits::{neighbour_word, BitPlane};
use crate::direction::Direction;
use crate::error::Error;
use crate::lattice::{Lattice, Point};
use wave::{cost_wave, Prune};

/// Largest tick count of one step the wave accepts; other ratios use Dijkstra.
const MAX_TICKS: u64 = 32;

/// The goal distance of every cell, row-major; `f64::INFINITY` where a cell has no GD.
#[derive(Clone, Debug, PartialEq)]
pub struct DistanceField {
    width: usize,
    height: usize,
    values: Vec<f64>,
    /// CA steps: wave ticks (exact, rational costs), settled cost levels (exact,
    /// other costs) or rings (literal).
    pub steps: usize,
}

impl DistanceField {
    /// Columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// All values, row-major `[y * width + x]`.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// All values, mutable (for fields kept up to date cell by cell).
    pub(crate) fn values_mut(&mut self) -> &mut [f64] {
        &mut self.values
    }

    /// Consumes the field into its values.
    pub fn into_values(self) -> Vec<f64> {
        self.values
    }

    /// GD of `(x, y)`.
    #[inline]
    pub fn get(&self, x: usize, y: usize) -> f64 {
        self.values[y * self.width + x]
    }
}

/// How to compare the goal distances of a field: in the wave's integer ticks when the
/// costs have a small integer ratio (every value is then a whole number of ticks, also
/// a literal field's to within far less than a tick), else as floats within a
/// tolerance that stays far below the smallest step, whatever the costs' scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Levels {
    /// Cost of one tick, when the costs have a small integer ratio.
    unit: Option<f64>,
    /// The cheaper of the two step costs.
    smallest_step: f64,
}

impl Levels {
    /// The levels of a field built with `costs`.
    pub fn of(costs: crate::Costs) -> Levels {
        let (lateral, diagonal) = (costs.lateral(), costs.diagonal());
        Levels {
            unit: tick_ratio(lateral, diagonal).map(|(ticks, _)| lateral / ticks as f64),
            smallest_step: lateral.min(diagonal),
        }
    }

    /// The level of a goal distance: its whole number of ticks, or the value itself.
    #[inline]
    pub fn level(&self, value: f64) -> f64 {
        match self.unit {
            Some(unit) => (value / unit).round(),
            None => value,
        }
    }

    /// Whether two levels are the same: exactly for ticks; for floats within
    /// `1e-9` of their size (sums of irrational costs differ in the last bits along
    /// paths of equal cost), never more than a quarter of the smallest step.
    #[inline]
    pub fn same(&self, a: f64, b: f64) -> bool {
        match self.unit {
            Some(_) => a == b,
            None => {
                let tolerance = (1e-9 * a.abs().max(b.abs())).min(0.25 * self.smallest_step);
                (a - b).abs() <= tolerance
            }
        }
    }
}

/// The lattice's goal, which every diffusion starts from.
fn goal_of(lattice: &Lattice) -> Result<Point, Error> {
    lattice
        .goal()
        .ok_or_else(|| Error::Parameter("the lattice has no goal".into()))
}

/// Spreads the goal distance over the traversable cells of `lattice`.
///
/// # Errors
/// [`Error::Parameter`] when the lattice has no goal.
///
/// ```
/// use caplan::{diffuse_goal_distance, DiffusionOptions, Lattice};
/// let lattice = Lattice::from_ascii("G..\n...").unwrap();
/// let field = diffuse_goal_distance(&lattice, &DiffusionOptions::default()).unwrap();
/// assert_eq!(field.values(), &[0.0, 1.0, 2.0, 1.0, 1.5, 2.5]);
/// ```
pub fn diffuse_goal_distance(
    lattice: &Lattice,
    options: &DiffusionOptions,
) -> Result<DistanceField, Error> {
    let goal = goal_of(lattice)?;
    if options.literal {
        return Ok(literal::literal_rings(lattice, options, goal));
    }
    let costs = options.costs;
    Ok(match tick_ratio(costs.lateral(), costs.diagonal()) {
        Some((lateral_ticks, diagonal_ticks)) => {
            cost_wave(lattice, options, goal, lateral_ticks, diagonal_ticks, None)
        }
        None => dijkstra::dijkstra(lattice, options, goal),
    })
}

/// [`diffuse_goal_distance`] with `options.stop_at` set, leaving out what no path to
/// it within `bound` can use: the cells whose GD plus the estimate of their cost to
/// `stop_at` ([`crate::Costs::estimate`]) exceeds `bound`, A*'s pruning. Every cell
/// within the bound keeps its exact GD; the others are infinite or above their GD.
/// `None` when the costs take Dijkstra or the literal rings, or without `stop_at`:
/// only the exact wave prunes.
///
/// # Errors
/// Those of [`diffuse_goal_distance`].
///
/// ```
/// use caplan::diffusion::diffuse_goal_distance_within;
/// use caplan::{DiffusionOptions, Lattice};
/// let lattice = Lattice::from_ascii(&format!("G{}S", ".".repeat(30))).unwrap();
/// let options = DiffusionOptions { stop_at: Some((31, 0)), ..Default::default() };
/// let field = diffuse_goal_distance_within(&lattice, &options, 31.0).unwrap().unwrap();
/// assert_eq!(field.get(31, 0), 31.0);
/// ```
pub fn diffuse_goal_distance_within(
    lattice: &Lattice,
    options: &DiffusionOptions,
    bound: f64,
) -> Result<Option<DistanceField>, Error> {
    let goal = goal_of(lattice)?;
    Ok(bounded_wave_ticks(options)
        .zip(options.stop_at)
        .map(|((lateral, diagonal), stop)| {
            let unit = options.costs.lateral() / lateral as f64;
            // The largest whole tick within the bound (nudged up past rounding).
            let limit = (bound / unit + 1e-9).floor().max(0.0) as usize;
            cost_wave(
                lattice,
                options,
                goal,
                lateral,
                diagonal,
                Some(Prune { stop, limit }),
            )
        }))
}

/// The wave ticks `(lateral, diagonal)` of a diffusion that [`diffuse_goal_distance_within`]
/// can bound: exact, rational costs, stopping at a cell.
pub(crate) fn bounded_wave_ticks(options: &DiffusionOptions) -> Option<(u64, u64)> {
    let bounded = options.stop_at.is_some() && !options.literal;
    bounded
        .then(|| tick_ratio(options.costs.lateral(), options.costs.diagonal()))
        .flatten()
}

/// [`crate::Costs::estimate`] in ticks of `lateral` and `diagonal`: never above the
/// true cost and consistent, so A*'s pruning keeps every cheapest path.
pub(crate) fn estimate_ticks(dx: usize, dy: usize, (lateral, diagonal): (u64, u64)) -> u64 {
    crate::costs::estimate(dx, dy, lateral, diagonal)
}

/// Integer ticks `(lateral, diagonal)` with the ratio K_D/K_L, if a small one exists.
pub(crate) fn tick_ratio(lateral_cost: f64, diagonal_cost: f64) -> Option<(u64, u64)> {
    let ratio = diagonal_cost / lateral_cost;
    (1..=MAX_TICKS).find_map(|lateral| {
        let diagonal = (ratio * lateral as f64).round();
        let exact = (diagonal / lateral as f64 - ratio).abs() <= 1e-12 * ratio;
        (diagonal >= 1.0 && diagonal <= MAX_TICKS as f64 && exact)
            .then_some((lateral, diagonal as u64))
    })
}

/// Per diagonal direction, the cells from which that move passes only traversable
/// orthogonal cells (the Moving AI rule); `None` when corners may be cut.
fn diagonal_permits(
    lattice: &Lattice,
    traversable: &BitPlane,
    corner_cutting: bool,
) -> Option<[BitPlane; 4]> {
    if corner_cutting {
        return None;
    }
    let words_per_row = traversable.words_per_row();
    Some(Direction::DIAGONAL.map(|dir| {
        let (first, second) = dir.components();
        let mut plane = BitPlane::new(lattice.width(), lattice.height());
        for (index, word) in plane.words_mut().iter_mut().enumerate() {
            let (y, column) = (index / words_per_row, index % words_per_row);
            *word = traversable.words()[index]
                & neighbour_word(traversable, first, y, column, false)
                & neighbour_word(traversable, second, y, column, false);
        }
        plane
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::costs::Costs;

    fn field(text: &str, options: DiffusionOptions) -> Vec<f64> {
        let lattice = Lattice::from_ascii(text).unwrap();
        diffuse_goal_distance(&lattice, &options)
            .unwrap()
            .into_values()
    }

    fn costs(lateral: f64, diagonal: f64) -> DiffusionOptions {
        DiffusionOptions::exact(Costs::new(lateral, diagonal).unwrap())
    }

    #[test]
    fn tick_ratios_of_the_variants() {
        assert_eq!(tick_ratio(1.0, 1.5), Some((2, 3)));
        assert_eq!(tick_ratio(1.0, 1.0), Some((1, 1)));
        assert_eq!(tick_ratio(0.7, 1.05), Some((2, 3)));
        assert_eq!(tick_ratio(1.0, std::f64::consts::SQRT_2), None);
    }

    #[test]
    fn exact_wave_uses_two_laterals_or_one_diagonal() {
        let values = field("G...\n....\n....", DiffusionOptions::default());
        assert_eq!(
            values,
            vec![0.0, 1.0, 2.0, 3.0, 1.0, 1.5, 2.5, 3.5, 2.0, 2.5, 3.0, 4.0]
        );
    }

    #[test]
    fn blocked_cells_and_unreachable_cells_have_no_gd() {
        let values = field("G#.\n##.\n...", DiffusionOptions::default());
        assert_eq!(values[0], 0.0);
        assert!(values[1..].iter().all(|v| v.is_infinite()));
    }

    #[test]
    fn corner_cutting_off_forbids_squeezing_between_blocked_cells() {
        let text = "G#\n#.";
        let cut = field(text, DiffusionOptions::default());
        assert_eq!(cut[3], 1.5);
        let no_cut = field(
            text,
            DiffusionOptions {
                corner_cutting: false,
                ..Default::default()
            },
        );
        assert!(no_cut[3].is_infinite());
    }

    #[test]
    fn dijkstra_handles_irrational_costs() {
        let values = field("G..\n...", costs(1.0, std::f64::consts::SQRT_2));
        assert_eq!(values[4], std::f64::consts::SQRT_2);
        assert_eq!(values[5], 1.0 + std::f64::consts::SQRT_2);
    }

    #[test]
    fn literal_mode_takes_the_lowest_neighbour_and_stops_at_the_start() {
        let options = DiffusionOptions {
            literal: true,
            ..Default::default()
        };
        let values = field("G....\n..S..\n.....", options);
        // Ring 1 around the goal, then ring 2 reaches the start and the spread stops.
        assert_eq!(&values[..4], &[0.0, 1.0, 2.0, f64::INFINITY]);
        assert_eq!(&values[5..8], &[1.0, 1.5, 2.5]);
    }

    #[test]
    fn stop_at_ends_the_wave_once_the_cell_is_settled() {
        let options = DiffusionOptions {
            stop_at: Some((1, 0)),
            ..Default::default()
        };
        let values = field("G.....", options);
        assert_eq!(values[1], 1.0);
        assert!(values[5].is_infinite());
    }
}
