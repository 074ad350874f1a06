//! What the core needs of a version's state machine: [`Table`], the calling-sequence matrix
//! each face declares with [`state_machine!`](crate::machine::state_machine), and
//! [`Machine`], the version's facts around it (its special states, the calls the core
//! answers, how it names and stamps FMU states).
//!
//! The two state machines stay two tables behind these traits rather than one superset
//! table with ConfigurationMode: each is its standard's matrix verbatim (FMI 2.0's
//! StepInProgress/StepFailed/StepCanceled, FMI 3.0's ConfigurationMode and its calls of
//! other interface types), which the tests pin column by column, while all the core needs of
//! them is a handful of states and one lookup. A superset would carry every call and column
//! of both versions in each face's matrix and make the tests translate between them.

use crate::assign::CBoolean;
use crate::fmu_state_bytes::{self, LayerState, StateCode};
use crate::model::FmuModel;
use crate::variables::VarType;
use std::borrow::Cow;

/// A calling-sequence matrix: states, calls, their names and which call each state allows.
pub(crate) trait Table: Copy + Eq + 'static {
    /// The version's functions that act on an instance.
    type Call: Copy;
    fn state_name(self) -> &'static str;
    fn call_name(call: Self::Call) -> &'static str;
    fn allowed(call: Self::Call, state: Self) -> bool;
    /// Why this FMU does not support `call`, for a function of a capability or an interface
    /// type it declares absent.
    fn absent(call: Self::Call) -> Option<&'static str>;
    /// Whether some state allows `call`; a call no state allows and that has a reason
    /// ([`Table::absent`]) is refused with it in every state, before the state check.
    fn allowed_somewhere(call: Self::Call) -> bool;
}

/// What the core needs of a version's state machine; implemented by its state type.
pub(crate) trait Machine: Table + StateCode {
    const INSTANTIATED: Self;
    const ERROR: Self;
    const FATAL: Self;

    /// The C function that creates an instance, and what it calls the GUID, for the trace.
    const INSTANTIATE: &'static str;
    const TOKEN: &'static str;

    /// How the version spells an FMU state in its names and messages (`FMUstate`, `FMUState`).
    const FMU_STATE: &'static str;
    /// The version's names of the calls the core answers.
    const CALLS: Calls<Self::Call>;
    const INITIALIZATION_MODE: Self;
    /// The state initialization leaves the instance in, where it steps.
    const STEPPING: Self;
    const TERMINATED: Self;
    /// The call that sets the stop time, for the message of a step past it.
    const STOP_TIME_FROM: &'static str;

    /// Whether this is a state before initialization ends (instantiated, initialization
    /// mode), where a value is set if it has a start value; a state saved here is restored
    /// with `FmuModel::restore_before_initialization`.
    fn before_initialization(self) -> bool;

    /// Whether this is configuration mode (FMI 3.0), where only structural parameters can be
    /// set.
    #[inline(always)]
    fn configuring(self) -> bool {
        false
    }

    /// The version's C boolean as its getters write it and as its setters receive it.
    type GetBoolean: From<bool>;
    type SetBoolean: CBoolean;
    /// Whether the version adds the independent variable `time`, its value reference one past
    /// the table's last row (FMI 3.0).
    const TIME: bool;
    /// Whether the value calls pass one count for both arrays (FMI 2.0's `nvr`), so that
    /// there is no count to check.
    const ONE_COUNT: bool;
    /// The value calls' messages for a NULL array of value references, and of values.
    const NULL_VALUE_REFERENCES: &'static str;
    const NULL_VALUES: &'static str;
    /// The version's name of a variable type of the table.
    fn type_name(t: VarType) -> &'static str;

    /// What the FMU-state bytes store as their owner; it tells the versions' states apart.
    fn identity<M: FmuModel>() -> Cow<'static, str>;

    /// Checks `bytes` as a state of `M` saved by this version.
    fn decode<M: FmuModel>(bytes: &[u8]) -> Result<(LayerState<Self>, &[u8]), String> {
        fmu_state_bytes::decode(&Self::identity::<M>(), bytes)
    }
}

