//! The CA lattice (docs/model.md §1): cell states stored as bit planes of `u64` words per row.
//!
//! Bit `x % 64` of word `x / 64` in row `y` is cell `(x, y)`. Bits past the last
//! column (the *padding*) are always 0, so word-wise boolean operations never
//! invent cells outside the map.

use crate::bits::{for_each_one, BitPlane};
use crate::direction::Direction;
use crate::error::Error;
pub use crate::state::CellState;
use std::fmt;

/// A public point `(x, y)`: x the column, y the row, origin at the top-left cell.
pub type Point = (usize, usize);

/// The lattice: one bit plane per blocked state, plus the start and goal cells.
///
/// A cell in none of the planes and neither start nor goal is free.
#[derive(Clone, PartialEq)]
pub struct Lattice {
    width: usize,
    height: usize,
    /// Map walls.
    pub wall: BitPlane,
    /// Map obstacles.
    pub obstacle: BitPlane,
    /// Cells turned blocked by wall enlargement.
    pub virtual_wall: BitPlane,
    /// Cells turned blocked by obstacle enlargement.
    pub virtual_obstacle: BitPlane,
    /// Cells turned blocked by concave-region shading.
    pub shaded: BitPlane,
    start: Option<Point>,
    goal: Option<Point>,
    outside: CellState,
}

impl Lattice {
    /// An all-free lattice whose outside behaves as wall (docs/model.md §0).
    pub fn new(width: usize, height: usize) -> Lattice {
        let plane = BitPlane::new(width, height);
        Lattice {
            width,
            height,
            wall: plane.clone(),
            obstacle: plane.clone(),
            virtual_wall: plane.clone(),
            virtual_obstacle: plane.clone(),
            shaded: plane,
            start: None,
            goal: None,
            outside: CellState::Wall,
        }
    }

    /// A lattice from row-major state codes (`cells[y * width + x]`, docs/model.md §1 codes 0..=7,
    /// at most one start 5 and one goal 6).
    ///
    /// # Errors
    /// [`Error::EmptyMap`], [`Error::ShapeMismatch`], [`Error::BadCellValue`] for an
    /// unknown code, [`Error::Parameter`] for a second start or goal.
    pub fn from_codes(width: usize, height: usize, cells: &[u8]) -> Result<Lattice, Error> {
        check_cells(width, height, cells, 7)?;
        let [wall, obstacle, virtual_wall, virtual_obstacle, shaded, starts, goals] =
            crate::bits::pack_codes(cells, width, height, [1, 2, 3, 4, 7, 5, 6]);
        let mut lattice = Lattice::new(width, height);
        (lattice.wall, lattice.obstacle, lattice.shaded) = (wall, obstacle, shaded);
        (lattice.virtual_wall, lattice.virtual_obstacle) = (virtual_wall, virtual_obstacle);
        for (plane, what) in [(&starts, "start"), (&goals, "goal")] {
            if plane.count_ones() > 1 {
                return Err(Error::Parameter(format!("more than one {what} cell")));
            }
            let mut found = None;
            for_each_one(plane, |x, y| found = Some((x, y)));
            if what == "start" {
                lattice.start = found;
            } else {
                lattice.goal = found;
            }
        }
        Ok(lattice)
    }

    /// A lattice from the ASCII form (`. W # w o S G +`, one line per row; blank lines
    /// and surrounding spaces are ignored).
    ///
    /// # Errors
    /// [`Error::Parameter`] for ragged rows or unknown characters.
    pub fn from_ascii(text: &str) -> Result<Lattice, Error> {
        let rows: Vec<&str> = text
            .lines()
            .map(str::trim)
            .filter(|line| !line.is_empty())
            .collect();
        let width = rows.first().map_or(0, |row| row.chars().count());
        if rows.iter().any(|row| row.chars().count() != width) {
            return Err(Error::Parameter("ragged ASCII lattice".into()));
        }
        let mut codes = Vec::with_capacity(width * rows.len());
        for row in &rows {
            for character in row.chars() {
                let state = CellState::from_ascii(character).ok_or_else(|| {
                    Error::Parameter(format!("unknown lattice character {character:?}"))
                })?;
                codes.push(state.code());
            }
        }
        Lattice::from_codes(width, rows.len(), &codes)
    }

    /// Columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The start cell, if set.
    pub fn start(&self) -> Option<Point> {
        self.start
    }

    /// The goal cell, if set.
    pub fn goal(&self) -> Option<Point> {
        self.goal
    }

    /// Places the start; the cell must be free or already the start.
    pub(crate) fn set_start(&mut self, point: Point) {
        self.start = Some(point);
    }

