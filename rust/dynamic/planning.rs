//! Plans and routes of a [`Planner`] from any start.
//!
//! A start is written into the lattice before phase 1 (docs/model.md §1), so it is
//! never enlarged or shaded. A start on a cell the goal-only lattice leaves free
//! changes nothing: the kept lattice and field serve as they are. A start on a cell it
//! blocks (a robot that an obstacle came close to) is pinned for the call, like a
//! change of the map: the lattice and the field are repaired around it, the plan is
//! made, and the pin is taken out again the same way.

use super::reach::connected;
use super::update::{PlanSource, PlanUpdate};
use super::window::Pins;
use super::{shielded, Field, Planner, RouteResult};
use crate::diffusion::diffuse_goal_distance;
use crate::error::{Endpoint, Error};
use crate::lattice::{Lattice, Point};
use crate::metrics::measure;
use crate::planner::{finish_plan, PhaseStats, PhaseTimings, Plan, Preprocessed};
use crate::route::extract_route;
use crate::state::CellState;
use std::time::Instant;

/// Why a plan diffused its own field.
const PER_PLAN: &str = "the literal and stop-at-start diffusions stop at the start";
const NO_CLOCK: &str = "costs without a wave clock: diffused once per change";
const PINNED: &str = "the start lies on a cell the goal-only lattice blocks: pinned for the plan";
const DROPPED: &str = "the shading cut the goal off: the field of the enlarged lattice";

impl Planner {
    /// The plan from `start` on the current map: that of [`crate::plan`] with the
    /// planner's goal and options.
    ///
    /// # Errors
    /// Those of [`crate::Grid::check_endpoint`] for the start.
    pub fn plan(&mut self, start: Point) -> Result<Plan, Error> {
        self.plan_and_codes(start, false).map(|(plan, _)| plan)
    }

    /// [`Planner::plan`], and the codes of the plan's lattice (docs/model.md §1) when
    /// `codes` is true, copied from the kept ones where the plan ran on them.
    ///
    /// # Errors
    /// Those of [`Planner::plan`].
    pub fn plan_and_codes(
        &mut self,
        start: Point,
        codes: bool,
    ) -> Result<(Plan, Option<Vec<u8>>), Error> {
        let clock = Instant::now();
        self.check_free(Endpoint::Start, start)?;
        let (planned, pinned) = self.pinned(start, |planner| {
            let (result, source, reason) = planner.plan_on_kept(start)?;
            let kept = codes.then(|| planner.codes_with(&result, start));
            Ok((result, kept, source, reason))
        })?;
        let (result, kept, source, reason) = planned;
        let reason = match (result.shading_dropped, pinned) {
            (true, _) => DROPPED,
            (false, true) => PINNED,
            (false, false) => reason,
        };
        self.record(source, reason, clock);
        Ok((result, kept))
    }

    /// The route from `start` and its metrics, as [`Planner::plan`] gives them, without
    /// copying the field and the lattice when the kept field serves.
    ///
    /// # Errors
    /// Those of [`Planner::plan`].
    pub fn route(&mut self, start: Point) -> Result<RouteResult, Error> {
        let clock = Instant::now();
        self.check_free(Endpoint::Start, start)?;
        let (routed, pinned) = self.pinned(start, |planner| planner.route_on_kept(start))?;
        let (found, source, reason) = routed;
        let reason = match (found.shading_dropped, pinned) {
            (true, _) => DROPPED,
            (false, true) => PINNED,
            (false, false) => reason,
        };
        self.record(source, reason, clock);
        Ok(found)
    }

    fn record(&mut self, source: PlanSource, reason: &'static str, clock: Instant) {
        self.last_update.plan = PlanUpdate {
            source,
            reason,
            seconds: clock.elapsed().as_secs_f64(),
        };
    }

    /// `run` on the lattice with `start` pinned when the goal-only lattice blocks its
    /// cell, and whether it was.
    fn pinned<R>(
        &mut self,
        start: Point,
        run: impl FnOnce(&mut Planner) -> Result<R, Error>,
    ) -> Result<(R, bool), Error> {
        if self.lattice.traversable().get(start.0, start.1) {
            return Ok((run(self)?, false));
        }
        let last = self.last_update;
        self.pin(Some(start))?;
        let result = run(self);
        self.pin(None)?;
        // The pins are the plan's, not changes of the map.
        self.last_update = last;
        Ok((result?, true))
    }

    /// Pins `start` (or no start) with the goal, repairing the lattice and the field.
    fn pin(&mut self, start: Option<Point>) -> Result<(), Error> {
        let pins = Pins {
            start,
            goal: Some(self.goal),
        };
        shielded(|| {
            let repair = self.lattice.apply(&[], pins);
            let mut update = self.last_update;
            self.repair_field(&repair, &mut update)
        })
    }

