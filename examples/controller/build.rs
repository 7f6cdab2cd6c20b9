//! Build script of controller.fmu: on Linux, the same link as fish.so's
//! (the repository's build.rs says why): lld by name, and the version
//! script that keeps fmi-sys's `callback_log` local, so the library exports
//! the 34 `fmi2*` functions only.

//!
//! `CONTROLLER_FMI=3` builds the FMI 3.0 library instead (cfg
//! `controller_fmi3`: the `fmi3*` functions, their own version script):
//! controller_fmi3.fmu's, as `FISH_FMI=3` does for the fish.

fn main() {
    println!("cargo:rerun-if-env-changed=CONTROLLER_FMI");
    println!("cargo::rustc-check-cfg=cfg(controller_fmi3)");
    let fmi3 = match std::env::var("CONTROLLER_FMI").as_deref() {
        Err(_) | Ok("2") => false,
        Ok("3") => true,
        Ok(other) => panic!("CONTROLLER_FMI = {other:?}: 2 (the default) or 3"),
    };
    if fmi3 {
        println!("cargo:rustc-cfg=controller_fmi3");
    }
    let map = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(if fmi3 {
        "../../fmu/exports_fmi3.map"
    } else {
        "../../fmu/exports.map"
    });
    println!("cargo:rerun-if-changed={}", map.display());
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-cdylib-link-arg=-fuse-ld=lld");
        println!(
            "cargo:rustc-cdylib-link-arg=-Wl,--version-script={}",
            map.display()
        );
    }
}
