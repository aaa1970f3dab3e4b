//! Changes of map cells, checked before anything is changed: cells inside the map,
//! values 0/1/2, a new map of the same shape, and the goal left free.

use crate::error::{Endpoint, Error};
use crate::lattice::{check_cells, Point};
use crate::state::CellState;

/// The changes that set `cells` (`(x, y)`) of a `width` × `height` map to `value`, as
/// (row-major index, value).
///
/// # Errors
/// [`Error::Parameter`] for a cell outside the map, [`Error::BadCellValue`] for a value
/// other than 0, 1 or 2.
pub(crate) fn checked_changes(
    cells: &[Point],
    value: u8,
    (width, height): (usize, usize),
) -> Result<Vec<(usize, u8)>, Error> {
    let mut changes = Vec::with_capacity(cells.len());
    for &(x, y) in cells {
        if x >= width || y >= height {
            return Err(outside(x as i128, y as i128, (width, height)));
        }
        if value > 2 {
            return Err(Error::BadCellValue {
                x,
                y,
                value: i64::from(value),
            });
        }
        changes.push((y * width + x, value));
    }
    Ok(changes)
}

/// The error of a cell `(x, y)` outside a map of `(width, height)` cells.
pub(crate) fn outside(x: i128, y: i128, (width, height): (usize, usize)) -> Error {
    Error::Parameter(format!(
        "cell ({x}, {y}) is outside the {width} x {height} map"
    ))
}

/// The cells where `cells` differs from `grid`, a map of `shape`.
///
/// # Errors
/// [`Error::ShapeMismatch`] for another number of cells, [`Error::BadCellValue`].
pub(crate) fn differences(
    grid: &[u8],
    (width, height): (usize, usize),
    cells: &[u8],
) -> Result<Vec<(usize, u8)>, Error> {
    check_cells(width, height, cells, 2)?;
    Ok(cells
        .iter()
        .zip(grid)
        .enumerate()
        .filter(|(_, (new, old))| new != old)
        .map(|(index, (&new, _))| (index, new))
        .collect())
}

/// The map state of a blocked code.
pub(crate) fn blocked_state(value: u8) -> CellState {
    if value == 1 {
        CellState::Wall
    } else {
        CellState::Obstacle
    }
}

/// `point` if it is a free cell of `grid`, a map `width` × `height`.
///
/// # Errors
/// [`Error::OutOfBounds`] or [`Error::Blocked`] for `endpoint`.
pub(crate) fn free_cell(
    grid: &[u8],
    (width, height): (usize, usize),
    endpoint: Endpoint,
    (x, y): Point,
) -> Result<Point, Error> {
    if x >= width || y >= height {
        return Err(Error::OutOfBounds {
            endpoint,
            x: x as i128,
            y: y as i128,
            width,
            height,
        });
    }
    match grid[y * width + x] {
        0 => Ok((x, y)),
        value => Err(Error::Blocked {
            endpoint,
            x,
            y,
            state: blocked_state(value),
        }),
    }
}

/// Whether `changes` (the last of a cell winning) leave `goal` free.
///
/// # Errors
/// [`Error::Blocked`] for the goal.
pub(crate) fn check_goal_stays_free(
    changes: &[(usize, u8)],
    goal: Point,
    width: usize,
) -> Result<(), Error> {
    let index = goal.1 * width + goal.0;
    match changes.iter().rev().find(|&&(cell, _)| cell == index) {
        Some(&(_, value)) if value != 0 => Err(Error::Blocked {
            endpoint: Endpoint::Goal,
            x: goal.0,
            y: goal.1,
            state: blocked_state(value),
        }),
        _ => Ok(()),
    }
}
