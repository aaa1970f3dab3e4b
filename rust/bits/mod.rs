//! Bit planes: one boolean per cell packed in `u64` words, and the word-parallel
//! operations the rule kernels are made of.
//!
//! - [`BitPlane`]: rows of words, bit `x % 64` of word `x / 64` of row `y` is cell
//!   `(x, y)`; bits past the last column (the *padding*) are always 0, so word-wise
//!   boolean operations never invent cells outside the map.
//! - [`row`]: masked shifts of row words (neighbours, spreads, dilation).
//! - [`pack`]: byte cells packed into planes.
//! - [`tile`]: planes stored as 8 × 8 tiles, for waves that follow a front.

pub mod pack;
pub mod row;
pub mod tile;

pub use pack::{pack_codes, pack_low_bits};
pub use row::{dilate, neighbour_word, ring_words, spread_word};
pub use tile::{
    side, spread_tile_diagonal, spread_tile_lateral, spread_tile_step, TilePlane, TileSpread,
    TILE_FIRST_COLUMN, TILE_FIRST_ROW, TILE_LAST_COLUMN, TILE_LAST_ROW,
};

use std::fmt;

/// One boolean per cell, packed in `u64` words per row; padding bits are 0.
#[derive(Clone, PartialEq, Eq)]
pub struct BitPlane {
    width: usize,
    height: usize,
    words_per_row: usize,
    words: Vec<u64>,
}

impl BitPlane {
    /// An all-false plane.
    pub fn new(width: usize, height: usize) -> BitPlane {
        let words_per_row = width.div_ceil(64);
        BitPlane {
            width,
            height,
            words_per_row,
            words: vec![0; words_per_row * height],
        }
    }

    /// Columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Words in each row.
    pub fn words_per_row(&self) -> usize {
        self.words_per_row
    }

    /// The valid (non-padding) bits of word `word` of any row.
    #[inline]
    pub fn valid_mask(&self, word: usize) -> u64 {
        let tail = self.width % 64;
        if word + 1 == self.words_per_row && tail != 0 {
            (1u64 << tail) - 1
        } else {
            !0
        }
    }

    /// All words, row after row.
    pub fn words(&self) -> &[u64] {
        &self.words
    }

    /// All words, mutable; callers keep the padding bits 0.
    pub fn words_mut(&mut self) -> &mut [u64] {
        &mut self.words
    }

    /// The words of row `y`.
    pub fn row(&self, y: usize) -> &[u64] {
        &self.words[y * self.words_per_row..(y + 1) * self.words_per_row]
    }

    /// The cell `(x, y)`.
    #[inline]
    pub fn get(&self, x: usize, y: usize) -> bool {
        debug_assert!(x < self.width && y < self.height);
        self.words[y * self.words_per_row + x / 64] >> (x % 64) & 1 == 1
    }

    /// Sets the cell `(x, y)`.
    #[inline]
    pub fn set(&mut self, x: usize, y: usize, value: bool) {
        debug_assert!(x < self.width && y < self.height);
        let word = &mut self.words[y * self.words_per_row + x / 64];
        let bit = 1u64 << (x % 64);
        if value {
            *word |= bit;
        } else {
            *word &= !bit;
        }
    }

    /// Number of true cells.
    pub fn count_ones(&self) -> usize {
        self.words
            .iter()
            .map(|word| word.count_ones() as usize)
            .sum()
    }

    /// True when the padding bits of every row are 0.
    pub fn padding_is_clear(&self) -> bool {
        let last = self.words_per_row.saturating_sub(1);
        let mask = self.valid_mask(last);
        (0..self.height).all(|y| self.words[y * self.words_per_row + last] & !mask == 0)
    }
}

impl fmt::Debug for BitPlane {
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_cells(formatter, self.width, self.height, |x, y| self.get(x, y))
    }
}

/// The cells of a plane as rows of `0` and `1`, for `Debug`.
pub(crate) fn write_cells(
    formatter: &mut fmt::Formatter<'_>,
    width: usize,
    height: usize,
    get: impl Fn(usize, usize) -> bool,
) -> fmt::Result {
    for y in 0..height {
        let line: String = (0..width)
            .map(|x| if get(x, y) { '1' } else { '0' })
            .collect();
        writeln!(formatter, "{line}")?;
    }
    Ok(())
}

/// Calls `visit(x, y)` for every true cell of the plane, row by row.
pub fn for_each_one(plane: &BitPlane, mut visit: impl FnMut(usize, usize)) {
    for y in 0..plane.height {
        for (word_index, &word) in plane.row(y).iter().enumerate() {
            let mut bits = word;
            while bits != 0 {
                let bit = bits.trailing_zeros() as usize;
                visit(word_index * 64 + bit, y);
                bits &= bits - 1;
            }
        }
    }
}

/// Test support: a plane of `width` × `height` with the given cells set.
#[cfg(test)]
pub(crate) fn plane_with(width: usize, height: usize, cells: &[(usize, usize)]) -> BitPlane {
    let mut plane = BitPlane::new(width, height);
    for &(x, y) in cells {
        plane.set(x, y, true);
    }
    plane
}
