//! Phase 2 (docs/model.md §3): rule ECR shades the concave regions of obstacle clusters.
//!
//! B = obstacle, virtual obstacle or shaded (walls are not in B); T = traversable.
//! A free cell becomes shaded when one of its corner neighbours c is in T and one of
//! the two runs of four ring cells opposite c is entirely in B. The two runs of a
//! corner share three cells, so each corner is one test:
//! `T(c) & B(a) & B(b) & B(d) & (B(first) | B(last))`.

use crate::bits::{ring_words, BitPlane};
use crate::direction::Direction;
use crate::lattice::{CellState, Lattice};

/// What shading did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ShadeStats {
    /// Time steps that shaded at least one cell (the last, empty step is not counted).
    pub steps: usize,
    /// Cells shaded.
    pub cells: usize,
}

/// For each free corner: the three ring cells both runs share, then the two cells
/// that end one run or the other (docs/model.md §3 table), as indices in ring order
/// (0 N, 1 NE, 2 E, 3 SE, 4 S, 5 SW, 6 W, 7 NW).
const CORNER_PATTERNS: [(usize, [usize; 3], [usize; 2]); 4] = {
    const fn ring(dir: Direction) -> usize {
        dir as usize
    }
    use Direction::*;
    [
        (ring(NW), [ring(E), ring(SE), ring(S)], [ring(NE), ring(SW)]),
        (ring(NE), [ring(S), ring(SW), ring(W)], [ring(SE), ring(NW)]),
        (ring(SE), [ring(W), ring(NW), ring(N)], [ring(SW), ring(NE)]),
        (ring(SW), [ring(N), ring(NE), ring(E)], [ring(NW), ring(SE)]),
    ]
};

/// Applies ECR synchronously until no free cell triggers. After the first step only
/// the words next to a cell changed by the previous step are examined, so a large map
/// with few concavities costs little more than one pass.
///
/// ```
/// use caplan::{shade_concave, Lattice};
/// let mut lattice = Lattice::from_ascii("#..\n#..\n###").unwrap();
/// shade_concave(&mut lattice);
/// assert_eq!(lattice.to_ascii(), "#..\n#+.\n###\n");
/// ```
pub fn shade_concave(lattice: &mut Lattice) -> ShadeStats {
    shade_concave_observed(lattice, |_| {})
}

/// [`shade_concave`], calling `observe` with the lattice after each step that shaded
/// something (for animations).
pub fn shade_concave_observed(lattice: &mut Lattice, observe: impl FnMut(&Lattice)) -> ShadeStats {
    shade_concave_except(lattice, None, observe)
}

/// [`shade_concave_observed`] with the cells of `frozen` never shaded: a window of a
/// lattice whose border cells are known to keep their states.
pub(crate) fn shade_concave_except(
    lattice: &mut Lattice,
    frozen: Option<&BitPlane>,
    mut observe: impl FnMut(&Lattice),
) -> ShadeStats {
    let mut stats = ShadeStats::default();
    let words_per_row = lattice.wall.words_per_row();
    let height = lattice.height();
    let outside_in_b = lattice.outside() == CellState::Obstacle;
    let mut b_plane = BitPlane::new(lattice.width(), height);
    for (index, word) in b_plane.words_mut().iter_mut().enumerate() {
        *word = lattice.obstacle.words()[index]
            | lattice.virtual_obstacle.words()[index]
            | lattice.shaded.words()[index];
    }
    let mut t_plane = lattice.traversable();

    let mut active: Vec<usize> = (0..words_per_row * height).collect();
    let mut queued = vec![false; words_per_row * height];
    let mut changes: Vec<(usize, u64)> = Vec::new();
    // Each productive step shades at least one free cell, so this bound is never hit.
    let cap = lattice.width() * height + 1;
    for _ in 0..cap {
        if crate::cancel::requested() {
            break;
        }
        changes.clear();
        for &index in &active {
            let (y, word) = (index / words_per_row, index % words_per_row);
            let frozen_bits = frozen.map_or(0, |plane| plane.words()[index]);
            let free = t_plane.words()[index] & !lattice.endpoint_word(y, word) & !frozen_bits;
            if free == 0 {
                continue;
            }
            let shaded = free & triggers(&b_plane, &t_plane, (y, word), outside_in_b);
            if shaded != 0 {
                changes.push((index, shaded));
            }
        }
        if changes.is_empty() {
            break;
        }
        stats.steps += 1;
        // Apply the step at once (synchronous update), then queue the 3 x 3 words
        // around each change: only they can trigger next.
        for index in active.drain(..) {
            queued[index] = false;
        }
        for &(index, shaded) in &changes {
            stats.cells += shaded.count_ones() as usize;
            lattice.shaded.words_mut()[index] |= shaded;
            b_plane.words_mut()[index] |= shaded;
            t_plane.words_mut()[index] &= !shaded;
            let (y, word) = (index / words_per_row, index % words_per_row);
            for row in y.saturating_sub(1)..(y + 2).min(height) {
                for column in word.saturating_sub(1)..(word + 2).min(words_per_row) {
                    let neighbour = row * words_per_row + column;
                    if !queued[neighbour] {
                        queued[neighbour] = true;
                        active.push(neighbour);
                    }
                }
            }
        }
        observe(lattice);
    }
    stats
}

