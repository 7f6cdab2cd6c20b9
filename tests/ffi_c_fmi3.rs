//! The FMI 3.0 C ABI from C: tests/c/cosim3.c, compiled with gcc -Wall
//! -Wextra -Werror -Wpedantic against the standard's FMI 3.0 headers
//! (shipped in the fmi-sys crate's source), dlopens the FMI 3.0 libraries
//! of the packaged fish_fmi3.fmu and controller_fmi3.fmu, resolves all 75
//! functions and runs a co-simulation loop with FMU state save/restore,
//! serialization, reset and error paths (and, for the fish, a Model
//! Exchange sequence), under valgrind (leak check, any error fails) when
//! valgrind is installed. Also: each shipped library exports exactly the
//! 75 `fmi3*` functions and needs glibc 2.17 at most (binutils' objdump,
//! independent of the packager's own check), and the same importer, built
//! with MinGW and with aarch64-linux-gnu-gcc, runs fish_fmi3.fmu's
//! x86_64-windows library under wine and its aarch64-linux library under
//! qemu-user, and controller_fmi3.fmu's likewise, with the outputs after
//! every step equal to x86_64-linux's to 1e-12 relative (as tests/platforms.rs does for FMI 2.0,
//! with the same test-only bcryptprimitives stand-in for Wine 8.0).

mod packaged;

use std::path::{Path, PathBuf};
use std::process::Command;

use packaged::text;

/// Unzips `fmu` into a fresh folder next to it.
fn unzipped(fmu: &Path, name: &str) -> PathBuf {
    let dir = fmu
        .parent()
        .expect("target/fmu")
        .join("platform-test")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("work folder");
    let file = std::fs::File::open(fmu).expect("open the FMU");
    zip::ZipArchive::new(file)
        .expect("zip")
        .extract(&dir)
        .expect("unzip");
    dir
}

/// The value reference of `name` in the archive's FMI 3.0 XML.
fn vr(xml: &str, name: &str) -> String {
    let key = format!("name=\"{name}\"\n");
    let at = xml
        .find(&key)
        .or_else(|| xml.find(&format!("name=\"{name}\" ")))
        .unwrap_or_else(|| panic!("{name} in the XML"));
    let rest = &xml[at..];
    let v = rest
        .split("valueReference=\"")
        .nth(1)
        .and_then(|r| r.split('"').next())
        .expect("a value reference");
    v.to_owned()
}

fn token(xml: &str) -> String {
    xml.split("instantiationToken=\"")
        .nth(1)
        .and_then(|r| r.split('"').next())
        .expect("instantiationToken")
        .to_owned()
}

fn build_importer(dir: &Path) -> PathBuf {
    let root = packaged::repo_root();
    let exe = dir.join("cosim3");
    let cc = packaged::gcc()
        .arg("-I")
        .arg(packaged::fmi3_headers())
        .arg(root.join("tests/c/cosim3.c"))
        .arg("-o")
        .arg(&exe)
        .args(["-ldl", "-lm"])
        .output()
        .expect("run gcc");
    assert!(cc.status.success(), "gcc failed:\n{}", text(&cc));
    exe
}

/// Runs cosim3 on `library` (under valgrind if it is here) and checks its
/// summary line.
fn run_importer(exe: &Path, args: &[String], model_exchange: bool, summary: &str) {
    let mut run = packaged::under_valgrind(exe);
    if model_exchange {
        run.env("COSIM_ME", "1");
    }
    let out = run.args(args).output().expect("run cosim3");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "cosim3 failed ({}):\n{}",
        out.status,
        text(&out)
    );
    assert!(stdout.contains(summary), "{stdout}");
}

