//! Packages fish.fmu: `cargo run --release -p fmu [-- --platforms ...]`
//! writes `<target dir>/fmu/fish.fmu` by the packager's one road
//! ([`fmu::package`]). With `--links n` (1 to 8) it packages the fish with
//! n tail links instead, `fish<n>links.fmu` (`--links 2` is fish.fmu).

use std::process::ExitCode;

use fish::slave::{FishSlave, FishSlaveOf};
use fish::table;
use fmu::{CommittedXml, FmiVersion, ModelPackage, Options};

/// fish.fmu: the root package's cdylib `libfish`, its generated XML at the
/// repository root, the documentation template and files of
/// `fmu/documentation/`, and the reference result every 4th step of 10 ms
/// (0.04 s): every output over 30 s in 751 rows, under the cross-check
/// tools' 1 MB and 1,000 samples (fmpy's cross-check report flags more), and
/// dense enough that fmpy's cross-check run of the archive passes (at
/// 0.05 s the start-up transient of the shaft power falls outside fmpy's
/// tolerance band).
pub const FISH: ModelPackage = ModelPackage {
    fmi: FmiVersion::Fmi2,
    package: "fish-fmu",
    lib_name: "fish",
    committed_xml: Some(CommittedXml {
        dir: ".",
        regenerate: "UPDATE_MODEL_DESCRIPTION=1 cargo test --release --test model_description",
    }),
    build_env: &[("FISH_TAIL_LINKS", "2"), ("FISH_FMI", "2")],
    doc_template: include_str!("../../documentation/index.html"),
    docs_dir: "fmu/documentation",
    record_every: 4,
};

/// The fish with another number of tail links: fish.fmu's package, built
/// with `FISH_TAIL_LINKS` = n, whose XML is generated only (the committed
/// one is fish.fmu's).
const fn with_links(build_env: &'static [(&'static str, &'static str)]) -> ModelPackage {
    ModelPackage {
        committed_xml: None,
        build_env,
        ..FISH
    }
}

/// Packages the fish with `links` tail links.
fn package(links: usize, options: &Options) -> Result<std::path::PathBuf, String> {
    macro_rules! by_links {
        ($($n:literal => $module:ident),*) => {
            match links {
                2 => fmu::package::<FishSlave>(&FISH, options),
                $($n => fmu::package::<FishSlaveOf<table::$module::Table>>(
                    &with_links(&[("FISH_TAIL_LINKS", stringify!($n)), ("FISH_FMI", "2")]),
                    options,
                ),)*
                n => Err(format!("--links {n}: the packager builds fish with 1 to 8 tail links")),
            }
        };
    }
    by_links!(1 => links1, 3 => links3, 4 => links4, 5 => links5, 6 => links6, 7 => links7, 8 => links8)
}

