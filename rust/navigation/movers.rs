//! Moving obstacles: rectangles of cells that move along waypoints at a constant speed
//! (doors, carts), and seeded walkers of a person's size. The world's disc collides
//! with them as they are at each control period; the overhead camera sees the cells
//! they cover at each fix.
//!
//! Positions are the rectangle's top-left corner in cells (fractions allowed: a mover
//! glides between cells); speeds are in metres per second.

use super::noise::Rng;
use crate::error::Error;
use crate::grid::Grid;
use crate::lattice::Point;
use crate::options::{Diffusion, PlanOptions};
use crate::planner::{goal_distance, plan};
use crate::variant::Variant;

/// A person's width, metres: the side of a walker's square.
pub const PERSON_WIDTH: f64 = 0.45;

/// The slowest and the fastest walker, metres per second.
pub const PERSON_SPEEDS: (f64, f64) = (0.5, 1.0);

/// The most walkers a run may have (each plans its own path when the run starts).
pub const MAX_PEOPLE: usize = 1000;

/// Waypoints each walker picks (its path runs through all of them and back).
const PERSON_WAYPOINTS: usize = 6;

/// A rectangle of `size` cells whose top-left corner stands at its first waypoint for
/// `delay` seconds, then moves along `waypoints` (cells) at `speed` metres per second:
/// back to the first and round again when `looping`, else stopping at the last.
#[derive(Clone, Debug, PartialEq)]
pub struct Mover {
    /// Columns and rows it covers.
    pub size: (usize, usize),
    /// Where its top-left corner passes, in cells.
    pub waypoints: Vec<(f64, f64)>,
    /// Metres per second.
    pub speed: f64,
    /// Whether it goes round again from the last waypoint to the first.
    pub looping: bool,
    /// Seconds it stands at its first waypoint before it moves.
    pub delay: f64,
}

impl Mover {
    /// Checks mover `index` (counted from 1 in messages), on a map of `(width,
    /// height)` cells when one is given.
    ///
    /// # Errors
    /// [`Error::Parameter`] for an empty size, no waypoint, a waypoint that is not
    /// finite and positive or puts the rectangle outside the map, a speed that is not
    /// positive and finite, or a delay that is not finite and at least 0.
    pub fn validate(&self, index: usize, map: Option<(usize, usize)>) -> Result<(), Error> {
        let name = format!("moving obstacle {index}");
        let (columns, rows) = self.size;
        if columns == 0 || rows == 0 {
            return Err(Error::Parameter(format!(
                "{name}: its size must be at least 1 x 1 cells, not {columns} x {rows}"
            )));
        }
        if self.waypoints.is_empty() {
            return Err(Error::Parameter(format!("{name} has no waypoint")));
        }
        if !(self.speed.is_finite() && self.speed > 0.0) {
            return Err(Error::Parameter(format!(
                "{name}: the speed must be a positive finite number of m/s, not {}",
                self.speed
            )));
        }
        if !(self.delay.is_finite() && self.delay >= 0.0) {
            return Err(Error::Parameter(format!(
                "{name}: the delay must be a finite number of seconds, at least 0, not {}",
                self.delay
            )));
        }
        let (width, height) = map.unwrap_or((usize::MAX, usize::MAX));
        for &(x, y) in &self.waypoints {
            let inside = x.is_finite()
                && y.is_finite()
                && x >= 0.0
                && y >= 0.0
                && x + columns as f64 <= width as f64
                && y + rows as f64 <= height as f64;
            if !inside {
                let left = match map {
                    Some((width, height)) => format!("the {width} x {height} map"),
                    None => "the map (coordinates are finite and at least 0)".to_string(),
                };
                return Err(Error::Parameter(format!(
                    "{name}: at waypoint ({}, {}) its {columns} x {rows} cells leave {left}",
                    short(x),
                    short(y),
                )));
            }
        }
        Ok(())
    }

    /// The top-left corner at `time` seconds on cells of `cell_size` metres.
    pub fn corner(&self, time: f64, cell_size: f64) -> (f64, f64) {
        let points = &self.waypoints;
        let last = points[points.len() - 1];
        // Called every control period: the legs are walked, never collected.
        let closing = (self.looping && points.len() > 1).then_some((last, points[0]));
        let legs = || {
            points
                .windows(2)
                .map(|pair| (pair[0], pair[1]))
                .chain(closing)
        };
        let length = |(a, b): ((f64, f64), (f64, f64))| (b.0 - a.0).hypot(b.1 - a.1);
        let total: f64 = legs().map(length).sum();
        if total <= 0.0 {
            return points[0];
        }
        // Cells travelled by `time`.
        let moving = (time - self.delay).max(0.0);
        let mut travelled = (moving * self.speed / cell_size).min(f64::MAX);
        if self.looping {
            travelled %= total;
        } else if travelled >= total {
            return last;
        }
        for leg in legs() {
            let along = length(leg);
            if travelled <= along && along > 0.0 {
                let share = travelled / along;
                let ((x0, y0), (x1, y1)) = leg;
                return (x0 + (x1 - x0) * share, y0 + (y1 - y0) * share);
            }
            travelled -= along;
        }
        last
    }

