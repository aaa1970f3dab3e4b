//! The exact wave (docs/model.md §4): for costs with a small integer ratio, a clock
//! that counts cost units, on 8 × 8 tiles of cells, visiting a tile only on the ticks
//! the front crosses it.

use super::ticks::FieldBuffer;
use super::{diagonal_permits, estimate_ticks, DistanceField, MAX_TICKS};
use crate::bits::{
    spread_tile_diagonal, spread_tile_lateral, spread_tile_step, TilePlane, TileSpread,
};
use crate::lattice::{Lattice, Point};
use crate::options::DiffusionOptions;

/// The pruning of a bounded wave: ticks past `limit` cannot count for `stop`.
pub(super) struct Prune {
    pub(super) stop: Point,
    pub(super) limit: usize,
}

// Layouts of a wave (see `cost_wave`): how the spreads of a batch reach the slots.

/// One tick per batch, the lateral steps to one slot and the diagonal ones to another.
const SINGLE: u8 = 0;
/// One tick per batch, lateral and diagonal steps of the same length (1 / 1): one slot.
const MERGED: u8 = 1;
/// Two ticks `t`, `t + 1` per batch with steps of 2 and 3 ticks (1 / 1.5): the next
/// batch's slots get `[lateral(t) | diagonal(t - 1), lateral(t + 1) | diagonal(t)]`.
/// The diagonal steps of tick `t + 1` land two batches on; rather than a second set of
/// adds to every side, the tile holds those cells back and steps them with its next
/// batch, which lands them in the very next group.
const PAIR: u8 = 2;

/// A tile's cells still open to arrival and its candidates of the ticks to come (tick
/// `t` in slot `t % SLOTS`); with PAIR, also the settled cells held back for a
/// diagonal step, per group (`held[g]` steps when group `g` settles). A step reads and
/// writes all of it, so it shares one cache line.
#[derive(Clone, Copy)]
#[repr(C, align(64))]
struct TileState<const SLOTS: usize> {
    open: u64,
    slots: [u64; SLOTS],
    held: [u64; 2],
}

/// The tiles with candidates in one group of ticks, in the order they got them: a tile
/// is in the list exactly while some slot of the group holds a candidate (or it holds
/// cells back for the group), so it joins when those go from empty to not, and
/// settling empties them. Settling a batch walks its list, so the work follows the
/// front, never the whole lattice. A tile's visit gathers the tiles it adds in
/// [`Joiners`] and appends them in one copy: the list keeps room for every tile and a
/// whole `Joiners` more.
#[derive(Default)]
struct Worklist {
    tiles: Vec<u32>,
    len: usize,
}

impl Worklist {
    fn with_room(tiles: usize) -> Self {
        Worklist {
            tiles: vec![0; tiles + JOINERS],
            len: 0,
        }
    }

    /// Appends the tiles `joiners` gathered, copying the whole fixed-size array (only
    /// the gathered ones count).
    #[inline(always)]
    fn append(&mut self, joiners: &mut Joiners) {
        self.tiles[self.len..self.len + JOINERS].copy_from_slice(&joiners.tiles);
        self.len += joiners.count;
        joiners.count = 0;
    }
}

/// Room for the tiles one visit adds to a worklist (its own tile and eight neighbours),
/// a power of two so that the index mask keeps within it.
const JOINERS: usize = 16;

/// The tiles one visit adds to a worklist, in order. An add always writes the tile
/// and only counts it when it is new: no branch, and the masked index of the fixed
/// array needs no bounds check.
#[derive(Default)]
struct Joiners {
    tiles: [u32; JOINERS],
    count: usize,
}

impl Joiners {
    /// Adds `tile` when its group went from empty (`before`, the group's slots and
    /// held cells before) to holding `added`.
    #[inline(always)]
    fn join(&mut self, tile: usize, before: u64, added: u64) {
        self.tiles[self.count % JOINERS] = tile as u32;
        self.count += usize::from((before == 0) & (added != 0));
    }
}

/// The slot of tick `k` of group `group` in a ring of `SLOTS` slots in groups of
/// `BATCH`. The group's first slot is a multiple of `BATCH`, so one index (the group)
/// addresses all of a group's slots, and the result is below `SLOTS` by its form: no
/// bounds check.
#[inline(always)]
fn slot<const SLOTS: usize, const BATCH: usize>(group: usize, k: usize) -> usize {
    group % (SLOTS / BATCH) * BATCH + k % BATCH
}

