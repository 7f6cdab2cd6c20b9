//! The built library exports only the 44 fmi2 functions of Co-Simulation
//! and Model Exchange (`nm -D`) and
//! depends only on the C runtime (`ldd`).
//!
//! The library checked is the cdylib cargo built for this test run, next to
//! the test executable (target/<profile>/deps/libfish.so).

use std::path::PathBuf;
use std::process::Command;

use fish::slave::FishSlave;
use fmi_layer::fmi2::fmi2_functions;
use fmi_layer::slave::Slave;

/// What fish.so exports: the common, Co-Simulation and Model Exchange functions.
fn expected() -> Vec<&'static str> {
    let functions = fmi2_functions(FishSlave::MODEL_EXCHANGE.is_some());
    assert_eq!(functions.len(), 44);
    functions
}

fn library() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable");
    let deps = exe.parent().expect("deps folder");
    for candidate in [deps.join("libfish.so"), deps.join("../libfish.so")] {
        if candidate.is_file() {
            return candidate;
        }
    }
    panic!(
        "libfish.so not found next to {}: run `cargo build --lib`",
        exe.display()
    );
}

fn run(tool: &str, args: &[&str]) -> String {
    let out = Command::new(tool)
        .args(args)
        .arg(library())
        .output()
        .unwrap_or_else(|e| panic!("run {tool}: {e}"));
    assert!(
        out.status.success(),
        "{tool}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn exports_exactly_the_fmi2_functions() {
    let listing = run("nm", &["-D", "--defined-only"]);
    // Lines are "address type name"; every defined dynamic symbol counts.
    let mut names: Vec<&str> = listing
        .lines()
        .filter_map(|l| l.split_whitespace().nth(2))
        .collect();
    names.sort_unstable();
    let mut expected = expected();
    expected.sort_unstable();
    assert_eq!(names, expected, "nm -D --defined-only:\n{listing}");
    // And each is a function in the text section.
    for l in listing.lines() {
        assert_eq!(l.split_whitespace().nth(1), Some("T"), "{l}");
    }
}

#[test]
fn every_fmi2_function_is_exported() {
    let listing = run("nm", &["-D", "--defined-only"]);
    for f in expected() {
        assert!(
            listing.lines().any(|l| l.ends_with(&format!(" T {f}"))),
            "{f} missing from:\n{listing}"
        );
    }
}

/// Libraries of the C runtime that a Rust cdylib may need: the C library,
/// the maths library, libgcc_s (stack unwinding for the panic boundary), the
/// dynamic loader and the kernel's vDSO; libpthread, libdl and librt are
/// parts of glibc (merged into libc.so.6 since glibc 2.34, separate before).
const C_RUNTIME: [&str; 8] = [
    "linux-vdso.so",
    "libc.so",
    "libm.so",
    "libgcc_s.so",
    "ld-linux",
    "libpthread.so",
    "libdl.so",
    "librt.so",
];

#[test]
fn depends_only_on_the_c_runtime() {
    let listing = run("ldd", &[]);
    let mut seen = 0;
    for line in listing.lines().map(str::trim).filter(|l| !l.is_empty()) {
        let name = line.split_whitespace().next().unwrap_or_default();
        let base = name.rsplit('/').next().unwrap_or(name);
        assert!(
            C_RUNTIME.iter().any(|lib| base.starts_with(lib)),
            "unexpected dependency {line}:\n{listing}"
        );
        assert!(!line.contains("not found"), "{line}");
        seen += 1;
    }
    assert!(seen >= 2, "ldd listed nothing useful:\n{listing}");
}