    /// The rectangle `(left, top, right, bottom)` in metres at `time` seconds.
    pub fn rectangle(&self, time: f64, cell_size: f64) -> [f64; 4] {
        let (x, y) = self.corner(time, cell_size);
        let (columns, rows) = self.size;
        [
            x * cell_size,
            y * cell_size,
            (x + columns as f64) * cell_size,
            (y + rows as f64) * cell_size,
        ]
    }

    /// The cells the rectangle overlaps at `time` (by more than a sliver), row-major in
    /// a `width` × `height` map.
    pub fn cells(
        &self,
        time: f64,
        cell_size: f64,
        (width, height): (usize, usize),
        into: &mut Vec<usize>,
    ) {
        let (x, y) = self.corner(time, cell_size);
        let (columns, rows) = self.size;
        // A rectangle exactly on a cell boundary does not reach into the next cell.
        let sliver = 1e-9;
        let first = |start: f64| (start + sliver).floor().max(0.0) as usize;
        let last = |end: f64| (end - sliver).ceil().max(0.0) as usize;
        for row in first(y)..last(y + rows as f64).min(height) {
            for column in first(x)..last(x + columns as f64).min(width) {
                into.push(row * width + column);
            }
        }
    }
}

/// A coordinate as a message shows it: `4` or `2.5`, and `1e300` rather than its 301
/// digits.
fn short(value: f64) -> String {
    if value.is_finite() && value.abs() >= 1e9 {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

/// `count` walkers of a person's size on `grid`, seeded by `seed`: each a square of
/// [`PERSON_WIDTH`] walking round [`PERSON_WAYPOINTS`] random places of the floor it
/// fits in, along routes planned on that floor, at a speed between the
/// [`PERSON_SPEEDS`]. None starts where it would cover a cell of `clear` (the robot's
/// start and goal).
///
/// # Errors
/// [`Error::Parameter`] when the floor holds no place a person fits.
pub fn people(
    grid: &Grid<'_>,
    count: usize,
    seed: u64,
    clear: &[Point],
) -> Result<Vec<Mover>, Error> {
    if count == 0 {
        return Ok(Vec::new());
    }
    if count > MAX_PEOPLE {
        return Err(Error::Parameter(format!(
            "people must be from 0 to {MAX_PEOPLE}, not {count}"
        )));
    }
    let side = ((PERSON_WIDTH / grid.cell_size()).ceil() as usize).max(1);
    let (width, height) = (grid.width(), grid.height());
    // The floor of a person's corner: every cell of its square free.
    let fits = fitting_corners(grid, side);
    let floor = Grid::new(width, height, &fits)?;
    let corners: Vec<Point> = (0..width * height)
        .filter(|&index| fits[index] == 0)
        .map(|index| (index % width, index / width))
        .collect();
    if corners.is_empty() {
        return Err(Error::Parameter(format!(
            "no place on the map fits a person ({side} x {side} cells of {} m)",
            grid.cell_size()
        )));
    }
    let covers =
        |(x, y): Point, (cx, cy): Point| (x..x + side).contains(&cx) && (y..y + side).contains(&cy);
    let mut rng = Rng::new(seed ^ 0x9e0f_7e5e_ed00_0000);
    let options = PlanOptions {
        inflate: 0,
        diffusion: Diffusion::Exact,
        ..PlanOptions::of(Variant::PathpD)
    };
    let mut walkers = Vec::with_capacity(count);
    for _ in 0..count {
        let pick =
            |rng: &mut Rng, among: &[Point]| among[(rng.next_u64() % among.len() as u64) as usize];
        let starts: Vec<Point> = corners
            .iter()
            .copied()
            .filter(|&corner| !clear.iter().any(|&cell| covers(corner, cell)))
            .collect();
        let first = pick(&mut rng, if starts.is_empty() { &corners } else { &starts });
        // The places it can walk to from there.
        let reach = goal_distance(&floor, first, &options)?;
        let reachable: Vec<Point> = corners
            .iter()
            .copied()
            .filter(|&(x, y)| reach.get(x, y).is_finite())
            .collect();
        let mut places = vec![first];
        places.extend((1..PERSON_WAYPOINTS).map(|_| pick(&mut rng, &reachable)));
        let mut waypoints = vec![(first.0 as f64, first.1 as f64)];
        for leg in 0..places.len() {
            let (from, to) = (places[leg], places[(leg + 1) % places.len()]);
            if let Some(route) = plan(&floor, from, to, &options)?.route {
                waypoints.extend(route.cells[1..].iter().map(|&(x, y)| (x as f64, y as f64)));
            }
        }
        let (slow, fast) = PERSON_SPEEDS;
        walkers.push(Mover {
            size: (side, side),
            waypoints,
            speed: slow + (fast - slow) * rng.uniform(),
            looping: true,
            delay: 0.0,
        });
    }
    Ok(walkers)
}

/// A map whose free cells are the corners of a free `side` × `side` square of `grid`
/// (the rest obstacles).
fn fitting_corners(grid: &Grid<'_>, side: usize) -> Vec<u8> {
    let (width, height) = (grid.width(), grid.height());
    let cells = grid.cells();
    // Blocked cells in each row's window of `side` columns, then in the columns' of rows.
    let mut across = vec![0usize; width * height];
    for y in 0..height {
        let row = &cells[y * width..(y + 1) * width];
        let mut blocked = 0;
        for x in (0..width).rev() {
            blocked += usize::from(row[x] != 0);
            if x + side < width {
                blocked -= usize::from(row[x + side] != 0);
            }
            across[y * width + x] = blocked + usize::from(x + side > width);
        }
    }
    let mut fits = vec![2u8; width * height];
    for x in 0..width {
        let mut blocked = 0;
        for y in (0..height).rev() {
            blocked += across[y * width + x];
            if y + side < height {
                blocked -= across[(y + side) * width + x];
            }
            if blocked == 0 && y + side <= height {
                fits[y * width + x] = 0;
            }
        }
    }
    fits
}

#[cfg(test)]
mod tests {
    use super::*;

    fn door() -> Mover {
        Mover {
            size: (2, 1),
            waypoints: vec![(0.0, 0.0), (4.0, 0.0)],
            speed: 0.2,
            looping: true,
            delay: 0.0,
        }
    }

    #[test]
    fn a_mover_glides_between_waypoints_and_loops() {
        let mover = door();
        let near = |(x, y): (f64, f64), (ex, ey): (f64, f64)| {
            (x - ex).abs() < 1e-9 && (y - ey).abs() < 1e-9
        };
        // 0.1 m cells: 2 cells a second, 8 cells a lap.
        assert!(near(mover.corner(0.0, 0.1), (0.0, 0.0)));
        assert!(near(mover.corner(1.0, 0.1), (2.0, 0.0)));
        assert!(near(mover.corner(3.0, 0.1), (2.0, 0.0)));
        assert!(near(mover.corner(4.5, 0.1), (1.0, 0.0)));
        let once = Mover {
            looping: false,
            ..door()
        };
        assert!(near(once.corner(10.0, 0.1), (4.0, 0.0)));
        let late = Mover {
            delay: 2.0,
            ..door()
        };
        assert!(near(late.corner(1.5, 0.1), (0.0, 0.0)));
        assert!(near(late.corner(3.0, 0.1), (2.0, 0.0)));
        let never = Mover {
            delay: -1.0,
            ..door()
        };
        assert!(never.validate(4, None).is_err());
        let mut cells = Vec::new();
        mover.cells(0.25, 0.1, (10, 1), &mut cells);
        assert_eq!(cells, vec![0, 1, 2]);
    }

    #[test]
    fn movers_outside_the_map_or_without_speed_are_refused() {
        assert!(door().validate(1, Some((6, 2))).is_ok());
        let error = door().validate(1, Some((5, 2))).unwrap_err().to_string();
        assert_eq!(
            error,
            "moving obstacle 1: at waypoint (4, 0) its 2 x 1 cells leave the 5 x 2 map"
        );
        let still = Mover {
            speed: 0.0,
            ..door()
        };
        assert!(still.validate(2, None).is_err());
        let nowhere = Mover {
            waypoints: vec![(f64::NAN, 0.0)],
            ..door()
        };
        assert!(nowhere.validate(3, None).is_err());
        let far = Mover {
            waypoints: vec![(1e300, 0.0)],
            ..door()
        };
        let error = far.validate(5, Some((6, 2))).unwrap_err().to_string();
        assert_eq!(
            error,
            "moving obstacle 5: at waypoint (1e300, 0) its 2 x 1 cells leave the 6 x 2 map"
        );
    }

    #[test]
    fn people_walk_on_free_floor_clear_of_the_start() {
        let (width, height) = (30, 20);
        let mut cells = vec![0u8; width * height];
        for y in 0..height {
            cells[y * width + 15] = u8::from(!(8..14).contains(&y));
        }
        let grid = Grid::new(width, height, &cells)
            .unwrap()
            .with_cell_size(0.1)
            .unwrap();
        let walkers = people(&grid, 3, 7, &[(2, 2)]).unwrap();
        assert_eq!(walkers.len(), 3);
        for walker in &walkers {
            assert_eq!(walker.size, (5, 5));
            assert!(walker.validate(1, Some((width, height))).is_ok());
            let (x, y) = walker.waypoints[0];
            assert!(!((x..x + 5.0).contains(&2.0) && (y..y + 5.0).contains(&2.0)));
            for &(x, y) in &walker.waypoints {
                // Every corner along its path has its square free.
                let (x, y) = (x as usize, y as usize);
                assert!(
                    (y..y + 5).all(|row| (x..x + 5).all(|column| cells[row * width + column] == 0))
                );
            }
        }
        assert_eq!(walkers, people(&grid, 3, 7, &[(2, 2)]).unwrap());
    }
}
