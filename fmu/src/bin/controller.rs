//! Packages controller.fmu, the autopilot exported from the same FMI layer
//! (examples/controller): `cargo run --release -p fmu --bin controller
//! [-- --platforms ...]`, by the same road as fish.fmu ([`fmu::package`]).

use std::process::ExitCode;

use controller::slave::ControllerSlave;
use fmu::{CommittedXml, FmiVersion, ModelPackage};

/// controller.fmu: the package `controller`, its generated XML and its
/// documentation template in examples/controller, and the reference result
/// every 10th step of 20 ms (0.2 s, two control periods): 601 rows over the
/// 120 s default experiment, under the cross-check tools' 1,000 samples.
pub const CONTROLLER: ModelPackage = ModelPackage {
    fmi: FmiVersion::Fmi2,
    package: "controller",
    lib_name: "controller",
    committed_xml: Some(CommittedXml {
        dir: "examples/controller",
        regenerate: "UPDATE_MODEL_DESCRIPTION=1 cargo test --release -p controller",
    }),
    build_env: &[("CONTROLLER_FMI", "2")],
    doc_template: include_str!("../../../examples/controller/documentation/index.html"),
    docs_dir: "examples/controller/documentation",
    record_every: 10,
};

fn main() -> ExitCode {
    fmu::main::<ControllerSlave>(&CONTROLLER)
}

#[cfg(test)]
mod tests {
    use super::*;
    use controller::table::MODEL_INFO;
    use fmi_layer::fmi2::model_description::model_description_xml;
    use fmu::{docs, reference};

    #[test]
    fn committed_model_description_is_current() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../examples/controller/modelDescription.xml");
        let committed = std::fs::read_to_string(&path).expect("XML exists");
        assert!(
            committed == model_description_xml(&MODEL_INFO),
            "examples/controller/modelDescription.xml is stale: {}",
            CONTROLLER.committed_xml.expect("committed").regenerate
        );
    }

    #[test]
    fn documentation_and_reference_come_from_the_table() {
        let outputs = reference::outputs(&MODEL_INFO);
        let archive = docs::Archive {
            reference_variables: &outputs,
            record_interval: 0.2,
            binaries: &[],
            guid: &fmi_layer::guid::guid(&MODEL_INFO),
        };
        let html = docs::render(&MODEL_INFO, CONTROLLER.doc_template, &archive).expect("renders");
        for v in MODEL_INFO.variables {
            assert!(
                html.contains(&format!("<code>{}</code>", v.name)),
                "{}",
                v.name
            );
        }
        let r = reference::reference_run::<ControllerSlave>(&outputs, CONTROLLER.record_every)
            .expect("reference run");
        let header = r.csv.lines().next().expect("header");
        for name in &outputs {
            assert!(header.contains(&format!("\"{name}\"")), "{header}");
        }
    }
}