    /// Places the goal; the cell must be free or already the goal.
    pub(crate) fn set_goal(&mut self, point: Point) {
        self.goal = Some(point);
    }

    /// Places or removes both endpoints (cells free or already endpoints).
    pub(crate) fn set_endpoints(&mut self, start: Option<Point>, goal: Option<Point>) {
        (self.start, self.goal) = (start, goal);
    }

    /// The state cells outside the lattice behave as (wall, docs/model.md §0).
    pub fn outside(&self) -> CellState {
        self.outside
    }

    /// The earlier model's single blocked state (docs/model.md §6, PATHP): walls become
    /// obstacles, and the outside behaves as obstacle too.
    pub fn merge_walls_into_obstacles(&mut self) {
        for (obstacle, wall) in self
            .obstacle
            .words_mut()
            .iter_mut()
            .zip(self.wall.words_mut().iter_mut())
        {
            *obstacle |= *wall;
            *wall = 0;
        }
        for (obstacle, wall) in self
            .virtual_obstacle
            .words_mut()
            .iter_mut()
            .zip(self.virtual_wall.words_mut().iter_mut())
        {
            *obstacle |= *wall;
            *wall = 0;
        }
        self.outside = CellState::Obstacle;
    }

    /// The state of cell `(x, y)`.
    pub fn state(&self, x: usize, y: usize) -> CellState {
        if self.start == Some((x, y)) {
            CellState::Start
        } else if self.goal == Some((x, y)) {
            CellState::Goal
        } else if self.wall.get(x, y) {
            CellState::Wall
        } else if self.obstacle.get(x, y) {
            CellState::Obstacle
        } else if self.virtual_wall.get(x, y) {
            CellState::VirtualWall
        } else if self.virtual_obstacle.get(x, y) {
            CellState::VirtualObstacle
        } else if self.shaded.get(x, y) {
            CellState::Shaded
        } else {
            CellState::Free
        }
    }

    /// Row-major docs/model.md §1 codes of every cell.
    pub fn codes(&self) -> Vec<u8> {
        let mut codes = vec![CellState::Free.code(); self.width * self.height];
        let planes = [
            (&self.wall, CellState::Wall),
            (&self.obstacle, CellState::Obstacle),
            (&self.virtual_wall, CellState::VirtualWall),
            (&self.virtual_obstacle, CellState::VirtualObstacle),
            (&self.shaded, CellState::Shaded),
        ];
        for (plane, state) in planes {
            for_each_one(plane, |x, y| codes[y * self.width + x] = state.code());
        }
        for (point, state) in [(self.start, CellState::Start), (self.goal, CellState::Goal)] {
            if let Some((x, y)) = point {
                codes[y * self.width + x] = state.code();
            }
        }
        codes
    }

    /// The ASCII form, one line per row.
    pub fn to_ascii(&self) -> String {
        let mut text = String::with_capacity((self.width + 1) * self.height);
        for y in 0..self.height {
            for x in 0..self.width {
                text.push(self.state(x, y).to_ascii());
            }
            text.push('\n');
        }
        text
    }

    /// Word `word` of row `y` of the endpoint cells (start and goal).
    #[inline]
    pub(crate) fn endpoint_word(&self, y: usize, word: usize) -> u64 {
        let mut bits = 0;
        for (px, py) in [self.start, self.goal].into_iter().flatten() {
            if py == y && px / 64 == word {
                bits |= 1u64 << (px % 64);
            }
        }
        bits
    }

    /// Word index `index` (row-major over all rows) of the blocked cells.
    #[inline]
    pub(crate) fn blocked_word(&self, index: usize) -> u64 {
        self.wall.words()[index]
            | self.obstacle.words()[index]
            | self.virtual_wall.words()[index]
            | self.virtual_obstacle.words()[index]
            | self.shaded.words()[index]
    }

    /// The traversable cells (free, start, goal).
    pub fn traversable(&self) -> BitPlane {
        let mut plane = BitPlane::new(self.width, self.height);
        let words_per_row = plane.words_per_row();
        for index in 0..plane.words().len() {
            let valid = plane.valid_mask(index % words_per_row);
            plane.words_mut()[index] = !self.blocked_word(index) & valid;
        }
        plane
    }

    /// Whether cell `(x, y)` is traversable.
    #[inline]
    pub fn is_traversable(&self, x: usize, y: usize) -> bool {
        let index = y * self.wall.words_per_row() + x / 64;
        self.blocked_word(index) >> (x % 64) & 1 == 0
    }
}

