//! The world the robot drives in: its disc against the map's real walls and obstacles.
//!
//! Only the map's own wall (1) and obstacle (2) cells are solid, each a square of the
//! cell size, and so is everything outside the map. The planner's enlarged cells are
//! not: they are a margin of the plan, not of the world. The robot is a disc of the
//! body's radius; it touches a cell when the nearest point of the square lies closer to
//! its centre than the radius.
//!
//! A move that would make the disc overlap a solid cell is resolved as [`ContactMode`]
//! says: `Slide` pushes the centre back out along the contact normal (the robot slides
//! along the wall, its wheels slipping), `Stop` keeps the centre where it was (the
//! robot is blocked and only turns). The wheels turn either way, so the encoders go on
//! counting: the odometry does not notice the contact.

use crate::error::Error;
use crate::grid::Grid;

/// What a move into a solid cell does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactMode {
    /// Remove the part of the move into the cell: the robot slides along it.
    Slide,
    /// Reject the translation: the robot stops where it was and may only turn.
    Stop,
}

impl ContactMode {
    /// `slide` or `stop`.
    pub fn name(self) -> &'static str {
        match self {
            ContactMode::Slide => "slide",
            ContactMode::Stop => "stop",
        }
    }

    /// The mode called `slide` or `stop`.
    ///
    /// # Errors
    /// [`Error::Parameter`] for another name.
    pub fn from_name(name: &str) -> Result<ContactMode, Error> {
        match name.trim().to_ascii_lowercase().as_str() {
            "slide" => Ok(ContactMode::Slide),
            "stop" => Ok(ContactMode::Stop),
            _ => Err(Error::Parameter(format!(
                "unknown contact mode {name:?}; valid modes: slide, stop"
            ))),
        }
    }
}

/// The solid cells of a map and the robot's disc.
#[derive(Clone, Debug)]
pub struct World {
    width: usize,
    height: usize,
    solid: Vec<bool>,
    cell_size: f64,
    radius: f64,
}

/// The deepest overlap of the disc with a solid cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Overlap {
    /// How far the disc reaches into the cell, metres.
    pub depth: f64,
    /// Unit vector from the cell towards the disc's centre.
    pub normal: (f64, f64),
    /// The solid cell `(x, y)`; outside the map when a coordinate is negative or past
    /// the edge.
    pub cell: (i64, i64),
}

impl World {
    /// The world of a map (its walls and obstacles solid, its cell size in metres) and
    /// a robot of `radius` metres.
    pub fn new(grid: &Grid<'_>, radius: f64) -> World {
        World {
            width: grid.width(),
            height: grid.height(),
            solid: grid
                .cells()
                .iter()
                .map(|&code| code == 1 || code == 2)
                .collect(),
            cell_size: grid.cell_size(),
            radius,
        }
    }

    /// The cell size, metres.
    pub fn cell_size(&self) -> f64 {
        self.cell_size
    }

    /// Whether cell `(x, y)` is solid; outside the map everything is.
    pub fn is_solid(&self, x: i64, y: i64) -> bool {
        if x < 0 || y < 0 || x as usize >= self.width || y as usize >= self.height {
            return true;
        }
        self.solid[y as usize * self.width + x as usize]
    }

    /// The cell that holds the point `(x, y)` metres (may lie outside the map).
    pub fn cell_of(&self, x: f64, y: f64) -> (i64, i64) {
        (
            (x / self.cell_size).floor() as i64,
            (y / self.cell_size).floor() as i64,
        )
    }

