//! The world the robot drives in: its disc against the map's real walls and obstacles.
//!
//! Only the map's own wall (1) and obstacle (2) cells are solid, each a square of the
//! cell size, and so is everything outside the map. The planner's enlarged cells are
//! not: they are a margin of the plan, not of the world. The robot is a disc of the
//! body's radius; it touches a cell when the nearest point of the square lies closer to
//! its centre than the radius.
//!
//! Moving obstacles ([`super::movers`]) are solid too, where they stand at the time
//! set with [`World::set_time`].
//!
//! A move that would make the disc overlap a solid cell is resolved as [`ContactMode`]
//! says: `Slide` pushes the centre back out along the contact normal (the robot slides
//! along the wall, its wheels slipping), `Stop` keeps the centre where it was (the
//! robot is blocked and only turns). The wheels turn either way, so the encoders go on
//! counting: the odometry does not notice the contact.

use super::movers::Mover;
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

/// The solid cells of a map, its moving obstacles and the robot's disc.
#[derive(Clone, Debug)]
pub struct World {
    width: usize,
    height: usize,
    solid: Vec<bool>,
    cell_size: f64,
    radius: f64,
    movers: Vec<Mover>,
    /// Where the movers stand now, metres: `[left, top, right, bottom]`.
    rectangles: Vec<[f64; 4]>,
}

/// The deepest overlap of the disc with a solid cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Overlap {
    /// How far the disc reaches into the cell, metres.
    pub depth: f64,
    /// Unit vector from the cell towards the disc's centre.
    pub normal: (f64, f64),
    /// The solid cell `(x, y)`; outside the map when a coordinate is negative or past
    /// the edge; for a moving obstacle, the cell of its top-left corner.
    pub cell: (i64, i64),
    /// The moving obstacle touched (its index), `None` for a wall or obstacle cell.
    pub mover: Option<usize>,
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
            movers: Vec::new(),
            rectangles: Vec::new(),
        }
    }

    /// The world with `movers` in it, placed where they are at time 0.
    pub fn with_movers(mut self, movers: Vec<Mover>) -> World {
        self.movers = movers;
        self.set_time(0.0);
        self
    }

    /// Places the moving obstacles where they are at `time` seconds.
    pub fn set_time(&mut self, time: f64) {
        let size = self.cell_size;
        self.rectangles = self
            .movers
            .iter()
            .map(|mover| mover.rectangle(time, size))
            .collect();
    }

    /// The moving obstacles.
    pub fn movers(&self) -> &[Mover] {
        &self.movers
    }

    /// Columns of the map.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows of the map.
    pub fn height(&self) -> usize {
        self.height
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

    /// The deepest overlap of the disc centred at `(x, y)` with a solid cell or a
    /// moving obstacle, if any.
    pub fn overlap(&self, x: f64, y: f64) -> Option<Overlap> {
        self.overlap_passing(x, y, &[])
    }

    /// [`World::overlap`] without the moving obstacles of `passing`.
    fn overlap_passing(&self, x: f64, y: f64, passing: &[usize]) -> Option<Overlap> {
        let cells = self.cell_overlap(x, y);
        self.mover_overlaps(x, y)
            .filter(|overlap| !overlap.mover.is_some_and(|index| passing.contains(&index)))
            .fold(cells, deeper)
    }

    /// The deepest overlap of the disc centred at `(x, y)` with a solid cell of the
    /// map (or its outside), if any.
    pub fn cell_overlap(&self, x: f64, y: f64) -> Option<Overlap> {
        let size = self.cell_size;
        let (low_x, low_y) = self.cell_of(x - self.radius, y - self.radius);
        let (high_x, high_y) = self.cell_of(x + self.radius, y + self.radius);
        (low_y..=high_y)
            .flat_map(|row| (low_x..=high_x).map(move |column| (column, row)))
            .filter(|&(column, row)| self.is_solid(column, row))
            .filter_map(|(column, row)| {
                let (left, top) = (column as f64 * size, row as f64 * size);
                let (depth, normal) =
                    box_overlap((x, y), self.radius, [left, top, left + size, top + size])?;
                Some(Overlap {
                    depth,
                    normal,
                    cell: (column, row),
                    mover: None,
                })
            })
            .fold(None, deeper)
    }

    /// The overlaps of the disc centred at `(x, y)` with each moving obstacle it
    /// reaches, in the obstacles' order.
    pub fn mover_overlaps(&self, x: f64, y: f64) -> impl Iterator<Item = Overlap> + '_ {
        (0..self.rectangles.len()).filter_map(move |index| self.mover_overlap(index, x, y))
    }

    /// The overlap of the disc centred at `(x, y)` with moving obstacle `index`, if
    /// it reaches it.
    pub fn mover_overlap(&self, index: usize, x: f64, y: f64) -> Option<Overlap> {
        let rectangle = self.rectangles[index];
        let (depth, normal) = box_overlap((x, y), self.radius, rectangle)?;
        Some(Overlap {
            depth,
            normal,
            cell: self.cell_of(rectangle[0], rectangle[1]),
            mover: Some(index),
        })
    }

    /// Moves the disc's centre from `from` (free of overlap) towards `to` as `mode`
    /// says: returns the centre reached and the solid cell touched, if any.
    pub fn resolve(
        &self,
        from: (f64, f64),
        to: (f64, f64),
        mode: ContactMode,
    ) -> ((f64, f64), Option<Overlap>) {
        // A moving obstacle that came onto the disc does not hold it: it drives out
        // of it (or through it) as if it were not there.
        let passing: Vec<usize> = self
            .mover_overlaps(from.0, from.1)
            .filter_map(|overlap| overlap.mover)
            .collect();
        let Some(first) = self.overlap_passing(to.0, to.1, &passing) else {
            return (to, None);
        };
        let slid = || self.push_out_passing(to, &passing).unwrap_or(from);
        match mode {
            ContactMode::Stop => {
                if self.overlap_passing(from.0, from.1, &passing).is_none() {
                    (from, Some(first))
                } else {
                    // Already overlapping (placed so, or pushed by a slip): slide out.
                    (slid(), Some(first))
                }
            }
            ContactMode::Slide => (slid(), Some(first)),
        }
    }

    /// The disc's centre pushed out of what it overlaps, along the contact normals; a
    /// moving obstacle already on it does not push it.
    ///
    /// Among moving obstacles a disc caught between one and a wall may have nowhere
    /// to go: `None` when the pushes would carry it further than a cell and a radius,
    /// and the caller keeps it where it was (squeezed, in contact).
    pub fn push_out(&self, point: (f64, f64)) -> Option<(f64, f64)> {
        let passing: Vec<usize> = self
            .mover_overlaps(point.0, point.1)
            .filter_map(|overlap| overlap.mover)
            .collect();
        self.push_out_passing(point, &passing)
    }

    /// [`World::push_out`] without the moving obstacles of `passing`.
    fn push_out_passing(&self, point: (f64, f64), passing: &[usize]) -> Option<(f64, f64)> {
        // A tiny extra push keeps the resolved disc from touching again by rounding.
        let margin = 1e-9 * self.cell_size;
        let mut pushed = point;
        for _ in 0..8 {
            let Some(overlap) = self.overlap_passing(pushed.0, pushed.1, passing) else {
                break;
            };
            let push = overlap.depth + margin;
            pushed = (
                pushed.0 + overlap.normal.0 * push,
                pushed.1 + overlap.normal.1 * push,
            );
        }
        let moved = (pushed.0 - point.0).hypot(pushed.1 - point.1);
        let squeezed = !self.movers.is_empty() && moved > self.cell_size + self.radius;
        (!squeezed).then_some(pushed)
    }
}

