//! D* Lite (Koenig and Likhachev, 2002) on the model's lattice: the incremental search
//! a robot on a changing map would reach for, as the baseline of the dynamic planner.
//! It searches the lattice of the variant after phases 1 and 2 (with the start and the
//! goal written in before them, docs/model.md §1), with the same costs and corner rule,
//! from the goal towards the robot, and repairs its search when cells change or the
//! robot moves. Its routes are optimal: their costs equal the CA field's GD(start).

mod search;
#[cfg(test)]
mod tests;

use crate::costs::Costs;
use crate::dynamic::lattice::DynamicLattice;
use crate::dynamic::window::Pins;
use crate::dynamic::{
    check_goal_stays_free, checked_changes, differences, free_cell, shielded, RouteResult,
};
use crate::error::{Endpoint, Error};
use crate::grid::Grid;
use crate::lattice::{Lattice, Point};
use crate::metrics::measure;
use crate::options::PlanOptions;
use crate::route::Route;
use search::Search;
use std::time::Instant;

/// What the last route of D* Lite took.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SearchStats {
    /// Cells the search expanded (those of the search on the lattice of phase 1
    /// included, when the shading was dropped).
    pub expanded: usize,
    /// Seconds of the lattice repair and of the search.
    pub seconds: (f64, f64),
}

/// D* Lite towards one goal on a map that changes.
pub struct DStarLite {
    options: PlanOptions,
    costs: Costs,
    cell_size: f64,
    goal: Point,
    lattice: DynamicLattice,
    search: Option<Search>,
    /// Changed cells not yet given to the search.
    pending: Vec<usize>,
    last: SearchStats,
}

impl DStarLite {
    /// D* Lite on `grid` towards `goal` with the lattice, costs and corner rule of
    /// `options` (its diffusion mode does not apply). The search starts at the first
    /// route.
    ///
    /// # Errors
    /// [`Error::Parameter`] for a bad option; those of [`Grid::check_endpoint`] for the
    /// goal.
    pub fn new(grid: &Grid<'_>, goal: Point, options: &PlanOptions) -> Result<DStarLite, Error> {
        let lattice = DynamicLattice::towards(grid, goal, options)?;
        // The kernels stop early when the call is cancelled: nothing partial is kept.
        crate::cancel::check()?;
        Ok(DStarLite {
            options: *options,
            costs: options.costs()?,
            cell_size: grid.cell_size(),
            goal,
            lattice,
            search: None,
            pending: Vec::new(),
            last: SearchStats::default(),
        })
    }

    /// The goal.
    pub fn goal(&self) -> Point {
        self.goal
    }

    /// The current map, row-major.
    pub fn cells(&self) -> &[u8] {
        self.lattice.grid()
    }

    /// The lattice searched: phases 1 and 2 with the goal and the last start.
    pub fn lattice(&self) -> &Lattice {
        self.lattice.lattice()
    }

    /// Whether the first search ran (the next routes repair it).
    pub fn searched(&self) -> bool {
        self.search.is_some()
    }

    /// What the last route took.
    pub fn last_search(&self) -> SearchStats {
        self.last
    }

    /// Columns and rows.
    pub fn shape(&self) -> (usize, usize) {
        self.lattice.shape()
    }

    /// The codes of that lattice (docs/model.md §1), row-major.
    pub fn codes(&self) -> &[u8] {
        self.lattice.codes()
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.lattice.bytes() + self.search.as_ref().map_or(0, Search::bytes)
    }

    /// Sets the map cells `cells` to `value`.
    ///
    /// # Errors
    /// Those of [`crate::dynamic::Planner::set_cells`]; D* Lite is unchanged then.
    pub fn set_cells(&mut self, cells: &[Point], value: u8) -> Result<(), Error> {
        let (width, height) = self.lattice.shape();
        let changes = checked_changes(cells, value, (width, height))?;
        self.change(&changes)
    }

    /// Replaces the map by `cells`, the same shape.
    ///
    /// # Errors
    /// Those of [`crate::dynamic::Planner::update`]; D* Lite is unchanged then.
    pub fn update(&mut self, cells: &[u8]) -> Result<(), Error> {
        let changes = differences(self.lattice.grid(), self.lattice.shape(), cells)?;
        self.change(&changes)
    }

    fn change(&mut self, changes: &[(usize, u8)]) -> Result<(), Error> {
        let (width, _) = self.lattice.shape();
        check_goal_stays_free(changes, self.goal, width)?;
        let mut pins = Pins::of(self.lattice.lattice());
        // A robot's cell turned blocked is no longer pinned; the next route says so.
        if let Some((x, y)) = pins.start {
            let index = y * width + x;
            if let Some(&(_, value)) = changes.iter().rev().find(|&&(cell, _)| cell == index) {
                if value != 0 {
                    pins.start = None;
                }
            }
        }
        let repair = shielded(|| self.lattice.apply(changes, pins));
        self.pending
            .extend(repair.blocked.iter().chain(&repair.opened));
        Ok(())
    }

    /// The route from `start` (the robot's cell, a free map cell).
    ///
    /// # Errors
    /// Those of [`Grid::check_endpoint`] for the start.
    pub fn route(&mut self, start: Point) -> Result<RouteResult, Error> {
        let clock = Instant::now();
        free_cell(
            self.lattice.grid(),
            self.lattice.shape(),
            Endpoint::Start,
            start,
        )?;
        let pins = Pins {
            start: Some(start),
            goal: Some(self.goal),
        };
        let repair = shielded(|| self.lattice.apply(&[], pins));
        self.pending
            .extend(repair.blocked.iter().chain(&repair.opened));
        let repaired = clock.elapsed().as_secs_f64();
        let clock = Instant::now();
        let traversable = self.lattice.traversable();
        let shape = self.lattice.shape();
        let search = match &mut self.search {
            Some(search) => {
                search.move_start(start);
                search.changed(traversable, &self.pending);
                search
            }
            None => self.search.insert(Search::new(
                shape,
                (self.costs, self.options.corner_cutting),
                start,
                self.goal,
            )),
        };
        self.pending.clear();
        // A cancelled search stops between expansions, where its state stays valid: the
        // next route goes on from there.
        search.compute(traversable)?;
        let mut expanded = search.expanded;
        let mut cells = search.route(traversable);
        let mut shading_dropped = false;
        let shaded = self.lattice.counts()[1].1;
        if cells.is_none() && shaded > 0 {
            // As the CA planner does: on the lattice of phase 1, when it reaches the goal.
            let enlarged = self.lattice.enlarged().traversable();
            let mut fallback = Search::new(
                shape,
                (self.costs, self.options.corner_cutting),
                start,
                self.goal,
            );
            fallback.compute(&enlarged)?;
            expanded += fallback.expanded;
            cells = fallback.route(&enlarged);
            shading_dropped = cells.is_some();
        }
        let route = cells.map(|cells| Route { cells });
        let metrics = route
            .as_ref()
            .map(|route| measure(route, self.costs, self.cell_size));
        self.last = SearchStats {
            expanded,
            seconds: (repaired, clock.elapsed().as_secs_f64()),
        };
        Ok(RouteResult {
            route,
            metrics,
            shading_dropped,
        })
    }
}
