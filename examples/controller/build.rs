//! Build script of controller.fmu: restricts the cdylib's dynamic symbols to
//! the FMI 2.0 API with the same version script as fish.so (fmi-sys carries
//! one `#[no_mangle]` helper, `callback_log`, which must stay local).

fn main() {
    let map = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fmu/exports.map");
    println!("cargo:rerun-if-changed={}", map.display());
    println!(
        "cargo:rustc-cdylib-link-arg=-Wl,--version-script={}",
        map.display()
    );
}
