//! A slow, per-cell reference of every phase, written from the model specification
//! alone (docs/model.md §1–§7), on plain row-major state codes (`codes[y * width + x]`).
//!
//! Nothing here is clever: every rule is applied cell by cell, synchronously, exactly
//! as the specification words it, so that the bitboard kernels can be checked
//! against it.

use caplan::Point;

/// Open floor.
pub const FREE: u8 = 0;
/// Room wall of the map.
pub const WALL: u8 = 1;
/// Internal obstacle of the map.
pub const OBSTACLE: u8 = 2;
/// Free cell blocked by wall enlargement.
pub const VIRTUAL_WALL: u8 = 3;
/// Free cell blocked by obstacle enlargement.
pub const VIRTUAL_OBSTACLE: u8 = 4;
/// The robot's cell.
pub const START: u8 = 5;
/// The target cell.
pub const GOAL: u8 = 6;
/// Free cell blocked by concave-region shading.
pub const SHADED: u8 = 7;

/// What the cells outside the lattice behave as (docs/model.md §0: wall; PATHP: obstacle).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outside {
    /// Every variant but PATHP.
    Wall,
    /// PATHP, whose walls are merged into obstacles.
    Obstacle,
}

impl Outside {
    fn code(self) -> u8 {
        match self {
            Outside::Wall => WALL,
            Outside::Obstacle => OBSTACLE,
        }
    }
}

/// A direction as a column and row offset.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Direction {
    /// Column offset (E is +1).
    pub dx: isize,
    /// Row offset (S is +1).
    pub dy: isize,
}

impl Direction {
    const fn new(dx: isize, dy: isize) -> Direction {
        Direction { dx, dy }
    }

    /// A corner neighbour (both offsets non-zero).
    pub fn is_diagonal(self) -> bool {
        self.dx != 0 && self.dy != 0
    }
}

/// North, y - 1.
pub const N: Direction = Direction::new(0, -1);
/// North-east.
pub const NE: Direction = Direction::new(1, -1);
/// East, x + 1.
pub const E: Direction = Direction::new(1, 0);
/// South-east.
pub const SE: Direction = Direction::new(1, 1);
/// South, y + 1.
pub const S: Direction = Direction::new(0, 1);
/// South-west.
pub const SW: Direction = Direction::new(-1, 1);
/// West, x - 1.
pub const W: Direction = Direction::new(-1, 0);
/// North-west.
pub const NW: Direction = Direction::new(-1, -1);

/// The ring order of docs/model.md §0.
pub const RING: [Direction; 8] = [N, NE, E, SE, S, SW, W, NW];

/// The route's last tie-break order of docs/model.md §5.
pub const ROUTE_ORDER: [Direction; 8] = [NW, W, SW, N, S, NE, E, SE];

/// The eight ECR patterns of docs/model.md §3, written out as its table: the free corner,
/// and a run of four ring cells that must all be in B.
pub const ECR_PATTERNS: [(Direction, [Direction; 4]); 8] = [
    (NW, [NE, E, SE, S]),
    (NW, [E, SE, S, SW]),
    (NE, [SE, S, SW, W]),
    (NE, [S, SW, W, NW]),
    (SE, [SW, W, NW, N]),
    (SE, [W, NW, N, NE]),
    (SW, [NW, N, NE, E]),
    (SW, [N, NE, E, SE]),
];

/// Free, start and goal cells (docs/model.md §1).
pub fn is_traversable(code: u8) -> bool {
    matches!(code, FREE | START | GOAL)
}

/// The set B of docs/model.md §3: obstacle, virtual obstacle, shaded.
fn in_b(code: u8) -> bool {
    matches!(code, OBSTACLE | VIRTUAL_OBSTACLE | SHADED)
}

/// The lattice as seen by the rules: the codes plus the outside state.
#[derive(Clone, Copy)]
struct View<'a> {
    codes: &'a [u8],
    width: usize,
    height: usize,
    outside: u8,
}

