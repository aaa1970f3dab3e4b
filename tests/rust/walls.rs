//! The `--walls` rules of maps without a wall class (docs/model.md §11): `border_walls`
//! against a sweep written independently of its flood fill, and `auto_walls` against
//! what it promises (shading within the share, the border's walls kept, internal
//! regions split by size) and against a search over every threshold.

use crate::support::{case, config, Palette};
use caplan::mapping::{auto_walls, border_walls};
use caplan::{preprocess, Grid, PlanOptions, Variant};
use proptest::prelude::*;

/// Blocked map cells (1 or 2) as 1, free as 0.
fn blocked(codes: &[u8]) -> Vec<u8> {
    codes.iter().map(|&code| u8::from(code != 0)).collect()
}

/// The border rule by repeated sweeps: a blocked cell is a wall when it lies on the
/// border or has a wall among its 8 neighbours, until nothing changes.
fn border_reference(cells: &[u8], width: usize, height: usize) -> Vec<u8> {
    let mut out: Vec<u8> = cells.iter().map(|&c| if c == 0 { 0 } else { 2 }).collect();
    loop {
        let mut changed = false;
        for y in 0..height {
            for x in 0..width {
                if out[y * width + x] != 2 {
                    continue;
                }
                let on_border = x == 0 || y == 0 || x + 1 == width || y + 1 == height;
                let touches_wall = (-1i64..=1).any(|dy| {
                    (-1i64..=1).any(|dx| {
                        let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                        nx >= 0
                            && ny >= 0
                            && (nx as usize) < width
                            && (ny as usize) < height
                            && out[ny as usize * width + nx as usize] == 1
                    })
                });
                if on_border || touches_wall {
                    out[y * width + x] = 1;
                    changed = true;
                }
            }
        }
        if !changed {
            return out;
        }
    }
}

/// The size of the 8-connected blocked region of every cell (0 for free cells).
fn region_sizes(cells: &[u8], width: usize, height: usize) -> Vec<usize> {
    let mut sizes = vec![0; cells.len()];
    let mut seen = vec![false; cells.len()];
    for first in 0..cells.len() {
        if cells[first] == 0 || seen[first] {
            continue;
        }
        let (mut members, mut stack) = (Vec::new(), vec![first]);
        seen[first] = true;
        while let Some(cell) = stack.pop() {
            members.push(cell);
            let (x, y) = ((cell % width) as i64, (cell / width) as i64);
            for (dx, dy) in [
                (-1, -1),
                (0, -1),
                (1, -1),
                (-1, 0),
                (1, 0),
                (-1, 1),
                (0, 1),
                (1, 1),
            ] {
                let (nx, ny) = (x + dx, y + dy);
                if nx < 0 || ny < 0 || nx as usize >= width || ny as usize >= height {
                    continue;
                }
                let next = ny as usize * width + nx as usize;
                if cells[next] != 0 && !seen[next] {
                    seen[next] = true;
                    stack.push(next);
                }
            }
        }
        for &member in &members {
            sizes[member] = members.len();
        }
    }
    sizes
}

/// The share of the cells left free by PATHP+D+S's enlargement that its shading takes.
fn shaded_share(cells: &[u8], width: usize, height: usize, inflate: usize) -> f64 {
    let grid = Grid::new(width, height, cells).expect("map codes");
    let options = PlanOptions {
        variant: Variant::PathpDS,
        inflate,
        ..PlanOptions::default()
    };
    let codes = preprocess(&grid, &options).codes();
    let shaded = codes.iter().filter(|&&code| code == 7).count();
    let open = shaded + codes.iter().filter(|&&code| code == 0).count();
    shaded as f64 / open.max(1) as f64
}

/// The border rule, then internal regions of more than `largest` cells as walls.
fn split(border: &[u8], sizes: &[usize], largest: usize) -> Vec<u8> {
    border
        .iter()
        .zip(sizes)
        .map(|(&code, &size)| if code == 2 && size > largest { 1 } else { code })
        .collect()
}

proptest! {
    #![proptest_config(config(300))]

    #[test]
    fn border_walls_equal_the_sweep(map in case(Palette::Map, false)) {
        let cells = blocked(&map.codes);
        let grid = Grid::new(map.width, map.height, &cells).unwrap();
        prop_assert_eq!(
            border_walls(&grid),
            border_reference(&cells, map.width, map.height)
        );
    }

    #[test]
    fn auto_walls_keep_their_promises(
        map in case(Palette::Map, false),
        share in prop_oneof![Just(0.0), Just(0.02), Just(0.1), Just(0.3)],
        inflate in 0usize..=2,
    ) {
        let (width, height) = (map.width, map.height);
        let cells = blocked(&map.codes);
        let grid = Grid::new(width, height, &cells).unwrap();
        let chosen = auto_walls(&grid, inflate, share);
        let border = border_reference(&cells, width, height);
        let sizes = region_sizes(&cells, width, height);
        let measured = shaded_share(&chosen.cells, width, height, inflate);
        prop_assert!((measured - chosen.shaded).abs() < 1e-12);
        match chosen.largest_obstacle {
            None => {
                prop_assert_eq!(&chosen.cells, &border);
                prop_assert!(measured <= share);
            }
            Some(largest) => {
                prop_assert_eq!(&chosen.cells, &split(&border, &sizes, largest));
                prop_assert!(measured <= share, "shades {} > {}", measured, share);
                // The border rule alone shades too much, or it would have been kept.
                prop_assert!(shaded_share(&border, width, height, inflate) > share);
            }
        }
    }
}

/// Over random maps, how often the bisection's threshold is the largest of all that
/// keep the shading within the share: shading is not exactly monotone in the obstacles
/// (a shaded cell stops being a traversable corner for its neighbours), so a search of
/// every threshold may find a larger one. The rule must hold it on nearly every map.
#[test]
fn the_bisection_finds_the_largest_threshold_on_nearly_every_map() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::new(config(1));
    let strategy = case(Palette::Map, false);
    let (mut split_maps, mut largest_found) = (0, 0);
    for _ in 0..400 {
        let map = strategy.new_tree(&mut runner).unwrap().current();
        let (width, height) = (map.width, map.height);
        let cells = blocked(&map.codes);
        let grid = Grid::new(width, height, &cells).unwrap();
        let chosen = auto_walls(&grid, 0, 0.02);
        let Some(largest) = chosen.largest_obstacle else {
            continue;
        };
        split_maps += 1;
        let border = border_reference(&cells, width, height);
        let sizes = region_sizes(&cells, width, height);
        let best = sizes
            .iter()
            .zip(&border)
            .filter(|&(_, &code)| code == 2)
            .map(|(&size, _)| size)
            .filter(|&size| shaded_share(&split(&border, &sizes, size), width, height, 0) <= 0.02)
            .max()
            .unwrap_or(0);
        largest_found += usize::from(best == largest);
    }
    assert!(
        split_maps >= 20,
        "only {split_maps} maps needed internal walls"
    );
    assert!(
        largest_found * 100 >= split_maps * 95,
        "the largest threshold on {largest_found} of {split_maps} maps"
    );
}
