//! FMI 2.0 co-simulation layer shared by the aerostat FMUs, and the FMUs themselves.
//!
//! One shared library serves every model of the project: `fmi2Instantiate` picks the model by
//! the GUID the master passes (each model's GUID is a hash of its interface). A model is a
//! variable table ([`description::ModelDescription`], the single source of the
//! `modelDescription.xml`) and the few hooks of [`model::Model`]; the layer
//! ([`instance::Instance`]) owns the values, the FMI state machine, the checks and logging,
//! and [`ffi`] exports the C API as thin shims. See `fmu/README.md`.

pub mod aerostat;
pub mod blob;
pub mod controller;
pub mod description;
pub mod ffi;
pub mod ftc;
mod hash;
pub mod instance;
pub mod model;

/// Every model this library serves, selected by GUID at `fmi2Instantiate`.
pub const MODELS: &[model::ModelEntry] = &[aerostat::ENTRY, controller::ENTRY, ftc::ENTRY];

/// The entry of the model whose `modelIdentifier` is `identifier`.
pub fn model(identifier: &str) -> Option<model::ModelEntry> {
    MODELS
        .iter()
        .find(|m| (m.description)().model_identifier == identifier)
        .copied()
}