impl View<'_> {
    /// The cell one `direction` away from `(x, y)`, if it lies inside the lattice.
    fn neighbour(&self, (x, y): Point, direction: Direction) -> Option<Point> {
        let nx = x as isize + direction.dx;
        let ny = y as isize + direction.dy;
        if nx < 0 || ny < 0 || nx >= self.width as isize || ny >= self.height as isize {
            None
        } else {
            Some((nx as usize, ny as usize))
        }
    }

    /// The state of the cell one `direction` away; the outside state past the edge.
    fn state(&self, point: Point, direction: Direction) -> u8 {
        match self.neighbour(point, direction) {
            Some((x, y)) => self.codes[y * self.width + x],
            None => self.outside,
        }
    }
}

fn find(codes: &[u8], width: usize, code: u8) -> Option<Point> {
    codes
        .iter()
        .position(|&value| value == code)
        .map(|index| (index % width, index / width))
}

/// The start cell (code 5), if any.
pub fn start_of(codes: &[u8], width: usize) -> Option<Point> {
    find(codes, width, START)
}

/// The goal cell (code 6), if any.
pub fn goal_of(codes: &[u8], width: usize) -> Option<Point> {
    find(codes, width, GOAL)
}

/// Phase 1 (docs/model.md §2): `steps` synchronous steps of OE then WE on every free cell.
///
/// Shaded cells behave as virtual obstacles (docs/model.md §1).
pub fn enlarge(
    codes: &[u8],
    width: usize,
    height: usize,
    steps: usize,
    outside: Outside,
) -> Vec<u8> {
    let mut current = codes.to_vec();
    for _ in 0..steps {
        current = enlarge_step(&current, width, height, outside);
    }
    current
}

/// One synchronous enlargement step.
pub fn enlarge_step(codes: &[u8], width: usize, height: usize, outside: Outside) -> Vec<u8> {
    let view = View {
        codes,
        width,
        height,
        outside: outside.code(),
    };
    let mut next = codes.to_vec();
    for y in 0..height {
        for x in 0..width {
            if codes[y * width + x] != FREE {
                continue;
            }
            let states: Vec<u8> = RING.iter().map(|&d| view.state((x, y), d)).collect();
            if states
                .iter()
                .any(|&s| matches!(s, OBSTACLE | VIRTUAL_OBSTACLE | SHADED))
            {
                next[y * width + x] = VIRTUAL_OBSTACLE;
            } else if states.iter().any(|&s| matches!(s, WALL | VIRTUAL_WALL)) {
                next[y * width + x] = VIRTUAL_WALL;
            }
        }
    }
    next
}

/// Phase 2 (docs/model.md §3): ECR, synchronously, until no free cell triggers.
///
/// Returns the codes and the number of steps that shaded at least one cell.
pub fn shade(codes: &[u8], width: usize, height: usize, outside: Outside) -> (Vec<u8>, usize) {
    let mut current = codes.to_vec();
    let mut steps = 0;
    loop {
        let view = View {
            codes: &current,
            width,
            height,
            outside: outside.code(),
        };
        let mut next = current.clone();
        let mut changed = false;
        for y in 0..height {
            for x in 0..width {
                if current[y * width + x] != FREE {
                    continue;
                }
                let triggers = ECR_PATTERNS.iter().any(|(corner, run)| {
                    is_traversable(view.state((x, y), *corner))
                        && run.iter().all(|&d| in_b(view.state((x, y), d)))
                });
                if triggers {
                    next[y * width + x] = SHADED;
                    changed = true;
                }
            }
        }
        if !changed {
            return (current, steps);
        }
        current = next;
        steps += 1;
    }
}

/// Whether a move from `from` one `direction` away is allowed: the target is inside
/// and traversable, and with `corner_cutting` off a diagonal move needs both
/// orthogonal cells it passes traversable (docs/model.md §4).
fn move_allowed(
    view: &View<'_>,
    from: Point,
    direction: Direction,
    corner_cutting: bool,
) -> Option<Point> {
    let target = view.neighbour(from, direction)?;
    if !is_traversable(view.codes[target.1 * view.width + target.0]) {
        return None;
    }
    if direction.is_diagonal() && !corner_cutting {
        let horizontal = view.state(from, Direction::new(direction.dx, 0));
        let vertical = view.state(from, Direction::new(0, direction.dy));
        if !is_traversable(horizontal) || !is_traversable(vertical) {
            return None;
        }
    }
    Some(target)
}

fn step_cost(direction: Direction, lateral: f64, diagonal: f64) -> f64 {
    if direction.is_diagonal() {
        diagonal
    } else {
        lateral
    }
}

