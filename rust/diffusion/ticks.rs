//! Where the exact wave keeps the tick each cell settled at: in the field's own buffer.
//!
//! The wave records ticks tile by tile (a tile's 64 cells side by side), where rows of
//! GD values would put them a row's length apart, and writes the row-major field once
//! at the end. The ticks are `i32`, half the size of the `f64` values, so they fit in
//! the far end of the values' buffer: no second buffer of 4 bytes per cell to allocate,
//! fault in and free, and the buffer has exactly the field's size, so the allocator
//! can hand the same memory back on the next call. Writing the values row by row from
//! the front overwrites ticks already read, except those of the last tile rows, which
//! are set aside first (see [`FieldBuffer::into_values`]).

use crate::bits::TilePlane;

/// The GD values of a lattice, holding the wave's ticks until [`FieldBuffer::into_values`].
pub(super) struct FieldBuffer {
    /// `f64` values at the front once written; until then `i32` ticks from `base`.
    buffer: Vec<f64>,
    /// The `i32` index in `buffer` of the first interior tile's ticks; 64 per tile
    /// follow, in tile order with the side border tiles (never written) in between.
    base: usize,
    /// Tile index of the first interior tile.
    first_tile: usize,
}

impl FieldBuffer {
    /// An empty field for the tiles of `plane`: every cell without a tick.
    pub(super) fn new(plane: &TilePlane) -> Self {
        let (width, height) = (plane.width(), plane.height());
        let first_tile = plane.index(0, 0);
        let last_tile = plane.index(plane.tiles_per_row() - 1, height.div_ceil(8) - 1);
        let ticks = (last_tile + 1 - first_tile) * 64;
        // Only small or thin lattices, where the border tiles weigh, need more room.
        let values = (width * height).max(ticks.div_ceil(2));
        FieldBuffer {
            // Zeroed: every tick 0, "not settled"; large buffers come as fresh pages.
            buffer: vec![0.0; values],
            base: 2 * values - ticks,
            first_tile,
        }
    }

    /// The ticks of tile `tile`'s 64 cells (bit order), each a tick plus one (0: none).
    #[inline(always)]
    pub(super) fn tile_mut(&mut self, tile: usize) -> &mut [i32; 64] {
        let first = self.base + (tile - self.first_tile) * 64;
        let ticks: &mut [i32] = bytemuck::cast_slice_mut(&mut self.buffer);
        (&mut ticks[first..first + 64])
            .try_into()
            .expect("a tile holds 64 cells")
    }

    /// The row-major GD values, `tick * unit`, infinite for cells without a tick.
    pub(super) fn into_values(self, plane: &TilePlane, unit: f64) -> Vec<f64> {
        let FieldBuffer {
            mut buffer,
            base,
            first_tile,
        } = self;
        let (width, height) = (plane.width(), plane.height());
        let tiles_per_row = plane.tiles_per_row();
        let row_start = |tile_y| base + (plane.index(0, tile_y) - first_tile) * 64;
        // Row `y`'s values take the `i32` indices below `2 * width * (y + 1)`. A tile
        // row's ticks read in place only if its rows' values end before them; the
        // others (the last two or three tile rows: the values grow by 16 bytes per
        // cell of a tile row, the ticks by about 8) are copied aside before any value
        // is written.
        let mut aside = Vec::new();
        let sources: Vec<(bool, usize)> = {
            let ticks: &[i32] = bytemuck::cast_slice(&buffer);
            (0..height.div_ceil(8))
                .map(|tile_y| {
                    let (start, rows_end) = (row_start(tile_y), 16 * width * (tile_y + 1));
                    if rows_end.min(2 * width * height) <= start {
                        (false, start)
                    } else {
                        aside.extend_from_slice(&ticks[start..start + tiles_per_row * 64]);
                        (true, aside.len() - tiles_per_row * 64)
                    }
                })
                .collect()
        };
        let mut row_ticks = vec![0i32; tiles_per_row * 8];
        for y in 0..height {
            let (tile_y, row) = (y / 8, y % 8);
            {
                // Gather the row's ticks, 8 from each tile, before its values land.
                let (set_aside, start) = sources[tile_y];
                let ticks: &[i32] = if set_aside {
                    &aside
                } else {
                    bytemuck::cast_slice(&buffer)
                };
                for (tile_x, cells) in row_ticks.chunks_exact_mut(8).enumerate() {
                    let first = start + tile_x * 64 + row * 8;
                    cells.copy_from_slice(&ticks[first..first + 8]);
                }
            }
            let values = &mut buffer[y * width..(y + 1) * width];
            for (value, &tick) in values.iter_mut().zip(&row_ticks) {
                // Signed ticks convert to floats in one instruction; no lane branches.
                let settled = f64::from(tick - 1) * unit;
                *value = if tick != 0 { settled } else { f64::INFINITY };
            }
        }
        buffer.truncate(width * height);
        buffer.shrink_to_fit();
        buffer
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::BitPlane;

    fn filled(width: usize, height: usize) -> BitPlane {
        let mut plane = BitPlane::new(width, height);
        for y in 0..height {
            for x in 0..width {
                plane.set(x, y, true);
            }
        }
        plane
    }

    /// Every cell's tick written through the buffer comes out at its row-major place,
    /// whatever the lattice's shape: no row's values overwrite ticks still to be read.
    #[test]
    fn values_land_where_their_ticks_were() {
        for (width, height) in [(1, 1), (7, 3), (8, 8), (9, 17), (63, 5), (64, 64), (65, 9)]
            .into_iter()
            .chain([(127, 2), (129, 130), (200, 1), (1, 200), (3, 64)])
        {
            let plane = TilePlane::from_plane(&filled(width, height));
            let mut field = FieldBuffer::new(&plane);
            if width >= 64 && height >= 64 {
                // No room beyond the field's own: the ticks fit its far end.
                assert_eq!(field.buffer.len(), width * height);
            }
            for y in 0..height {
                for x in 0..width {
                    let (tile, bit) = plane.locate(x, y);
                    // Tick y * width + x: the value is the cell's row-major index.
                    field.tile_mut(tile)[bit.trailing_zeros() as usize] =
                        (y * width + x + 1) as i32;
                }
            }
            let values = field.into_values(&plane, 1.0);
            let expected: Vec<f64> = (0..width * height).map(|index| index as f64).collect();
            assert_eq!(values, expected, "{width} x {height}");
        }
    }

    /// Cells the wave never settled are unreachable.
    #[test]
    fn cells_without_a_tick_are_infinite() {
        let plane = TilePlane::from_plane(&filled(10, 10));
        let mut field = FieldBuffer::new(&plane);
        let (tile, bit) = plane.locate(3, 4);
        field.tile_mut(tile)[bit.trailing_zeros() as usize] = 5;
        let values = field.into_values(&plane, 0.5);
        assert_eq!(values[4 * 10 + 3], 2.0);
        assert_eq!(values.iter().filter(|value| value.is_finite()).count(), 1);
    }
}
