//! Rectangles of cells and the bit-plane copies between a lattice and a window of it:
//! what the local repairs cut out, recompute and write back.

use crate::bits::BitPlane;
use crate::lattice::{Lattice, Point};

/// The cells `x0 ≤ x < x1`, `y0 ≤ y < y1` of a lattice; never empty.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Window {
    pub(crate) x0: usize,
    pub(crate) y0: usize,
    pub(crate) x1: usize,
    pub(crate) y1: usize,
}

impl Window {
    /// The one cell `point`.
    pub(crate) fn cell((x, y): Point) -> Window {
        Window {
            x0: x,
            y0: y,
            x1: x + 1,
            y1: y + 1,
        }
    }

    /// The whole `width` × `height` lattice.
    pub(crate) fn whole(width: usize, height: usize) -> Window {
        Window {
            x0: 0,
            y0: 0,
            x1: width,
            y1: height,
        }
    }

    /// Columns.
    pub(crate) fn width(&self) -> usize {
        self.x1 - self.x0
    }

    /// Rows.
    pub(crate) fn height(&self) -> usize {
        self.y1 - self.y0
    }

    /// Cells.
    pub(crate) fn area(&self) -> usize {
        self.width() * self.height()
    }

    /// The smallest window holding both.
    pub(crate) fn union(self, other: Window) -> Window {
        Window {
            x0: self.x0.min(other.x0),
            y0: self.y0.min(other.y0),
            x1: self.x1.max(other.x1),
            y1: self.y1.max(other.y1),
        }
    }

    /// Grown by `[left, top, right, bottom]` cells, within a `width` × `height` lattice.
    pub(crate) fn grow_sides(
        self,
        [left, top, right, bottom]: [usize; 4],
        bounds: Window,
    ) -> Window {
        Window {
            x0: self.x0.saturating_sub(left).max(bounds.x0),
            y0: self.y0.saturating_sub(top).max(bounds.y0),
            x1: self.x1.saturating_add(right).min(bounds.x1),
            y1: self.y1.saturating_add(bottom).min(bounds.y1),
        }
    }

    /// Grown by `by` cells on every side, within `bounds`.
    pub(crate) fn grow(self, by: usize, bounds: Window) -> Window {
        self.grow_sides([by; 4], bounds)
    }

    /// Whether `other` lies inside.
    pub(crate) fn contains(&self, other: &Window) -> bool {
        self.x0 <= other.x0 && self.y0 <= other.y0 && other.x1 <= self.x1 && other.y1 <= self.y1
    }

    /// Whether the cell lies inside.
    pub(crate) fn holds(&self, (x, y): Point) -> bool {
        (self.x0..self.x1).contains(&x) && (self.y0..self.y1).contains(&y)
    }

    /// Whether the two share a cell.
    pub(crate) fn overlaps(&self, other: &Window) -> bool {
        self.x0 < other.x1 && other.x0 < self.x1 && self.y0 < other.y1 && other.y0 < self.y1
    }

    /// The cells both hold, if any.
    pub(crate) fn intersect(&self, other: &Window) -> Option<Window> {
        self.overlaps(other).then(|| Window {
            x0: self.x0.max(other.x0),
            y0: self.y0.max(other.y0),
            x1: self.x1.min(other.x1),
            y1: self.y1.min(other.y1),
        })
    }

    /// `point` relative to the window's origin, if inside.
    pub(crate) fn local(&self, point: Point) -> Option<Point> {
        self.holds(point)
            .then(|| (point.0 - self.x0, point.1 - self.y0))
    }

    /// `self` in the coordinates of `outer`, which holds it.
    pub(crate) fn within(&self, outer: &Window) -> Window {
        debug_assert!(outer.contains(self));
        Window {
            x0: self.x0 - outer.x0,
            y0: self.y0 - outer.y0,
            x1: self.x1 - outer.x0,
            y1: self.y1 - outer.y0,
        }
    }
}

