//! Random lattices for the properties, and comparisons that describe a mismatch.

use crate::reference::{self, GOAL, OBSTACLE, SHADED, START, VIRTUAL_OBSTACLE, VIRTUAL_WALL, WALL};
use caplan::{
    CellState, Costs, DiffusionOptions, Error, Grid, Lattice, Plan, PlanOptions, Point, Variant,
};
use proptest::collection::vec;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use std::fmt;

/// A proptest configuration with `cases` cases and a fixed seed, so every run checks
/// the same lattices.
pub fn config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(0x00ca_91a0),
        failure_persistence: None,
        ..Config::default()
    }
}

/// Which states a random lattice may hold besides free, start and goal.
#[derive(Clone, Copy, Debug)]
pub enum Palette {
    /// A map: walls and obstacles only.
    Map,
    /// Every state, virtual and shaded ones included.
    All,
}

/// A random lattice of docs/model.md §1 codes, shown in the ASCII form when a case fails.
#[derive(Clone, PartialEq)]
pub struct Case {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Row-major codes.
    pub codes: Vec<u8>,
}

impl Case {
    /// The crate's lattice of these codes.
    pub fn lattice(&self) -> Lattice {
        Lattice::from_codes(self.width, self.height, &self.codes).expect("valid codes")
    }

    /// The start cell.
    pub fn start(&self) -> Option<Point> {
        reference::start_of(&self.codes, self.width)
    }

    /// The goal cell.
    pub fn goal(&self) -> Option<Point> {
        reference::goal_of(&self.codes, self.width)
    }

    /// The codes with start and goal turned back into free map cells.
    pub fn map(&self) -> Vec<u8> {
        self.codes
            .iter()
            .map(|&code| {
                if code == START || code == GOAL {
                    0
                } else {
                    code
                }
            })
            .collect()
    }
}

impl fmt::Debug for Case {
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(formatter, "{} x {}", self.width, self.height)?;
        formatter.write_str(&ascii(&self.codes, self.width))
    }
}

/// The ASCII form of row-major codes (the crate's `. W # w o S G +`).
pub fn ascii(codes: &[u8], width: usize) -> String {
    let mut text = String::new();
    for row in codes.chunks(width) {
        for &code in row {
            text.push(CellState::from_code(code).map_or('?', CellState::to_ascii));
        }
        text.push('\n');
    }
    text
}

/// Widths around the 64-bit word boundaries, and random ones.
pub fn width() -> impl Strategy<Value = usize> {
    prop_oneof![
        1 => Just(1usize),
        1 => Just(2usize),
        1 => Just(63usize),
        1 => Just(64usize),
        1 => Just(65usize),
        1 => Just(127usize),
        1 => Just(128usize),
        1 => Just(129usize),
        4 => 1usize..=130,
    ]
}

/// Densities in percent of walls, obstacles and virtual states: mostly sparse maps,
/// where routes exist, and some dense ones.
fn densities() -> impl Strategy<Value = (u32, u32, u32)> {
    prop_oneof![
        3 => (0u32..=2, 0u32..=3, 0u32..=2),
        2 => (0u32..=10, 0u32..=15, 0u32..=6),
        1 => (0u32..=40, 0u32..=40, 0u32..=15),
    ]
}

/// A filled rectangle `(x, y, width, height)` in fractions of 1/64 of the lattice,
/// and whether it is an obstacle (rather than a wall). Overlapping rectangles make
/// the L and U shapes that shading fills.
type Block = (u32, u32, u32, u32, bool);

fn blocks() -> impl Strategy<Value = Vec<Block>> {
    vec(
        (
            0u32..64,
            0u32..64,
            1u32..=16,
            1u32..=16,
            prop::bool::weighted(0.75),
        ),
        0..=8,
    )
}

/// Random lattices: random size, random densities of each state, random blocks, and
/// with `endpoints` a start and a distinct goal (so at least two cells).
pub fn case(palette: Palette, endpoints: bool) -> impl Strategy<Value = Case> {
    (width(), 1usize..=40, densities(), blocks()).prop_flat_map(
        move |(width, height, densities, blocks)| {
            let height = if width * height < 2 { 2 } else { height };
            let cells = width * height;
            (
                vec(0u32..1000, cells),
                0..cells,
                0..cells,
                Just((width, height, densities, blocks)),
            )
                .prop_map(
                    move |(rolls, start, goal, (width, height, densities, blocks))| {
                        let codes =
                            lattice_codes(palette, width, height, densities, &blocks, &rolls);
                        let mut codes = codes;
                        if endpoints {
                            let goal = if goal == start {
                                (goal + 1) % cells
                            } else {
                                goal
                            };
                            codes[start] = START;
                            codes[goal] = GOAL;
                        }
                        Case {
                            width,
                            height,
                            codes,
                        }
                    },
                )
        },
    )
}