impl Lattice {
    /// The cell one step from `point` in `dir`, if it is inside the lattice, traversable,
    /// and (without corner cutting) the move does not pass a blocked orthogonal cell.
    #[inline]
    pub fn step(&self, point: Point, dir: Direction, corner_cutting: bool) -> Option<Point> {
        let (dx, dy) = dir.offset();
        let inside = |x: usize, y: usize, dx: isize, dy: isize| {
            let nx = x.checked_add_signed(dx).filter(|&nx| nx < self.width)?;
            let ny = y.checked_add_signed(dy).filter(|&ny| ny < self.height)?;
            Some((nx, ny))
        };
        let (x, y) = point;
        let target = inside(x, y, dx, dy).filter(|&(nx, ny)| self.is_traversable(nx, ny))?;
        if dir.is_diagonal() && !corner_cutting {
            let across = inside(x, y, dx, 0).filter(|&(nx, ny)| self.is_traversable(nx, ny));
            let along = inside(x, y, 0, dy).filter(|&(nx, ny)| self.is_traversable(nx, ny));
            across?;
            along?;
        }
        Some(target)
    }
}

impl fmt::Debug for Lattice {
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        formatter.write_str(&self.to_ascii())
    }
}

/// Checks `cells`, row-major bytes of a `width` × `height` map: not empty, the right
/// length, and no value above `highest`.
///
/// # Errors
/// [`Error::EmptyMap`], [`Error::ShapeMismatch`], or [`Error::BadCellValue`] for the
/// first cell above `highest`.
pub(crate) fn check_cells(
    width: usize,
    height: usize,
    cells: &[u8],
    highest: u8,
) -> Result<(), Error> {
    if width == 0 || height == 0 {
        return Err(Error::EmptyMap);
    }
    if width.checked_mul(height) != Some(cells.len()) {
        return Err(Error::ShapeMismatch {
            width,
            height,
            cells: cells.len(),
        });
    }
    // The maximum of the values (not of references) vectorises; the position is
    // looked up only for the error.
    if cells.iter().copied().max() > Some(highest) {
        let index = cells
            .iter()
            .position(|&cell| cell > highest)
            .unwrap_or_default();
        return Err(Error::BadCellValue {
            x: index % width,
            y: index / width,
            value: cells[index] as i64,
        });
    }
    Ok(())
}

/// Test support: a map of codes 0/1/2 from text rows, `W` wall, `#` obstacle, anything
/// else free; returns `(width, height, cells)`.
#[cfg(test)]
pub(crate) fn map_from_text(text: &str) -> (usize, usize, Vec<u8>) {
    let rows: Vec<&str> = text.lines().collect();
    let cells = rows
        .iter()
        .flat_map(|row| row.chars())
        .map(|c| match c {
            'W' => 1,
            '#' => 2,
            _ => 0,
        })
        .collect();
    (rows[0].len(), rows.len(), cells)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ascii_round_trip_keeps_every_state() {
        let text = ".W#wo\nSG+..\n";
        let lattice = Lattice::from_ascii(text).unwrap();
        assert_eq!(lattice.to_ascii(), text);
        assert_eq!(lattice.codes(), vec![0, 1, 2, 3, 4, 5, 6, 7, 0, 0]);
        assert_eq!(lattice.start(), Some((0, 1)));
        assert_eq!(lattice.goal(), Some((1, 1)));
    }

    #[test]
    fn padding_bits_mask_the_last_word() {
        for width in [1, 63, 64, 65, 127, 128, 129] {
            let plane = BitPlane::new(width, 1);
            let last = plane.words_per_row() - 1;
            assert_eq!(
                plane.valid_mask(last).count_ones() as usize,
                width - 64 * last
            );
        }
    }

    #[test]
    fn traversable_excludes_every_blocked_state() {
        let lattice = Lattice::from_ascii("SW#wo+.G").unwrap();
        let plane = lattice.traversable();
        let row: Vec<bool> = (0..8).map(|x| plane.get(x, 0)).collect();
        assert_eq!(row, [true, false, false, false, false, false, true, true]);
        assert!(plane.padding_is_clear());
    }

    #[test]
    fn rejects_unknown_codes_and_second_start() {
        assert!(matches!(
            Lattice::from_codes(2, 1, &[0, 9]),
            Err(Error::BadCellValue {
                x: 1,
                y: 0,
                value: 9
            })
        ));
        assert!(Lattice::from_codes(2, 1, &[5, 5]).is_err());
        assert!(matches!(
            Lattice::from_codes(0, 0, &[]),
            Err(Error::EmptyMap)
        ));
    }
}
