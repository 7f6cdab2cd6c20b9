//! The C ABI from C: tests/c/cosim.c, compiled with gcc -Wall -Wextra
//! -Werror -Wpedantic against the standard's FMI 2.0 headers (shipped in the
//! fmi-sys crate's source) and the generated include/fish.h, dlopens the
//! fish library built for this test run, and runs a co-simulation loop with
//! FMU state save/restore, serialization, reset and error paths; under
//! valgrind (leak check, any error fails) when valgrind is installed.

mod packaged;

use std::path::{Path, PathBuf};

use fish::slave::FishSlave;
use fish::table::Var;
use fmi_layer::guid::guid_of;

/// The cdylib cargo built for this test run, next to the test executable
/// (target/<profile>/deps/libfish.so).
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

#[test]
fn a_c_importer_runs_the_fish_under_valgrind() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let exe = std::env::temp_dir().join(format!("fish-cosim-{}", std::process::id()));
    let cc = packaged::gcc()
        .arg("-I")
        .arg(packaged::fmi2_headers())
        .arg("-I")
        .arg(root.join("include"))
        .arg(root.join("tests/c/cosim.c"))
        .arg("-o")
        .arg(&exe)
        .args(["-ldl", "-lm"])
        .output()
        .expect("run gcc");
    assert!(
        cc.status.success(),
        "gcc failed:\n{}",
        String::from_utf8_lossy(&cc.stderr)
    );

    // 8 steps of 10 ms (the input changes after 4); one internal step per
    // communication step (10 ms instead of 1 ms, inside the parameter's
    // range) keeps the debug build quick under valgrind.
    let args: Vec<String> = [
        library().display().to_string(),
        guid_of::<FishSlave>(),
        "8".into(),
        "0.01".into(),
        Var::Tbf.vr().to_string(),
        "1.5".into(),
        Var::InternalStep.vr().to_string(),
        "0.01".into(),
    ]
    .into_iter()
    .chain(
        [
            Var::X,
            Var::Y,
            Var::Yaw,
            Var::Speed,
            Var::Thrust,
            Var::Theta1,
        ]
        .iter()
        .map(|v| v.vr().to_string()),
    )
    .collect();

    let mut run = packaged::under_valgrind(&exe);
    let out = run.args(&args).output().expect("run cosim");
    let _ = std::fs::remove_file(&exe);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "cosim failed ({}):\n{stdout}\n{stderr}",
        out.status
    );
    assert!(
        stdout.contains("8 steps of 0.01 s, 6 outputs, 0 failures"),
        "{stdout}"
    );
}
