//! The variants of the model (SPEC §6) and the pipeline that chains the phases.

use crate::bits::Direction;
use crate::diffusion::{
    bounded_wave_ticks, diffuse_goal_distance, diffuse_goal_distance_within, octile_ticks,
    DiffusionOptions, DistanceField,
};
use crate::error::Error;
use crate::lattice::{CellState, Lattice, Point};
use crate::metrics::{measure, Metrics};
use crate::route::{extract_route, Route};
use crate::rules::{enlarge, shade_concave};
use std::time::Instant;

/// The three variants of the model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Variant {
    /// The earlier model: walls and obstacles one state, unit costs, no shading.
    Pathp,
    /// Walls and obstacles distinct, diagonal costs 1 / 1.5.
    PathpD,
    /// PATHP+D plus concave-region shading.
    PathpDS,
}

impl Variant {
    /// Every variant, in the order of the paper.
    pub const ALL: [Variant; 3] = [Variant::Pathp, Variant::PathpD, Variant::PathpDS];

    /// The canonical name.
    pub fn name(self) -> &'static str {
        match self {
            Variant::Pathp => "PATHP",
            Variant::PathpD => "PATHP+D",
            Variant::PathpDS => "PATHP+D+S",
        }
    }

    /// The aliases accepted besides the name (matched without regard to case).
    pub fn aliases(self) -> &'static [&'static str] {
        match self {
            Variant::Pathp => &["pathp"],
            Variant::PathpD => &["d", "pathp+d"],
            Variant::PathpDS => &["ds", "pathp+d+s"],
        }
    }

    /// The variant with a name or alias, case-insensitive.
    ///
    /// # Errors
    /// [`Error::UnknownVariant`] naming the valid variants.
    pub fn from_name(name: &str) -> Result<Variant, Error> {
        let wanted = name.trim().to_ascii_lowercase();
        Variant::ALL
            .into_iter()
            .find(|variant| {
                variant.name().to_ascii_lowercase() == wanted
                    || variant.aliases().contains(&wanted.as_str())
            })
            .ok_or_else(|| Error::UnknownVariant {
                name: name.to_string(),
                valid: Variant::ALL.map(Variant::name).join(", "),
            })
    }

    /// K_L of the variant.
    pub fn lateral_cost(self) -> f64 {
        1.0
    }

    /// K_D of the variant.
    pub fn diagonal_cost(self) -> f64 {
        match self {
            Variant::Pathp => 1.0,
            Variant::PathpD | Variant::PathpDS => 1.5,
        }
    }

    /// Whether the variant runs ECR.
    pub fn shades(self) -> bool {
        self == Variant::PathpDS
    }

    /// Whether walls and obstacles are one state.
    pub fn merges_walls(self) -> bool {
        self == Variant::Pathp
    }
}

/// Options of one plan; `None` costs mean the variant's own.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanOptions {
    /// Enlargement time steps (phase 1).
    pub inflate: usize,
    /// K_L override.
    pub lateral_cost: Option<f64>,
    /// K_D override.
    pub diagonal_cost: Option<f64>,
    /// Whether a diagonal move may pass between two blocked orthogonal cells.
    pub corner_cutting: bool,
    /// The paper's literal diffusion instead of the exact one.
    pub literal: bool,
    /// Metres per cell, for `Metrics::length` (1 gives lengths in cells).
    pub cell_size: f64,
    /// Exact mode: only what the route needs. The diffusion stops once the start has its
    /// GD and first tries A*-like bounds around the start; the route and metrics
    /// are the same, the field holds the exact GD of the cells it reached and infinity
    /// or more than their GD elsewhere.
    pub stop_at_start: bool,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            inflate: 1,
            lateral_cost: None,
            diagonal_cost: None,
            corner_cutting: true,
            literal: false,
            cell_size: 1.0,
            stop_at_start: false,
        }
    }
}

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
    /// Shading enclosed the start or goal, so the plan is that of PATHP+D (SPEC §3).
    pub shading_dropped: bool,
    /// What each phase did.
    pub stats: PhaseStats,
    /// Seconds per phase.
    pub timings: PhaseTimings,
}