/// The cells of word `word` of row `y` whose pattern fires (docs/model.md §3), with B
/// the cells of `b_plane` (`outside_in_b` beyond the lattice) and T those of
/// `t_plane`: some corner in T with the three ring cells both its runs share in B and
/// one of the two run ends in B. Whether the cell itself may be shaded is the caller's.
#[inline]
pub(crate) fn triggers(
    b_plane: &BitPlane,
    t_plane: &BitPlane,
    (y, word): (usize, usize),
    outside_in_b: bool,
) -> u64 {
    // B and T of the eight neighbours, in ring order.
    let b = ring_words(b_plane, y, word, outside_in_b);
    let t = ring_words(t_plane, y, word, false);
    let mut triggered = 0;
    for (corner, shared, ends) in CORNER_PATTERNS {
        triggered |=
            t[corner] & b[shared[0]] & b[shared[1]] & b[shared[2]] & (b[ends[0]] | b[ends[1]]);
    }
    triggered
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Shades the pattern inside a one-cell margin of free cells and strips the margin:
    /// The model's drawings (docs/model.md §3) are windows of a larger free floor (the outside is wall, not free).
    fn shaded(text: &str) -> String {
        let rows: Vec<&str> = text.lines().collect();
        let width = rows[0].len() + 2;
        let blank = ".".repeat(width);
        let padded: Vec<String> = std::iter::once(blank.clone())
            .chain(rows.iter().map(|row| format!(".{row}.")))
            .chain(std::iter::once(blank))
            .collect();
        let mut lattice = Lattice::from_ascii(&padded.join("\n")).unwrap();
        shade_concave(&mut lattice);
        let result = lattice.to_ascii();
        let lines: Vec<&str> = result.lines().collect();
        lines[1..lines.len() - 1]
            .iter()
            .map(|line| format!("{}\n", &line[1..line.len() - 1]))
            .collect()
    }

    fn lines(rows: &[&str]) -> String {
        rows.iter().map(|row| format!("{row}\n")).collect()
    }

    #[test]
    fn l_shape_fills_to_its_octagonal_hull() {
        let before = lines(&["......#...", "......#...", "......#...", "..#####..."]);
        let after = lines(&[".....+#...", "....++#...", "...+++#...", "..#####..."]);
        assert_eq!(shaded(&before), after);
    }

    #[test]
    fn u_shape_fills_completely() {
        let before = lines(&[
            "..#......#..",
            "..#......#..",
            "..#......#..",
            "..########..",
        ]);
        let after = lines(&[
            "..#++++++#..",
            "..#++++++#..",
            "..#++++++#..",
            "..########..",
        ]);
        assert_eq!(shaded(&before), after);
    }

    #[test]
    fn rectangle_and_45_degree_edge_stay_unchanged() {
        let rectangle = lines(&["...####...", "...####..."]);
        assert_eq!(shaded(&rectangle), rectangle);
        let staircase = lines(&[".........#", "........##", ".......###"]);
        assert_eq!(shaded(&staircase), staircase);
    }

    #[test]
    fn walls_are_never_shaded_nor_shade() {
        // A room corner made of walls: walls are not in B.
        let room = lines(&["WWWWW", "W....", "W....", "W...."]);
        assert_eq!(shaded(&room), room);
        // The same shape in virtual walls.
        let virtual_room = lines(&["wwwww", "w....", "w....", "w...."]);
        assert_eq!(shaded(&virtual_room), virtual_room);
    }

    #[test]
    fn start_and_goal_are_never_shaded() {
        let before = lines(&["..#S..G#..", "..#....#..", "..######.."]);
        let result = shaded(&before);
        let top: Vec<char> = result.lines().next().unwrap().chars().collect();
        assert_eq!((top[3], top[6]), ('S', 'G'));
        assert_eq!(result.lines().nth(1), Some("..#++++#.."));
    }

    #[test]
    fn virtual_obstacles_take_part_like_obstacles() {
        let before = lines(&["......o...", "......o...", "......o...", "..ooooo..."]);
        let after = lines(&[".....+o...", "....++o...", "...+++o...", "..ooooo..."]);
        assert_eq!(shaded(&before), after);
    }

    #[test]
    fn shading_crosses_word_boundaries() {
        // The L-shape of docs/model.md §3 placed so that its corner sits on columns 63/64.
        let mut rows = vec![vec!['.'; 130]; 6];
        for row in rows.iter_mut().skip(1).take(3) {
            row[66] = '#';
        }
        for cell in rows[4].iter_mut().take(67).skip(62) {
            *cell = '#';
        }
        let text: String = rows
            .iter()
            .map(|r| r.iter().collect::<String>() + "\n")
            .collect();
        let mut lattice = Lattice::from_ascii(&text).unwrap();
        let stats = shade_concave(&mut lattice);
        assert_eq!(stats.cells, 6);
        for (x, y) in [(65, 1), (64, 2), (65, 2), (63, 3), (64, 3), (65, 3)] {
            assert_eq!(lattice.state(x, y), CellState::Shaded, "({x}, {y})");
        }
    }
}
