//! Property test of both FMUs' C ABI: random call sequences with random and hostile arguments,
//! each call checked against a reference model of the FMI 2.0 co-simulation state machine
//! (standard section 4.2.4; the layer's reading of it is in src/fmi2/instance.rs).
//!
//! The sequences mix two live instances (either FMU, made through either packaged binary), a
//! NULL component and a component pointing at zeroed memory. Arguments include calls in the
//! wrong state, NULL pointers where the standard allows them (zero-length arrays, a NULL
//! FMU state to free) and where it does not, unknown and wrong-type value references, NaN,
//! ±Inf, huge, negative and zero step sizes and inputs, eccentricities beyond the clearance,
//! bad and unknown parameters, FMU states of another instance, serialized states that are
//! truncated, bit-flipped, of the other FMU or plain garbage.
//!
//! Every call must return a valid fmi2Status, exactly the one the reference predicts where it
//! is determined (state-machine errors, argument checks, film collapse) and one of the possible
//! ones where it depends on the physics; values read back must be what was set (or restored)
//! and finite; an error, discard or warning must be logged (under a declared category, with a
//! "%s" format) unless the master switched that category off; nothing may panic, abort or
//! take longer than `LUBEJOINT_FUZZ_CALL_TIMEOUT_S` (default 20 s; a watchdog ends the
//! process with the call sequence when one does).
//!
//! Budget: `LUBEJOINT_FUZZ_CASES` sequences (default 10000, about 7 s in release: what
//! `cargo xtask test` runs) of up to `LUBEJOINT_FUZZ_OPS` random calls (default 48) after a
//! prologue that makes an instance in each slot; `LUBEJOINT_FUZZ_SEED` fixes the seed (else a
//! random one is printed, with the statistics); `LUBEJOINT_FUZZ_PHASES=1` also prints how often
//! each function was called in each state. A longer run:
//!
//! ```sh
//! LUBEJOINT_FUZZ_CASES=300000 cargo test --release --test fmi_fuzz -- --nocapture
//! ```

#[path = "../common/mod.rs"]
mod common;

use common::raw::{callbacks, status_name, RawFmu, Records};
use fmi::fmi2::binding::*;
use fmi::traits::FmiImport;
use proptest::collection::vec;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};
use std::collections::HashMap;
use std::ffi::{c_char, CString};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

