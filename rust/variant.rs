//! The variants of the model (docs/model.md §6), defined once in [`TABLE`], and the
//! one pipeline of phases 1 and 2 that each variant runs: [`Variant::preprocess`].

use crate::costs::Costs;
use crate::error::Error;
use crate::lattice::Lattice;
use crate::rules::{enlarge_observed, shade_concave_observed, EnlargeStats, ShadeStats};
use std::time::Instant;

/// The variants of the model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Variant {
    /// The earlier model: walls and obstacles one state, unit costs, no shading.
    Pathp,
    /// Walls and obstacles distinct, diagonal costs 1 / 1.5.
    PathpD,
    /// PATHP+D plus concave-region shading.
    PathpDS,
}

/// What defines a variant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Definition {
    /// The canonical name.
    pub name: &'static str,
    /// Names accepted besides it (matched without regard to case).
    pub aliases: &'static [&'static str],
    /// K_L and K_D.
    pub costs: Costs,
    /// Walls and obstacles one state (walls enlarged as obstacles, the outside too).
    pub merges_walls: bool,
    /// Whether ECR runs (phase 2).
    pub shades: bool,
}

/// Every variant's definition, in the order of [`Variant::ALL`]: the only place that
/// says what a variant is.
const TABLE: [Definition; 3] = [
    Definition {
        name: "PATHP",
        aliases: &["pathp"],
        costs: Costs::fixed(1.0, 1.0),
        merges_walls: true,
        shades: false,
    },
    Definition {
        name: "PATHP+D",
        aliases: &["d", "pathp+d"],
        costs: Costs::fixed(1.0, 1.5),
        merges_walls: false,
        shades: false,
    },
    Definition {
        name: "PATHP+D+S",
        aliases: &["ds", "pathp+d+s"],
        costs: Costs::fixed(1.0, 1.5),
        merges_walls: false,
        shades: true,
    },
];

/// A step of phases 1 and 2, as [`Variant::preprocess_observed`] shows it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// The map lattice (walls merged into obstacles for the variants that merge them).
    Map,
    /// After enlargement step `n` (1, 2, …) that changed a cell.
    Enlarge(usize),
    /// Phase 1 is over; phase 2 follows.
    Enlarged,
    /// After ECR step `n` (1, 2, …) that shaded a cell.
    Shade(usize),
}

/// What phases 1 and 2 did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Preprocessing {
    /// Phase 1.
    pub enlarge: EnlargeStats,
    /// Phase 2 (all zero for variants that do not shade).
    pub shade: ShadeStats,
    /// Seconds of phase 1 and of phase 2.
    pub seconds: [f64; 2],
}

impl Variant {
    /// Every variant, in the order of the paper.
    pub const ALL: [Variant; 3] = [Variant::Pathp, Variant::PathpD, Variant::PathpDS];

    /// Its definition.
    pub fn definition(self) -> &'static Definition {
        &TABLE[self as usize]
    }

    /// The canonical name.
    pub fn name(self) -> &'static str {
        self.definition().name
    }

    /// The aliases accepted besides the name (matched without regard to case).
    pub fn aliases(self) -> &'static [&'static str] {
        self.definition().aliases
    }

    /// K_L and K_D of the variant.
    pub fn costs(self) -> Costs {
        self.definition().costs
    }

    /// Whether the variant runs ECR.
    pub fn shades(self) -> bool {
        self.definition().shades
    }

    /// Whether walls and obstacles are one state.
    pub fn merges_walls(self) -> bool {
        self.definition().merges_walls
    }

    /// The variant with a name or alias, case-insensitive.
    ///
    /// # Errors
    /// [`Error::UnknownVariant`] naming the valid variants.
    ///
    /// ```
    /// use caplan::Variant;
    /// assert_eq!(Variant::from_name("ds"), Ok(Variant::PathpDS));
    /// ```
    pub fn from_name(name: &str) -> Result<Variant, Error> {
        let wanted = name.trim().to_ascii_lowercase();
        Variant::ALL
            .into_iter()
            .find(|variant| {
                variant.name().to_ascii_lowercase() == wanted
                    || variant.aliases().contains(&wanted.as_str())
            })
            .ok_or_else(|| Error::UnknownVariant {
                name: name.to_string(),
                valid: Variant::ALL.map(Variant::name).join(", "),
            })
    }

    /// Phases 1 and 2 of the variant on `lattice`: walls merged into obstacles if the
    /// variant merges them, `inflate` enlargement steps, and ECR if it shades.
    pub fn preprocess(self, lattice: &mut Lattice, inflate: usize) -> Preprocessing {
        self.preprocess_observed(lattice, inflate, |_, _| {})
    }

    /// [`Variant::preprocess`], calling `observe` with the lattice at each [`Stage`]:
    /// the only place the phases are chained, so plans, batches and animations run the
    /// same steps.
    pub fn preprocess_observed(
        self,
        lattice: &mut Lattice,
        inflate: usize,
        mut observe: impl FnMut(Stage, &Lattice),
    ) -> Preprocessing {
        let mut done = Preprocessing::default();
        let clock = Instant::now();
        if self.merges_walls() {
            lattice.merge_walls_into_obstacles();
        }
        observe(Stage::Map, lattice);
        let mut step = 0;
        done.enlarge = enlarge_observed(lattice, inflate, |lattice| {
            step += 1;
            observe(Stage::Enlarge(step), lattice);
        });
        observe(Stage::Enlarged, lattice);
        done.seconds[0] = clock.elapsed().as_secs_f64();
        if self.shades() {
            let clock = Instant::now();
            let mut step = 0;
            done.shade = shade_concave_observed(lattice, |lattice| {
                step += 1;
                observe(Stage::Shade(step), lattice);
            });
            done.seconds[1] = clock.elapsed().as_secs_f64();
        }
        done
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variants_resolve_names_and_aliases() {
        for variant in Variant::ALL {
            assert_eq!(Variant::from_name(variant.name()), Ok(variant));
            for alias in variant.aliases() {
                assert_eq!(Variant::from_name(alias), Ok(variant));
            }
        }
        let error = Variant::from_name("fast").unwrap_err().to_string();
        assert!(error.contains("PATHP, PATHP+D, PATHP+D+S"), "{error}");
    }

    #[test]
    fn the_table_follows_the_enum() {
        for (index, variant) in Variant::ALL.into_iter().enumerate() {
            assert_eq!(variant as usize, index);
        }
    }

    #[test]
    fn stages_come_in_order() {
        let mut lattice = Lattice::from_ascii("......\n.#..#.\n.####.\n......").unwrap();
        let mut stages = Vec::new();
        Variant::PathpDS.preprocess_observed(&mut lattice, 1, |stage, _| stages.push(stage));
        assert_eq!(
            stages[..3],
            [Stage::Map, Stage::Enlarge(1), Stage::Enlarged]
        );
        assert!(stages[3..]
            .iter()
            .all(|stage| matches!(stage, Stage::Shade(_))));
    }
}
