//! The bitboard kernels equal the per-cell reference on random lattices, and keep
//! the invariants of the model.

use crate::reference::{self, Outside, FREE, GOAL, START, VIRTUAL_OBSTACLE, VIRTUAL_WALL};
use crate::support::{
    case, codes_mismatch, config, costs_are_exact, diagonal_cost, field_mismatch, merged,
    padding_clear, same_value, wave_ratio_cost, Case, Palette,
};
use caplan::{
    diffuse_goal_distance, enlarge, extract_route, measure, plan, shade_concave, Costs, Diffusion,
    DiffusionOptions, Grid, PlanOptions, Variant,
};
use proptest::prelude::*;

/// The lattice of a case, merged for PATHP when asked, and the reference's view of it.
fn prepared(case: &Case, merge: bool) -> (caplan::Lattice, Vec<u8>, Outside) {
    let mut lattice = case.lattice();
    if merge {
        lattice.merge_walls_into_obstacles();
        (lattice, merged(&case.codes), Outside::Obstacle)
    } else {
        (lattice, case.codes.clone(), Outside::Wall)
    }
}

fn options(
    diagonal: f64,
    corner_cutting: bool,
    literal: bool,
    stop_at: Option<caplan::Point>,
) -> DiffusionOptions {
    crate::support::diffusion(diagonal, corner_cutting, literal, stop_at)
}

/// The map of a case as a grid of `cell_size` metres a cell.
fn grid<'a>(map: &'a [u8], case: &Case, cell_size: f64) -> Grid<'a> {
    Grid::new(case.width, case.height, map)
        .and_then(|grid| grid.with_cell_size(cell_size))
        .expect("a valid map")
}

/// The variant table of docs/model.md §6, written out here rather than asked of the crate.
fn reference_variant(variant: Variant) -> reference::Variant {
    match variant {
        Variant::Pathp => reference::Variant {
            lateral: 1.0,
            diagonal: 1.0,
            shades: false,
            merges_walls: true,
        },
        Variant::PathpD => reference::Variant {
            lateral: 1.0,
            diagonal: 1.5,
            shades: false,
            merges_walls: false,
        },
        Variant::PathpDS => reference::Variant {
            lateral: 1.0,
            diagonal: 1.5,
            shades: true,
            merges_walls: false,
        },
    }
}

fn variant() -> impl Strategy<Value = Variant> {
    prop_oneof![
        Just(Variant::Pathp),
        Just(Variant::PathpD),
        Just(Variant::PathpDS)
    ]
}

/// A map case whose start and goal cells are map cells made free.
fn map_with_endpoints() -> impl Strategy<Value = (Case, caplan::Point, caplan::Point)> {
    case(Palette::Map, true).prop_map(|case| {
        let start = case.start().expect("start placed");
        let goal = case.goal().expect("goal placed");
        (case, start, goal)
    })
}