/// Takes `--links n` (or `--links=n`) out of the arguments: the number of
/// tail links (2 when absent) and the arguments left for
/// [`fmu::parse_args`].
fn links_arg(args: &[String]) -> Result<(usize, Vec<String>), String> {
    let mut links = 2;
    let mut rest = Vec::new();
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        let value = match arg.as_str() {
            "--links" => it
                .next()
                .ok_or("--links needs a number of tail links, 1 to 8")?,
            other => match other.strip_prefix("--links=") {
                Some(v) => v,
                None => {
                    rest.push(arg.clone());
                    continue;
                }
            },
        };
        links = value
            .parse()
            .map_err(|_| format!("--links {value:?}: a number of tail links, 1 to 8"))?;
    }
    Ok((links, rest))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    fmu::report(links_arg(&args).and_then(|(links, rest)| {
        fmu::parse_args(&rest).and_then(|options| package(links, &options))
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use fish::table::MODEL_INFO;
    use fmi_layer::fmi2::model_description::model_description_xml_of;
    use fmi_layer::guid::guid_of;
    use fmu::reference::{self, Reference};
    use fmu::{Contents, docs, fmu_entries, platforms::PLATFORMS};
    use std::io::{Cursor, Read};
    use std::path::Path;

    #[test]
    fn archive_names_and_content() {
        let outputs = reference::outputs(&MODEL_INFO);
        let contents = Contents {
            xml: model_description_xml_of::<FishSlave>(),
            index_html: docs::render(
                &MODEL_INFO,
                FISH.doc_template,
                &docs::Archive {
                    reference_variables: &outputs,
                    record_interval: 0.05,
                    binaries: &[],
                    guid: &guid_of::<FishSlave>(),
                },
            )
            .expect("renders"),
            extra_docs: vec![],
            reference: Reference {
                csv: "\"time\",\"x\"\n0,0\n".into(),
                opt: "StartTime,0\n".into(),
                input_csv: "\"time\",\"tbf\"\n0,1\n30,1\n".into(),
            },
        };
        let id = FISH.fmi.model_identifier(&MODEL_INFO);
        let libraries: Vec<_> = PLATFORMS
            .iter()
            .map(|p| {
                let data = format!("library for {}", p.folder).into_bytes();
                (FISH.fmi.archive_path(p, id), data)
            })
            .collect();
        let entries = fmu_entries(id, &contents, libraries);
        let bytes = fmu::archive::zip_bytes(&entries).expect("zips");
        let mut zip = zip::ZipArchive::new(Cursor::new(bytes)).expect("readable");
        let names: Vec<String> = zip
            .file_names()
            .map(|n| n.expect("utf-8 name").into_owned())
            .collect();
        assert_eq!(
            names,
            [
                "modelDescription.xml",
                "binaries/linux64/fish.so",
                "binaries/win64/fish.dll",
                "binaries/aarch64-linux/fish.so",
                "documentation/index.html",
                "extra/fish_ref.csv",
                "extra/fish_ref.opt",
                "extra/fish_in.csv",
            ]
        );
        let mut read = |name: &str| {
            let mut s = Vec::new();
            zip.by_name(name)
                .expect("entry")
                .read_to_end(&mut s)
                .expect("read");
            s
        };
        assert_eq!(read("modelDescription.xml"), contents.xml.as_bytes());
        assert_eq!(read("binaries/win64/fish.dll"), b"library for win64");
        assert_eq!(read("extra/fish_in.csv"), b"\"time\",\"tbf\"\n0,1\n30,1\n");
    }

    #[test]
    fn committed_model_description_is_current() {
        // The packager refuses to run otherwise; tests/model_description.rs
        // in the root package regenerates it.
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription.xml");
        let committed = std::fs::read_to_string(&path).expect("modelDescription.xml exists");
        assert!(
            committed == model_description_xml_of::<FishSlave>(),
            "modelDescription.xml is stale: {}",
            FISH.committed_xml.expect("committed").regenerate
        );
    }

    #[test]
    fn the_reference_result_fits_the_cross_check_rules() {
        // The whole default experiment, every output: under 1 MB per file,
        // the stop time recorded, every input in the input file.
        let outputs = reference::outputs(&MODEL_INFO);
        let r = reference::reference_run::<FishSlave>(&outputs, FISH.record_every)
            .expect("reference run");
        let quoted: Vec<String> = std::iter::once("time")
            .chain(outputs.iter().copied())
            .map(|n| format!("\"{n}\""))
            .collect();
        assert_eq!(r.csv.lines().next(), Some(quoted.join(",").as_str()));
        assert!(r.csv.len() < reference::MAX_FILE_BYTES, "{}", r.csv.len());
        let last = r.csv.lines().last().expect("rows");
        assert!(last.starts_with("30,"), "{last}");
        // 30 s / 0.04 s = 750 intervals: 751 rows and the header.
        assert_eq!(r.csv.lines().count(), 752);
        let header = r.input_csv.lines().next().expect("header");
        for input in ["tbf", "wavelength", "servo_voltage"] {
            assert!(header.contains(&format!("\"{input}\"")), "{header}");
        }
    }
}
