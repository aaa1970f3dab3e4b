//! The lattice of phases 1 and 2 kept up to date as map cells and pins change: each
//! group of nearby changes is repaired in a window (phase 1 within `inflate` cells,
//! phase 2 in a region grown until its frame holds), and the cells whose
//! traversability flipped are reported for the goal distance.

use super::enlarge::{enlarge_part, map_part};
use super::shade::repair_shading;
use super::steps::StepCounts;
use super::window::{
    copy_area, cut_lattice, planes, planes_mut, read_bits, write_bits, Pins, Snapshot, Window,
};
use crate::bits::BitPlane;
use crate::error::{Endpoint, Error};
use crate::grid::Grid;
use crate::lattice::{check_cells, Lattice, Point};
use crate::options::PlanOptions;
use crate::variant::{Stage, Variant};
use std::time::Instant;

/// Groups of changes further apart than this many cells beyond twice the enlargement
/// are repaired apart.
const GAP: usize = 3;

/// More groups than this, or windows covering more than a quarter of the lattice, and
/// phases 1 and 2 run on the whole lattice instead.
const MAX_GROUPS: usize = 1024;

/// The lattice after phases 1 and 2 for the current map and pins, with what its steps
/// did.
#[derive(Clone)]
pub(crate) struct DynamicLattice {
    variant: Variant,
    /// Enlargement steps that can change a cell: `inflate`, at most the lattice's
    /// width plus height (no front travels further).
    steps: usize,
    width: usize,
    height: usize,
    grid: Vec<u8>,
    lattice: Lattice,
    /// The codes of `lattice` (docs/model.md §1), kept with it: results copy them.
    codes: Vec<u8>,
    traversable: BitPlane,
    enlarged_at: StepCounts,
    shaded_at: StepCounts,
    /// Windows covering more cells than this make phases 1 and 2 run on the whole
    /// lattice.
    whole_from: usize,
}

/// What a change did to the lattice.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct LatticeRepair {
    /// Cells turned blocked.
    pub(crate) blocked: Vec<usize>,
    /// Cells turned traversable.
    pub(crate) opened: Vec<usize>,
    /// Cells phase 1 recomputed, and its seconds.
    pub(crate) enlarge: (usize, f64),
    /// Cells phase 2 recomputed, and its seconds.
    pub(crate) shade: (usize, f64),
    /// Phases 1 and 2 ran on the whole lattice.
    pub(crate) whole: bool,
}

impl DynamicLattice {
    /// The lattice of the map `grid` (`width` × `height` row-major cells 0/1/2) with
    /// `pins` after the phases 1 and 2 of `variant` with `inflate` steps.
    ///
    /// # Errors
    /// Those of a map's cells ([`Error::EmptyMap`], [`Error::ShapeMismatch`],
    /// [`Error::BadCellValue`]).
    pub(crate) fn new(
        (width, height, grid): (usize, usize, Vec<u8>),
        variant: Variant,
        inflate: usize,
        pins: Pins,
    ) -> Result<DynamicLattice, Error> {
        check_cells(width, height, &grid, 2)?;
        let mut made = DynamicLattice {
            variant,
            steps: inflate.min(width.saturating_add(height)),
            width,
            height,
            grid,
            lattice: Lattice::new(width, height),
            codes: Vec::new(),
            traversable: BitPlane::new(width, height),
            enlarged_at: StepCounts::default(),
            shaded_at: StepCounts::default(),
            whole_from: width.saturating_mul(height) / 4,
        };
        pins.write(&mut made.lattice);
        made.rebuild();
        Ok(made)
    }

    /// The lattice of `grid` towards `goal` (pinned, no start) with the variant and
    /// enlargement of `options`.
    ///
    /// # Errors
    /// [`Error::Parameter`] for a bad option, and those of [`Grid::check_endpoint`] for
    /// the goal.
    pub(crate) fn towards(
        grid: &Grid<'_>,
        goal: Point,
        options: &PlanOptions,
    ) -> Result<DynamicLattice, Error> {
        options.costs()?;
        grid.check_endpoint(Endpoint::Goal, goal)?;
        let map = (grid.width(), grid.height(), grid.cells().to_vec());
        let pins = Pins {
            start: None,
            goal: Some(goal),
        };
        DynamicLattice::new(map, options.variant, options.inflate, pins)
    }

