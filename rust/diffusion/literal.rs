//! The paper's literal diffusion (docs/model.md §4): one CA step per ring of cells,
//! values taken once and kept, until the start has a value.

use super::{diagonal_permits, DistanceField};
use crate::bits::{spread_word, BitPlane};
use crate::direction::Direction;
use crate::lattice::{Lattice, Point};
use crate::options::DiffusionOptions;
use std::collections::BTreeMap;

/// The literal rule: at each step the cells next to the last ring take the value of
/// their lowest-GD neighbour in it, plus K_L if that neighbour is lateral, K_D if
/// diagonal (lateral wins a tie). The ring is kept as bit words grouped by value, so a
/// step handles each value level of the ring with word operations.
pub(super) fn literal_rings(
    lattice: &Lattice,
    options: &DiffusionOptions,
    goal: Point,
) -> DistanceField {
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
    while !start_has_value(&values) && !crate::cancel::requested() {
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
                    options.costs.diagonal()
                } else {
                    options.costs.lateral()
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

/// Source bits of word `index` allowed to move in diagonal direction number `diagonal`.
#[inline]
fn permitted(permits: &Option<[BitPlane; 4]>, diagonal: usize, index: usize, bits: u64) -> u64 {
    match permits {
        Some(planes) => bits & planes[diagonal].words()[index],
        None => bits,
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
