//! The generated operations: one fmi2 call each, with random and hostile arguments.

use super::*;

/// Which component a call goes to: the two instance slots, NULL, or zeroed memory.
pub(crate) type Slot = usize;
pub(crate) const NULL_SLOT: Slot = 2;
pub(crate) const ZEROED_SLOT: Slot = 3;

#[derive(Debug, Clone, Copy)]
pub(crate) enum Guid {
    /// The GUID of the binary's own modelDescription.xml.
    Own,
    /// The other FMU's GUID (the binary serves both, so this makes the other model).
    Other,
    Garbage,
    Null,
}

#[derive(Debug, Clone, Copy)]
pub(crate) enum Text {
    Good,
    Null,
    NotUtf8,
}

#[derive(Debug, Clone, Copy)]
pub(crate) enum Resources {
    Null,
    FileUri,
    Foreign,
    NotUtf8,
}

/// A value reference: one of the call's type, any variable, or a raw number.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Ref {
    /// One of the model's inputs (of the call's type, else any of that type).
    Input(usize),
    Typed(usize),
    Any(usize),
    Raw(u32),
}

#[derive(Debug, Clone, Copy)]
pub(crate) enum Real {
    Lit(f64),
    /// The variable's start value times this factor.
    Start(f64),
}

#[derive(Debug, Clone, Copy)]
pub(crate) enum Int {
    Lit(i32),
    Start,
}

/// A generated value for a fmi2SetXXX of type `TY`.
pub(crate) trait Settable: Copy {
    type Raw: Copy;
    const TY: Ty;
    /// The value passed, given the variable's start value.
    fn raw(self, start: f64) -> Self::Raw;
    /// Records a value the FMU took.
    fn store(snap: &mut Snap, vr: u32, raw: Self::Raw);
}

impl Settable for Real {
    type Raw = f64;
    const TY: Ty = Ty::Real;
    fn raw(self, start: f64) -> f64 {
        match self {
            Real::Lit(x) => x,
            Real::Start(factor) => factor * start,
        }
    }
    fn store(snap: &mut Snap, vr: u32, raw: f64) {
        snap.reals.insert(vr, raw);
    }
}

impl Settable for Int {
    type Raw = i32;
    const TY: Ty = Ty::Integer;
    fn raw(self, start: f64) -> i32 {
        match self {
            Int::Lit(n) => n,
            Int::Start => start as i32,
        }
    }
    fn store(snap: &mut Snap, vr: u32, raw: i32) {
        snap.ints.insert(vr, raw);
    }
}

/// fmi2Boolean values as they are (neither FMU has a Boolean variable to store them in).
impl Settable for i32 {
    type Raw = i32;
    const TY: Ty = Ty::Boolean;
    fn raw(self, _: f64) -> i32 {
        self
    }
    fn store(_: &mut Snap, _: u32, _: i32) {}
}

/// Array arguments: `n = 0` instead of the length, NULL instead of the arrays.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Arrays {
    pub(crate) zero: bool,
    pub(crate) null_refs: bool,
    pub(crate) null_values: bool,
}

#[derive(Debug, Clone, Copy)]
pub(crate) enum Time {
    Current,
    Plus(f64),
    Lit(f64),
}

#[derive(Debug, Clone, Copy)]
pub(crate) enum StateRef {
    /// One of this instance's live FMU states (NULL if it has none).
    Own(usize),
    /// One of the other slot's live states.
    OtherSlot(usize),
    /// Memory the FMU never handed out.
    Foreign,
    Null,
}

#[derive(Debug, Clone, Copy)]
pub(crate) enum Buffer {
    Exact,
    Short,
    Long,
    Null,
    NullSize,
}

#[derive(Debug, Clone)]
pub(crate) enum Blob {
    Stored(usize),
    Truncated(usize, usize),
    Flipped(usize, usize, u8),
    Garbage(Vec<u8>),
    Empty,
    NullBytes,
}