impl<const SLOTS: usize> TileState<SLOTS> {
    /// What group `group` of `BATCH` slots holds: its candidates and, with PAIR, the
    /// cells held back for it.
    #[inline(always)]
    fn group_holds<const BATCH: usize>(&self, group: usize) -> u64 {
        let held = self.held[group % 2];
        (0..BATCH).fold(held, |any, k| {
            any | self.slots[slot::<SLOTS, BATCH>(group, k)]
        })
    }
}

/// Ors the still open cells of `bits[k]` into tick `k` of group `group` of `state`,
/// tile `tile`'s, and adds the tile to `joiners`, those of the group's worklist, when
/// that added the group's first candidate.
#[inline(always)]
fn add<const SLOTS: usize, const BATCH: usize, const WORDS: usize>(
    state: &mut TileState<SLOTS>,
    group: usize,
    bits: [u64; WORDS],
    joiners: &mut Joiners,
    tile: usize,
) {
    let before = state.group_holds::<BATCH>(group);
    let mut added = 0;
    for (k, &word) in bits.iter().enumerate() {
        let word = word & state.open;
        state.slots[slot::<SLOTS, BATCH>(group, k)] |= word;
        added |= word;
    }
    joiners.join(tile, before, added);
}

/// The exact wave: tick `t` settles the cells whose cheapest cost is `t` units.
///
/// The wave runs on 8 × 8 tiles ([`TilePlane`]): a front crosses a tile in a handful of
/// ticks, where it would cross a 64-cell row word one cell per tick. A tick takes the
/// candidates of its slot, keeps those still open (their first arrival, so their exact
/// cost), records their tick, and spreads them to the ticks a lateral and a diagonal
/// step later. No step is shorter than 2 ticks with 1 / 1.5 (2 and 3 ticks), so two
/// ticks depend only on earlier ones and settle as one batch.
pub(super) fn cost_wave(
    lattice: &Lattice,
    options: &DiffusionOptions,
    goal: Point,
    lateral_ticks: u64,
    diagonal_ticks: u64,
    prune: Option<Prune>,
) -> DistanceField {
    let traversable = lattice.traversable();
    let permits = diagonal_permits(lattice, &traversable, options.corner_cutting)
        .map(|planes| planes.map(|plane| TilePlane::from_plane(&plane)));
    let open = TilePlane::from_plane(&traversable);
    let permits = permits.as_ref();
    let ticks = (lateral_ticks as usize, diagonal_ticks as usize);
    // Each ring of slots holds a batch and the longest step after it (see `wave`).
    match ticks {
        (2, 3) => wave::<4, 2, PAIR>(open, permits, options, goal, ticks, prune),
        (lateral, diagonal) if lateral == diagonal => {
            wave::<2, 1, MERGED>(open, permits, options, goal, ticks, prune)
        }
        (lateral, diagonal) if lateral.max(diagonal) < 8 => {
            wave::<8, 1, SINGLE>(open, permits, options, goal, ticks, prune)
        }
        _ => wave::<{ MAX_TICKS as usize + 1 }, 1, SINGLE>(
            open, permits, options, goal, ticks, prune,
        ),
    }
}

