//! Phase 1 (docs/model.md §2): rules OE and WE enlarge obstacles and walls into free cells.

use crate::bits::dilate;
use crate::lattice::{CellState, Lattice};

/// What an enlargement did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EnlargeStats {
    /// Time steps that changed at least one cell.
    pub steps: usize,
    /// Free cells turned virtual obstacle.
    pub virtual_obstacles: usize,
    /// Free cells turned virtual wall.
    pub virtual_walls: usize,
}

/// Applies OE/WE synchronously for `steps` time steps, stopping early once a step
/// changes nothing (later steps would not either).
///
/// Each step, a free cell with an obstacle or virtual obstacle neighbour becomes a
/// virtual obstacle (OE); otherwise one with a wall or virtual wall neighbour becomes a
/// virtual wall (WE). Start and goal never change. Shaded cells count as virtual
/// obstacles (docs/model.md §1).
///
/// ```
/// use caplan::{enlarge, Lattice};
/// let mut lattice = Lattice::from_ascii("...\n.#.\n...").unwrap();
/// enlarge(&mut lattice, 1);
/// assert_eq!(lattice.to_ascii(), "ooo\no#o\nooo\n");
/// ```
pub fn enlarge(lattice: &mut Lattice, steps: usize) -> EnlargeStats {
    enlarge_observed(lattice, steps, |_| {})
}

/// [`enlarge`], calling `observe` with the lattice after each step that changed a cell
/// (for animations).
pub fn enlarge_observed(
    lattice: &mut Lattice,
    steps: usize,
    mut observe: impl FnMut(&Lattice),
) -> EnlargeStats {
    let mut stats = EnlargeStats::default();
    if steps == 0 {
        return stats;
    }
    let words_per_row = lattice.wall.words_per_row();
    let height = lattice.height();
    let outside_is_obstacle = lattice.outside() == CellState::Obstacle;
    let outside_is_wall = lattice.outside() == CellState::Wall;
    // The word index and bit of the start and the goal.
    let endpoints: Vec<(usize, u64)> = [lattice.start(), lattice.goal()]
        .into_iter()
        .flatten()
        .map(|(x, y)| (y * words_per_row + x / 64, 1u64 << (x % 64)))
        .collect();
    let mut new_obstacles = vec![0u64; words_per_row * height];
    let mut new_walls = vec![0u64; words_per_row * height];
    for _ in 0..steps {
        if crate::cancel::requested() {
            break;
        }
        let obstacle_like = union_plane(lattice, |l, i| {
            l.obstacle.words()[i] | l.virtual_obstacle.words()[i] | l.shaded.words()[i]
        });
        let wall_like = union_plane(lattice, |l, i| {
            l.wall.words()[i] | l.virtual_wall.words()[i]
        });
        // Blocked cells themselves are never free, so the dilations (which include the
        // cell) give "some neighbour is obstacle-like / wall-like" on the free cells.
        let near_obstacles = dilate(&obstacle_like, outside_is_obstacle);
        let near_walls = dilate(&wall_like, outside_is_wall);
        for y in 0..height {
            for word in 0..words_per_row {
                let index = y * words_per_row + word;
                let free = !lattice.blocked_word(index) & lattice.wall.valid_mask(word);
                let near_obstacle = near_obstacles.words()[index];
                let near_wall = near_walls.words()[index];
                // OE has priority: WE only where no obstacle is adjacent.
                new_obstacles[index] = free & near_obstacle;
                new_walls[index] = free & !near_obstacle & near_wall;
            }
        }
        // The start and goal are never covered.
        for &(index, bit) in &endpoints {
            new_obstacles[index] &= !bit;
            new_walls[index] &= !bit;
        }
        let changed = new_obstacles
            .iter()
            .zip(&new_walls)
            .any(|(obstacles, walls)| obstacles | walls != 0);
        if !changed {
            break;
        }
        stats.steps += 1;
        for (plane, new) in [
            (&mut lattice.virtual_obstacle, &new_obstacles),
            (&mut lattice.virtual_wall, &new_walls),
        ] {
            for (word, added) in plane.words_mut().iter_mut().zip(new.iter()) {
                *word |= added;
            }
        }
        stats.virtual_obstacles += new_obstacles
            .iter()
            .map(|w| w.count_ones() as usize)
            .sum::<usize>();
        stats.virtual_walls += new_walls
            .iter()
            .map(|w| w.count_ones() as usize)
            .sum::<usize>();
        observe(lattice);
    }
    stats
}

/// A plane whose words are `combine(lattice, word_index)`.
fn union_plane(
    lattice: &Lattice,
    combine: impl Fn(&Lattice, usize) -> u64,
) -> crate::bits::BitPlane {
    let mut plane = crate::bits::BitPlane::new(lattice.width(), lattice.height());
    for (index, word) in plane.words_mut().iter_mut().enumerate() {
        *word = combine(lattice, index);
    }
    plane
}

#[cfg(test)]
mod tests {
    use super::*;

    fn enlarged(text: &str, steps: usize) -> String {
        let mut lattice = Lattice::from_ascii(text).unwrap();
        enlarge(&mut lattice, steps);
        lattice.to_ascii()
    }

    #[test]
    fn obstacle_enlargement_has_priority_over_wall_enlargement() {
        // The middle column touches both the wall and the obstacle: OE wins.
        assert_eq!(
            enlarged("W.#..\n.....\n.....\n.....", 1),
            "Wo#ow\nwooow\nw...w\nwwwww\n"
        );
    }

    #[test]
    fn outside_behaves_as_wall() {
        assert_eq!(enlarged(".....\n.....\n.....", 1), "wwwww\nw...w\nwwwww\n");
    }

    #[test]
    fn start_and_goal_are_never_covered() {
        assert_eq!(enlarged("S#G\n...", 2), "S#G\nooo\n");
    }

    #[test]
    fn zero_steps_change_nothing_and_steps_stop_when_stable() {
        assert_eq!(enlarged("...\n.#.\n...", 0), "...\n.#.\n...\n");
        let mut lattice = Lattice::from_ascii("...\n.#.\n...").unwrap();
        let stats = enlarge(&mut lattice, 5);
        assert_eq!(stats.steps, 1);
        assert_eq!(stats.virtual_obstacles, 8);
    }

    #[test]
    fn enlargement_grows_one_ring_per_step() {
        let text = ".......\n.......\n.......\n...#...\n.......\n.......\n.......";
        assert_eq!(
            enlarged(text, 2),
            "wwwwwww\nwooooow\nwooooow\nwoo#oow\nwooooow\nwooooow\nwwwwwww\n"
        );
    }
}
