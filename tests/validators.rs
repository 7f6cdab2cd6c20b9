//! fish.fmu through the validators importers use: `fmpy validate`,
//! `fmutool -check` (fmu-manipulation-toolbox) and fmpy's check of a
//! cross-check submission (the FMU with its `_ref.csv` and `_ref.opt`).
//!
//! The FMU is built first with the packager (`cargo run --release -p fmu`,
//! the same cargo and target directory as this test: tests/packaged), so
//! what is validated is always the current tree, never a stale archive.
//!
//! The Python tools come from the virtual environment named by `FISH_VENV`
//! (default: `.venv` at the repository root), else from `PATH`. Without
//! them the tests fail and say how to install them:
//! `python3 -m venv .venv && .venv/bin/pip install fmpy fmu-manipulation-toolbox`.

mod packaged;

use std::io::Read;
use std::path::Path;
use std::process::Command;

use fish::slave::FishSlave;
use fish::table::MODEL_INFO;
use fmi_layer::fmi2::model_description::model_description_xml_of;
use packaged::{repo_root, text, tool};

/// fish.fmu, built by the packager for this test binary.
fn fmu() -> &'static Path {
    packaged::fish_fmu()
}

#[test]
fn archive_holds_what_importers_expect() {
    let path = fmu();
    let file = std::fs::File::open(path).expect("open fish.fmu");
    let mut zip = zip::ZipArchive::new(file).expect("fish.fmu is a zip archive");
    let mut names: Vec<String> = zip
        .file_names()
        .map(|n| n.expect("UTF-8 entry name").into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "binaries/aarch64-linux/fish.so",
            "binaries/linux64/fish.so",
            "binaries/win64/fish.dll",
            "documentation/index.html",
            "extra/fish_in.csv",
            "extra/fish_ref.csv",
            "extra/fish_ref.opt",
            "modelDescription.xml",
        ]
    );
    let mut read = |name: &str| {
        let mut data = Vec::new();
        let mut entry = zip.by_name(name).expect("entry");
        assert_eq!(
            entry.compression(),
            zip::CompressionMethod::Deflated,
            "{name}"
        );
        entry.read_to_end(&mut data).expect("read entry");
        data
    };
    // The XML in the archive is the generated one, which is the committed one.
    let xml = read("modelDescription.xml");
    assert_eq!(xml, model_description_xml_of::<FishSlave>().as_bytes());
    assert_eq!(
        xml,
        std::fs::read(repo_root().join("modelDescription.xml")).expect("committed XML")
    );
    // A 64-bit little-endian ELF shared object (ELF header, e_type 3 = ET_DYN).
    let so = read("binaries/linux64/fish.so");
    assert_eq!(&so[..4], b"\x7fELF");
    assert_eq!(so[4], 2, "ELFCLASS64");
    assert_eq!(u16::from_le_bytes([so[16], so[17]]), 3, "ET_DYN");
    let html = String::from_utf8(read("documentation/index.html")).expect("UTF-8 html");
    for v in MODEL_INFO.variables {
        assert!(
            html.contains(&format!("<code>{}</code>", v.name)),
            "{} undocumented",
            v.name
        );
    }
    // The reference files in the archive are the ones written next to it.
    let dir = path.parent().expect("target/fmu");
    for name in ["fish_ref.csv", "fish_ref.opt", "fish_in.csv"] {
        assert_eq!(
            read(&format!("extra/{name}")),
            std::fs::read(dir.join(name)).expect("file next to the FMU"),
            "{name}"
        );
    }
}

