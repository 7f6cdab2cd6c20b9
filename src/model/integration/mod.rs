//! Integrators of an ODE y' = f(t, y) given as an
//! [`OdeSystem`](integrator::OdeSystem): fixed-step RK4 on a time grid
//! ([`integrator`]), the adaptive Dormand-Prince 5(4) ([`adaptive`]) and
//! 8(5,3) ([`dop853`]) and the linearly implicit Rosenbrock-W ROS34PW2
//! ([`rosenbrock`]), with the step-size control the adaptive ones share
//! ([`step_control`]). They know nothing of fish: their tests run them on
//! ODEs with known solutions.

pub mod adaptive;
pub mod dop853;
pub mod integrator;
pub mod rosenbrock;
pub mod step_control;
