//! One plan: the variant's phases 1 and 2 ([`Variant::preprocess`]), the goal distance
//! (phase 3) and the route with its metrics (phase 4), with the shading dropped when it
//! cuts the goal off (docs/model.md §3).

use crate::astar::search;
use crate::diffusion::bounded::{field_and_route, BOUNDED_FROM_CELLS};
use crate::diffusion::{diffuse_goal_distance, DiffusionOptions, DistanceField};
use crate::error::Error;
use crate::grid::Grid;
use crate::lattice::{Lattice, Point};
use crate::metrics::{measure, Metrics};
use crate::options::PlanOptions;
use crate::route::{extract_route, Route};
use crate::variant::{Stage, Variant};
use std::time::Instant;

/// Counts of what each phase did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PhaseStats {
    /// Enlargement steps that changed a cell.
    pub enlarge_steps: usize,
    /// Cells turned virtual wall or virtual obstacle.
    pub enlarged_cells: usize,
    /// ECR steps that shaded a cell.
    pub shade_steps: usize,
    /// Cells shaded (0 when the shading was dropped).
    pub shaded_cells: usize,
    /// Diffusion steps (see [`DistanceField::steps`]).
    pub diffuse_steps: usize,
    /// Route moves.
    pub route_steps: usize,
}

/// Seconds spent in each phase.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PhaseTimings {
    /// Phase 1.
    pub enlarge: f64,
    /// Phase 2.
    pub shade: f64,
    /// Phase 3 (both runs when the shading was dropped).
    pub diffuse: f64,
    /// Phase 4 and the metrics.
    pub route: f64,
}

/// The result of one plan.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The variant planned with.
    pub variant: Variant,
    /// The final lattice (that of PATHP+D when the shading was dropped).
    pub lattice: Lattice,
    /// The goal distance.
    pub field: DistanceField,
    /// The route, or `None` when the start has no GD.
    pub route: Option<Route>,
    /// Metrics of the route.
    pub metrics: Option<Metrics>,
    /// Shading enclosed the start or goal, so the plan is that of PATHP+D.
    pub shading_dropped: bool,
    /// What each phase did.
    pub stats: PhaseStats,
    /// Seconds per phase.
    pub timings: PhaseTimings,
}

/// Plans a route on `grid` from `start` to `goal`, points `(x, y)`.
///
/// # Errors
/// Those of [`Grid::lattice`] for the endpoints (checked before any kernel runs), and
/// [`Error::Parameter`] for a cost that is not positive and finite.
///
/// ```
/// use caplan::{plan, Grid, PlanOptions, Variant};
/// let cells = vec![0u8; 5 * 5];
/// let grid = Grid::new(5, 5, &cells).unwrap();
/// let result = plan(&grid, (0, 0), (4, 4), &PlanOptions::of(Variant::PathpD)).unwrap();
/// let route = result.route.unwrap();
/// assert_eq!(route.cells.first(), Some(&(0, 0)));
/// assert_eq!(route.cells.last(), Some(&(4, 4)));
/// ```
pub fn plan(
    grid: &Grid<'_>,
    start: Point,
    goal: Point,
    options: &PlanOptions,
) -> Result<Plan, Error> {
    plan_observed(grid, start, goal, options, |_, _| {})
}

/// [`plan`], calling `observe` at each stage of phases 1 and 2 (for animations).
///
/// # Errors
/// Those of [`plan`].
pub fn plan_observed(
    grid: &Grid<'_>,
    start: Point,
    goal: Point,
    options: &PlanOptions,
    mut observe: impl FnMut(Stage, &Lattice),
) -> Result<Plan, Error> {
    let mut lattice = grid.lattice(Some(start), Some(goal))?;
    let diffusion = options.diffusion_options(Some(start))?;
    let variant = options.variant;
    let mut unshaded = None;
    let done = variant.preprocess_observed(&mut lattice, options.inflate, |stage, lattice| {
        if stage == Stage::Enlarged && variant.shades() {
            unshaded = Some(lattice.clone());
        }
        observe(stage, lattice);
    });
    crate::cancel::check()?;
    let stats = PhaseStats {
        enlarge_steps: done.enlarge.steps,
        enlarged_cells: done.enlarge.virtual_obstacles + done.enlarge.virtual_walls,
        shade_steps: done.shade.steps,
        shaded_cells: done.shade.cells,
        ..PhaseStats::default()
    };
    let timings = PhaseTimings {
        enlarge: done.seconds[0],
        shade: done.seconds[1],
        ..PhaseTimings::default()
    };
    let preprocessed = Preprocessed {
        variant,
        lattice,
        stats,
        timings,
    };
    finish_plan(
        preprocessed,
        || unshaded,
        None,
        &diffusion,
        (start, grid.cell_size()),
    )
}

/// A lattice after phases 1 and 2, with the start and goal in it, and what those
/// phases did.
pub(crate) struct Preprocessed {
    pub(crate) variant: Variant,
    pub(crate) lattice: Lattice,
    pub(crate) stats: PhaseStats,
    pub(crate) timings: PhaseTimings,
}

