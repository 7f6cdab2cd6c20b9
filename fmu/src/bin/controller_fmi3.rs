//! Packages controller_fmi3.fmu, the FMI 3.0 twin of controller.fmu:
//! `cargo run --release -p fmu --bin controller_fmi3 [-- --platforms
//! linux64]`, by the same FMI 3.0 road as fish_fmi3.fmu
//! ([`fmu::fmi3::package_fmi3`]): the controller crate built with
//! `CONTROLLER_FMI=3` exports the `fmi3*` functions.

use std::process::ExitCode;

use controller::slave::ControllerSlave;
use fmu::ModelPackage;
use fmu::fmi3::Fmi3Package;

/// controller_fmi3.fmu: controller.fmu's package and reference rows, its
/// own documentation.
pub const CONTROLLER_FMI3: Fmi3Package = Fmi3Package {
    model: ModelPackage {
        package: "controller",
        lib_name: "controller",
        dir: None,
        build_env: &[],
        regenerate_xml: "",
        doc_template: "",
        docs_dir: "examples/controller/documentation_fmi3",
        record_every: 10,
    },
    model_identifier: "controller_fmi3",
    build_env: &[("CONTROLLER_FMI", "3")],
    doc_template: include_str!("../../../examples/controller/documentation_fmi3/index.html"),
};

fn main() -> ExitCode {
    fmu::fmi3::main_fmi3::<ControllerSlave>(&CONTROLLER_FMI3)
}
