//! What the call-sequence tables of FMI 2.0
//! ([`fmi2::machine`](crate::fmi2::machine)) and FMI 3.0
//! ([`fmi3::machine`](crate::fmi3::machine)) are made of: which instances
//! a function serves ([`Serves`]), and the macro `call_table!`, which
//! gives a call enum its methods over the table of its module.

use crate::interface::Interface;

/// Which instances a function serves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Serves {
    /// Both interfaces (the common functions: FMI 2.0 chapter 2, FMI 3.0
    /// chapter 2).
    Both,
    /// Instances of one interface only (Co-Simulation: FMI 2.0 chapter 4,
    /// FMI 3.0 chapter 4; Model Exchange: chapter 3 of both).
    Only(Interface),
}

/// The methods of a call enum `$call` over the `TABLE` of its module (one
/// row a call, in the order of the discriminants: the C name, the
/// interface it serves, its column of `$state`s), the constants its rows
/// are written with (`Y`, `N`, `BOTH`, `CS`, `ME`), and the check, when the
/// crate compiles, that row i is the call with discriminant i. The FMI 2.0
/// ([`Call`](crate::fmi2::machine::Call)) and FMI 3.0
/// ([`Call3`](crate::fmi3::machine::Call3)) tables share it.
macro_rules! call_table {
    ($call:ident, $state:ident) => {
        impl $call {
            /// The C name of the function, for messages.
            pub const fn name(self) -> &'static str {
                TABLE[self as usize].1
            }

            /// Which instances the function serves.
            pub const fn serves(self) -> $crate::call_table::Serves {
                TABLE[self as usize].2
            }

            /// Whether the function serves instances of `interface`.
            pub const fn serves_interface(self, interface: $crate::interface::Interface) -> bool {
                match self.serves() {
                    $crate::call_table::Serves::Both => true,
                    $crate::call_table::Serves::Only(i) => i as u8 == interface as u8,
                }
            }

            /// Whether this call is legal in `state` (the table's column; see
            #[doc = concat!("[`", stringify!($call), "::legal`]")]
            /// for an instance of a given interface).
            pub const fn allowed_in(self, state: $state) -> bool {
                TABLE[self as usize].3[state.index()]
            }

            /// Whether this call is legal on an instance of `interface` in `state`.
            pub const fn legal(
                self,
                interface: $crate::interface::Interface,
                state: $state,
            ) -> bool {
                self.serves_interface(interface) && self.allowed_in(state)
            }

            /// Every call, in the row order of [`TABLE`].
            pub fn all() -> impl Iterator<Item = $call> {
                TABLE.iter().map(|row| row.0)
            }
        }

        const Y: bool = true;
        const N: bool = false;
        const BOTH: $crate::call_table::Serves = $crate::call_table::Serves::Both;
        const CS: $crate::call_table::Serves =
            $crate::call_table::Serves::Only($crate::interface::Interface::CoSimulation);
        const ME: $crate::call_table::Serves =
            $crate::call_table::Serves::Only($crate::interface::Interface::ModelExchange);

        // Row i of the table is the call with discriminant i, so that
        // `name` and `allowed_in` can index it; checked when the crate compiles.
        const _: () = {
            let mut i = 0;
            while i < TABLE.len() {
                assert!(TABLE[i].0 as usize == i, "TABLE rows out of order");
                i += 1;
            }
        };
    };
}
pub(crate) use call_table;
