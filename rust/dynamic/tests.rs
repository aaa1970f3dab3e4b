//! The dynamic planner equals the whole plan on the current map after any sequence of
//! changes: route, metrics, goal distance (to the bit), lattice, shading dropped and
//! step counts, for every variant, corner rule and diffusion, on maps whose widths
//! straddle the 64-cell words.

use super::Planner;
use crate::lattice::Point;
use crate::options::{Diffusion, PlanOptions};
use crate::planner::{plan, Plan};
use crate::{Grid, Variant};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

/// `cases` cases from a fixed seed, so every run checks the same sequences.
fn config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(0x00d1_a9e5),
        failure_persistence: None,
        ..Config::default()
    }
}

/// One change of a sequence.
#[derive(Clone, Debug)]
pub(crate) enum Change {
    /// A rectangle `(x, y, width, height)` of cells set to a value.
    Block(usize, usize, usize, usize, u8),
    /// A new map differing in scattered cells `(x, y, value)`.
    Scatter(Vec<(usize, usize, u8)>),
    /// The goal moves to the free cell nearest this one.
    Goal(usize, usize),
}

/// A case: the map, the goal, the options, the changes and the starts tried after
/// each change.
#[derive(Clone, Debug)]
pub(crate) struct Sequence {
    pub(crate) width: usize,
    pub(crate) height: usize,
    pub(crate) map: Vec<u8>,
    pub(crate) goal: Point,
    pub(crate) options: PlanOptions,
    pub(crate) changes: Vec<Change>,
    pub(crate) starts: Vec<Point>,
    /// Whether every change is repaired locally, however much of the map it covers.
    pub(crate) local_only: bool,
}

/// Widths at and around the word boundaries, and small ones.
pub(crate) fn width() -> impl Strategy<Value = usize> {
    prop_oneof![
        Just(63),
        Just(64),
        Just(65),
        Just(127),
        Just(129),
        1usize..=20,
        21usize..=70
    ]
}

/// Obstacle and wall rectangles and obstacle Us on a free floor: clusters with bays
/// for ECR to fill.
fn map(width: usize, height: usize) -> impl Strategy<Value = Vec<u8>> {
    let rectangle = (
        0..width,
        0..height,
        1usize..=6,
        1usize..=6,
        prop_oneof![3 => Just(2u8), 1 => Just(1u8)],
    );
    let shape = (0..width, 0..height, 2usize..=9, 2usize..=7, 0usize..4);
    let count = (width * height / 24).clamp(1, 40);
    (
        prop::collection::vec(rectangle, 0..=count),
        prop::collection::vec(shape, 0..=count / 2 + 1),
    )
        .prop_map(move |(rectangles, shapes)| {
            let mut cells = vec![0u8; width * height];
            let mut set = |x: usize, y: usize, value: u8| {
                if x < width && y < height {
                    cells[y * width + x] = value;
                }
            };
            for (x, y, w, h, value) in rectangles {
                // Thin rectangles make the arms of Ls.
                let (w, h) = if (x + y) % 2 == 0 {
                    (w, 1.max(h / 3))
                } else {
                    (1.max(w / 3), h)
                };
                for row in y..y + h {
                    for column in x..x + w {
                        set(column, row, value);
                    }
                }
            }
            // A U of obstacles open to the north, south, west or east.
            for (x, y, w, h, side) in shapes {
                let (right, bottom) = (x + w - 1, y + h - 1);
                for k in 0..w.max(h) {
                    let (column, row) = (x + k.min(w - 1), y + k.min(h - 1));
                    match side {
                        0 | 1 => {
                            set(column, if side == 0 { bottom } else { y }, 2);
                            set(x, row, 2);
                            set(right, row, 2);
                        }
                        _ => {
                            set(if side == 2 { right } else { x }, row, 2);
                            set(column, y, 2);
                            set(column, bottom, 2);
                        }
                    }
                }
            }
            cells
        })
}

