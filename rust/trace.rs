//! Frames of a plan for animations: the lattice after each enlargement and ECR step,
//! the diffusion wave, and the route being built, as the paper's figures show them.

use crate::diffusion::Levels;
use crate::direction::Direction;
use crate::error::Error;
use crate::grid::Grid;
use crate::lattice::{Lattice, Point};
use crate::options::{Diffusion, PlanOptions};
use crate::planner::{plan_observed, Plan};
use crate::variant::Stage;
use std::collections::VecDeque;

/// Frame code of a cell whose GD was set by a lateral update (GDLS) in this frame.
pub const LATERAL_UPDATE: u8 = 8;
/// Frame code of a cell whose GD was set by a diagonal update (GDDS) in this frame.
pub const DIAGONAL_UPDATE: u8 = 9;
/// Frame code of a cell that had its GD before this frame.
pub const HAS_DISTANCE: u8 = 10;
/// Frame code of a route cell.
pub const ROUTE_CELL: u8 = 11;

/// One picture of the run: docs/model.md §1 codes plus the frame codes above.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// What the frame shows, e.g. `"shade 3"`.
    pub label: String,
    /// Row-major codes.
    pub cells: Vec<u8>,
}

/// Plans like [`plan`] and records at most about `max_frames` frames of it: the map,
/// each enlargement step, each ECR step (observed as the plan runs them), the diffusion
/// wave and the route. Steps are grouped when a phase has more steps than its share of
/// frames.
///
/// # Errors
/// Those of [`plan`].
pub fn trace_plan(
    grid: &Grid<'_>,
    (start, goal): (Point, Point),
    options: &PlanOptions,
    max_frames: usize,
) -> Result<(Plan, Vec<Frame>), Error> {
    let budget = max_frames.max(8);
    let (mut frames, mut shade_frames) = (Vec::new(), Vec::new());
    let result = plan_observed(grid, start, goal, options, |stage, lattice| match stage {
        Stage::Map => frames.push(frame("map".into(), lattice)),
        Stage::Enlarge(step) => frames.push(frame(format!("enlarge {step}"), lattice)),
        Stage::Enlarged => {}
        Stage::Shade(step) => shade_frames.push(frame(format!("shade {step}"), lattice)),
    })?;
    frames.extend(thin(shade_frames, budget / 4));
    if result.shading_dropped {
        frames.push(frame("shading dropped".into(), &result.lattice));
    }
    let route_share = budget / 8;
    let wave_share = budget.saturating_sub(frames.len() + route_share + 1).max(1);
    frames.extend(wave_frames(&result, options, wave_share));
    frames.extend(route_frames(&result, route_share));
    Ok((result, frames))
}

fn frame(label: String, lattice: &Lattice) -> Frame {
    Frame {
        label,
        cells: lattice.codes(),
    }
}

/// Keeps at most `limit` frames, evenly spaced, always the last.
fn thin(frames: Vec<Frame>, limit: usize) -> Vec<Frame> {
    let limit = limit.max(1);
    if frames.len() <= limit {
        return frames;
    }
    let count = frames.len();
    frames
        .into_iter()
        .enumerate()
        .filter(|(index, _)| (index + 1) * limit / count != index * limit / count)
        .map(|(_, frame)| frame)
        .collect()
}

/// The wave: cells appear in the order of their diffusion step, coloured by whether
/// their GD came from a lateral or a diagonal neighbour (GDLS wins a tie).
fn wave_frames(result: &Plan, options: &PlanOptions, limit: usize) -> Vec<Frame> {
    let lattice = &result.lattice;
    let field = &result.field;
    let (width, height) = (lattice.width(), lattice.height());
    let costs = options.costs().unwrap_or_default();
    let levels = Levels::of(costs);
    let lateral_step = levels.level(costs.lateral());
    let literal = options.diffusion == Diffusion::Literal;
    let steps = diffusion_steps(result, options, &levels);
    let last = steps
        .iter()
        .copied()
        .filter(|&s| s != usize::MAX)
        .max()
        .unwrap_or(0);
    let per_frame = (last + 1).div_ceil(limit.max(1)).max(1);
    let base = lattice.codes();
    let mut update = vec![0u8; width * height];
    for y in 0..height {
        for x in 0..width {
            let cell = y * width + x;
            if steps[cell] == usize::MAX {
                continue;
            }
            let here = field.get(x, y);
            let lateral = Direction::LATERAL.iter().any(|&dir| {
                lattice
                    .step((x, y), dir, options.corner_cutting)
                    .is_some_and(|(nx, ny)| {
                        let there = levels.level(field.get(nx, ny));
                        if literal {
                            steps[ny * width + nx] < steps[cell]
                        } else {
                            levels.same(there + lateral_step, levels.level(here))
                        }
                    })
            });
            update[cell] = if lateral || here == 0.0 {
                LATERAL_UPDATE
            } else {
                DIAGONAL_UPDATE
            };
        }
    }
    (0..=last / per_frame)
        .map(|index| {
            let (first, end) = (index * per_frame, (index + 1) * per_frame);
            let cells = base
                .iter()
                .zip(steps.iter().zip(&update))
                .map(|(&code, (&step, &kind))| {
                    if step == usize::MAX || code == 5 || code == 6 || step >= end {
                        code
                    } else if step >= first {
                        kind
                    } else {
                        HAS_DISTANCE
                    }
                })
                .collect();
            Frame {
                label: format!("diffuse {}", end.min(last + 1)),
                cells,
            }
        })
        .collect()
}

