//! Masked shifts of bit planes: the neighbour of every cell of a word at once.
//!
//! `neighbour_word(plane, dir, y, word, fill)` is the word whose bit for cell
//! `(x, y)` holds the plane's bit of the neighbour `(x + dx, y + dy)`, with
//! `fill` standing for every neighbour outside the lattice (SPEC §0: outside
//! behaves as wall). `spread_word` is the opposite direction of travel: it
//! moves a word of source bits onto the cells they reach.

use crate::lattice::BitPlane;
use std::fmt;

/// The eight Moore directions (N is y-1, E is x+1), in SPEC ring order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// y-1
    N,
    /// x+1, y-1
    NE,
    /// x+1
    E,
    /// x+1, y+1
    SE,
    /// y+1
    S,
    /// x-1, y+1
    SW,
    /// x-1
    W,
    /// x-1, y-1
    NW,
}

impl Direction {
    /// The ring order N, NE, E, SE, S, SW, W, NW.
    pub const RING: [Direction; 8] = [
        Direction::N,
        Direction::NE,
        Direction::E,
        Direction::SE,
        Direction::S,
        Direction::SW,
        Direction::W,
        Direction::NW,
    ];
    /// The lateral directions.
    pub const LATERAL: [Direction; 4] = [Direction::N, Direction::E, Direction::S, Direction::W];
    /// The diagonal directions.
    pub const DIAGONAL: [Direction; 4] =
        [Direction::NE, Direction::SE, Direction::SW, Direction::NW];

    /// `(dx, dy)` of one step.
    pub fn offset(self) -> (isize, isize) {
        match self {
            Direction::N => (0, -1),
            Direction::NE => (1, -1),
            Direction::E => (1, 0),
            Direction::SE => (1, 1),
            Direction::S => (0, 1),
            Direction::SW => (-1, 1),
            Direction::W => (-1, 0),
            Direction::NW => (-1, -1),
        }
    }

    /// Whether the step is diagonal.
    pub fn is_diagonal(self) -> bool {
        let (dx, dy) = self.offset();
        dx != 0 && dy != 0
    }

    /// The two lateral directions a diagonal step passes between (itself twice if lateral).
    pub fn components(self) -> (Direction, Direction) {
        match self {
            Direction::NE => (Direction::N, Direction::E),
            Direction::SE => (Direction::S, Direction::E),
            Direction::SW => (Direction::S, Direction::W),
            Direction::NW => (Direction::N, Direction::W),
            lateral => (lateral, lateral),
        }
    }
}

/// Bit `x` holds the plane's bit at `(x + dx, y + dy)` for the cells of word `word` of
/// row `y`; neighbours outside the lattice read as `fill`. Padding bits of the result are 0.
#[inline]
pub fn neighbour_word(plane: &BitPlane, dir: Direction, y: usize, word: usize, fill: bool) -> u64 {
    let (dx, dy) = dir.offset();
    let mask = plane.valid_mask(word);
    let Some(row_index) = y.checked_add_signed(dy).filter(|&row| row < plane.height()) else {
        return if fill { mask } else { 0 };
    };
    let row = plane.row(row_index);
    let last = plane.words_per_row() - 1;
    let bits = match dx {
        // East neighbour: every bit moves one place down; bit 63 comes from the next word,
        // and the last column's neighbour is outside.
        1 => {
            let next = if word < last { row[word + 1] << 63 } else { 0 };
            let mut bits = row[word] >> 1 | next;
            if word == last && fill {
                bits |= 1u64 << ((plane.width() - 1) % 64);
            }
            bits
        }
        // West neighbour: every bit moves one place up; bit 0 comes from the previous
        // word, and the first column's neighbour is outside.
        -1 => {
            let previous = if word > 0 {
                row[word - 1] >> 63
            } else {
                fill as u64
            };
            row[word] << 1 | previous
        }
        _ => row[word],
    };
    bits & mask
}

