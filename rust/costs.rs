//! The costs K_L of a lateral and K_D of a diagonal move (docs/model.md §4), and the
//! estimate of a path's cost that A* and the bounded wave prune with.

use crate::direction::Direction;
use crate::error::Error;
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
}