#[derive(Debug, Clone)]
pub(crate) enum Op {
    Instantiate {
        slot: Slot,
        binary: usize,
        guid: Guid,
        name: Text,
        kind: fmi2Type,
        null_functions: bool,
        resources: Resources,
        logging: bool,
    },
    Free(Slot),
    /// fmi2Reset, fmi2SetupExperiment(0), fmi2EnterInitializationMode,
    /// fmi2ExitInitializationMode: back to a running instance (each call checked).
    Reinit(Slot),
    DebugLogging {
        slot: Slot,
        on: bool,
        /// Index into CATEGORIES; beyond it an unknown name; None a NULL entry.
        categories: Vec<Option<usize>>,
        null_array: bool,
    },
    Setup {
        slot: Slot,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    },
    EnterInit(Slot),
    ExitInit(Slot),
    Terminate(Slot),
    Reset(Slot),
    SetReal(Slot, Vec<(Ref, Real)>, Arrays),
    GetReal(Slot, Vec<Ref>, Arrays),
    SetInteger(Slot, Vec<(Ref, Int)>, Arrays),
    GetInteger(Slot, Vec<Ref>, Arrays),
    SetBoolean(Slot, Vec<(Ref, i32)>, Arrays),
    GetBoolean(Slot, Vec<Ref>, Arrays),
    SetString(Slot, Vec<(Ref, Option<String>)>, Arrays),
    GetString(Slot, Vec<Ref>, Arrays),
    DoStep {
        slot: Slot,
        time: Time,
        step: f64,
    },
    CancelStep(Slot),
    /// fmi2Get{,Real,Integer,Boolean,String}Status (0..=4) with a status kind.
    Status {
        slot: Slot,
        function: u8,
        kind: fmi2StatusKind,
        null_value: bool,
    },
    GetState {
        slot: Slot,
        into: StateRef,
        null_pointer: bool,
    },
    SetState(Slot, StateRef),
    FreeState {
        slot: Slot,
        state: StateRef,
        null_pointer: bool,
    },
    Serialize {
        slot: Slot,
        state: StateRef,
        buffer: Buffer,
    },
    Deserialize {
        slot: Slot,
        blob: Blob,
        into: StateRef,
        null_pointer: bool,
        /// Then restore the state made (fmi2SetFMUstate), if one was.
        then_set: bool,
    },
    Directional {
        slot: Slot,
        unknowns: Vec<Ref>,
        knowns: Vec<(Ref, f64)>,
        arrays: Arrays,
    },
    InputDerivatives(Slot),
    OutputDerivatives(Slot),
}

impl Op {
    pub(crate) fn slot(&self) -> Slot {
        match *self {
            Op::Instantiate { slot, .. }
            | Op::DebugLogging { slot, .. }
            | Op::Setup { slot, .. }
            | Op::DoStep { slot, .. }
            | Op::Status { slot, .. }
            | Op::GetState { slot, .. }
            | Op::FreeState { slot, .. }
            | Op::Serialize { slot, .. }
            | Op::Deserialize { slot, .. }
            | Op::Directional { slot, .. } => slot,
            Op::Free(slot)
            | Op::Reinit(slot)
            | Op::EnterInit(slot)
            | Op::ExitInit(slot)
            | Op::Terminate(slot)
            | Op::Reset(slot)
            | Op::SetReal(slot, ..)
            | Op::GetReal(slot, ..)
            | Op::SetInteger(slot, ..)
            | Op::GetInteger(slot, ..)
            | Op::SetBoolean(slot, ..)
            | Op::GetBoolean(slot, ..)
            | Op::SetString(slot, ..)
            | Op::GetString(slot, ..)
            | Op::CancelStep(slot)
            | Op::SetState(slot, _)
            | Op::InputDerivatives(slot)
            | Op::OutputDerivatives(slot) => slot,
        }
    }