#[test]
fn a_c_importer_runs_fish_fmi3_under_valgrind() {
    let dir = unzipped(packaged::fish_fmi3_fmu(), "fish_fmi3-c");
    let xml = std::fs::read_to_string(dir.join("modelDescription.xml")).expect("XML");
    let exe = build_importer(&dir);
    let lib = dir.join("binaries/x86_64-linux/fish_fmi3.so");
    // 40 steps of 10 ms (the input changes after 20), one internal step
    // per communication step, as the FMI 2.0 importer's test does.
    let mut args = vec![
        lib.display().to_string(),
        token(&xml),
        "40".into(),
        "0.01".into(),
        vr(&xml, "tbf"),
        "1.5".into(),
        vr(&xml, "internal_step"),
        "0.01".into(),
    ];
    for name in ["x", "y", "yaw", "speed", "thrust", "theta1", "time"] {
        args.push(vr(&xml, name));
    }
    run_importer(
        &exe,
        &args,
        true,
        "cosim3: 40 steps of 0.01 s, 7 outputs, 0 failures",
    );
}

#[test]
fn a_c_importer_runs_controller_fmi3_under_valgrind() {
    let dir = unzipped(packaged::controller_fmi3_fmu(), "controller_fmi3-c");
    let xml = std::fs::read_to_string(dir.join("modelDescription.xml")).expect("XML");
    let exe = build_importer(&dir);
    let lib = dir.join("binaries/x86_64-linux/controller_fmi3.so");
    let mut args = vec![
        lib.display().to_string(),
        token(&xml),
        "200".into(),
        "0.02".into(),
        vr(&xml, "yaw"),
        "0.5".into(),
        vr(&xml, "k_psi"),
        "0.5".into(),
    ];
    for name in ["tbf", "tail_offset", "heading_setpoint", "mean_speed"] {
        args.push(vr(&xml, name));
    }
    run_importer(
        &exe,
        &args,
        false,
        "cosim3: 200 steps of 0.02 s, 4 outputs, 0 failures",
    );
}

#[test]
fn every_shipped_fmi3_binary_exports_the_fmi3_functions_only() {
    let mut want: Vec<String> = fmi_layer::fmi3::FMI3_FUNCTIONS
        .iter()
        .map(|s| s.to_string())
        .collect();
    want.sort();
    for (model, fmu) in [
        ("fish_fmi3", packaged::fish_fmi3_fmu()),
        ("controller_fmi3", packaged::controller_fmi3_fmu()),
    ] {
        let dir = unzipped(fmu, &format!("{model}-symbols"));
        let mut folders: Vec<String> = std::fs::read_dir(dir.join("binaries"))
            .expect("binaries/")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        folders.sort();
        assert_eq!(
            folders,
            ["aarch64-linux", "x86_64-linux", "x86_64-windows"],
            "{model}: the FMI 3.0 platform tuples"
        );
        for (folder, objdump) in [
            ("x86_64-linux", "objdump"),
            ("aarch64-linux", "aarch64-linux-gnu-objdump"),
        ] {
            let lib = dir.join(format!("binaries/{folder}/{model}.so"));
            let out = Command::new(objdump)
                .arg("-T")
                .arg(&lib)
                .output()
                .expect("objdump");
            assert!(out.status.success(), "{}", text(&out));
            let table = String::from_utf8_lossy(&out.stdout);
            let mut exports: Vec<String> = table
                .lines()
                .filter(|l| l.contains(" DF ") || l.contains(" DO "))
                .filter(|l| !l.contains("*UND*"))
                .filter_map(|l| l.split_whitespace().last().map(str::to_owned))
                .collect();
            exports.sort();
            assert_eq!(exports, want, "{model} {folder}");
            let highest = table
                .split(|c: char| c.is_whitespace() || c == '(' || c == ')')
                .filter_map(|w| w.strip_prefix("GLIBC_"))
                .filter_map(|v| {
                    let mut p = v.split('.');
                    Some((
                        p.next()?.parse::<u32>().ok()?,
                        p.next().map_or(Some(0), |m| m.parse::<u32>().ok())?,
                    ))
                })
                .max()
                .expect("a glibc symbol");
            assert!(
                highest <= (2, 17),
                "{model} {folder} needs GLIBC_{}.{}",
                highest.0,
                highest.1
            );
        }
        // The DLL: the fmi3 functions and fmi-sys's callback_log (rustc's
        // .def file; MinGW's linker takes no version script).
        let dll = dir.join(format!("binaries/x86_64-windows/{model}.dll"));
        let out = Command::new("x86_64-w64-mingw32-objdump")
            .arg("-p")
            .arg(&dll)
            .output()
            .expect("objdump -p");
        assert!(out.status.success(), "{}", text(&out));
        let dump = String::from_utf8_lossy(&out.stdout);
        let exports = packaged::dll_exports(&dump);
        let mut dll_want = want.clone();
        dll_want.push("callback_log".into());
        dll_want.sort();
        assert_eq!(exports, dll_want, "{model} x86_64-windows");
    }
}

