//! Every binary of fish.fmu, fish3links.fmu (the tables generated for
//! another number of tail links) and controller.fmu on its platform.
//!
//! - The C importer tests/c/cosim.c, built for each platform (gcc; MinGW's
//!   gcc; aarch64-linux-gnu-gcc), loads the library from the unzipped
//!   fish.fmu and runs the full call sequence: instantiate, setup,
//!   initialization, 3,000 doSteps of 10 ms with an input change at 15 s,
//!   get and set FMU state, serialize and deserialize, a NaN input refused
//!   and logged through the callback, reset, free. linux64 runs natively,
//!   win64 under Debian's wine, aarch64-linux under qemu-user, each with the
//!   reference setting (RK4 at 1 ms, `tolerance` 0) and with the default
//!   integrator. With RK4, x, y, yaw and thrust after every step must equal
//!   linux64's to 1e-12 relative (the maths libraries may round their last
//!   bit differently); with the default, whose step control can turn such
//!   a last bit into another step, within the accuracy budget of each
//!   other (tests/common/budget.rs: 1 mm, 1 mrad, 5 % of the rms thrust).
//! - Each shipped library's dynamic symbols (binutils' objdump, independent
//!   of the packager's own check): the 44 fmi2 functions of fish.fmu
//!   (Co-Simulation and Model Exchange), the 34 of controller.fmu
//!   (Co-Simulation only), plus fmi-sys's
//!   `callback_log` on Windows only, where rustc's `.def` file exports it
//!   and the MinGW linker takes no version script; on Linux no glibc
//!   symbol version above 2.17, and only the C runtime's libraries needed.
//!
//! Wine 8.0 (Debian 12) lacks `ProcessPrng` in bcryptprimitives.dll, which
//! Rust's std (1.78 and later) calls for its random seeds; Windows 10 and
//! later have it. The test builds a stand-in DLL (tests/c/bcryptprimitives.c,
//! test-only, never shipped) that answers from `RtlGenRandom`.

#[path = "common/budget.rs"]
mod budget;
mod packaged;

use std::path::{Path, PathBuf};
use std::process::Command;

use budget::BUDGET;
use fish::slave::FishSlaveOf;
use fmi_layer::guid::guid_of;
use fmi_layer::variables::ModelInfo;
use packaged::{repo_root, text};

/// The folder the archive is unzipped to and the programs built in.
fn work_dir(name: &str) -> PathBuf {
    let dir = packaged::fish_fmu()
        .parent()
        .expect("target/fmu")
        .join("platform-test")
        .join(name);
    std::fs::create_dir_all(&dir).expect("work folder");
    dir
}

/// Unzips `fmu` into `dir`.
fn unzip(fmu: &Path, dir: &Path) {
    let file = std::fs::File::open(fmu).expect("open the FMU");
    let mut zip = zip::ZipArchive::new(file).expect("zip");
    zip.extract(dir).expect("unzip");
}