// ============================================================== the FMUs' variable tables

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ty {
    Real,
    Integer,
    Boolean,
    String,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Causality {
    Parameter,
    Input,
    Output,
    Other,
}

#[derive(Debug, Clone)]
struct Var {
    name: String,
    vr: u32,
    ty: Ty,
    causality: Causality,
    start: Option<f64>,
}

/// What the reference needs from a modelDescription.xml, read with an independent parser.
struct Table {
    guid: String,
    vars: Vec<Var>,
    directional: bool,
}

/// The log categories, in the order the reference keeps their switches.
const CATEGORIES: [&str; 6] = [
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logAll",
];
const WARNING: usize = 1;
const DISCARD: usize = 2;
const ERROR: usize = 3;
const FATAL: usize = 4;

impl Table {
    fn parse(xml: &str) -> Self {
        let doc = roxmltree::Document::parse(xml).expect("modelDescription.xml parses");
        let root = doc.root_element();
        let declared: Vec<&str> = root
            .descendants()
            .filter(|n| n.has_tag_name("Category"))
            .filter_map(|n| n.attribute("name"))
            .collect();
        assert_eq!(declared, CATEGORIES, "the reference knows every category");
        let directional = root
            .children()
            .find(|n| n.has_tag_name("CoSimulation"))
            .and_then(|n| n.attribute("providesDirectionalDerivative"))
            == Some("true");
        let vars = root
            .descendants()
            .filter(|n| n.has_tag_name("ScalarVariable"))
            .map(|v| {
                let element = v.children().find(|n| n.is_element()).expect("type element");
                let ty = match element.tag_name().name() {
                    "Real" => Ty::Real,
                    "Integer" | "Enumeration" => Ty::Integer,
                    "Boolean" => Ty::Boolean,
                    _ => Ty::String,
                };
                let causality = match v.attribute("causality") {
                    Some("parameter") => Causality::Parameter,
                    Some("input") => Causality::Input,
                    Some("output") => Causality::Output,
                    _ => Causality::Other,
                };
                Var {
                    name: v.attribute("name").expect("name").to_owned(),
                    vr: v.attribute("valueReference").expect("vr").parse().unwrap(),
                    ty,
                    causality,
                    start: element.attribute("start").map(|s| s.parse().unwrap()),
                }
            })
            .collect();
        Self {
            guid: root.attribute("guid").expect("guid").to_owned(),
            vars,
            directional,
        }
    }

    fn of(&self, ty: Ty) -> impl Iterator<Item = &Var> {
        self.vars.iter().filter(move |v| v.ty == ty)
    }

    fn find(&self, ty: Ty, vr: u32) -> Option<&Var> {
        self.of(ty).find(|v| v.vr == vr)
    }

    /// The start value of `vr` (0 if it has none or does not exist).
    fn start(&self, ty: Ty, vr: u32) -> f64 {
        self.find(ty, vr).and_then(|v| v.start).unwrap_or(0.0)
    }

    fn vr(&self, name: &str) -> u32 {
        self.vars
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{name} declared"))
            .vr
    }
}

/// The two packaged FMUs (index 0 JournalBearing, 1 SliderCrank) and their tables.
struct World {
    fmus: [RawFmu; 2],
    tables: [Table; 2],
}

const BEARING: usize = 0;

// ============================================================== generated operations

/// Which component a call goes to: the two instance slots, NULL, or zeroed memory.
type Slot = usize;
const NULL_SLOT: Slot = 2;
const ZEROED_SLOT: Slot = 3;

#[derive(Debug, Clone, Copy)]
enum Guid {
    /// The GUID of the binary's own modelDescription.xml.
    Own,
    /// The other FMU's GUID (the binary serves both, so this makes the other model).
    Other,
    Garbage,
    Null,
}

#[derive(Debug, Clone, Copy)]
enum Text {
    Good,
    Null,
    NotUtf8,
}

#[derive(Debug, Clone, Copy)]
enum Resources {
    Null,
    FileUri,
    Foreign,
    NotUtf8,
}

/// A value reference: one of the call's type, any variable, or a raw number.
#[derive(Debug, Clone, Copy)]
enum Ref {
    /// One of the model's inputs (of the call's type, else any of that type).
    Input(usize),
    Typed(usize),
    Any(usize),
    Raw(u32),
}

#[derive(Debug, Clone, Copy)]
enum Real {
    Lit(f64),
    /// The variable's start value times this factor.
    Start(f64),
}

#[derive(Debug, Clone, Copy)]
enum Int {
    Lit(i32),
    Start,
}

/// A generated value for a fmi2SetXXX of type `TY`.
trait Settable: Copy {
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
struct Arrays {
    zero: bool,
    null_refs: bool,
    null_values: bool,
}

#[derive(Debug, Clone, Copy)]
enum Time {
    Current,
    Plus(f64),
    Lit(f64),
}

#[derive(Debug, Clone, Copy)]
enum StateRef {
    /// One of this instance's live FMU states (NULL if it has none).
    Own(usize),
    /// One of the other slot's live states.
    OtherSlot(usize),
    /// Memory the FMU never handed out.
    Foreign,
    Null,
}

#[derive(Debug, Clone, Copy)]
enum Buffer {
    Exact,
    Short,
    Long,
    Null,
    NullSize,
}

#[derive(Debug, Clone)]
enum Blob {
    Stored(usize),
    Truncated(usize, usize),
    Flipped(usize, usize, u8),
    Garbage(Vec<u8>),
    Empty,
    NullBytes,
}

#[derive(Debug, Clone)]
enum Op {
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
    fn slot(&self) -> Slot {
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
    fn function(&self) -> &'static str {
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

fn slot() -> impl Strategy<Value = Slot> {
    prop_oneof![8 => Just(0), 6 => Just(1), 1 => Just(NULL_SLOT), 1 => Just(ZEROED_SLOT)]
}

fn special_real() -> impl Strategy<Value = f64> {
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

fn real() -> impl Strategy<Value = Real> {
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

fn int() -> impl Strategy<Value = Int> {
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

fn reference() -> impl Strategy<Value = Ref> {
    prop_oneof![
        6 => any::<usize>().prop_map(Ref::Input),
        6 => any::<usize>().prop_map(Ref::Typed),
        1 => any::<usize>().prop_map(Ref::Any),
        1 => prop_oneof![Just(0u32), Just(u32::MAX), any::<u32>()].prop_map(Ref::Raw),
    ]
}

fn arrays() -> impl Strategy<Value = Arrays> {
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

fn state_ref() -> impl Strategy<Value = StateRef> {
    prop_oneof![
        6 => any::<usize>().prop_map(StateRef::Own),
        1 => any::<usize>().prop_map(StateRef::OtherSlot),
        1 => Just(StateRef::Foreign),
        1 => Just(StateRef::Null),
    ]
}

fn step_size() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => 1e-7..2e-3f64,
        2 => special_real(),
        1 => prop_oneof![Just(-1e-3), Just(1.0), Just(1e9), Just(1e-15)],
        1 => any::<f64>(),
    ]
}

fn instantiate(slot: Slot) -> impl Strategy<Value = Op> {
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

fn op() -> impl Strategy<Value = Op> {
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
type Step = (Op, bool);

/// A sequence starts with a good instance in each slot, often already initialized.
fn sequence(max_ops: usize) -> impl Strategy<Value = Vec<Step>> {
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

// ============================================================== the reference model

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    Instantiated,
    Initialization,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

use Phase::*;

const NOT_FATAL: &[Phase] = &[
    Instantiated,
    Initialization,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];
const READABLE: &[Phase] = &[Initialization, StepComplete, StepFailed, Terminated, Error];
const WRITABLE: &[Phase] = &[Instantiated, Initialization, StepComplete];
const STATUS_READABLE: &[Phase] = &[StepComplete, StepFailed, Terminated];

/// What an FMU state holds: the phase, the clock and every parameter and input.
#[derive(Debug, Clone)]
struct Snap {
    phase: Phase,
    time: f64,
    stop: Option<f64>,
    setup: bool,
    last_successful: f64,
    /// Passed exit of initialization (the SliderCrank has its mechanism then).
    initialized: bool,
    reals: HashMap<u32, f64>,
    ints: HashMap<u32, i32>,
}

impl Snap {
    fn fresh(table: &Table) -> Self {
        let mut snap = Snap {
            phase: Instantiated,
            time: 0.0,
            stop: None,
            setup: false,
            last_successful: 0.0,
            initialized: false,
            reals: HashMap::new(),
            ints: HashMap::new(),
        };
        for var in &table.vars {
            if let Some(start) = var.start {
                match var.ty {
                    Ty::Real => {
                        snap.reals.insert(var.vr, start);
                    }
                    Ty::Integer => {
                        snap.ints.insert(var.vr, start as i32);
                    }
                    _ => {}
                }
            }
        }
        snap
    }

    fn real(&self, table: &Table, name: &str) -> f64 {
        self.reals[&table.vr(name)]
    }

    fn int(&self, table: &Table, name: &str) -> i32 {
        self.ints[&table.vr(name)]
    }
}

/// How the physics answers: certainly, certainly not, or it depends on the numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Film {
    Yes,
    No,
    Maybe,
}

fn positive(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

fn within(x: f64, low: f64, high: f64) -> bool {
    (low..=high).contains(&x)
}

/// The bearing's parameters: None if one is invalid, else whether they are tame (a bearing
/// whose evaluation certainly succeeds at tame inputs, quickly).
fn bearing_parameters(t: &Table, s: &Snap) -> Option<bool> {
    let (d, l, c, mu) = (
        s.real(t, "D"),
        s.real(t, "L"),
        s.real(t, "c"),
        s.real(t, "mu"),
    );
    let model = s.int(t, "model");
    let rule = s.int(t, "quadrature");
    let points = s.int(t, "quadrature_points");
    let (n_theta, n_z) = (s.int(t, "n_theta"), s.int(t, "n_z"));
    let cavitation = s.int(t, "cavitation");
    let supply = s.int(t, "supply");
    let supply_pa = s.real(t, "supply_pressure");
    let grooves = s.int(t, "groove_count");
    let (groove_angle, groove_width) = (s.real(t, "groove_angle"), s.real(t, "groove_width"));
    // Every supply parameter is checked whichever supply is selected.
    let supply_valid = within(supply as f64, 1.0, 3.0)
        && supply_pa.is_finite()
        && supply_pa >= 0.0
        && within(grooves as f64, 1.0, 8.0)
        && groove_angle.is_finite()
        && groove_width > 0.0
        && groove_width < std::f64::consts::TAU / grooves as f64;
    let valid = supply_valid
        && [d, l, c, mu].into_iter().all(positive)
        && c < 0.5 * d
        && within(model as f64, 1.0, 4.0)
        && within(rule as f64, 1.0, 2.0)
        && within(cavitation as f64, 1.0, 2.0)
        && within(points as f64, 1.0, 100_000.0)
        && n_theta >= 4
        && n_z >= 4
        && {
            let m = (n_z as u64).div_ceil(2);
            (n_theta as u64) * m * (2 * m + 1) <= 100_000_000
        };
    valid.then(|| {
        within(d, 1e-3, 1.0)
            && within(l, 1e-4, 1.0)
            && within(c, 1e-7, 1e-3)
            && c <= 0.1 * d
            && within(mu, 1e-4, 10.0)
            && (model != 4 || n_theta * n_z <= 4096)
            && supply_pa <= 1e9
    })
}

/// Whether the bearing has a film at the current inputs.
fn bearing_film(t: &Table, s: &Snap) -> Film {
    let Some(tame) = bearing_parameters(t, s) else {
        return Film::No;
    };
    let [e_x, e_y, v_x, v_y, omega] =
        ["e_x", "e_y", "v_x", "v_y", "omega"].map(|name| s.real(t, name));
    if ![e_x, e_y, v_x, v_y, omega].iter().all(|x| x.is_finite()) {
        return Film::No;
    }
    let eps = e_x.hypot(e_y) / s.real(t, "c");
    if eps >= 1.0 + 1e-9 {
        return Film::No;
    }
    if tame && eps <= 0.95 && v_x.abs() <= 10.0 && v_y.abs() <= 10.0 && omega.abs() <= 1e4 {
        Film::Yes
    } else {
        Film::Maybe
    }
}

fn crank_parameters_valid(t: &Table, s: &Snap) -> bool {
    let r = |name| s.real(t, name);
    let (crank, rod, com) = (r("crank_length"), r("rod_length"), r("rod_com"));
    common::CRANK_POSITIVE
        .into_iter()
        .all(|name| positive(r(name)))
        && rod > crank
        && com.is_finite()
        && (0.0..=rod).contains(&com)
        && r("g").is_finite()
        && r("g") >= 0.0
        && r("crank_speed_0").is_finite()
        && positive(r("tolerance"))
        && r("tolerance") < 1.0
        && within(s.int(t, "gravity_direction") as f64, 1.0, 3.0)
        && within(s.int(t, "drive") as f64, 1.0, 2.0)
}

fn parameters_valid(which: usize, t: &Table, s: &Snap) -> bool {
    match which {
        BEARING => bearing_parameters(t, s).is_some(),
        _ => crank_parameters_valid(t, s),
    }
}

/// Can an output be read now?
fn output_readable(which: usize, t: &Table, s: &Snap) -> Film {
    match which {
        BEARING => bearing_film(t, s),
        // Before initialization the mechanism is at its initial state, which exists for
        // valid parameters and has finite outputs for tame ones; later it may have run out of
        // reach.
        _ if !s.initialized => {
            let tame = t
                .vars
                .iter()
                .filter(|v| v.causality == Causality::Parameter && v.ty == Ty::Real)
                .all(|v| s.reals[&v.vr].abs() <= 1e3);
            match (crank_parameters_valid(t, s), tame) {
                (false, _) => Film::No,
                (true, true) => Film::Yes,
                (true, false) => Film::Maybe,
            }
        }
        _ => Film::Maybe,
    }
}

/// The SliderCrank does at most this many internal steps in one fmi2DoStep, of at most
/// 1 ms each.
const CRANK_MAX_STEP_S: f64 = 100_000.0 * 1e-3;

/// Does a well-formed fmi2DoStep complete (Yes), discard (No) or either?
fn step_completes(which: usize, t: &Table, s: &Snap, step: f64) -> Film {
    match which {
        BEARING => bearing_film(t, s),
        _ => {
            let inputs_finite = t
                .vars
                .iter()
                .filter(|v| v.causality == Causality::Input)
                .all(|v| s.reals[&v.vr].is_finite());
            if !inputs_finite || step > CRANK_MAX_STEP_S {
                Film::No
            } else {
                Film::Maybe
            }
        }
    }
}

/// fmi2SetXXX: which variables may be set in which phase (all parameters are fixed).
fn may_set(var: &Var, phase: Phase) -> bool {
    match var.causality {
        Causality::Input => WRITABLE.contains(&phase),
        Causality::Parameter => matches!(phase, Instantiated | Initialization),
        _ => false,
    }
}

/// What a call allowed only in `phases` must answer when the gate is closed (Some), for an
/// instance in `phase` (None: unknown); None when it is open.
fn gate(phase: Option<Phase>, phases: &[Phase]) -> Option<Allowed> {
    match phase {
        None => Some(Allowed::any_valid()),
        Some(Fatal) => Some(Allowed::of(&[ERROR_STATUS, FATAL_STATUS])),
        Some(p) if !phases.contains(&p) => Some(Allowed::only(ERROR_STATUS)),
        Some(_) => None,
    }
}

/// The statuses a call may return.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Allowed(u8);

impl Allowed {
    const NONE: Allowed = Allowed(0);
    fn of(statuses: &[fmi2Status]) -> Self {
        Allowed(statuses.iter().fold(0, |bits, &s| bits | 1 << s))
    }
    fn only(status: fmi2Status) -> Self {
        Self::of(&[status])
    }
    fn with(self, status: fmi2Status) -> Self {
        Allowed(self.0 | 1 << status)
    }
    fn contains(self, status: fmi2Status) -> bool {
        status < 8 && self.0 & (1 << status) != 0
    }
    fn any_valid() -> Self {
        Self::of(&[
            fmi2Status_fmi2OK,
            fmi2Status_fmi2Warning,
            fmi2Status_fmi2Discard,
            fmi2Status_fmi2Error,
        ])
    }
}

const OK: fmi2Status = fmi2Status_fmi2OK;
const WARNING_STATUS: fmi2Status = fmi2Status_fmi2Warning;
const DISCARD_STATUS: fmi2Status = fmi2Status_fmi2Discard;
const ERROR_STATUS: fmi2Status = fmi2Status_fmi2Error;
const FATAL_STATUS: fmi2Status = fmi2Status_fmi2Fatal;

// ============================================================== running a sequence

/// One live instance and what the reference knows about it.
struct Instance {
    c: fmi2Component,
    /// The loaded binary that made it (its functions are called).
    binary: usize,
    /// The model its GUID chose.
    which: usize,
    /// None after restoring an FMU state whose bytes were corrupted: from then on only the
    /// status's validity is checked, until a reset or a known state is restored.
    snap: Option<Snap>,
    states: Vec<(fmi2FMUstate, Option<Snap>)>,
    logging: [bool; 6],
    records: Box<Records>,
}

/// A state pointer resolved for one call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Resolved {
    Null,
    /// Index into this instance's states.
    Own(usize),
    Alien,
}

struct Exec<'w> {
    world: &'w World,
    slots: [Option<Instance>; 2],
    /// Serialized states: the model they belong to, the bytes and what they hold.
    blobs: Vec<(usize, Vec<u8>, Snap)>,
    /// What the "zeroed memory" component points to; checked to stay zero.
    zeroed: Box<[u64; 64]>,
    resources: CString,
}

static STATS: Mutex<Option<Stats>> = Mutex::new(None);

#[derive(Default)]
struct Stats {
    sequences: u64,
    calls: u64,
    statuses: [u64; 6],
    functions: HashMap<&'static str, u64>,
    /// (function, phase before the call) -> calls, for judging how deep the sequences go.
    phases: HashMap<(&'static str, String), u64>,
    /// Deserialization of bit-flipped states: accepted, refused.
    flipped: [u64; 2],
}

/// The call running now, for the watchdog.
static RUNNING: Mutex<Option<(Instant, String)>> = Mutex::new(None);
static TRACE: Mutex<Vec<String>> = Mutex::new(Vec::new());

fn start_watchdog(limit: Duration) {
    static STARTED: OnceLock<()> = OnceLock::new();
    STARTED.get_or_init(|| {
        std::thread::spawn(move || loop {
            std::thread::sleep(Duration::from_millis(100));
            let running = RUNNING.lock().unwrap_or_else(|e| e.into_inner()).clone();
            if let Some((since, what)) = running {
                if since.elapsed() > limit {
                    let trace = TRACE.lock().unwrap_or_else(|e| e.into_inner()).join("\n  ");
                    eprintln!(
                        "fmi_fuzz: HANG: {what} has run for more than {limit:?}; sequence so \
                         far:\n  {trace}"
                    );
                    std::process::exit(3);
                }
            }
        });
    });
}

type Check = Result<(), String>;

fn fail<T>(message: String) -> Result<T, String> {
    Err(message)
}

/// An output argument, or NULL.
fn out<T>(null: bool, value: &mut T) -> *mut T {
    if null {
        std::ptr::null_mut()
    } else {
        value
    }
}

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

impl<'w> Exec<'w> {
    fn new(world: &'w World) -> Self {
        let resources = world.fmus[0].import.canonical_resource_path_string();
        Self {
            world,
            slots: [None, None],
            blobs: Vec::new(),
            zeroed: Box::new([0; 64]),
            resources: CString::new(resources).unwrap(),
        }
    }

    fn run(&mut self, steps: &[Step]) -> Check {
        TRACE.lock().unwrap().clear();
        for (i, (op, recover)) in steps.iter().enumerate() {
            self.run_one(i, op)?;
            let slot = op.slot();
            let in_error = slot < 2
                && self.slots[slot]
                    .as_ref()
                    .and_then(|instance| instance.snap.as_ref())
                    .is_some_and(|snap| snap.phase == Error);
            if *recover && in_error {
                self.run_one(i, &Op::Reinit(slot))?;
            }
        }
        Ok(())
    }

    fn run_one(&mut self, i: usize, op: &Op) -> Check {
        TRACE.lock().unwrap().push(format!("{i}: {op:?}"));
        let phase = match op.slot() {
            slot @ (0 | 1) => match &self.slots[slot] {
                Some(instance) => format!("{:?}", instance.snap.as_ref().map(|s| s.phase)),
                None => "empty".into(),
            },
            _ => "pseudo".into(),
        };
        if let Some(stats) = STATS.lock().unwrap().as_mut() {
            *stats.phases.entry((op.function(), phase)).or_default() += 1;
        }
        *RUNNING.lock().unwrap() = Some((Instant::now(), format!("call {i} {op:?}")));
        let result = self.apply(op);
        *RUNNING.lock().unwrap() = None;
        if let Some(stats) = STATS.lock().unwrap().as_mut() {
            *stats.functions.entry(op.function()).or_default() += 1;
        }
        result.map_err(|m| format!("call {i} {op:?}: {m}"))?;
        if self.zeroed.iter().any(|&word| word != 0) {
            return fail(format!("call {i} {op:?} wrote to a foreign component"));
        }
        Ok(())
    }

    /// Counts one fmi2 call and its status (None: fmi2FreeInstance, which returns nothing).
    fn count(status: Option<fmi2Status>) {
        if let Some(stats) = STATS.lock().unwrap().as_mut() {
            stats.calls += 1;
            if let Some(status) = status {
                stats.statuses[(status as usize).min(5)] += 1;
            }
        }
    }

    /// The component of `slot` and, for a live one, its model's table.
    fn component(&self, slot: Slot) -> fmi2Component {
        match slot {
            0 | 1 => self.slots[slot]
                .as_ref()
                .map_or(std::ptr::null_mut(), |i| i.c),
            NULL_SLOT => std::ptr::null_mut(),
            _ => self.zeroed.as_ptr() as fmi2Component,
        }
    }

    /// The binary to call for `slot` (a dead slot's calls go to the bearing's).
    fn lib(&self, slot: Slot) -> &'w Fmi2Binding {
        let binary = match slot {
            0 | 1 => self.slots[slot].as_ref().map_or(0, |i| i.binary),
            _ => 0,
        };
        &self.world.fmus[binary].lib
    }

    fn table(&self, slot: Slot) -> &'w Table {
        let which = match slot {
            0 | 1 => self.slots[slot].as_ref().map_or(BEARING, |i| i.which),
            _ => BEARING,
        };
        &self.world.tables[which]
    }

    fn resolve_ref(&self, slot: Slot, ty: Ty, r: Ref) -> u32 {
        let table = self.table(slot);
        match r {
            Ref::Input(i) => {
                let inputs: Vec<&Var> = table
                    .of(ty)
                    .filter(|v| v.causality == Causality::Input)
                    .collect();
                if inputs.is_empty() {
                    self.resolve_ref(slot, ty, Ref::Typed(i))
                } else {
                    inputs[i % inputs.len()].vr
                }
            }
            Ref::Typed(i) => {
                let typed: Vec<&Var> = table.of(ty).collect();
                if typed.is_empty() {
                    i as u32
                } else {
                    typed[i % typed.len()].vr
                }
            }
            Ref::Any(i) => table.vars[i % table.vars.len()].vr,
            Ref::Raw(vr) => vr,
        }
    }

    /// The reference's phase of the instance in `slot` (None: no instance, or unknown).
    fn phase(&self, slot: Slot) -> Option<Phase> {
        let instance = self.slots.get(slot)?.as_ref()?;
        instance.snap.as_ref().map(|s| s.phase)
    }

    fn gate(&self, slot: Slot, phases: &[Phase]) -> Option<Allowed> {
        gate(self.phase(slot), phases)
    }

    fn resolve_refs<'r>(
        &self,
        slot: Slot,
        ty: Ty,
        refs: impl IntoIterator<Item = &'r Ref>,
    ) -> Vec<u32> {
        refs.into_iter()
            .map(|&r| self.resolve_ref(slot, ty, r))
            .collect()
    }

    fn resolve_state(&self, slot: Slot, r: StateRef) -> (fmi2FMUstate, Resolved) {
        let own = |s: Slot| self.slots.get(s).and_then(Option::as_ref);
        match r {
            StateRef::Own(i) => match own(slot) {
                Some(instance) if !instance.states.is_empty() => {
                    let i = i % instance.states.len();
                    (instance.states[i].0, Resolved::Own(i))
                }
                _ => (std::ptr::null_mut(), Resolved::Null),
            },
            StateRef::OtherSlot(i) => match own(1 - slot.min(1)) {
                Some(other) if !other.states.is_empty() && slot < 2 => {
                    (other.states[i % other.states.len()].0, Resolved::Alien)
                }
                _ => (std::ptr::null_mut(), Resolved::Null),
            },
            StateRef::Foreign => (self.zeroed[8..].as_ptr() as fmi2FMUstate, Resolved::Alien),
            StateRef::Null => (std::ptr::null_mut(), Resolved::Null),
        }
    }

    /// Records the state `func` made or overwrote: (how its target resolved, the pointer
    /// passed in, the pointer handed back), holding `snap`.
    fn adopt_state(
        &mut self,
        slot: Slot,
        (resolved, existing, pointer): (Resolved, fmi2FMUstate, fmi2FMUstate),
        snap: Option<Snap>,
        func: &str,
    ) -> Check {
        let instance = self.slots[slot].as_mut().unwrap();
        match resolved {
            Resolved::Own(i) if pointer == existing => instance.states[i].1 = snap,
            Resolved::Own(_) => return fail(format!("{func} moved an existing state")),
            _ if pointer.is_null() || instance.states.iter().any(|s| s.0 == pointer) => {
                return fail(format!("{func} returned {pointer:?}"));
            }
            _ => instance.states.push((pointer, snap)),
        }
        Ok(())
    }

    /// Checks a status against what a component that is not a live instance must answer.
    fn check_dead(slot: Slot, status: fmi2Status) -> Check {
        Self::count(Some(status));
        if status == ERROR_STATUS {
            Ok(())
        } else {
            fail(format!(
                "a call on {} returned {}, expected fmi2Error",
                ["", "", "a NULL component", "a foreign component"][slot.min(3)],
                status_name(status)
            ))
        }
    }

    fn apply(&mut self, op: &Op) -> Check {
        match *op {
            Op::Instantiate { .. } => return self.instantiate(op),
            Op::Reinit(slot) => {
                let setup = Op::Setup {
                    slot,
                    tolerance: None,
                    start: 0.0,
                    stop: None,
                };
                for part in [
                    Op::Reset(slot),
                    setup,
                    Op::EnterInit(slot),
                    Op::ExitInit(slot),
                ] {
                    self.apply(&part)
                        .map_err(|m| format!("{} of {op:?}: {m}", part.function()))?;
                }
                return Ok(());
            }
            Op::Deserialize {
                slot,
                then_set: true,
                ..
            } if slot < 2 => {
                let states = |exec: &Self| exec.slots[slot].as_ref().map_or(0, |i| i.states.len());
                let before = states(self);
                self.apply_one(op)?;
                let after = states(self);
                if after > before {
                    return self.apply_one(&Op::SetState(slot, StateRef::Own(after - 1)));
                }
                return Ok(());
            }
            _ => {}
        }
        self.apply_one(op)
    }

    /// One fmi2 call, checked.
    fn apply_one(&mut self, op: &Op) -> Check {
        let slot = op.slot();
        let live = slot < 2 && self.slots[slot].is_some();
        let before = if live {
            self.slots[slot]
                .as_ref()
                .unwrap()
                .records
                .lock()
                .unwrap()
                .len()
        } else {
            0
        };
        let (status, allowed) = match self.call(op, live)? {
            Some(outcome) => outcome,
            None => return Ok(()), // fmi2FreeInstance: nothing returned
        };
        if !live {
            return Self::check_dead(slot, status);
        }
        Self::count(Some(status));
        let instance = self.slots[slot].as_mut().unwrap();
        if !allowed.contains(status) {
            return fail(format!(
                "returned {} (phase {:?}), allowed {:?}",
                status_name(status),
                instance.snap.as_ref().map(|s| s.phase),
                allowed
            ));
        }
        if status == ERROR_STATUS || status == FATAL_STATUS {
            if let Some(snap) = instance.snap.as_mut() {
                if snap.phase != Fatal {
                    snap.phase = if status == FATAL_STATUS { Fatal } else { Error };
                }
            }
        }
        check_log(instance, before, status)
    }

    /// Makes the call; returns its status and what the reference allows (None for a call
    /// that returns nothing).
    fn call(&mut self, op: &Op, live: bool) -> Result<Option<(fmi2Status, Allowed)>, String> {
        let slot = op.slot();
        let c = self.component(slot);
        let lib = self.lib(slot);
        let table = self.table(slot);
        let which = if live {
            self.slots[slot].as_ref().unwrap().which
        } else {
            BEARING
        };
        // The reference's view of the phase, for the state-machine gates.
        let phase = self.phase(slot);
        let known = phase.is_some();
        // What a call gated on `phases` must answer when the gate is closed (Some) or open.
        let gate = |phases: &[Phase]| gate(phase, phases);
        let error = Allowed::only(ERROR_STATUS);
        // SAFETY (for every call below): `c` is NULL, zeroed memory, or a live instance of
        // `lib`; every array holds the length passed with it.
        let outcome = unsafe {
            match op {
                Op::Instantiate { .. } | Op::Reinit(_) => unreachable!("handled by `apply`"),
                Op::Free(_) => {
                    lib.fmi2FreeInstance(c);
                    Self::count(None);
                    if live {
                        // States are freed with the instance; then the logger's target.
                        self.slots[slot] = None;
                    }
                    return Ok(None);
                }
                Op::DebugLogging {
                    on,
                    categories,
                    null_array,
                    ..
                } => {
                    let names: Vec<Option<CString>> = categories
                        .iter()
                        .map(|c| {
                            c.map(|i| {
                                CString::new(CATEGORIES.get(i).copied().unwrap_or("logBogus"))
                                    .unwrap()
                            })
                        })
                        .collect();
                    let pointers: Vec<fmi2String> = names
                        .iter()
                        .map(|n| n.as_ref().map_or(std::ptr::null(), |n| n.as_ptr()))
                        .collect();
                    let array = if *null_array {
                        std::ptr::null()
                    } else {
                        pointers.as_ptr()
                    };
                    let status = lib.fmi2SetDebugLogging(c, i32::from(*on), pointers.len(), array);
                    let bad_array = (*null_array && !pointers.is_empty())
                        || categories.iter().any(|c| c.is_none());
                    let unknown = categories.iter().flatten().any(|&i| i >= CATEGORIES.len());
                    let allowed = if bad_array {
                        error
                    } else {
                        gate(NOT_FATAL).unwrap_or(if unknown { error } else { Allowed::only(OK) })
                    };
                    // The switches are the instance's, not part of an FMU state.
                    if status == OK && live && !bad_array && !unknown {
                        let instance = self.slots[slot].as_mut().unwrap();
                        let indices: Vec<usize> = categories.iter().flatten().copied().collect();
                        if indices.is_empty() || indices.contains(&5) {
                            instance.logging = [*on; 6];
                        }
                        for i in indices {
                            instance.logging[i] = *on;
                        }
                    }
                    (status, allowed)
                }
                Op::Setup {
                    tolerance,
                    start,
                    stop,
                    ..
                } => {
                    let status = lib.fmi2SetupExperiment(
                        c,
                        i32::from(tolerance.is_some()),
                        tolerance.unwrap_or(0.0),
                        *start,
                        i32::from(stop.is_some()),
                        stop.unwrap_or(0.0),
                    );
                    let allowed = gate(&[Instantiated]).unwrap_or_else(|| {
                        let bad_stop = stop.is_some_and(|s| s.is_nan() || s < *start);
                        if !start.is_finite() || bad_stop {
                            error
                        } else {
                            Allowed::only(OK)
                        }
                    });
                    if status == OK && known {
                        let snap = self.snap(slot);
                        snap.setup = true;
                        snap.time = *start;
                        snap.last_successful = *start;
                        snap.stop = *stop;
                    }
                    (status, allowed)
                }
                Op::EnterInit(_) => {
                    let status = lib.fmi2EnterInitializationMode(c);
                    let allowed = gate(&[Instantiated]).unwrap_or_else(|| {
                        let setup = self.slots[slot]
                            .as_ref()
                            .unwrap()
                            .snap
                            .as_ref()
                            .unwrap()
                            .setup;
                        Allowed::only(if setup { OK } else { WARNING_STATUS })
                    });
                    if (status == OK || status == WARNING_STATUS) && known {
                        self.snap(slot).phase = Initialization;
                    }
                    (status, allowed)
                }
                Op::ExitInit(_) => {
                    let status = lib.fmi2ExitInitializationMode(c);
                    let allowed = gate(&[Initialization]).unwrap_or_else(|| {
                        let snap = self.slots[slot].as_ref().unwrap().snap.as_ref().unwrap();
                        Allowed::only(if parameters_valid(which, table, snap) {
                            OK
                        } else {
                            ERROR_STATUS
                        })
                    });
                    if status == OK && known {
                        let snap = self.snap(slot);
                        snap.phase = StepComplete;
                        snap.initialized = true;
                    }
                    (status, allowed)
                }
                Op::Terminate(_) => {
                    let status = lib.fmi2Terminate(c);
                    let allowed = gate(&[StepComplete, StepFailed]).unwrap_or(Allowed::only(OK));
                    if status == OK && known {
                        self.snap(slot).phase = Terminated;
                    }
                    (status, allowed)
                }
                Op::Reset(_) => {
                    let status = lib.fmi2Reset(c);
                    let allowed = match phase {
                        None => Allowed::any_valid(),
                        Some(Fatal) => Allowed::of(&[ERROR_STATUS, FATAL_STATUS]),
                        _ => Allowed::only(OK),
                    };
                    if status == OK && live {
                        self.slots[slot].as_mut().unwrap().snap = Some(Snap::fresh(table));
                    }
                    (status, allowed)
                }
                Op::SetReal(_, pairs, arrays) => {
                    let call = |n, vrs, values| lib.fmi2SetReal(c, vrs, n, values);
                    self.set_values(slot, pairs, arrays, call)
                }
                Op::SetInteger(_, pairs, arrays) => {
                    let call = |n, vrs, values| lib.fmi2SetInteger(c, vrs, n, values);
                    self.set_values(slot, pairs, arrays, call)
                }
                Op::SetBoolean(_, pairs, arrays) => {
                    let call = |n, vrs, values| lib.fmi2SetBoolean(c, vrs, n, values);
                    self.set_values(slot, pairs, arrays, call)
                }
                Op::SetString(_, pairs, arrays) => {
                    let vrs = self.resolve_refs(slot, Ty::String, pairs.iter().map(|p| &p.0));
                    let strings: Vec<Option<CString>> = pairs
                        .iter()
                        .map(|(_, s)| s.as_ref().map(|s| CString::new(s.as_str()).unwrap()))
                        .collect();
                    let pointers: Vec<fmi2String> = strings
                        .iter()
                        .map(|s| s.as_ref().map_or(std::ptr::null(), |s| s.as_ptr()))
                        .collect();
                    let call = |n, vrs, values| lib.fmi2SetString(c, vrs, n, values);
                    let (status, allowed) = self.set_call(
                        slot,
                        Ty::String,
                        arrays,
                        &vrs,
                        &pointers,
                        call,
                        |_, _, _| {},
                    );
                    // A NULL string in well-formed arrays is refused before anything else.
                    let null_string = !(arrays.zero || arrays.null_refs || arrays.null_values)
                        && strings.iter().any(Option::is_none);
                    (status, if null_string { error } else { allowed })
                }
                Op::GetReal(_, refs, arrays) => {
                    let vrs = self.resolve_refs(slot, Ty::Real, refs);
                    let call = |n, vrs, out| lib.fmi2GetReal(c, vrs, n, out);
                    let sentinel = f64::from_bits(0x7ff8_dead_beef_0001);
                    let (status, allowed, out) =
                        self.get_call(slot, Ty::Real, arrays, &vrs, sentinel, call);
                    if status == OK && known && !arrays.zero {
                        self.check_reals(slot, &vrs, &out)?;
                    }
                    (status, allowed)
                }
                Op::GetInteger(_, refs, arrays) => {
                    let vrs = self.resolve_refs(slot, Ty::Integer, refs);
                    let call = |n, vrs, out| lib.fmi2GetInteger(c, vrs, n, out);
                    let (status, allowed, out) =
                        self.get_call(slot, Ty::Integer, arrays, &vrs, i32::MIN + 7, call);
                    if status == OK && known && !arrays.zero {
                        let snap = self.slots[slot].as_ref().unwrap().snap.as_ref().unwrap();
                        if let Some((vr, got)) = vrs
                            .iter()
                            .zip(&out)
                            .find(|(vr, got)| snap.ints[vr] != **got)
                        {
                            return fail(format!(
                                "integer {vr} reads {got}, was set to {}",
                                snap.ints[vr]
                            ));
                        }
                    }
                    (status, allowed)
                }
                Op::GetBoolean(_, refs, arrays) => {
                    let vrs = self.resolve_refs(slot, Ty::Boolean, refs);
                    let call = |n, vrs, out| lib.fmi2GetBoolean(c, vrs, n, out);
                    let (status, allowed, _) =
                        self.get_call(slot, Ty::Boolean, arrays, &vrs, 0, call);
                    (status, allowed)
                }
                Op::GetString(_, refs, arrays) => {
                    let vrs = self.resolve_refs(slot, Ty::String, refs);
                    let call = |n, vrs, out| lib.fmi2GetString(c, vrs, n, out);
                    let null: fmi2String = std::ptr::null();
                    let (status, allowed, _) =
                        self.get_call(slot, Ty::String, arrays, &vrs, null, call);
                    (status, allowed)
                }
                Op::DoStep { time, step, .. } => {
                    let current = self
                        .slots
                        .get(slot)
                        .and_then(Option::as_ref)
                        .and_then(|i| i.snap.as_ref())
                        .map_or(0.0, |s| s.time);
                    let t = match *time {
                        Time::Current => current,
                        Time::Plus(dt) => current + dt,
                        Time::Lit(t) => t,
                    };
                    let status = lib.fmi2DoStep(c, t, *step, 1);
                    let allowed = gate(&[StepComplete]).unwrap_or_else(|| {
                        let snap = self.slots[slot].as_ref().unwrap().snap.as_ref().unwrap();
                        let h = *step;
                        let tolerance = (1e-9 * snap.time.abs().max(1.0)).min(0.5 * h);
                        let well_formed = t.is_finite()
                            && h.is_finite()
                            && h > 0.0
                            && (t + h).is_finite()
                            && (t - snap.time).abs() <= tolerance
                            && snap.stop.is_none_or(|stop| t + h <= stop + tolerance);
                        if !well_formed {
                            return error;
                        }
                        match step_completes(which, table, snap, h) {
                            Film::Yes => Allowed::only(OK),
                            Film::No if parameters_valid(which, table, snap) => {
                                Allowed::only(DISCARD_STATUS)
                            }
                            Film::No => error,
                            Film::Maybe => Allowed::of(&[OK, DISCARD_STATUS]),
                        }
                    });
                    if known {
                        let snap = self.snap(slot);
                        if status == OK {
                            snap.time = t + step;
                            snap.last_successful = snap.time;
                        } else if status == DISCARD_STATUS {
                            snap.phase = StepFailed;
                            snap.last_successful = snap.time;
                        }
                    }
                    (status, allowed)
                }
                Op::CancelStep(_) => {
                    let status = lib.fmi2CancelStep(c);
                    let allowed = match phase {
                        None | Some(Fatal) => Allowed::of(&[ERROR_STATUS, FATAL_STATUS]),
                        _ => error,
                    };
                    (status, allowed)
                }
                Op::Status {
                    function,
                    kind,
                    null_value,
                    ..
                } => self.status_call(
                    slot,
                    c,
                    lib,
                    *function,
                    *kind,
                    *null_value,
                    gate(STATUS_READABLE),
                )?,
                Op::GetState {
                    into, null_pointer, ..
                } => {
                    let (existing, resolved) = self.resolve_state(slot, *into);
                    let mut pointer = existing;
                    let status = lib.fmi2GetFMUstate(c, out(*null_pointer, &mut pointer));
                    let allowed = if *null_pointer {
                        error
                    } else {
                        gate(NOT_FATAL).unwrap_or(match resolved {
                            Resolved::Alien => error,
                            _ => Allowed::only(OK),
                        })
                    };
                    if live && status == OK && allowed.contains(OK) {
                        let snap = self.slots[slot].as_ref().unwrap().snap.clone();
                        let made = (resolved, existing, pointer);
                        self.adopt_state(slot, made, snap, "fmi2GetFMUstate")?;
                    }
                    (status, allowed)
                }
                Op::SetState(_, r) => {
                    let (state, resolved) = self.resolve_state(slot, *r);
                    let status = lib.fmi2SetFMUstate(c, state);
                    let allowed = match resolved {
                        Resolved::Null | Resolved::Alien => error,
                        Resolved::Own(_) => gate(NOT_FATAL).unwrap_or(Allowed::only(OK)),
                    };
                    if let (Resolved::Own(i), true, OK) = (resolved, live, status) {
                        let instance = self.slots[slot].as_mut().unwrap();
                        instance.snap = instance.states[i].1.clone();
                    }
                    (status, allowed)
                }
                Op::FreeState {
                    state,
                    null_pointer,
                    ..
                } => {
                    let (existing, resolved) = self.resolve_state(slot, *state);
                    let mut pointer = existing;
                    let status = lib.fmi2FreeFMUstate(c, out(*null_pointer, &mut pointer));
                    let allowed = match (null_pointer, resolved) {
                        (true, _) => error,
                        (false, Resolved::Null) => Allowed::only(OK),
                        (false, Resolved::Alien) => error,
                        (false, Resolved::Own(_)) => Allowed::only(OK),
                    };
                    if !null_pointer && status != OK && pointer != existing {
                        return fail("a failed fmi2FreeFMUstate changed the pointer".into());
                    }
                    if let (Resolved::Own(i), true, OK) = (resolved, live, status) {
                        if !pointer.is_null() {
                            return fail("fmi2FreeFMUstate did not set the pointer to NULL".into());
                        }
                        self.slots[slot].as_mut().unwrap().states.remove(i);
                    }
                    (status, allowed)
                }
                Op::Serialize { state, buffer, .. } => {
                    self.serialize(slot, c, lib, *state, *buffer, &gate)?
                }
                Op::Deserialize {
                    blob,
                    into,
                    null_pointer,
                    ..
                } => self.deserialize(slot, c, lib, blob, *into, *null_pointer, &gate)?,
                Op::Directional {
                    unknowns,
                    knowns,
                    arrays,
                    ..
                } => {
                    let unknown_vrs: Vec<u32> = unknowns
                        .iter()
                        .map(|r| self.resolve_ref(slot, Ty::Real, *r))
                        .collect();
                    let known_vrs: Vec<u32> = knowns
                        .iter()
                        .map(|(r, _)| self.resolve_ref(slot, Ty::Real, *r))
                        .collect();
                    let seeds: Vec<f64> = knowns.iter().map(|(_, s)| *s).collect();
                    let mut out = vec![f64::NAN; unknown_vrs.len()];
                    let (n_u, p_u, p_out) = arrays.pointers_mut(&unknown_vrs, &mut out);
                    let (n_k, p_k, p_seed) = arrays.pointers(&known_vrs, &seeds);
                    let status =
                        lib.fmi2GetDirectionalDerivative(c, p_u, n_u, p_k, n_k, p_seed, p_out);
                    let null = (n_u > 0 || n_k > 0) && (arrays.null_refs || arrays.null_values);
                    let allowed = if null {
                        error
                    } else {
                        gate(READABLE).unwrap_or_else(|| {
                            let snap = self.slots[slot].as_ref().unwrap().snap.as_ref().unwrap();
                            let u = &unknown_vrs[..n_u];
                            let k = &known_vrs[..n_k];
                            directional_expectation(which, table, snap, u, k)
                        })
                    };
                    if status == OK && known {
                        let moderate = seeds.iter().all(|s| s.abs() <= 10.0);
                        if moderate && out[..n_u].iter().any(|x| !x.is_finite()) {
                            return fail(format!("directional derivative {out:?} is not finite"));
                        }
                    }
                    (status, allowed)
                }
                Op::InputDerivatives(_) => {
                    let (vr, order, value) = (0u32, 1, 0.0);
                    let status = lib.fmi2SetRealInputDerivatives(c, &vr, 1, &order, &value);
                    (status, gate(WRITABLE).unwrap_or(error))
                }
                Op::OutputDerivatives(_) => {
                    let (vr, order, mut value) = (0u32, 1, 0.0);
                    let status = lib.fmi2GetRealOutputDerivatives(c, &vr, 1, &order, &mut value);
                    (status, gate(READABLE).unwrap_or(error))
                }
            }
        };
        Ok(Some(outcome))
    }

    fn snap(&mut self, slot: Slot) -> &mut Snap {
        self.slots[slot].as_mut().unwrap().snap.as_mut().unwrap()
    }

    /// fmi2SetReal, fmi2SetInteger or fmi2SetBoolean of `pairs` through `call`.
    fn set_values<V: Settable>(
        &mut self,
        slot: Slot,
        pairs: &[(Ref, V)],
        arrays: &Arrays,
        call: impl FnOnce(usize, *const u32, *const V::Raw) -> fmi2Status,
    ) -> (fmi2Status, Allowed) {
        let table = self.table(slot);
        let vrs = self.resolve_refs(slot, V::TY, pairs.iter().map(|p| &p.0));
        let values: Vec<V::Raw> = pairs
            .iter()
            .zip(&vrs)
            .map(|((_, v), &vr)| v.raw(table.start(V::TY, vr)))
            .collect();
        let apply = |snap: &mut Snap, vr, i: usize| V::store(snap, vr, values[i]);
        self.set_call(slot, V::TY, arrays, &vrs, &values, call, apply)
    }

    /// A fmi2SetXXX: `call(n, vrs, values)` with the arrays as `arrays` says, and what the
    /// reference allows (see [`Exec::set_expectation`]).
    #[allow(clippy::too_many_arguments)]
    fn set_call<T>(
        &mut self,
        slot: Slot,
        ty: Ty,
        arrays: &Arrays,
        vrs: &[u32],
        values: &[T],
        call: impl FnOnce(usize, *const u32, *const T) -> fmi2Status,
        apply: impl FnMut(&mut Snap, u32, usize),
    ) -> (fmi2Status, Allowed) {
        let (n, p_vrs, p_values) = arrays.pointers(vrs, values);
        let status = call(n, p_vrs, p_values);
        let closed = self.gate(slot, WRITABLE);
        (
            status,
            self.set_expectation(slot, ty, arrays, vrs, closed, apply),
        )
    }

    /// A fmi2GetXXX into a buffer filled with `fill`: its status, what the reference allows
    /// and the buffer.
    fn get_call<T: Clone>(
        &self,
        slot: Slot,
        ty: Ty,
        arrays: &Arrays,
        vrs: &[u32],
        fill: T,
        call: impl FnOnce(usize, *const u32, *mut T) -> fmi2Status,
    ) -> (fmi2Status, Allowed, Vec<T>) {
        let mut out = vec![fill; vrs.len()];
        let (n, p_vrs, p_out) = arrays.pointers_mut(vrs, &mut out);
        let status = call(n, p_vrs, p_out);
        let closed = self.gate(slot, READABLE);
        (
            status,
            self.get_expectation(slot, ty, arrays, vrs, closed),
            out,
        )
    }

    /// The statuses of a fmi2SetXXX on a live instance; applies what the FMU applies (in
    /// order, up to the first bad reference) to the reference's values.
    fn set_expectation(
        &mut self,
        slot: Slot,
        ty: Ty,
        arrays: &Arrays,
        vrs: &[u32],
        closed: Option<Allowed>,
        mut apply: impl FnMut(&mut Snap, u32, usize),
    ) -> Allowed {
        let n = if arrays.zero { 0 } else { vrs.len() };
        if n > 0 && (arrays.null_refs || arrays.null_values) {
            return Allowed::only(ERROR_STATUS);
        }
        if let Some(closed) = closed {
            return closed;
        }
        let table = self.table(slot);
        let snap = self.snap(slot);
        for (i, &vr) in vrs[..n].iter().enumerate() {
            match table.find(ty, vr) {
                Some(var) if may_set(var, snap.phase) => apply(snap, vr, i),
                _ => return Allowed::only(ERROR_STATUS),
            }
        }
        Allowed::only(OK)
    }

    /// The statuses of a fmi2GetXXX on a live instance.
    fn get_expectation(
        &self,
        slot: Slot,
        ty: Ty,
        arrays: &Arrays,
        vrs: &[u32],
        closed: Option<Allowed>,
    ) -> Allowed {
        let n = if arrays.zero { 0 } else { vrs.len() };
        if n > 0 && (arrays.null_refs || arrays.null_values) {
            return Allowed::only(ERROR_STATUS);
        }
        if let Some(closed) = closed {
            return closed;
        }
        let instance = self.slots[slot].as_ref().unwrap();
        let (table, snap) = (self.table(slot), instance.snap.as_ref().unwrap());
        let mut allowed = Allowed::NONE;
        for &vr in &vrs[..n] {
            match table.find(ty, vr) {
                None => return allowed.with(ERROR_STATUS),
                Some(var) if var.causality == Causality::Output => {
                    match output_readable(instance.which, table, snap) {
                        Film::Yes => {}
                        Film::No => return allowed.with(ERROR_STATUS),
                        Film::Maybe => allowed = allowed.with(ERROR_STATUS),
                    }
                }
                Some(_) => {}
            }
        }
        allowed.with(OK)
    }

    /// Values read with fmi2GetReal: parameters and inputs as set, outputs finite.
    fn check_reals(&self, slot: Slot, vrs: &[u32], out: &[f64]) -> Check {
        let table = self.table(slot);
        let snap = self.slots[slot].as_ref().unwrap().snap.as_ref().unwrap();
        for (vr, &got) in vrs.iter().zip(out) {
            let var = table.find(Ty::Real, *vr).unwrap();
            if var.causality == Causality::Output {
                if !got.is_finite() {
                    return fail(format!("output {} = {got} returned with fmi2OK", var.name));
                }
            } else if !same(snap.reals[vr], got) {
                return fail(format!(
                    "{} reads {got:e}, was set to {:e}",
                    var.name, snap.reals[vr]
                ));
            }
        }
        Ok(())
    }

    #[allow(clippy::too_many_arguments)]
    unsafe fn status_call(
        &mut self,
        slot: Slot,
        c: fmi2Component,
        lib: &Fmi2Binding,
        function: u8,
        kind: fmi2StatusKind,
        null_value: bool,
        closed: Option<Allowed>,
    ) -> Result<(fmi2Status, Allowed), String> {
        let error = Allowed::only(ERROR_STATUS);
        let mut status_value = 77;
        let mut real = f64::NAN;
        let mut integer = -77;
        let mut boolean = -77;
        let mut string: fmi2String = std::ptr::null();
        let n = null_value;
        let status = unsafe {
            match function {
                0 => lib.fmi2GetStatus(c, kind, out(n, &mut status_value)),
                1 => lib.fmi2GetRealStatus(c, kind, out(n, &mut real)),
                2 => lib.fmi2GetIntegerStatus(c, kind, out(n, &mut integer)),
                3 => lib.fmi2GetBooleanStatus(c, kind, out(n, &mut boolean)),
                _ => lib.fmi2GetStringStatus(c, kind, out(n, &mut string)),
            }
        };
        let supported = match function {
            1 => kind == fmi2StatusKind_fmi2LastSuccessfulTime,
            3 => kind == fmi2StatusKind_fmi2Terminated,
            _ => false,
        };
        let allowed = if supported && null_value {
            error
        } else if let Some(closed) = closed {
            closed
        } else if supported {
            Allowed::only(OK)
        } else {
            error
        };
        if status == OK && supported && slot < 2 {
            if let Some(snap) = self.slots[slot].as_ref().and_then(|i| i.snap.as_ref()) {
                if function == 1 && !same(real, snap.last_successful) {
                    return fail(format!(
                        "last successful time {real} != {}",
                        snap.last_successful
                    ));
                }
                if function == 3 && boolean != 0 {
                    return fail(format!("terminated = {boolean}"));
                }
            }
        }
        Ok((status, allowed))
    }

    unsafe fn serialize(
        &mut self,
        slot: Slot,
        c: fmi2Component,
        lib: &Fmi2Binding,
        state: StateRef,
        buffer: Buffer,
        gate: &dyn Fn(&[Phase]) -> Option<Allowed>,
    ) -> Result<(fmi2Status, Allowed), String> {
        let error = Allowed::only(ERROR_STATUS);
        let (pointer, resolved) = self.resolve_state(slot, state);
        let live = slot < 2 && self.slots[slot].is_some();
        let mut size = 0usize;
        let size_argument = if let Buffer::NullSize = buffer {
            std::ptr::null_mut()
        } else {
            &mut size as *mut usize
        };
        let status = unsafe { lib.fmi2SerializedFMUstateSize(c, pointer, size_argument) };
        let allowed = if let Buffer::NullSize = buffer {
            error
        } else {
            gate(NOT_FATAL).unwrap_or(match resolved {
                Resolved::Own(_) => Allowed::only(OK),
                _ => error,
            })
        };
        if status != OK || !live || !allowed.contains(OK) {
            return Ok((status, allowed));
        }
        if size == 0 {
            return fail("fmi2SerializedFMUstateSize gave 0 bytes".into());
        }
        let length = match buffer {
            Buffer::Short => size - 1,
            Buffer::Long => size + 16,
            _ => size,
        };
        let mut bytes = vec![0 as fmi2Byte; length];
        let data = if let Buffer::Null = buffer {
            std::ptr::null_mut()
        } else {
            bytes.as_mut_ptr()
        };
        let status = unsafe { lib.fmi2SerializeFMUstate(c, pointer, data, length) };
        let allowed = match buffer {
            Buffer::Null | Buffer::Short => error,
            _ => Allowed::only(OK),
        };
        if status == OK && allowed.contains(OK) {
            let instance = self.slots[slot].as_ref().unwrap();
            if let (Resolved::Own(i), Some(_)) = (resolved, &instance.snap) {
                if let Some(snap) = instance.states[i].1.clone() {
                    let bytes: Vec<u8> = bytes[..size].iter().map(|&b| b as u8).collect();
                    if self.blobs.len() >= 8 {
                        self.blobs.remove(0);
                    }
                    self.blobs.push((instance.which, bytes, snap));
                }
            }
        }
        Ok((status, allowed))
    }

    #[allow(clippy::too_many_arguments)]
    unsafe fn deserialize(
        &mut self,
        slot: Slot,
        c: fmi2Component,
        lib: &Fmi2Binding,
        blob: &Blob,
        into: StateRef,
        null_pointer: bool,
        gate: &dyn Fn(&[Phase]) -> Option<Allowed>,
    ) -> Result<(fmi2Status, Allowed), String> {
        let error = Allowed::only(ERROR_STATUS);
        let live = slot < 2 && self.slots[slot].is_some();
        let which = self
            .slots
            .get(slot)
            .and_then(Option::as_ref)
            .map(|i| i.which);
        let stored = |i: usize| (!self.blobs.is_empty()).then(|| &self.blobs[i % self.blobs.len()]);
        // The bytes, and what decoding them must give: Some(Some(snap)) a known state,
        // Some(None) a state of unknown content (OK or Error), None an error.
        let (bytes, expect): (Option<Vec<u8>>, Option<Option<Snap>>) = match blob {
            Blob::Stored(i) => match stored(*i) {
                Some((w, b, s)) => (
                    Some(b.clone()),
                    (Some(*w) == which).then(|| Some(s.clone())),
                ),
                None => (Some(vec![]), None),
            },
            Blob::Truncated(i, n) => match stored(*i) {
                Some((_, b, _)) => (Some(b[..n % b.len()].to_vec()), None),
                None => (Some(vec![]), None),
            },
            Blob::Flipped(i, at, bit) => match stored(*i) {
                Some((w, b, _)) => {
                    let mut b = b.clone();
                    let at = at % b.len();
                    b[at] ^= 1 << bit;
                    (Some(b), (Some(*w) == which).then_some(None))
                }
                None => (Some(vec![]), None),
            },
            Blob::Garbage(g) => {
                let maybe = g.starts_with(b"LJst");
                (Some(g.clone()), maybe.then_some(None))
            }
            Blob::Empty => (Some(vec![]), None),
            Blob::NullBytes => (None, None),
        };
        let (existing, resolved) = self.resolve_state(slot, into);
        let mut pointer = existing;
        let argument = out(null_pointer, &mut pointer);
        let (data, size) = match &bytes {
            Some(b) => (b.as_ptr() as *const fmi2Byte, b.len()),
            None => (std::ptr::null(), 16),
        };
        let status = unsafe { lib.fmi2DeSerializeFMUstate(c, data, size, argument) };
        if let (Blob::Flipped(..), Some(stats)) = (blob, STATS.lock().unwrap().as_mut()) {
            stats.flipped[usize::from(status != OK)] += 1;
        }
        let allowed = if bytes.is_none() || null_pointer {
            error
        } else if let Some(closed) = gate(NOT_FATAL) {
            closed
        } else {
            match (&expect, resolved) {
                (None, _) | (_, Resolved::Alien) => error,
                (Some(Some(_)), _) => Allowed::only(OK),
                (Some(None), _) => Allowed::of(&[OK, ERROR_STATUS]),
            }
        };
        if live && status == OK && allowed.contains(OK) {
            let made = (resolved, existing, pointer);
            self.adopt_state(slot, made, expect.flatten(), "fmi2DeSerializeFMUstate")?;
        }
        Ok((status, allowed))
    }

    fn instantiate(&mut self, op: &Op) -> Check {
        let Op::Instantiate {
            slot,
            binary,
            guid,
            name,
            kind,
            null_functions,
            resources,
            logging,
        } = *op
        else {
            unreachable!()
        };
        let slot = slot.min(1);
        if let Some(old) = self.slots[slot].take() {
            // SAFETY: a live instance of that binary.
            unsafe { self.world.fmus[old.binary].lib.fmi2FreeInstance(old.c) };
        }
        let world = self.world;
        let which = match guid {
            Guid::Own => Some(binary),
            Guid::Other => Some(1 - binary),
            _ => None,
        };
        let guid_text = match guid {
            Guid::Own | Guid::Other => {
                Some(CString::new(world.tables[which.unwrap()].guid.clone()).unwrap())
            }
            Guid::Garbage => Some(CString::new("{not-a-guid}").unwrap()),
            Guid::Null => None,
        };
        let not_utf8 = [0xffu8, 0xfe, 0];
        let text = |t: Text, good: &CString| -> *const c_char {
            match t {
                Text::Good => good.as_ptr(),
                Text::Null => std::ptr::null(),
                Text::NotUtf8 => not_utf8.as_ptr() as *const c_char,
            }
        };
        let instance_name = CString::new(format!("fuzz{slot}")).unwrap();
        let foreign = CString::new("http://example.com/resources").unwrap();
        let location = match resources {
            Resources::Null => std::ptr::null(),
            Resources::FileUri => self.resources.as_ptr(),
            Resources::Foreign => foreign.as_ptr(),
            Resources::NotUtf8 => not_utf8.as_ptr() as *const c_char,
        };
        let records = Box::<Records>::default();
        let functions = callbacks(&records);
        // SAFETY: valid or deliberately NULL arguments; `records` outlives the instance.
        let c = unsafe {
            world.fmus[binary].lib.fmi2Instantiate(
                text(name, &instance_name),
                kind,
                guid_text.as_ref().map_or(std::ptr::null(), |g| g.as_ptr()),
                location,
                if null_functions {
                    std::ptr::null()
                } else {
                    &functions
                },
                0,
                i32::from(logging),
            )
        };
        let good = !null_functions
            && matches!(name, Text::Good)
            && kind == fmi2Type_fmi2CoSimulation
            && which.is_some();
        let logged = records.lock().unwrap().clone();
        // fmi2Instantiate's "status": refused (as Error) or not.
        Self::count(Some(if c.is_null() { ERROR_STATUS } else { OK }));
        for record in &logged {
            check_record(record)?;
        }
        if !good {
            if !c.is_null() {
                // SAFETY: just made.
                unsafe { world.fmus[binary].lib.fmi2FreeInstance(c) };
                return fail("fmi2Instantiate accepted bad arguments".into());
            }
            let reported = logged.iter().any(|r| r.status == ERROR_STATUS);
            if !null_functions && !reported {
                return fail("a refused fmi2Instantiate logged no reason".into());
            }
            return Ok(());
        }
        if c.is_null() {
            return fail(format!(
                "fmi2Instantiate refused good arguments: {logged:?}"
            ));
        }
        let warned = logged.iter().any(|r| r.status == WARNING_STATUS);
        let odd_location = matches!(resources, Resources::Foreign | Resources::NotUtf8);
        if warned != odd_location {
            return fail(format!(
                "resource location {resources:?}: warning logged = {warned}"
            ));
        }
        let which = which.unwrap();
        let mut switches = [true; 6];
        switches[0] = logging;
        switches[5] = logging;
        self.slots[slot] = Some(Instance {
            c,
            binary,
            which,
            snap: Some(Snap::fresh(&world.tables[which])),
            states: Vec::new(),
            logging: switches,
            records,
        });
        Ok(())
    }
}

impl Drop for Exec<'_> {
    fn drop(&mut self) {
        for instance in self.slots.iter_mut().filter_map(Option::take) {
            // SAFETY: a live instance of that binary; its records are dropped after this.
            unsafe {
                self.world.fmus[instance.binary]
                    .lib
                    .fmi2FreeInstance(instance.c)
            };
        }
    }
}

impl Arrays {
    /// (n, vr pointer, value pointer) for a fmi2SetXXX.
    fn pointers<T>(&self, vrs: &[u32], values: &[T]) -> (usize, *const u32, *const T) {
        let n = if self.zero { 0 } else { vrs.len() };
        let p_vr = if self.null_refs {
            std::ptr::null()
        } else {
            vrs.as_ptr()
        };
        let p_values = if self.null_values {
            std::ptr::null()
        } else {
            values.as_ptr()
        };
        (n, p_vr, p_values)
    }

    /// (n, vr pointer, value pointer) for a fmi2GetXXX.
    fn pointers_mut<T>(&self, vrs: &[u32], values: &mut [T]) -> (usize, *const u32, *mut T) {
        let (n, p_vr, _) = self.pointers(vrs, values);
        let p_values = if self.null_values {
            std::ptr::null_mut()
        } else {
            values.as_mut_ptr()
        };
        (n, p_vr, p_values)
    }
}

/// What fmi2GetDirectionalDerivative must answer for well-formed arrays in a readable phase.
fn directional_expectation(
    which: usize,
    table: &Table,
    snap: &Snap,
    unknowns: &[u32],
    knowns: &[u32],
) -> Allowed {
    let error = Allowed::only(ERROR_STATUS);
    if !table.directional {
        return error;
    }
    let is = |vr: u32, causality| {
        table
            .find(Ty::Real, vr)
            .is_some_and(|v| v.causality == causality)
    };
    if !unknowns.iter().all(|&vr| is(vr, Causality::Output))
        || !knowns.iter().all(|&vr| is(vr, Causality::Input))
    {
        return error;
    }
    debug_assert_eq!(which, BEARING);
    let film = bearing_film(table, snap);
    if film == Film::No {
        return error;
    }
    let name = |vr: u32| table.find(Ty::Real, vr).unwrap().name.as_str();
    let centred = snap.real(table, "e_x") == 0.0 && snap.real(table, "e_y") == 0.0;
    let derivable = unknowns.iter().all(|&vr| match name(vr) {
        "F_x" | "F_y" => true,
        "eps" | "h_min" => !centred,
        _ => false,
    });
    match (film, derivable) {
        (Film::Yes, true) => Allowed::only(OK),
        (_, false) => error,
        _ => Allowed::of(&[OK, ERROR_STATUS]),
    }
}

/// A log record must be well-formed, and never report a panic: the layer turns a panic into
/// fmi2Error, but a model that panics has missed a check.
fn check_record(record: &common::raw::Record) -> Check {
    let category = record.category.as_deref().unwrap_or("(NULL)");
    if !CATEGORIES.contains(&category) || record.format != "%s" || record.status > FATAL_STATUS {
        return fail(format!("bad log record {record:?}"));
    }
    if record.message.contains("panicked") || record.message.contains("internal panic") {
        return fail(format!("a panic was caught: {}", record.message));
    }
    Ok(())
}

/// The log since `before`: well-formed, and saying why whenever the status is not OK.
fn check_log(instance: &Instance, before: usize, status: fmi2Status) -> Check {
    let records = instance.records.lock().unwrap();
    let new = &records[before..];
    for record in new {
        check_record(record)?;
    }
    let has = |s: fmi2Status| new.iter().any(|r| r.status == s);
    let needs =
        |category: usize, s: fmi2Status| status == s && instance.logging[category] && !has(s);
    if needs(ERROR, ERROR_STATUS)
        || needs(FATAL, FATAL_STATUS)
        || needs(DISCARD, DISCARD_STATUS)
        || needs(WARNING, WARNING_STATUS)
    {
        return fail(format!(
            "{} without a log message (category switches {:?})",
            status_name(status),
            instance.logging
        ));
    }
    if status != ERROR_STATUS && status != FATAL_STATUS && (has(ERROR_STATUS) || has(FATAL_STATUS))
    {
        return fail(format!(
            "{} but an error was logged: {new:?}",
            status_name(status)
        ));
    }
    Ok(())
}

// ============================================================== the test

fn env<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

#[test]
fn random_call_sequences_follow_the_fmi2_state_machine() {
    let Some(fmus) = common::raw_fmus() else {
        return;
    };
    let tables = [0, 1].map(|i| Table::parse(&fmus[i].model_description_xml()));
    let world = World { fmus, tables };
    let cases: u32 = env("LUBEJOINT_FUZZ_CASES", 10_000);
    let max_ops: usize = env("LUBEJOINT_FUZZ_OPS", 48);
    let seed: u64 = env("LUBEJOINT_FUZZ_SEED", {
        let now = std::time::SystemTime::now();
        now.duration_since(std::time::UNIX_EPOCH)
            .unwrap()
            .as_nanos() as u64
    });
    start_watchdog(Duration::from_secs(env(
        "LUBEJOINT_FUZZ_CALL_TIMEOUT_S",
        20,
    )));
    *STATS.lock().unwrap() = Some(Stats::default());
    let config = Config {
        cases,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(seed),
        max_shrink_iters: 2000,
        ..Config::default()
    };
    let started = Instant::now();
    let mut runner = TestRunner::new(config);
    let result = runner.run(&sequence(max_ops), |steps| {
        if let Some(stats) = STATS.lock().unwrap().as_mut() {
            stats.sequences += 1;
        }
        Exec::new(&world).run(&steps).map_err(TestCaseError::fail)
    });
    let elapsed = started.elapsed();
    let stats = STATS.lock().unwrap().take().unwrap();
    let mut functions: Vec<_> = stats.functions.iter().collect();
    functions.sort();
    eprintln!(
        "fmi_fuzz: seed {seed}: {} sequences ({cases} cases of a prologue and up to {max_ops} \
         random operations; more while shrinking), {} fmi2 calls in {:.1} s; statuses OK {} \
         Warning {} Discard {} Error {} Fatal {} other {}",
        stats.sequences,
        stats.calls,
        elapsed.as_secs_f64(),
        stats.statuses[0],
        stats.statuses[1],
        stats.statuses[2],
        stats.statuses[3],
        stats.statuses[4],
        stats.statuses[5],
    );
    eprintln!("fmi_fuzz: calls per function {functions:?}");
    eprintln!(
        "fmi_fuzz: bit-flipped serialized states accepted {}, refused {}",
        stats.flipped[0], stats.flipped[1]
    );
    if std::env::var_os("LUBEJOINT_FUZZ_PHASES").is_some() {
        let mut phases: Vec<_> = stats.phases.iter().collect();
        phases.sort();
        eprintln!("fmi_fuzz: calls per (function, phase before) {phases:?}");
    }
    if let Err(e) = result {
        panic!("seed {seed} (LUBEJOINT_FUZZ_SEED={seed} reproduces it): {e}");
    }
}

/// Every single-bit flip of a serialized FMU state (of each FMU, and of the bearing with the
/// finite model's warm start and with the rectangle rule; taken right after initialization
/// and after 20 steps) is either refused by
/// fmi2DeSerializeFMUstate or gives a state that, once set, answers a read of every output
/// and a step with a valid status other than fmi2Fatal, without a panic and within the
/// watchdog's limit.
#[test]
fn every_bit_flip_of_a_serialized_state_is_refused_or_harmless() {
    let Some(fmus) = common::raw_fmus() else {
        return;
    };
    start_watchdog(Duration::from_secs(env(
        "LUBEJOINT_FUZZ_CALL_TIMEOUT_S",
        20,
    )));
    let configurations: [(usize, &[(&str, i32)]); 5] = [
        (BEARING, &[]),
        (BEARING, &[("model", 4), ("n_theta", 12), ("n_z", 6)]),
        (
            BEARING,
            &[
                ("model", 4),
                ("n_theta", 12),
                ("n_z", 6),
                ("supply", 3),
                ("groove_count", 3),
            ],
        ),
        (BEARING, &[("quadrature", 2), ("quadrature_points", 50)]),
        (1, &[]),
    ];
    let cases = configurations
        .iter()
        .flat_map(|&(which, integers)| [0, 20].map(|steps| (which, integers, steps)));
    for (which, integers, steps) in cases {
        let fmu = &fmus[which];
        let table = Table::parse(&fmu.model_description_xml());
        let outputs: Vec<u32> = table
            .of(Ty::Real)
            .filter(|v| v.causality == Causality::Output)
            .map(|v| v.vr)
            .collect();
        let inputs: Vec<u32> = table
            .of(Ty::Real)
            .filter(|v| v.causality == Causality::Input)
            .map(|v| v.vr)
            .collect();
        let records = Records::default();
        let c = fmu.instantiate(c"flips", &records, false);
        assert!(!c.is_null());
        let lib = &fmu.lib;
        let h = 1e-5;
        let (mut accepted, mut refused, mut size) = (0, 0, 0);
        // SAFETY: a live instance and its own states; arrays of the lengths passed.
        unsafe {
            assert_eq!(lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(lib.fmi2EnterInitializationMode(c), OK);
            for &(name, value) in integers {
                let vr = table.vr(name);
                assert_eq!(lib.fmi2SetInteger(c, &vr, 1, &value), OK);
            }
            assert_eq!(lib.fmi2ExitInitializationMode(c), OK);
            // A working point: e at half the clearance for the bearing, a stiff joint for
            // the mechanism (the first inputs are F_x, F_y, K_xx, ...).
            let point: Vec<f64> = (0..inputs.len())
                .map(|i| match (which, i) {
                    (BEARING, 0) => 1e-5,
                    (BEARING, 1) => -3e-6,
                    (BEARING, 4) => 200.0,
                    (BEARING, _) => 1e-4,
                    (_, 2 | 5) => 1e6,
                    (_, 6 | 9) => 1e3,
                    _ => 0.0,
                })
                .collect();
            assert_eq!(
                lib.fmi2SetReal(c, inputs.as_ptr(), inputs.len(), point.as_ptr()),
                OK
            );
            for k in 0..steps {
                assert_eq!(lib.fmi2DoStep(c, k as f64 * h, h, 1), OK);
            }
            let mut good: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(lib.fmi2GetFMUstate(c, &mut good), OK);
            assert_eq!(lib.fmi2SerializedFMUstateSize(c, good, &mut size), OK);
            let mut bytes = vec![0 as fmi2Byte; size];
            assert_eq!(
                lib.fmi2SerializeFMUstate(c, good, bytes.as_mut_ptr(), size),
                OK
            );
            let mut y = vec![0.0; outputs.len()];
            for bit in 0..8 * size {
                *RUNNING.lock().unwrap() = Some((
                    Instant::now(),
                    format!(
                        "{} {integers:?} after {steps} steps: bit {bit} flipped",
                        fmu.identifier
                    ),
                ));
                let mut flipped = bytes.clone();
                flipped[bit / 8] ^= 1 << (bit % 8);
                let mut state: fmi2FMUstate = std::ptr::null_mut();
                let status = lib.fmi2DeSerializeFMUstate(c, flipped.as_ptr(), size, &mut state);
                if status == OK {
                    accepted += 1;
                    assert_eq!(lib.fmi2SetFMUstate(c, state), OK, "bit {bit}");
                    let n = outputs.len();
                    let statuses = [
                        lib.fmi2GetReal(c, outputs.as_ptr(), n, y.as_mut_ptr()),
                        lib.fmi2DoStep(c, steps as f64 * h, 1e-9, 1),
                        lib.fmi2GetReal(c, outputs.as_ptr(), n, y.as_mut_ptr()),
                    ];
                    assert!(
                        statuses.iter().all(|&s| s < FATAL_STATUS),
                        "bit {bit}: {statuses:?}"
                    );
                    assert_eq!(lib.fmi2FreeFMUstate(c, &mut state), OK);
                } else {
                    assert_eq!(status, ERROR_STATUS, "bit {bit}");
                    refused += 1;
                }
                assert_eq!(lib.fmi2SetFMUstate(c, good), OK, "bit {bit}");
                let mut records = records.lock().unwrap();
                for record in records.iter() {
                    if let Err(message) = check_record(record) {
                        panic!("{} {integers:?}, bit {bit}: {message}", fmu.identifier);
                    }
                }
                records.clear();
            }
            *RUNNING.lock().unwrap() = None;
            lib.fmi2FreeInstance(c);
        }
        eprintln!(
            "bit flips of a {size}-byte {} {integers:?} state after {steps} steps: {accepted} \
             accepted and harmless, {refused} refused",
            fmu.identifier
        );
    }
}
