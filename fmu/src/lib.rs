//! The aerostat FMUs: `Aerostat` (plant, propellers, fault injection), `AerostatController`
//! (observer, PID, compensation, allocation) and `AerostatFTC` (the closed loop), served by one
//! shared library through the FMI 2.0 layer of the `fmi2-export` crate.
//!
//! A model is its variable table, declared from the blocks of [`plant_io`] and [`control_io`]
//! (each group of variables declared once; a model *lists* the blocks it is made of), and the
//! hooks of [`fmi2_export::Model`] over the `plant` and `control` crates. `fmi2Instantiate`
//! picks the model by the GUID the master passes. See `fmu/README.md`.

pub mod aerostat;
pub mod control_io;
pub mod controller;
pub mod documentation;
pub mod enums;
pub mod ftc;
pub mod plant_io;

use fmi2_export::ModelEntry;

/// `generationTool` of every model description.
pub const GENERATION_TOOL: &str = "aerostat-ftc fmu crate";

/// The header of one of this library's models: `modelName` = `modelIdentifier` = `name`,
/// this library's `generationTool`, and the paper's tracking run (200 s at 0.01 s steps) as
/// the default experiment.
fn header(
    name: &'static str,
    description: &'static str,
    units: Vec<fmi2_export::description::Unit>,
) -> fmi2_export::table::Header {
    fmi2_export::table::Header {
        model_name: name,
        model_identifier: name,
        description,
        generation_tool: GENERATION_TOOL,
        units,
        default_experiment: control_io::PAPER_EXPERIMENT,
    }
}

/// Every model this library serves, selected by GUID at `fmi2Instantiate`.
pub const MODELS: &[ModelEntry] = &[aerostat::ENTRY, controller::ENTRY, ftc::ENTRY];

/// The entry of the model whose `modelIdentifier` is `identifier`.
pub fn model(identifier: &str) -> Option<ModelEntry> {
    fmi2_export::model::find(MODELS, identifier)
}

// The FMI 2.0 C API of `MODELS` (this package's own cdylib; not in the FMI 3.0 libraries,
// which depend on the models without the `fmi2-api` feature).
#[cfg(feature = "fmi2-api")]
fmi2_export::export_fmi2!(crate::MODELS);