/// The arguments of a long run of `model` on `library`: for the fish 1,000
/// steps of 10 ms with the reference setting (RK4 at 1 ms, `tolerance` 0:
/// fixed steps, so the platforms' maths libraries differ in rounding only;
/// tests/platforms.rs compares the default integrator within the budget),
/// the input halved after 5 s; for the controller 1,000 steps of 20 ms with
/// a heading error.
fn run_args(model: &str, xml: &str, library: &str) -> Vec<String> {
    let (h, input, value, parameter, parameter_value, outputs) = match model {
        "fish_fmi3" => ("0.01", "tbf", "1.4", "tolerance", "0", FISH_OUTPUTS),
        _ => ("0.02", "yaw", "0.5", "k_psi", "0.5", CONTROLLER_OUTPUTS),
    };
    let mut args = vec![
        library.to_owned(),
        token(xml),
        "1000".into(),
        h.into(),
        vr(xml, input),
        value.into(),
        vr(xml, parameter),
        parameter_value.into(),
    ];
    for name in outputs {
        args.push(vr(xml, name));
    }
    args
}

/// The outputs compared across platforms.
const FISH_OUTPUTS: [&str; 4] = ["x", "y", "yaw", "thrust"];
const CONTROLLER_OUTPUTS: [&str; 4] = ["tbf", "tail_offset", "heading_setpoint", "mean_speed"];

fn rows(out: &std::process::Output, what: &str) -> Vec<Vec<f64>> {
    assert!(
        out.status.success(),
        "{what} failed ({}):\n{}",
        out.status,
        text(out)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("0 failures"), "{what}:\n{stdout}");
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
    assert_eq!(rows.len(), 1000, "{what}: one row per step");
    rows
}

/// Every output of `other` equals x86_64-linux's to 1e-12 relative to the
/// larger of the two values and the output's largest magnitude (the
/// maths libraries may round differently in the last bit).
fn assert_equal_to_linux(what: &str, linux: &[Vec<f64>], other: &[Vec<f64>]) {
    for j in 0..linux[0].len() {
        let scale = linux.iter().map(|r| r[j].abs()).fold(0.0, f64::max);
        for (k, (a, b)) in linux.iter().zip(other).enumerate() {
            let (a, b) = (a[j], b[j]);
            let tol = 1e-12 * a.abs().max(b.abs()).max(scale);
            assert!(
                (a - b).abs() <= tol,
                "{what}: output {j} after step {k}: {b:e}, x86_64-linux {a:e}"
            );
        }
    }
}

fn compiled(compiler: &str, exe: &Path, extra: &[&str]) {
    let out = Command::new(compiler)
        .args(["-std=c99", "-O1", "-Wall", "-Wextra", "-Werror", "-o"])
        .arg(exe)
        .arg(packaged::repo_root().join("tests/c/cosim3.c"))
        .arg("-I")
        .arg(packaged::fmi3_headers())
        .args(extra)
        .output()
        .unwrap_or_else(|e| panic!("{compiler}: {e} (run .ci/setup)"));
    assert!(out.status.success(), "{compiler} cosim3.c:\n{}", text(&out));
}

/// A command that runs cosim3 on `model`, printing its outputs (and the
/// Model Exchange sequence for the fish).
fn importer_run(mut cmd: Command, model: &str) -> Command {
    cmd.env("COSIM_PRINT", "1");
    if model == "fish_fmi3" {
        cmd.env("COSIM_ME", "1");
    }
    cmd
}

