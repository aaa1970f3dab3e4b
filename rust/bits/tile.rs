//! Bit planes stored as 8 × 8 tiles, and the spreads of one step on them.

use super::BitPlane;
use std::fmt;

/// A bit plane stored as 8 × 8 tiles, one `u64` per tile: bit `8 * row + column` of a
/// tile is the cell `(8 * tile_x + column, 8 * tile_y + row)`.
///
/// A wave front crosses a row word one cell per tick but a tile several, so kernels
/// that visit the words a front touches do fewer visits on tiles. A border of empty
/// tiles surrounds the lattice, so the eight neighbour tiles of every interior tile
/// exist; indices count the border too, so arrays of per-tile data indexed like the
/// tiles need no other numbering. Cells past the lattice's last row or column are 0
/// like the padding bits of a [`BitPlane`].
#[derive(Clone, PartialEq, Eq)]
pub struct TilePlane {
    width: usize,
    height: usize,
    /// Tiles in a row, the two border tiles included.
    stride: usize,
    words: Vec<u64>,
}

/// Tile bits of column 0 (bit 0 of each byte).
pub const TILE_FIRST_COLUMN: u64 = 0x0101_0101_0101_0101;
/// Tile bits of column 7 (bit 7 of each byte).
pub const TILE_LAST_COLUMN: u64 = 0x8080_8080_8080_8080;
/// Tile bits of row 0 (the low byte).
pub const TILE_FIRST_ROW: u64 = 0x0000_0000_0000_00ff;
/// Tile bits of row 7 (the high byte).
pub const TILE_LAST_ROW: u64 = 0xff00_0000_0000_0000;

/// Where the bits of a tile's cells go after one step: `[own, N, S, E, W, NE, NW, SE,
/// SW]`, each word for the tile at that side of the source tile (see [`TilePlane::neighbour`]).
pub type TileSpread = [u64; 9];

/// Index in a [`TileSpread`] (and offset number of [`TilePlane::neighbour`]) of each side.
pub mod side {
    /// The source tile itself.
    pub const OWN: usize = 0;
    /// The tile above.
    pub const N: usize = 1;
    /// The tile below.
    pub const S: usize = 2;
    /// The tile to the right.
    pub const E: usize = 3;
    /// The tile to the left.
    pub const W: usize = 4;
    /// Above and to the right.
    pub const NE: usize = 5;
    /// Above and to the left.
    pub const NW: usize = 6;
    /// Below and to the right.
    pub const SE: usize = 7;
    /// Below and to the left.
    pub const SW: usize = 8;
}

impl TilePlane {
    /// The tiles of `plane`.
    pub fn from_plane(plane: &BitPlane) -> TilePlane {
        let (width, height) = (plane.width(), plane.height());
        let tiles_x = width.div_ceil(8);
        let stride = tiles_x + 2;
        let rows = height.div_ceil(8) + 2;
        let mut tiles = TilePlane {
            width,
            height,
            stride,
            words: vec![0; rows * stride],
        };
        for y in 0..height {
            let first = tiles.index(0, y / 8);
            let shift = 8 * (y % 8);
            for (word_index, &word) in plane.row(y).iter().enumerate() {
                // Byte k of a row word is the row's part of tile 8 * word_index + k.
                let tile_count = (tiles_x - 8 * word_index).min(8);
                for byte in 0..tile_count {
                    let bits = word >> (8 * byte) & 0xff;
                    tiles.words[first + 8 * word_index + byte] |= bits << shift;
                }
            }
        }
        tiles
    }

    /// Columns of the lattice.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows of the lattice.
    pub fn height(&self) -> usize {
        self.height
    }

    /// All tile words, border tiles included.
    pub fn words(&self) -> &[u64] {
        &self.words
    }

    /// All tile words, mutable; callers leave border tiles and cells outside the lattice 0.
    pub fn words_mut(&mut self) -> &mut [u64] {
        &mut self.words
    }

    /// The index of tile `(tile_x, tile_y)`, counted from the lattice's first tile.
    #[inline]
    pub fn index(&self, tile_x: usize, tile_y: usize) -> usize {
        (tile_y + 1) * self.stride + tile_x + 1
    }

    /// The tile index and bit of cell `(x, y)`.
    #[inline]
    pub fn locate(&self, x: usize, y: usize) -> (usize, u64) {
        (self.index(x / 8, y / 8), 1u64 << (8 * (y % 8) + x % 8))
    }

    /// The cell `(x, y)` of bit 0 of tile `index` (an interior tile).
    #[inline]
    pub fn origin(&self, index: usize) -> (usize, usize) {
        ((index % self.stride - 1) * 8, (index / self.stride - 1) * 8)
    }

    /// Tiles in a row of the lattice, border tiles not counted.
    #[inline]
    pub fn tiles_per_row(&self) -> usize {
        self.width.div_ceil(8)
    }

    /// The index of the tile at side `side` (a [`side`] constant) of interior tile `index`.
    #[inline]
    pub fn neighbour(&self, index: usize, side: usize) -> usize {
        index.wrapping_add_signed(self.offset(side))
    }

