//! Phase 3 (SPEC §4): rules GDLS and GDDS spread the goal distance (GD).
//!
//! Three kernels compute the two modes:
//! - **exact**, costs with a small rational ratio K_D/K_L (1/1.5, 1/1, …): a wave of
//!   frontier bit planes whose clock counts cost units (1/1.5: a lateral step takes 2
//!   ticks, a diagonal one 3). A cell's first arrival is its exact cheapest cost; each
//!   word of cells is touched only on the ticks the front crosses it, so the work is
//!   linear in the map size.
//! - **exact**, any other positive costs (K_D = √2, …): Dijkstra over cells, since no
//!   integer clock fits the costs.
//! - **literal**, the paper's wording: one CA step per ring of cells, values taken once
//!   and kept, until the start has a value.

use crate::bits::{neighbour_word, spread_word, Direction};
use crate::error::Error;
use crate::lattice::{BitPlane, Lattice, Point};
use std::cmp::Ordering;
use std::collections::{BTreeMap, BinaryHeap};

/// Largest tick count of one step the wave accepts; other ratios use Dijkstra.
const MAX_TICKS: u64 = 32;

/// Parameters of the diffusion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiffusionOptions {
    /// K_L, the cost of a lateral move.
    pub lateral_cost: f64,
    /// K_D, the cost of a diagonal move.
    pub diagonal_cost: f64,
    /// Whether a diagonal move may pass between two blocked orthogonal cells.
    pub corner_cutting: bool,
    /// The paper's literal ring-by-ring rule instead of the exact fixed point.
    pub literal: bool,
    /// Exact mode: stop once this cell has its GD (the route needs no more).
    /// Literal mode always stops at the lattice's start.
    pub stop_at: Option<Point>,
}

impl Default for DiffusionOptions {
    fn default() -> Self {
        DiffusionOptions {
            lateral_cost: 1.0,
            diagonal_cost: 1.5,
            corner_cutting: true,
            literal: false,
            stop_at: None,
        }
    }
}

impl DiffusionOptions {
    /// The cost of one move in `dir`.
    pub fn cost(&self, dir: Direction) -> f64 {
        if dir.is_diagonal() {
            self.diagonal_cost
        } else {
            self.lateral_cost
        }
    }

    fn validate(&self) -> Result<(), Error> {
        for (name, cost) in [("kl", self.lateral_cost), ("kd", self.diagonal_cost)] {
            if !(cost.is_finite() && cost > 0.0) {
                return Err(Error::InvalidParameter(format!(
                    "{name} must be a positive finite cost, not {cost}"
                )));
            }
        }
        Ok(())
    }
}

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

/// Spreads the goal distance over the traversable cells of `lattice`.
///
/// # Errors
/// [`Error::InvalidParameter`] when a cost is not positive and finite or the lattice has
/// no goal.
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
    options.validate()?;
    let goal = lattice
        .goal()
        .ok_or_else(|| Error::InvalidParameter("the lattice has no goal".into()))?;
    if options.literal {
        return Ok(literal_rings(lattice, options, goal));
    }
    Ok(
        match tick_ratio(options.lateral_cost, options.diagonal_cost) {
            Some((lateral_ticks, diagonal_ticks)) => {
                cost_wave(lattice, options, goal, lateral_ticks, diagonal_ticks)
            }
            None => dijkstra(lattice, options, goal),
        },
    )
}