/// The diffusion step of every cell with a GD (`usize::MAX` for the others): the ring
/// in literal mode, the rank of its distinct GD value in exact mode.
fn diffusion_steps(result: &Plan, options: &PlanOptions, levels: &Levels) -> Vec<usize> {
    let lattice = &result.lattice;
    let field = &result.field;
    let width = lattice.width();
    let mut steps = vec![usize::MAX; field.values().len()];
    if options.diffusion == Diffusion::Literal {
        let Some(goal) = lattice.goal() else {
            return steps;
        };
        let mut queue = VecDeque::from([goal]);
        steps[goal.1 * width + goal.0] = 0;
        while let Some(point) = queue.pop_front() {
            let ring = steps[point.1 * width + point.0];
            for dir in Direction::RING {
                if let Some(next) = lattice.step(point, dir, options.corner_cutting) {
                    let cell = next.1 * width + next.0;
                    if steps[cell] == usize::MAX && field.values()[cell].is_finite() {
                        steps[cell] = ring + 1;
                        queue.push_back(next);
                    }
                }
            }
        }
        return steps;
    }
    let mut order: Vec<usize> = (0..steps.len())
        .filter(|&cell| field.values()[cell].is_finite())
        .collect();
    order.sort_by(|&a, &b| field.values()[a].total_cmp(&field.values()[b]));
    let mut rank = 0;
    let mut previous = None;
    for cell in order {
        let level = levels.level(field.values()[cell]);
        if previous.is_some_and(|previous| !levels.same(level, previous)) {
            rank += 1;
        }
        previous = Some(level);
        steps[cell] = rank;
    }
    steps
}

/// The route growing from the start, then the final lattice with the whole route.
fn route_frames(result: &Plan, limit: usize) -> Vec<Frame> {
    let Some(route) = &result.route else {
        return vec![frame("no route".into(), &result.lattice)];
    };
    let width = result.lattice.width();
    let base = result.lattice.codes();
    let count = route.cells.len();
    let per_frame = count.div_ceil(limit.max(1)).max(1);
    let mut frames = Vec::new();
    let mut cells = base.clone();
    for (index, &(x, y)) in route.cells.iter().enumerate() {
        let cell = y * width + x;
        if base[cell] != 5 && base[cell] != 6 {
            cells[cell] = ROUTE_CELL;
        }
        if (index + 1) % per_frame == 0 || index + 1 == count {
            frames.push(Frame {
                label: format!("route {}", index),
                cells: cells.clone(),
            });
        }
    }
    frames
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_follow_the_phases_in_order() {
        let (width, height) = (16, 12);
        let mut cells = vec![0u8; width * height];
        for x in 4..10 {
            cells[8 * width + x] = 2;
        }
        for y in 4..8 {
            cells[y * width + 4] = 2;
            cells[y * width + 9] = 2;
        }
        let options = PlanOptions {
            inflate: 1,
            ..PlanOptions::default()
        };
        let grid = Grid::new(width, height, &cells).unwrap();
        let (result, frames) = trace_plan(&grid, ((1, 1), (14, 10)), &options, 100).unwrap();
        assert!(result.route.is_some());
        assert_eq!(frames[0].label, "map");
        assert_eq!(frames[1].label, "enlarge 1");
        assert!(frames.iter().any(|frame| frame.label.starts_with("shade")));
        assert!(frames
            .iter()
            .any(|frame| frame.cells.contains(&DIAGONAL_UPDATE)));
        assert!(frames
            .iter()
            .any(|frame| frame.cells.contains(&LATERAL_UPDATE)));
        let last = frames.last().unwrap();
        let route_cells = last
            .cells
            .iter()
            .filter(|&&code| code == ROUTE_CELL)
            .count();
        assert_eq!(route_cells, result.route.unwrap().cells.len() - 2);
        assert!(frames.len() <= 100);
        assert!(frames
            .iter()
            .all(|frame| frame.cells.len() == width * height));
    }

    #[test]
    fn thin_keeps_the_last_frame() {
        let frames: Vec<Frame> = (0..10)
            .map(|index| Frame {
                label: index.to_string(),
                cells: vec![],
            })
            .collect();
        let kept = thin(frames, 3);
        assert_eq!(kept.len(), 3);
        assert_eq!(kept.last().unwrap().label, "9");
    }
}
