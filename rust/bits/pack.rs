//! Packing row-major byte cells into bit planes, eight cells a step.

use super::BitPlane;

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
/// docs/model.md §1 states). One pass, eight cells per step.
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
