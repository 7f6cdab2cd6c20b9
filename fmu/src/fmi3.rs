//! The FMI 3.0 road: a model of the layer into its FMI 3.0 archive, by the
//! steps of [`package`](crate::package) (the table checked, the reference
//! result simulated in-process, the toolchains checked, the cdylib built
//! and inspected, the documentation rendered, a deterministic zip), with
//! the FMI 3.0 differences:
//! - the XML is [`model_description_fmi3_xml_of`] (generated only: the
//!   committed FMI 2.0 XML stays the one source checked against drift, and
//!   both come from the same table);
//! - the model identifier is given, because the FMI 3.0 library is another
//!   file than the FMI 2.0 one (`fish_fmi3.so` beside `fish.so`); the
//!   cdylib is the same crate built with the model's FMI 3.0 build
//!   environment (`FISH_FMI=3`), and must export exactly the 75 `fmi3*`
//!   functions ([`FMI3_FUNCTIONS`]);
//! - the binaries go to the FMI 3.0 platform-tuple folders
//!   ([`fmi3_folder`]): `binaries/x86_64-linux/`, `x86_64-windows/` and
//!   `aarch64-linux/`, each tested on its platform
//!   ([`FMI3_TESTED_PLATFORMS`]);
//! - the reference result, its options and its input file go to `extra/`
//!   under the FMI 3.0 identifier.

use std::path::PathBuf;
use std::process::ExitCode;

use fmi_layer::fmi3::FMI3_FUNCTIONS;
use fmi_layer::fmi3::model_description::model_description_fmi3_xml_of;
use fmi_layer::model_description::check_table;
use fmi_layer::model_exchange::info_of;
use fmi_layer::slave::Slave;

use crate::archive::{Entry, write_zip};
use crate::platforms::Platform;
use crate::{ModelPackage, Options, Workspace, binary, cdylib, docs, extra_docs, reference};

/// The platforms (by their FMI 2.0 folder) whose FMI 3.0 library is built
/// and tested on the platform: x86_64 Linux natively (fmpy, the Rust, C
/// and Python tests), x86_64 Windows under wine and aarch64 Linux under
/// qemu-user (tests/ffi_c_fmi3.rs runs the C importer tests/c/cosim3.c on
/// each and compares the outputs with x86_64 Linux's). A platform is
/// listed here only with such a test.
pub const FMI3_TESTED_PLATFORMS: &[&str] = &["linux64", "win64", "aarch64-linux"];

/// The FMI 3.0 folder of a platform under `binaries/` (the platform tuple
/// of FMI 3.0 section 2.5.1.1).
pub fn fmi3_folder(p: &Platform) -> &'static str {
    match p.folder {
        "linux64" => "x86_64-linux",
        "win64" => "x86_64-windows",
        other => other,
    }
}

/// The library's path in an FMI 3.0 archive.
pub fn fmi3_archive_path(p: &Platform, model_identifier: &str) -> String {
    let fmi2 = p.archive_path(model_identifier);
    let file = fmi2.rsplit('/').next().unwrap_or_default();
    format!("binaries/{}/{file}", fmi3_folder(p))
}

/// What the FMI 3.0 archive of a model needs besides its [`ModelPackage`].
#[derive(Debug, Clone, Copy)]
pub struct Fmi3Package {
    /// The FMI 2.0 package (crate, library, documentation, reference rows).
    pub model: ModelPackage,
    /// The modelIdentifier of the FMI 3.0 archive (the library's file name).
    pub model_identifier: &'static str,
    /// The build environment that makes the cdylib export FMI 3.0.
    pub build_env: &'static [(&'static str, &'static str)],
    /// The documentation template of the FMI 3.0 archive.
    pub doc_template: &'static str,
}

/// The FMI 3.0 platforms of `options`: only the tested ones; an untested
/// one asked for by name is an error.
pub fn fmi3_platforms(options: &Options, named: bool) -> Result<Vec<&'static Platform>, String> {
    let mut out = Vec::new();
    for p in &options.platforms {
        if FMI3_TESTED_PLATFORMS.contains(&p.folder) {
            out.push(*p);
        } else if named {
            return Err(format!(
                "{} ({}): no FMI 3.0 library is built for it, since none is tested there yet \
                 (the packager ships FMI 3.0 for {FMI3_TESTED_PLATFORMS:?})",
                p.folder,
                fmi3_folder(p)
            ));
        }
    }
    if out.is_empty() {
        return Err("no platform left to build for FMI 3.0".into());
    }
    Ok(out)
}

/// An FMI 3.0 packaging binary's `main`, as [`crate::main`]: the
/// arguments (the platforms tested for FMI 3.0 when none is named),
/// the packaging, its outcome reported.
pub fn main_fmi3<S: Slave>(package: &Fmi3Package) -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let named = !args.is_empty();
    crate::report(
        crate::parse_args(&args)
            .and_then(|options| fmi3_platforms(&options, named))
            .and_then(|platforms| package_fmi3::<S>(package, &platforms)),
    )
}

