//! What the FMI version changes in an archive, for the packager's one road
//! ([`package`](crate::package)), which is the same for both otherwise:
//! - the modelIdentifier: FMI 2.0's is the table's; FMI 3.0's is given,
//!   because the FMI 3.0 library is another file than the FMI 2.0 one
//!   (`fish_fmi3.so` beside `fish.so`), the same crate built with the
//!   model's FMI 3.0 build environment (`FISH_FMI=3`);
//! - the XML: [`model_description_xml_of`], or
//!   [`model_description_fmi3_xml_of`] (generated only: the committed FMI
//!   2.0 XML stays the one source checked against drift, and both come
//!   from the same table);
//! - the functions the library must export, exactly: the `fmi2*` ones
//!   ([`fmi2_functions`]) or the 75 `fmi3*` ones ([`FMI3_FUNCTIONS`]);
//! - the folders under `binaries/`: FMI 2.0's (`linux64`, `win64`,
//!   `aarch64-linux`) or FMI 3.0's platform tuples (`x86_64-linux`,
//!   `x86_64-windows`, `aarch64-linux`), FMI 3.0 only where it is tested
//!   ([`FMI3_TESTED_PLATFORMS`]).

use fmi_layer::fmi2::fmi2_functions;
use fmi_layer::fmi2::model_description::model_description_xml_of;
use fmi_layer::fmi3::FMI3_FUNCTIONS;
use fmi_layer::fmi3::model_description::model_description_fmi3_xml_of;
use fmi_layer::model_exchange::info_of;
use fmi_layer::slave::Slave;
use fmi_layer::variables::ModelInfo;

use crate::Options;
use crate::platforms::Platform;

/// The platforms (by their FMI 2.0 folder) whose FMI 3.0 library is built
/// and tested on the platform: x86_64 Linux natively (fmpy, the Rust, C
/// and Python tests), x86_64 Windows under wine and aarch64 Linux under
/// qemu-user (tests/ffi_c_fmi3.rs runs the C importer tests/c/cosim3.c on
/// each and compares the outputs with x86_64 Linux's). A platform is
/// listed here only with such a test.
pub const FMI3_TESTED_PLATFORMS: &[&str] = &["linux64", "win64", "aarch64-linux"];

/// The FMI version of an archive.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    /// FMI 2.0: the library is named after the table's modelIdentifier.
    Fmi2,
    /// FMI 3.0, whose library is named after `model_identifier`.
    Fmi3 {
        /// The modelIdentifier of the FMI 3.0 archive (`fish_fmi3`).
        model_identifier: &'static str,
    },
}

