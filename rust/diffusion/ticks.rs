//! Where the exact wave keeps the tick each cell settled at: in the field's own buffer.
//!
//! The wave records ticks tile by tile (a tile's 64 cells side by side), where rows of
//! GD values would put them a row's length apart, and writes the row-major field once
//! at the end. The ticks fit in the far end of the `f64` values' buffer: no second
//! buffer to allocate, fault in and free, and the buffer has exactly the field's size,
//! so the allocator can hand the same memory back on the next call. They are `u16`, a
//! quarter of a value, while the wave's clock stays below 2^16 (a GD of 32,767 with
//! costs 1 / 1.5), and are widened to `i32` in place when it gets there. Writing the
//! values row by row from the front overwrites ticks already read, except those of the
//! last tile rows, which are set aside first (see [`FieldBuffer::into_values`]).

use crate::bits::TilePlane;

/// The GD values of a lattice, holding the wave's ticks until [`FieldBuffer::into_values`].
pub(super) struct FieldBuffer {
    /// `f64` values at the front once written; until then the ticks at its far end.
    buffer: Vec<f64>,
    /// Ticks from the first interior tile to the last, 64 per tile in tile order with
    /// the side border tiles (never written) in between.
    ticks: usize,
    /// Whether the ticks are `i32` (else `u16`).
    wide: bool,
    /// The index of the first tick in the buffer as a slice of ticks of the current width.
    base: usize,
    /// Tile index of the first interior tile.
    first_tile: usize,
}

/// A stored tick: the tick plus one, 0 for a cell without one.
trait Tick: bytemuck::Pod {
    /// The stored value.
    fn value(self) -> i32;
    /// The stored tick `one` (0 or 1) later.
    fn plus(self, one: u64) -> Self;
}

impl Tick for u16 {
    #[inline(always)]
    fn value(self) -> i32 {
        i32::from(self)
    }

    #[inline(always)]
    fn plus(self, one: u64) -> Self {
        self + one as u16
    }
}

impl Tick for i32 {
    #[inline(always)]
    fn value(self) -> i32 {
        self
    }

    #[inline(always)]
    fn plus(self, one: u64) -> Self {
        self + one as i32
    }
}

impl FieldBuffer {
    /// The largest tick `u16` ticks can store (plus one).
    pub(super) const NARROW_TICKS: usize = u16::MAX as usize - 1;

    /// An empty field for the tiles of `plane`: every cell without a tick.
    pub(super) fn new(plane: &TilePlane) -> Self {
        let (width, height) = (plane.width(), plane.height());
        let first_tile = plane.index(0, 0);
        let last_tile = plane.index(plane.tiles_per_row() - 1, height.div_ceil(8) - 1);
        let ticks = (last_tile + 1 - first_tile) * 64;
        // Room for `i32` ticks; only small or thin lattices, where the border tiles
        // weigh, need more than the field's size.
        let values = (width * height).max(ticks.div_ceil(2));
        FieldBuffer {
            // Zeroed: every tick 0, "not settled"; large buffers come as fresh pages.
            buffer: vec![0.0; values],
            ticks,
            wide: false,
            base: Self::base_of::<u16>(values, ticks),
            first_tile,
        }
    }

    /// The index of the first of `ticks` `T` ticks at the end of `values` values.
    fn base_of<T: Tick>(values: usize, ticks: usize) -> usize {
        values * (8 / size_of::<T>()) - ticks
    }

    /// The ticks of tile `tile`'s 64 cells (bit order) as `T`, the current width.
    #[inline(always)]
    fn tile_mut<T: Tick>(&mut self, tile: usize) -> &mut [T; 64] {
        debug_assert_eq!(size_of::<T>(), if self.wide { 4 } else { 2 });
        let first = self.base + (tile - self.first_tile) * 64;
        let ticks: &mut [T] = bytemuck::cast_slice_mut(&mut self.buffer);
        (&mut ticks[first..first + 64])
            .try_into()
            .expect("a tile holds 64 cells")
    }

