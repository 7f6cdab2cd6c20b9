//! Building a model crate's cdylib for one platform, with the toolchain and
//! linker [`platforms`](crate::platforms) names.
//!
//! Each build is `cargo build --release --lib -p <package> --target <t>`
//! (or `cargo zigbuild`), run with an environment made for it:
//! - the packaged libraries are stripped (`CARGO_PROFILE_RELEASE_STRIP`):
//!   the release profile keeps line tables for the benchmarks and profiles,
//!   which would make each library about 7 MB, and the FMI cross-check
//!   rules cap an archive at 10 MB. A panic inside a packaged FMU is still
//!   reported through the FMI logger with its message and location;
//! - Debian's toolchain builds in its own target directory
//!   (`<target>/cross`), so its artifacts never mix with rustup's;
//! - bindgen (fmi-sys) for Windows gets clang's own include directory,
//!   without which it does not find `mm_malloc.h`.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use cargo_metadata::Message;

use crate::ModelPackage;
use crate::platforms::{Linker, Platform, Requirement, Toolchain, requirements};

/// Where the tools are: the running cargo, the folders searched for
/// programs (PATH, then the repository's `.venv/bin`).
#[derive(Debug, Clone)]
pub struct Tools {
    /// The cargo that runs the packager (`$CARGO`).
    pub cargo: PathBuf,
    /// Program folders: PATH with `<root>/.venv/bin` in front.
    pub path: Vec<PathBuf>,
}

impl Tools {
    /// The running cargo and PATH with the repository's `.venv/bin` first.
    pub fn new(cargo: PathBuf, root: &Path) -> Self {
        let mut path = vec![root.join(".venv").join("bin")];
        if let Some(p) = std::env::var_os("PATH") {
            path.extend(std::env::split_paths(&p));
        }
        Tools { cargo, path }
    }

    /// The program `name` in the search folders, or an absolute path that
    /// exists.
    pub fn find(&self, name: &str) -> Option<PathBuf> {
        let p = Path::new(name);
        if p.is_absolute() {
            return p.exists().then(|| p.to_path_buf());
        }
        self.path.iter().map(|d| d.join(name)).find(|c| c.is_file())
    }

    /// The requirements of `platform` that are missing here.
    pub fn missing(&self, platform: &Platform) -> Vec<Requirement> {
        requirements(platform)
            .into_iter()
            .filter(|r| self.find(&r.what).is_none())
            .collect()
    }

    fn path_var(&self, first: &[&Path]) -> std::ffi::OsString {
        let all = first
            .iter()
            .map(|p| p.to_path_buf())
            .chain(self.path.iter().cloned());
        std::env::join_paths(all).unwrap_or_default()
    }
}

/// clang's resource include directory (`<llvm>/lib/clang/<version>/include`)
/// of the newest libclang installed, where bindgen finds compiler headers.
fn clang_include_dir() -> Option<PathBuf> {
    let mut found: Vec<PathBuf> = std::fs::read_dir("/usr/lib")
        .ok()?
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with("llvm-"))
        .flat_map(|e| {
            std::fs::read_dir(e.path().join("lib/clang"))
                .into_iter()
                .flatten()
                .flatten()
                .map(|v| v.path().join("include"))
        })
        .filter(|p| p.join("mm_malloc.h").is_file())
        .collect();
    found.sort();
    found.pop()
}

