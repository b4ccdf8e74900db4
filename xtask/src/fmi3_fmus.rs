//! The FMI 3.0 variants (issue 16): `target/fmu/fmi3/<id>.fmu` for each model of
//! `fmi3::MODELS`, with the model description of the `fmi3` crate at the archive's root and
//! the library of the model's cdylib crate (fmi-export's `export_fmu!`) in
//! `binaries/x86_64-linux/`. The description is also kept in `modelDescription/fmi3/`, as the
//! FMI 2.0 ones are in `modelDescription/`.

use std::path::Path;

use crate::package;

/// The FMI 3.0 platform tuple of this machine.
fn platform_tuple() -> Result<&'static str, String> {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64") => Ok("x86_64-linux"),
        ("linux", "aarch64") => Ok("aarch64-linux"),
        ("macos", "x86_64") => Ok("x86_64-darwin"),
        ("macos", "aarch64") => Ok("aarch64-darwin"),
        ("windows", "x86_64") => Ok("x86_64-windows"),
        (os, arch) => Err(format!("no FMI 3.0 platform tuple for {os}/{arch}")),
    }
}

/// Builds and writes every FMI 3.0 FMU into `<fmu_dir>/fmi3`.
pub fn write(fmu_dir: &Path) -> Result<(), String> {
    let dir = fmu_dir.join("fmi3");
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let platform = platform_tuple()?;
    for &(id, package_name) in fmi3::MODELS {
        let library = crate::build_release(package_name, &["--lib"], "cdylib")?;
        let binary = package::strip(&library, &dir.join("debug"))?;
        let xml = fmi3::model_description(id).ok_or_else(|| format!("no FMI 3.0 model {id}"))?;
        let committed = crate::root().join("modelDescription").join("fmi3");
        std::fs::create_dir_all(&committed)
            .map_err(|e| format!("cannot create {}: {e}", committed.display()))?;
        let committed = committed.join(format!("{id}.xml"));
        if std::fs::read_to_string(&committed).ok().as_deref() != Some(xml.as_str()) {
            std::fs::write(&committed, &xml)
                .map_err(|e| format!("cannot write {}: {e}", committed.display()))?;
            eprintln!("xtask: updated {} (commit it)", committed.display());
        }
        let files = vec![
            ("modelDescription.xml".to_owned(), xml.into_bytes()),
            (
                format!("binaries/{platform}/{id}{}", std::env::consts::DLL_SUFFIX),
                binary,
            ),
            (
                "documentation/LICENSE.txt".to_owned(),
                fmu::documentation::LICENSE.as_bytes().to_vec(),
            ),
        ];
        let path = dir.join(format!("{id}.fmu"));
        let size = package::write_zip(&path, &files)?;
        eprintln!(
            "xtask: wrote {} ({:.2} MB, FMI 3.0)",
            path.display(),
            size as f64 / 1e6
        );
    }
    Ok(())
}
