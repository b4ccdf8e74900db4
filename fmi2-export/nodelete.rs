//! The build script of every shared library that embeds the layer (`fmu/`, and the three FMI
//! 3.0 libraries of `fmi3/`, which hold an FMI 2.0 layer instance each); they name it with
//! `build = ".../fmi2-export/nodelete.rs"` in their manifests.
//!
//! It marks the library NODELETE on ELF platforms (`-z nodelete`): the layer's variable
//! tables, model descriptions and GUIDs (and the FMI 3.0 interfaces) are built once per
//! process (`LazyLock` statics), and a master that `dlclose`s the FMU would otherwise lose that
//! memory with the unloaded image at every load and unload cycle (valgrind: "definitely lost").
//! With the flag, `dlclose` keeps the image, and loading the same file again reuses the tables.

fn main() {
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if matches!(
        os.as_str(),
        "linux" | "android" | "freebsd" | "netbsd" | "openbsd"
    ) {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
    }
}