    /// What to add to a tile's index for the tile at side `side` (a [`side`] constant).
    #[inline]
    pub fn offset(&self, side: usize) -> isize {
        let stride = self.stride as isize;
        match side {
            side::N => -stride,
            side::S => stride,
            side::E => 1,
            side::W => -1,
            side::NE => 1 - stride,
            side::NW => -1 - stride,
            side::SE => stride + 1,
            side::SW => stride - 1,
            _ => 0,
        }
    }

    /// The cell `(x, y)`.
    pub fn get(&self, x: usize, y: usize) -> bool {
        let (index, bit) = self.locate(x, y);
        self.words[index] & bit != 0
    }
}

impl fmt::Debug for TilePlane {
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        super::write_cells(formatter, self.width, self.height, |x, y| self.get(x, y))
    }
}

/// The cells one lateral step (N, S, E or W) from the set cells of a tile, by side.
#[inline(always)]
pub fn spread_tile_lateral(bits: u64) -> TileSpread {
    [
        // Inside the tile: a row up (>> 8), a row down (<< 8), a column right (<< 1,
        // dropping what wrapped into column 0) and a column left (>> 1, dropping what
        // wrapped into column 7).
        bits >> 8 | bits << 8 | (bits << 1 & !TILE_FIRST_COLUMN) | (bits >> 1 & !TILE_LAST_COLUMN),
        // Row 0 steps north into row 7 of the tile above.
        (bits & TILE_FIRST_ROW) << 56,
        // Row 7 steps south into row 0 of the tile below.
        bits >> 56,
        // Column 7 steps east into column 0 of the tile to the right.
        (bits & TILE_LAST_COLUMN) >> 7,
        // Column 0 steps west into column 7 of the tile to the left.
        (bits & TILE_FIRST_COLUMN) << 7,
        0,
        0,
        0,
        0,
    ]
}

/// The cells one diagonal step from a tile's set cells. `sources` are the cells allowed
/// to step in each direction of [`Direction::DIAGONAL`] (NE, SE, SW, NW): all the same
/// word when corners may be cut.
#[inline(always)]
pub fn spread_tile_diagonal(sources: [u64; 4]) -> TileSpread {
    let [ne, se, sw, nw] = sources;
    [
        // Inside the tile, bit b moves to b - 7 (NE), b - 9 (NW), b + 9 (SE), b + 7 (SW);
        // a step east that wrapped lands in column 0, one west in column 7: masked.
        (ne >> 7 & !TILE_FIRST_COLUMN)
            | (nw >> 9 & !TILE_LAST_COLUMN)
            | (se << 9 & !TILE_FIRST_COLUMN)
            | (sw << 7 & !TILE_LAST_COLUMN),
        // Tile above: row 0 moves to row 7 (+56), one column right (+1) or left (-1);
        // column 7 (NE) and column 0 (NW) go to the corner tiles instead.
        (ne & TILE_FIRST_ROW & !TILE_LAST_COLUMN) << 57
            | (nw & TILE_FIRST_ROW & !TILE_FIRST_COLUMN) << 55,
        // Tile below: row 7 moves to row 0 (-56), one column right or left.
        (se & TILE_LAST_ROW & !TILE_LAST_COLUMN) >> 55
            | (sw & TILE_LAST_ROW & !TILE_FIRST_COLUMN) >> 57,
        // Tile to the right: column 7 moves to column 0 (-7), one row up (-8) or down (+8).
        (ne & TILE_LAST_COLUMN & !TILE_FIRST_ROW) >> 15
            | (se & TILE_LAST_COLUMN & !TILE_LAST_ROW) << 1,
        // Tile to the left: column 0 moves to column 7 (+7), one row up or down.
        (nw & TILE_FIRST_COLUMN & !TILE_FIRST_ROW) >> 1
            | (sw & TILE_FIRST_COLUMN & !TILE_LAST_ROW) << 15,
        // Corner tiles: one corner cell each, to the opposite corner.
        (ne & 1 << 7) << 49,
        (nw & 1) << 63,
        se >> 63,
        (sw >> 49) & 1 << 7,
    ]
}

