//! The platforms an FMU's archive carries, and what building each needs.
//!
//! | folder | target | toolchain | linker | glibc floor |
//! |---|---|---|---|---|
//! | `linux64` | `x86_64-unknown-linux-gnu` | the running cargo (rustup) | zig (cargo-zigbuild) | 2.17 |
//! | `win64` | `x86_64-pc-windows-gnu` | Debian's cargo-web/rustc-web, std built from rust-web-src | MinGW gcc | - |
//! | `aarch64-linux` | `aarch64-unknown-linux-gnu` | Debian's cargo-web/rustc-web, std built from rust-web-src | zig (cargo-zigbuild) | 2.17 |
//!
//! Folder names: FMI 2.0 (section 2.1.1) names `win64` and `linux64`; since
//! 2.0.4 it says other platforms take the FMI 3.0 platform tuple, so the
//! aarch64 binary goes to `binaries/aarch64-linux/` (as the Reference FMUs
//! ship it). fmpy 0.3.32 looks for an FMI 2.0 binary in `linux64` on every
//! 64-bit Linux, aarch64 included, so it does not find this one there:
//! docs/PLATFORMS.md says what an aarch64 user of fmpy does, and
//! python/tests/test_platforms.py tests what fmpy does with the archive.
//!
//! Why these toolchains: only crates.io, PyPI and Debian's packages are
//! reachable here. rustup has the host's std only, so the cross targets
//! build std from source with Debian's Rust (`-Z build-std`, allowed on a
//! release compiler by `RUSTC_BOOTSTRAP=1`). zig (PyPI `ziglang`, driven by
//! PyPI's `cargo-zigbuild`) links against glibc 2.17's symbol versions, so
//! the Linux binaries load on every glibc since 2.17 (CentOS 7, RHEL 8,
//! Ubuntu 18.04 and later), where the host's linker would tie them to the
//! build machine's glibc (2.36 on Debian 12, `pthread_key_create@GLIBC_2.34`).

use object::{Architecture, BinaryFormat};

/// Where a platform's Rust compiler and std come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Toolchain {
    /// The cargo that runs the packager (rustup's, with the host's std).
    Running,
    /// Debian's `/usr/bin/cargo` and `/usr/bin/rustc` (packages cargo-web,
    /// rustc-web), std and panic_unwind compiled from Debian's rust-web-src.
    DebianBuildStd,
}

/// What links the shared library.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Linker {
    /// `cargo zigbuild` with the target suffixed by the glibc version.
    Zig { glibc: &'static str },
    /// MinGW-w64's gcc (Debian package gcc-mingw-w64-x86-64).
    Mingw,
}

/// One platform of the archive.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Platform {
    /// The folder under `binaries/` in an FMI 2.0 archive, and the
    /// platform's name on the command line (`--platforms linux64`).
    pub folder: &'static str,
    /// rustc's target triple.
    pub triple: &'static str,
    pub toolchain: Toolchain,
    pub linker: Linker,
    /// The object format and machine the built library must have.
    pub format: BinaryFormat,
    pub architecture: Architecture,
    /// Extra dynamic symbols the platform forces on the library besides the
    /// FMI functions: rustc's `.def` file for a Windows DLL lists every
    /// `#[no_mangle]` function of every crate linked, and the MinGW linker
    /// takes no version script, so fmi-sys's `callback_log` is exported too.
    pub extra_exports: &'static [&'static str],
}

/// The highest glibc symbol version a shipped Linux library may need.
pub const GLIBC_FLOOR: (u32, u32) = (2, 17);

/// Every platform the packager builds, in the archive's order.
pub const PLATFORMS: &[Platform] = &[
    Platform {
        folder: "linux64",
        triple: "x86_64-unknown-linux-gnu",
        toolchain: Toolchain::Running,
        linker: Linker::Zig { glibc: "2.17" },
        format: BinaryFormat::Elf,
        architecture: Architecture::X86_64,
        extra_exports: &[],
    },
    Platform {
        folder: "win64",
        triple: "x86_64-pc-windows-gnu",
        toolchain: Toolchain::DebianBuildStd,
        linker: Linker::Mingw,
        format: BinaryFormat::Pe,
        architecture: Architecture::X86_64,
        extra_exports: &["callback_log"],
    },
    Platform {
        folder: "aarch64-linux",
        triple: "aarch64-unknown-linux-gnu",
        toolchain: Toolchain::DebianBuildStd,
        linker: Linker::Zig { glibc: "2.17" },
        format: BinaryFormat::Elf,
        architecture: Architecture::Aarch64,
        extra_exports: &[],
    },
];