#[test]
fn reference_result_follows_the_cross_check_rules() {
    let dir = fmu().parent().expect("target/fmu");
    let csv = std::fs::read_to_string(dir.join("fish_ref.csv")).expect("fish_ref.csv");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    assert_eq!(header[0], "\"time\"");
    // Every output, in table order.
    let outputs: Vec<String> = MODEL_INFO
        .variables
        .iter()
        .filter(|v| v.causality == fmi_layer::variables::Causality::Output)
        .map(|v| format!("\"{}\"", v.name))
        .collect();
    assert_eq!(header[1..], outputs);
    for h in &header[1..] {
        let name = h
            .strip_prefix('"')
            .and_then(|h| h.strip_suffix('"'))
            .expect("quoted name");
        assert!(
            MODEL_INFO.variables.iter().any(|v| v.name == name),
            "{name} not in the XML"
        );
    }
    let de = MODEL_INFO.default_experiment;
    let times: Vec<f64> = lines
        .map(|l| {
            let cols: Vec<f64> = l.split(',').map(|c| c.parse().expect("number")).collect();
            assert_eq!(cols.len(), header.len(), "{l}");
            assert!(cols.iter().all(|x| x.is_finite()), "{l}");
            cols[0]
        })
        .collect();
    assert!(times.windows(2).all(|w| w[1] > w[0]), "time increases");
    assert_eq!(times[0], de.start_time);
    // The last row is the stop time to within the rounding of start + n h.
    assert!((times[times.len() - 1] - de.stop_time).abs() <= 1e-12 * de.stop_time);
    assert!(csv.len() < 1_000_000, "the rules cap a CSV at 1 MB");
    let opt = std::fs::read_to_string(dir.join("fish_ref.opt")).expect("fish_ref.opt");
    for key in ["StartTime", "StopTime", "StepSize", "RelTol"] {
        assert!(
            opt.lines().any(|l| l.starts_with(&format!("{key},"))),
            "{key} in {opt}"
        );
    }
}

#[test]
fn fmpy_validate_finds_no_problem() {
    let fmpy = tool("fmpy").unwrap_or_else(|e| panic!("{e}"));
    let out = Command::new(&fmpy)
        .arg("validate")
        .arg(fmu())
        .output()
        .expect("run fmpy");
    let all = text(&out);
    assert!(
        out.status.success() && all.contains("No problems found"),
        "fmpy validate ({}):\n{all}",
        out.status
    );
}

#[test]
fn fmutool_check_is_clean() {
    let fmutool = tool("fmutool").unwrap_or_else(|e| panic!("{e}"));
    let out = Command::new(&fmutool)
        .arg("-input")
        .arg(fmu())
        .arg("-check")
        .output()
        .expect("run fmutool");
    let all = text(&out);
    // Every line is "LEVEL    | message"; any level but INFO is a finding.
    let complaints: Vec<&str> = all
        .lines()
        .filter(|l| {
            let level = l.split('|').next().unwrap_or("").trim();
            !level.is_empty() && level != "INFO"
        })
        .collect();
    assert!(
        all.contains("compliant with FMI-2.0") && all.contains("No semantic error"),
        "fmutool -check did not report both checks passing:\n{all}"
    );
    assert!(
        out.status.success() && complaints.is_empty(),
        "fmutool -check ({}):\n{all}",
        out.status
    );
}