    /// The fmi2 function the statistics count this operation under.
    pub(crate) fn function(&self) -> &'static str {
        match self {
            Op::Instantiate { .. } => "fmi2Instantiate",
            Op::Free(_) => "fmi2FreeInstance",
            Op::Reinit(_) => "reset and initialize",
            Op::DebugLogging { .. } => "fmi2SetDebugLogging",
            Op::Setup { .. } => "fmi2SetupExperiment",
            Op::EnterInit(_) => "fmi2EnterInitializationMode",
            Op::ExitInit(_) => "fmi2ExitInitializationMode",
            Op::Terminate(_) => "fmi2Terminate",
            Op::Reset(_) => "fmi2Reset",
            Op::SetReal(..) => "fmi2SetReal",
            Op::GetReal(..) => "fmi2GetReal",
            Op::SetInteger(..) => "fmi2SetInteger",
            Op::GetInteger(..) => "fmi2GetInteger",
            Op::SetBoolean(..) => "fmi2SetBoolean",
            Op::GetBoolean(..) => "fmi2GetBoolean",
            Op::SetString(..) => "fmi2SetString",
            Op::GetString(..) => "fmi2GetString",
            Op::DoStep { .. } => "fmi2DoStep",
            Op::CancelStep(_) => "fmi2CancelStep",
            Op::Status { .. } => "fmi2Get*Status",
            Op::GetState { .. } => "fmi2GetFMUstate",
            Op::SetState(..) => "fmi2SetFMUstate",
            Op::FreeState { .. } => "fmi2FreeFMUstate",
            Op::Serialize { .. } => "fmi2Serialize*",
            Op::Deserialize { .. } => "fmi2DeSerializeFMUstate",
            Op::Directional { .. } => "fmi2GetDirectionalDerivative",
            Op::InputDerivatives(_) => "fmi2SetRealInputDerivatives",
            Op::OutputDerivatives(_) => "fmi2GetRealOutputDerivatives",
        }
    }
}

pub(crate) fn slot() -> impl Strategy<Value = Slot> {
    prop_oneof![8 => Just(0), 6 => Just(1), 1 => Just(NULL_SLOT), 1 => Just(ZEROED_SLOT)]
}

pub(crate) fn special_real() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(f64::MAX),
        Just(f64::MIN),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
        Just(1e300),
        Just(-1e-300),
    ]
}

pub(crate) fn real() -> impl Strategy<Value = Real> {
    prop_oneof![
        // Around the bearing's clearance (20 µm): inside, near and beyond it.
        4 => (-3e-5..3e-5f64).prop_map(Real::Lit),
        4 => prop_oneof![Just(1.0), Just(0.5), Just(2.0), Just(0.9), Just(-1.0), Just(0.0)]
            .prop_map(Real::Start),
        2 => (-1e3..1e3f64).prop_map(Real::Lit),
        2 => special_real().prop_map(Real::Lit),
        1 => any::<f64>().prop_map(Real::Lit),
    ]
}

pub(crate) fn int() -> impl Strategy<Value = Int> {
    prop_oneof![
        4 => (-1..7i32).prop_map(Int::Lit),
        4 => Just(Int::Start),
        1 => prop_oneof![
            Just(i32::MIN),
            Just(i32::MAX),
            Just(100_000),
            Just(100_001),
            Just(1_000_000_000),
        ]
        .prop_map(Int::Lit),
        1 => any::<i32>().prop_map(Int::Lit),
    ]
}

pub(crate) fn reference() -> impl Strategy<Value = Ref> {
    prop_oneof![
        6 => any::<usize>().prop_map(Ref::Input),
        6 => any::<usize>().prop_map(Ref::Typed),
        1 => any::<usize>().prop_map(Ref::Any),
        1 => prop_oneof![Just(0u32), Just(u32::MAX), any::<u32>()].prop_map(Ref::Raw),
    ]
}

pub(crate) fn arrays() -> impl Strategy<Value = Arrays> {
    (
        prop::bool::weighted(0.1),
        prop::bool::weighted(0.05),
        prop::bool::weighted(0.05),
    )
        .prop_map(|(zero, null_refs, null_values)| Arrays {
            zero,
            null_refs,
            null_values,
        })
}

pub(crate) fn state_ref() -> impl Strategy<Value = StateRef> {
    prop_oneof![
        6 => any::<usize>().prop_map(StateRef::Own),
        1 => any::<usize>().prop_map(StateRef::OtherSlot),
        1 => Just(StateRef::Foreign),
        1 => Just(StateRef::Null),
    ]
}

pub(crate) fn step_size() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => 1e-7..2e-3f64,
        2 => special_real(),
        1 => prop_oneof![Just(-1e-3), Just(1.0), Just(1e9), Just(1e-15)],
        1 => any::<f64>(),
    ]
}

