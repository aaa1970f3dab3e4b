//! The goal distance kept in the exact wave's integer ticks (docs/model.md §4), and its
//! repair when cells turn blocked or traversable: a raise wave makes unknown the cells
//! whose distance came only through the changed cells, then a lower wave settles them
//! again from the boundary of the unknown region, tick after tick. The ticks are those
//! the full wave gives, so the values (`tick × unit`) equal its field to the bit.

use super::queue::TickQueue;
use crate::bits::BitPlane;
use crate::diffusion::{diffuse_goal_distance, DiffusionOptions, DistanceField};
use crate::direction::Direction;
use crate::error::Error;
use crate::lattice::{Lattice, Point};
use crate::moves::{moves, neighbours};

/// A cell without a goal distance.
const NONE: u32 = u32::MAX;

/// The goal distance of every cell in ticks, with the count of cells at each tick
/// (the largest tick is the wave's step count).
pub(crate) struct TickField {
    width: usize,
    height: usize,
    ticks: Vec<u32>,
    /// The same as values (`tick × unit`), with the step count: the field plans read.
    field: DistanceField,
    /// Cells at each tick.
    counts: Vec<u32>,
    /// Ticks of a lateral and of a diagonal move.
    steps: (u32, u32),
    /// Cost of one tick.
    unit: f64,
    corner_cutting: bool,
    /// Cells marked during a repair (the raise's unknown cells, then the lowered
    /// ones), cleared before it returns.
    marks: Vec<u64>,
}

/// What a repair did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct FieldRepair {
    /// Cells whose distance became unknown.
    pub(crate) raised: usize,
    /// Known cells given a lower distance.
    pub(crate) lowered: usize,
}

impl TickField {
    /// Whether a lattice of `cells` cells keeps its ticks below [`NONE`] with steps
    /// of `steps` ticks: no path is longer than every cell once.
    pub(crate) fn fits(cells: usize, steps: (u64, u64)) -> bool {
        let longest = steps.0.max(steps.1);
        (cells as u64)
            .checked_mul(longest)
            .is_some_and(|ticks| ticks < u64::from(NONE) / 2)
    }

    /// The field of `lattice` (its goal, no start) from the full wave, with steps of
    /// `steps` ticks.
    ///
    /// # Errors
    /// Those of [`diffuse_goal_distance`].
    pub(crate) fn diffuse(
        lattice: &Lattice,
        options: &DiffusionOptions,
        steps: (u64, u64),
    ) -> Result<TickField, Error> {
        let field = diffuse_goal_distance(lattice, options)?;
        let unit = options.costs.lateral() / steps.0 as f64;
        let ticks: Vec<u32> = field
            .values()
            .iter()
            .map(|&value| {
                if value.is_finite() {
                    (value / unit).round() as u32
                } else {
                    NONE
                }
            })
            .collect();
        let mut counts = Vec::new();
        for &tick in &ticks {
            count(&mut counts, tick, 1);
        }
        let made = TickField {
            width: lattice.width(),
            height: lattice.height(),
            ticks,
            field,
            counts,
            steps: (steps.0 as u32, steps.1 as u32),
            unit,
            corner_cutting: options.corner_cutting,
            marks: vec![0; (lattice.width() * lattice.height()).div_ceil(64)],
        };
        debug_assert_eq!(made.highest_tick(), made.field.steps);
        Ok(made)
    }

    /// The field as the full wave returns it: `tick × unit`, infinite without a tick,
    /// and the wave's step count (its last tick).
    pub(crate) fn field(&self) -> &DistanceField {
        &self.field
    }

    /// Whether `point` has a goal distance.
    pub(crate) fn reaches(&self, (x, y): Point) -> bool {
        self.ticks[y * self.width + x] != NONE
    }

    /// Bytes held.
    pub(crate) fn bytes(&self) -> usize {
        self.ticks.capacity() * 4
            + self.field.values().len() * 8
            + self.counts.capacity() * 4
            + self.marks.capacity() * 8
    }

    /// Repairs the field after the cells `blocked` turned blocked and `opened` turned
    /// traversable in the lattice whose traversable cells are now `traversable`.
    pub(crate) fn repair(
        &mut self,
        traversable: &BitPlane,
        goal: Point,
        blocked: &[usize],
        opened: &[usize],
    ) -> FieldRepair {
        let goal = goal.1 * self.width + goal.0;
        let unknown = self.raise(traversable, goal, blocked);
        for &cell in &unknown {
            self.set_tick(cell, NONE);
        }
        let lowered = self.lower(traversable, &unknown, opened);
        for &cell in unknown.iter().chain(&lowered) {
            self.marks[cell / 64] = 0;
        }
        self.field.steps = self.highest_tick();
        FieldRepair {
            raised: unknown.len(),
            lowered: lowered.len(),
        }
    }