/// Phase 3, exact mode (docs/model.md §4): the fixed point of "GD(c) = min over allowed
/// neighbours n of GD(n) + K(c, n)", reached by sweeping every cell while any value
/// changes (Bellman-Ford). The goal is 0; unreachable cells are infinite.
pub fn diffuse_exact(
    codes: &[u8],
    width: usize,
    height: usize,
    lateral: f64,
    diagonal: f64,
    corner_cutting: bool,
) -> Vec<f64> {
    let view = View {
        codes,
        width,
        height,
        outside: WALL,
    };
    let mut distance = vec![f64::INFINITY; width * height];
    let Some((gx, gy)) = goal_of(codes, width) else {
        return distance;
    };
    distance[gy * width + gx] = 0.0;
    loop {
        let mut changed = false;
        for y in 0..height {
            for x in 0..width {
                let index = y * width + x;
                if !is_traversable(codes[index]) || (x, y) == (gx, gy) {
                    continue;
                }
                for direction in RING {
                    if let Some((nx, ny)) = move_allowed(&view, (x, y), direction, corner_cutting) {
                        let candidate =
                            distance[ny * width + nx] + step_cost(direction, lateral, diagonal);
                        if candidate < distance[index] {
                            distance[index] = candidate;
                            changed = true;
                        }
                    }
                }
            }
        }
        if !changed {
            return distance;
        }
    }
}

/// Phase 3, literal mode (docs/model.md §4): one synchronous CA step per ring. A cell without
/// a value takes one the first step any allowed neighbour has one, from the
/// neighbour with the lowest GD v (a lateral neighbour wins a tie with a diagonal
/// one): v + K_L if lateral, v + K_D if diagonal; it keeps it. Spreading stops after
/// the step in which `stop_at` got a value, or when nothing changes.
///
/// In this mode "lowest v, then + K" and "lowest v + K" always pick the same value,
/// and the lateral tie rule never decides one: every neighbour holding a value when
/// a cell takes its own got it in the previous step, so their values are
/// a·K_L + b·K_D with the same a + b; a lateral and a diagonal neighbour lie at
/// goal displacements of opposite parity, so their a (the number of lateral moves)
/// differ, and then their values differ by a non-zero multiple of K_D − K_L.
#[allow(clippy::too_many_arguments)]
pub fn diffuse_literal(
    codes: &[u8],
    width: usize,
    height: usize,
    lateral: f64,
    diagonal: f64,
    corner_cutting: bool,
    stop_at: Option<Point>,
) -> Vec<f64> {
    let view = View {
        codes,
        width,
        height,
        outside: WALL,
    };
    let mut distance = vec![f64::INFINITY; width * height];
    let Some((gx, gy)) = goal_of(codes, width) else {
        return distance;
    };
    distance[gy * width + gx] = 0.0;
    loop {
        if let Some((sx, sy)) = stop_at {
            if distance[sy * width + sx].is_finite() {
                return distance;
            }
        }
        let mut next = distance.clone();
        let mut changed = false;
        for y in 0..height {
            for x in 0..width {
                let index = y * width + x;
                if !is_traversable(codes[index]) || distance[index].is_finite() {
                    continue;
                }
                // (v, is_diagonal) of the chosen neighbour.
                let mut best: Option<(f64, bool)> = None;
                for direction in RING {
                    let Some((nx, ny)) = move_allowed(&view, (x, y), direction, corner_cutting)
                    else {
                        continue;
                    };
                    let value = distance[ny * width + nx];
                    if !value.is_finite() {
                        continue;
                    }
                    let diagonal_move = direction.is_diagonal();
                    best = match best {
                        None => Some((value, diagonal_move)),
                        Some((v, d)) if value < v || (value == v && d && !diagonal_move) => {
                            Some((value, diagonal_move))
                        }
                        keep => keep,
                    };
                }
                if let Some((value, diagonal_move)) = best {
                    next[index] = value + if diagonal_move { diagonal } else { lateral };
                    changed = true;
                }
            }
        }
        if !changed {
            return distance;
        }
        distance = next;
    }
}