pub(crate) fn instantiate(slot: Slot) -> impl Strategy<Value = Op> {
    let guid = prop_oneof![
        12 => Just(Guid::Own),
        3 => Just(Guid::Other),
        1 => Just(Guid::Garbage),
        1 => Just(Guid::Null),
    ];
    let text = prop_oneof![20 => Just(Text::Good), 1 => Just(Text::Null), 1 => Just(Text::NotUtf8)];
    let kind = prop_oneof![20 => Just(fmi2Type_fmi2CoSimulation), 1 => Just(fmi2Type_fmi2ModelExchange), 1 => Just(7)];
    let resources = prop_oneof![
        4 => Just(Resources::Null),
        4 => Just(Resources::FileUri),
        1 => Just(Resources::Foreign),
        1 => Just(Resources::NotUtf8),
    ];
    (
        0..2usize,
        guid,
        text,
        kind,
        prop::bool::weighted(0.03),
        resources,
        any::<bool>(),
    )
        .prop_map(
            move |(binary, guid, name, kind, null_functions, resources, logging)| Op::Instantiate {
                slot,
                binary,
                guid,
                name,
                kind,
                null_functions,
                resources,
                logging,
            },
        )
}

pub(crate) fn op() -> impl Strategy<Value = Op> {
    let values = || 0..6usize;
    prop_oneof![
        2 => (0..2usize).prop_flat_map(instantiate),
        1 => slot().prop_map(Op::Free),
        4 => slot().prop_map(Op::Reinit),
        1 => (slot(), any::<bool>(), vec(prop::option::weighted(0.95, 0..8usize), 0..3), prop::bool::weighted(0.1))
            .prop_map(|(slot, on, categories, null_array)| Op::DebugLogging { slot, on, categories, null_array }),
        3 => (
            slot(),
            prop::option::weighted(0.3, prop_oneof![Just(1e-6), special_real()]),
            prop_oneof![8 => Just(0.0), 1 => special_real(), 1 => -10.0..10.0f64],
            prop::option::weighted(0.3, prop_oneof![Just(1.0), Just(1e-4), special_real()]),
        )
            .prop_map(|(slot, tolerance, start, stop)| Op::Setup { slot, tolerance, start, stop }),
        2 => slot().prop_map(Op::EnterInit),
        2 => slot().prop_map(Op::ExitInit),
        1 => slot().prop_map(Op::Terminate),
        1 => slot().prop_map(Op::Reset),
        8 => (slot(), vec((reference(), real()), values()), arrays()).prop_map(|(s, v, a)| Op::SetReal(s, v, a)),
        5 => (slot(), vec(reference(), values()), arrays()).prop_map(|(s, v, a)| Op::GetReal(s, v, a)),
        3 => (slot(), vec((reference(), int()), values()), arrays()).prop_map(|(s, v, a)| Op::SetInteger(s, v, a)),
        2 => (slot(), vec(reference(), values()), arrays()).prop_map(|(s, v, a)| Op::GetInteger(s, v, a)),
        1 => (slot(), vec((reference(), any::<i32>()), 0..3), arrays()).prop_map(|(s, v, a)| Op::SetBoolean(s, v, a)),
        1 => (slot(), vec(reference(), 0..3), arrays()).prop_map(|(s, v, a)| Op::GetBoolean(s, v, a)),
        1 => (slot(), vec((reference(), prop::option::weighted(0.8, "[a-z%]{0,8}")), 0..3), arrays())
            .prop_map(|(s, v, a)| Op::SetString(s, v, a)),
        1 => (slot(), vec(reference(), 0..3), arrays()).prop_map(|(s, v, a)| Op::GetString(s, v, a)),
        10 => (
            slot(),
            prop_oneof![12 => Just(Time::Current), 1 => (-1.0..1.0f64).prop_map(Time::Plus), 1 => special_real().prop_map(Time::Lit)],
            step_size(),
        )
            .prop_map(|(slot, time, step)| Op::DoStep { slot, time, step }),
        1 => slot().prop_map(Op::CancelStep),
        1 => (slot(), 0..5u8, prop_oneof![0..5u32, Just(u32::MAX)], prop::bool::weighted(0.1))
            .prop_map(|(slot, function, kind, null_value)| Op::Status { slot, function, kind, null_value }),
        3 => (slot(), prop_oneof![3 => Just(StateRef::Null), 2 => state_ref()], prop::bool::weighted(0.05))
            .prop_map(|(slot, into, null_pointer)| Op::GetState { slot, into, null_pointer }),
        3 => (slot(), state_ref()).prop_map(|(s, r)| Op::SetState(s, r)),
        1 => (slot(), state_ref(), prop::bool::weighted(0.05))
            .prop_map(|(slot, state, null_pointer)| Op::FreeState { slot, state, null_pointer }),
        3 => (
            slot(),
            state_ref(),
            prop_oneof![6 => Just(Buffer::Exact), 1 => Just(Buffer::Short), 1 => Just(Buffer::Long), 1 => Just(Buffer::Null), 1 => Just(Buffer::NullSize)],
        )
            .prop_map(|(slot, state, buffer)| Op::Serialize { slot, state, buffer }),
        4 => (
            slot(),
            prop_oneof![
                5 => any::<usize>().prop_map(Blob::Stored),
                2 => (any::<usize>(), any::<usize>()).prop_map(|(i, n)| Blob::Truncated(i, n)),
                3 => (any::<usize>(), any::<usize>(), 0..8u8).prop_map(|(i, at, bit)| Blob::Flipped(i, at, bit)),
                1 => vec(any::<u8>(), 0..64).prop_map(Blob::Garbage),
                1 => Just(Blob::Empty),
                1 => Just(Blob::NullBytes),
            ],
            prop_oneof![4 => Just(StateRef::Null), 1 => state_ref()],
            prop::bool::weighted(0.05),
            prop::bool::weighted(0.6),
        )
            .prop_map(|(slot, blob, into, null_pointer, then_set)| Op::Deserialize { slot, blob, into, null_pointer, then_set }),
        2 => (
            slot(),
            vec(reference(), 0..4),
            vec((reference(), prop_oneof![4 => -10.0..10.0f64, 1 => special_real()]), 0..4),
            arrays(),
        )
            .prop_map(|(slot, unknowns, knowns, arrays)| Op::Directional { slot, unknowns, knowns, arrays }),
        1 => slot().prop_map(Op::InputDerivatives),
        1 => slot().prop_map(Op::OutputDerivatives),
    ]
}