fn packaged_fmu(model: &str) -> &'static Path {
    match model {
        "fish_fmi3" => packaged::fish_fmi3_fmu(),
        _ => packaged::controller_fmi3_fmu(),
    }
}

/// The archive of `model` unzipped, its XML, and x86_64-linux's outputs.
fn linux_rows(model: &str, folder: &str) -> (PathBuf, String, Vec<Vec<f64>>) {
    let dir = unzipped(packaged_fmu(model), &format!("{model}-{folder}"));
    let xml = std::fs::read_to_string(dir.join("modelDescription.xml")).expect("XML");
    let exe = dir.join("cosim3-linux");
    compiled("gcc", &exe, &["-ldl", "-lm"]);
    let lib = dir.join(format!("binaries/x86_64-linux/{model}.so"));
    let mut cmd = importer_run(Command::new(&exe), model);
    let out = cmd
        .args(run_args(model, &xml, lib.to_str().expect("path")))
        .output()
        .expect("run cosim3");
    let rows = rows(&out, &format!("cosim3 on {model} x86_64-linux"));
    (dir, xml, rows)
}

fn under_wine(model: &str) {
    let (dir, xml, linux) = linux_rows(model, "windows");
    let bin = dir.join("binaries/x86_64-windows");
    compiled("x86_64-w64-mingw32-gcc", &bin.join("cosim3.exe"), &[]);
    // The test-only ProcessPrng for Wine 8.0, next to the program.
    let stand_in = Command::new("x86_64-w64-mingw32-gcc")
        .args(["-shared", "-O1", "-Wall", "-Wextra", "-Werror", "-o"])
        .arg(bin.join("bcryptprimitives.dll"))
        .arg(packaged::repo_root().join("tests/c/bcryptprimitives.c"))
        .arg("-ladvapi32")
        .output()
        .expect("mingw gcc");
    assert!(stand_in.status.success(), "{}", text(&stand_in));
    let mut wine = Command::new("wine");
    wine.current_dir(&bin)
        .arg("cosim3.exe")
        .args(run_args(model, &xml, &format!("{model}.dll")))
        .env("WINEPREFIX", dir.join("wineprefix"))
        .env("WINEDEBUG", "-all")
        .env("WINEDLLOVERRIDES", "bcryptprimitives=n;mscoree,mshtml=");
    let out = importer_run(wine, model)
        .output()
        .expect("run wine (run .ci/setup)");
    let what = format!("{model} x86_64-windows under wine");
    assert_equal_to_linux(&what, &linux, &rows(&out, &what));
}

fn under_qemu(model: &str) {
    let (dir, xml, linux) = linux_rows(model, "aarch64");
    let exe = dir.join("cosim3-aarch64");
    compiled("aarch64-linux-gnu-gcc", &exe, &["-ldl", "-lm"]);
    let lib = dir.join(format!("binaries/aarch64-linux/{model}.so"));
    let mut qemu = Command::new("qemu-aarch64-static");
    qemu.args(["-L", "/usr/aarch64-linux-gnu"])
        .arg(&exe)
        .args(run_args(model, &xml, lib.to_str().expect("path")));
    let out = importer_run(qemu, model)
        .output()
        .expect("run qemu-aarch64-static (run .ci/setup)");
    let what = format!("{model} aarch64-linux under qemu");
    assert_equal_to_linux(&what, &linux, &rows(&out, &what));
}

#[test]
fn fish_fmi3_x86_64_windows_under_wine_equals_x86_64_linux() {
    under_wine("fish_fmi3");
}

#[test]
fn fish_fmi3_aarch64_linux_under_qemu_equals_x86_64_linux() {
    under_qemu("fish_fmi3");
}

#[test]
fn controller_fmi3_x86_64_windows_under_wine_equals_x86_64_linux() {
    under_wine("controller_fmi3");
}

#[test]
fn controller_fmi3_aarch64_linux_under_qemu_equals_x86_64_linux() {
    under_qemu("controller_fmi3");
}
