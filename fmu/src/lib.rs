//! The packager: one road from any model of the FMI layer to its `.fmu`,
//! FMI 2.0 or FMI 3.0.
//!
//! A model crate is packaged by a binary of this crate that names it
//! ([`ModelPackage`], whose [`FmiVersion`] says which standard) and calls
//! [`main`] with its [`Slave`]: `cargo run --release -p fmu` for fish.fmu
//! (`src/bin/fish.rs`, `--links n` for the fish with n tail links),
//! `--bin fish_fmi3` for fish_fmi3.fmu, `--bin controller` and `--bin
//! controller_fmi3` for the autopilot. One binary per archive, each
//! linking only its own model crate, because the model libraries export
//! the same `fmi2*` symbols and two of them cannot be linked into one
//! program. The road ([`package`]), the same for every model and both
//! versions:
//! 1. Checks the variable table ([`check_table`]) and that the model's
//!    committed `modelDescription.xml`, if it has one, is the one
//!    generated from it (else: regenerate it with the model's drift test,
//!    named in the message); generates the version's XML.
//! 2. Simulates the default experiment in-process through the model's
//!    `Slave` for the reference result: every output, the input file and
//!    the options ([`mod@reference`], FMI cross-check form).
//! 3. Checks that every platform's toolchain is here ([`platforms`]); if
//!    one is not, stops before any build with the packages to install.
//! 4. Builds the model's cdylib for each platform ([`cdylib`]) and checks
//!    each library: format, machine, exactly the version's exports and the
//!    glibc floor ([`binary`]).
//! 5. Renders `documentation/index.html` from the model's template
//!    ([`docs`]) and copies the other files of its documentation folder.
//! 6. Writes `<target dir>/fmu/<id>.fmu` (deterministic zip, [`archive`])
//!    and, next to it, `<id>_ref.csv`, `<id>_ref.opt` and `<id>_in.csv`.
//!
//! What the version changes (the modelIdentifier, the XML, the exports,
//! the folders under `binaries/`) is in [`version`].
//!
//! `--platforms linux64,win64` builds only those (the run says which it
//! leaves out). Any failure stops the run with a message naming its
//! cause; no half-written archive is left behind.

pub mod archive;
pub mod binary;
pub mod cdylib;
pub mod docs;
pub mod platforms;
pub mod reference;
pub mod version;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use archive::{Entry, write_zip};
use cargo_metadata::MetadataCommand;
use fmi_layer::fmi2::model_description::model_description_xml_of;
use fmi_layer::rules::check_table;
use fmi_layer::slave::Slave;
use platforms::{PLATFORMS, Platform};
use reference::Reference;
pub use version::FmiVersion;

/// What the packager needs to know of a model besides its `Slave`.
#[derive(Debug, Clone, Copy)]
pub struct ModelPackage {
    /// The FMI version of the archive (and, for FMI 3.0, its
    /// modelIdentifier).
    pub fmi: FmiVersion,
    /// The cargo package that builds the cdylib (`fish-fmu`).
    pub package: &'static str,
    /// The cdylib's library name (the archive names the library after the
    /// modelIdentifier, which may differ: `fish3links.so` is `libfish.so`
    /// built for three links).
    pub lib_name: &'static str,
    /// The model's committed FMI 2.0 `modelDescription.xml`, which must be
    /// the one generated; `None` for a model whose XML is generated only
    /// (the fish with n tail links, the FMI 3.0 archives: both come from
    /// the table that the committed FMI 2.0 XML is checked against).
    pub committed_xml: Option<CommittedXml>,
    /// Environment variables of the cdylib's build: what selects the model
    /// the library exports and its FMI version (`FISH_TAIL_LINKS`,
    /// `FISH_FMI`).
    pub build_env: &'static [(&'static str, &'static str)],
    /// The documentation template (`{{key}}` placeholders, [`docs::render`]).
    pub doc_template: &'static str,
    /// Folder, relative to the workspace root, whose other files go to
    /// `documentation/` as they are (the template's own file is skipped).
    pub docs_dir: &'static str,
    /// The reference result records every `record_every`-th communication
    /// step of the default experiment (the files must stay under the
    /// cross-check rules' 1 MB).
    pub record_every: u64,
}

/// A committed `modelDescription.xml` and how to regenerate it.
#[derive(Debug, Clone, Copy)]
pub struct CommittedXml {
    /// The package's folder, relative to the workspace root, holding it.
    pub dir: &'static str,
    /// The command that regenerates it (named when it drifted).
    pub regenerate: &'static str,
}

impl CommittedXml {
    /// Whether the committed file under `root` is the FMI 2.0 XML of model
    /// `S`; else the error that says how to regenerate it.
    fn check<S: Slave>(&self, root: &Path) -> Result<(), String> {
        let path = root.join(self.dir).join("modelDescription.xml");
        let committed = std::fs::read_to_string(&path)
            .map_err(|e| format!("reading {}: {e}", path.display()))?;
        if committed != model_description_xml_of::<S>() {
            return Err(format!(
                "{} is not the one generated from the variable table.\n\
                 Regenerate and commit it:\n  {}",
                path.display(),
                self.regenerate
            ));
        }
        Ok(())
    }
}