/// The whole pipeline on `case` equals the reference pipeline: final states, field,
/// route, metrics and the shading fallback.
fn check_plan(
    case: &Case,
    (start, goal): (caplan::Point, caplan::Point),
    options: &PlanOptions,
    cell_size: f64,
) -> Result<(), TestCaseError> {
    let map = case.map();
    let variant = options.variant;
    let literal = options.diffusion == Diffusion::Literal;
    let result = plan(&grid(&map, case, cell_size), start, goal, options)
        .expect("endpoints are free map cells");
    let mut model = reference_variant(variant);
    if let Some(lateral) = options.lateral_cost {
        model.lateral = lateral;
    }
    if let Some(diagonal) = options.diagonal_cost {
        model.diagonal = diagonal;
    }
    let reference_options = reference::PlanOptions {
        inflate: options.inflate,
        corner_cutting: options.corner_cutting,
        literal,
    };
    let expected = reference::plan(
        &map,
        case.width,
        case.height,
        start,
        goal,
        model,
        reference_options,
    );
    let context = format!(
        "{variant:?}, inflate {}, literal {}, corner cutting {}, K_L {}, K_D {}",
        options.inflate, literal, options.corner_cutting, model.lateral, model.diagonal
    );
    let mismatch = codes_mismatch(&result.lattice.codes(), &expected.codes, case.width);
    prop_assert!(
        mismatch.is_none(),
        "{context}: {}",
        mismatch.unwrap_or_default()
    );
    prop_assert!(padding_clear(&result.lattice));
    prop_assert_eq!(
        result.shading_dropped,
        expected.shading_dropped,
        "{}",
        context
    );
    let exact = costs_are_exact(model.lateral, model.diagonal);
    let mismatch = field_mismatch(result.field.values(), &expected.distance, case.width, exact);
    prop_assert!(
        mismatch.is_none(),
        "{context}: {}",
        mismatch.unwrap_or_default()
    );
    prop_assert_eq!(
        result.route.as_ref().map(|route| route.cells.clone()),
        expected.route.clone(),
        "{}",
        context
    );
    prop_assert_eq!(result.metrics.is_some(), expected.route.is_some());
    if let (Some(got), Some(cells)) = (result.metrics, expected.route) {
        let want = reference::metrics(&cells, model.lateral, model.diagonal, cell_size);
        prop_assert_eq!(got.distance, want.distance);
        prop_assert!(
            same_value(got.cost, want.cost, exact),
            "cost {} expected {}",
            got.cost,
            want.cost
        );
        prop_assert!(
            same_value(got.length, want.length, false),
            "length {} expected {}",
            got.length,
            want.length
        );
        prop_assert_eq!(
            (got.moves, got.lateral, got.diagonal, got.rotations),
            (want.moves, want.lateral, want.diagonal, want.rotations)
        );
        prop_assert_eq!(got.turning_deg, want.turning_deg);
    }
    let codes = result.lattice.codes();
    prop_assert_eq!(codes[start.1 * case.width + start.0], START);
    prop_assert_eq!(codes[goal.1 * case.width + goal.0], GOAL);
    Ok(())
}

/// A map case with the goal in a pocket of obstacles (the specification's fallback
/// example, turned to a random corner): its only exit is the diagonal cell
/// `goal + (sx, sy)`, which ECR shades with the goal as its free corner.
fn goal_in_pocket() -> impl Strategy<Value = (Case, caplan::Point, caplan::Point)> {
    (
        map_with_endpoints(),
        prop::sample::select(vec![(-1isize, -1isize), (-1, 1), (1, -1), (1, 1)]),
    )
        .prop_filter("room for the pocket", |((case, _, _), _)| {
            case.width >= 5 && case.height >= 5
        })
        .prop_map(|((case, start, _), (sx, sy))| {
            let (width, height) = (case.width as isize, case.height as isize);
            let mut codes = case.map();
            let goal = (
                (start.0 as isize + width / 2).rem_euclid(width - 4) + 2,
                (start.1 as isize + height / 2).rem_euclid(height - 4) + 2,
            );
            let mut put = |dx: isize, dy: isize, code: u8| {
                let (x, y) = (goal.0 + dx, goal.1 + dy);
                codes[(y * width + x) as usize] = code;
            };
            for dy in -1..=1 {
                for dx in -1..=1 {
                    put(dx, dy, reference::OBSTACLE);
                }
            }
            for (dx, dy) in [(2 * sx, 0), (2 * sx, sy), (2 * sx, 2 * sy), (sx, 2 * sy)] {
                put(dx, dy, reference::OBSTACLE);
            }
            put(sx, sy, FREE);
            put(0, 2 * sy, FREE);
            put(0, 0, GOAL);
            let start_index = start.1 * case.width + start.0;
            if codes[start_index] == FREE {
                codes[start_index] = START;
            }
            let goal = (goal.0 as usize, goal.1 as usize);
            (Case { codes, ..case }, start, goal)
        })
        .prop_filter("start outside the pocket", |(case, start, _)| {
            case.codes[start.1 * case.width + start.0] == START
        })
}