/// The `count` (1..=64) bits of `row` from bit `start`, bit 0 first.
#[inline]
pub(crate) fn read_bits(row: &[u64], start: usize, count: usize) -> u64 {
    let (word, shift) = (start / 64, start % 64);
    let mut bits = row[word] >> shift;
    if shift != 0 && word + 1 < row.len() {
        bits |= row[word + 1] << (64 - shift);
    }
    bits & low_mask(count)
}

/// Writes the low `count` (1..=64) bits of `bits` into `row` from bit `start`.
#[inline]
pub(crate) fn write_bits(row: &mut [u64], start: usize, count: usize, bits: u64) {
    let mask = low_mask(count);
    let bits = bits & mask;
    let (word, shift) = (start / 64, start % 64);
    row[word] = row[word] & !(mask << shift) | bits << shift;
    if shift != 0 && shift + count > 64 {
        let spill = 64 - shift;
        row[word + 1] = row[word + 1] & !(mask >> spill) | bits >> spill;
    }
}

/// The `count` low bits set.
#[inline]
fn low_mask(count: usize) -> u64 {
    if count >= 64 {
        !0
    } else {
        (1u64 << count) - 1
    }
}

/// Copies the cells of `area` (in `source`'s coordinates) of `source` into `target`,
/// the area's origin landing at `to`: word-wide reads and writes, 64 cells at a time.
pub(crate) fn copy_area(source: &BitPlane, area: Window, target: &mut BitPlane, to: Point) {
    let (source_words, target_words) = (source.words_per_row(), target.words_per_row());
    for row in 0..area.height() {
        let from_row = &source.words()[(area.y0 + row) * source_words..][..source_words];
        let start = (to.1 + row) * target_words;
        let into_row = &mut target.words_mut()[start..start + target_words];
        for column in (0..area.width()).step_by(64) {
            let count = (area.width() - column).min(64);
            let bits = read_bits(from_row, area.x0 + column, count);
            write_bits(into_row, to.0 + column, count, bits);
        }
    }
}

/// The cells of `plane` inside `area`, as a plane of the area's size.
pub(crate) fn cut(plane: &BitPlane, area: Window) -> BitPlane {
    let mut part = BitPlane::new(area.width(), area.height());
    copy_area(plane, area, &mut part, (0, 0));
    part
}

/// A plane of `width` × `height` with the cells of `area` set.
pub(crate) fn area_mask(width: usize, height: usize, area: Window) -> BitPlane {
    let mut mask = BitPlane::new(width, height);
    let words_per_row = mask.words_per_row();
    for y in area.y0..area.y1 {
        let row = &mut mask.words_mut()[y * words_per_row..][..words_per_row];
        for column in (area.x0..area.x1).step_by(64) {
            let count = (area.x1 - column).min(64);
            write_bits(row, column, count, !0);
        }
    }
    mask
}

/// The cells never enlarged or shaded (docs/model.md §1): the endpoints written into
/// the lattice before phase 1.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Pins {
    pub(crate) start: Option<Point>,
    pub(crate) goal: Option<Point>,
}

impl Pins {
    /// The endpoints of `lattice`.
    pub(crate) fn of(lattice: &Lattice) -> Pins {
        Pins {
            start: lattice.start(),
            goal: lattice.goal(),
        }
    }

    /// The pins inside `area`, in its coordinates.
    pub(crate) fn local(self, area: &Window) -> Pins {
        Pins {
            start: self.start.and_then(|point| area.local(point)),
            goal: self.goal.and_then(|point| area.local(point)),
        }
    }

    /// Writes them into `lattice` as its endpoints.
    pub(crate) fn write(self, lattice: &mut Lattice) {
        lattice.set_endpoints(self.start, self.goal);
    }

    /// The cells pinned in one of `self` and `other` but not the other.
    pub(crate) fn moved(self, other: Pins) -> impl Iterator<Item = Point> {
        let start = (self.start != other.start).then_some([self.start, other.start]);
        let goal = (self.goal != other.goal).then_some([self.goal, other.goal]);
        start.into_iter().chain(goal).flatten().flatten()
    }
}