impl FmiVersion {
    /// The version as the standard writes it, for messages.
    pub const fn name(self) -> &'static str {
        match self {
            FmiVersion::Fmi2 => "FMI 2.0",
            FmiVersion::Fmi3 { .. } => "FMI 3.0",
        }
    }

    /// The archive's modelIdentifier: the name of its libraries and of its
    /// `.fmu`.
    pub fn model_identifier(self, info: &ModelInfo) -> &'static str {
        match self {
            FmiVersion::Fmi2 => info.model_identifier,
            FmiVersion::Fmi3 { model_identifier } => model_identifier,
        }
    }

    /// The modelDescription.xml of model `S` in this version, whose
    /// modelIdentifier is `id`; an error for a model FMI 3.0's writer does
    /// not take.
    pub fn model_description<S: Slave>(self, id: &str) -> Result<String, String> {
        match self {
            FmiVersion::Fmi2 => Ok(model_description_xml_of::<S>()),
            FmiVersion::Fmi3 { .. } => {
                if info_of::<S>().is_some_and(|me| me.number_of_event_indicators > 0) {
                    return Err(format!(
                        "{id}: FMI 3.0 declares event indicators as variables (<EventIndicator>), \
                         which the table does not have; the FMI 3.0 writer takes models without them"
                    ));
                }
                Ok(model_description_fmi3_xml_of::<S>(id))
            }
        }
    }

    /// Exactly the functions the library of model `S` must export: FMI
    /// 2.0's 34 of Co-Simulation, and the 10 of Model Exchange too when
    /// the model offers it ([`Slave::MODEL_EXCHANGE`]); FMI 3.0's 75.
    pub fn exported_functions<S: Slave>(self) -> Vec<&'static str> {
        match self {
            FmiVersion::Fmi2 => fmi2_functions(S::MODEL_EXCHANGE.is_some()),
            FmiVersion::Fmi3 { .. } => FMI3_FUNCTIONS.to_vec(),
        }
    }

    /// The folder of platform `p` under `binaries/`: FMI 2.0's (section
    /// 2.1.1, see [`Platform::folder`]) or FMI 3.0's platform tuple
    /// (section 2.5.1.1).
    pub fn folder(self, p: &Platform) -> &'static str {
        match (self, p.folder) {
            (FmiVersion::Fmi2, folder) => folder,
            (FmiVersion::Fmi3 { .. }, "linux64") => "x86_64-linux",
            (FmiVersion::Fmi3 { .. }, "win64") => "x86_64-windows",
            (FmiVersion::Fmi3 { .. }, other) => other,
        }
    }

    /// The library's path in the archive: `binaries/<folder>/<id>.<ext>`.
    pub fn archive_path(self, p: &Platform, model_identifier: &str) -> String {
        format!(
            "binaries/{}/{}",
            self.folder(p),
            p.library_file(model_identifier)
        )
    }

    /// The platforms of `options` this version ships: every one for FMI
    /// 2.0; for FMI 3.0 only the tested ones, and an untested one named
    /// on the command line is an error.
    pub fn platforms(self, options: &Options) -> Result<Vec<&'static Platform>, String> {
        if self == FmiVersion::Fmi2 {
            return Ok(options.platforms.clone());
        }
        let mut out = Vec::new();
        for p in &options.platforms {
            if FMI3_TESTED_PLATFORMS.contains(&p.folder) {
                out.push(*p);
            } else if options.named {
                return Err(format!(
                    "{} ({}): no FMI 3.0 library is built for it, since none is tested there yet \
                     (the packager ships FMI 3.0 for {FMI3_TESTED_PLATFORMS:?})",
                    p.folder,
                    self.folder(p)
                ));
            }
        }
        if out.is_empty() {
            return Err("no platform left to build for FMI 3.0".into());
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::platforms::PLATFORMS;
    use fmi_layer::fmi2::{FMI2_FUNCTIONS, FMI2_ME_FUNCTIONS};
    use fmi_layer::testing::{CsOnlyLag, Lag};

    const FMI3: FmiVersion = FmiVersion::Fmi3 {
        model_identifier: "m_fmi3",
    };

    #[test]
    fn each_version_has_its_folders() {
        let paths = |fmi: FmiVersion| -> Vec<String> {
            PLATFORMS.iter().map(|p| fmi.archive_path(p, "m")).collect()
        };
        assert_eq!(
            paths(FmiVersion::Fmi2),
            [
                "binaries/linux64/m.so",
                "binaries/win64/m.dll",
                "binaries/aarch64-linux/m.so"
            ]
        );
        assert_eq!(
            paths(FMI3),
            [
                "binaries/x86_64-linux/m.so",
                "binaries/x86_64-windows/m.dll",
                "binaries/aarch64-linux/m.so"
            ]
        );
    }

    #[test]
    fn the_model_identifier_is_the_tables_or_the_fmi3_one() {
        let info = Lag::info();
        assert_eq!(
            FmiVersion::Fmi2.model_identifier(info),
            info.model_identifier
        );
        assert_eq!(FMI3.model_identifier(info), "m_fmi3");
    }

    #[test]
    fn every_platform_is_tested_for_fmi3_and_built() {
        let all = crate::parse_args(&[]).expect("no arguments");
        assert_eq!(FMI3.platforms(&all).expect("all").len(), PLATFORMS.len());
        let win = crate::parse_args(&["--platforms".into(), "win64".into()]).expect("win64");
        assert_eq!(FMI3.platforms(&win).expect("win64")[0].folder, "win64");
        assert_eq!(
            FmiVersion::Fmi2.platforms(&win).expect("win64"),
            win.platforms
        );
    }

    #[test]
    fn a_model_exports_the_co_simulation_set_or_all_of_fmi2() {
        let fmi2 = FmiVersion::Fmi2;
        assert_eq!(
            fmi2.exported_functions::<CsOnlyLag>(),
            FMI2_FUNCTIONS.to_vec()
        );
        let all = fmi2.exported_functions::<Lag>();
        assert_eq!(all.len(), 44);
        assert_eq!(all[..34], FMI2_FUNCTIONS);
        assert_eq!(all[34..], FMI2_ME_FUNCTIONS);
        assert_eq!(FMI3.exported_functions::<Lag>(), FMI3_FUNCTIONS.to_vec());
    }

    #[test]
    fn the_export_lists_are_the_standards() {
        // 34 distinct names, all fmi2; 75, all fmi3.
        for (list, prefix, count) in [
            (FMI2_FUNCTIONS.to_vec(), "fmi2", 34),
            (FMI3_FUNCTIONS.to_vec(), "fmi3", 75),
        ] {
            let mut names = list;
            names.sort();
            names.dedup();
            assert_eq!(names.len(), count, "{prefix}");
            assert!(names.iter().all(|n| n.starts_with(prefix)), "{prefix}");
        }
    }
}
