//! The options of a plan, checked in one place: the variant, the enlargement steps,
//! the move costs (the variant's unless overridden), the corner rule and the diffusion
//! mode (docs/model.md §4, §6).

use crate::direction::Direction;
use crate::error::Error;
use crate::lattice::Point;
use crate::variant::Variant;
use std::ops::{Add, Mul, Sub};

/// The costs K_L of a lateral and K_D of a diagonal move: positive and finite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Costs {
    lateral: f64,
    diagonal: f64,
}

impl Costs {
    /// Costs from K_L and K_D.
    ///
    /// # Errors
    /// [`Error::Parameter`] when a cost is not positive and finite.
    ///
    /// ```
    /// use caplan::Costs;
    /// assert_eq!(Costs::new(1.0, 1.5).unwrap().diagonal(), 1.5);
    /// assert!(Costs::new(1.0, 0.0).is_err());
    /// ```
    pub fn new(lateral: f64, diagonal: f64) -> Result<Costs, Error> {
        for (name, cost) in [("kl", lateral), ("kd", diagonal)] {
            if !(cost.is_finite() && cost > 0.0) {
                return Err(Error::Parameter(format!(
                    "{name} must be a positive finite cost, not {cost}"
                )));
            }
        }
        Ok(Costs { lateral, diagonal })
    }

    /// Costs known to be valid (the variant table's).
    pub(crate) const fn fixed(lateral: f64, diagonal: f64) -> Costs {
        Costs { lateral, diagonal }
    }

    /// K_L.
    pub fn lateral(self) -> f64 {
        self.lateral
    }

    /// K_D.
    pub fn diagonal(self) -> f64 {
        self.diagonal
    }

    /// The cost of one move in `dir`.
    #[inline]
    pub fn of(self, dir: Direction) -> f64 {
        if dir.is_diagonal() {
            self.diagonal
        } else {
            self.lateral
        }
    }

    /// A lower bound of the cost of any path `dx` columns and `dy` rows long, exact on
    /// a free lattice: [`estimate`] with these costs.
    pub fn estimate(self, dx: usize, dy: usize) -> f64 {
        estimate(dx, dy, self.lateral, self.diagonal)
    }
}

impl Default for Costs {
    /// The paper's costs, 1 / 1.5.
    fn default() -> Self {
        Costs::fixed(1.0, 1.5)
    }
}

/// The cheapest cost of going `dx` columns and `dy` rows with lateral moves of cost
/// `lateral` and diagonal ones of cost `diagonal`, obstacles ignored (or a lower bound
/// of it): a heuristic that never overestimates and changes by no more than one move's
/// cost per move (consistent), for any positive costs.
///
/// - `diagonal ≥ lateral`: the octile distance, with a diagonal move costing no more
///   than two lateral ones (`min(diagonal, 2 · lateral)`).
/// - `diagonal < lateral`: every move changes `max(dx, dy)` by at most one, and no move
///   is cheaper than a diagonal one: `diagonal · max(dx, dy)`.
///
/// The wave computes it in integer ticks, A* in costs.
pub(crate) fn estimate<T>(dx: usize, dy: usize, lateral: T, diagonal: T) -> T
where
    T: Copy + PartialOrd + From<u32> + Add<Output = T> + Sub<Output = T> + Mul<Output = T>,
{
    let count = |value: usize| T::from(u32::try_from(value).unwrap_or(u32::MAX));
    let (low, high) = (count(dx.min(dy)), count(dx.max(dy)));
    if diagonal < lateral {
        return diagonal * high;
    }
    let two_laterals = lateral + lateral;
    let diagonal = if two_laterals < diagonal {
        two_laterals
    } else {
        diagonal
    };
    lateral * (high - low) + diagonal * low
}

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
    fn the_estimate_never_overestimates_a_free_path() {
        // (lateral, diagonal) pairs below, at and above each case's edges.
        for (lateral, diagonal) in [(1.0, 1.5), (1.0, 0.5), (1.0, 3.0), (2.0, 2.0), (1.0, 1.0)] {
            for (dx, dy) in [(0, 0), (3, 1), (2, 0), (5, 5), (0, 7)] {
                let got = estimate(dx, dy, lateral, diagonal);
                // The cheapest of: diagonals then laterals, or only laterals, or zigzags.
                let (low, high) = (dx.min(dy) as f64, dx.max(dy) as f64);
                let straight = lateral * (high - low) + diagonal * low;
                let laterals = lateral * (dx + dy) as f64;
                let zigzag = diagonal * high + if (dx + dy) % 2 == 1 { lateral } else { 0.0 };
                let cheapest = straight.min(laterals).min(zigzag);
                assert!(got <= cheapest + 1e-12, "{lateral}/{diagonal} ({dx}, {dy})");
            }
        }
        assert_eq!(estimate(3, 1, 1.0, 0.5), 1.5);
        assert_eq!(estimate(3, 1, 2u64, 3u64), 7);
    }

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