    /// The deepest overlap of the disc centred at `(x, y)` with a solid cell, if any.
    pub fn overlap(&self, x: f64, y: f64) -> Option<Overlap> {
        let size = self.cell_size;
        let (low_x, low_y) = self.cell_of(x - self.radius, y - self.radius);
        let (high_x, high_y) = self.cell_of(x + self.radius, y + self.radius);
        let mut deepest: Option<Overlap> = None;
        for row in low_y..=high_y {
            for column in low_x..=high_x {
                if !self.is_solid(column, row) {
                    continue;
                }
                let (left, top) = (column as f64 * size, row as f64 * size);
                let nearest_x = x.clamp(left, left + size);
                let nearest_y = y.clamp(top, top + size);
                let (dx, dy) = (x - nearest_x, y - nearest_y);
                let distance = dx.hypot(dy);
                let overlap = if distance > 0.0 {
                    if distance >= self.radius {
                        continue;
                    }
                    Overlap {
                        depth: self.radius - distance,
                        normal: (dx / distance, dy / distance),
                        cell: (column, row),
                    }
                } else {
                    // The centre is inside the square: leave by its nearest side.
                    let sides = [
                        (x - left, (-1.0, 0.0)),
                        (left + size - x, (1.0, 0.0)),
                        (y - top, (0.0, -1.0)),
                        (top + size - y, (0.0, 1.0)),
                    ];
                    let (inside, normal) =
                        sides
                            .into_iter()
                            .fold((f64::INFINITY, (0.0, 0.0)), |best, side| {
                                if side.0 < best.0 {
                                    side
                                } else {
                                    best
                                }
                            });
                    Overlap {
                        depth: self.radius + inside,
                        normal,
                        cell: (column, row),
                    }
                };
                let deeper = match deepest {
                    Some(best) => overlap.depth > best.depth,
                    None => true,
                };
                if deeper {
                    deepest = Some(overlap);
                }
            }
        }
        deepest
    }

    /// Moves the disc's centre from `from` (free of overlap) towards `to` as `mode`
    /// says: returns the centre reached and the solid cell touched, if any.
    pub fn resolve(
        &self,
        from: (f64, f64),
        to: (f64, f64),
        mode: ContactMode,
    ) -> ((f64, f64), Option<(i64, i64)>) {
        let Some(first) = self.overlap(to.0, to.1) else {
            return (to, None);
        };
        match mode {
            ContactMode::Stop => {
                if self.overlap(from.0, from.1).is_none() {
                    (from, Some(first.cell))
                } else {
                    // Already overlapping (placed so, or pushed by a slip): slide out.
                    (self.push_out(to), Some(first.cell))
                }
            }
            ContactMode::Slide => (self.push_out(to), Some(first.cell)),
        }
    }

    /// The centre pushed out of every solid cell along the contact normals.
    pub fn push_out(&self, point: (f64, f64)) -> (f64, f64) {
        // A tiny extra push keeps the resolved disc from touching again by rounding.
        let margin = 1e-9 * self.cell_size;
        let mut point = point;
        for _ in 0..8 {
            let Some(overlap) = self.overlap(point.0, point.1) else {
                break;
            };
            let push = overlap.depth + margin;
            point = (
                point.0 + overlap.normal.0 * push,
                point.1 + overlap.normal.1 * push,
            );
        }
        point
    }
}

/// The map's wall and obstacle cells as few axis-aligned boxes: rows of equal cells
/// merged into runs, runs merged downwards while the row below has the same run.
/// Each box is `[x0, y0, x1, y1, code]`, corners inclusive, code 1 (wall) or 2
/// (obstacle); boxes are ordered by their top row, then by x.
///
/// ```
/// use caplan::{navigation::solid_boxes, Grid};
/// // Two wall rows over the full width and one obstacle cell.
/// let cells = [1, 1, 1, 1, 1, 1, 0, 2, 0];
/// let grid = Grid::new(3, 3, &cells).unwrap();
/// assert_eq!(solid_boxes(&grid), vec![[0, 0, 2, 1, 1], [1, 2, 1, 2, 2]]);
/// ```
pub fn solid_boxes(grid: &Grid<'_>) -> Vec<[usize; 5]> {
    let (width, height, cells) = (grid.width(), grid.height(), grid.cells());
    debug_assert_eq!(cells.len(), width * height);
    let mut finished: Vec<[usize; 5]> = Vec::new();
    // Boxes that reach the row above, matched by (x0, x1, code).
    let mut open: Vec<[usize; 5]> = Vec::new();
    for y in 0..height {
        let row = &cells[y * width..(y + 1) * width];
        let mut runs: Vec<(usize, usize, usize)> = Vec::new();
        let mut x = 0;
        while x < width {
            let code = row[x];
            if code == 1 || code == 2 {
                let begin = x;
                while x + 1 < width && row[x + 1] == code {
                    x += 1;
                }
                runs.push((begin, x, code as usize));
            }
            x += 1;
        }
        let mut next_open = Vec::with_capacity(runs.len());
        for &(x0, x1, code) in &runs {
            match open
                .iter()
                .position(|b| b[0] == x0 && b[2] == x1 && b[4] == code)
            {
                Some(index) => {
                    let mut grown = open.swap_remove(index);
                    grown[3] = y;
                    next_open.push(grown);
                }
                None => next_open.push([x0, y, x1, y, code]),
            }
        }
        finished.append(&mut open);
        open = next_open;
    }
    finished.append(&mut open);
    finished.sort_by_key(|b| (b[1], b[0]));
    finished
}