/// A version's calls the core answers itself, so that it can name them and check their state.
pub(crate) struct Calls<C> {
    pub(crate) set_debug_logging: C,
    pub(crate) exit_initialization_mode: C,
    pub(crate) terminate: C,
    pub(crate) reset: C,
    pub(crate) free_instance: C,
    pub(crate) get_fmu_state: C,
    pub(crate) set_fmu_state: C,
    pub(crate) free_fmu_state: C,
    pub(crate) serialized_fmu_state_size: C,
    pub(crate) serialize_fmu_state: C,
    pub(crate) deserialize_fmu_state: C,
}

/// Declares a version's state machine from its table: the state enum (one bit constant per
/// state, for the masks), and the call enum with one row per call, the states it is allowed
/// in, and for a function of a capability or an interface type the FMU declares absent
/// (`Call [REASON] => states`) why it is not supported. A call's C name is the version's
/// prefix and its variant (`fmi3` + `DoStep`). Both enums
/// get `ALL` (the tests walk the matrix), `name()`, and `Call::allowed_in`; the state type
/// implements [`Table`].
macro_rules! state_machine {
    (
        $(#[$state_meta:meta])*
        states $State:ident { $($(#[$one_state_meta:meta])* $state:ident = $BIT:ident,)+ }
        $(#[$call_meta:meta])*
        calls $Call:ident($prefix:literal) { $($call:ident $([$why:expr])? => $mask:expr,)+ }
    ) => {
        $(#[$state_meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub(crate) enum $State {
            $($(#[$one_state_meta])* $state,)+
        }

        $(const $BIT: u16 = 1 << $State::$state as u16;)+

        impl $State {
            #[cfg_attr(not(test), allow(dead_code))]
            pub(crate) const ALL: [$State; [$($State::$state),+].len()] = [$($State::$state),+];

            pub(crate) fn name(self) -> &'static str {
                match self {
                    $($State::$state => stringify!($state),)+
                }
            }

            fn bit(self) -> u16 {
                1 << (self as u16)
            }
        }

        $(#[$call_meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub(crate) enum $Call {
            $($call,)+
        }

        impl $Call {
            pub(crate) const ALL: [$Call; [$($Call::$call),+].len()] = [$($Call::$call),+];

            pub(crate) const fn name(self) -> &'static str {
                match self {
                    $($Call::$call => concat!($prefix, stringify!($call)),)+
                }
            }

            /// The call of C name `name`, for the functions generated from the version's
            /// list, which know their C names only; evaluated at compile time, where a name
            /// without a call fails the build.
            pub(crate) const fn named(name: &str) -> $Call {
                let mut i = 0;
                while i < Self::ALL.len() {
                    if ::fmi_sys::str_eq(Self::ALL[i].name(), name) {
                        return Self::ALL[i];
                    }
                    i += 1;
                }
                panic!("a function of the list has no call in the state machine")
            }

            // Inlined always, so that a call known where it is checked costs its state
            // check a constant, and one that is not (the values' functions) a table's load,
            // not a call.
            #[inline(always)]
            fn mask(self) -> u16 {
                match self {
                    $($Call::$call => $mask,)+
                }
            }

            #[inline(always)]
            pub(crate) fn allowed_in(self, state: $State) -> bool {
                self.mask() & state.bit() != 0
            }
        }

        impl $crate::machine::Table for $State {
            type Call = $Call;

            fn state_name(self) -> &'static str {
                self.name()
            }

            fn call_name(call: $Call) -> &'static str {
                call.name()
            }

            // Inlined always: the core's state check calls it on every C call.
            #[inline(always)]
            fn allowed(call: $Call, state: $State) -> bool {
                call.allowed_in(state)
            }

            fn absent(call: $Call) -> Option<&'static str> {
                match call {
                    $($Call::$call => None $(.or(Some($why)))?,)+
                }
            }

            fn allowed_somewhere(call: $Call) -> bool {
                call.mask() != 0
            }
        }
    };
}
pub(crate) use state_machine;