proptest! {
    #![proptest_config(config(128))]

    /// Phase 1 equals the reference, for both outsides, on lattices holding every
    /// state; planes keep their padding clear and the endpoints stay put.
    #[test]
    fn enlarge_matches_reference(
        case in case(Palette::All, true),
        steps in 0usize..=4,
        merge in any::<bool>(),
    ) {
        let (mut lattice, codes, outside) = prepared(&case, merge);
        enlarge(&mut lattice, steps);
        let expected = reference::enlarge(&codes, case.width, case.height, steps, outside);
        let mismatch = codes_mismatch(&lattice.codes(), &expected, case.width);
        prop_assert!(mismatch.is_none(), "steps {steps}, merged {merge}: {}", mismatch.unwrap_or_default());
        prop_assert!(padding_clear(&lattice));
        prop_assert_eq!(lattice.start(), case.start());
        prop_assert_eq!(lattice.goal(), case.goal());
    }

    /// On a map, the enlargement counts are the cells it turned, and it runs at most
    /// the steps asked for.
    #[test]
    fn enlarge_stats_count_new_cells(
        case in case(Palette::Map, true),
        steps in 0usize..=4,
        merge in any::<bool>(),
    ) {
        let (mut lattice, codes, _) = prepared(&case, merge);
        let stats = enlarge(&mut lattice, steps);
        let after = lattice.codes();
        let turned = |state: u8| {
            codes.iter().zip(&after).filter(|&(&a, &b)| a == FREE && b == state).count()
        };
        prop_assert_eq!(stats.virtual_obstacles, turned(VIRTUAL_OBSTACLE));
        prop_assert_eq!(stats.virtual_walls, turned(VIRTUAL_WALL));
        prop_assert!(stats.steps <= steps, "ran {} steps, asked {steps}", stats.steps);
    }

    /// Enlargement never un-blocks a cell, only turns free cells, one call of k steps
    /// equals k calls of one step, and enough steps reach a fixpoint.
    #[test]
    fn enlarge_is_monotone_and_reaches_fixpoint(
        case in case(Palette::Map, true),
        merge in any::<bool>(),
    ) {
        let (lattice, _, _) = prepared(&case, merge);
        let enough = case.width.max(case.height) + 1;
        let mut stepped = lattice.clone();
        let mut previous = stepped.codes();
        for _ in 0..enough {
            enlarge(&mut stepped, 1);
            let now = stepped.codes();
            for (index, (&before, &after)) in previous.iter().zip(&now).enumerate() {
                let blocked_before = !reference::is_traversable(before);
                prop_assert!(
                    before == after || (before == FREE && (after == VIRTUAL_OBSTACLE || after == VIRTUAL_WALL)),
                    "cell {index} went from {before} to {after}"
                );
                prop_assert!(!blocked_before || !reference::is_traversable(after));
            }
            prop_assert!(padding_clear(&stepped));
            previous = now;
        }
        let mut at_once = lattice.clone();
        enlarge(&mut at_once, enough);
        prop_assert_eq!(at_once.codes(), stepped.codes());
        let mut once_more = at_once.clone();
        enlarge(&mut once_more, 1);
        prop_assert_eq!(once_more.codes(), at_once.codes(), "no fixpoint after {} steps", enough);
        prop_assert!(at_once.codes().iter().all(|&code| code != FREE));
    }

    /// Phase 2 equals the reference on random lattices and on enlarged maps; it only
    /// turns free cells into shaded ones (walls, virtual walls, start and goal never),
    /// counts them, and leaves a fixpoint.
    #[test]
    fn shade_matches_reference(
        case in case(Palette::All, true),
        inflate in 0usize..=2,
        merge in prop::bool::weighted(0.2),
    ) {
        let (lattice, codes, outside) = prepared(&case, merge);
        let codes = reference::enlarge(&codes, case.width, case.height, inflate, outside);
        let mut lattice = if inflate == 0 {
            lattice
        } else {
            let mut enlarged = lattice;
            enlarge(&mut enlarged, inflate);
            prop_assume!(enlarged.codes() == codes, "enlargement differs; see enlarge_matches_reference");
            enlarged
        };
        let stats = shade_concave(&mut lattice);
        let (expected, _) = reference::shade(&codes, case.width, case.height, outside);
        let after = lattice.codes();
        let mismatch = codes_mismatch(&after, &expected, case.width);
        prop_assert!(mismatch.is_none(), "inflate {inflate}, merged {merge}: {}", mismatch.unwrap_or_default());
        for (&before, &now) in codes.iter().zip(&after) {
            prop_assert!(before == now || (before == FREE && now == reference::SHADED));
        }
        let new = codes.iter().zip(&after).filter(|&(&a, &b)| a != b).count();
        prop_assert_eq!(stats.cells, new);
        prop_assert!(padding_clear(&lattice));
        prop_assert_eq!(lattice.start(), case.start());
        prop_assert_eq!(lattice.goal(), case.goal());
        let again = shade_concave(&mut lattice);
        prop_assert_eq!(again.cells, 0);
        prop_assert_eq!(lattice.codes(), after);
    }

    /// Exact diffusion equals the Bellman-Ford fixed point of the reference.
    #[test]
    fn exact_diffusion_matches_reference(
        case in case(Palette::All, true),
        diagonal in diagonal_cost(),
        corner_cutting in any::<bool>(),
    ) {
        let lattice = case.lattice();
        let field = diffuse_goal_distance(&lattice, &options(diagonal, corner_cutting, false, None))
            .expect("the lattice has a goal");
        let expected = reference::diffuse_exact(&case.codes, case.width, case.height, 1.0, diagonal, corner_cutting);
        prop_assert_eq!((field.width(), field.height()), (case.width, case.height));
        let mismatch = field_mismatch(field.values(), &expected, case.width, costs_are_exact(1.0, diagonal));
        prop_assert!(mismatch.is_none(), "K_D {diagonal}, corner cutting {corner_cutting}: {}", mismatch.unwrap_or_default());
        prop_assert!(padding_clear(&lattice));
    }

    /// Every other ratio K_D / K_L the exact wave takes (each ring of slots and layout
    /// of spreads, with the lateral cost scaled too) equals the reference; stopped at
    /// the start, GD(start) is still exact.
    #[test]
    fn wave_layouts_match_reference(
        case in case(Palette::All, true),
        diagonal in wave_ratio_cost(),
        lateral in prop_oneof![Just(1.0), Just(0.7)],
        corner_cutting in any::<bool>(),
    ) {
        let lattice = case.lattice();
        let (width, height) = (case.width, case.height);
        let options = DiffusionOptions {
            costs: Costs::new(lateral, diagonal * lateral).expect("positive costs"),
            ..options(diagonal, corner_cutting, false, None)
        };
        let field = diffuse_goal_distance(&lattice, &options).expect("the lattice has a goal");
        let expected = reference::diffuse_exact(&case.codes, width, height, lateral, diagonal * lateral, corner_cutting);
        let exact = costs_are_exact(lateral, diagonal * lateral);
        let mismatch = field_mismatch(field.values(), &expected, width, exact);
        prop_assert!(mismatch.is_none(), "K_L {lateral}, K_D {}, corner cutting {corner_cutting}: {}",
            diagonal * lateral, mismatch.unwrap_or_default());
        let start = case.start().expect("start placed");
        let stopped = DiffusionOptions { stop_at: Some(start), ..options };
        let field = diffuse_goal_distance(&lattice, &stopped).expect("the lattice has a goal");
        let at_start = start.1 * width + start.0;
        prop_assert!(same_value(field.values()[at_start], expected[at_start], exact),
            "GD(start) {} expected {}", field.values()[at_start], expected[at_start]);
    }

    /// Literal diffusion equals the ring-by-ring reference, stopping at the start.
    #[test]
    fn literal_diffusion_matches_reference(
        case in case(Palette::All, true),
        diagonal in diagonal_cost(),
        corner_cutting in any::<bool>(),
    ) {
        let lattice = case.lattice();
        let start = case.start();
        let field = diffuse_goal_distance(&lattice, &options(diagonal, corner_cutting, true, start))
            .expect("the lattice has a goal");
        let expected = reference::diffuse_literal(&case.codes, case.width, case.height, 1.0, diagonal, corner_cutting, start);
        let mismatch = field_mismatch(field.values(), &expected, case.width, costs_are_exact(1.0, diagonal));
        prop_assert!(mismatch.is_none(), "K_D {diagonal}, corner cutting {corner_cutting}: {}", mismatch.unwrap_or_default());
    }

    /// Exact diffusion stopped at the start still gives the exact GD(start), never
    /// underestimates, and leads to the same route as the full field.
    #[test]
    fn exact_diffusion_stopped_at_start_keeps_the_route(
        case in case(Palette::All, true),
        diagonal in diagonal_cost(),
        corner_cutting in any::<bool>(),
    ) {
        let lattice = case.lattice();
        let start = case.start().expect("start placed");
        let stop = options(diagonal, corner_cutting, false, Some(start));
        let field = diffuse_goal_distance(&lattice, &stop).expect("the lattice has a goal");
        let (width, height) = (case.width, case.height);
        let expected = reference::diffuse_exact(&case.codes, width, height, 1.0, diagonal, corner_cutting);
        let exact = costs_are_exact(1.0, diagonal);
        let at_start = start.1 * width + start.0;
        prop_assert!(same_value(field.values()[at_start], expected[at_start], exact),
            "GD(start) {} expected {}", field.values()[at_start], expected[at_start]);
        for (index, (&got, &want)) in field.values().iter().zip(&expected).enumerate() {
            prop_assert!(got >= want || same_value(got, want, exact),
                "({}, {}) got {got} below the exact {want}", index % width, index / width);
        }
        let route = extract_route(&lattice, &field, &stop).map(|route| route.cells);
        let expected_route = reference::route(&case.codes, width, height, &expected, 1.0, diagonal, corner_cutting, false);
        prop_assert_eq!(route, expected_route);
    }

    /// The route kernel equals the reference route on the same field (the kernel's,
    /// so that this checks phase 4 alone), in both modes; its metrics equal the
    /// reference metrics.
    #[test]
    fn route_and_metrics_match_reference(
        case in case(Palette::All, true),
        diagonal in diagonal_cost(),
        corner_cutting in any::<bool>(),
        literal in any::<bool>(),
        cell_size in prop_oneof![Just(1.0), 0.01f64..2.0],
    ) {
        let lattice = case.lattice();
        let options = options(diagonal, corner_cutting, literal, case.start());
        let field = diffuse_goal_distance(&lattice, &options).expect("the lattice has a goal");
        let route = extract_route(&lattice, &field, &options);
        let expected = reference::route(&case.codes, case.width, case.height, field.values(), 1.0, diagonal, corner_cutting, literal);
        prop_assert_eq!(route.as_ref().map(|route| route.cells.clone()), expected.clone(),
            "K_D {}, corner cutting {}, literal {}", diagonal, corner_cutting, literal);
        if let (Some(route), Some(cells)) = (route, expected) {
            let got = measure(&route, options.costs, cell_size);
            let want = reference::metrics(&cells, 1.0, diagonal, cell_size);
            prop_assert_eq!(got.distance, want.distance);
            prop_assert!(same_value(got.cost, want.cost, costs_are_exact(1.0, diagonal)), "cost {} expected {}", got.cost, want.cost);
            prop_assert!(same_value(got.length, want.length, false), "length {} expected {}", got.length, want.length);
            prop_assert_eq!(
                (got.moves, got.lateral, got.diagonal, got.rotations),
                (want.moves, want.lateral, want.diagonal, want.rotations)
            );
            prop_assert_eq!(got.turning_deg, want.turning_deg);
        }
    }
}