/// The cells reached from source bits `bits` in word `word` of row `y` by one step in
/// `dir`: calls `reach(row, word, bits)` for each (at most two) target word with bits.
/// Steps that leave the lattice are dropped.
#[inline]
pub fn spread_word(
    plane: &BitPlane,
    dir: Direction,
    y: usize,
    word: usize,
    bits: u64,
    mut reach: impl FnMut(usize, usize, u64),
) {
    let (dx, dy) = dir.offset();
    let Some(row) = y.checked_add_signed(dy).filter(|&row| row < plane.height()) else {
        return;
    };
    match dx {
        // Moving east: cell x reaches x + 1, so bits move up; bit 63 crosses into the next word.
        1 => {
            let here = bits << 1 & plane.valid_mask(word);
            if here != 0 {
                reach(row, word, here);
            }
            let carry = bits >> 63;
            if carry != 0 && word + 1 < plane.words_per_row() {
                reach(row, word + 1, carry);
            }
        }
        // Moving west: bits move down; bit 0 crosses into the previous word's bit 63.
        -1 => {
            let here = bits >> 1;
            if here != 0 {
                reach(row, word, here);
            }
            let carry = bits << 63;
            if carry != 0 && word > 0 {
                reach(row, word - 1, carry);
            }
        }
        _ => {
            if bits != 0 {
                reach(row, word, bits);
            }
        }
    }
}

/// Packs bit `k` of each row-major byte cell (`cells[y * width + x]`) into plane `k`:
/// for cells known to hold codes below `2^K`, each code's bits apart. Eight cells a
/// step and no comparison, so it is the fast path for a validated map (0 free, 1 wall,
/// 2 obstacle: plane 0 the walls, plane 1 the obstacles).
///
/// # Panics
/// When `cells` does not hold `width * height` bytes.
///
/// ```
/// use caplan::bits::pack_low_bits;
/// let [walls, obstacles] = pack_low_bits(&[0, 1, 2, 1], 2, 2);
/// assert!(walls.get(1, 0) && walls.get(1, 1) && obstacles.get(0, 1));
/// ```
pub fn pack_low_bits<const K: usize>(cells: &[u8], width: usize, height: usize) -> [BitPlane; K] {
    assert_eq!(
        cells.len(),
        width * height,
        "cells must hold width x height bytes"
    );
    let mut planes: [BitPlane; K] = std::array::from_fn(|_| BitPlane::new(width, height));
    let words_per_row = width.div_ceil(64);
    for (y, row) in cells.chunks_exact(width.max(1)).enumerate().take(height) {
        for (word, chunk) in row.chunks(64).enumerate() {
            let mut bits = [0u64; K];
            for (group, bytes) in chunk.chunks(8).enumerate() {
                let packed = load_bytes(bytes);
                for (k, plane_bits) in bits.iter_mut().enumerate() {
                    *plane_bits |= byte_bits(packed >> k & 0x0101_0101_0101_0101) << (8 * group);
                }
            }
            for (plane, word_bits) in planes.iter_mut().zip(bits) {
                plane.words_mut()[y * words_per_row + word] = word_bits;
            }
        }
    }
    planes
}

/// Up to eight bytes as one little-endian word, missing bytes 0.
#[inline]
fn load_bytes(bytes: &[u8]) -> u64 {
    // Eight bytes are one load; only a row's last group may be shorter.
    match <[u8; 8]>::try_from(bytes) {
        Ok(eight) => u64::from_le_bytes(eight),
        Err(_) => {
            let mut eight = [0u8; 8];
            eight[..bytes.len()].copy_from_slice(bytes);
            u64::from_le_bytes(eight)
        }
    }
}