    /// Records the ticks of tile `tile`'s cells settled by a batch: `arrived[k]` holds
    /// the cells of the batch's tick `first_tick + k`. Call [`FieldBuffer::widen`] before
    /// a tick past [`FieldBuffer::NARROW_TICKS`].
    #[inline(always)]
    pub(super) fn record<const BATCH: usize>(
        &mut self,
        tile: usize,
        arrived: [u64; BATCH],
        first_tick: usize,
    ) {
        if self.wide {
            let stored = i32::try_from(first_tick + 1).expect("fewer than 2^31 ticks");
            record_ticks(self.tile_mut::<i32>(tile), arrived, stored);
        } else {
            debug_assert!(first_tick + BATCH - 1 <= Self::NARROW_TICKS);
            let stored = u16::try_from(first_tick + 1).expect("widened before 2^16 ticks");
            record_ticks(self.tile_mut::<u16>(tile), arrived, stored);
        }
    }

    /// Turns the `u16` ticks into `i32` in place. The `i32` ticks end where the `u16`
    /// ones do and start `2 * ticks` bytes earlier, so tile `t`'s `i32` ticks cover
    /// only `u16` tiles below `2t + 2 - tiles`: converting tile after tile from the
    /// first overwrites none still to be read.
    pub(super) fn widen(&mut self) {
        if self.wide {
            return;
        }
        let (narrow_base, wide_base) = (
            self.base,
            Self::base_of::<i32>(self.buffer.len(), self.ticks),
        );
        for first in (0..self.ticks).step_by(64) {
            let narrow: [u16; 64] = {
                let ticks: &[u16] = bytemuck::cast_slice(&self.buffer);
                ticks[narrow_base + first..][..64]
                    .try_into()
                    .expect("64 ticks")
            };
            let wide: &mut [i32] = bytemuck::cast_slice_mut(&mut self.buffer);
            wide[wide_base + first..][..64].copy_from_slice(&narrow.map(i32::from));
        }
        (self.wide, self.base) = (true, wide_base);
    }

    /// The row-major GD values, `tick * unit`, infinite for cells without a tick.
    pub(super) fn into_values(self, plane: &TilePlane, unit: f64) -> Vec<f64> {
        if self.wide {
            self.values_of::<i32>(plane, unit)
        } else {
            self.values_of::<u16>(plane, unit)
        }
    }

