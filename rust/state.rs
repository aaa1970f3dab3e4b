//! The eight cell states of the lattice and their public codes (docs/model.md §1).

/// The eight cell states with their public codes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum CellState {
    /// Open floor.
    Free = 0,
    /// Room wall of the map.
    Wall = 1,
    /// Internal obstacle of the map.
    Obstacle = 2,
    /// Free cell blocked by wall enlargement (WE).
    VirtualWall = 3,
    /// Free cell blocked by obstacle enlargement (OE).
    VirtualObstacle = 4,
    /// The robot's cell.
    Start = 5,
    /// The target cell.
    Goal = 6,
    /// Free cell blocked by concave-region shading (ECR); behaves as a virtual obstacle.
    Shaded = 7,
}

impl CellState {
    /// The public code of the state (docs/model.md §1).
    pub fn code(self) -> u8 {
        self as u8
    }

    /// The state with a public code, if the code is one of 0..=7.
    pub fn from_code(code: u8) -> Option<CellState> {
        Some(match code {
            0 => CellState::Free,
            1 => CellState::Wall,
            2 => CellState::Obstacle,
            3 => CellState::VirtualWall,
            4 => CellState::VirtualObstacle,
            5 => CellState::Start,
            6 => CellState::Goal,
            7 => CellState::Shaded,
            _ => return None,
        })
    }

    /// The character of the ASCII form used by tests and `Debug`.
    pub fn to_ascii(self) -> char {
        match self {
            CellState::Free => '.',
            CellState::Wall => 'W',
            CellState::Obstacle => '#',
            CellState::VirtualWall => 'w',
            CellState::VirtualObstacle => 'o',
            CellState::Start => 'S',
            CellState::Goal => 'G',
            CellState::Shaded => '+',
        }
    }

    /// The state of an ASCII character, if it is one of `. W # w o S G +`.
    pub fn from_ascii(character: char) -> Option<CellState> {
        Some(match character {
            '.' => CellState::Free,
            'W' => CellState::Wall,
            '#' => CellState::Obstacle,
            'w' => CellState::VirtualWall,
            'o' => CellState::VirtualObstacle,
            'S' => CellState::Start,
            'G' => CellState::Goal,
            '+' => CellState::Shaded,
            _ => return None,
        })
    }

    /// Free, start and goal cells can be entered by the robot.
    pub fn is_traversable(self) -> bool {
        matches!(self, CellState::Free | CellState::Start | CellState::Goal)
    }
}