/// The wave of [`cost_wave`] over the open cells `open`, `BATCH` ticks at a time with
/// the `LAYOUT` of spreads, and a ring of `SLOTS` ticks in groups of `BATCH`. The ring
/// holds a batch and the ticks its steps reach, so spreads never land in the batch
/// being settled, and a batch spreads as it settles. `permits` restrict the diagonal
/// steps when corners may not be cut.
fn wave<const SLOTS: usize, const BATCH: usize, const LAYOUT: u8>(
    open: TilePlane,
    permits: Option<&[TilePlane; 4]>,
    options: &DiffusionOptions,
    goal: Point,
    (lateral_ticks, diagonal_ticks): (usize, usize),
    prune: Option<Prune>,
) -> DistanceField {
    debug_assert!(SLOTS % BATCH == 0);
    // PAIR's longest step is a lateral one: it holds the diagonal steps of late cells.
    let longest = if LAYOUT == PAIR {
        lateral_ticks
    } else {
        lateral_ticks.max(diagonal_ticks)
    };
    debug_assert!(SLOTS >= BATCH + longest);
    let (width, height) = (open.width(), open.height());
    let tile_count = open.words().len();
    assert!(
        u32::try_from(tile_count).is_ok(),
        "a lattice of more than 2^32 tiles"
    );
    // The tick each cell settled at, plus one (0: none yet), tile after tile.
    let mut field = FieldBuffer::new(&open);
    let mut tiles: Vec<TileState<SLOTS>> = open
        .words()
        .iter()
        .map(|&open| TileState {
            open,
            slots: [0; SLOTS],
            held: [0; 2],
        })
        .collect();
    // Bounded: per tile, the lowest estimate of any of its cells' cost to the stop
    // cell; a batch at tick t settles nothing in a tile past `limit - estimate`.
    let pruning = prune.map(|prune| {
        let (sx, sy) = prune.stop;
        let lowest: Vec<usize> = (0..tile_count)
            .map(|tile| {
                if open.words()[tile] == 0 {
                    return 0;
                }
                let (x, y) = open.origin(tile);
                // Columns and rows from the stop cell to the tile's nearest cell.
                let dx = x.saturating_sub(sx).max(sx.saturating_sub(x + 7));
                let dy = y.saturating_sub(sy).max(sy.saturating_sub(y + 7));
                estimate_ticks(dx, dy, (lateral_ticks as u64, diagonal_ticks as u64)) as usize
            })
            .collect();
        (prune.limit, lowest)
    });
    let mut lists: Vec<Worklist> = (0..SLOTS / BATCH)
        .map(|_| Worklist::with_room(tile_count))
        .collect();
    let (goal_tile, goal_bit) = open.locate(goal.0, goal.1);
    let mut goal_joiners = Joiners::default();
    add::<SLOTS, BATCH, 1>(
        &mut tiles[goal_tile],
        0,
        [goal_bit],
        &mut goal_joiners,
        goal_tile,
    );
    lists[0].append(&mut goal_joiners);
    // The stop cell counts only if the wave can settle it at all.
    let stop = options
        .stop_at
        .filter(|&(x, y)| x < width && y < height)
        .map(|(x, y)| open.locate(x, y))
        .filter(|&(tile, bit)| open.words()[tile] & bit != 0);
    // The first tick of the groups a batch reaches, after the batch's first tick
    // (MERGED and PAIR reach one).
    let (near, far) = match LAYOUT {
        PAIR => (2, 2),
        MERGED => (lateral_ticks, lateral_ticks),
        _ => (lateral_ticks, diagonal_ticks),
    };
    let offsets: [isize; 9] = std::array::from_fn(|side| open.offset(side));
    let mut tick = 0usize;
    let mut last_tick = 0usize;
    let mut stop_tick = None;
    loop {
        // A cancelled call drops its field: looking once every 64 batches costs nothing.
        if tick % (64 * BATCH) == 0 && crate::cancel::requested() {
            break;
        }
        if tick + BATCH > FieldBuffer::NARROW_TICKS {
            // A wave this long (a GD of tens of thousands) needs `i32` ticks.
            field.widen();
        }
        let first_slot = tick % SLOTS;
        let group = first_slot / BATCH;
        let (near_first, far_first) = ((tick + near) % SLOTS, (tick + far) % SLOTS);
        let (near_group, far_group) = (near_first / BATCH, far_first / BATCH);
        // The batch's worklist and those its spreads go to, out of `lists` while in use.
        let current = std::mem::take(&mut lists[group]);
        let mut reach = Reach {
            near_group,
            near_list: std::mem::take(&mut lists[near_group]),
            near: Joiners::default(),
            far_group,
            far_list: if far_group == near_group {
                Worklist::default()
            } else {
                std::mem::take(&mut lists[far_group])
            },
            far: Joiners::default(),
        };
        let (mut settled_any, mut settled_late) = (0u64, 0u64);
        for &tile in &current.tiles[..current.len] {
            let tile = tile as usize;
            let state = &mut tiles[tile];
            let mut still_open = state.open;
            let mut arrived: [u64; BATCH] = std::array::from_fn(|k| {
                let bits =
                    std::mem::take(&mut state.slots[slot::<SLOTS, BATCH>(group, k)]) & still_open;
                still_open &= !bits;
                bits
            });
            if let Some((limit, lowest)) = &pruning {
                if tick + lowest[tile] > *limit {
                    // Past the bound: the candidates go unsettled (held cells, settled
                    // within it, still step).
                    arrived = [0; BATCH];
                    still_open = state.open;
                }
            }
            state.open = still_open;
            let held = if LAYOUT == PAIR {
                std::mem::take(&mut state.held[group])
            } else {
                0
            };
            let any = arrived.iter().fold(0, |any, &bits| any | bits);
            if any | held == 0 {
                // Its candidates settled earlier by other paths, or lie past the bound.
                continue;
            }
            if let Some((stop_tile, stop_bit)) = stop {
                if tile == stop_tile {
                    if let Some(offset) = arrived.iter().position(|&bits| bits & stop_bit != 0) {
                        stop_tick = Some(tick + offset);
                    }
                }
            }
            settled_any |= any;
            settled_late |= arrived[BATCH - 1];
            field.record(tile, arrived, tick);
            // PAIR steps the held cells and the first tick's diagonally; the others
            // step each tick's.
            let mut diagonal_sources = arrived;
            if LAYOUT == PAIR {
                diagonal_sources = std::array::from_fn(|k| if k == 0 { held } else { arrived[0] });
            }
            let diagonal = |bits: u64| {
                spread_tile_diagonal(match permits {
                    None => [bits; 4],
                    Some(planes) => planes.each_ref().map(|plane| bits & plane.words()[tile]),
                })
            };
            // What lands in the nearer group, tick by tick, and (SINGLE) in the farther.
            let (near_steps, far_steps): ([TileSpread; BATCH], [TileSpread; BATCH]) =
                if LAYOUT == SINGLE {
                    (
                        arrived.map(spread_tile_lateral),
                        diagonal_sources.map(diagonal),
                    )
                } else {
                    let steps = std::array::from_fn(|k| match permits {
                        None => spread_tile_step(arrived[k], diagonal_sources[k]),
                        Some(_) => {
                            let (lateral, diagonal) = (
                                spread_tile_lateral(arrived[k]),
                                diagonal(diagonal_sources[k]),
                            );
                            std::array::from_fn(|side| lateral[side] | diagonal[side])
                        }
                    });
                    (steps, [[0; 9]; BATCH])
                };
            let mut spread_side = |side: usize, offset: isize| {
                let target = tile.wrapping_add_signed(offset);
                let state = &mut tiles[target];
                spread_to::<SLOTS, BATCH, LAYOUT>(
                    state,
                    target,
                    side,
                    &near_steps,
                    &far_steps,
                    &mut reach,
                );
            };
            // The own tile and the four edge tiles without a test (a front crossing a
            // tile reaches about half of the edges, which no branch predicts); the
            // corner tiles only when a corner cell stepped out.
            for (side, &offset) in offsets[..5].iter().enumerate() {
                spread_side(side, offset);
            }
            // Only diagonal steps reach the corner tiles.
            let diagonal_any = diagonal_sources.iter().fold(0, |any, &bits| any | bits);
            if diagonal_any & TILE_CORNERS != 0 {
                for (side, &offset) in offsets[5..].iter().enumerate() {
                    spread_side(5 + side, offset);
                }
            }
            if LAYOUT == PAIR {
                // The second tick's cells wait for this tile's next batch to step
                // diagonally; the tile stays in that batch's worklist meanwhile.
                let late = arrived[BATCH - 1];
                let state = &mut tiles[tile];
                let before = state.group_holds::<BATCH>(near_group);
                state.held[near_group] |= late;
                reach.near.join(tile, before, late);
            }
            reach.near_list.append(&mut reach.near);
            if far_group != near_group {
                reach.far_list.append(&mut reach.far);
            }
        }
        let Reach {
            near_list,
            far_list,
            ..
        } = reach;
        lists[group] = Worklist { len: 0, ..current };
        lists[near_group] = near_list;
        if far_group != near_group {
            lists[far_group] = far_list;
        }
        if settled_any != 0 {
            last_tick = tick + usize::from(settled_late != 0) * (BATCH - 1);
        }
        if let Some(settled_at) = stop_tick {
            // The route needs nothing past the stop cell's tick.
            last_tick = settled_at;
            break;
        }
        if lists.iter().all(|list| list.len == 0) {
            // No candidate anywhere: every reachable cell has its GD.
            break;
        }
        tick += BATCH;
    }
    // The wave's own buffers go before the values are written.
    drop((tiles, lists));
    let unit = options.costs.lateral() / lateral_ticks as f64;
    DistanceField {
        width,
        height,
        values: field.into_values(&open, unit),
        steps: last_tick,
    }
}