/// Everything the archive holds besides the shared libraries.
pub struct Contents {
    pub xml: String,
    pub index_html: String,
    pub extra_docs: Vec<(String, Vec<u8>)>,
    pub reference: Reference,
}

/// The archive's entries, in the order they are written: the XML first,
/// then the libraries (each at its path in the archive), the
/// documentation and the reference result with its input file, named
/// after the modelIdentifier `id`.
pub fn fmu_entries(id: &str, contents: &Contents, libraries: Vec<(String, Vec<u8>)>) -> Vec<Entry> {
    let mut entries = vec![Entry::file("modelDescription.xml", contents.xml.as_bytes())];
    for (name, data) in libraries {
        entries.push(Entry {
            name,
            data,
            executable: true,
        });
    }
    entries.push(Entry::file(
        "documentation/index.html",
        contents.index_html.as_bytes(),
    ));
    for (name, data) in &contents.extra_docs {
        entries.push(Entry::file(format!("documentation/{name}"), data.clone()));
    }
    for (suffix, text) in contents.reference.files() {
        entries.push(Entry::file(format!("extra/{id}{suffix}"), text.as_bytes()));
    }
    entries
}

/// The files of `dir` other than `index.html`, sorted by name so the
/// archive is deterministic.
pub fn extra_docs(dir: &Path) -> Result<Vec<(String, Vec<u8>)>, String> {
    let mut out = Vec::new();
    let read = std::fs::read_dir(dir).map_err(|e| format!("reading {}: {e}", dir.display()))?;
    for entry in read {
        let entry = entry.map_err(|e| format!("reading {}: {e}", dir.display()))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if name == "index.html" {
            continue;
        }
        let path = entry.path();
        if !path.is_file() {
            return Err(format!(
                "{}: only plain files are packaged from a documentation folder",
                path.display()
            ));
        }
        let data = std::fs::read(&path).map_err(|e| format!("reading {}: {e}", path.display()))?;
        out.push((name, data));
    }
    out.sort();
    Ok(out)
}

/// The packager's command line: which platforms to build.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Options {
    pub platforms: Vec<&'static Platform>,
    /// Whether `--platforms` named them (else: every platform).
    pub named: bool,
}

/// Parses `[--platforms a,b,...]`; every platform by default.
pub fn parse_args(args: &[String]) -> Result<Options, String> {
    let usage = "usage: cargo run --release -p fmu [--bin MODEL] -- [--links 1..8 (the fish only)] [--platforms linux64,win64,aarch64-linux]";
    let mut options = Options {
        platforms: PLATFORMS.iter().collect(),
        named: false,
    };
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        let list = match arg.as_str() {
            "--platforms" => it
                .next()
                .ok_or(format!("--platforms needs a list; {usage}"))?,
            other => match other.strip_prefix("--platforms=") {
                Some(list) => list,
                None => return Err(format!("unexpected argument {other:?}; {usage}")),
            },
        };
        let platforms = &mut options.platforms;
        platforms.clear();
        for name in list.split(',').filter(|s| !s.is_empty()) {
            let p = Platform::by_folder(name).ok_or_else(|| {
                let known: Vec<&str> = PLATFORMS.iter().map(|p| p.folder).collect();
                format!("unknown platform {name:?}: the packager builds {known:?}")
            })?;
            if !platforms.contains(&p) {
                platforms.push(p);
            }
        }
        if platforms.is_empty() {
            return Err(format!("--platforms names no platform; {usage}"));
        }
        options.named = true;
    }
    Ok(options)
}

/// Where everything is: the cargo that runs the packager, the workspace
/// root and the target directory as cargo sees them (CARGO_TARGET_DIR and
/// config included).
struct Workspace {
    cargo: PathBuf,
    root: PathBuf,
    target_dir: PathBuf,
}

