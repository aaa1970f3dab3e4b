//! The goal distance kept in the exact wave's integer ticks (docs/model.md §4), and its
//! repair when cells turn blocked or traversable: a raise wave makes unknown the cells
//! whose distance came only through the changed cells, then a lower wave settles them
//! again from the boundary of the unknown region, tick after tick. The ticks are those
//! the full wave gives, so the values (`tick × unit`) equal its field to the bit.
//!
//! Each cell keeps a byte of the moves it allows (one bit per direction, the corner
//! rule applied), so the waves read a cell's neighbours without looking at the
//! lattice. A repair that would make unknown more than [`WHOLE_FROM`] of the cells
//! runs the full wave instead, which is then the cheaper.

use super::queue::TickQueue;
use crate::bits::BitPlane;
use crate::diffusion::{diffuse_goal_distance, DiffusionOptions, DistanceField};
use crate::direction::Direction;
use crate::error::Error;
use crate::lattice::{Lattice, Point};
use crate::moves::{moves, neighbours};

/// A cell without a goal distance.
const NONE: u32 = u32::MAX;

/// Raises beyond this share of the cells (1 / `WHOLE_FROM`) stop for the full wave:
/// a repaired cell costs about as much as 8 of the wave's.
const WHOLE_FROM: usize = 8;

