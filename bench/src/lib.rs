//! The project's Rust benchmarks live in `benches/` (one binary each, run by `cargo bench -p
//! bench --bench <name>`; `cargo xtask bench-fmu` and `cargo xtask bench-ftc` run the FMU and
//! closed-loop ones with the FMUs built). This library is empty: the crate exists to keep every
//! benchmark in one place, with the Python ones beside it (`bench/*.py`).