impl Platform {
    /// The platform of this folder name.
    pub fn by_folder(folder: &str) -> Option<&'static Platform> {
        PLATFORMS.iter().find(|p| p.folder == folder)
    }

    /// The file name cargo gives the cdylib of library `lib_name`.
    pub fn cargo_file_name(&self, lib_name: &str) -> String {
        match self.format {
            BinaryFormat::Pe => format!("{lib_name}.dll"),
            _ => format!("lib{lib_name}.so"),
        }
    }

    /// The library's file name inside the archive, `<id>.<ext>` (no `lib`
    /// prefix: the name is the modelIdentifier); its folder is the FMI
    /// version's ([`FmiVersion::archive_path`](crate::version::FmiVersion::archive_path)).
    pub fn library_file(&self, model_identifier: &str) -> String {
        let ext = match self.format {
            BinaryFormat::Pe => "dll",
            _ => "so",
        };
        format!("{model_identifier}.{ext}")
    }

    /// The target as cargo is given it: cargo-zigbuild takes the glibc
    /// version as a suffix of the triple.
    pub fn cargo_target(&self) -> String {
        match self.linker {
            Linker::Zig { glibc } => format!("{}.{glibc}", self.triple),
            Linker::Mingw => self.triple.to_owned(),
        }
    }
}

/// One program or file a platform's build needs, and the package that
/// brings it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Requirement {
    /// What is looked for (a program name or an absolute path).
    pub what: String,
    /// How to get it: a Debian package or a PyPI package.
    pub package: &'static str,
}

/// Everything a platform's build needs, whether present or not.
pub fn requirements(p: &Platform) -> Vec<Requirement> {
    let mut r = Vec::new();
    if p.toolchain == Toolchain::DebianBuildStd {
        r.push(Requirement {
            what: "/usr/bin/cargo".into(),
            package: "Debian package cargo-web",
        });
        r.push(Requirement {
            what: "/usr/bin/rustc".into(),
            package: "Debian package rustc-web",
        });
        r.push(Requirement {
            what: "/usr/lib/rustlib/src/rust/library/std/Cargo.toml".into(),
            package: "Debian package rust-web-src",
        });
    }
    match p.linker {
        Linker::Zig { .. } => {
            r.push(Requirement {
                what: "cargo-zigbuild".into(),
                package: "PyPI package cargo-zigbuild (in .venv, by .ci/setup)",
            });
            r.push(Requirement {
                what: "python-zig".into(),
                package: "PyPI package ziglang (in .venv, by .ci/setup)",
            });
        }
        Linker::Mingw => r.push(Requirement {
            what: "x86_64-w64-mingw32-gcc".into(),
            package: "Debian package gcc-mingw-w64-x86-64",
        }),
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folders_and_file_names() {
        let linux = Platform::by_folder("linux64").expect("linux64");
        assert_eq!(linux.library_file("fish"), "fish.so");
        assert_eq!(linux.cargo_file_name("fish"), "libfish.so");
        assert_eq!(linux.cargo_target(), "x86_64-unknown-linux-gnu.2.17");
        let win = Platform::by_folder("win64").expect("win64");
        assert_eq!(win.library_file("fish"), "fish.dll");
        assert_eq!(win.cargo_file_name("fish"), "fish.dll");
        assert_eq!(win.cargo_target(), "x86_64-pc-windows-gnu");
        let arm = Platform::by_folder("aarch64-linux").expect("aarch64");
        assert_eq!(arm.cargo_target(), "aarch64-unknown-linux-gnu.2.17");
        assert!(Platform::by_folder("darwin64").is_none());
    }

    #[test]
    fn every_platform_names_the_packages_it_needs() {
        for p in PLATFORMS {
            let r = requirements(p);
            assert!(!r.is_empty(), "{}", p.folder);
            assert!(r.iter().all(|q| q.package.contains("package")));
        }
        // The floor named in the zig suffix is the one the checks enforce.
        for p in PLATFORMS {
            if let Linker::Zig { glibc } = p.linker {
                assert_eq!(glibc, format!("{}.{}", GLIBC_FLOOR.0, GLIBC_FLOOR.1));
            }
        }
    }
}