impl Workspace {
    /// Asks `cargo metadata`.
    fn find() -> Result<Workspace, String> {
        let cargo = PathBuf::from(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
        let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("../Cargo.toml");
        let metadata = MetadataCommand::new()
            .cargo_path(&cargo)
            .manifest_path(&manifest)
            .no_deps()
            .exec()
            .map_err(|e| format!("cargo metadata: {e}"))?;
        Ok(Workspace {
            cargo,
            root: metadata.workspace_root.clone().into_std_path_buf(),
            target_dir: metadata.target_directory.clone().into_std_path_buf(),
        })
    }
}

/// Packages the model `S` described by `model`, in its FMI version, and
/// returns the archive's path.
pub fn package<S: Slave>(model: &ModelPackage, options: &Options) -> Result<PathBuf, String> {
    let info = S::info();
    let fmi = model.fmi;
    let id = fmi.model_identifier(info);

    let Workspace {
        cargo,
        root,
        target_dir,
    } = Workspace::find()?;

    // 1. The table, the committed XML; the version's XML.
    let problems = check_table(info);
    if !problems.is_empty() {
        return Err(format!(
            "the variable table of {id} is not valid FMI 2.0 (both versions' XML are \
             written from it):\n  {}",
            problems.join("\n  ")
        ));
    }
    if let Some(committed) = &model.committed_xml {
        committed.check::<S>(&root)?;
    }
    let xml = fmi.model_description::<S>(id)?;

    // 2. The reference result (the same model and the same run in both
    // versions).
    let de = info.default_experiment;
    eprintln!(
        "simulating {id}'s default experiment ({} to {} s, step {} s) for the reference result",
        de.start_time, de.stop_time, de.step_size
    );
    let outputs = reference::outputs(info);
    let reference = reference::reference_run::<S>(&outputs, model.record_every)
        .map_err(|e| format!("no reference result, so no FMU: {e}"))?;

    // 3. Every toolchain, before any build.
    let platforms = fmi.platforms(options)?;
    let tools = cdylib::Tools::new(cargo, &root);
    let mut missing = Vec::new();
    for p in &platforms {
        for r in tools.missing(p) {
            missing.push(format!("{}: {} ({})", p.folder, r.what, r.package));
        }
    }
    if !missing.is_empty() {
        return Err(format!(
            "cannot build every platform of {id}.fmu; missing:\n  {}\n\
             Run .ci/setup (it installs them), or build fewer platforms with \
             --platforms (the archive then holds only those)",
            missing.join("\n  ")
        ));
    }
    let left_out: Vec<&str> = PLATFORMS
        .iter()
        .filter(|p| !platforms.contains(p))
        .map(|p| p.folder)
        .collect();
    if !left_out.is_empty() {
        eprintln!(
            "note: {id}.fmu will hold no binary for {} (--platforms)",
            left_out.join(", ")
        );
    }

    // 4. The libraries, checked: exactly the version's functions.
    let exports = fmi.exported_functions::<S>();
    let mut libraries = Vec::new();
    for p in &platforms {
        let path = cdylib::build(&tools, &root, &target_dir, p, model)?;
        let data = std::fs::read(&path).map_err(|e| format!("reading {}: {e}", path.display()))?;
        let problems = binary::problems(p, &exports, &data);
        if !problems.is_empty() {
            return Err(format!(
                "{} ({}) is not fit to ship as {}:\n  {}",
                path.display(),
                fmi.folder(p),
                fmi.name(),
                problems.join("\n  ")
            ));
        }
        libraries.push((fmi.archive_path(p, id), data));
    }

    // 5. The documentation.
    let binaries: Vec<String> = libraries.iter().map(|(name, _)| name.clone()).collect();
    let guid = fmi_layer::guid::guid_of::<S>();
    let archive = docs::Archive {
        reference_variables: &outputs,
        record_interval: de.step_size * model.record_every as f64,
        binaries: &binaries,
        guid: &guid,
    };
    let index_html = docs::render(info, model.doc_template, &archive)?;
    let extra = extra_docs(&root.join(model.docs_dir))?;

    // 6. The archive and the files next to it.
    let contents = Contents {
        xml,
        index_html,
        extra_docs: extra,
        reference,
    };
    let out_dir = target_dir.join("fmu");
    std::fs::create_dir_all(&out_dir)
        .map_err(|e| format!("creating {}: {e}", out_dir.display()))?;
    let fmu_path = out_dir.join(format!("{id}.fmu"));
    write_zip(&fmu_path, &fmu_entries(id, &contents, libraries))?;
    for (suffix, text) in contents.reference.files() {
        let path = out_dir.join(format!("{id}{suffix}"));
        std::fs::write(&path, text).map_err(|e| format!("writing {}: {e}", path.display()))?;
    }
    Ok(fmu_path)
}

/// A packaging binary's `main`: parses the arguments, packages, prints the
/// archive's path as the last line of standard output (what scripts read),
/// or the error on standard error with a failing exit code.
pub fn main<S: Slave>(model: &ModelPackage) -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    report(parse_args(&args).and_then(|options| package::<S>(model, &options)))
}

/// Prints a packaging's outcome as [`main`] does: the archive's path as
/// the last line of standard output, or the error on standard error with a
/// failing exit code.
pub fn report(run: Result<PathBuf, String>) -> ExitCode {
    match run {
        Ok(path) => {
            println!("{}", path.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strings(args: &[&str]) -> Vec<String> {
        args.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn every_platform_by_default_and_a_chosen_few_on_request() {
        let all = parse_args(&[]).expect("no arguments");
        assert_eq!(all.platforms.len(), PLATFORMS.len());
        assert!(!all.named);
        let two = parse_args(&strings(&["--platforms", "win64,linux64,win64"])).expect("list");
        let names: Vec<&str> = two.platforms.iter().map(|p| p.folder).collect();
        assert_eq!(names, ["win64", "linux64"]);
        assert!(two.named);
        let eq = parse_args(&strings(&["--platforms=aarch64-linux"])).expect("list");
        assert_eq!(eq.platforms[0].folder, "aarch64-linux");
        for bad in [
            &["--platforms"][..],
            &["--platforms", "darwin64"],
            &["--platforms", ","],
            &["controller"],
        ] {
            assert!(parse_args(&strings(bad)).is_err(), "{bad:?}");
        }
    }
}
