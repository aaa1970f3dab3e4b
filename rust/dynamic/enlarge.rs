//! Phase 1 repaired locally (docs/model.md §2). After `k` synchronous steps a cell's
//! state depends only on the map within `k` cells of it, so a change can alter states
//! only within `inflate` cells, and those are recomputed exactly on the map within
//! `inflate` cells more: the window's own border (where the rule sees a false outside)
//! is never read back.

use super::window::{area_mask, Pins, Window};
use crate::bits::{pack_low_bits, BitPlane};
use crate::lattice::Lattice;
use crate::rules::enlarge_observed;

/// Phase 1 on a window of the map.
pub(crate) struct Enlarged {
    /// The window's lattice after phase 1: exact inside the inner window.
    pub(crate) part: Lattice,
    /// Cells of the inner window enlarged at each step.
    pub(crate) counts: Vec<usize>,
}

/// The map cells of `area` of `grid` (row-major, `width` wide) as a lattice, with the
/// pins inside it, and walls merged into obstacles when `merges_walls` (PATHP).
pub(crate) fn map_part(
    grid: &[u8],
    width: usize,
    area: Window,
    pins: Pins,
    merges_walls: bool,
) -> Lattice {
    let mut cells = Vec::with_capacity(area.area());
    for y in area.y0..area.y1 {
        cells.extend_from_slice(&grid[y * width + area.x0..y * width + area.x1]);
    }
    let mut part = Lattice::new(area.width(), area.height());
    // Map codes 0..=2 only: bit 0 the walls, bit 1 the obstacles.
    [part.wall, part.obstacle] = pack_low_bits(&cells, area.width(), area.height());
    pins.local(&area).write(&mut part);
    if merges_walls {
        part.merge_walls_into_obstacles();
    }
    part
}

/// `steps` enlargement steps on the map of `sub`, counting the cells of `inner` (inside
/// `sub`, at least `steps` cells from its border unless that border is the lattice's)
/// enlarged at each step.
pub(crate) fn enlarge_part(
    grid: &[u8],
    width: usize,
    (sub, inner): (Window, Window),
    pins: Pins,
    (merges_walls, steps): (bool, usize),
) -> Enlarged {
    let mut part = map_part(grid, width, sub, pins, merges_walls);
    let mask = area_mask(sub.width(), sub.height(), inner.within(&sub));
    let mut counts = Vec::new();
    let mut before = 0;
    enlarge_observed(&mut part, steps, |lattice| {
        let now = enlarged_within(lattice, &mask);
        counts.push(now - before);
        before = now;
    });
    Enlarged { part, counts }
}

/// The virtual walls and obstacles of `lattice` among the cells of `mask`.
fn enlarged_within(lattice: &Lattice, mask: &BitPlane) -> usize {
    let virtual_cells = lattice
        .virtual_wall
        .words()
        .iter()
        .zip(lattice.virtual_obstacle.words());
    virtual_cells
        .zip(mask.words())
        .map(|((walls, obstacles), mask)| ((walls | obstacles) & mask).count_ones() as usize)
        .sum()
}