fn lattice_codes(
    palette: Palette,
    width: usize,
    height: usize,
    (walls, obstacles, virtuals): (u32, u32, u32),
    blocks: &[Block],
    rolls: &[u32],
) -> Vec<u8> {
    let virtuals = match palette {
        Palette::Map => 0,
        Palette::All => virtuals,
    };
    // Rolls shrink towards 0, which is free, so failures shrink to sparse maps.
    let free = 1000 - 10 * (walls + obstacles + virtuals);
    let wall = free + 10 * walls;
    let obstacle = wall + 10 * obstacles;
    let mut codes: Vec<u8> = rolls
        .iter()
        .map(|&roll| {
            if roll < free {
                0
            } else if roll < wall {
                WALL
            } else if roll < obstacle {
                OBSTACLE
            } else {
                [VIRTUAL_WALL, VIRTUAL_OBSTACLE, SHADED][roll as usize % 3]
            }
        })
        .collect();
    let scale = |fraction: u32, size: usize| fraction as usize * size / 64;
    for &(x, y, block_width, block_height, is_obstacle) in blocks {
        let (x0, y0) = (scale(x, width), scale(y, height));
        let x1 = (x0 + scale(block_width, width).max(1)).min(width);
        let y1 = (y0 + scale(block_height, height).max(1)).min(height);
        for row in y0..y1 {
            for column in x0..x1 {
                codes[row * width + column] = if is_obstacle { OBSTACLE } else { WALL };
            }
        }
    }
    codes
}

/// The diagonal costs every diffusion property runs with: the model's 1.5, PATHP's
/// 1 and an irrational one.
pub fn diagonal_cost() -> impl Strategy<Value = f64> {
    prop_oneof![Just(1.5), Just(1.0), Just(std::f64::consts::SQRT_2)]
}

/// K_D (with K_L 1) of each other layout of the exact wave: ticks (1, 2), (4, 5),
/// (4, 3), (2, 5) on the ring of 8 slots, (16, 17) on the largest ring, and 1 / 1.5
/// scaled (0.7 / 1.05) on the paired ticks.
pub fn wave_ratio_cost() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(2.0),
        Just(1.25),
        Just(0.75),
        Just(2.5),
        Just(17.0 / 16.0),
        Just(1.5)
    ]
}

/// Whether GD values under these costs are exact multiples of 0.5 (compare exactly).
pub fn costs_are_exact(lateral: f64, diagonal: f64) -> bool {
    (lateral * 2.0).fract() == 0.0 && (diagonal * 2.0).fract() == 0.0
}

/// Compares two values: exactly, or up to a relative 1e-9 when `exact` is false.
pub fn same_value(a: f64, b: f64, exact: bool) -> bool {
    if exact {
        a == b
    } else {
        reference::approx_eq(a, b)
    }
}

/// A description of the first cells where two fields differ, if they do.
pub fn field_mismatch(got: &[f64], expected: &[f64], width: usize, exact: bool) -> Option<String> {
    if got.len() != expected.len() {
        return Some(format!("{} values, expected {}", got.len(), expected.len()));
    }
    let wrong: Vec<String> = got
        .iter()
        .zip(expected)
        .enumerate()
        .filter(|(_, (a, b))| !same_value(**a, **b, exact))
        .take(8)
        .map(|(index, (a, b))| {
            format!(
                "({}, {}): got {a}, expected {b}",
                index % width,
                index / width
            )
        })
        .collect();
    (!wrong.is_empty()).then(|| wrong.join("; "))
}

/// A description of the first cells where two code arrays differ, with both
/// lattices in ASCII, if they do.
pub fn codes_mismatch(got: &[u8], expected: &[u8], width: usize) -> Option<String> {
    if got == expected {
        return None;
    }
    let cells: Vec<String> = got
        .iter()
        .zip(expected)
        .enumerate()
        .filter(|(_, (a, b))| a != b)
        .take(8)
        .map(|(index, (a, b))| {
            format!(
                "({}, {}): got {a}, expected {b}",
                index % width,
                index / width
            )
        })
        .collect();
    Some(format!(
        "{}\ngot:\n{}expected:\n{}",
        cells.join("; "),
        ascii(got, width),
        ascii(expected, width)
    ))
}

/// Every bit plane of the lattice has its padding bits clear.
pub fn padding_clear(lattice: &Lattice) -> bool {
    [
        &lattice.wall,
        &lattice.obstacle,
        &lattice.virtual_wall,
        &lattice.virtual_obstacle,
        &lattice.shaded,
        &lattice.traversable(),
    ]
    .iter()
    .all(|plane| plane.padding_is_clear())
}

/// The codes with PATHP's merge applied: walls are obstacles, virtual walls virtual
/// obstacles.
pub fn merged(codes: &[u8]) -> Vec<u8> {
    codes
        .iter()
        .map(|&code| match code {
            WALL => OBSTACLE,
            VIRTUAL_WALL => VIRTUAL_OBSTACLE,
            other => other,
        })
        .collect()
}

/// Plans on a row-major map with `variant` and the rest of `options`.
pub fn plan_on(
    (width, height, map): (usize, usize, &[u8]),
    (start, goal): (Point, Point),
    variant: Variant,
    options: &PlanOptions,
) -> Result<Plan, Error> {
    let grid = Grid::new(width, height, map)?;
    caplan::plan(
        &grid,
        start,
        goal,
        &PlanOptions {
            variant,
            ..*options
        },
    )
}

/// Diffusion options with K_L 1 and K_D `diagonal`.
pub fn diffusion(
    diagonal: f64,
    corner_cutting: bool,
    literal: bool,
    stop_at: Option<Point>,
) -> DiffusionOptions {
    DiffusionOptions {
        costs: Costs::new(1.0, diagonal).expect("positive costs"),
        corner_cutting,
        literal,
        stop_at,
    }
}
