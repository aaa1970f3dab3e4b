//! Masked shifts of row-major bit planes: the neighbour of every cell of a word at once.
//!
//! `neighbour_word(plane, dir, y, word, fill)` is the word whose bit for cell
//! `(x, y)` holds the plane's bit of the neighbour `(x + dx, y + dy)`, with
//! `fill` standing for every neighbour outside the lattice (docs/model.md §0: outside
//! behaves as wall). `spread_word` is the opposite direction of travel: it
//! moves a word of source bits onto the cells they reach.

use super::BitPlane;
use crate::direction::Direction;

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bits::plane_with;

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
