//! Exact goal distances for costs without a small integer ratio (K_D = √2, …):
//! Dijkstra over cells, since no integer clock fits the costs.

use super::DistanceField;
use crate::direction::Direction;
use crate::lattice::{Lattice, Point};
use crate::options::DiffusionOptions;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A heap entry ordered by lowest cost first.
#[derive(PartialEq)]
struct Entry(f64, usize);

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Exact GD for costs without a small integer ratio.
pub(super) fn dijkstra(
    lattice: &Lattice,
    options: &DiffusionOptions,
    goal: Point,
) -> DistanceField {
    let (width, height) = (lattice.width(), lattice.height());
    let mut values = vec![f64::INFINITY; width * height];
    let mut settled = vec![false; width * height];
    let mut heap = BinaryHeap::new();
    values[goal.1 * width + goal.0] = 0.0;
    heap.push(Entry(0.0, goal.1 * width + goal.0));
    let mut levels = 0usize;
    let mut last_level = f64::NAN;
    while let Some(Entry(cost, cell)) = heap.pop() {
        if settled[cell] {
            continue;
        }
        if levels % 65_536 == 0 && crate::cancel::requested() {
            break;
        }
        settled[cell] = true;
        if cost != last_level {
            levels += 1;
            last_level = cost;
        }
        let point = (cell % width, cell / width);
        if options.stop_at == Some(point) {
            break;
        }
        for dir in Direction::RING {
            if let Some((x, y)) = lattice.step(point, dir, options.corner_cutting) {
                let next = y * width + x;
                let candidate = cost + options.cost(dir);
                if candidate < values[next] {
                    values[next] = candidate;
                    heap.push(Entry(candidate, next));
                }
            }
        }
    }
    // Tentative values of unsettled cells are not GDs yet (only after an early stop).
    for (value, done) in values.iter_mut().zip(&settled) {
        if !done {
            *value = f64::INFINITY;
        }
    }
    DistanceField {
        width,
        height,
        values,
        steps: levels.saturating_sub(1),
    }
}