/// The map lattice with start and goal written in, endpoints checked first.
///
/// # Errors
/// [`Error::EmptyMap`], [`Error::ShapeMismatch`], [`Error::BadCellValue`] (a cell not
/// 0, 1 or 2), [`Error::OutOfBounds`], [`Error::Blocked`].
pub fn map_lattice(
    width: usize,
    height: usize,
    cells: &[u8],
    start: Point,
    goal: Point,
) -> Result<Lattice, Error> {
    crate::lattice::check_cells(width, height, cells, 2)?;
    for (endpoint, (x, y)) in [("start", start), ("goal", goal)] {
        if x >= width || y >= height {
            return Err(Error::OutOfBounds {
                endpoint,
                x: x as i64,
                y: y as i64,
                width,
                height,
            });
        }
        let state = match cells[y * width + x] {
            1 => Some("a wall"),
            2 => Some("an obstacle"),
            _ => None,
        };
        if let Some(state) = state {
            return Err(Error::Blocked {
                endpoint,
                x,
                y,
                state,
            });
        }
    }
    // Codes 0..=2 only (checked above): bit 0 marks the walls, bit 1 the obstacles.
    let mut lattice = Lattice::new(width, height);
    [lattice.wall, lattice.obstacle] = crate::bits::pack_low_bits(cells, width, height);
    // Start over goal when they coincide: the route is the one cell.
    lattice.set_goal(goal);
    lattice.set_start(start);
    debug_assert_eq!(lattice.state(start.0, start.1), CellState::Start);
    Ok(lattice)
}

/// Plans a route on a map of `width` × `height` row-major cells (0 free, 1 wall,
/// 2 obstacle) from `start` to `goal`, points `(x, y)`.
///
/// # Errors
/// Those of [`map_lattice`], and [`Error::InvalidParameter`] for a cost that is not
/// positive and finite or a cell size that is not.
pub fn plan(
    width: usize,
    height: usize,
    cells: &[u8],
    start: Point,
    goal: Point,
    variant: Variant,
    options: &PlanOptions,
) -> Result<Plan, Error> {
    let mut lattice = map_lattice(width, height, cells, start, goal)?;
    if !(options.cell_size.is_finite() && options.cell_size > 0.0) {
        return Err(Error::InvalidParameter(format!(
            "cell size must be a positive finite number of metres, not {}",
            options.cell_size
        )));
    }
    let diffusion = DiffusionOptions {
        lateral_cost: options.lateral_cost.unwrap_or(variant.lateral_cost()),
        diagonal_cost: options.diagonal_cost.unwrap_or(variant.diagonal_cost()),
        corner_cutting: options.corner_cutting,
        literal: options.literal,
        stop_at: options.stop_at_start.then_some(start),
    };
    let mut stats = PhaseStats::default();
    let mut timings = PhaseTimings::default();

    let clock = Instant::now();
    if variant.merges_walls() {
        lattice.merge_walls_into_obstacles();
    }
    let enlarged = enlarge(&mut lattice, options.inflate);
    stats.enlarge_steps = enlarged.steps;
    stats.enlarged_cells = enlarged.virtual_obstacles + enlarged.virtual_walls;
    timings.enlarge = clock.elapsed().as_secs_f64();

    let clock = Instant::now();
    let unshaded = variant.shades().then(|| lattice.clone());
    if variant.shades() {
        let shaded = shade_concave(&mut lattice);
        stats.shade_steps = shaded.steps;
        stats.shaded_cells = shaded.cells;
    }
    timings.shade = clock.elapsed().as_secs_f64();

    let clock = Instant::now();
    let (mut field, mut route, mut route_seconds) =
        field_and_route(&lattice, &diffusion, start, BOUNDED_FROM_CELLS)?;
    let mut shading_dropped = false;
    if let Some(unshaded) = unshaded {
        if !field.get(start.0, start.1).is_finite() && stats.shaded_cells > 0 {
            let fallback = field_and_route(&unshaded, &diffusion, start, BOUNDED_FROM_CELLS)?;
            if fallback.0.get(start.0, start.1).is_finite() {
                (field, route, route_seconds) = fallback;
                lattice = unshaded;
                shading_dropped = true;
                stats.shaded_cells = 0;
            }
        }
    }
    stats.diffuse_steps = field.steps;
    timings.diffuse = clock.elapsed().as_secs_f64() - route_seconds;

    let clock = Instant::now();
    let metrics = route.as_ref().map(|route| {
        measure(
            route,
            diffusion.lateral_cost,
            diffusion.diagonal_cost,
            options.cell_size,
        )
    });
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

/// Bounds tried, in turn, by a diffusion that stops at the start: the start-goal octile
/// estimate times one plus each of these (the excess triples). A* settles only the
/// cells whose cost plus the estimate stays within the route's cost; the bounded wave
/// does the same once a bound holds the route, and the whole field decides when none
/// does. A bound that falls short costs its wave for nothing.
const BOUND_EXCESS: [f64; 3] = [0.04, 0.12, 0.36];

/// Lattices smaller than this many cells skip the bounds: their whole wave costs less
/// than the tries (a 100 × 100 room map: 0.085 ms for the wave, 0.157 ms with the
/// three bounds its route needs).
const BOUNDED_FROM_CELLS: usize = 1 << 16;

/// The field and the route on `lattice` from `start`, and the seconds spent extracting
/// routes. A diffusion that stops at the start, on a lattice of at least
/// `bounded_from_cells` cells, tries the bounds of [`BOUND_EXCESS`] first and keeps the
/// first whose route provably is the whole field's.
fn field_and_route(
    lattice: &Lattice,
    diffusion: &DiffusionOptions,
    start: Point,
    bounded_from_cells: usize,
) -> Result<(DistanceField, Option<Route>, f64), Error> {
    let mut route_seconds = 0.0;
    let mut extract = |field: &DistanceField| {
        let clock = Instant::now();
        let route = extract_route(lattice, field, diffusion);
        route_seconds += clock.elapsed().as_secs_f64();
        route
    };
    let large = lattice.width() * lattice.height() >= bounded_from_cells;
    let bounded = bounded_wave_ticks(diffusion).filter(|_| large);
    if let (Some(ticks), Some(goal)) = (bounded, lattice.goal()) {
        let unit = diffusion.lateral_cost / ticks.0 as f64;
        let estimate = octile_ticks(start.0.abs_diff(goal.0), start.1.abs_diff(goal.1), ticks);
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
                route_holds_within(lattice, &field, route, start, (bound, ticks, unit))
            });
            if holds {
                return Ok((field, route, route_seconds));
            }
            // The route touches cells past the bound: only the whole field decides.
            break;
        }
    }
    let field = diffuse_goal_distance(lattice, diffusion)?;
    let route = extract(&field);
    Ok((field, route, route_seconds))
}

