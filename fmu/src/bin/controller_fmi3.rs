//! Packages controller_fmi3.fmu, the FMI 3.0 twin of controller.fmu:
//! `cargo run --release -p fmu --bin controller_fmi3 [-- --platforms
//! linux64]`, by the packager's one road ([`fmu::package`]) in FMI 3.0:
//! the controller crate built with `CONTROLLER_FMI=3` exports the `fmi3*`
//! functions.

use std::process::ExitCode;

use controller::slave::ControllerSlave;
use fmu::{FmiVersion, ModelPackage};

/// controller_fmi3.fmu: controller.fmu's package and reference rows
/// (every 10th step), its own documentation; its XML is generated only.
pub const CONTROLLER_FMI3: ModelPackage = ModelPackage {
    fmi: FmiVersion::Fmi3 {
        model_identifier: "controller_fmi3",
    },
    package: "controller",
    lib_name: "controller",
    committed_xml: None,
    build_env: &[("CONTROLLER_FMI", "3")],
    doc_template: include_str!("../../../examples/controller/documentation_fmi3/index.html"),
    docs_dir: "examples/controller/documentation_fmi3",
    record_every: 10,
};

fn main() -> ExitCode {
    fmu::main::<ControllerSlave>(&CONTROLLER_FMI3)
}