#[test]
fn fmpy_accepts_it_as_a_cross_check_submission() {
    let python = tool("python3")
        .or_else(|_| tool("python"))
        .unwrap_or_else(|e| panic!("{e}"));
    // The layout of the cross-check repository:
    // fmus/2.0/cs/linux64/<tool>/<version>/<model>/{model.fmu, _ref.csv, _ref.opt}
    let fmu = fmu();
    let src = fmu.parent().expect("target/fmu");
    let model_dir = src
        .join("cross-check")
        .join("fmus/2.0/cs/linux64/fish-fmu")
        .join(env!("CARGO_PKG_VERSION"))
        .join("fish");
    std::fs::create_dir_all(&model_dir).expect("cross-check folder");
    for name in ["fish.fmu", "fish_ref.csv", "fish_ref.opt", "fish_in.csv"] {
        std::fs::copy(src.join(name), model_dir.join(name)).expect("copy");
    }
    let script = "import sys\n\
        from fmpy.cross_check.validate_vendor_repo import validate_test_fmu\n\
        problems = validate_test_fmu(sys.argv[1])\n\
        print('\\n'.join(problems) if problems else 'no problems')\n\
        sys.exit(len(problems))\n";
    let out = Command::new(python)
        .arg("-c")
        .arg(script)
        .arg(&model_dir)
        .output()
        .expect("run python");
    let all = text(&out);
    assert!(
        out.status.success() && all.contains("no problems"),
        "fmpy cross-check validation ({}):\n{all}",
        out.status
    );
    // fmpy's cross-check runner simulates the submission with its input
    // file and options and compares every output with the reference
    // (fmpy.util.validate_result): the indicator it writes must be "passed".
    let results = src.join("cross-check-results");
    let _ = std::fs::remove_dir_all(&results);
    let python = tool("python3")
        .or_else(|_| tool("python"))
        .unwrap_or_else(|e| panic!("{e}"));
    let out = Command::new(&python)
        .args(["-m", "fmpy.cross_check", "--simulate", "--fmus_dir"])
        .arg(src.join("cross-check/fmus"))
        .arg("--result_dir")
        .arg(&results)
        .arg("--report")
        .arg(src.join("cross-check-report.html"))
        .output()
        .expect("run fmpy.cross_check");
    // After writing its verdict the runner plots every output in one
    // plotly figure (fmpy.util.plot_result), which needs plotly and which
    // plotly refuses for one subplot row per output ("The resulting plot would
    // have 19 rows"): a failure there, after the verdict, alone is allowed.
    let all = text(&out);
    assert!(
        out.status.success() || all.contains("in plot_result"),
        "fmpy.cross_check ({}):\n{all}",
        out.status
    );
    let model = results
        .join("2.0/cs/linux64/FMPy")
        .join(fmpy_version(&python))
        .join("fish-fmu")
        .join(env!("CARGO_PKG_VERSION"))
        .join("fish");
    assert!(
        model.join("passed").is_file(),
        "fmpy's cross-check run did not pass: {:?}",
        std::fs::read_dir(&model).map(|d| d.flatten().map(|e| e.file_name()).collect::<Vec<_>>())
    );
}

/// The version of fmpy in `python`'s environment.
fn fmpy_version(python: &Path) -> String {
    let out = Command::new(python)
        .args(["-c", "import fmpy; print(fmpy.__version__)"])
        .output()
        .expect("run python");
    String::from_utf8_lossy(&out.stdout).trim().to_owned()
}

/// Reads a cross-check CSV: the unquoted header names and the rows.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text =
        std::fs::read_to_string(path).unwrap_or_else(|e| panic!("reading {}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("header")
        .split(',')
        .map(|h| h.trim_matches('"').to_owned())
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|c| c.parse().expect("number")).collect())
        .collect();
    (header, rows)
}

#[test]
fn fmpy_simulate_reproduces_the_reference_bit_for_bit() {
    // fmpy steps the same grid (points start + k h) through the C ABI and
    // the generic FMI layer that the packager stepped in-process through
    // the Slave trait; the same code on the same numbers gives the same
    // IEEE 754 results, so any difference at all means the FMI layer does
    // something to the model that the reference run does not.
    let fmpy = tool("fmpy").unwrap_or_else(|e| panic!("{e}"));
    let fmu = fmu();
    let dir = fmu.parent().expect("target/fmu");
    let (names, reference) = read_csv(&dir.join("fish_ref.csv"));
    let out_path = dir.join("fmpy_default.csv");
    let de = MODEL_INFO.default_experiment;
    let out = Command::new(&fmpy)
        .arg("simulate")
        .arg(fmu)
        .args(["--start-time", &de.start_time.to_string()])
        .args(["--stop-time", &de.stop_time.to_string()])
        .args(["--output-interval", &de.step_size.to_string()])
        .arg("--output-variables")
        .args(&names[1..])
        .arg("--output-file")
        .arg(&out_path)
        .output()
        .expect("run fmpy simulate");
    assert!(
        out.status.success(),
        "fmpy simulate ({}):\n{}",
        out.status,
        text(&out)
    );
    let (fmpy_names, result) = read_csv(&out_path);
    assert_eq!(fmpy_names, names);
    // The reference keeps every `every`-th communication point (it must
    // stay under the cross-check rules' 1 MB); fmpy writes every one.
    let every = (result.len() - 1) / (reference.len() - 1);
    assert_eq!(
        (result.len() - 1),
        every * (reference.len() - 1),
        "row count"
    );
    let sampled = result.iter().step_by(every);
    for (k, (a, b)) in reference.iter().zip(sampled).enumerate() {
        for (j, (x, y)) in a.iter().zip(b).enumerate() {
            assert!(
                x.to_bits() == y.to_bits(),
                "row {k} (t = {}), {}: reference {x:e}, fmpy {y:e}",
                a[0],
                names[j]
            );
        }
    }
}

