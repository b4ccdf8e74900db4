//! The committed `modelDescription/<Model>.xml` files are exactly what the Rust variable tables
//! generate (one source of truth: a table change without regenerating the XML fails here), and
//! each table is internally consistent.

use std::path::Path;

#[test]
fn committed_model_descriptions_match_the_rust_tables() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription");
    for entry in fmu::MODELS {
        let desc = (entry.info)().description.clone();
        let path = dir.join(format!("{}.xml", desc.model_identifier));
        let committed = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("{}: {e}; run `cargo xtask fmu`", path.display()));
        assert!(
            committed == desc.to_xml(),
            "{} differs from the Rust table of {}; run `cargo xtask fmu` and commit it",
            path.display(),
            desc.model_identifier
        );
    }
}

#[test]
fn every_table_is_consistent() {
    for entry in fmu::MODELS {
        let desc = (entry.info)().description.clone();
        assert_eq!(desc.validate(), Ok(()), "{}", desc.model_identifier);
    }
}

#[test]
fn the_guid_is_in_the_xml_and_changes_with_the_interface() {
    let desc = (fmu::aerostat::ENTRY.info)().description.clone();
    let guid = desc.guid();
    assert!(desc.to_xml().contains(&format!("guid=\"{guid}\"")));
    let mut changed = desc.clone();
    changed.variables[0].description.push('!');
    assert_ne!(changed.guid(), guid);
}
