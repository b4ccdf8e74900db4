//! Marks the shared library NODELETE on ELF platforms (`-z nodelete`), as `fmu/build.rs` does
//! for the FMI 2.0 library: the FMI 2.0 tables and the FMI 3.0 interfaces it holds are built
//! once per process (`LazyLock` statics), and a `dlclose` would otherwise lose them with the
//! unloaded image at every load and unload cycle.

fn main() {
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if matches!(
        os.as_str(),
        "linux" | "android" | "freebsd" | "netbsd" | "openbsd"
    ) {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
    }
}
