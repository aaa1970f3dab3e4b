//! Map preprocessing for formats without a wall class (scans, greyscale images,
//! Moving AI maps): which blocked cells are walls (docs/model.md §11).
//!
//! ECR shades the concave regions of obstacles but never of walls, so telling them
//! apart decides how much floor shading takes. [`border_walls`] makes the blocked
//! regions that touch the map's border walls (a building's outline); [`auto_walls`]
//! also makes the largest internal regions walls, as many as it takes for shading to
//! cover no more than a given share of the free cells.

use crate::direction::Direction;
use crate::grid::Grid;
use crate::variant::Variant;

/// The blocked regions of a map: 8-connected cells of code 1 or 2.
struct Regions {
    /// The region of each cell (`u32::MAX` for a free cell).
    labels: Vec<u32>,
    /// Cells in each region.
    sizes: Vec<usize>,
    /// Whether each region touches the map's border.
    on_border: Vec<bool>,
}

impl Regions {
    fn of(grid: &Grid<'_>) -> Regions {
        let (width, height, cells) = (grid.width(), grid.height(), grid.cells());
        let mut regions = Regions {
            labels: vec![u32::MAX; cells.len()],
            sizes: Vec::new(),
            on_border: Vec::new(),
        };
        let mut queue = Vec::new();
        for first in 0..cells.len() {
            if cells[first] == 0 || regions.labels[first] != u32::MAX {
                continue;
            }
            let label = regions.sizes.len() as u32;
            let (mut size, mut on_border) = (0, false);
            regions.labels[first] = label;
            queue.push(first);
            while let Some(cell) = queue.pop() {
                let (x, y) = (cell % width, cell / width);
                size += 1;
                on_border |= x == 0 || y == 0 || x + 1 == width || y + 1 == height;
                for dir in Direction::RING {
                    let (dx, dy) = dir.offset();
                    let (Some(nx), Some(ny)) = (x.checked_add_signed(dx), y.checked_add_signed(dy))
                    else {
                        continue;
                    };
                    let next = ny * width + nx;
                    if nx < width
                        && ny < height
                        && cells[next] != 0
                        && regions.labels[next] == u32::MAX
                    {
                        regions.labels[next] = label;
                        queue.push(next);
                    }
                }
            }
            regions.sizes.push(size);
            regions.on_border.push(on_border);
        }
        regions
    }

    /// The map with the regions on the border, and those of more than `largest` cells,
    /// walls (1), the others obstacles (2).
    fn walls(&self, grid: &Grid<'_>, largest: usize) -> Vec<u8> {
        grid.cells()
            .iter()
            .zip(&self.labels)
            .map(|(&cell, &label)| {
                if cell == 0 {
                    0
                } else if self.on_border[label as usize] || self.sizes[label as usize] > largest {
                    1
                } else {
                    2
                }
            })
            .collect()
    }
}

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
    Regions::of(grid).walls(grid, usize::MAX)
}

/// What [`auto_walls`] chose.
#[derive(Clone, Debug, PartialEq)]
pub struct AutoWalls {
    /// The map with its walls (1) and obstacles (2).
    pub cells: Vec<u8>,
    /// Internal regions of more than this many cells are walls (`None`: none are, the
    /// border rule alone keeps the shading within the share).
    pub largest_obstacle: Option<usize>,
    /// The share of the free cells (after enlargement) that shading then covers.
    pub shaded: f64,
}

/// [`border_walls`], and then, while PATHP+D+S with `inflate` enlargement steps would
/// shade more than `share` of the cells left free by the enlargement, the largest
/// internal regions walls too: internal regions of more than `T` cells become walls,
/// for the largest `T` that keeps the shading within the share (found by bisection:
/// fewer obstacles never shade more, since walls take no part in ECR). A building's
/// inner walls are its largest blocked regions; furniture, pillars and clutter stay
/// obstacles.
///
/// ```
/// use caplan::{mapping::auto_walls, Grid};
/// // A free floor with an inner U of 6 cells: it would shade 2 of 26 free cells.
/// let cells: Vec<u8> = "........\n..#..#..\n..####..\n........".lines()
///     .flat_map(|row| row.bytes().map(|b| u8::from(b == b'#') * 2)).collect();
/// let grid = Grid::new(8, 4, &cells).unwrap();
/// assert_eq!(auto_walls(&grid, 0, 0.5).largest_obstacle, None);
/// let strict = auto_walls(&grid, 0, 0.01);
/// assert_eq!((strict.largest_obstacle, strict.shaded), (Some(0), 0.0));
/// ```
pub fn auto_walls(grid: &Grid<'_>, inflate: usize, share: f64) -> AutoWalls {
    let regions = Regions::of(grid);
    let shaded = |cells: &[u8]| {
        let map = Grid::new(grid.width(), grid.height(), cells).expect("codes 0 to 2");
        let mut lattice = map.map_lattice();
        let done = Variant::PathpDS.preprocess(&mut lattice, inflate);
        let open = lattice.traversable().count_ones() + done.shade.cells;
        done.shade.cells as f64 / open.max(1) as f64
    };
    let border = regions.walls(grid, usize::MAX);
    let fraction = shaded(&border);
    if fraction <= share {
        return AutoWalls {
            cells: border,
            largest_obstacle: None,
            shaded: fraction,
        };
    }
    // The candidate thresholds: every internal region size, and 0 (all walls).
    let mut sizes: Vec<usize> = regions
        .sizes
        .iter()
        .zip(&regions.on_border)
        .filter(|(_, &on_border)| !on_border)
        .map(|(&size, _)| size)
        .chain([0])
        .collect();
    sizes.sort_unstable();
    sizes.dedup();
    // Bisection for the largest threshold within the share; 0 always is (no obstacle).
    let (mut low, mut high) = (0, sizes.len() - 1);
    let mut best = (regions.walls(grid, 0), 0.0);
    while low < high {
        let middle = (low + high).div_ceil(2);
        let cells = regions.walls(grid, sizes[middle]);
        let fraction = shaded(&cells);
        if fraction <= share {
            (low, best) = (middle, (cells, fraction));
        } else {
            high = middle - 1;
        }
    }
    AutoWalls {
        cells: best.0,
        largest_obstacle: Some(sizes[low]),
        shaded: best.1,
    }
}
