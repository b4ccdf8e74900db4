//! FMI 3.0 co-simulation variants of the aerostat FMUs (issue 16), exported through the rust-fmi
//! family's `fmi-export` 0.3 from the same `plant` and `control` crates as the FMI 2.0 FMUs.
//!
//! One table drives both variants: the FMI 3.0 interface ([`interface`]) is derived from the
//! FMI 2.0 table of `fmu::MODELS`, folding every per-propeller family `name[1]..name[4]` into an
//! array `name` of dimension 4, and the model ([`model::Fmu3`]) forwards to an instance of the
//! FMI 2.0 layer, so values, checks, refusals and numbers are the FMI 2.0 variant's.
//!
//! `export_fmu!` of fmi-export defines the C symbols, so one shared library exports one model:
//! the cdylib crates `fmi3/aerostat`, `fmi3/controller` and `fmi3/ftc` each call [`export!`] on a [`Spec`].
//! `modelDescription.xml` is written by [`xml`] (see there why not by fmi-export).
//! What fmi-export 0.3.0 offers and lacks: `docs/architecture.md`, "FMI 3.0 variants".

pub mod interface;
pub mod metadata;
pub mod model;
pub mod xml;

use std::sync::LazyLock;

use interface::Interface;
pub use model::{Fmu3, Spec};

/// The FMI 3.0 interface of the FMI 2.0 model `identifier` (panics if there is none: only
/// called with the names of [`Aerostat`] and [`AerostatFtc`]).
fn interface_of(identifier: &str) -> Interface {
    let entry = fmu::model(identifier).unwrap_or_else(|| panic!("no FMI 2.0 model {identifier}"));
    Interface::of(&(entry.info)().description)
}

/// The plant, `Aerostat`.
pub struct Aerostat;

static AEROSTAT: LazyLock<Interface> = LazyLock::new(|| interface_of("Aerostat"));

impl Spec for Aerostat {
    const NAME: &'static str = "Aerostat";
    const TOKEN: &'static str = "{3f41a61e-8e9e-1e02-ee25-db23d0f3e9b9}";
    const ENTRY: fmi2_export::ModelEntry = fmu::aerostat::ENTRY;
    fn interface() -> &'static Interface {
        &AEROSTAT
    }
}

/// The controller, `AerostatController`: sampled inside its steps at its parameter `Ts`, as
/// the FMI 2.0 variant, not on an FMI 3.0 clock (fmi-export 0.3.0 cannot serve clocks in
/// co-simulation: see `docs/architecture.md`, "FMI 3.0 variants").
pub struct AerostatController;

static AEROSTAT_CONTROLLER: LazyLock<Interface> =
    LazyLock::new(|| interface_of("AerostatController"));

impl Spec for AerostatController {
    const NAME: &'static str = "AerostatController";
    const TOKEN: &'static str = "{73590b8b-6412-fe1b-f0c8-2d442901cb6e}";
    const ENTRY: fmi2_export::ModelEntry = fmu::controller::ENTRY;
    fn interface() -> &'static Interface {
        &AEROSTAT_CONTROLLER
    }
}

/// The closed loop, `AerostatFTC`.
pub struct AerostatFtc;

static AEROSTAT_FTC: LazyLock<Interface> = LazyLock::new(|| interface_of("AerostatFTC"));

impl Spec for AerostatFtc {
    const NAME: &'static str = "AerostatFTC";
    const TOKEN: &'static str = "{233e2d84-0813-b8ae-c7f6-5856869649ea}";
    const ENTRY: fmi2_export::ModelEntry = fmu::ftc::ENTRY;
    fn interface() -> &'static Interface {
        &AEROSTAT_FTC
    }
}

/// The FMI 3.0 models, by identifier: `modelDescription.xml` of each.
pub fn model_description(identifier: &str) -> Option<String> {
    match identifier {
        "Aerostat" => Some(xml::write(Aerostat::interface(), Aerostat::TOKEN)),
        "AerostatController" => Some(xml::write(
            AerostatController::interface(),
            AerostatController::TOKEN,
        )),
        "AerostatFTC" => Some(xml::write(AerostatFtc::interface(), AerostatFtc::TOKEN)),
        _ => None,
    }
}

/// The instantiation token of the FMI 3.0 model `identifier`.
pub fn token(identifier: &str) -> Option<&'static str> {
    match identifier {
        "Aerostat" => Some(Aerostat::TOKEN),
        "AerostatController" => Some(AerostatController::TOKEN),
        "AerostatFTC" => Some(AerostatFtc::TOKEN),
        _ => None,
    }
}

/// The identifiers of the FMI 3.0 models, with the cargo package of each one's library.
pub const MODELS: &[(&str, &str)] = &[
    ("Aerostat", "fmi3-aerostat"),
    ("AerostatController", "fmi3-controller"),
    ("AerostatFTC", "fmi3-ftc"),
];

/// Exports the FMI 3.0 C API of `Fmu3<$spec>` from the calling cdylib (fmi-export's
/// `export_fmu!`).
#[macro_export]
macro_rules! export {
    ($spec:ty) => {
        ::fmi_export::export_fmu!($crate::Fmu3<$spec>);
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_are_the_hashes_of_the_interfaces() {
        // An interface change changes the hash: fmi3/update_tokens.sh pastes the new ones.
        let aerostat = xml::token(Aerostat::interface());
        let controller = xml::token(AerostatController::interface());
        let ftc = xml::token(AerostatFtc::interface());
        assert_eq!(
            (
                Aerostat::TOKEN,
                AerostatController::TOKEN,
                AerostatFtc::TOKEN
            ),
            (aerostat.as_str(), controller.as_str(), ftc.as_str()),
            "TOKENS {aerostat} {controller} {ftc} END"
        );
    }

    #[test]
    fn families_become_arrays_of_four() {
        let i = Aerostat::interface();
        for name in [
            "f_cmd",
            "mu_cmd",
            "fault.df",
            "fault.stuck",
            "f",
            "mu",
            "dfV",
        ] {
            let v = i.by_name(name).unwrap_or_else(|| panic!("no {name}"));
            assert_eq!(v.len(), 4, "{name}");
            assert!(v.array);
        }
        assert!(i.by_name("f_cmd[1]").is_none());
        assert_eq!(i.by_name("x").map(|v| v.len()), Some(1));
    }
}
