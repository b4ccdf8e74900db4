//! The FMI 3.0 `AerostatController` FMU's shared library (`binaries/<platform>/AerostatController.so`).
// The C functions export_fmu! generates carry no doc comments.
#![allow(missing_docs)]
// ... and are marked `#[cfg_attr(coverage_nightly, ...)]`, a cfg this workspace does not declare.
#![allow(unexpected_cfgs)]

fmi3::export!(fmi3::AerostatController);