/// Packs row-major byte cells (`cells[y * width + x]`) into one bit plane per entry of
/// `codes`: plane `k` holds the cells equal to `codes[k]` (each code below 8, like the
/// SPEC §1 states). One pass, eight cells per step.
///
/// # Panics
/// When `cells` does not hold `width * height` bytes or a code is 8 or more.
///
/// ```
/// use caplan::bits::pack_codes;
/// let [walls, obstacles] = pack_codes(&[0, 1, 2, 1], 2, 2, [1, 2]);
/// assert!(walls.get(1, 0) && walls.get(1, 1) && obstacles.get(0, 1));
/// ```
pub fn pack_codes<const K: usize>(
    cells: &[u8],
    width: usize,
    height: usize,
    codes: [u8; K],
) -> [BitPlane; K] {
    assert_eq!(
        cells.len(),
        width * height,
        "cells must hold width x height bytes"
    );
    assert!(codes.iter().all(|&code| code < 8), "codes must be below 8");
    let mut planes: [BitPlane; K] = std::array::from_fn(|_| BitPlane::new(width, height));
    let words_per_row = width.div_ceil(64);
    for (y, row) in cells.chunks_exact(width.max(1)).enumerate().take(height) {
        for (word, chunk) in row.chunks(64).enumerate() {
            // Bits 0, 1, 2 of each cell's byte, and whether any higher bit is set.
            let mut low = [0u64; 3];
            let mut high = 0u64;
            for (group, bytes) in chunk.chunks(8).enumerate() {
                let packed = load_bytes(bytes);
                let shift = 8 * group;
                for (bit, plane_bits) in low.iter_mut().enumerate() {
                    *plane_bits |= byte_bits(packed >> bit & 0x0101_0101_0101_0101) << shift;
                }
                // Bytes of 8 or more: (byte >> 3) + 0x7f reaches 0x80 exactly when not 0.
                let above = (packed >> 3 & 0x1f1f_1f1f_1f1f_1f1f) + 0x7f7f_7f7f_7f7f_7f7f;
                high |= byte_bits(above >> 7 & 0x0101_0101_0101_0101) << shift;
            }
            for (plane, &code) in planes.iter_mut().zip(&codes) {
                // A cell equals the code when each of its low bits equals the code's and
                // no higher bit is set.
                let matches = low.iter().enumerate().fold(!high, |matches, (bit, &bits)| {
                    matches & if code >> bit & 1 == 1 { bits } else { !bits }
                });
                let valid = if chunk.len() == 64 {
                    !0
                } else {
                    (1u64 << chunk.len()) - 1
                };
                plane.words_mut()[y * words_per_row + word] = matches & valid;
            }
        }
    }
    planes
}

/// The byte-wise bits `bits` (only bit 0 of each byte set) gathered into the low byte:
/// bit `i` is byte `i`'s bit. The multiplication moves byte `i`'s bit to bit 56 + i,
/// with no carries into the top byte.
#[inline]
fn byte_bits(bits: u64) -> u64 {
    bits.wrapping_mul(0x0102_0408_1020_4080) >> 56
}

/// The 3 × 3 dilation of `plane`: the cells with any set cell among themselves and
/// their eight neighbours, cells outside the lattice reading as `fill`. A row pass ORs
/// each row with itself shifted one column either way, then a column pass ORs each row
/// with the rows above and below. Padding bits stay 0.
pub fn dilate(plane: &BitPlane, fill: bool) -> BitPlane {
    let (width, height) = (plane.width(), plane.height());
    let words_per_row = plane.words_per_row();
    let fill_word = if fill { !0u64 } else { 0 };
    let mut rows = BitPlane::new(width, height);
    for y in 0..height {
        let source = plane.row(y);
        for word in 0..words_per_row {
            // Padding bits of the last word stand for the cells past the last column.
            let padding = fill_word & !plane.valid_mask(word);
            let here = source[word] | padding;
            let previous = if word > 0 {
                source[word - 1]
            } else {
                fill_word
            };
            let next = if word + 1 < words_per_row {
                source[word + 1]
            } else {
                fill_word
            };
            // Bit x ORs bits x - 1 (`<< 1`, bit 0 from the previous word's bit 63) and
            // x + 1 (`>> 1`, bit 63 from the next word's bit 0).
            let spread = here | here << 1 | previous >> 63 | here >> 1 | next << 63;
            rows.words_mut()[y * words_per_row + word] = spread & plane.valid_mask(word);
        }
    }
    let mut dilated = BitPlane::new(width, height);
    for y in 0..height {
        for word in 0..words_per_row {
            let mask = plane.valid_mask(word);
            let at = |row: Option<usize>| match row.filter(|&row| row < height) {
                Some(row) => rows.words()[row * words_per_row + word],
                None => fill_word & mask,
            };
            let bits = at(y.checked_sub(1)) | at(Some(y)) | at(Some(y + 1));
            dilated.words_mut()[y * words_per_row + word] = bits;
        }
    }
    dilated
}

