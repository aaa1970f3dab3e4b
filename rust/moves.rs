//! The moves from a cell on a lattice's traversable cells (docs/model.md §4): to a
//! traversable neighbour, and diagonally only between two traversable orthogonal cells
//! when corners may not be cut. Moves are symmetric, so they serve both ways.

use crate::bits::BitPlane;
use crate::direction::Direction;

/// Up to eight neighbours of a cell, row-major indices with the direction there.
#[derive(Clone, Copy)]
pub(crate) struct Moves {
    cells: [(usize, Direction); 8],
    len: usize,
}

impl Moves {
    /// The neighbours, each with `of` its direction (the move's cost).
    pub(crate) fn with<T>(self, of: impl Fn(Direction) -> T) -> impl Iterator<Item = (usize, T)> {
        let len = self.len;
        self.cells
            .into_iter()
            .take(len)
            .map(move |(cell, dir)| (cell, of(dir)))
    }
}

/// The neighbours of `cell` (row-major, in a `width` × `height` lattice) for which
/// `keep(x, y, dir)` holds, `(x, y)` being the cell.
#[inline]
fn neighbours_where(
    (width, height): (usize, usize),
    cell: usize,
    keep: impl Fn(usize, usize, Direction) -> bool,
) -> Moves {
    let (x, y) = (cell % width, cell / width);
    let mut moves = Moves {
        cells: [(0, Direction::N); 8],
        len: 0,
    };
    for dir in Direction::RING {
        let (dx, dy) = dir.offset();
        let (Some(nx), Some(ny)) = (x.checked_add_signed(dx), y.checked_add_signed(dy)) else {
            continue;
        };
        if nx < width && ny < height && keep(x, y, dir) {
            moves.cells[moves.len] = (ny * width + nx, dir);
            moves.len += 1;
        }
    }
    moves
}

/// The neighbours of `cell` inside the lattice.
#[inline]
pub(crate) fn neighbours(shape: (usize, usize), cell: usize) -> Moves {
    neighbours_where(shape, cell, |_, _, _| true)
}

/// The moves from `cell` to the cells of `traversable` (whatever the cell itself is).
#[inline]
pub(crate) fn moves(traversable: &BitPlane, cell: usize, corner_cutting: bool) -> Moves {
    let shape = (traversable.width(), traversable.height());
    neighbours_where(shape, cell, |x, y, dir| {
        let open = |(dx, dy): (isize, isize)| {
            let (Some(nx), Some(ny)) = (x.checked_add_signed(dx), y.checked_add_signed(dy)) else {
                return false;
            };
            nx < shape.0 && ny < shape.1 && traversable.get(nx, ny)
        };
        let (dx, dy) = dir.offset();
        open((dx, dy)) && (corner_cutting || !dir.is_diagonal() || open((dx, 0)) && open((0, dy)))
    })
}
