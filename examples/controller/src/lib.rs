//! controller.fmu: the heading and speed autopilot of fish.fmu as a
//! Co-Simulation FMU of FMI 2.0 (and of FMI 3.0, controller_fmi3.fmu),
//! exported from the same generic layer as fish.fmu
//! (the `fmi-layer` crate), with no change to that layer: the proof that
//! the layer is generic.
//!
//! - [`autopilot`]: the control law, pure safe Rust (no FMI types).
//! - [`table`]: the variable table, bound to the fields it stands for.
//! - [`slave`]: the adapter to the layer.
//! - `exports`: the 34 `fmi2*` functions (or the 75 `fmi3*`), one macro
//!   call.
//!
//! Connected to fish.fmu (x, y, yaw from the fish; tbf, tail_offset to it),
//! it makes the fish follow up to eight waypoints: the SSP system built by
//! `python -m fishtools.system` and tested in python/tests/test_system.py.

pub mod autopilot;
pub mod slave;
pub mod table;

/// The C ABI of controller.so (FMI 2.0), or with `CONTROLLER_FMI=3`
/// (build.rs) of controller_fmi3.so (FMI 3.0).
pub mod exports {
    #[cfg(not(controller_fmi3))]
    fmi_layer::export_fmi2!(crate::slave::ControllerSlave);
    #[cfg(controller_fmi3)]
    fmi_layer::export_fmi3!(crate::slave::ControllerSlave);
}