    /// The codes of `result`'s lattice, made on the lattice as kept now.
    fn codes_with(&self, result: &Plan, start: Point) -> Vec<u8> {
        if result.shading_dropped {
            return result.lattice.codes();
        }
        let mut codes = self.lattice.codes().to_vec();
        // The goal's code wins where the two coincide, as in `Lattice::codes`.
        if start != self.goal {
            codes[start.1 * self.shape().0 + start.0] = CellState::Start.code();
        }
        codes
    }

    /// The plan from `start`, a cell the kept lattice leaves free.
    fn plan_on_kept(&mut self, start: Point) -> Result<(Plan, PlanSource, &'static str), Error> {
        let diffusion = self.options.diffusion_options(Some(start))?;
        let (source, reason, field) = match &mut self.field {
            Field::Ticks(ticks) => (PlanSource::Kept, "", Some(ticks.field().clone())),
            Field::Cached(cached) => {
                let (source, reason) = match cached {
                    Some(_) => (PlanSource::Kept, ""),
                    None => (PlanSource::Diffused, NO_CLOCK),
                };
                let options = self.options.diffusion_options(None)?;
                let field = match cached {
                    Some(field) => field.clone(),
                    None => {
                        let field = diffuse_goal_distance(self.lattice.lattice(), &options)?;
                        cached.insert(field).clone()
                    }
                };
                (source, reason, Some(field))
            }
            Field::PerPlan => (PlanSource::Diffused, PER_PLAN, None),
        };
        let with_start = |lattice: &Lattice| {
            let mut lattice = lattice.clone();
            lattice.set_start(start);
            lattice
        };
        let [(enlarge_steps, enlarged_cells), (shade_steps, shaded_cells)] = self.lattice.counts();
        let preprocessed = Preprocessed {
            variant: self.options.variant,
            lattice: with_start(self.lattice.lattice()),
            stats: PhaseStats {
                enlarge_steps,
                enlarged_cells,
                shade_steps,
                shaded_cells,
                ..PhaseStats::default()
            },
            timings: PhaseTimings::default(),
        };
        let kept = &*self;
        // Dropping the shading needs the field of the enlarged lattice; a start that
        // cannot reach the goal there keeps the plan without a route all the same.
        let unshaded = || kept.enlarged_reaching(start);
        let ends = (start, self.cell_size);
        let result = finish_plan(preprocessed, unshaded, field, &diffusion, ends)?;
        Ok((result, source, reason))
    }

    /// The lattice of phase 1 with `start`, for dropping the shading: `None` when the
    /// variant does not shade or when the start cannot reach the goal on it.
    fn enlarged_reaching(&self, start: Point) -> Option<Lattice> {
        if !self.options.variant.shades() {
            return None;
        }
        let mut enlarged = self.lattice.enlarged();
        enlarged.set_start(start);
        let width = enlarged.width();
        let cell = |(x, y): Point| y * width + x;
        let traversable = enlarged.traversable();
        let corner_cutting = self.options.corner_cutting;
        connected(&traversable, corner_cutting, cell(start), cell(self.goal)).then_some(enlarged)
    }

    /// The route from `start`, a cell the kept lattice leaves free: read off the kept
    /// field when it serves, else that of the whole plan.
    fn route_on_kept(
        &mut self,
        start: Point,
    ) -> Result<(RouteResult, PlanSource, &'static str), Error> {
        let shaded_cells = self.lattice.counts()[1].1;
        if let Field::Ticks(ticks) = &self.field {
            // Without a GD at the start and with shading, the shading may be dropped:
            // only if the start reaches the goal without it.
            let kept = ticks.reaches(start) || shaded_cells == 0;
            if !kept && self.enlarged_reaching(start).is_none() {
                let none = RouteResult {
                    route: None,
                    metrics: None,
                    shading_dropped: false,
                };
                return Ok((none, PlanSource::Kept, ""));
            }
            if kept {
                let diffusion = self.options.diffusion_options(Some(start))?;
                let route = self.lattice.with_start(start, |lattice| {
                    extract_route(lattice, ticks.field(), &diffusion)
                });
                let metrics = route
                    .as_ref()
                    .map(|route| measure(route, self.costs, self.cell_size));
                let found = RouteResult {
                    route,
                    metrics,
                    shading_dropped: false,
                };
                return Ok((found, PlanSource::Kept, ""));
            }
        }
        let (result, source, reason) = self.plan_on_kept(start)?;
        let found = RouteResult {
            route: result.route,
            metrics: result.metrics,
            shading_dropped: result.shading_dropped,
        };
        Ok((found, source, reason))
    }
}
