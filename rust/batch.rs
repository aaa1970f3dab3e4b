//! Many plans on one map, in parallel: the comparison runs (docs/model.md §8).

use crate::error::{Endpoint, Error};
use crate::grid::Grid;
use crate::lattice::{Lattice, Point};
use crate::metrics::Metrics;
use crate::options::PlanOptions;
use crate::planner::{plan, PhaseStats, PhaseTimings};
use crate::route::Route;
use crate::variant::Variant;
use rayon::prelude::*;

/// One plan of a batch, without the per-cell arrays.
#[derive(Clone, Debug)]
pub struct PlanSummary {
    /// Index of the pair in the batch.
    pub pair: usize,
    /// The variant planned with.
    pub variant: Variant,
    /// The route, if any.
    pub route: Option<Route>,
    /// Its metrics.
    pub metrics: Option<Metrics>,
    /// Whether the shading was dropped.
    pub shading_dropped: bool,
    /// What each phase did.
    pub stats: PhaseStats,
    /// Seconds per phase.
    pub timings: PhaseTimings,
}

/// Plans every pair with each of `variants` (the other options from `options`), in
/// parallel; results in pair-major order (pair 0 with each variant, then pair 1, …).
///
/// # Errors
/// A bad endpoint or option, checked before anything is planned.
pub fn plan_many(
    grid: &Grid<'_>,
    pairs: &[(Point, Point)],
    variants: &[Variant],
    options: &PlanOptions,
) -> Result<Vec<PlanSummary>, Error> {
    options.costs()?;
    for &(start, goal) in pairs {
        grid.check_endpoint(Endpoint::Start, start)?;
        grid.check_endpoint(Endpoint::Goal, goal)?;
    }
    let jobs: Vec<(usize, Variant)> = (0..pairs.len())
        .flat_map(|pair| variants.iter().map(move |&variant| (pair, variant)))
        .collect();
    let token = crate::cancel::current();
    jobs.par_iter()
        .map(|&(pair, variant)| {
            let (start, goal) = pairs[pair];
            let options = PlanOptions {
                variant,
                ..*options
            };
            let result =
                crate::cancel::within(token.as_ref(), || plan(grid, start, goal, &options))?;
            Ok(PlanSummary {
                pair,
                variant,
                route: result.route,
                metrics: result.metrics,
                shading_dropped: result.shading_dropped,
                stats: result.stats,
                timings: result.timings,
            })
        })
        .collect()
}

/// The lattice of `options.variant` after phases 1 and 2 with no start or goal written
/// in: its free cells are those a comparison may draw endpoints from.
pub fn preprocess(grid: &Grid<'_>, options: &PlanOptions) -> Lattice {
    let mut lattice = grid.map_lattice();
    options.variant.preprocess(&mut lattice, options.inflate);
    lattice
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batch_equals_single_plans_in_pair_major_order() {
        let cells = vec![0u8; 12 * 9];
        let grid = Grid::new(12, 9, &cells).unwrap();
        let pairs = [((0, 0), (11, 8)), ((5, 4), (0, 8))];
        let options = PlanOptions::default();
        let batch = plan_many(&grid, &pairs, &Variant::ALL, &options).unwrap();
        let count = Variant::ALL.len();
        assert_eq!(batch.len(), 2 * count);
        for (index, summary) in batch.iter().enumerate() {
            assert_eq!(summary.pair, index / count);
            assert_eq!(summary.variant, Variant::ALL[index % count]);
            let (start, goal) = pairs[summary.pair];
            let single = PlanOptions {
                variant: summary.variant,
                ..options
            };
            let single = plan(&grid, start, goal, &single).unwrap();
            assert_eq!(summary.route, single.route);
        }
    }

    #[test]
    fn a_bad_endpoint_fails_the_batch_before_planning() {
        let cells = vec![0u8; 4];
        let grid = Grid::new(2, 2, &cells).unwrap();
        let pairs = [((0, 0), (1, 1)), ((0, 0), (2, 0))];
        assert!(plan_many(&grid, &pairs, &Variant::ALL, &PlanOptions::default()).is_err());
    }

    #[test]
    fn preprocess_leaves_no_endpoints() {
        let cells = [0, 0, 0, 0, 2, 0, 0, 0, 0];
        let grid = Grid::new(3, 3, &cells).unwrap();
        let lattice = preprocess(&grid, &PlanOptions::of(Variant::PathpD));
        assert_eq!(lattice.codes(), vec![4, 4, 4, 4, 2, 4, 4, 4, 4]);
        assert_eq!(lattice.start(), None);
    }
}