/// The text of every `<pre class="python">` block of the packaged
/// documentation, with the HTML entities the renderer writes undone.
fn python_examples(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(start) = rest.find("<pre class=\"python\">") {
        let body = &rest[start + "<pre class=\"python\">".len()..];
        let end = body.find("</pre>").expect("closed <pre>");
        out.push(
            body[..end]
                .replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&quot;", "\"")
                .replace("&amp;", "&"),
        );
        rest = &body[end..];
    }
    out
}

#[test]
fn documented_python_example_runs() {
    // The FMU2Slave example of documentation/index.html, run as printed
    // from the folder that holds fish.fmu: documentation that does not run
    // is a defect.
    let python = tool("python3")
        .or_else(|_| tool("python"))
        .unwrap_or_else(|e| panic!("{e}"));
    let fmu = fmu();
    let file = std::fs::File::open(fmu).expect("open fish.fmu");
    let mut zip = zip::ZipArchive::new(file).expect("zip");
    let mut html = String::new();
    zip.by_name("documentation/index.html")
        .expect("documentation")
        .read_to_string(&mut html)
        .expect("read");
    let examples = python_examples(&html);
    assert_eq!(examples.len(), 1, "one Python example in the documentation");
    let out = Command::new(python)
        .current_dir(fmu.parent().expect("target/fmu"))
        .arg("-c")
        .arg(&examples[0])
        .output()
        .expect("run python");
    let all = text(&out);
    assert!(
        out.status.success(),
        "the documented example failed ({}):\n{all}",
        out.status
    );
    // It prints the final position and speed; they must be finite numbers.
    let line = all
        .lines()
        .find(|l| l.starts_with("after "))
        .expect("result line");
    let numbers: Vec<f64> = line
        .split('=')
        .skip(1)
        .map(|s| {
            s.split_whitespace()
                .next()
                .expect("value")
                .parse()
                .expect("number")
        })
        .collect();
    assert_eq!(numbers.len(), 3, "{line}");
    assert!(numbers.iter().all(|x| x.is_finite()), "{line}");
}

#[test]
fn rust_fmi_importer_loads_and_steps_it() {
    // A second importer, independent of fmpy: rust-fmi (the `fmi` crate)
    // unzips fish.fmu, parses its XML, dlopens fish.so and co-simulates it.
    use fmi::fmi2::import::Fmi2Import;
    use fmi::fmi2::instance::{CoSimulation, Common};
    use fmi::traits::FmiImport;

    let import: Fmi2Import = fmi::import::from_path(fmu()).expect("rust-fmi loads fish.fmu");
    assert_eq!(import.model_description().fmi_version, "2.0");
    let mut cs = import
        .instantiate_cs("rust-fmi", false, false)
        .expect("fmi2Instantiate through rust-fmi");
    let vr = |name: &str| {
        MODEL_INFO
            .variables
            .iter()
            .position(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}")) as u32
    };
    cs.setup_experiment(None, 0.0, Some(5.0)).expect("setup");
    cs.enter_initialization_mode().expect("enter init");
    cs.set_real(&[vr("tbf")], &[1.2]).expect("set tbf");
    cs.exit_initialization_mode().expect("exit init");
    let h = 0.01;
    for k in 0..500 {
        cs.do_step(k as f64 * h, h, true).expect("doStep");
    }
    let mut out = [0.0; 3];
    cs.get_real(&[vr("x"), vr("speed"), vr("tbf")], &mut out)
        .expect("get");
    // After 5 s from rest at 1.2 Hz the fish has swum forward: the speed
    // rises toward its steady ~0.19 m/s (docs/MODEL.md) with a time constant
    // of a few seconds, so x lies between 0.1 m and 5 s at the steady speed.
    assert!(
        out[0] > 0.1 && out[0] < 5.0 * 0.25,
        "x = {} m after 5 s",
        out[0]
    );
    assert!(out[1] > 0.05 && out[1] < 0.3, "speed = {} m/s", out[1]);
    assert_eq!(out[2], 1.2);
    cs.terminate().expect("terminate");
}
