//! The eight Moore directions of the lattice (docs/model.md §0).

/// The eight Moore directions (N is y-1, E is x+1), in the ring order of docs/model.md §0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// y-1
    N,
    /// x+1, y-1
    NE,
    /// x+1
    E,
    /// x+1, y+1
    SE,
    /// y+1
    S,
    /// x-1, y+1
    SW,
    /// x-1
    W,
    /// x-1, y-1
    NW,
}

impl Direction {
    /// The ring order N, NE, E, SE, S, SW, W, NW.
    pub const RING: [Direction; 8] = [
        Direction::N,
        Direction::NE,
        Direction::E,
        Direction::SE,
        Direction::S,
        Direction::SW,
        Direction::W,
        Direction::NW,
    ];
    /// The lateral directions.
    pub const LATERAL: [Direction; 4] = [Direction::N, Direction::E, Direction::S, Direction::W];
    /// The diagonal directions.
    pub const DIAGONAL: [Direction; 4] =
        [Direction::NE, Direction::SE, Direction::SW, Direction::NW];

    /// `(dx, dy)` of one step.
    pub fn offset(self) -> (isize, isize) {
        match self {
            Direction::N => (0, -1),
            Direction::NE => (1, -1),
            Direction::E => (1, 0),
            Direction::SE => (1, 1),
            Direction::S => (0, 1),
            Direction::SW => (-1, 1),
            Direction::W => (-1, 0),
            Direction::NW => (-1, -1),
        }
    }

    /// Whether the step is diagonal.
    pub fn is_diagonal(self) -> bool {
        let (dx, dy) = self.offset();
        dx != 0 && dy != 0
    }

    /// The two lateral directions a diagonal step passes between (itself twice if lateral).
    pub fn components(self) -> (Direction, Direction) {
        match self {
            Direction::NE => (Direction::N, Direction::E),
            Direction::SE => (Direction::S, Direction::E),
            Direction::SW => (Direction::S, Direction::W),
            Direction::NW => (Direction::N, Direction::W),
            lateral => (lateral, lateral),
        }
    }
}