/// Where a batch's spreads go: the nearer and the farther group of ticks it reaches,
/// each with its worklist and the tiles the visit at hand adds to it.
struct Reach {
    near_group: usize,
    near_list: Worklist,
    near: Joiners,
    far_group: usize,
    far_list: Worklist,
    far: Joiners,
}

/// Adds the spreads of a batch that land on side `side` of their tile to `state`, the
/// state of the tile `target` there: `near[k][side]` to the nearer group's tick `k`
/// and (SINGLE) `far[0][side]` to the farther group.
#[inline(always)]
fn spread_to<const SLOTS: usize, const BATCH: usize, const LAYOUT: u8>(
    state: &mut TileState<SLOTS>,
    target: usize,
    side: usize,
    near: &[TileSpread; BATCH],
    far: &[TileSpread; BATCH],
    reach: &mut Reach,
) {
    let bits: [u64; BATCH] = std::array::from_fn(|k| near[k][side]);
    let near_group = reach.near_group;
    add::<SLOTS, BATCH, BATCH>(state, near_group, bits, &mut reach.near, target);
    if LAYOUT == SINGLE {
        let far_group = reach.far_group;
        add::<SLOTS, BATCH, 1>(state, far_group, [far[0][side]], &mut reach.far, target);
    }
}

/// The four corner cells of a tile: only they step into the corner tiles.
const TILE_CORNERS: u64 = 1 | 1 << 7 | 1 << 56 | 1 << 63;

