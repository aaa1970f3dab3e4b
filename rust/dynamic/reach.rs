//! Whether two cells are connected by the moves of the lattice (docs/model.md §4):
//! searched from both at once, a cell of each side in turn, so that the work is bounded
//! by the smaller side when they are not (a robot boxed in, or a goal walled off).

use crate::bits::BitPlane;
use crate::moves::moves;
use std::collections::VecDeque;

/// Whether `from` and `to` (row-major cells) are connected through the cells of
/// `traversable`.
pub(crate) fn connected(
    traversable: &BitPlane,
    corner_cutting: bool,
    from: usize,
    to: usize,
) -> bool {
    let width = traversable.width();
    let open = |cell: usize| traversable.get(cell % width, cell / width);
    if from == to {
        return true;
    }
    if !(open(from) && open(to)) {
        return false;
    }
    // 1 reached from `from`, 2 from `to`.
    let mut side = vec![0u8; traversable.width() * traversable.height()];
    let mut fronts = [VecDeque::from([from]), VecDeque::from([to])];
    (side[from], side[to]) = (1, 2);
    loop {
        for (k, mark) in [(0, 1u8), (1, 2u8)] {
            let Some(cell) = fronts[k].pop_front() else {
                // One side is exhausted without meeting the other.
                return false;
            };
            for (next, ()) in moves(traversable, cell, corner_cutting).with(|_| ()) {
                match side[next] {
                    0 => {
                        side[next] = mark;
                        fronts[k].push_back(next);
                    }
                    other if other != mark => return true,
                    _ => {}
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::Lattice;

    fn traversable(text: &str) -> BitPlane {
        Lattice::from_ascii(text).unwrap().traversable()
    }

    #[test]
    fn cells_across_a_wall_are_not_connected() {
        let plane = traversable("..#..\n..#..\n..#..");
        assert!(!connected(&plane, true, 0, 4));
        assert!(connected(&plane, true, 0, 11));
    }

    #[test]
    fn the_corner_rule_decides_a_diagonal_gap() {
        let plane = traversable(".#\n#.");
        assert!(connected(&plane, true, 0, 3));
        assert!(!connected(&plane, false, 0, 3));
    }
}
