//! The FMI 3.0 C ABI from C: tests/c/cosim3.c, compiled with gcc -Wall
//! -Wextra -Werror -Wpedantic against the standard's FMI 3.0 headers
//! (shipped in the fmi-sys crate's source), dlopens the FMI 3.0 libraries
//! of the packaged fish_fmi3.fmu and controller_fmi3.fmu, resolves all 75
//! functions and runs a co-simulation loop with FMU state save/restore,
//! serialization, reset and error paths (and, for the fish, a Model
//! Exchange sequence), under valgrind (leak check, any error fails) when
//! valgrind is installed. Also: each shipped library exports exactly the
//! 75 `fmi3*` functions and needs glibc 2.17 at most (binutils' objdump,
//! independent of the packager's own check).

mod packaged;

use std::path::{Path, PathBuf};
use std::process::Command;

use packaged::text;

fn have(tool: &str) -> bool {
    Command::new(tool)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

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
    let cc = Command::new("gcc")
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-Wpedantic",
            "-g",
            "-D_POSIX_C_SOURCE=200809L",
        ])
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
    let mut run = if have("valgrind") {
        let mut c = Command::new("valgrind");
        c.args(["--leak-check=full", "--error-exitcode=1", "-q"])
            .arg(exe);
        c
    } else {
        Command::new(exe)
    };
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
            ["x86_64-linux"],
            "{model}: the tested platforms only"
        );
        let lib = dir.join(format!("binaries/x86_64-linux/{model}.so"));
        let out = Command::new("objdump")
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
        assert_eq!(exports, want, "{model}");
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
            "{model} needs GLIBC_{}.{}",
            highest.0,
            highest.1
        );
    }
}