/// Phases 3 and 4 on a preprocessed lattice: the goal distance (`field`, when it is
/// already known, else diffused), the route from `start` and its metrics on cells of
/// `cell_size` metres, with the shading dropped (the lattice of phase 1 that
/// `unshaded` gives) when it cuts the goal off (docs/model.md §3).
///
/// # Errors
/// Those of the diffusion (a lattice without goal).
pub(crate) fn finish_plan(
    preprocessed: Preprocessed,
    unshaded: impl FnOnce() -> Option<Lattice>,
    field: Option<DistanceField>,
    diffusion: &DiffusionOptions,
    (start, cell_size): (Point, f64),
) -> Result<Plan, Error> {
    let Preprocessed {
        variant,
        mut lattice,
        mut stats,
        mut timings,
    } = preprocessed;
    let clock = Instant::now();
    let mut route_seconds = 0.0;
    let (mut field, mut route) = match field {
        Some(field) => {
            let route = timed_route(&lattice, &field, (diffusion, start), &mut route_seconds);
            (field, route)
        }
        None => timed_field_and_route(
            &lattice,
            diffusion,
            start,
            BOUNDED_FROM_CELLS,
            &mut route_seconds,
        )?,
    };
    let mut shading_dropped = false;
    if !field.get(start.0, start.1).is_finite() && stats.shaded_cells > 0 {
        if let Some(unshaded) = unshaded() {
            let fallback = timed_field_and_route(
                &unshaded,
                diffusion,
                start,
                BOUNDED_FROM_CELLS,
                &mut route_seconds,
            )?;
            if fallback.0.get(start.0, start.1).is_finite() {
                (field, route) = fallback;
                lattice = unshaded;
                shading_dropped = true;
                stats.shaded_cells = 0;
            }
        }
    }
    crate::cancel::check()?;
    crate::cancel::check()?;
    stats.diffuse_steps = field.steps;
    timings.diffuse = clock.elapsed().as_secs_f64() - route_seconds;

    let clock = Instant::now();
    let metrics = route
        .as_ref()
        .map(|route| measure(route, diffusion.costs, cell_size));
    stats.route_steps = metrics.map_or(0, |metrics| metrics.moves);
    timings.route = route_seconds + clock.elapsed().as_secs_f64();

    Ok(Plan {
        variant,
        lattice,
        field,
        route,
        metrics,
        shading_dropped,
        stats,
        timings,
    })
}

/// [`extract_route`] from `start`, adding the seconds it took to `route_seconds`.
/// Where the walk finds no route though the start has a GD (costs so unlike that their
/// sums lose the smaller one, K_D / K_L beyond about 1e15, leave plateaus of equal goal
/// distances), the route of an A* search with the same costs stands in (docs/model.md
/// §5).
fn timed_route(
    lattice: &Lattice,
    field: &DistanceField,
    (diffusion, start): (&DiffusionOptions, Point),
    route_seconds: &mut f64,
) -> Option<Route> {
    let clock = Instant::now();
    let mut route = extract_route(lattice, field, diffusion);
    if route.is_none() && field.get(start.0, start.1).is_finite() {
        route = search(lattice, diffusion.costs, diffusion.corner_cutting)
            .ok()
            .and_then(|found| found.route);
    }
    *route_seconds += clock.elapsed().as_secs_f64();
    route
}

/// [`field_and_route`] with the routes of [`timed_route`].
fn timed_field_and_route(
    lattice: &Lattice,
    diffusion: &DiffusionOptions,
    start: Point,
    bounded_from_cells: usize,
    route_seconds: &mut f64,
) -> Result<(DistanceField, Option<Route>), Error> {
    field_and_route(lattice, diffusion, start, bounded_from_cells, |field| {
        timed_route(lattice, field, (diffusion, start), route_seconds)
    })
}

