//! Phase 2 repaired locally (docs/model.md §3). ECR's result is the fixed point of
//! synchronous steps from the enlarged lattice, and a shaded cell leaves T as it joins
//! B, so the order of the steps matters: the shading of a region is recomputed from
//! the enlarged lattice, never un-shaded cell by cell.
//!
//! A region R is recomputed with its frame (the ring of cells around it) held fixed.
//! That is exact when no frame cell ever shades, in the old result and in the new:
//! then the cells outside evolve as before and those inside as the run says. The old
//! result is known (no frame cell shaded in it is asked first); for the new one, a
//! frame cell that never fires with the corners traversable at the start (T only
//! shrinks) and B as it ends (B only grows) never fires at any step. Otherwise R grows
//! on the sides that failed, until it holds (at the latest, the whole lattice).

use super::steps::StepCounts;
use super::window::{area_mask, copy_area, cut, cut_lattice, Pins, Snapshot, Window};
use crate::bits::BitPlane;
use crate::lattice::{CellState, Lattice};
use crate::rules::shade::{shade_concave_except, triggers};

/// One ECR run on a window.
struct Run {
    /// The shaded cells of the window (frame included, never shaded).
    shaded: BitPlane,
    /// Cells shaded at each step.
    counts: Vec<usize>,
}

/// Repairs the shading of `lattice`, whose enlarged states (and pins) are new and whose
/// shading is the old result, after the enlarged states or pins of the cells of
/// `changed` changed; `before` holds the old enlarged states of a window around them
/// and `old_pins` the old pins. Keeps `counts` (cells shaded per step) and returns the
/// region recomputed.
pub(crate) fn repair_shading(
    lattice: &mut Lattice,
    changed: Window,
    (before, old_pins): (&Snapshot, Pins),
    counts: &mut StepCounts,
) -> Window {
    let bounds = Window::whole(lattice.width(), lattice.height());
    let new_pins = Pins::of(lattice);
    // The cells whose 3 × 3 neighbourhood changed may shade differently.
    let mut region = changed.grow(1, bounds);
    let mut growth = 2;
    let new = loop {
        let ring = region.grow(1, bounds);
        let frame = frame_of(ring, region);
        let mut bad = and(&cut(&lattice.shaded, ring), &frame);
        if is_empty(&bad) {
            let run = run(lattice, (ring, region), None, new_pins);
            bad = and(&fired(lattice, (ring, region), &run.shaded), &frame);
            if is_empty(&bad) {
                break run;
            }
        }
        let sides = failing_sides(&bad, region.within(&ring));
        region = region.grow_sides(sides.map(|failed| usize::from(failed) * growth), bounds);
        growth = growth.saturating_mul(2);
    };
    let ring = region.grow(1, bounds);
    let old = run(lattice, (ring, region), Some(before), old_pins);
    counts.replace(&old.counts, &new.counts);
    copy_area(
        &new.shaded,
        region.within(&ring),
        &mut lattice.shaded,
        (region.x0, region.y0),
    );
    region
}

/// ECR on the enlarged states of `ring` (those of `before` where it holds them), with
/// `pins`, the cells outside `region` frozen.
fn run(
    lattice: &Lattice,
    (ring, region): (Window, Window),
    before: Option<&Snapshot>,
    pins: Pins,
) -> Run {
    let mut part = cut_lattice(lattice, ring);
    part.shaded = BitPlane::new(ring.width(), ring.height());
    if let Some(before) = before {
        before.restore_into(&mut part, &ring);
    }
    pins.local(&ring).write(&mut part);
    let frozen = frame_of(ring, region);
    let mut counts = Vec::new();
    let mut shaded = 0;
    shade_concave_except(&mut part, Some(&frozen), |lattice| {
        let now = lattice.shaded.count_ones();
        counts.push(now - shaded);
        shaded = now;
    });
    Run {
        shaded: part.shaded,
        counts,
    }
}

/// The cells of `ring` (holding `region` and its frame) whose pattern fires with T as
/// the enlarged lattice has it and B with `shaded` inside `region` and the lattice's
/// shading around it: an upper bound of what can fire at any step.
fn fired(lattice: &Lattice, (ring, region): (Window, Window), shaded: &BitPlane) -> BitPlane {
    let bounds = Window::whole(lattice.width(), lattice.height());
    let check = ring.grow(1, bounds);
    let mut part = cut_lattice(lattice, check);
    copy_area(
        shaded,
        region.within(&ring),
        &mut part.shaded,
        (region.x0 - check.x0, region.y0 - check.y0),
    );
    let (width, height) = (check.width(), check.height());
    let mut start_t = BitPlane::new(width, height);
    let mut end_b = BitPlane::new(width, height);
    let words_per_row = start_t.words_per_row();
    for index in 0..start_t.words().len() {
        let enlarged = part.wall.words()[index]
            | part.obstacle.words()[index]
            | part.virtual_wall.words()[index]
            | part.virtual_obstacle.words()[index];
        start_t.words_mut()[index] = !enlarged & start_t.valid_mask(index % words_per_row);
        end_b.words_mut()[index] = part.obstacle.words()[index]
            | part.virtual_obstacle.words()[index]
            | part.shaded.words()[index];
    }
    let outside_in_b = part.outside() == CellState::Obstacle;
    let mut fire = BitPlane::new(width, height);
    for y in 0..height {
        for word in 0..words_per_row {
            let index = y * words_per_row + word;
            let free = start_t.words()[index] & !part.endpoint_word(y, word);
            if free != 0 {
                fire.words_mut()[index] =
                    free & triggers(&end_b, &start_t, (y, word), outside_in_b);
            }
        }
    }
    cut(&fire, ring.within(&check))
}

/// The cells of `ring` outside `region`, as a plane of the ring's size.
fn frame_of(ring: Window, region: Window) -> BitPlane {
    let mut frame = area_mask(
        ring.width(),
        ring.height(),
        Window::whole(ring.width(), ring.height()),
    );
    let inside = area_mask(ring.width(), ring.height(), region.within(&ring));
    for (word, inside) in frame.words_mut().iter_mut().zip(inside.words()) {
        *word &= !inside;
    }
    frame
}

/// The cells of both planes.
fn and(a: &BitPlane, b: &BitPlane) -> BitPlane {
    let mut both = a.clone();
    for (word, other) in both.words_mut().iter_mut().zip(b.words()) {
        *word &= other;
    }
    both
}

fn is_empty(plane: &BitPlane) -> bool {
    plane.words().iter().all(|&word| word == 0)
}

/// Which sides of the frame (left, top, right, bottom) of `region` (in the ring's
/// coordinates) hold a cell of `bad`.
fn failing_sides(bad: &BitPlane, region: Window) -> [bool; 4] {
    let (width, height) = (bad.width(), bad.height());
    let row_bad = |y: usize| bad.row(y).iter().any(|&word| word != 0);
    let column_bad = |x: usize| (0..height).any(|y| bad.get(x, y));
    [
        region.x0 > 0 && column_bad(0),
        region.y0 > 0 && row_bad(0),
        region.x1 < width && column_bad(width - 1),
        region.y1 < height && row_bad(height - 1),
    ]
}