/// Packages the FMI 3.0 archive of model `S` and returns its path.
pub fn package_fmi3<S: Slave>(
    package: &Fmi3Package,
    platforms: &[&'static Platform],
) -> Result<PathBuf, String> {
    let info = S::info();
    let id = package.model_identifier;
    let Workspace {
        cargo,
        root,
        target_dir,
    } = Workspace::find()?;

    // 1. The table; the XML.
    let problems = check_table(info);
    if !problems.is_empty() {
        return Err(format!(
            "the variable table of {id} is not valid:\n  {}",
            problems.join("\n  ")
        ));
    }
    if info_of::<S>().is_some_and(|me| me.number_of_event_indicators > 0) {
        return Err(format!(
            "{id}: FMI 3.0 declares event indicators as variables (<EventIndicator>), \
             which the table does not have; the FMI 3.0 writer takes models without them"
        ));
    }
    let xml = model_description_fmi3_xml_of::<S>(id);

    // 2. The reference result (the same model and the same run as FMI 2.0).
    let de = info.default_experiment;
    eprintln!(
        "simulating {id}'s default experiment ({} to {} s, step {} s) for the reference result",
        de.start_time, de.stop_time, de.step_size
    );
    let outputs = reference::outputs(info);
    let reference = reference::reference_run::<S>(&outputs, package.model.record_every)
        .map_err(|e| format!("no reference result, so no FMU: {e}"))?;

    // 3. The toolchains.
    let tools = cdylib::Tools::new(cargo, &root);
    let missing: Vec<String> = platforms
        .iter()
        .flat_map(|p| {
            tools
                .missing(p)
                .into_iter()
                .map(move |r| format!("{}: {} ({})", p.folder, r.what, r.package))
        })
        .collect();
    if !missing.is_empty() {
        return Err(format!(
            "cannot build every platform of {id}.fmu; missing:\n  {}\nRun .ci/setup",
            missing.join("\n  ")
        ));
    }

    // 4. The libraries, checked: exactly the fmi3 functions.
    let model = ModelPackage {
        build_env: package.build_env,
        ..package.model
    };
    let mut libraries = Vec::new();
    for p in platforms {
        let path = cdylib::build(&tools, &root, &target_dir, p, &model)?;
        let data = std::fs::read(&path).map_err(|e| format!("reading {}: {e}", path.display()))?;
        let problems = binary::problems(p, &FMI3_FUNCTIONS, &data);
        if !problems.is_empty() {
            return Err(format!(
                "{} ({}) is not fit to ship as FMI 3.0:\n  {}",
                path.display(),
                fmi3_folder(p),
                problems.join("\n  ")
            ));
        }
        libraries.push((fmi3_archive_path(p, id), data));
    }

    // 5. The documentation.
    let binaries: Vec<String> = libraries.iter().map(|(name, _)| name.clone()).collect();
    let guid = fmi_layer::guid::guid_of::<S>();
    let archive = docs::Archive {
        reference_variables: &outputs,
        record_interval: de.step_size * package.model.record_every as f64,
        binaries: &binaries,
        guid: &guid,
    };
    let index_html = docs::render(info, package.doc_template, &archive)?;
    let extra = extra_docs(&root.join(package.model.docs_dir))?;

    // 6. The archive and the files next to it.
    let mut entries = vec![Entry::file("modelDescription.xml", xml.as_bytes())];
    for (name, data) in libraries {
        entries.push(Entry {
            name,
            data,
            executable: true,
        });
    }
    entries.push(Entry::file(
        "documentation/index.html",
        index_html.as_bytes(),
    ));
    for (name, data) in &extra {
        entries.push(Entry::file(format!("documentation/{name}"), data.clone()));
    }
    let files = [
        ("_ref.csv", &reference.csv),
        ("_ref.opt", &reference.opt),
        ("_in.csv", &reference.input_csv),
    ];
    for (suffix, text) in files {
        entries.push(Entry::file(format!("extra/{id}{suffix}"), text.as_bytes()));
    }
    let out_dir = target_dir.join("fmu");
    std::fs::create_dir_all(&out_dir)
        .map_err(|e| format!("creating {}: {e}", out_dir.display()))?;
    let fmu_path = out_dir.join(format!("{id}.fmu"));
    write_zip(&fmu_path, &entries)?;
    for (suffix, text) in files {
        let path = out_dir.join(format!("{id}{suffix}"));
        std::fs::write(&path, text).map_err(|e| format!("writing {}: {e}", path.display()))?;
    }
    Ok(fmu_path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::platforms::PLATFORMS;

    #[test]
    fn fmi3_folders_are_the_platform_tuples() {
        let folders: Vec<String> = PLATFORMS
            .iter()
            .map(|p| fmi3_archive_path(p, "m"))
            .collect();
        assert_eq!(
            folders,
            [
                "binaries/x86_64-linux/m.so",
                "binaries/x86_64-windows/m.dll",
                "binaries/aarch64-linux/m.so"
            ]
        );
    }

    #[test]
    fn every_platform_is_tested_for_fmi3_and_built() {
        let all = crate::parse_args(&[]).expect("no arguments");
        let chosen = fmi3_platforms(&all, false).expect("all");
        assert_eq!(chosen.len(), PLATFORMS.len());
        let win = crate::parse_args(&["--platforms".into(), "win64".into()]).expect("win64");
        assert_eq!(
            fmi3_platforms(&win, true).expect("win64")[0].folder,
            "win64"
        );
    }
}
