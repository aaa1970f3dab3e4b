//! Integration tests of caplan: a per-cell reference of the model written from its
//! specification, properties that the bitboard kernels equal it on random lattices,
//! an independent Dijkstra oracle, and the specification's worked examples.

mod fuzz;
mod oracle;
mod properties;
mod reference;
mod scales;
mod spec_examples;
mod support;
mod walls;
