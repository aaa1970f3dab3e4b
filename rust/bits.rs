//! Masked shifts of bit planes: the neighbour of every cell of a word at once.
//!
//! `neighbour_word(plane, dir, y, word, fill)` is the word whose bit for cell
//! `(x, y)` holds the plane's bit of the neighbour `(x + dx, y + dy)`, with
//! `fill` standing for every neighbour outside the lattice (SPEC §0: outside
//! behaves as wall). `spread_word` is the opposite direction of travel: it
//! moves a word of source bits onto the cells they reach.

use crate::lattice::BitPlane;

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
}
