//! The options of a plan, checked in one place: the variant, the enlargement steps,
//! the move costs (the variant's unless overridden), the corner rule and the diffusion
//! mode (docs/model.md §4, §6).

pub use crate::costs::Costs;
use crate::direction::Direction;
use crate::error::Error;
use crate::lattice::Point;
use crate::variant::Variant;

/// How the goal distance is spread (docs/model.md §4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Diffusion {
    /// The exact goal distance of every reachable cell.
    #[default]
    Exact,
    /// Exact, but only what the route needs: the diffusion stops once the start has its
    /// goal distance (and first tries A*-like bounds around the start). The route and
    /// metrics are those of [`Diffusion::Exact`]; the field holds the exact goal
    /// distance of the cells it reached and infinity or more elsewhere.
    StopAtStart,
    /// The paper's wording: one CA step per ring, values taken once and kept, until the
    /// start has a value.
    Literal,
}

impl Diffusion {
    /// Every mode.
    pub const ALL: [Diffusion; 3] = [Diffusion::Exact, Diffusion::StopAtStart, Diffusion::Literal];

    /// `exact`, `stop-at-start` or `literal`.
    pub fn name(self) -> &'static str {
        match self {
            Diffusion::Exact => "exact",
            Diffusion::StopAtStart => "stop-at-start",
            Diffusion::Literal => "literal",
        }
    }

    /// The mode called `name`.
    ///
    /// # Errors
    /// [`Error::Parameter`] naming the valid modes.
    pub fn from_name(name: &str) -> Result<Diffusion, Error> {
        Diffusion::ALL
            .into_iter()
            .find(|mode| mode.name() == name.trim().to_ascii_lowercase())
            .ok_or_else(|| {
                Error::Parameter(format!(
                    "unknown diffusion {name:?}; valid modes: {}",
                    Diffusion::ALL.map(Diffusion::name).join(", ")
                ))
            })
    }
}

/// The options of one plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanOptions {
    /// The variant (docs/model.md §6).
    pub variant: Variant,
    /// Enlargement time steps (phase 1).
    pub inflate: usize,
    /// K_L, or `None` for the variant's.
    pub lateral_cost: Option<f64>,
    /// K_D, or `None` for the variant's.
    pub diagonal_cost: Option<f64>,
    /// Whether a diagonal move may pass between two blocked orthogonal cells.
    pub corner_cutting: bool,
    /// How the goal distance is spread.
    pub diffusion: Diffusion,
}

impl Default for PlanOptions {
    /// PATHP+D+S, one enlargement step, the variant's costs, corners cut, exact.
    fn default() -> Self {
        PlanOptions::of(Variant::PathpDS)
    }
}

impl PlanOptions {
    /// The default options with `variant`.
    pub fn of(variant: Variant) -> PlanOptions {
        PlanOptions {
            variant,
            inflate: 1,
            lateral_cost: None,
            diagonal_cost: None,
            corner_cutting: true,
            diffusion: Diffusion::Exact,
        }
    }

    /// The costs planned with: the overrides, else the variant's.
    ///
    /// # Errors
    /// [`Error::Parameter`] when an override is not positive and finite.
    pub fn costs(&self) -> Result<Costs, Error> {
        let own = self.variant.costs();
        Costs::new(
            self.lateral_cost.unwrap_or(own.lateral()),
            self.diagonal_cost.unwrap_or(own.diagonal()),
        )
    }

    /// The options of the diffusion towards a route from `start`.
    ///
    /// # Errors
    /// Those of [`PlanOptions::costs`].
    pub fn diffusion_options(&self, start: Option<Point>) -> Result<DiffusionOptions, Error> {
        Ok(DiffusionOptions {
            costs: self.costs()?,
            corner_cutting: self.corner_cutting,
            literal: self.diffusion == Diffusion::Literal,
            stop_at: start.filter(|_| self.diffusion == Diffusion::StopAtStart),
        })
    }
}

/// What the diffusion kernels need.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiffusionOptions {
    /// K_L and K_D.
    pub costs: Costs,
    /// Whether a diagonal move may pass between two blocked orthogonal cells.
    pub corner_cutting: bool,
    /// The paper's literal ring-by-ring rule instead of the exact fixed point; it always
    /// stops once the lattice's start has a value.
    pub literal: bool,
    /// Exact mode: stop once this cell has its GD (the route needs no more).
    pub stop_at: Option<Point>,
}

impl Default for DiffusionOptions {
    /// Exact, costs 1 / 1.5, corners cut.
    fn default() -> Self {
        DiffusionOptions::exact(Costs::default())
    }
}

impl DiffusionOptions {
    /// Exact options with `costs`, corners cut.
    pub fn exact(costs: Costs) -> DiffusionOptions {
        DiffusionOptions {
            costs,
            corner_cutting: true,
            literal: false,
            stop_at: None,
        }
    }

    /// The cost of one move in `dir`.
    #[inline]
    pub fn cost(&self, dir: Direction) -> f64 {
        self.costs.of(dir)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn none_costs_mean_the_variants_and_overrides_are_checked() {
        let options = PlanOptions::of(Variant::Pathp);
        assert_eq!(options.costs(), Ok(Costs::fixed(1.0, 1.0)));
        let bad = PlanOptions {
            diagonal_cost: Some(f64::NAN),
            ..options
        };
        assert!(matches!(bad.costs(), Err(Error::Parameter(_))));
    }

    #[test]
    fn diffusion_modes_by_name() {
        for mode in Diffusion::ALL {
            assert_eq!(Diffusion::from_name(mode.name()), Ok(mode));
        }
        assert!(Diffusion::from_name("fast").is_err());
    }
}