/// Whether `route`, extracted from a field bounded by `bound` ticks around `start`, is
/// the route of the whole field. Cells whose tick plus estimate is within the bound
/// hold their exact GD; any other cell costs more than the bound minus its estimate.
/// So the route is the same when its cells are within the bound and each neighbour of
/// a route cell is within it or costs more than that cell: no route rule picks it.
fn route_holds_within(
    lattice: &Lattice,
    field: &DistanceField,
    route: &Route,
    start: Point,
    (bound, ticks, unit): (u64, (u64, u64), f64),
) -> bool {
    let estimate = |(x, y): Point| octile_ticks(x.abs_diff(start.0), y.abs_diff(start.1), ticks);
    // The cell's tick, if the field holds one within the bound.
    let within = |(x, y): Point| {
        let value = field.get(x, y);
        let tick = (value / unit).round() as u64;
        (value.is_finite() && tick + estimate((x, y)) <= bound).then_some(tick)
    };
    let last = route.cells.len().saturating_sub(1);
    route.cells.iter().enumerate().all(|(index, &cell)| {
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

/// The goal-distance field alone, after `inflate` enlargement steps (walls and
/// obstacles distinct, no shading): for many starts planned to one goal.
///
/// # Errors
/// Those of [`map_lattice`] for the goal, and those of [`diffuse_goal_distance`].
pub fn goal_distance(
    width: usize,
    height: usize,
    cells: &[u8],
    goal: Point,
    inflate: usize,
    options: &DiffusionOptions,
) -> Result<DistanceField, Error> {
    let mut lattice = map_lattice(width, height, cells, goal, goal)?;
    lattice.clear_start();
    enlarge(&mut lattice, inflate);
    diffuse_goal_distance(&lattice, options)
}

#[cfg(test)]
mod tests {
    use super::*;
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

        /// The bounded tries give the route, metrics and GD(start) of the whole field.
        #[test]
        fn bounds_keep_the_route(
            (width, height, map, start, goal) in bounded_case(),
            inflate in 0usize..=1,
            corner_cutting in any::<bool>(),
            diagonal in prop_oneof![Just(1.5), Just(1.0), Just(2.0), Just(1.25)],
        ) {
            let mut lattice = map_lattice(width, height, &map, start, goal).expect("free endpoints");
            enlarge(&mut lattice, inflate);
            let diffusion = DiffusionOptions {
                diagonal_cost: diagonal,
                corner_cutting,
                stop_at: Some(start),
                ..DiffusionOptions::default()
            };
            let (field, route, _) = field_and_route(&lattice, &diffusion, start, 0).unwrap();
            let (whole, expected, _) = field_and_route(&lattice, &diffusion, start, usize::MAX).unwrap();
            prop_assert_eq!(field.get(start.0, start.1), whole.get(start.0, start.1));
            prop_assert_eq!(route.map(|route| route.cells), expected.map(|route| route.cells));
            for (&got, &exact) in field.values().iter().zip(whole.values()) {
                // Left out or above: never below the GD.
                prop_assert!(got >= exact, "{} below the GD {}", got, exact);
            }
        }
    }

    use crate::lattice::map_from_text as cells;

    #[test]
    fn goal_distance_spreads_over_every_reachable_cell() {
        let options = DiffusionOptions {
            literal: true,
            ..DiffusionOptions::default()
        };
        let field = goal_distance(4, 1, &[0, 0, 2, 0], (0, 0), 0, &options).unwrap();
        assert_eq!(field.values(), &[0.0, 1.0, f64::INFINITY, f64::INFINITY]);
    }

    #[test]
    fn variants_resolve_names_and_aliases() {
        for variant in Variant::ALL {
            assert_eq!(Variant::from_name(variant.name()), Ok(variant));
            for alias in variant.aliases() {
                assert_eq!(Variant::from_name(alias), Ok(variant));
            }
        }
        let error = Variant::from_name("fast").unwrap_err().to_string();
        assert!(error.contains("PATHP, PATHP+D, PATHP+D+S"), "{error}");
    }

    #[test]
    fn endpoints_are_checked_before_any_kernel() {
        let (width, height, map) = cells("..#\n...");
        let options = PlanOptions::default();
        let out = plan(
            width,
            height,
            &map,
            (3, 0),
            (0, 0),
            Variant::PathpD,
            &options,
        );
        assert!(matches!(
            out,
            Err(Error::OutOfBounds {
                endpoint: "start",
                ..
            })
        ));
        let blocked = plan(
            width,
            height,
            &map,
            (0, 0),
            (2, 0),
            Variant::PathpD,
            &options,
        );
        assert!(matches!(
            blocked,
            Err(Error::Blocked {
                endpoint: "goal",
                state: "an obstacle",
                ..
            })
        ));
        let bad = plan(2, 1, &[0, 3], (0, 0), (1, 0), Variant::PathpD, &options);
        assert!(matches!(
            bad,
            Err(Error::BadCellValue {
                x: 1,
                y: 0,
                value: 3
            })
        ));
    }

    #[test]
    fn pathp_treats_walls_as_obstacles() {
        let (width, height, map) = cells("W....\n.....\n.....");
        let result = plan(
            width,
            height,
            &map,
            (2, 1),
            (2, 1),
            Variant::Pathp,
            &PlanOptions::default(),
        )
        .unwrap();
        let codes = result.lattice.codes();
        assert_eq!(codes[0], 2);
        assert_eq!(codes[1], 4, "enlarged as a virtual obstacle");
    }

    #[test]
    fn shading_that_encloses_the_goal_is_dropped() {
        // ECR closes the gap next to the goal at (5, 1); PATHP+D still reaches it.
        let text = "#....#.\n....#G.\n.#.##..\n####...\nS..##..\n..#....";
        let (width, height, map) = cells(text);
        let options = PlanOptions {
            inflate: 0,
            ..PlanOptions::default()
        };
        let shaded = plan(
            width,
            height,
            &map,
            (0, 4),
            (5, 1),
            Variant::PathpDS,
            &options,
        )
        .unwrap();
        let plain = plan(
            width,
            height,
            &map,
            (0, 4),
            (5, 1),
            Variant::PathpD,
            &options,
        )
        .unwrap();
        assert!(shaded.shading_dropped);
        assert!(shaded.route.is_some());
        assert_eq!(shaded.route, plain.route);
        assert_eq!(shaded.lattice.codes(), plain.lattice.codes());
        assert!(!plain.shading_dropped);
    }

    #[test]
    fn shading_that_leaves_a_route_is_kept() {
        let text = "..........\n......#...\n......#...\n......#...\n..#####...\n..........";
        let (width, height, map) = cells(text);
        let options = PlanOptions {
            inflate: 0,
            ..PlanOptions::default()
        };
        let kept = plan(
            width,
            height,
            &map,
            (0, 5),
            (9, 0),
            Variant::PathpDS,
            &options,
        )
        .unwrap();
        assert!(!kept.shading_dropped);
        assert_eq!(kept.stats.shaded_cells, 6);
        assert!(kept.route.is_some());
    }
}