/// Plan options over every variant, enlargement of 0 to 2 steps, both corner rules,
/// mostly exact diffusion, the variants' costs or others with and without a wave clock.
pub(crate) fn options() -> impl Strategy<Value = PlanOptions> {
    let costs = prop_oneof![
        6 => Just(None),
        1 => Just(Some((1.0, 1.0))),
        1 => Just(Some((1.0, 2.0))),
        1 => Just(Some((1.0, std::f64::consts::SQRT_2))),
    ];
    let diffusion = prop_oneof![8 => Just(Diffusion::Exact), 1 => Just(Diffusion::StopAtStart), 1 => Just(Diffusion::Literal)];
    let variant = prop_oneof![
        1 => Just(Variant::Pathp),
        1 => Just(Variant::PathpD),
        3 => Just(Variant::PathpDS),
    ];
    let inflate = prop_oneof![2 => Just(0usize), 2 => Just(1), 1 => Just(2)];
    (variant, inflate, any::<bool>(), costs, diffusion).prop_map(
        |(variant, inflate, corner_cutting, costs, diffusion)| {
            let (lateral_cost, diagonal_cost) = costs.unzip();
            PlanOptions {
                lateral_cost,
                diagonal_cost,
                diffusion,
                corner_cutting,
                inflate,
                variant,
            }
        },
    )
}

fn change(width: usize, height: usize) -> impl Strategy<Value = Change> {
    let value = prop_oneof![2 => Just(0u8), 1 => Just(1u8), 3 => Just(2u8)];
    prop_oneof![
        8 => (0..width, 0..height, 1usize..=7, 1usize..=7, value.clone())
            .prop_map(|(x, y, w, h, value)| Change::Block(x, y, w, h, value)),
        2 => prop::collection::vec((0..width, 0..height, value), 1..12).prop_map(Change::Scatter),
        1 => (0..width, 0..height).prop_map(|(x, y)| Change::Goal(x, y)),
    ]
}

/// A random sequence on a map of `width` columns.
pub(crate) fn sequence(
    width: impl Strategy<Value = usize>,
    changes: usize,
) -> impl Strategy<Value = Sequence> {
    (width, 1usize..=24, any::<bool>()).prop_flat_map(move |(width, height, local_only)| {
        (
            map(width, height),
            (0..width, 0..height),
            options(),
            prop::collection::vec(change(width, height), 1..=changes),
            prop::collection::vec((0..width, 0..height), 1..=3),
        )
            .prop_map(move |(mut map, goal, options, changes, starts)| {
                map[goal.1 * width + goal.0] = 0;
                Sequence {
                    width,
                    height,
                    map,
                    goal,
                    options,
                    changes,
                    starts,
                    local_only,
                }
            })
    })
}

/// The cell nearest `point` (row-major order of distance) that is free in `map`, if any.
pub(crate) fn nearest_free(map: &[u8], width: usize, point: Point) -> Option<Point> {
    let height = map.len() / width;
    (0..width * height)
        .filter(|&index| map[index] == 0)
        .map(|index| (index % width, index / width))
        .min_by_key(|&(x, y)| (x.abs_diff(point.0).max(y.abs_diff(point.1)), y, x))
}

/// Where two plans differ, if they do.
pub(crate) fn plan_mismatch(kept: &Plan, whole: &Plan) -> Option<String> {
    if kept.route != whole.route {
        return Some(format!("routes {:?} != {:?}", kept.route, whole.route));
    }
    if kept.metrics != whole.metrics {
        return Some(format!("metrics {:?} != {:?}", kept.metrics, whole.metrics));
    }
    if kept.shading_dropped != whole.shading_dropped {
        return Some(format!(
            "shading dropped {} != {}",
            kept.shading_dropped, whole.shading_dropped
        ));
    }
    if kept.lattice.codes() != whole.lattice.codes() {
        return Some(format!(
            "lattices\n{:?}!=\n{:?}",
            kept.lattice, whole.lattice
        ));
    }
    let bits = |plan: &Plan| {
        plan.field
            .values()
            .iter()
            .map(|value| value.to_bits())
            .collect::<Vec<_>>()
    };
    if bits(kept) != bits(whole) {
        let width = whole.lattice.width();
        let (index, (a, b)) = kept
            .field
            .values()
            .iter()
            .zip(whole.field.values())
            .enumerate()
            .find(|(_, (a, b))| a.to_bits() != b.to_bits())
            .expect("a differing value");
        return Some(format!(
            "goal distance of ({}, {}): {a} != {b}\n{:?}",
            index % width,
            index / width,
            whole.lattice
        ));
    }
    if kept.stats != whole.stats {
        return Some(format!("steps {:?} != {:?}", kept.stats, whole.stats));
    }
    None
}