proptest! {
    #![proptest_config(config(128))]

    /// The whole pipeline of every variant equals the reference pipeline: final
    /// states, field, route, metrics and the shading fallback.
    #[test]
    fn plan_matches_reference(
        (case, start, goal) in map_with_endpoints(),
        variant in variant(),
        inflate in prop_oneof![3 => 0usize..=1, 1 => 2usize..=3],
        literal in prop::bool::weighted(0.3),
        corner_cutting in any::<bool>(),
        lateral_override in prop_oneof![4 => Just(None), 1 => Just(Some(2.0))],
        diagonal_override in prop_oneof![3 => Just(None), 1 => diagonal_cost().prop_map(Some)],
        cell_size in prop_oneof![Just(1.0), Just(0.07)],
    ) {
        let options = PlanOptions {
            variant,
            inflate,
            lateral_cost: lateral_override,
            diagonal_cost: diagonal_override,
            corner_cutting,
            diffusion: if literal { Diffusion::Literal } else { Diffusion::Exact },
        };
        check_plan(&case, (start, goal), &options, cell_size)?;
    }

    /// The goal sits in a pocket whose one exit shading fills: the plan falls back
    /// to PATHP+D exactly when the reference does.
    #[test]
    fn plan_with_goal_in_a_pocket_matches_reference(
        (case, start, goal) in goal_in_pocket(),
        literal in prop::bool::weighted(0.3),
        corner_cutting in prop::bool::weighted(0.8),
    ) {
        let options = PlanOptions {
            inflate: 0,
            corner_cutting,
            diffusion: if literal { Diffusion::Literal } else { Diffusion::Exact },
            ..PlanOptions::of(Variant::PathpDS)
        };
        check_plan(&case, (start, goal), &options, 1.0)?;
    }

    /// Stopping the exact diffusion at the start changes neither route nor metrics, with
    /// the variants' costs and the other wave layouts. (Lattices this small skip the
    /// A*-like bounds; the planner's unit tests check those against the whole field.)
    #[test]
    fn plan_stopped_at_start_keeps_the_route(
        (case, start, goal) in map_with_endpoints(),
        variant in variant(),
        inflate in 0usize..=2,
        corner_cutting in any::<bool>(),
        diagonal_override in prop_oneof![3 => Just(None), 1 => wave_ratio_cost().prop_map(Some)],
    ) {
        let mut full = PlanOptions { inflate, corner_cutting, ..PlanOptions::of(variant) };
        if diagonal_override.is_some() {
            full = PlanOptions { lateral_cost: Some(1.0), diagonal_cost: diagonal_override, ..full };
        }
        let stopped = PlanOptions { diffusion: Diffusion::StopAtStart, ..full };
        let map = case.map();
        let grid = grid(&map, &case, 1.0);
        let expected = plan(&grid, start, goal, &full).expect("valid endpoints");
        let result = plan(&grid, start, goal, &stopped).expect("valid endpoints");
        let cells = result.route.as_ref().map(|route| route.cells.clone());
        if diagonal_override.is_none() {
            // The reference plans with the variants' own costs.
            let model = reference_variant(variant);
            let reference_plan = reference::plan(&map, case.width, case.height, start, goal, model,
                reference::PlanOptions { inflate, corner_cutting, literal: false });
            prop_assert_eq!(&cells, &reference_plan.route, "{:?}, inflate {}, corner cutting {}", variant, inflate, corner_cutting);
            prop_assert_eq!(result.shading_dropped, reference_plan.shading_dropped);
        }
        prop_assert_eq!(cells, expected.route.map(|route| route.cells));
        prop_assert_eq!(result.metrics.map(|m| (m.moves, m.distance, m.cost)), expected.metrics.map(|m| (m.moves, m.distance, m.cost)));
    }
}