    /// The raise wave, in tick order: a cell whose every parent (a neighbour it is
    /// reached from at exactly its tick, by a move still allowed) is unknown or blocked
    /// becomes unknown, and its children are checked next. Parents have lower ticks,
    /// so each is decided before its children are. Returns the unknown cells, marked.
    fn raise(&mut self, traversable: &BitPlane, goal: usize, blocked: &[usize]) -> Vec<usize> {
        let mut unknown = Vec::new();
        let mut seeds = Vec::new();
        for &cell in blocked {
            if self.ticks[cell] != NONE && !self.marked(cell) {
                self.mark(cell);
                unknown.push(cell);
            }
            // Its neighbours may have come through it, or (corners not cut) moved
            // diagonally past it.
            for (neighbour, _) in self.neighbours(cell) {
                let tick = self.ticks[neighbour];
                if tick != NONE {
                    seeds.push((tick, neighbour));
                }
            }
        }
        let mut queue = TickQueue::new(seeds);
        while let Some((tick, cell)) = queue.pop() {
            if cell == goal || self.marked(cell) || self.has_parent(traversable, cell, tick) {
                continue;
            }
            self.mark(cell);
            unknown.push(cell);
            for (neighbour, step) in self.neighbours(cell) {
                if self.ticks[neighbour] == tick + step && !self.marked(neighbour) {
                    queue.push(tick + step, neighbour);
                }
            }
        }
        unknown
    }

    /// Whether `cell`, at `tick`, has a known, unmarked neighbour it is reached from at
    /// that tick by a move the lattice allows.
    fn has_parent(&self, traversable: &BitPlane, cell: usize, tick: u32) -> bool {
        self.moves(traversable, cell).any(|(neighbour, step)| {
            let there = self.ticks[neighbour];
            there != NONE && there + step == tick && !self.marked(neighbour)
        })
    }

    /// The lower wave: each unknown or newly traversable cell takes its best known
    /// neighbour's tick plus the move, then the cells settle in tick order, lowering
    /// every neighbour they reach sooner (Dijkstra's rule, from the boundary of the
    /// unknown region). Returns the known cells given a lower tick, marked.
    fn lower(&mut self, traversable: &BitPlane, unknown: &[usize], opened: &[usize]) -> Vec<usize> {
        let mut seeds: Vec<(u32, usize)> = Vec::new();
        for &cell in unknown.iter().chain(opened) {
            let (x, y) = (cell % self.width, cell / self.width);
            if !traversable.get(x, y) {
                continue;
            }
            let best = self
                .moves(traversable, cell)
                .filter(|&(neighbour, _)| self.ticks[neighbour] != NONE)
                .map(|(neighbour, step)| self.ticks[neighbour] + step)
                .min();
            if let Some(best) = best {
                seeds.push((best, cell));
            }
        }
        if !self.corner_cutting {
            // A cell turned traversable opens the diagonal moves past it: its known
            // neighbours spread again.
            for &cell in opened {
                for (neighbour, _) in self.neighbours(cell) {
                    let tick = self.ticks[neighbour];
                    if tick != NONE {
                        seeds.push((tick, neighbour));
                    }
                }
            }
        }
        let mut lowered = Vec::new();
        for &(tick, cell) in &seeds {
            if tick < self.ticks[cell] {
                self.set_tick(cell, tick);
            }
        }
        let mut queue = TickQueue::new(seeds);
        while let Some((tick, cell)) = queue.pop() {
            if self.ticks[cell] != tick {
                continue;
            }
            for (neighbour, step) in self.moves(traversable, cell) {
                let candidate = tick + step;
                if candidate < self.ticks[neighbour] {
                    if self.ticks[neighbour] != NONE && !self.marked(neighbour) {
                        self.mark(neighbour);
                        lowered.push(neighbour);
                    }
                    self.set_tick(neighbour, candidate);
                    queue.push(candidate, neighbour);
                }
            }
        }
        lowered
    }

    /// The neighbours of `cell` inside the lattice, with the ticks of the move there.
    #[inline]
    fn neighbours(&self, cell: usize) -> impl Iterator<Item = (usize, u32)> {
        let steps = self.steps;
        neighbours((self.width, self.height), cell).with(move |dir| ticks_of(steps, dir))
    }

    /// The moves from `cell` the lattice allows, with their ticks.
    #[inline]
    fn moves(&self, traversable: &BitPlane, cell: usize) -> impl Iterator<Item = (usize, u32)> {
        let steps = self.steps;
        moves(traversable, cell, self.corner_cutting).with(move |dir| ticks_of(steps, dir))
    }

    #[inline]
    fn marked(&self, cell: usize) -> bool {
        self.marks[cell / 64] >> (cell % 64) & 1 == 1
    }

    #[inline]
    fn mark(&mut self, cell: usize) {
        self.marks[cell / 64] |= 1 << (cell % 64);
    }

    /// Gives `cell` the tick `tick` (or none), keeping the counts.
    #[inline]
    fn set_tick(&mut self, cell: usize, tick: u32) {
        let old = std::mem::replace(&mut self.ticks[cell], tick);
        count(&mut self.counts, old, -1);
        count(&mut self.counts, tick, 1);
        self.field.values_mut()[cell] = if tick == NONE {
            f64::INFINITY
        } else {
            f64::from(tick) * self.unit
        };
    }

    /// The largest tick with a cell.
    fn highest_tick(&self) -> usize {
        self.counts
            .iter()
            .rposition(|&cells| cells > 0)
            .unwrap_or(0)
    }
}

/// Adds `change` to the count of cells at `tick` (none for [`NONE`]).
#[inline]
fn count(counts: &mut Vec<u32>, tick: u32, change: i32) {
    if tick == NONE {
        return;
    }
    let tick = tick as usize;
    if tick >= counts.len() {
        counts.resize(tick + 1, 0);
    }
    counts[tick] = counts[tick].wrapping_add_signed(change);
}

/// The ticks of a move in `dir` with steps of `(lateral, diagonal)` ticks.
#[inline]
fn ticks_of((lateral, diagonal): (u32, u32), dir: Direction) -> u32 {
    if dir.is_diagonal() {
        diagonal
    } else {
        lateral
    }
}