/// Runs a sequence, checking the invariant after the start and every change; returns
/// the number of plans compared.
pub(crate) fn check_sequence(case: &Sequence) -> Result<usize, TestCaseError> {
    let (width, height) = (case.width, case.height);
    let mut map = case.map.clone();
    let mut goal = case.goal;
    let grid = Grid::new(width, height, &map).unwrap();
    let mut planner = Planner::new(&grid, goal, &case.options).unwrap();
    if case.local_only {
        planner.lattice.repair_everything_locally();
    }
    let mut compared = 0;
    for step in 0..=case.changes.len() {
        if step > 0 {
            match &case.changes[step - 1] {
                Change::Block(x, y, w, h, value) => {
                    let cells: Vec<Point> = (*y..(y + h).min(height))
                        .flat_map(|row| (*x..(x + w).min(width)).map(move |column| (column, row)))
                        .collect();
                    let blocks_goal = *value != 0 && cells.contains(&goal);
                    let before = planner.cells().to_vec();
                    let result = planner.set_cells(&cells, *value);
                    prop_assert_eq!(result.is_err(), blocks_goal);
                    if blocks_goal {
                        prop_assert_eq!(
                            planner.cells(),
                            &before[..],
                            "a refused change changed the map"
                        );
                    } else {
                        for (column, row) in cells {
                            map[row * width + column] = *value;
                        }
                    }
                }
                Change::Scatter(cells) => {
                    let mut next = map.clone();
                    for &(x, y, value) in cells {
                        next[y * width + x] = value;
                    }
                    let refused = next[goal.1 * width + goal.0] != 0;
                    prop_assert_eq!(planner.update(&next).is_err(), refused);
                    if !refused {
                        map = next;
                    }
                }
                Change::Goal(x, y) => {
                    if let Some(free) = nearest_free(&map, width, (*x, *y)) {
                        planner.set_goal(free).unwrap();
                        goal = free;
                    }
                }
            }
        }
        prop_assert_eq!(planner.cells(), &map[..]);
        let grid = Grid::new(width, height, &map).unwrap();
        for &start in &case.starts {
            let Some(start) = nearest_free(&map, width, start) else {
                continue;
            };
            let whole = plan(&grid, start, goal, &case.options).unwrap();
            let kept = planner.plan(start).unwrap();
            if let Some(mismatch) = plan_mismatch(&kept, &whole) {
                return Err(TestCaseError::fail(format!(
                    "after change {step} ({:?}), start {start:?}, goal {goal:?}, {:?}: {mismatch}",
                    case.changes.get(step.wrapping_sub(1)),
                    case.options
                )));
            }
            let (_, codes) = planner.plan_and_codes(start, true).unwrap();
            prop_assert_eq!(codes, Some(whole.lattice.codes()));
            prop_assert_eq!(planner.codes(), &planner.lattice().codes()[..]);
            let route = planner.route(start).unwrap();
            prop_assert_eq!(route.route, whole.route);
            prop_assert_eq!(route.metrics, whole.metrics);
            compared += 1;
        }
    }
    Ok(compared)
}

proptest! {
    #![proptest_config(config(1500))]

    /// The invariant over random change sequences.
    #[test]
    fn planner_equals_the_whole_plan(case in sequence(width(), 8)) {
        check_sequence(&case)?;
    }
}

proptest! {
    #![proptest_config(config(300))]

    /// Wider maps, longer sequences, corners not cut.
    #[test]
    fn planner_equals_the_whole_plan_on_wide_maps(case in sequence(prop_oneof![Just(127usize), Just(129)], 16)) {
        check_sequence(&case)?;
    }
}