/// The goal distance of every cell in ticks, with the count of cells at each tick
/// (the largest tick is the wave's step count).
#[derive(Clone)]
pub(crate) struct TickField {
    width: usize,
    height: usize,
    ticks: Vec<u32>,
    /// The same as values (`tick × unit`), with the step count: the field plans read.
    field: DistanceField,
    /// Cells at each tick.
    counts: Vec<u32>,
    /// Per cell, the moves it allows: bit `k` for `Direction::RING[k]`.
    allowed: Vec<u8>,
    /// Per direction, the index offset of the neighbour and the ticks of the move.
    offsets: [isize; 8],
    step_ticks: [u32; 8],
    /// Ticks of a lateral and of a diagonal move.
    steps: (u64, u64),
    options: DiffusionOptions,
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
    /// The full wave ran instead.
    pub(crate) whole: bool,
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
        let (width, height) = (lattice.width(), lattice.height());
        let offsets = Direction::RING.map(|dir| {
            let (dx, dy) = dir.offset();
            dx + dy * width as isize
        });
        let step_ticks = Direction::RING.map(|dir| {
            if dir.is_diagonal() {
                steps.1 as u32
            } else {
                steps.0 as u32
            }
        });
        let traversable = lattice.traversable();
        let mut made = TickField {
            width,
            height,
            ticks: Vec::new(),
            field: diffuse_goal_distance(lattice, options)?,
            counts: Vec::new(),
            allowed: vec![0; width * height],
            offsets,
            step_ticks,
            steps,
            options: *options,
            marks: vec![0; (width * height).div_ceil(64)],
        };
        for cell in 0..width * height {
            made.allowed[cell] = made.allowed_moves(&traversable, cell);
        }
        made.take_ticks();
        Ok(made)
    }

    /// The ticks and values of `lattice` from the full wave.
    fn rediffuse(&mut self, lattice: &Lattice) -> Result<(), Error> {
        self.field = diffuse_goal_distance(lattice, &self.options)?;
        self.take_ticks();
        Ok(())
    }

    /// The ticks and counts of the field's values.
    fn take_ticks(&mut self) {
        let unit = self.unit();
        let field = &self.field;
        self.ticks = field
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
        self.counts.clear();
        for &tick in &self.ticks {
            count(&mut self.counts, tick, 1);
        }
        debug_assert_eq!(self.highest_tick(), self.field.steps);
    }

    /// Cost of one tick, as the wave computes it.
    fn unit(&self) -> f64 {
        self.options.costs.lateral() / self.steps.0 as f64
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
            + self.allowed.capacity()
            + self.marks.capacity() * 8
    }

    /// Repairs the field after the cells `blocked` turned blocked and `opened` turned
    /// traversable in `lattice`, whose traversable cells are `traversable`.
    ///
    /// # Errors
    /// Those of the full wave, when it runs instead (none in practice: the lattice has
    /// its goal).
    pub(crate) fn repair(
        &mut self,
        (lattice, traversable): (&Lattice, &BitPlane),
        blocked: &[usize],
        opened: &[usize],
    ) -> Result<FieldRepair, Error> {
        for &cell in blocked.iter().chain(opened) {
            for (around, ()) in neighbours((self.width, self.height), cell)
                .with(|_| ())
                .chain([(cell, ())])
            {
                self.allowed[around] = self.allowed_moves(traversable, around);
            }
        }
        let goal = lattice
            .goal()
            .map_or(usize::MAX, |(x, y)| y * self.width + x);
        let Some(unknown) = self.raise(goal, blocked) else {
            self.rediffuse(lattice)?;
            return Ok(FieldRepair {
                whole: true,
                ..FieldRepair::default()
            });
        };
        for &cell in &unknown {
            self.set_tick(cell, NONE);
        }
        let lowered = self.lower(traversable, &unknown, opened);
        for &cell in unknown.iter().chain(&lowered) {
            self.marks[cell / 64] = 0;
        }
        self.field.steps = self.highest_tick();
        Ok(FieldRepair {
            raised: unknown.len(),
            lowered: lowered.len(),
            whole: false,
        })
    }

    /// The moves from `cell` to traversable cells, as bits in ring order (none from a
    /// blocked cell).
    fn allowed_moves(&self, traversable: &BitPlane, cell: usize) -> u8 {
        let (x, y) = (cell % self.width, cell / self.width);
        if !traversable.get(x, y) {
            return 0;
        }
        moves(traversable, cell, self.options.corner_cutting)
            .with(|dir| dir as u8)
            .fold(0, |bits, (_, k)| bits | 1 << k)
    }

    /// The raise wave, in tick order: a cell whose every parent (a neighbour it is
    /// reached from at exactly its tick, by a move still allowed) is unknown or blocked
    /// becomes unknown, and its children (reached from it at theirs) are checked next.
    /// Parents have lower ticks, so each is decided before its children are. A child
    /// whose move from it is gone lies next to a changed cell, checked from the start.
    /// Returns the unknown cells, marked; `None`, marks cleared, past [`WHOLE_FROM`].
    fn raise(&mut self, goal: usize, blocked: &[usize]) -> Option<Vec<usize>> {
        let mut unknown = Vec::new();
        let mut seeds = Vec::new();
        for &cell in blocked {
            if self.ticks[cell] != NONE && !self.marked(cell) {
                self.mark(cell);
                unknown.push(cell);
            }
            // Its neighbours may have come through it, or (corners not cut) moved
            // diagonally past it.
            for (neighbour, ()) in neighbours((self.width, self.height), cell).with(|_| ()) {
                let tick = self.ticks[neighbour];
                if tick != NONE {
                    seeds.push((tick, neighbour));
                }
            }
        }
        let limit = (self.width * self.height / WHOLE_FROM).max(64);
        let mut queue = TickQueue::new(seeds);
        while let Some((tick, cell)) = queue.pop() {
            if cell == goal || self.marked(cell) || self.has_parent(cell, tick) {
                continue;
            }
            self.mark(cell);
            unknown.push(cell);
            if unknown.len() > limit {
                for &cell in &unknown {
                    self.marks[cell / 64] = 0;
                }
                return None;
            }
            let mut bits = self.allowed[cell];
            while bits != 0 {
                let k = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                let neighbour = cell.wrapping_add_signed(self.offsets[k]);
                let later = tick + self.step_ticks[k];
                if self.ticks[neighbour] == later && !self.marked(neighbour) {
                    queue.push(later, neighbour);
                }
            }
        }
        Some(unknown)
    }

    /// Whether `cell`, at `tick`, has a known, unmarked neighbour it is reached from at
    /// that tick by a move the lattice allows.
    #[inline]
    fn has_parent(&self, cell: usize, tick: u32) -> bool {
        let mut bits = self.allowed[cell];
        while bits != 0 {
            let k = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let neighbour = cell.wrapping_add_signed(self.offsets[k]);
            let there = self.ticks[neighbour];
            if there != NONE && there + self.step_ticks[k] == tick && !self.marked(neighbour) {
                return true;
            }
        }
        false
    }

    /// The lowest tick `cell` is reached at from its known neighbours.
    #[inline]
    fn best_from_neighbours(&self, cell: usize) -> u32 {
        let mut best = NONE;
        let mut bits = self.allowed[cell];
        while bits != 0 {
            let k = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let there = self.ticks[cell.wrapping_add_signed(self.offsets[k])];
            if there != NONE {
                best = best.min(there + self.step_ticks[k]);
            }
        }
        best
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
            let best = self.best_from_neighbours(cell);
            if best != NONE {
                seeds.push((best, cell));
            }
        }
        if !self.options.corner_cutting {
            // A cell turned traversable opens the diagonal moves past it: its known
            // neighbours spread again.
            for &cell in opened {
                for (neighbour, ()) in neighbours((self.width, self.height), cell).with(|_| ()) {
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
            let mut bits = self.allowed[cell];
            while bits != 0 {
                let k = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                let neighbour = cell.wrapping_add_signed(self.offsets[k]);
                let candidate = tick + self.step_ticks[k];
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

    #[inline]
    fn marked(&self, cell: usize) -> bool {
        self.marks[cell / 64] >> (cell % 64) & 1 == 1
    }

    #[inline]
    fn mark(&mut self, cell: usize) {
        self.marks[cell / 64] |= 1 << (cell % 64);
    }

    /// Gives `cell` the tick `tick` (or none), keeping the counts and the values.
    #[inline]
    fn set_tick(&mut self, cell: usize, tick: u32) {
        let old = std::mem::replace(&mut self.ticks[cell], tick);
        count(&mut self.counts, old, -1);
        count(&mut self.counts, tick, 1);
        let unit = self.unit();
        self.field.values_mut()[cell] = if tick == NONE {
            f64::INFINITY
        } else {
            f64::from(tick) * unit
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
