//! Build script of fish-fmu: restricts the cdylib's dynamic symbols to the
//! FMI 2.0 API.
//!
//! rustc exports every `#[no_mangle]` item of every crate linked into a
//! cdylib. fmi-sys carries one (`callback_log`, a helper for importers); the
//! version script `fmu/exports.map` names it local, so fish.so exports the
//! 34 `fmi2*` functions and nothing else (checked by tests/ffi_symbols.rs).

fn main() {
    println!("cargo:rerun-if-changed=fmu/exports.map");
    let map = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fmu/exports.map");
    println!(
        "cargo:rustc-cdylib-link-arg=-Wl,--version-script={}",
        map.display()
    );
}