/// Refused changes name the problem and leave the planner as it was.
#[test]
fn bad_changes_are_refused_and_change_nothing() {
    let cells = vec![0u8; 10 * 6];
    let grid = Grid::new(10, 6, &cells).unwrap();
    let mut planner = Planner::new(&grid, (8, 3), &PlanOptions::default()).unwrap();
    let before = planner.plan((1, 1)).unwrap();
    let outside = planner.set_cells(&[(2, 2), (10, 0)], 2).unwrap_err();
    assert_eq!(
        outside.to_string(),
        "cell (10, 0) is outside the 10 x 6 map"
    );
    let value = planner.set_cells(&[(2, 2)], 3).unwrap_err();
    assert!(
        value
            .to_string()
            .contains("must be 0 (free), 1 (wall) or 2 (obstacle)"),
        "{value}"
    );
    let goal = planner.set_cells(&[(8, 3)], 1).unwrap_err();
    assert_eq!(goal.to_string(), "goal (8, 3) is on a wall cell");
    assert!(planner.update(&[0; 12]).is_err());
    let mut blocked = cells.clone();
    blocked[3 * 10 + 8] = 2;
    assert!(planner.update(&blocked).is_err());
    assert!(planner.set_goal((3, 9)).is_err());
    let after = planner.plan((1, 1)).unwrap();
    assert_eq!(planner.cells(), &cells[..]);
    assert_eq!(plan_mismatch(&after, &before), None);
}

/// Plans on a start the goal-only lattice blocks, or that the shading cuts off, are
/// still the whole plan's, and the update says how they were made.
#[test]
fn starts_in_the_margin_are_planned_whole() {
    let (width, height) = (12, 9);
    let mut cells = vec![0u8; width * height];
    cells[4 * width + 5] = 2;
    let grid = Grid::new(width, height, &cells).unwrap();
    let options = PlanOptions::default();
    let mut planner = Planner::new(&grid, (10, 4), &options).unwrap();
    let start = (4, 4);
    let kept = planner.plan(start).unwrap();
    let whole = plan(&grid, start, (10, 4), &options).unwrap();
    assert_eq!(plan_mismatch(&kept, &whole), None);
    assert_eq!(planner.last_update().plan.source.name(), "kept");
    assert!(planner.last_update().plan.reason.contains("pinned"));
    // Pinned for the plan only: the lattice is the goal-only one again.
    assert_eq!(
        planner.lattice().state(4, 4),
        crate::CellState::VirtualObstacle
    );
    planner.plan((1, 1)).unwrap();
    assert_eq!(planner.last_update().plan.source.name(), "kept");
}

/// Closing the one door to most of the map raises more cells than a repair pays for:
/// the full wave runs instead, and opening it again is a lower wave alone.
#[test]
fn cutting_off_most_of_the_field_runs_the_full_wave() {
    let (width, height) = (40, 20);
    let mut cells = vec![0u8; width * height];
    for y in 0..height {
        if !(9..12).contains(&y) {
            cells[y * width + 5] = 1;
        }
    }
    let grid = Grid::new(width, height, &cells).unwrap();
    let options = PlanOptions {
        inflate: 0,
        ..PlanOptions::default()
    };
    let mut planner = Planner::new(&grid, (1, 10), &options).unwrap();
    let door: Vec<Point> = (9..12).map(|y| (5, y)).collect();
    for (value, method) in [(1, "whole"), (0, "local")] {
        let update = planner.set_cells(&door, value).unwrap();
        assert_eq!(update.diffuse.method.name(), method);
        for &(x, y) in &door {
            cells[y * width + x] = value;
        }
        let grid = Grid::new(width, height, &cells).unwrap();
        let whole = plan(&grid, (30, 10), (1, 10), &options).unwrap();
        let kept = planner.plan((30, 10)).unwrap();
        assert_eq!(plan_mismatch(&kept, &whole), None);
    }
}
