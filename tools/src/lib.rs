//! Fixtures and tools that the tests, the benchmarks and `cargo xtask` run, as modules and
//! thin binaries (not examples):
//!
//! - [`soak`]: the long closed-loop run of `AerostatFTC` in-process under the seeded soak
//!   schedule (`cargo xtask soak`; `tests/soak.rs` runs 400 s of it);
//! - `src/bin/plant_trajectory.rs`: the plant crate's own trajectory for an input table, the
//!   reference the fmpy harness compares `Aerostat.fmu` against;
//! - `src/bin/valgrind_scenario.rs`: the paper scenario through the three built FMUs, loaded by
//!   the Rust `fmi` importer, for valgrind (`cargo xtask valgrind`).

pub mod ftc;
pub mod soak;