/// Equality up to a relative 1e-9.
///
/// With costs 1 and 1.5 (or 1 and 1) every GD is an exact multiple of 0.5, so this
/// is plain equality there; with an irrational K_D two sums of the same moves taken
/// in a different order can differ in the last bit, and the specification's
/// comparisons (cheapest-path test, lowest GD, ties) are about the exact values.
pub fn approx_eq(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

fn approx_lt(a: f64, b: f64) -> bool {
    a < b && !approx_eq(a, b)
}

/// Phase 4 (docs/model.md §5): the route from the start down the field to the goal.
///
/// Candidates are the allowed neighbours with a GD on a cheapest path
/// (GD(n) + K = GD(c); literal mode: GD(n) < GD(c)); then the lowest GD, then the
/// smallest Euclidean distance to the goal, then the first in NW, W, SW, N, S, NE,
/// E, SE. `None` when the start has no GD (or the field leaves the route stuck).
#[allow(clippy::too_many_arguments)]
pub fn route(
    codes: &[u8],
    width: usize,
    height: usize,
    distance: &[f64],
    lateral: f64,
    diagonal: f64,
    corner_cutting: bool,
    literal: bool,
) -> Option<Vec<Point>> {
    let view = View {
        codes,
        width,
        height,
        outside: WALL,
    };
    let start = start_of(codes, width)?;
    let goal = goal_of(codes, width)?;
    if !distance[start.1 * width + start.0].is_finite() {
        return None;
    }
    let mut cells = vec![start];
    let mut current = start;
    while current != goal {
        if cells.len() > width * height {
            return None;
        }
        let here = distance[current.1 * width + current.0];
        let candidates: Vec<(Point, f64)> = ROUTE_ORDER
            .iter()
            .filter_map(|&direction| {
                let target = move_allowed(&view, current, direction, corner_cutting)?;
                let value = distance[target.1 * width + target.0];
                if !value.is_finite() {
                    return None;
                }
                let on_route = if literal {
                    approx_lt(value, here)
                } else {
                    approx_eq(value + step_cost(direction, lateral, diagonal), here)
                };
                on_route.then_some((target, value))
            })
            .collect();
        let lowest = candidates
            .iter()
            .map(|&(_, value)| value)
            .fold(f64::INFINITY, f64::min);
        let squared_to_goal = |(x, y): Point| {
            let dx = x as i64 - goal.0 as i64;
            let dy = y as i64 - goal.1 as i64;
            dx * dx + dy * dy
        };
        let lowest_cells: Vec<Point> = candidates
            .iter()
            .filter(|&&(_, value)| approx_eq(value, lowest))
            .map(|&(point, _)| point)
            .collect();
        let nearest = lowest_cells.iter().map(|&p| squared_to_goal(p)).min()?;
        // `candidates` is in ROUTE_ORDER, so the first nearest one wins the last tie.
        let next = *lowest_cells
            .iter()
            .find(|&&p| squared_to_goal(p) == nearest)?;
        cells.push(next);
        current = next;
    }
    Some(cells)
}

/// The metrics of docs/model.md §7.
#[derive(Clone, Debug, PartialEq)]
pub struct Metrics {
    /// 1 per lateral and 1.5 per diagonal move.
    pub distance: f64,
    /// The route's cost under the planner's K_L / K_D.
    pub cost: f64,
    /// Euclidean length (1 and √2 per move) times the cell size.
    pub length: f64,
    /// Moves.
    pub moves: usize,
    /// Lateral moves.
    pub lateral: usize,
    /// Diagonal moves.
    pub diagonal: usize,
    /// Heading changes (the initial heading does not count).
    pub rotations: usize,
    /// Sum of the absolute heading changes, in degrees.
    pub turning_deg: f64,
}

/// The metrics of a route (docs/model.md §7).
pub fn metrics(cells: &[Point], lateral_cost: f64, diagonal_cost: f64, cell_size: f64) -> Metrics {
    let mut result = Metrics {
        distance: 0.0,
        cost: 0.0,
        length: 0.0,
        moves: 0,
        lateral: 0,
        diagonal: 0,
        rotations: 0,
        turning_deg: 0.0,
    };
    let mut previous_heading: Option<usize> = None;
    for pair in cells.windows(2) {
        let direction = Direction::new(
            pair[1].0 as isize - pair[0].0 as isize,
            pair[1].1 as isize - pair[0].1 as isize,
        );
        let heading = RING
            .iter()
            .position(|&d| d == direction)
            .expect("a route moves to one of the eight neighbours");
        result.moves += 1;
        if direction.is_diagonal() {
            result.diagonal += 1;
            result.distance += 1.5;
            result.cost += diagonal_cost;
            result.length += std::f64::consts::SQRT_2 * cell_size;
        } else {
            result.lateral += 1;
            result.distance += 1.0;
            result.cost += lateral_cost;
            result.length += cell_size;
        }
        if let Some(previous) = previous_heading {
            // Ring positions are 45° apart; the change is the shorter way round.
            let steps = (heading + 8 - previous) % 8;
            let steps = steps.min(8 - steps);
            if steps != 0 {
                result.rotations += 1;
                result.turning_deg += 45.0 * steps as f64;
            }
        }
        previous_heading = Some(heading);
    }
    result
}

/// A variant as the pipeline sees it (docs/model.md §6).
#[derive(Clone, Copy, Debug)]
pub struct Variant {
    /// K_L.
    pub lateral: f64,
    /// K_D.
    pub diagonal: f64,
    /// Runs ECR.
    pub shades: bool,
    /// Merges walls into obstacles (PATHP).
    pub merges_walls: bool,
}

/// The outcome of the reference pipeline.
#[derive(Clone, Debug)]
pub struct Plan {
    /// Final states.
    pub codes: Vec<u8>,
    /// The goal-distance field of the final states.
    pub distance: Vec<f64>,
    /// The route, if any.
    pub route: Option<Vec<Point>>,
    /// Whether the shading was dropped because it cut the goal off.
    pub shading_dropped: bool,
}

/// The options of the reference pipeline that are not part of the variant.
#[derive(Clone, Copy, Debug)]
pub struct PlanOptions {
    /// Enlargement steps.
    pub inflate: usize,
    /// Diagonal moves between blocked orthogonal cells allowed.
    pub corner_cutting: bool,
    /// Literal diffusion.
    pub literal: bool,
}

/// The whole pipeline (docs/model.md §1–§6) on a map of codes 0, 1, 2 and valid endpoints.
#[allow(clippy::too_many_arguments)]
pub fn plan(
    map: &[u8],
    width: usize,
    height: usize,
    start: Point,
    goal: Point,
    variant: Variant,
    options: PlanOptions,
) -> Plan {
    let mut codes = map.to_vec();
    codes[start.1 * width + start.0] = START;
    codes[goal.1 * width + goal.0] = GOAL;
    let outside = if variant.merges_walls {
        for code in codes.iter_mut() {
            if *code == WALL {
                *code = OBSTACLE;
            }
        }
        Outside::Obstacle
    } else {
        Outside::Wall
    };
    let enlarged = enlarge(&codes, width, height, options.inflate, outside);
    let diffuse_and_route = |codes: &[u8]| {
        let distance = if options.literal {
            diffuse_literal(
                codes,
                width,
                height,
                variant.lateral,
                variant.diagonal,
                options.corner_cutting,
                Some(start),
            )
        } else {
            diffuse_exact(
                codes,
                width,
                height,
                variant.lateral,
                variant.diagonal,
                options.corner_cutting,
            )
        };
        let route = route(
            codes,
            width,
            height,
            &distance,
            variant.lateral,
            variant.diagonal,
            options.corner_cutting,
            options.literal,
        );
        (distance, route)
    };
    if variant.shades {
        let (shaded, _) = shade(&enlarged, width, height, outside);
        let (distance, route) = diffuse_and_route(&shaded);
        if route.is_none() {
            // docs/model.md §3: goal reachable after phase 1 but not after phase 2: plan as +D.
            let (unshaded_distance, unshaded_route) = diffuse_and_route(&enlarged);
            if unshaded_route.is_some() {
                return Plan {
                    codes: enlarged,
                    distance: unshaded_distance,
                    route: unshaded_route,
                    shading_dropped: true,
                };
            }
        }
        return Plan {
            codes: shaded,
            distance,
            route,
            shading_dropped: false,
        };
    }
    let (distance, route) = diffuse_and_route(&enlarged);
    Plan {
        codes: enlarged,
        distance,
        route,
        shading_dropped: false,
    }
}
