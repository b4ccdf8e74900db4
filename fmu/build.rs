//! Marks the shared library NODELETE on ELF platforms (`-z nodelete`): its variable tables,
//! model descriptions and GUIDs are built once per process (`LazyLock` statics), and a master
//! that `dlclose`s the FMU would otherwise lose that memory with the unloaded image at every
//! load and unload cycle (valgrind: "definitely lost"). With the flag, `dlclose` keeps the
//! image, and loading the same file again reuses the tables.

fn main() {
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if matches!(
        os.as_str(),
        "linux" | "android" | "freebsd" | "netbsd" | "openbsd"
    ) {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
    }
}
