//! The map a plan starts from: row-major cells 0 free, 1 wall, 2 obstacle
//! (docs/model.md §1), checked once, with its cell size.

use crate::error::{Endpoint, Error};
use crate::lattice::{check_cells, Lattice, Point};
use crate::state::CellState;

/// A checked view of a map: `width` × `height` row-major cells, each 0 (free), 1 (wall)
/// or 2 (obstacle), and the metres per cell (1 when the map has no cell size, so that
/// lengths come out in cells).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid<'a> {
    width: usize,
    height: usize,
    cells: &'a [u8],
    cell_size: f64,
}

impl<'a> Grid<'a> {
    /// The map of `cells`, `cells[y * width + x]`.
    ///
    /// # Errors
    /// [`Error::EmptyMap`], [`Error::ShapeMismatch`], or [`Error::BadCellValue`] for the
    /// first cell that is not 0, 1 or 2.
    ///
    /// ```
    /// use caplan::Grid;
    /// let grid = Grid::new(3, 1, &[0, 1, 2]).unwrap();
    /// assert_eq!((grid.width(), grid.height()), (3, 1));
    /// assert!(Grid::new(2, 1, &[0, 3]).is_err());
    /// ```
    pub fn new(width: usize, height: usize, cells: &'a [u8]) -> Result<Grid<'a>, Error> {
        check_cells(width, height, cells, 2)?;
        Ok(Grid {
            width,
            height,
            cells,
            cell_size: 1.0,
        })
    }

    /// The same map with `metres` per cell.
    ///
    /// # Errors
    /// [`Error::Parameter`] when the size is not positive and finite.
    pub fn with_cell_size(self, metres: f64) -> Result<Grid<'a>, Error> {
        if !(metres.is_finite() && metres > 0.0) {
            return Err(Error::Parameter(format!(
                "cell size must be a positive finite number of metres, not {metres}"
            )));
        }
        Ok(Grid {
            cell_size: metres,
            ..self
        })
    }

    /// Columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The cells, row-major.
    pub fn cells(&self) -> &'a [u8] {
        self.cells
    }

    /// Metres per cell (1 for a map without a cell size).
    pub fn cell_size(&self) -> f64 {
        self.cell_size
    }

    /// `point` if it lies inside the map on a free cell.
    ///
    /// # Errors
    /// [`Error::OutOfBounds`] or [`Error::Blocked`], naming `endpoint`.
    pub fn check_endpoint(&self, endpoint: Endpoint, point: Point) -> Result<Point, Error> {
        let (x, y) = point;
        if x >= self.width || y >= self.height {
            return Err(Error::OutOfBounds {
                endpoint,
                x: x as i128,
                y: y as i128,
                width: self.width,
                height: self.height,
            });
        }
        let state = match self.cells[y * self.width + x] {
            1 => Some(CellState::Wall),
            2 => Some(CellState::Obstacle),
            _ => None,
        };
        match state {
            Some(state) => Err(Error::Blocked {
                endpoint,
                x,
                y,
                state,
            }),
            None => Ok(point),
        }
    }

    /// The map's lattice, without endpoints.
    pub fn map_lattice(&self) -> Lattice {
        let mut lattice = Lattice::new(self.width, self.height);
        // Codes 0..=2 only (checked): bit 0 marks the walls, bit 1 the obstacles.
        [lattice.wall, lattice.obstacle] =
            crate::bits::pack_low_bits(self.cells, self.width, self.height);
        lattice
    }

    /// The map's lattice with the endpoints written in (docs/model.md §1: before phase
    /// 1, so the enlargement never covers them). Start over goal when they coincide:
    /// the route is the one cell.
    ///
    /// # Errors
    /// Those of [`Grid::check_endpoint`], the start checked first.
    pub fn lattice(&self, start: Option<Point>, goal: Option<Point>) -> Result<Lattice, Error> {
        let start = start
            .map(|point| self.check_endpoint(Endpoint::Start, point))
            .transpose()?;
        let goal = goal
            .map(|point| self.check_endpoint(Endpoint::Goal, point))
            .transpose()?;
        let mut lattice = self.map_lattice();
        if let Some(goal) = goal {
            lattice.set_goal(goal);
        }
        if let Some(start) = start {
            lattice.set_start(start);
        }
        Ok(lattice)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::map_from_text;

    #[test]
    fn endpoints_are_checked_start_first() {
        let (width, height, cells) = map_from_text("..#\n...");
        let grid = Grid::new(width, height, &cells).unwrap();
        assert!(matches!(
            grid.lattice(Some((3, 0)), Some((2, 0))),
            Err(Error::OutOfBounds {
                endpoint: Endpoint::Start,
                ..
            })
        ));
        let blocked = grid.lattice(Some((0, 0)), Some((2, 0))).unwrap_err();
        assert_eq!(blocked.to_string(), "goal (2, 0) is on an obstacle cell");
        let lattice = grid.lattice(Some((1, 1)), Some((1, 1))).unwrap();
        assert_eq!(lattice.state(1, 1), CellState::Start);
    }

    #[test]
    fn cell_sizes_are_positive_and_finite() {
        let grid = Grid::new(1, 1, &[0]).unwrap();
        assert_eq!(grid.cell_size(), 1.0);
        assert_eq!(grid.with_cell_size(0.07).unwrap().cell_size(), 0.07);
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(grid.with_cell_size(bad).is_err());
        }
    }
}
