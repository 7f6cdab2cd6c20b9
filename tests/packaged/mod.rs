//! The packaged FMUs for the tests that read archives (tests/validators.rs,
//! tests/platforms.rs): each is built once per test binary by the packager
//! with the same cargo and target directory as the test, so what is tested
//! is always the current tree, never a stale archive; the tools those
//! tests run (from the repository's `.venv`, else PATH); and fmi-sys's FMI
//! 2.0 headers for the C importer (tests/ffi_c.rs too), and how the C
//! importers are compiled and run.
//!
//! Each test binary uses only some of these helpers.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// How to get the Python tools when one is missing.
pub const SETUP: &str = "run .ci/setup (it makes .venv at the repository root with \
    python/requirements.txt), or point FISH_VENV at a virtual environment that has them";

pub fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The cargo that runs this test (cargo sets CARGO for test processes).
pub fn cargo() -> PathBuf {
    std::env::var_os("CARGO").map_or_else(|| "cargo".into(), PathBuf::from)
}

/// `<venv>/bin/<tool>` if it exists, else `<tool>` found on PATH.
pub fn tool(name: &str) -> Result<PathBuf, String> {
    let venv = std::env::var_os("FISH_VENV")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo_root().join(".venv"));
    let in_venv = venv.join("bin").join(name);
    if in_venv.is_file() {
        return Ok(in_venv);
    }
    if let Some(path) = std::env::var_os("PATH") {
        for dir in std::env::split_paths(&path) {
            let candidate = dir.join(name);
            if candidate.is_file() {
                return Ok(candidate);
            }
        }
    }
    Err(format!(
        "`{name}` is neither in {} nor on PATH: {SETUP}",
        venv.join("bin").display()
    ))
}

/// Whether `tool --version` runs.
pub fn have(tool: &str) -> bool {
    Command::new(tool)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

/// gcc as the C importers are compiled (tests/ffi_c.rs, tests/ffi_c_fmi3.rs):
/// C99, every warning an error, debug information.
pub fn gcc() -> Command {
    let mut cc = Command::new("gcc");
    cc.args([
        "-std=c99",
        "-Wall",
        "-Wextra",
        "-Werror",
        "-Wpedantic",
        "-g",
        "-D_POSIX_C_SOURCE=200809L",
    ]);
    cc
}

/// `exe` under valgrind (leak check, any error fails) when valgrind is
/// installed, else `exe` itself.
pub fn under_valgrind(exe: &Path) -> Command {
    if have("valgrind") {
        let mut c = Command::new("valgrind");
        c.args(["--leak-check=full", "--error-exitcode=1", "-q"])
            .arg(exe);
        c
    } else {
        Command::new(exe)
    }
}

/// The names of a DLL's export table, sorted, from `objdump -p`'s output.
pub fn dll_exports(dump: &str) -> Vec<String> {
    let table = dump
        .split("[Ordinal/Name Pointer] Table")
        .nth(1)
        .expect("an export name table");
    let mut exports: Vec<String> = table
        .lines()
        .skip(1)
        .take_while(|l| l.trim_start().starts_with('['))
        .filter_map(|l| l.split_whitespace().last().map(str::to_owned))
        .collect();
    exports.sort();
    exports
}

/// A command's standard output and error, for messages.
pub fn text(out: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// Runs a packaging binary of the `fmu` package with `args` and returns
/// the archive it reports (its last line of output).
fn package(bin: &str, args: &[&str]) -> Result<PathBuf, String> {
    let out = Command::new(cargo())
        .current_dir(repo_root())
        .args(["run", "--release", "-q", "-p", "fmu", "--bin", bin, "--"])
        .args(args)
        .output()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "`cargo run --release -p fmu --bin {bin} -- {}` failed ({}):\n{}",
            args.join(" "),
            out.status,
            text(&out)
        ));
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    let path = stdout
        .lines()
        .last()
        .map(PathBuf::from)
        .ok_or("the packager printed no path")?;
    if !path.is_file() {
        return Err(format!(
            "the packager reported {} but it does not exist",
            path.display()
        ));
    }
    Ok(path)
}

fn once(
    cell: &'static OnceLock<Result<PathBuf, String>>,
    bin: &str,
    args: &[&str],
) -> &'static Path {
    match cell.get_or_init(|| package(bin, args)) {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    }
}

/// fish.fmu, packaged for every platform.
pub fn fish_fmu() -> &'static Path {
    static FMU: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    once(&FMU, "fish", &[])
}

/// fish3links.fmu (the fish with three tail links, `--links 3`), packaged
/// for every platform.
pub fn fish3links_fmu() -> &'static Path {
    static FMU: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    once(&FMU, "fish", &["--links", "3"])
}

/// controller.fmu, packaged for every platform.
pub fn controller_fmu() -> &'static Path {
    static FMU: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    once(&FMU, "controller", &[])
}

/// fish_fmi3.fmu (FMI 3.0), packaged for every platform it ships.
pub fn fish_fmi3_fmu() -> &'static Path {
    static FMU: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    once(&FMU, "fish_fmi3", &[])
}

/// controller_fmi3.fmu (FMI 3.0), packaged for every platform it ships.
pub fn controller_fmi3_fmu() -> &'static Path {
    static FMU: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    once(&FMU, "controller_fmi3", &[])
}

/// The folder of the FMI 3.0 headers that fmi-sys ships.
pub fn fmi3_headers() -> PathBuf {
    let dir = fmi2_headers().join("../../fmi-standard3/headers");
    assert!(dir.join("fmi3Functions.h").is_file(), "{}", dir.display());
    dir
}

/// The folder of the FMI 2.0 headers that fmi-sys ships (from `cargo
/// metadata`, so the headers are the crate's, never a copy).
pub fn fmi2_headers() -> PathBuf {
    let out = Command::new(cargo())
        .args(["metadata", "--format-version", "1"])
        .current_dir(repo_root())
        .output()
        .expect("run cargo metadata");
    assert!(out.status.success(), "{}", text(&out));
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).expect("metadata JSON");
    let manifest = meta["packages"]
        .as_array()
        .expect("packages")
        .iter()
        .find(|p| p["name"] == "fmi-sys")
        .and_then(|p| p["manifest_path"].as_str())
        .expect("fmi-sys in the dependency graph");
    let dir = Path::new(manifest)
        .parent()
        .expect("crate folder")
        .join("fmi-standard2/headers");
    assert!(dir.join("fmi2Functions.h").is_file(), "{}", dir.display());
    dir
}