/// The eight neighbour words of word `word` of row `y`, in ring order (N, NE, E, SE, S,
/// SW, W, NW): word `k` holds, for each cell of the word, the plane's bit of its
/// neighbour in direction `Direction::RING[k]`, `fill` outside the lattice. The same as
/// eight calls of [`neighbour_word`], reading the 3 × 3 words around once.
#[inline]
pub fn ring_words(plane: &BitPlane, y: usize, word: usize, fill: bool) -> [u64; 8] {
    let fill_word = if fill { !0 } else { 0 };
    let last = plane.words_per_row() - 1;
    let valid = plane.valid_mask(word);
    // (previous, this, next) word of a row; rows and words outside read as `fill`, and
    // so do the padding bits of the last word (cells past the last column).
    let read = |row: Option<usize>| -> (u64, u64, u64) {
        let Some(row) = row.filter(|&row| row < plane.height()) else {
            return (fill_word, fill_word, fill_word);
        };
        let words = plane.row(row);
        let previous = if word > 0 { words[word - 1] } else { fill_word };
        let next = if word < last {
            words[word + 1]
        } else {
            fill_word
        };
        (previous, words[word] | (fill_word & !valid), next)
    };
    // East neighbour: bit x takes bit x + 1, bit 63 the next word's bit 0.
    let east = |(_, this, next): (u64, u64, u64)| this >> 1 | next << 63;
    // West neighbour: bit x takes bit x - 1, bit 0 the previous word's bit 63.
    let west = |(previous, this, _): (u64, u64, u64)| this << 1 | previous >> 63;
    let above = read(y.checked_sub(1));
    let here = read(Some(y));
    let below = read(Some(y + 1));
    [
        above.1,
        east(above),
        east(here),
        east(below),
        below.1,
        west(below),
        west(here),
        west(above),
    ]
    .map(|bits| bits & valid)
}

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
        for y in 0..self.height {
            let line: String = (0..self.width)
                .map(|x| if self.get(x, y) { '1' } else { '0' })
                .collect();
            writeln!(formatter, "{line}")?;
        }
        Ok(())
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

    fn plane_with(width: usize, height: usize, cells: &[(usize, usize)]) -> BitPlane {
        let mut plane = BitPlane::new(width, height);
        for &(x, y) in cells {
            plane.set(x, y, true);
        }
        plane
    }

    #[test]
    fn neighbour_word_reads_across_word_boundaries() {
        for width in [1, 2, 63, 64, 65, 127, 128, 129] {
            let cells: Vec<(usize, usize)> = [0, 62, 63, 64, 65, 127, 128, width - 1]
                .into_iter()
                .filter(|&x| x < width)
                .flat_map(|x| [(x, 0), (x, 1)])
                .collect();
            let plane = plane_with(width, 3, &cells);
            for dir in Direction::RING {
                for fill in [false, true] {
                    let (dx, dy) = dir.offset();
                    for y in 0..3 {
                        for x in 0..width {
                            let word = neighbour_word(&plane, dir, y, x / 64, fill);
                            let (nx, ny) = (x as isize + dx, y as isize + dy);
                            let expected = if nx < 0 || ny < 0 || nx >= width as isize || ny >= 3 {
                                fill
                            } else {
                                plane.get(nx as usize, ny as usize)
                            };
                            assert_eq!(
                                word >> (x % 64) & 1 == 1,
                                expected,
                                "{width} {dir:?} {x},{y}"
                            );
                            assert_eq!(word & !plane.valid_mask(x / 64), 0);
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn spread_word_is_the_inverse_of_neighbour_word() {
        for width in [1, 63, 64, 65, 129] {
            for dir in Direction::RING {
                for x in [0, 63, 64, width - 1].into_iter().filter(|&x| x < width) {
                    let plane = BitPlane::new(width, 3);
                    let mut reached = Vec::new();
                    spread_word(
                        &plane,
                        dir,
                        1,
                        x / 64,
                        1u64 << (x % 64),
                        |row, word, bits| reached.push((row, word, bits)),
                    );
                    let (dx, dy) = dir.offset();
                    let target = (x as isize + dx, 1 + dy);
                    if target.0 < 0 || target.0 >= width as isize {
                        assert!(reached.is_empty());
                    } else {
                        let tx = target.0 as usize;
                        assert_eq!(
                            reached,
                            vec![(target.1 as usize, tx / 64, 1u64 << (tx % 64))]
                        );
                    }
                }
            }
        }
    }

    /// The cells of a spread, as `(x, y)` around a source tile whose origin is (8, 8).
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

    #[test]
    fn ring_words_equal_neighbour_words() {
        // Kernels index ring words by `Direction as usize`.
        for (k, dir) in Direction::RING.into_iter().enumerate() {
            assert_eq!(dir as usize, k);
        }
        for width in [1, 2, 63, 64, 65, 129] {
            let cells: Vec<(usize, usize)> = (0..width * 4)
                .filter(|index| index % 3 == 0 || index % 7 == 1)
                .map(|index| (index % width, index / width))
                .collect();
            let plane = plane_with(width, 4, &cells);
            for fill in [false, true] {
                for y in 0..4 {
                    for word in 0..plane.words_per_row() {
                        let ring = ring_words(&plane, y, word, fill);
                        for (k, dir) in Direction::RING.into_iter().enumerate() {
                            assert_eq!(
                                ring[k],
                                neighbour_word(&plane, dir, y, word, fill),
                                "{width} {dir:?} {y} {word} {fill}"
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn byte_bits_gathers_every_pattern() {
        for pattern in 0u64..256 {
            let spread = (0..8).fold(0, |bits, i| bits | (pattern >> i & 1) << (8 * i));
            assert_eq!(byte_bits(spread), pattern);
        }
    }

    #[test]
    fn low_bits_match_the_codes_at_word_edges() {
        for width in [1, 7, 63, 64, 65, 129] {
            let height = 3;
            let cells: Vec<u8> = (0..width * height).map(|i| (i * 7 % 5 % 3) as u8).collect();
            let [walls, obstacles] = pack_low_bits(&cells, width, height);
            let [expected_walls, expected_obstacles] = pack_codes(&cells, width, height, [1, 2]);
            assert_eq!(walls, expected_walls, "width {width}");
            assert_eq!(obstacles, expected_obstacles, "width {width}");
        }
    }

    #[test]
    fn pack_codes_matches_the_cells() {
        for (width, height) in [(1, 1), (63, 2), (64, 3), (65, 2), (130, 4)] {
            // Codes 0..=7, and bytes of 8 and more that match none.
            let cells: Vec<u8> = (0..width * height).map(|i| (i * 37 % 13) as u8).collect();
            let planes = pack_codes(&cells, width, height, [0, 1, 2, 4, 7]);
            for (plane, code) in planes.iter().zip([0u8, 1, 2, 4, 7]) {
                assert!(plane.padding_is_clear());
                for y in 0..height {
                    for x in 0..width {
                        assert_eq!(plane.get(x, y), cells[y * width + x] == code);
                    }
                }
            }
        }
    }

    #[test]
    fn dilate_sets_the_cells_next_to_a_set_cell() {
        for width in [1, 2, 63, 64, 65, 129] {
            let cells: Vec<(usize, usize)> = (0..width * 5)
                .filter(|index| index % 11 == 0 || index % 13 == 5)
                .map(|index| (index % width, index / width))
                .collect();
            let plane = plane_with(width, 5, &cells);
            for fill in [false, true] {
                let dilated = dilate(&plane, fill);
                assert!(dilated.padding_is_clear());
                for y in 0..5 {
                    for word in 0..plane.words_per_row() {
                        let ring = ring_words(&plane, y, word, fill);
                        let expected = ring
                            .iter()
                            .fold(plane.row(y)[word], |any, &bits| any | bits);
                        assert_eq!(dilated.row(y)[word], expected, "{width} {fill} {y} {word}");
                    }
                }
            }
        }
    }
}