/// The cells one lateral step from `lateral` or one diagonal step from `diagonal` (any
/// diagonal direction: corners may be cut), by side: the word-wise union of
/// [`spread_tile_lateral`] and [`spread_tile_diagonal`], in fewer operations. A
/// diagonal step is a step east or west followed by one north or south, and the column
/// masks that drop what a step east or west wraps hold for every row, so the diagonal
/// spread is the vertical spread of the horizontal one.
#[inline(always)]
pub fn spread_tile_step(lateral: u64, diagonal: u64) -> TileSpread {
    // One column east or west inside the tile, without wrapping into the next row.
    let across = |bits: u64| (bits << 1 & !TILE_FIRST_COLUMN) | (bits >> 1 & !TILE_LAST_COLUMN);
    // One row north or south inside the tile (rows 0 and 7 shift out of the word).
    let up_down = |bits: u64| bits >> 8 | bits << 8;
    // The cells a vertical step leaves from: lateral sources and the diagonal ones
    // moved a column already.
    let diagonal_across = across(diagonal);
    let vertical = lateral | diagonal_across;
    // Column 7 and column 0 of the sources, moved to column 0 / 7 of the tile beside.
    let east = |bits: u64| (bits & TILE_LAST_COLUMN) >> 7;
    let west = |bits: u64| (bits & TILE_FIRST_COLUMN) << 7;
    [
        across(lateral) | up_down(vertical),
        // Row 0 steps north into row 7 of the tile above, row 7 south into row 0 below.
        (vertical & TILE_FIRST_ROW) << 56,
        vertical >> 56,
        // Into the tile beside: lateral sources in the same row, diagonal ones a row up
        // or down (within the tile beside: rows 0 and 7 shift out).
        east(lateral) | up_down(east(diagonal)),
        west(lateral) | up_down(west(diagonal)),
        // Corner tiles: one corner cell each, to the opposite corner.
        (diagonal & 1 << 7) << 49,
        (diagonal & 1) << 63,
        diagonal >> 63,
        (diagonal >> 49) & 1 << 7,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bits::plane_with;
    use crate::direction::Direction;

    fn spread_cells(spread: TileSpread) -> Vec<(isize, isize)> {
        let offsets = [
            (0, 0),
            (0, -1),
            (0, 1),
            (1, 0),
            (-1, 0),
            (1, -1),
            (-1, -1),
            (1, 1),
            (-1, 1),
        ];
        let mut cells = Vec::new();
        for (word, (tile_x, tile_y)) in spread.into_iter().zip(offsets) {
            for bit in 0..64 {
                if word >> bit & 1 == 1 {
                    cells.push((8 + 8 * tile_x + bit % 8, 8 + 8 * tile_y + bit / 8));
                }
            }
        }
        cells.sort_unstable();
        cells
    }

    #[test]
    fn tile_step_is_the_union_of_both_spreads() {
        // Random words (a fixed xorshift sequence) and every single cell.
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let singles = (0..64).flat_map(|bit| [(1u64 << bit, 0), (0, 1u64 << bit)]);
        let random: Vec<(u64, u64)> = (0..2000).map(|_| (next() & next(), next())).collect();
        for (lateral, diagonal) in singles.chain(random) {
            let lateral_spread = spread_tile_lateral(lateral);
            let diagonal_spread = spread_tile_diagonal([diagonal; 4]);
            let union: TileSpread =
                std::array::from_fn(|side| lateral_spread[side] | diagonal_spread[side]);
            assert_eq!(
                spread_tile_step(lateral, diagonal),
                union,
                "{lateral:#x} {diagonal:#x}"
            );
        }
    }

    #[test]
    fn tile_spreads_move_each_cell_one_step() {
        for bit in 0..64isize {
            let (x, y) = (8 + bit % 8, 8 + bit / 8);
            let source = 1u64 << bit;
            let mut lateral: Vec<_> = Direction::LATERAL
                .iter()
                .map(|dir| (x + dir.offset().0, y + dir.offset().1))
                .collect();
            lateral.sort_unstable();
            assert_eq!(
                spread_cells(spread_tile_lateral(source)),
                lateral,
                "bit {bit}"
            );
            for (number, dir) in Direction::DIAGONAL.into_iter().enumerate() {
                // Only the direction given the source may move.
                let mut sources = [0u64; 4];
                sources[number] = source;
                let (dx, dy) = dir.offset();
                assert_eq!(
                    spread_cells(spread_tile_diagonal(sources)),
                    vec![(x + dx, y + dy)],
                    "bit {bit} {dir:?}"
                );
            }
        }
    }

    #[test]
    fn tile_plane_holds_the_cells_of_the_plane() {
        for (width, height) in [
            (1, 1),
            (7, 9),
            (8, 8),
            (63, 17),
            (64, 64),
            (65, 3),
            (130, 20),
        ] {
            let cells: Vec<(usize, usize)> = (0..width * height)
                .filter(|index| index % 7 == 0 || index % 11 == 3)
                .map(|index| (index % width, index / width))
                .collect();
            let plane = plane_with(width, height, &cells);
            let tiles = TilePlane::from_plane(&plane);
            for y in 0..height {
                for x in 0..width {
                    assert_eq!(
                        tiles.get(x, y),
                        plane.get(x, y),
                        "{width}x{height} ({x}, {y})"
                    );
                }
            }
            assert_eq!(
                tiles.words().iter().map(|w| w.count_ones()).sum::<u32>() as usize,
                plane.count_ones()
            );
            let (index, _) = tiles.locate(width - 1, height - 1);
            assert_eq!(
                tiles.origin(index),
                ((width - 1) / 8 * 8, (height - 1) / 8 * 8)
            );
            for side in 0..9 {
                assert!(tiles.neighbour(index, side) < tiles.words().len());
            }
        }
    }
}