#[cfg(test)]
mod tests {
    use super::super::diffuse_goal_distance;
    use super::super::dijkstra::dijkstra;
    use super::*;
    use crate::costs::Costs;

    /// A serpentine corridor of `rows` rows of `width` cells with the goal at one end:
    /// the GD grows by about `width` per row.
    fn serpentine(width: usize, rows: usize) -> Lattice {
        let mut text = String::new();
        for row in 0..2 * rows - 1 {
            let line: String = if row % 2 == 0 {
                (0..width)
                    .map(|x| if row == 0 && x == 0 { 'G' } else { '.' })
                    .collect()
            } else {
                // A wall with the gap at the right end, then at the left one.
                let gap = if row % 4 == 1 { width - 1 } else { 0 };
                (0..width)
                    .map(|x| if x == gap { '.' } else { '#' })
                    .collect()
            };
            text.push_str(&line);
            text.push('\n');
        }
        Lattice::from_ascii(&text).unwrap()
    }

    /// A wave whose clock passes 2^16 widens its ticks midway and keeps every GD:
    /// equal to Dijkstra's, the farthest cell past 32,767 with costs 1 / 1.5.
    #[test]
    fn long_waves_widen_their_ticks() {
        let lattice = serpentine(300, 120);
        for corner_cutting in [true, false] {
            let options = DiffusionOptions {
                corner_cutting,
                ..Default::default()
            };
            let wave = diffuse_goal_distance(&lattice, &options).unwrap();
            let expected = dijkstra(&lattice, &options, lattice.goal().unwrap());
            let farthest = wave.values().iter().copied().fold(0.0, f64::max);
            assert!(farthest > 32_767.0, "the wave ends at {farthest}");
            assert!(wave.steps > FieldBuffer::NARROW_TICKS);
            assert_eq!(wave.values(), expected.values());
        }
    }

    /// A seeded lattice with blocked cells and a goal, without a random-number crate.
    fn scattered_lattice(width: usize, height: usize, seed: u64) -> Lattice {
        let mut state = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
        let mut text = String::new();
        for y in 0..height {
            for x in 0..width {
                // xorshift64
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                let cell = match (x, y) {
                    (1, 2) => 'G',
                    _ if state % 100 < 22 => '#',
                    _ if state % 100 < 26 => 'W',
                    _ => '.',
                };
                text.push(cell);
            }
            text.push('\n');
        }
        Lattice::from_ascii(&text).unwrap()
    }

    #[test]
    fn every_tick_layout_equals_dijkstra() {
        // Ratios of each wave layout: 2 / 3 in pairs of ticks, 1 / 1 merged, small and
        // large single-tick rings, and a diagonal step shorter than the lateral one.
        let ratios = [
            (1.0, 1.5),
            (1.0, 1.0),
            (1.0, 2.0),
            (1.0, 3.0),
            (0.75, 1.0),
            (1.0, 0.75),
            (1.5, 1.0),
            (1.0, 1.4),
        ];
        for (lateral_cost, diagonal_cost) in ratios {
            for (width, height, seed) in [(9, 7, 1), (64, 5, 2), (67, 19, 3), (130, 33, 4)] {
                let lattice = scattered_lattice(width, height, seed);
                for corner_cutting in [true, false] {
                    let options = DiffusionOptions {
                        costs: Costs::new(lateral_cost, diagonal_cost).unwrap(),
                        corner_cutting,
                        ..Default::default()
                    };
                    let wave = diffuse_goal_distance(&lattice, &options).unwrap();
                    let reference = dijkstra(&lattice, &options, lattice.goal().unwrap());
                    for (index, (&got, &want)) in
                        wave.values().iter().zip(reference.values()).enumerate()
                    {
                        let same = got == want || (got - want).abs() <= 1e-9 * want.max(1.0);
                        assert!(
                            same,
                            "{lateral_cost}/{diagonal_cost} {width}x{height} cut {corner_cutting} \
                             cell {index}: {got} != {want}"
                        );
                    }
                }
            }
        }
    }
}