    fn values_of<T: Tick>(self, plane: &TilePlane, unit: f64) -> Vec<f64> {
        let FieldBuffer {
            mut buffer,
            base,
            first_tile,
            ..
        } = self;
        let (width, height) = (plane.width(), plane.height());
        let tiles_per_row = plane.tiles_per_row();
        // `T`s per value.
        let per_value = 8 / size_of::<T>();
        let row_start = |tile_y| base + (plane.index(0, tile_y) - first_tile) * 64;
        // Row `y`'s values take the `T` indices below `per_value * width * (y + 1)`. A
        // tile row's ticks read in place only if its rows' values end before them; the
        // others (the last tile rows: the values grow by 8 bytes per cell of a tile
        // row, the ticks by about `size_of::<T>()`) are copied aside before any value
        // is written.
        let mut aside: Vec<T> = Vec::new();
        let sources: Vec<(bool, usize)> = {
            let ticks: &[T] = bytemuck::cast_slice(&buffer);
            (0..height.div_ceil(8))
                .map(|tile_y| {
                    let start = row_start(tile_y);
                    let rows_end = per_value * width * (8 * (tile_y + 1)).min(height);
                    if rows_end <= start {
                        (false, start)
                    } else {
                        aside.extend_from_slice(&ticks[start..start + tiles_per_row * 64]);
                        (true, aside.len() - tiles_per_row * 64)
                    }
                })
                .collect()
        };
        let mut row_ticks = vec![T::zeroed(); tiles_per_row * 8];
        for y in 0..height {
            let (tile_y, row) = (y / 8, y % 8);
            {
                // Gather the row's ticks, 8 from each tile, before its values land.
                let (set_aside, start) = sources[tile_y];
                let ticks: &[T] = if set_aside {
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
                let tick = tick.value();
                let settled = f64::from(tick - 1) * unit;
                *value = if tick != 0 { settled } else { f64::INFINITY };
            }
        }
        buffer.truncate(width * height);
        buffer.shrink_to_fit();
        buffer
    }
}

/// Stores `stored` (tick plus one) for the cells of a batch's first tick, `arrived[0]`,
/// and one more for those of its second, `arrived[BATCH - 1]`.
#[inline(always)]
fn record_ticks<T: Tick, const BATCH: usize>(
    cells: &mut [T; 64],
    arrived: [u64; BATCH],
    stored: T,
) {
    let later = if BATCH > 1 { arrived[BATCH - 1] } else { 0 };
    let mut rest = arrived.iter().fold(0, |all, &bits| all | bits);
    while rest != 0 {
        // The lowest set bit is the cell's bit in the tile; its tick is the later one
        // when that bit is set in `later` (no branch).
        let bit = rest.trailing_zeros() as usize;
        cells[bit] = stored.plus(later >> bit & 1);
        // Clear the lowest set bit.
        rest &= rest - 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bits::BitPlane;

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
    /// whatever the lattice's shape, with `u16` ticks, `i32` ones, or widened midway
    /// (ticks of the first half of the cells recorded before): no row's values
    /// overwrite ticks still to be read, and widening loses none.
    #[test]
    fn values_land_where_their_ticks_were() {
        for (width, height) in [(1, 1), (7, 3), (8, 8), (9, 17), (63, 5), (64, 64), (65, 9)]
            .into_iter()
            .chain([(127, 2), (129, 130), (200, 1), (1, 200), (3, 64)])
        {
            let plane = TilePlane::from_plane(&filled(width, height));
            // Widen before no cell (all `i32`), after half of them, or never.
            for widen_at in [0, width * height / 2, usize::MAX] {
                let mut field = FieldBuffer::new(&plane);
                if width >= 64 && height >= 64 {
                    // No room beyond the field's own: the ticks fit its far end.
                    assert_eq!(field.buffer.len(), width * height);
                }
                for index in 0..width * height {
                    if index == widen_at {
                        field.widen();
                    }
                    let (tile, bit) = plane.locate(index % width, index / width);
                    let bit = bit.trailing_zeros() as usize;
                    // Tick `index`: the value is the cell's row-major index.
                    if field.wide {
                        field.tile_mut::<i32>(tile)[bit] = index as i32 + 1;
                    } else {
                        field.tile_mut::<u16>(tile)[bit] = index as u16 + 1;
                    }
                }
                let values = field.into_values(&plane, 1.0);
                let expected: Vec<f64> = (0..width * height).map(|index| index as f64).collect();
                assert_eq!(
                    values, expected,
                    "{width} x {height}, widened at {widen_at}"
                );
            }
        }
    }

    /// A batch records its first tick's cells at that tick and its second's one later,
    /// before and after widening.
    #[test]
    fn a_batch_records_both_its_ticks() {
        let plane = TilePlane::from_plane(&filled(16, 8));
        let (tile, _) = plane.locate(8, 0);
        let mut field = FieldBuffer::new(&plane);
        field.record(tile, [0b01, 0b10], 40);
        field.widen();
        field.record(tile, [0b100, 0], FieldBuffer::NARROW_TICKS + 7);
        let values = field.into_values(&plane, 0.5);
        assert_eq!(
            values[8..11],
            [20.0, 20.5, (FieldBuffer::NARROW_TICKS + 7) as f64 / 2.0]
        );
        assert_eq!(values.iter().filter(|value| value.is_finite()).count(), 3);
    }

    /// Cells the wave never settled are unreachable.
    #[test]
    fn cells_without_a_tick_are_infinite() {
        let plane = TilePlane::from_plane(&filled(10, 10));
        let mut field = FieldBuffer::new(&plane);
        let (tile, bit) = plane.locate(3, 4);
        field.record(tile, [bit, 0], 4);
        let values = field.into_values(&plane, 0.5);
        assert_eq!(values[4 * 10 + 3], 2.0);
        assert_eq!(values.iter().filter(|value| value.is_finite()).count(), 1);
    }
}
