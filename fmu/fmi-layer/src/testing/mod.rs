//! What the layer's tests, and the tests of every model on it, need to act
//! as an importer, behind the feature `testing` (never in a packaged FMU):
//!
//! - [`lag`]: a small model for testing the layer without any real model
//!   (Co-Simulation and Model Exchange; [`CsOnlyLag`] the same without
//!   Model Exchange);
//! - [`recorder`]: a log sink that records messages;
//! - [`callbacks`](mod@callbacks): the importer's `fmi2CallbackFunctions`
//!   around a test logger;
//! - [`importer`]: an FMI 2.0 importer over the layer's generic C
//!   functions, with a logger that records what it receives;
//! - [`state_check`]: the check that a failed call never half-updates the
//!   state, which the fuzz driver and the hardening tests share;
//! - [`floats`]: the neighbours of a double, for values just outside a
//!   range.

pub mod callbacks;
pub mod floats;
#[cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]
pub mod importer;
pub mod lag;
pub mod recorder;
pub mod state_check;

pub use callbacks::{SixArgLogger, VariadicLogger, callbacks, callbacks_variadic, quiet_logger};
pub use lag::{CsOnlyLag, LAG_INFO, LAG_VARIABLES, Lag, LagVar, lag_exact};
pub use recorder::{Message, Recorder};
