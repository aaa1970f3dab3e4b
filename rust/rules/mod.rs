//! The lattice rules that change cell states: enlargement (OE/WE) and shading (ECR).

pub mod enlarge;
pub mod shade;

pub use enlarge::{enlarge, enlarge_observed, EnlargeStats};
pub use shade::{shade_concave, shade_concave_observed, ShadeStats};
