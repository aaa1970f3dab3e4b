//! Map preprocessing for formats without a wall class (scans, greyscale images,
//! Moving AI maps): which blocked cells are walls (docs/model.md §11).

use crate::direction::Direction;
use crate::grid::Grid;

/// The map with every blocked region (8-connected cells of code 1 or 2) that touches
/// the map's border turned into walls (1); other blocked cells become obstacles (2).
/// ECR then shades only internal obstacles, as on maps drawn with walls.
///
/// ```
/// use caplan::{mapping::border_walls, Grid};
/// let cells = [2, 2, 0, 0, 0, 0, 0, 2, 0];
/// assert_eq!(border_walls(&Grid::new(3, 3, &cells).unwrap()), vec![1, 1, 0, 0, 0, 0, 0, 1, 0]);
/// let inner = [0, 0, 0, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0];
/// assert_eq!(border_walls(&Grid::new(4, 4, &inner).unwrap())[5], 2);
/// ```
pub fn border_walls(grid: &Grid<'_>) -> Vec<u8> {
    let (width, height, cells) = (grid.width(), grid.height(), grid.cells());
    let blocked = |cell: usize| cells[cell] == 1 || cells[cell] == 2;
    let mut out: Vec<u8> = cells
        .iter()
        .map(|&cell| if cell == 1 { 2 } else { cell })
        .collect();
    let mut queue = Vec::new();
    for y in 0..height {
        for x in 0..width {
            let on_border = x == 0 || y == 0 || x + 1 == width || y + 1 == height;
            let cell = y * width + x;
            if on_border && blocked(cell) && out[cell] != 1 {
                out[cell] = 1;
                queue.push((x, y));
            }
        }
    }
    while let Some((x, y)) = queue.pop() {
        for dir in Direction::RING {
            let (dx, dy) = dir.offset();
            let (Some(nx), Some(ny)) = (x.checked_add_signed(dx), y.checked_add_signed(dy)) else {
                continue;
            };
            if nx >= width || ny >= height {
                continue;
            }
            let cell = ny * width + nx;
            if blocked(cell) && out[cell] != 1 {
                out[cell] = 1;
                queue.push((nx, ny));
            }
        }
    }
    out
}
