//! `modelDescription/fmi3/*.xml` in git is what the FMI 3.0 interfaces generate
//! (`cargo xtask fmu` rewrites them), and each is well formed enough for fmi-schema.

use fmi::schema::traits::FmiModelDescription;

#[test]
fn committed_descriptions_are_the_generated_ones() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription/fmi3");
    for &(id, _) in fmi3::MODELS {
        let xml = fmi3::model_description(id).expect("a model");
        let committed = std::fs::read_to_string(dir.join(format!("{id}.xml")))
            .unwrap_or_else(|e| panic!("{id}: {e}"));
        assert!(
            committed == xml,
            "{id}: run `cargo xtask fmu` and commit the description"
        );
        let parsed = fmi::schema::fmi3::Fmi3ModelDescription::deserialize(&xml)
            .unwrap_or_else(|e| panic!("{id}: fmi-schema refuses it: {e}"));
        assert_eq!(
            parsed.instantiation_token,
            fmi3::token(id).expect("a token")
        );
    }
}