/// The goal-distance field alone, on the lattice of `options.variant` after phases 1
/// and 2 with the goal written in (no start: nothing is kept free for one, and no
/// shading can be dropped), with the costs of `options`: for many starts planned to one
/// goal. Literal mode spreads over every reachable cell.
///
/// # Errors
/// Those of [`Grid::lattice`] for the goal, and [`Error::Parameter`] for a bad cost.
pub fn goal_distance(
    grid: &Grid<'_>,
    goal: Point,
    options: &PlanOptions,
) -> Result<DistanceField, Error> {
    let mut lattice = grid.lattice(None, Some(goal))?;
    let diffusion = options.diffusion_options(None)?;
    options.variant.preprocess(&mut lattice, options.inflate);
    crate::cancel::check()?;
    let field = diffuse_goal_distance(&lattice, &diffusion)?;
    crate::cancel::check()?;
    Ok(field)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::map_from_text as cells;
    use crate::options::{Costs, Diffusion};
    use proptest::prelude::*;

    /// A map of free cells and obstacles at `density`, with free endpoints.
    fn bounded_case() -> impl Strategy<Value = (usize, usize, Vec<u8>, Point, Point)> {
        (1usize..=130, 1usize..=70, 0.0f64..0.4).prop_flat_map(|(width, height, density)| {
            let cells = width * height;
            (
                prop::collection::vec(prop::bool::weighted(density), cells),
                0..cells,
                0..cells,
            )
                .prop_map(move |(blocked, start, goal)| {
                    let mut map: Vec<u8> = blocked.iter().map(|&b| if b { 2 } else { 0 }).collect();
                    map[start] = 0;
                    map[goal] = 0;
                    let point = |index: usize| (index % width, index / width);
                    (width, height, map, point(start), point(goal))
                })
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(3000))]

        /// The bounded tries give the route, metrics and GD(start) of the whole field,
        /// for diagonal costs below, at and above the lateral one.
        #[test]
        fn bounds_keep_the_route(
            (width, height, map, start, goal) in bounded_case(),
            inflate in 0usize..=1,
            corner_cutting in any::<bool>(),
            diagonal in prop_oneof![Just(1.5), Just(1.0), Just(2.0), Just(1.25), Just(0.75), Just(0.5)],
        ) {
            let grid = Grid::new(width, height, &map).unwrap();
            let mut lattice = grid.lattice(Some(start), Some(goal)).expect("free endpoints");
            Variant::PathpD.preprocess(&mut lattice, inflate);
            let diffusion = DiffusionOptions {
                costs: Costs::new(1.0, diagonal).unwrap(),
                corner_cutting,
                literal: false,
                stop_at: Some(start),
            };
            let mut seconds = 0.0;
            let (field, route) =
                timed_field_and_route(&lattice, &diffusion, start, 0, &mut seconds).unwrap();
            let (whole, expected) =
                timed_field_and_route(&lattice, &diffusion, start, usize::MAX, &mut seconds).unwrap();
            prop_assert_eq!(field.get(start.0, start.1), whole.get(start.0, start.1));
            prop_assert_eq!(route.map(|route| route.cells), expected.map(|route| route.cells));
            for (&got, &exact) in field.values().iter().zip(whole.values()) {
                // Left out or above: never below the GD.
                prop_assert!(got >= exact, "{} below the GD {}", got, exact);
            }
        }
    }

    fn plan_text(text: &str, start: Point, goal: Point, options: &PlanOptions) -> Plan {
        let (width, height, map) = cells(text);
        let grid = Grid::new(width, height, &map).unwrap();
        plan(&grid, start, goal, options).unwrap()
    }

    #[test]
    fn goal_distance_spreads_over_every_reachable_cell() {
        let options = PlanOptions {
            inflate: 0,
            diffusion: Diffusion::Literal,
            ..PlanOptions::of(Variant::PathpD)
        };
        let grid = Grid::new(4, 1, &[0, 0, 2, 0]).unwrap();
        let field = goal_distance(&grid, (0, 0), &options).unwrap();
        assert_eq!(field.values(), &[0.0, 1.0, f64::INFINITY, f64::INFINITY]);
    }

    #[test]
    fn pathp_treats_walls_as_obstacles() {
        let options = PlanOptions::of(Variant::Pathp);
        let result = plan_text("W....\n.....\n.....", (2, 1), (2, 1), &options);
        let codes = result.lattice.codes();
        assert_eq!(codes[0], 2);
        assert_eq!(codes[1], 4, "enlarged as a virtual obstacle");
    }

    #[test]
    fn bad_costs_are_refused() {
        let options = PlanOptions {
            lateral_cost: Some(-1.0),
            ..PlanOptions::default()
        };
        let grid = Grid::new(2, 1, &[0, 0]).unwrap();
        assert!(matches!(
            plan(&grid, (0, 0), (1, 0), &options),
            Err(Error::Parameter(_))
        ));
    }

    #[test]
    fn shading_that_encloses_the_goal_is_dropped() {
        // ECR closes the gap next to the goal at (5, 1); PATHP+D still reaches it.
        let text = "#....#.\n....#G.\n.#.##..\n####...\nS..##..\n..#....";
        let options = |variant| PlanOptions {
            inflate: 0,
            ..PlanOptions::of(variant)
        };
        let shaded = plan_text(text, (0, 4), (5, 1), &options(Variant::PathpDS));
        let plain = plan_text(text, (0, 4), (5, 1), &options(Variant::PathpD));
        assert!(shaded.shading_dropped);
        assert!(shaded.route.is_some());
        assert_eq!(shaded.route, plain.route);
        assert_eq!(shaded.lattice.codes(), plain.lattice.codes());
        assert!(!plain.shading_dropped);
    }

    #[test]
    fn shading_that_leaves_a_route_is_kept() {
        let text = "..........\n......#...\n......#...\n......#...\n..#####...\n..........";
        let options = PlanOptions {
            inflate: 0,
            ..PlanOptions::default()
        };
        let kept = plan_text(text, (0, 5), (9, 0), &options);
        assert!(!kept.shading_dropped);
        assert_eq!(kept.stats.shaded_cells, 6);
        assert!(kept.route.is_some());
    }
}