#[cfg(test)]
mod tests {
    use super::*;

    fn world(text: &str) -> World {
        let (width, height, cells) = crate::lattice::map_from_text(text);
        let grid = Grid::new(width, height, &cells).unwrap();
        World::new(&grid.with_cell_size(0.1).unwrap(), 0.04)
    }

    #[test]
    fn a_disc_touches_only_nearby_solid_cells() {
        let world = world("...\n.#.\n...");
        // Centre of the free cell (0, 0): 5 cm from the obstacle's corner diagonal.
        assert!(world.overlap(0.05, 0.05).is_none());
        // 3 cm left of the obstacle's left side: 1 cm deep.
        let overlap = world.overlap(0.07, 0.15).unwrap();
        assert!((overlap.depth - 0.01).abs() < 1e-12);
        assert_eq!(overlap.normal, (-1.0, 0.0));
        assert_eq!(overlap.cell, (1, 1));
        // Outside the map is solid.
        let edge = world.overlap(0.02, 0.15).unwrap();
        assert_eq!(edge.cell, (-1, 1));
    }

    #[test]
    fn sliding_keeps_the_tangential_part_of_a_move() {
        let world = world("...\n.#.\n...");
        let from = (0.055, 0.12);
        let to = (0.07, 0.14);
        let (reached, touched) = world.resolve(from, to, ContactMode::Slide);
        assert_eq!(touched, Some((1, 1)));
        assert!((reached.0 - 0.06).abs() < 1e-9, "{reached:?}");
        assert!((reached.1 - 0.14).abs() < 1e-12);
        let (stopped, _) = world.resolve(from, to, ContactMode::Stop);
        assert_eq!(stopped, from);
    }

    #[test]
    fn a_centre_inside_a_cell_leaves_by_the_nearest_side() {
        let world = world("...\n.#.\n...");
        let out = world.push_out((0.11, 0.15));
        assert!(world.overlap(out.0, out.1).is_none());
        assert!(out.0 < 0.1 - 0.04 + 1e-9, "{out:?}");
    }

    #[test]
    fn boxes_cover_every_solid_cell_once() {
        let (_, _, cells) = crate::lattice::map_from_text("WWWWW\nW.#.W\nW.#.W\nW...W\nWWWWW");
        let boxes = solid_boxes(&Grid::new(5, 5, &cells).unwrap());
        let mut covered = [0u8; 25];
        for [x0, y0, x1, y1, code] in &boxes {
            for y in *y0..=*y1 {
                for x in *x0..=*x1 {
                    assert_eq!(cells[y * 5 + x] as usize, *code);
                    covered[y * 5 + x] += 1;
                }
            }
        }
        for (index, &count) in covered.iter().enumerate() {
            assert_eq!(count, u8::from(cells[index] != 0), "cell {index}");
        }
        assert_eq!(boxes.len(), 5, "{boxes:?}");
    }

    #[test]
    fn contact_modes_have_names() {
        assert_eq!(ContactMode::from_name("Slide"), Ok(ContactMode::Slide));
        assert_eq!(ContactMode::from_name("stop"), Ok(ContactMode::Stop));
        assert!(ContactMode::from_name("bounce").is_err());
    }
}