    /// The lattice after phases 1 and 2.
    pub(crate) fn lattice(&self) -> &Lattice {
        &self.lattice
    }

    /// `visit` of the lattice with `start` as its start.
    pub(crate) fn with_start<R>(&mut self, start: Point, visit: impl FnOnce(&Lattice) -> R) -> R {
        let pins = Pins::of(&self.lattice);
        self.lattice.set_start(start);
        let result = visit(&self.lattice);
        pins.write(&mut self.lattice);
        result
    }

    /// The codes of the lattice, row-major (docs/model.md §1).
    pub(crate) fn codes(&self) -> &[u8] {
        &self.codes
    }

    /// Its traversable cells.
    pub(crate) fn traversable(&self) -> &BitPlane {
        &self.traversable
    }

    /// The map, row-major.
    pub(crate) fn grid(&self) -> &[u8] {
        &self.grid
    }

    /// Columns and rows.
    pub(crate) fn shape(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// The lattice after phase 1 only, with the same pins.
    pub(crate) fn enlarged(&self) -> Lattice {
        let mut lattice = self.lattice.clone();
        lattice.shaded = BitPlane::new(self.width, self.height);
        lattice
    }

    /// Steps that changed a cell and cells changed, of phase 1 and of phase 2.
    pub(crate) fn counts(&self) -> [(usize, usize); 2] {
        [&self.enlarged_at, &self.shaded_at].map(|counts| (counts.steps(), counts.cells()))
    }

    /// Bytes held.
    pub(crate) fn bytes(&self) -> usize {
        let plane = self.traversable.words().len() * 8;
        self.grid.capacity() + self.codes.capacity() + 6 * plane
    }

    /// Test support: every change repaired in its windows, however large.
    #[cfg(test)]
    pub(crate) fn repair_everything_locally(&mut self) {
        self.whole_from = usize::MAX;
    }

    /// Phases 1 and 2 on the whole lattice: the variant's one pipeline, counting the
    /// cells each step changed.
    fn rebuild(&mut self) {
        let pins = Pins::of(&self.lattice);
        let whole = Window::whole(self.width, self.height);
        // `preprocess_observed` merges the walls itself.
        let mut lattice = map_part(&self.grid, self.width, whole, pins, false);
        let (mut enlarged, mut shaded) = (Vec::new(), Vec::new());
        let mut seen = [0usize; 2];
        self.variant
            .preprocess_observed(&mut lattice, self.steps, |stage, lattice| match stage {
                Stage::Enlarge(_) => {
                    let now =
                        lattice.virtual_wall.count_ones() + lattice.virtual_obstacle.count_ones();
                    enlarged.push(now - seen[0]);
                    seen[0] = now;
                }
                Stage::Shade(_) => {
                    let now = lattice.shaded.count_ones();
                    shaded.push(now - seen[1]);
                    seen[1] = now;
                }
                Stage::Map | Stage::Enlarged => {}
            });
        self.traversable = lattice.traversable();
        self.codes = lattice.codes();
        self.lattice = lattice;
        self.enlarged_at = StepCounts::of(&enlarged);
        self.shaded_at = StepCounts::of(&shaded);
    }

    /// Sets the map cells `changes` (row-major index, value 0/1/2, the last of a cell
    /// winning) and the pins to `pins`, repairing phases 1 and 2.
    pub(crate) fn apply(&mut self, changes: &[(usize, u8)], pins: Pins) -> LatticeRepair {
        let changes = effective(&self.grid, changes);
        let old_pins = Pins::of(&self.lattice);
        let mut windows: Vec<Window> = changes
            .iter()
            .map(|&(index, _)| Window::cell((index % self.width, index / self.width)))
            .collect();
        let moved: Vec<Point> = old_pins.moved(pins).collect();
        if let Some(&first) = moved.first() {
            windows.push(moved.iter().fold(Window::cell(first), |all, &cell| {
                all.union(Window::cell(cell))
            }));
        }
        if windows.is_empty() {
            return LatticeRepair::default();
        }
        let groups = group(windows, 2 * self.steps + GAP);
        let bounds = Window::whole(self.width, self.height);
        let covered: usize = groups
            .iter()
            .map(|group| group.grow(2 * self.steps + 1, bounds).area())
            .sum();
        if groups.len() > MAX_GROUPS || covered > self.whole_from {
            return self.apply_whole(&changes, pins);
        }
        let mut repair = LatticeRepair::default();
        let mut touched = Vec::with_capacity(groups.len());
        for group in groups {
            let inside: Vec<(usize, u8)> = changes
                .iter()
                .copied()
                .filter(|&(index, _)| group.holds((index % self.width, index / self.width)))
                .collect();
            // The pins move with the group holding their cells (all of them, grouped
            // together above).
            let group_pins = if moved.first().is_some_and(|&cell| group.holds(cell)) {
                pins
            } else {
                Pins::of(&self.lattice)
            };
            touched.push(self.repair_group(group, &inside, group_pins, &mut repair));
        }
        self.flips(&touched, &mut repair);
        repair
    }

    /// [`DynamicLattice::apply`] on the whole lattice.
    fn apply_whole(&mut self, changes: &[(usize, u8)], pins: Pins) -> LatticeRepair {
        let clock = Instant::now();
        for &(index, value) in changes {
            self.grid[index] = value;
        }
        pins.write(&mut self.lattice);
        self.rebuild_keeping_traversable();
        let mut repair = LatticeRepair {
            whole: true,
            enlarge: (self.width * self.height, clock.elapsed().as_secs_f64()),
            ..LatticeRepair::default()
        };
        self.flips(&[Window::whole(self.width, self.height)], &mut repair);
        repair
    }

    /// [`DynamicLattice::rebuild`], leaving the traversable cells as they were (for
    /// [`DynamicLattice::flips`] to compare with).
    fn rebuild_keeping_traversable(&mut self) {
        let traversable = std::mem::replace(&mut self.traversable, BitPlane::new(0, 0));
        self.rebuild();
        self.traversable = traversable;
    }

    /// Repairs the group of changes inside `group` (`changes`, and the pins set to
    /// `pins`); returns the window whose cells may have changed.
    fn repair_group(
        &mut self,
        group: Window,
        changes: &[(usize, u8)],
        pins: Pins,
        repair: &mut LatticeRepair,
    ) -> Window {
        let clock = Instant::now();
        let bounds = Window::whole(self.width, self.height);
        let inner = group.grow(self.steps, bounds);
        let sub = inner.grow(self.steps, bounds);
        let old_pins = Pins::of(&self.lattice);
        let phase = (self.variant.merges_walls(), self.steps);
        let old = enlarge_part(&self.grid, self.width, (sub, inner), old_pins, phase);
        for &(index, value) in changes {
            self.grid[index] = value;
        }
        let new = enlarge_part(&self.grid, self.width, (sub, inner), pins, phase);
        self.enlarged_at.replace(&old.counts, &new.counts);
        let local = inner.within(&sub);
        let before = Snapshot {
            area: inner,
            lattice: cut_lattice(&old.part, local),
        };
        for (source, target) in planes(&new.part)
            .into_iter()
            .zip(planes_mut(&mut self.lattice))
            .take(4)
        {
            copy_area(source, local, target, (inner.x0, inner.y0));
        }
        pins.write(&mut self.lattice);
        repair.enlarge.0 += sub.area();
        repair.enlarge.1 += clock.elapsed().as_secs_f64();
        let changed = differing(&old.part, &new.part, local)
            .map(|window| Window {
                x0: window.x0 + sub.x0,
                y0: window.y0 + sub.y0,
                x1: window.x1 + sub.x0,
                y1: window.y1 + sub.y0,
            })
            .into_iter()
            .chain(old_pins.moved(pins).map(Window::cell))
            .reduce(Window::union);
        let Some(changed) = changed.filter(|_| self.variant.shades()) else {
            return inner;
        };
        let clock = Instant::now();
        let region = repair_shading(
            &mut self.lattice,
            changed,
            (&before, old_pins),
            &mut self.shaded_at,
        );
        repair.shade.0 += region.area();
        repair.shade.1 += clock.elapsed().as_secs_f64();
        inner.union(region)
    }

    /// Records in `repair` the cells of `windows` whose traversability changed, and
    /// keeps the traversable plane and the codes.
    fn flips(&mut self, windows: &[Window], repair: &mut LatticeRepair) {
        let words_per_row = self.traversable.words_per_row();
        for window in windows {
            if !repair.whole {
                for y in window.y0..window.y1 {
                    for x in window.x0..window.x1 {
                        self.codes[y * self.width + x] = self.lattice.state(x, y).code();
                    }
                }
            }
            for y in window.y0..window.y1 {
                let start = y * words_per_row;
                for column in (window.x0..window.x1).step_by(64) {
                    let count = (window.x1 - column).min(64);
                    let blocked = planes(&self.lattice).iter().fold(0, |all, plane| {
                        all | read_bits(&plane.words()[start..start + words_per_row], column, count)
                    });
                    let row = &mut self.traversable.words_mut()[start..start + words_per_row];
                    let was = read_bits(row, column, count);
                    let now = !blocked & low_bits(count);
                    write_bits(row, column, count, now);
                    let mut flipped = was ^ now;
                    while flipped != 0 {
                        let bit = flipped.trailing_zeros() as usize;
                        let cell = y * self.width + column + bit;
                        if now >> bit & 1 == 1 {
                            repair.opened.push(cell);
                        } else {
                            repair.blocked.push(cell);
                        }
                        flipped &= flipped - 1;
                    }
                }
            }
        }
    }
}

/// The `count` low bits set.
fn low_bits(count: usize) -> u64 {
    if count >= 64 {
        !0
    } else {
        (1 << count) - 1
    }
}

/// The changes that set a cell to another value than it holds, the last of each cell.
fn effective(grid: &[u8], changes: &[(usize, u8)]) -> Vec<(usize, u8)> {
    let mut last: Vec<(usize, usize, u8)> = changes
        .iter()
        .enumerate()
        .map(|(order, &(index, value))| (index, order, value))
        .collect();
    // The last change of each cell first, then one per cell.
    last.sort_unstable_by(|a, b| a.0.cmp(&b.0).then(b.1.cmp(&a.1)));
    last.dedup_by_key(|change| change.0);
    last.into_iter()
        .filter(|&(index, _, value)| grid[index] != value)
        .map(|(index, _, value)| (index, value))
        .collect()
}

/// The windows merged into groups: two windows closer than `gap` cells end in one
/// group. Cells are first gathered into blocks of `gap` cells, then the blocks'
/// windows are merged until no two are that close.
fn group(windows: Vec<Window>, gap: usize) -> Vec<Window> {
    let size = gap.max(1);
    let mut blocks: std::collections::HashMap<(usize, usize), Window> =
        std::collections::HashMap::new();
    for window in windows {
        blocks
            .entry((window.x0 / size, window.y0 / size))
            .and_modify(|block| *block = block.union(window))
            .or_insert(window);
    }
    let mut groups: Vec<Window> = blocks.into_values().collect();
    groups.sort_unstable_by_key(|window| (window.y0, window.x0));
    let unbounded = Window::whole(usize::MAX, usize::MAX);
    let mut merged = true;
    while merged && groups.len() <= MAX_GROUPS {
        merged = false;
        let mut kept: Vec<Window> = Vec::with_capacity(groups.len());
        for window in groups {
            match kept
                .iter_mut()
                .find(|group| group.grow(gap, unbounded).overlaps(&window))
            {
                Some(group) => {
                    *group = group.union(window);
                    merged = true;
                }
                None => kept.push(window),
            }
        }
        groups = kept;
    }
    groups
}

/// The smallest window (in `area`'s lattice coordinates) holding every cell of `area`
/// whose enlarged state differs between `old` and `new`.
fn differing(old: &Lattice, new: &Lattice, area: Window) -> Option<Window> {
    let words_per_row = old.wall.words_per_row();
    let mut found: Option<Window> = None;
    for y in area.y0..area.y1 {
        let start = y * words_per_row;
        for column in (area.x0..area.x1).step_by(64) {
            let count = (area.x1 - column).min(64);
            let differ = planes(old)
                .iter()
                .zip(planes(new))
                .take(4)
                .fold(0, |all, (old, new)| {
                    let row = start..start + words_per_row;
                    all | read_bits(&old.words()[row.clone()], column, count)
                        ^ read_bits(&new.words()[row], column, count)
                });
            if differ != 0 {
                let first = column + differ.trailing_zeros() as usize;
                let last = column + 63 - differ.leading_zeros() as usize;
                let cells = Window {
                    x0: first,
                    y0: y,
                    x1: last + 1,
                    y1: y + 1,
                };
                found = Some(found.map_or(cells, |all| all.union(cells)));
            }
        }
    }
    found
}