/// One step of a sequence: an operation and whether the master then recovers (a
/// [`Op::Reinit`]) if the instance has gone to the Error state, so that sequences spend most
/// of their calls in the deeper states rather than stuck in Error.
pub(crate) type Step = (Op, bool);

/// A sequence starts with a good instance in each slot, often already initialized.
pub(crate) fn sequence(max_ops: usize) -> impl Strategy<Value = Vec<Step>> {
    let good = |slot: Slot| {
        (0..2usize, 0..2usize, any::<bool>(), any::<bool>()).prop_map(
            move |(binary, guid, logging, warm)| {
                let first = Op::Instantiate {
                    slot,
                    binary,
                    guid: [Guid::Own, Guid::Other][guid],
                    name: Text::Good,
                    kind: fmi2Type_fmi2CoSimulation,
                    null_functions: false,
                    resources: Resources::FileUri,
                    logging,
                };
                let mut ops = vec![(first, false)];
                if warm {
                    ops.push((Op::Reinit(slot), false));
                }
                // A saved and a serialized state to restore, corrupt and cross over later.
                let save = Op::GetState {
                    slot,
                    into: StateRef::Null,
                    null_pointer: false,
                };
                let serialize = Op::Serialize {
                    slot,
                    state: StateRef::Own(0),
                    buffer: Buffer::Exact,
                };
                ops.extend([(save, false), (serialize, false)]);
                ops
            },
        )
    };
    let steps = vec((op(), prop::bool::weighted(0.7)), 0..max_ops);
    (good(0), good(1), steps)
        .prop_map(|(first, second, rest)| first.into_iter().chain(second).chain(rest).collect())
}