/// The states of a window of a lattice as they were before a change.
pub(crate) struct Snapshot {
    /// Where the window lies in the lattice.
    pub(crate) area: Window,
    /// Its cells.
    pub(crate) lattice: Lattice,
}

impl Snapshot {
    /// Writes the enlarged states (walls, obstacles, virtual walls and obstacles) the
    /// snapshot holds of the cells of `part`, a lattice of the window `area`.
    pub(crate) fn restore_into(&self, part: &mut Lattice, area: &Window) {
        let Some(common) = self.area.intersect(area) else {
            return;
        };
        let from = common.within(&self.area);
        let to = (common.x0 - area.x0, common.y0 - area.y0);
        for (source, target) in planes(&self.lattice)
            .into_iter()
            .zip(planes_mut(part))
            .take(4)
        {
            copy_area(source, from, target, to);
        }
    }
}

/// The blocked planes of a lattice, in one order: walls, obstacles, virtual walls,
/// virtual obstacles, shaded.
pub(crate) fn planes(lattice: &Lattice) -> [&BitPlane; 5] {
    [
        &lattice.wall,
        &lattice.obstacle,
        &lattice.virtual_wall,
        &lattice.virtual_obstacle,
        &lattice.shaded,
    ]
}

/// [`planes`], mutable.
pub(crate) fn planes_mut(lattice: &mut Lattice) -> [&mut BitPlane; 5] {
    [
        &mut lattice.wall,
        &mut lattice.obstacle,
        &mut lattice.virtual_wall,
        &mut lattice.virtual_obstacle,
        &mut lattice.shaded,
    ]
}

/// The part of `lattice` inside `area` as a lattice of its own: every plane, the
/// endpoints inside it, and the same outside.
pub(crate) fn cut_lattice(lattice: &Lattice, area: Window) -> Lattice {
    let mut part = Lattice::new(area.width(), area.height());
    if lattice.outside() != part.outside() {
        part.merge_walls_into_obstacles();
    }
    for (from, into) in planes(lattice).into_iter().zip(planes_mut(&mut part)) {
        copy_area(from, area, into, (0, 0));
    }
    Pins::of(lattice).local(&area).write(&mut part);
    part
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bits::plane_with;

    #[test]
    fn areas_copy_across_word_boundaries() {
        for (width, height) in [
            (1, 1),
            (63, 3),
            (64, 2),
            (65, 4),
            (127, 2),
            (129, 3),
            (200, 2),
        ] {
            let cells: Vec<Point> = (0..width * height)
                .filter(|index| index % 3 == 0 || index % 7 == 2)
                .map(|index| (index % width, index / width))
                .collect();
            let plane = plane_with(width, height, &cells);
            for x0 in [0, 1, width / 2, width - 1]
                .into_iter()
                .filter(|&x0| x0 < width)
            {
                for x1 in [x0 + 1, width, (x0 + 70).min(width)] {
                    let area = Window {
                        x0,
                        y0: 0,
                        x1: x1.max(x0 + 1).min(width),
                        y1: height,
                    };
                    let part = cut(&plane, area);
                    for y in 0..area.height() {
                        for x in 0..area.width() {
                            assert_eq!(part.get(x, y), plane.get(area.x0 + x, y));
                        }
                    }
                    assert!(part.padding_is_clear());
                    // Pasting back where it came from changes nothing, anywhere.
                    let mut copy = plane.clone();
                    copy_area(
                        &part,
                        Window::whole(area.width(), height),
                        &mut copy,
                        (x0, 0),
                    );
                    assert_eq!(copy, plane, "{width} {area:?}");
                }
            }
        }
    }

    #[test]
    fn masks_set_exactly_the_area() {
        let area = Window {
            x0: 60,
            y0: 1,
            x1: 130,
            y1: 3,
        };
        let mask = area_mask(140, 4, area);
        assert_eq!(mask.count_ones(), area.area());
        assert!(mask.get(60, 1) && mask.get(129, 2) && !mask.get(130, 2) && !mask.get(59, 1));
    }
}