fn run(cmd: &mut Command, what: &str) -> String {
    let out = cmd.output().unwrap_or_else(|e| {
        panic!(
            "{what}: cannot run {:?}: {e} (run .ci/setup)",
            cmd.get_program()
        )
    });
    assert!(
        out.status.success(),
        "{what} failed ({}):\n{}",
        out.status,
        text(&out)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Builds tests/c/cosim.c with `compiler` into `exe`.
fn build_importer(compiler: &str, exe: &Path, extra: &[&str]) {
    let root = repo_root();
    let mut cmd = Command::new(compiler);
    cmd.args(["-std=c99", "-O1", "-Wall", "-Wextra", "-Werror", "-o"])
        .arg(exe)
        .arg(root.join("tests/c/cosim.c"))
        .arg("-I")
        .arg(packaged::fmi2_headers())
        .arg("-I")
        .arg(root.join("include"))
        .args(extra);
    run(&mut cmd, &format!("{compiler} cosim.c"));
}

/// The GUID and the value references of the input changed mid-run
/// (tbf), the parameter set before initialization (servo_voltage), and
/// the outputs compared.
fn run_args(fish: &Fish, library: &str, setting: &Setting) -> Vec<String> {
    let info = fish.info;
    let vr = |name: &str| {
        info.variables
            .iter()
            .position(|v| v.name == name)
            .unwrap_or_else(|| panic!("{name} in the table"))
            .to_string()
    };
    let mut args = vec![
        library.to_owned(),
        fish.guid.clone(),
        "3000".into(),
        "0.01".into(),
        vr("tbf"),
        "1.4".into(),
        vr(setting.parameter.0),
        setting.parameter.1.into(),
    ];
    for name in OUTPUTS {
        args.push(vr(name));
    }
    args
}

/// The outputs compared across platforms.
const OUTPUTS: [&str; 4] = ["x", "y", "yaw", "thrust"];

/// An integrator setting the platforms are compared with: the parameter
/// the importer sets, and how close the runs must be.
struct Setting {
    name: &'static str,
    parameter: (&'static str, &'static str),
    within: Within,
}

enum Within {
    /// Every output to 1e-12 relative to its largest magnitude.
    Rounding,
    /// Within the accuracy budget: x and y to 1 mm, yaw to 1 mrad, the
    /// thrust to 5 % of its rms.
    Budget,
}

const SETTINGS: [Setting; 2] = [
    Setting {
        name: "RK4 at 1 ms",
        parameter: ("tolerance", "0"),
        within: Within::Rounding,
    },
    Setting {
        // The default's own internal step, set as the one parameter the
        // importer sets: the default integrator.
        name: "the default integrator",
        parameter: ("internal_step", "0.001"),
        within: Within::Budget,
    },
];

/// The "out K V..." rows a run printed, one vector of outputs per step.
fn rows(stdout: &str) -> Vec<Vec<f64>> {
    let rows: Vec<Vec<f64>> = stdout
        .lines()
        .filter_map(|l| l.strip_prefix("out "))
        .map(|l| {
            l.split(' ')
                .skip(1)
                .map(|v| v.parse().expect("number"))
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 3000, "one row per doStep:\n{stdout}");
    assert!(
        stdout.contains("0 failures"),
        "every check of the call sequence passed:\n{stdout}"
    );
    rows
}

/// One of the fish archives the platform tests run: fish.fmu, and
/// fish3links.fmu for the tables generated for another number of links.
struct Fish {
    fmu: &'static Path,
    info: &'static ModelInfo,
    guid: String,
}

impl Fish {
    fn id(&self) -> &'static str {
        self.info.model_identifier
    }
}

fn fishes() -> [Fish; 2] {
    [
        Fish {
            fmu: packaged::fish_fmu(),
            info: &fish::table::MODEL_INFO,
            guid: guid_of::<fish::slave::FishSlave>(),
        },
        Fish {
            fmu: packaged::fish3links_fmu(),
            info: &fish::table::links3::MODEL_INFO,
            guid: guid_of::<FishSlaveOf<fish::table::links3::Table>>(),
        },
    ]
}

/// linux64's run, natively.
fn linux64_rows(fish: &Fish, dir: &Path, setting: &Setting) -> Vec<Vec<f64>> {
    let exe = dir.join("cosim-linux64");
    build_importer("gcc", &exe, &["-ldl", "-lm"]);
    let lib = dir.join(format!("binaries/linux64/{}.so", fish.id()));
    rows(&run(
        Command::new(&exe)
            .args(run_args(fish, lib.to_str().expect("path"), setting))
            .env("COSIM_PRINT", "1"),
        "cosim on linux64",
    ))
}

/// Every output of `other` against linux64's, as `setting` says: to 1e-12
/// relative, |a - b| <= 1e-12 max(|a|, |b|, s), with s the output's
/// largest magnitude over the run, so that values passing through zero (y,
/// yaw, thrust) are compared relative to their scale (the maths libraries
/// differ: Windows' and glibc's sin, exp and atan2 may round differently in
/// the last bit); or within the accuracy budget.
fn assert_equal_to_linux64(
    platform: &str,
    setting: &Setting,
    linux: &[Vec<f64>],
    other: &[Vec<f64>],
) {
    for (j, name) in OUTPUTS.iter().enumerate() {
        let scale = linux.iter().map(|r| r[j].abs()).fold(0.0, f64::max);
        let rms = (linux.iter().map(|r| r[j] * r[j]).sum::<f64>() / linux.len() as f64).sqrt();
        let budget = match *name {
            "x" | "y" => BUDGET.position,
            "yaw" => BUDGET.angle,
            _ => BUDGET.thrust * rms,
        };
        let mut worst = 0.0f64;
        for (k, (a, b)) in linux.iter().zip(other).enumerate() {
            let (a, b) = (a[j], b[j]);
            let tol = match setting.within {
                Within::Rounding => 1e-12 * a.abs().max(b.abs()).max(scale),
                Within::Budget => budget,
            };
            assert!(
                (a - b).abs() <= tol,
                "{platform}, {}: {name} after step {k}: {b:e}, linux64 {a:e}",
                setting.name
            );
            worst = worst.max((a - b).abs() / scale);
        }
        eprintln!(
            "{platform}, {}: {name} within {worst:.1e} of linux64 (relative to its largest value)",
            setting.name
        );
    }
}

#[test]
fn win64_under_wine_equals_linux64() {
    for fish in fishes() {
        win64_equals_linux64(&fish);
    }
}

fn win64_equals_linux64(fish: &Fish) {
    let dir = work_dir(&format!("{}-win64", fish.id()));
    unzip(fish.fmu, &dir);

    let bin = dir.join("binaries/win64");
    let exe = bin.join("cosim.exe");
    build_importer("x86_64-w64-mingw32-gcc", &exe, &[]);
    // The test-only ProcessPrng for Wine 8.0, next to the program.
    let mut cc = Command::new("x86_64-w64-mingw32-gcc");
    cc.args(["-shared", "-O1", "-Wall", "-Wextra", "-Werror", "-o"])
        .arg(bin.join("bcryptprimitives.dll"))
        .arg(repo_root().join("tests/c/bcryptprimitives.c"))
        .arg("-ladvapi32");
    run(&mut cc, "the bcryptprimitives stand-in");

    let prefix = dir.join("wineprefix");
    for setting in &SETTINGS {
        let linux = linux64_rows(fish, &dir, setting);
        let out = run(
            Command::new("wine")
                .current_dir(&bin)
                .arg("cosim.exe")
                .args(run_args(fish, &format!("{}.dll", fish.id()), setting))
                .env("WINEPREFIX", &prefix)
                .env("WINEDEBUG", "-all")
                .env("WINEDLLOVERRIDES", "bcryptprimitives=n;mscoree,mshtml=")
                .env("COSIM_PRINT", "1"),
            "cosim.exe under wine",
        );
        assert_equal_to_linux64(
            &format!("{} win64", fish.id()),
            setting,
            &linux,
            &rows(&out),
        );
    }
}

#[test]
fn aarch64_under_qemu_equals_linux64() {
    for fish in fishes() {
        aarch64_equals_linux64(&fish);
    }
}

fn aarch64_equals_linux64(fish: &Fish) {
    let dir = work_dir(&format!("{}-aarch64", fish.id()));
    unzip(fish.fmu, &dir);

    let exe = dir.join("cosim-aarch64");
    build_importer("aarch64-linux-gnu-gcc", &exe, &["-ldl", "-lm"]);
    let lib = dir.join(format!("binaries/aarch64-linux/{}.so", fish.id()));
    for setting in &SETTINGS {
        let linux = linux64_rows(fish, &dir, setting);
        let out = run(
            Command::new("qemu-aarch64-static")
                .args(["-L", "/usr/aarch64-linux-gnu"])
                .arg(&exe)
                .args(run_args(fish, lib.to_str().expect("path"), setting))
                .env("COSIM_PRINT", "1"),
            "cosim under qemu-aarch64",
        );
        let platform = format!("{} aarch64-linux", fish.id());
        assert_equal_to_linux64(&platform, setting, &linux, &rows(&out));
    }
}

/// The dynamic symbols a library defines, by binutils' objdump.
fn elf_exports(objdump: &str, lib: &Path) -> (Vec<String>, String) {
    let table = run(Command::new(objdump).arg("-T").arg(lib), "objdump -T");
    let mut names: Vec<String> = table
        .lines()
        .filter(|l| l.contains(" DF ") || l.contains(" DO "))
        .filter(|l| !l.contains("*UND*"))
        .filter_map(|l| l.split_whitespace().last().map(str::to_owned))
        .collect();
    names.sort();
    (names, table)
}

/// The highest GLIBC_x.y that objdump's dynamic symbol table names.
fn highest_glibc(table: &str) -> (u32, u32) {
    table
        .split(|c: char| c.is_whitespace() || c == '(' || c == ')')
        .filter_map(|w| w.strip_prefix("GLIBC_"))
        .filter_map(|v| {
            let mut p = v.split('.');
            Some((
                p.next()?.parse().ok()?,
                p.next().map_or(Some(0), |m| m.parse().ok())?,
            ))
        })
        .max()
        .expect("a glibc symbol")
}

/// The libraries an ELF library needs (`objdump -p`, NEEDED).
fn needed(objdump: &str, lib: &Path) -> Vec<String> {
    run(Command::new(objdump).arg("-p").arg(lib), "objdump -p")
        .lines()
        .filter_map(|l| l.trim().strip_prefix("NEEDED"))
        .map(|l| l.trim().to_owned())
        .collect()
}

/// The functions a model's library exports: the common and Co-Simulation
/// ones, and the Model Exchange ones when it offers that interface.
fn fmi2_functions(model_exchange: bool) -> Vec<String> {
    let mut v: Vec<String> = fmi_layer::fmi2::fmi2_functions(model_exchange)
        .iter()
        .map(|s| s.to_string())
        .collect();
    v.sort();
    v
}

#[test]
fn every_shipped_binary_exports_the_fmi2_functions_and_needs_glibc_2_17_at_most() {
    let c_runtime = [
        "libc.so.6",
        "libm.so.6",
        "libdl.so.2",
        "libpthread.so.0",
        "librt.so.1",
        "libgcc_s.so.1",
        "ld-linux-x86-64.so.2",
        "ld-linux-aarch64.so.1",
    ];
    use fmi_layer::slave::Slave;
    let fish_me = <fish::slave::FishSlave as Slave>::MODEL_EXCHANGE.is_some();
    // controller.fmu is Co-Simulation only.
    for (model, fmu, model_exchange) in [
        ("fish", packaged::fish_fmu(), fish_me),
        ("fish3links", packaged::fish3links_fmu(), fish_me),
        ("controller", packaged::controller_fmu(), false),
    ] {
        let dir = work_dir(&format!("{model}-symbols"));
        unzip(fmu, &dir);
        let mut binaries: Vec<String> = std::fs::read_dir(dir.join("binaries"))
            .expect("binaries/")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        binaries.sort();
        assert_eq!(binaries, ["aarch64-linux", "linux64", "win64"], "{model}");

        for (folder, objdump) in [
            ("linux64", "objdump"),
            ("aarch64-linux", "aarch64-linux-gnu-objdump"),
        ] {
            let lib = dir.join(format!("binaries/{folder}/{model}.so"));
            let (exports, table) = elf_exports(objdump, &lib);
            assert_eq!(exports, fmi2_functions(model_exchange), "{model} {folder}");
            let glibc = highest_glibc(&table);
            assert!(
                glibc <= (2, 17),
                "{model} {folder} needs GLIBC_{}.{}",
                glibc.0,
                glibc.1
            );
            for lib_needed in needed(objdump, &lib) {
                assert!(
                    c_runtime.contains(&lib_needed.as_str()),
                    "{model} {folder} needs {lib_needed}"
                );
            }
        }

        // The DLL: its export table, and only Windows' own DLLs imported.
        let dll = dir.join(format!("binaries/win64/{model}.dll"));
        let dump = run(
            Command::new("x86_64-w64-mingw32-objdump")
                .arg("-p")
                .arg(&dll),
            "objdump -p",
        );
        let exports = packaged::dll_exports(&dump);
        let mut want = fmi2_functions(model_exchange);
        want.push("callback_log".into());
        want.sort();
        assert_eq!(
            exports, want,
            "{model} win64: the fmi2 functions and fmi-sys's callback_log"
        );
        let system = [
            "kernel32.dll",
            "ntdll.dll",
            "msvcrt.dll",
            "userenv.dll",
            "ws2_32.dll",
            "bcryptprimitives.dll",
            "advapi32.dll",
            "api-ms-win-core-synch-l1-2-0.dll",
        ];
        for l in dump
            .lines()
            .filter_map(|l| l.trim().strip_prefix("DLL Name:"))
        {
            let l = l.trim().to_lowercase();
            assert!(system.contains(&l.as_str()), "{model} win64 imports {l}");
        }
    }
}