/// The deeper of two overlaps (the first of equals).
fn deeper(best: Option<Overlap>, overlap: Overlap) -> Option<Overlap> {
    match best {
        Some(best) if best.depth >= overlap.depth => Some(best),
        _ => Some(overlap),
    }
}

/// How deep a disc at `centre` of `radius` reaches into the box `[left, top, right,
/// bottom]`, and the unit vector from the box towards the centre; `None` apart.
fn box_overlap(
    (x, y): (f64, f64),
    radius: f64,
    [left, top, right, bottom]: [f64; 4],
) -> Option<(f64, (f64, f64))> {
    let (dx, dy) = (x - x.clamp(left, right), y - y.clamp(top, bottom));
    let distance = dx.hypot(dy);
    if distance > 0.0 {
        return (distance < radius).then(|| (radius - distance, (dx / distance, dy / distance)));
    }
    // The centre is inside the box: leave by its nearest side.
    let sides = [
        (x - left, (-1.0, 0.0)),
        (right - x, (1.0, 0.0)),
        (y - top, (0.0, -1.0)),
        (bottom - y, (0.0, 1.0)),
    ];
    let (inside, normal) = sides
        .into_iter()
        .fold((f64::INFINITY, (0.0, 0.0)), |best, side| {
            if side.0 < best.0 {
                side
            } else {
                best
            }
        });
    Some((radius + inside, normal))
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
        assert_eq!(touched.map(|overlap| overlap.cell), Some((1, 1)));
        assert!((reached.0 - 0.06).abs() < 1e-9, "{reached:?}");
        assert!((reached.1 - 0.14).abs() < 1e-12);
        let (stopped, _) = world.resolve(from, to, ContactMode::Stop);
        assert_eq!(stopped, from);
    }

    #[test]
    fn a_centre_inside_a_cell_leaves_by_the_nearest_side() {
        let world = world("...\n.#.\n...");
        let out = world.push_out((0.11, 0.15)).unwrap();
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
    fn moving_obstacles_are_solid_where_they_stand() {
        let door = Mover {
            size: (1, 1),
            waypoints: vec![(0.0, 0.0), (2.0, 0.0)],
            speed: 0.1,
            looping: false,
            delay: 0.0,
        };
        let mut world = world("...\n...").with_movers(vec![door]);
        assert_eq!(world.overlap(0.05, 0.13).unwrap().mover, Some(0));
        assert!(world.overlap(0.25, 0.15).is_none());
        world.set_time(2.0);
        assert!(world.overlap(0.05, 0.15).is_none());
        assert_eq!(world.overlap(0.25, 0.13).unwrap().mover, Some(0));
    }

    #[test]
    fn contact_modes_have_names() {
        assert_eq!(ContactMode::from_name("Slide"), Ok(ContactMode::Slide));
        assert_eq!(ContactMode::from_name("stop"), Ok(ContactMode::Stop));
        assert!(ContactMode::from_name("bounce").is_err());
    }
}
