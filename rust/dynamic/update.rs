//! What the last change and the last plan of a [`super::Planner`] did, phase by phase.

/// What changed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Change {
    /// The planner was made: every phase ran on the whole map.
    #[default]
    New,
    /// Map cells were set to one value.
    SetCells,
    /// A whole new map was given; only its differences were applied.
    Grid,
    /// The goal moved.
    Goal,
}

impl Change {
    /// `new`, `set_cells`, `update` or `goal`: the call that made it.
    pub fn name(self) -> &'static str {
        match self {
            Change::New => "new",
            Change::SetCells => "set_cells",
            Change::Grid => "update",
            Change::Goal => "goal",
        }
    }
}

/// How a phase was brought up to date.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Method {
    /// Nothing it depends on changed.
    #[default]
    Unchanged,
    /// Recomputed around the changes only.
    Local,
    /// Recomputed on the whole lattice.
    Whole,
    /// Left for the next plan: the field depends on the start (literal and
    /// stop-at-start diffusions) or its costs have no wave clock (docs/model.md §4).
    Deferred,
}

impl Method {
    /// `unchanged`, `local`, `whole` or `deferred`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Unchanged => "unchanged",
            Method::Local => "local",
            Method::Whole => "whole",
            Method::Deferred => "deferred",
        }
    }
}

/// What one phase did for a change.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PhaseUpdate {
    /// How.
    pub method: Method,
    /// Cells recomputed (phases 1 and 2: the windows' cells; phase 3: the cells whose
    /// goal distance was raised or lowered).
    pub cells: usize,
    /// Seconds.
    pub seconds: f64,
}

/// Where the field of a plan came from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PlanSource {
    /// No plan yet.
    #[default]
    None,
    /// The field kept up to date with the changes.
    Kept,
    /// Diffused for this plan on the kept lattice.
    Diffused,
}

impl PlanSource {
    /// `none`, `kept` or `diffused`.
    pub fn name(self) -> &'static str {
        match self {
            PlanSource::None => "none",
            PlanSource::Kept => "kept",
            PlanSource::Diffused => "diffused",
        }
    }
}

/// How the last plan was made.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlanUpdate {
    /// Where its field came from.
    pub source: PlanSource,
    /// Why, when the field was not the kept one as it was (the start pinned, the
    /// shading dropped, a diffusion that depends on the start).
    pub reason: &'static str,
    /// Seconds of the plan.
    pub seconds: f64,
}

/// The last change of a planner, phase by phase, and its last plan.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Update {
    /// What changed.
    pub change: Change,
    /// Map cells whose value changed (and endpoint cells that moved).
    pub cells_changed: usize,
    /// Phase 1.
    pub enlarge: PhaseUpdate,
    /// Phase 2.
    pub shade: PhaseUpdate,
    /// Phase 3: `cells` are `raised` plus `lowered`.
    pub diffuse: PhaseUpdate,
    /// Cells whose goal distance became unknown (the raise wave).
    pub raised: usize,
    /// Cells whose goal distance fell (the lower wave), besides the raised ones.
    pub lowered: usize,
    /// Seconds of the whole change.
    pub seconds: f64,
    /// The last plan since.
    pub plan: PlanUpdate,
}
