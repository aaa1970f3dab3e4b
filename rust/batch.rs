//! Many plans on one map, in parallel: the comparison runs of SPEC §8.

use crate::error::Error;
use crate::lattice::{Lattice, Point};
use crate::metrics::Metrics;
use crate::planner::{map_lattice, plan, PhaseStats, PhaseTimings, PlanOptions, Variant};
use crate::route::Route;
use crate::rules::{enlarge, shade_concave};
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

/// Plans every pair with every variant, in parallel; results in pair-major order
/// (pair 0 with each variant, then pair 1, …).
///
/// # Errors
/// The first error of any plan (a bad map or endpoint), checked before planning.
pub fn plan_many(
    width: usize,
    height: usize,
    cells: &[u8],
    pairs: &[(Point, Point)],
    variants: &[Variant],
    options: &PlanOptions,
) -> Result<Vec<PlanSummary>, Error> {
    for &(start, goal) in pairs {
        map_lattice(width, height, cells, start, goal)?;
    }
    let jobs: Vec<(usize, Variant)> = (0..pairs.len())
        .flat_map(|pair| variants.iter().map(move |&variant| (pair, variant)))
        .collect();
    jobs.par_iter()
        .map(|&(pair, variant)| {
            let (start, goal) = pairs[pair];
            let result = plan(width, height, cells, start, goal, variant, options)?;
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

/// The lattice of a variant after phases 1 and 2 with no start or goal written in:
/// its free cells are those a comparison may draw endpoints from (SPEC §8).
///
/// # Errors
/// [`Error::EmptyMap`], [`Error::ShapeMismatch`], [`Error::BadCellValue`].
pub fn preprocess(
    width: usize,
    height: usize,
    cells: &[u8],
    variant: Variant,
    inflate: usize,
) -> Result<Lattice, Error> {
    if let Some(index) = cells.iter().position(|&cell| cell > 2) {
        return Err(Error::BadCellValue {
            x: index % width.max(1),
            y: index / width.max(1),
            value: cells[index] as i64,
        });
    }
    let mut lattice = Lattice::from_codes(width, height, cells)?;
    if variant.merges_walls() {
        lattice.merge_walls_into_obstacles();
    }
    enlarge(&mut lattice, inflate);
    if variant.shades() {
        shade_concave(&mut lattice);
    }
    Ok(lattice)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batch_equals_single_plans_in_pair_major_order() {
        let cells = vec![0u8; 12 * 9];
        let pairs = [((0, 0), (11, 8)), ((5, 4), (0, 8))];
        let options = PlanOptions::default();
        let batch = plan_many(12, 9, &cells, &pairs, &Variant::ALL, &options).unwrap();
        assert_eq!(batch.len(), 6);
        for (index, summary) in batch.iter().enumerate() {
            assert_eq!(summary.pair, index / 3);
            assert_eq!(summary.variant, Variant::ALL[index % 3]);
            let (start, goal) = pairs[summary.pair];
            let single = plan(12, 9, &cells, start, goal, summary.variant, &options).unwrap();
            assert_eq!(summary.route, single.route);
        }
    }

    #[test]
    fn a_bad_endpoint_fails_the_batch_before_planning() {
        let cells = vec![0u8; 4];
        let pairs = [((0, 0), (1, 1)), ((0, 0), (2, 0))];
        assert!(plan_many(2, 2, &cells, &pairs, &Variant::ALL, &PlanOptions::default()).is_err());
    }

    #[test]
    fn preprocess_leaves_no_endpoints() {
        let lattice = preprocess(3, 3, &[0, 0, 0, 0, 2, 0, 0, 0, 0], Variant::PathpD, 1).unwrap();
        assert_eq!(lattice.codes(), vec![4, 4, 4, 4, 2, 4, 4, 4, 4]);
        assert_eq!(lattice.start(), None);
    }
}
