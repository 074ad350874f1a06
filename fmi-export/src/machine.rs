//! The one state machine of both versions: [`State`], the superset of FMI 2.0's and FMI
//! 3.0's Co-Simulation states, which the core moves between; [`Table`], the calling-sequence
//! matrix each face declares over it with [`state_machine!`](crate::machine::state_machine)
//! (its calls, the states it has and its names for them); and [`Machine`], the version's
//! facts around it (the calls the core answers, how it names and stamps FMU states).

use crate::assign::CBoolean;
use crate::fmu_state_bytes::{self, LayerState};
use crate::model::FmuModel;
use crate::variables::VarType;
use std::borrow::Cow;

/// Where an instance is in its life cycle, for both versions. Each version reaches only its
/// own states: FMI 2.0 never `ConfigurationMode`, FMI 3.0 never `StepInProgress`,
/// `StepFailed` or `StepCanceled`. `Error` and `Fatal` are ours (each face's table says what
/// they allow). The discriminant is the code the FMU-state bytes store.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub(crate) enum State {
    Instantiated,
    InitializationMode,
    /// Between steps: FMI 2.0's StepComplete, FMI 3.0's StepMode.
    StepMode,
    /// Only after an asynchronous fmi2DoStep returned fmi2Pending; this FMU is synchronous
    /// and never enters it, but FMI 2.0's matrix keeps the column so it stays the standard's.
    StepInProgress,
    /// Only after fmi2DoStep returned fmi2Discard, which this layer never answers.
    StepFailed,
    StepCanceled,
    Terminated,
    /// Entered by every call answered with an error.
    Error,
    /// Entered on a panic.
    Fatal,
    /// FMI 3.0's, between fmi3EnterConfigurationMode and fmi3ExitConfigurationMode.
    ConfigurationMode,
}

// One bit per state, for the faces' masks of the states a call is allowed in.
pub(crate) const INST: u16 = State::Instantiated.bit();
pub(crate) const INIT: u16 = State::InitializationMode.bit();
pub(crate) const STEP: u16 = State::StepMode.bit();
pub(crate) const BUSY: u16 = State::StepInProgress.bit();
pub(crate) const FAILED: u16 = State::StepFailed.bit();
pub(crate) const CANCELED: u16 = State::StepCanceled.bit();
pub(crate) const TERM: u16 = State::Terminated.bit();
pub(crate) const ERROR: u16 = State::Error.bit();
pub(crate) const FATAL: u16 = State::Fatal.bit();
pub(crate) const CONF: u16 = State::ConfigurationMode.bit();

impl State {
    /// Every state, in the order of their codes.
    pub(crate) const ALL: [State; 10] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepMode,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
        State::ConfigurationMode,
    ];

    #[inline(always)]
    pub(crate) const fn bit(self) -> u16 {
        1 << self as u16
    }

    /// Whether this is a state before initialization ends (instantiated, initialization
    /// mode), where a value is set if it has a start value; a state saved here is restored
    /// with `FmuModel::restore_before_initialization`.
    #[inline(always)]
    pub(crate) fn before_initialization(self) -> bool {
        matches!(self, State::Instantiated | State::InitializationMode)
    }

    /// The byte the FMU-state format stores: one table for both versions, so the byte means
    /// the same whichever wrote it.
    pub(crate) fn code(self) -> u8 {
        self as u8
    }

    pub(crate) fn from_code(code: u8) -> Option<State> {
        State::ALL.get(usize::from(code)).copied()
    }
}

/// A version's calling-sequence matrix over [`State`]: its calls, their names, its names of
/// the states and which call each state allows; implemented by the face's marker type.
pub(crate) trait Table: 'static {
    /// The version's functions that act on an instance.
    type Call: Copy;
    /// The core's states this version has.
    const STATES: &'static [State];
    /// Whether the version has configuration mode, known at compile time so that a version
    /// without it never asks for it.
    const CONFIGURES: bool = holds(Self::STATES, State::ConfigurationMode);
    fn state_name(state: State) -> &'static str;
    fn call_name(call: Self::Call) -> &'static str;
    fn allowed(call: Self::Call, state: State) -> bool;
    /// Why this FMU does not support `call`, for a function of a capability or an interface
    /// type it declares absent.
    fn absent(call: Self::Call) -> Option<&'static str>;
    /// Whether some state allows `call`; a call no state allows and that has a reason
    /// ([`Table::absent`]) is refused with it in every state, before the state check.
    fn allowed_somewhere(call: Self::Call) -> bool;
}

/// Whether `states` holds `state`, for [`Table::CONFIGURES`].
const fn holds(states: &[State], state: State) -> bool {
    matches!(states, [first, rest @ ..] if *first as u8 == state as u8 || holds(rest, state))
}

/// What the core needs of a version besides its matrix; implemented by the face's marker type.
pub(crate) trait Machine: Table {
    /// The C function that creates an instance, and what it calls the GUID, for the trace.
    const INSTANTIATE: &'static str;
    const TOKEN: &'static str;

    /// How the version spells an FMU state in its names and messages (`FMUstate`, `FMUState`).
    const FMU_STATE: &'static str;
    /// The version's names of the calls the core answers.
    const CALLS: Calls<Self::Call>;
    /// The call that sets the stop time, for the message of a step past it.
    const STOP_TIME_FROM: &'static str;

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
    fn decode<M: FmuModel>(bytes: &[u8]) -> Result<(LayerState, &[u8]), String> {
        fmu_state_bytes::decode(&Self::identity::<M>(), bytes, Self::savable)
    }

    /// Whether a state can be saved, and so restored, in `state`: where the version's
    /// GetFMUState is allowed.
    fn savable(state: State) -> bool {
        Self::allowed(Self::CALLS.get_fmu_state, state)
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

/// Declares a version's state machine: its marker type (`face`), the core states it has
/// (`states`, each under the version's own name where that differs: `StepMode =
/// "StepComplete"`), and the call enum with one row per call, the states it is allowed in,
/// and for a function of a capability or an interface type the FMU declares absent
/// (`Call [REASON] => states`) why it is not supported. A call's C name is the version's
/// prefix and its variant (`fmi3` + `DoStep`). The call enum gets `ALL` (the tests walk the
/// matrix), `name()` and `allowed_in`; the marker implements [`Table`].
macro_rules! state_machine {
    (
        $(#[$face_meta:meta])*
        face $Face:ident;
        states { $($state:ident $(= $state_name:literal)?,)+ }
        $(#[$call_meta:meta])*
        calls $Call:ident($prefix:literal) { $($call:ident $([$why:expr])? => $mask:expr,)+ }
    ) => {
        $(#[$face_meta])*
        pub(crate) struct $Face;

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
            pub(crate) fn allowed_in(self, state: State) -> bool {
                self.mask() & state.bit() != 0
            }
        }

        impl $crate::machine::Table for $Face {
            type Call = $Call;
            const STATES: &'static [State] = &[$(State::$state),+];

            fn state_name(state: State) -> &'static str {
                match state {
                    // the version's name where it gives one, else the core's
                    $(State::$state => [$($state_name,)? stringify!($state)][0],)+
                    // No call of this version leads there.
                    #[allow(unreachable_patterns)]
                    _ => "(a state of another FMI version)",
                }
            }

            fn call_name(call: $Call) -> &'static str {
                call.name()
            }

            // Inlined always: the core's state check calls it on every C call.
            #[inline(always)]
            fn allowed(call: $Call, state: State) -> bool {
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