/// The command that builds `package`'s cdylib for `platform`.
fn command(
    tools: &Tools,
    root: &Path,
    target_dir: &Path,
    platform: &Platform,
    package: &str,
) -> Result<Command, String> {
    let need = |name: &str| {
        tools
            .find(name)
            .ok_or_else(|| format!("{name} not found (should have been checked)"))
    };
    let (cargo, dir) = match platform.toolchain {
        Toolchain::Running => (tools.cargo.clone(), target_dir.to_path_buf()),
        Toolchain::DebianBuildStd => (need("/usr/bin/cargo")?, target_dir.join("cross")),
    };
    let mut cmd = Command::new(&cargo);
    // Run from `/`: zig names its library folder relative to the working
    // directory when the folder lies below it (zig in `<root>/.venv`, the
    // build run from the root or from any folder above it), and
    // cargo-zigbuild hands those relative include paths to bindgen
    // (fmi-sys), which runs in another folder and then finds no
    // `stddef.h`. From `/` zig writes absolute paths. The repository has no
    // `.cargo/config.toml` that this would skip.
    cmd.current_dir("/");
    cmd.arg(match platform.linker {
        Linker::Zig { .. } => "zigbuild",
        Linker::Mingw => "build",
    });
    cmd.arg("--manifest-path")
        .arg(root.join("Cargo.toml"))
        .args(["--release", "--lib", "-p", package, "--target"])
        .arg(platform.cargo_target())
        .arg("--message-format=json-render-diagnostics")
        .env("CARGO_TARGET_DIR", &dir)
        .env("CARGO_PROFILE_RELEASE_STRIP", "symbols")
        .env("CARGO_PROFILE_RELEASE_DEBUG", "0");
    // Whatever the running cargo told the packager about itself must not
    // steer the child's choice of compiler.
    for var in [
        "RUSTC",
        "RUSTDOC",
        "RUSTC_WRAPPER",
        "RUSTFLAGS",
        "CARGO_ENCODED_RUSTFLAGS",
    ] {
        cmd.env_remove(var);
    }
    match platform.toolchain {
        Toolchain::Running => {
            cmd.env("PATH", tools.path_var(&[]));
        }
        Toolchain::DebianBuildStd => {
            // .venv/bin (cargo-zigbuild, and the python that has zig)
            // then Debian's cargo and rustc before rustup's proxies
            // (cargo-zigbuild asks `rustc` for the target's details).
            let first: Vec<&Path> = tools
                .path
                .first()
                .map(|p| p.as_path())
                .into_iter()
                .chain([Path::new("/usr/bin")])
                .collect();
            cmd.arg("-Zbuild-std=std,panic_unwind")
                .env("RUSTC_BOOTSTRAP", "1")
                .env("RUSTC", "/usr/bin/rustc")
                .env("RUSTDOC", "/usr/bin/rustdoc")
                .env("CARGO", &cargo)
                .env_remove("RUSTUP_TOOLCHAIN")
                .env("PATH", tools.path_var(&first));
        }
    }
    if platform.linker == Linker::Mingw {
        let key = platform.triple.to_uppercase().replace('-', "_");
        cmd.env(
            format!("CARGO_TARGET_{key}_LINKER"),
            need("x86_64-w64-mingw32-gcc")?,
        );
        let include = clang_include_dir().ok_or(
            "clang's include directory (with mm_malloc.h) was not found under \
             /usr/lib/llvm-*/lib/clang: install Debian's libclang-dev",
        )?;
        cmd.env(
            format!(
                "BINDGEN_EXTRA_CLANG_ARGS_{}",
                platform.triple.replace('-', "_")
            ),
            format!("-isystem {}", include.display()),
        );
    }
    Ok(cmd)
}

/// Builds `model`'s cdylib for `platform` (with the model's build
/// environment) and returns the path of the library cargo reports.
pub fn build(
    tools: &Tools,
    root: &Path,
    target_dir: &Path,
    platform: &Platform,
    model: &ModelPackage,
) -> Result<PathBuf, String> {
    let (package, lib_name) = (model.package, model.lib_name);
    let mut cmd = command(tools, root, target_dir, platform, package)?;
    cmd.envs(model.build_env.iter().copied());
    eprintln!(
        "building {package} for {} ({})",
        platform.folder,
        platform.cargo_target()
    );
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .map_err(|e| format!("cannot run {:?}: {e}", cmd.get_program()))?;
    let stdout = child.stdout.take().ok_or("cargo build: no stdout")?;
    let want = platform.cargo_file_name(lib_name);
    let mut found = None;
    for message in Message::parse_stream(std::io::BufReader::new(stdout)) {
        let message = message.map_err(|e| format!("reading cargo's output: {e}"))?;
        if let Message::CompilerArtifact(a) = message
            && a.target.name == lib_name
            && a.target.is_cdylib()
        {
            found = a
                .filenames
                .into_iter()
                .find(|f| f.file_name() == Some(want.as_str()))
                .map(PathBuf::from);
        }
    }
    let status = child.wait().map_err(|e| format!("cargo build: {e}"))?;
    if !status.success() {
        return Err(format!(
            "building {package} for {} ({}) failed ({status})",
            platform.folder,
            platform.cargo_target()
        ));
    }
    found.ok_or_else(|| format!("cargo built no {want} for {package} on {}", platform.folder))
}