/// Integer ticks `(lateral, diagonal)` with the ratio K_D/K_L, if a small one exists.
fn tick_ratio(lateral_cost: f64, diagonal_cost: f64) -> Option<(u64, u64)> {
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

/// Source bits of word `index` allowed to move in diagonal direction number `diagonal`.
#[inline]
fn permitted(permits: &Option<[BitPlane; 4]>, diagonal: usize, index: usize, bits: u64) -> u64 {
    match permits {
        Some(planes) => bits & planes[diagonal].words()[index],
        None => bits,
    }
}

/// Candidate bits waiting for one future tick, with the list of words holding any.
struct TickSlot {
    words: Vec<u64>,
    touched: Vec<usize>,
}

/// The exact wave: tick `t` settles the cells whose cheapest cost is `t` units.
fn cost_wave(
    lattice: &Lattice,
    options: &DiffusionOptions,
    goal: Point,
    lateral_ticks: u64,
    diagonal_ticks: u64,
) -> DistanceField {
    let (width, height) = (lattice.width(), lattice.height());
    let traversable = lattice.traversable();
    let words_per_row = traversable.words_per_row();
    let permits = diagonal_permits(lattice, &traversable, options.corner_cutting);
    // Cells still open to arrival: traversable and not yet settled.
    let mut open = traversable.clone();
    let mut ticks = vec![u64::MAX; width * height];
    let slot_count = lateral_ticks.max(diagonal_ticks) as usize + 1;
    let mut slots: Vec<TickSlot> = (0..slot_count)
        .map(|_| TickSlot {
            words: vec![0; words_per_row * height],
            touched: Vec::new(),
        })
        .collect();
    let goal_index = goal.1 * words_per_row + goal.0 / 64;
    slots[0].words[goal_index] = 1u64 << (goal.0 % 64);
    slots[0].touched.push(goal_index);
    let mut waiting = 1usize;
    let mut frontier: Vec<(usize, u64)> = Vec::new();
    let mut tick = 0u64;
    let mut last_tick = 0u64;
    while waiting > 0 {
        let slot = (tick % slot_count as u64) as usize;
        let touched = std::mem::take(&mut slots[slot].touched);
        waiting -= touched.len();
        frontier.clear();
        for &index in &touched {
            let arrived = std::mem::take(&mut slots[slot].words[index]) & open.words()[index];
            if arrived != 0 {
                open.words_mut()[index] &= !arrived;
                frontier.push((index, arrived));
                write_cells(index, arrived, words_per_row, width, |cell| {
                    ticks[cell] = tick
                });
            }
        }
        slots[slot].touched = touched;
        slots[slot].touched.clear();
        if !frontier.is_empty() {
            last_tick = tick;
        }
        if let Some((x, y)) = options.stop_at {
            if ticks[y * width + x] != u64::MAX {
                break;
            }
        }
        for &(index, bits) in &frontier {
            let (y, column) = (index / words_per_row, index % words_per_row);
            let moves = Direction::LATERAL
                .iter()
                .map(|&dir| (dir, bits, lateral_ticks))
                .chain(
                    Direction::DIAGONAL
                        .iter()
                        .enumerate()
                        .map(|(number, &dir)| {
                            (
                                dir,
                                permitted(&permits, number, index, bits),
                                diagonal_ticks,
                            )
                        }),
                );
            for (dir, sources, delay) in moves {
                let target_slot = &mut slots[((tick + delay) % slot_count as u64) as usize];
                spread_word(&open, dir, y, column, sources, |row, word, reached| {
                    let target = row * words_per_row + word;
                    let fresh = reached & open.words()[target];
                    if fresh != 0 {
                        if target_slot.words[target] == 0 {
                            target_slot.touched.push(target);
                            waiting += 1;
                        }
                        target_slot.words[target] |= fresh;
                    }
                });
            }
        }
        tick += 1;
    }
    let unit = options.lateral_cost / lateral_ticks as f64;
    let values = ticks
        .into_iter()
        .map(|t| {
            if t == u64::MAX {
                f64::INFINITY
            } else {
                t as f64 * unit
            }
        })
        .collect();
    DistanceField {
        width,
        height,
        values,
        steps: last_tick as usize,
    }
}

/// Calls `write(cell)` with the row-major cell index of each set bit of word `index`.
#[inline]
fn write_cells(
    index: usize,
    bits: u64,
    words_per_row: usize,
    width: usize,
    mut write: impl FnMut(usize),
) {
    let (y, column) = (index / words_per_row, index % words_per_row);
    let mut rest = bits;
    while rest != 0 {
        let x = column * 64 + rest.trailing_zeros() as usize;
        debug_assert!(x < width);
        write(y * width + x);
        rest &= rest - 1;
    }
}

/// A heap entry ordered by lowest cost first.
#[derive(PartialEq)]
struct Entry(f64, usize);

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Exact GD for costs without a small integer ratio.
fn dijkstra(lattice: &Lattice, options: &DiffusionOptions, goal: Point) -> DistanceField {
    let (width, height) = (lattice.width(), lattice.height());
    let mut values = vec![f64::INFINITY; width * height];
    let mut settled = vec![false; width * height];
    let mut heap = BinaryHeap::new();
    values[goal.1 * width + goal.0] = 0.0;
    heap.push(Entry(0.0, goal.1 * width + goal.0));
    let mut levels = 0usize;
    let mut last_level = f64::NAN;
    while let Some(Entry(cost, cell)) = heap.pop() {
        if settled[cell] {
            continue;
        }
        settled[cell] = true;
        if cost != last_level {
            levels += 1;
            last_level = cost;
        }
        let point = (cell % width, cell / width);
        if options.stop_at == Some(point) {
            break;
        }
        for dir in Direction::RING {
            if let Some((x, y)) = lattice.step(point, dir, options.corner_cutting) {
                let next = y * width + x;
                let candidate = cost + options.cost(dir);
                if candidate < values[next] {
                    values[next] = candidate;
                    heap.push(Entry(candidate, next));
                }
            }
        }
    }
    // Tentative values of unsettled cells are not GDs yet (only after an early stop).
    for (value, done) in values.iter_mut().zip(&settled) {
        if !done {
            *value = f64::INFINITY;
        }
    }
    DistanceField {
        width,
        height,
        values,
        steps: levels.saturating_sub(1),
    }
}

/// The literal rule: at each step the cells next to the last ring take the value of
/// their lowest-GD neighbour in it, plus K_L if that neighbour is lateral, K_D if
/// diagonal (lateral wins a tie). The ring is kept as bit words grouped by value, so a
/// step handles each value level of the ring with word operations.
fn literal_rings(lattice: &Lattice, options: &DiffusionOptions, goal: Point) -> DistanceField {
    let (width, height) = (lattice.width(), lattice.height());
    let traversable = lattice.traversable();
    let words_per_row = traversable.words_per_row();
    let permits = diagonal_permits(lattice, &traversable, options.corner_cutting);
    let mut open = traversable.clone();
    let mut values = vec![f64::INFINITY; width * height];
    let goal_index = goal.1 * words_per_row + goal.0 / 64;
    let goal_bit = 1u64 << (goal.0 % 64);
    open.words_mut()[goal_index] &= !goal_bit;
    values[goal.1 * width + goal.0] = 0.0;
    // The last ring, as (value, words) levels in ascending value.
    let mut ring: Vec<(f64, Vec<(usize, u64)>)> = vec![(0.0, vec![(goal_index, goal_bit)])];
    let mut next_ring = vec![0u64; words_per_row * height];
    let mut steps = 0;
    let start = lattice.start();
    let start_has_value =
        |values: &[f64]| start.is_some_and(|(x, y)| values[y * width + x].is_finite());
    while !start_has_value(&values) {
        // The cells the new ring will hold: open cells with a permitted neighbour in the ring.
        let mut any = false;
        for (_, words) in &ring {
            for &(index, bits) in words {
                for_each_move(&traversable, &permits, index, bits, |_, target, reached| {
                    let fresh = reached & open.words()[target];
                    next_ring[target] |= fresh;
                    any |= fresh != 0;
                });
            }
        }
        if !any {
            break;
        }
        steps += 1;
        // Lowest value first; within a level, lateral moves first (GDLS wins a tie).
        let mut levels: BTreeMap<u64, Vec<(usize, u64)>> = BTreeMap::new();
        for (value, words) in &ring {
            for diagonal in [false, true] {
                let cost = if diagonal {
                    options.diagonal_cost
                } else {
                    options.lateral_cost
                };
                let new_value = value + cost;
                for &(index, bits) in words {
                    for_each_move(
                        &traversable,
                        &permits,
                        index,
                        bits,
                        |dir, target, reached| {
                            if dir.is_diagonal() != diagonal {
                                return;
                            }
                            let taken = reached & next_ring[target];
                            if taken != 0 {
                                next_ring[target] &= !taken;
                                open.words_mut()[target] &= !taken;
                                write_cells(target, taken, words_per_row, width, |cell| {
                                    values[cell] = new_value
                                });
                                levels
                                    .entry(new_value.to_bits())
                                    .or_default()
                                    .push((target, taken));
                            }
                        },
                    );
                }
            }
        }
        debug_assert!(next_ring.iter().all(|&word| word == 0));
        ring = levels
            .into_iter()
            .map(|(bits, words)| (f64::from_bits(bits), words))
            .collect();
    }
    DistanceField {
        width,
        height,
        values,
        steps,
    }
}

/// Calls `reach(dir, target_word, bits)` for every permitted move out of the source
/// bits of word `index`.
#[inline]
fn for_each_move(
    plane: &BitPlane,
    permits: &Option<[BitPlane; 4]>,
    index: usize,
    bits: u64,
    mut reach: impl FnMut(Direction, usize, u64),
) {
    let words_per_row = plane.words_per_row();
    let (y, column) = (index / words_per_row, index % words_per_row);
    for dir in Direction::LATERAL {
        spread_word(plane, dir, y, column, bits, |row, word, reached| {
            reach(dir, row * words_per_row + word, reached)
        });
    }
    for (number, dir) in Direction::DIAGONAL.into_iter().enumerate() {
        let sources = permitted(permits, number, index, bits);
        spread_word(plane, dir, y, column, sources, |row, word, reached| {
            reach(dir, row * words_per_row + word, reached)
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field(text: &str, options: DiffusionOptions) -> Vec<f64> {
        let lattice = Lattice::from_ascii(text).unwrap();
        diffuse_goal_distance(&lattice, &options)
            .unwrap()
            .into_values()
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
        let options = DiffusionOptions {
            diagonal_cost: std::f64::consts::SQRT_2,
            ..Default::default()
        };
        let values = field("G..\n...", options);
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
