//! Packages fish_fmi3.fmu, the FMI 3.0 twin of fish.fmu: `cargo run
//! --release -p fmu --bin fish_fmi3 [-- --platforms linux64]` writes
//! `<target dir>/fmu/fish_fmi3.fmu` by the packager's one road
//! ([`fmu::package`]) in FMI 3.0: the same crate, model and table as
//! fish.fmu, its cdylib built with `FISH_FMI=3` so that it exports the
//! `fmi3*` functions. The modelIdentifier is `fish_fmi3`, not `fish3`, which
//! would read as the fish with three tail links (`fish3links.fmu`).

use std::process::ExitCode;

use fish::slave::FishSlave;
use fmu::{FmiVersion, ModelPackage};

/// fish_fmi3.fmu: fish.fmu's package (`fish-fmu`, library `libfish`, two
/// tail links, the reference result every 4th step), its own
/// documentation; its XML is generated only.
pub const FISH_FMI3: ModelPackage = ModelPackage {
    fmi: FmiVersion::Fmi3 {
        model_identifier: "fish_fmi3",
    },
    package: "fish-fmu",
    lib_name: "fish",
    committed_xml: None,
    build_env: &[("FISH_TAIL_LINKS", "2"), ("FISH_FMI", "3")],
    doc_template: include_str!("../../documentation_fmi3/index.html"),
    docs_dir: "fmu/documentation_fmi3",
    record_every: 4,
};

fn main() -> ExitCode {
    fmu::main::<FishSlave>(&FISH_FMI3)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fmi3_xml_names_the_fmi3_library_and_the_fmi2_guid() {
        let id = FISH_FMI3.fmi.model_identifier(&fish::table::MODEL_INFO);
        let xml = FISH_FMI3
            .fmi
            .model_description::<FishSlave>(id)
            .expect("no event indicators");
        assert!(xml.contains("fmiVersion=\"3.0\""));
        assert!(xml.contains("modelIdentifier=\"fish_fmi3\""));
        let guid = fmi_layer::guid::guid_of::<FishSlave>();
        assert!(xml.contains(&format!("instantiationToken=\"{guid}\"")));
        // Every variable of the table, and time.
        let n = fish::table::MODEL_INFO.variables.len();
        let elements = ["<Float64", "<Int32", "<Boolean", "<String"]
            .iter()
            .map(|e| xml.matches(e).count())
            .sum::<usize>();
        assert_eq!(elements, n + 1);
        assert!(xml.contains("name=\"time\""));
        assert!(xml.contains("causality=\"independent\""));
    }
}
