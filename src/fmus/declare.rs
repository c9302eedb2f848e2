//! Shorthands shared by the FMU declarations: SI units and `const` builders for the kinds of
//! variable our FMUs have, so each variable table reads as a list of names and numbers.

use crate::fmi2::{Causality, EnumType, Unit, ValueRef, VarType, Variability, Variable};

pub const M: Unit = Unit::si("m", 0, 1, 0, 0);
pub const M_PER_S: Unit = Unit::si("m/s", 0, 1, -1, 0);
pub const M_PER_S2: Unit = Unit::si("m/s2", 0, 1, -2, 0);
pub const RAD: Unit = Unit::si("rad", 0, 0, 0, 1);
pub const RAD_PER_S: Unit = Unit::si("rad/s", 0, 0, -1, 1);
pub const KG: Unit = Unit::si("kg", 1, 0, 0, 0);
pub const KG_M2: Unit = Unit::si("kg.m2", 1, 2, 0, 0);
pub const N: Unit = Unit::si("N", 1, 1, -2, 0);
pub const N_PER_M: Unit = Unit::si("N/m", 1, 0, -2, 0);
pub const N_S_PER_M: Unit = Unit::si("N.s/m", 1, 0, -1, 0);
pub const N_S_PER_RAD: Unit = Unit::si("N.s/rad", 1, 1, -1, -1);
pub const PA: Unit = Unit::si("Pa", 1, -1, -2, 0);
pub const PA_S: Unit = Unit::si("Pa.s", 1, -1, -1, 0);
pub const M3: Unit = Unit::si("m3", 0, 3, 0, 0);
pub const M3_PER_S: Unit = Unit::si("m3/s", 0, 3, -1, 0);
pub const W: Unit = Unit::si("W", 1, 2, -3, 0);
pub const N_M: Unit = Unit::si("N.m", 1, 2, -2, 0);
pub const J: Unit = Unit::si("J", 1, 2, -2, 0);

/// A real parameter, fixed after initialization.
pub const fn real_parameter(
    name: &'static str,
    vr: ValueRef,
    unit: Option<&'static Unit>,
    start: f64,
    description: &'static str,
) -> Variable {
    Variable {
        name,
        vr,
        description,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        ty: VarType::Real {
            unit,
            start: Some(start),
            min: None,
            max: None,
            nominal: None,
        },
        depends_on: &[],
    }
}

pub const fn integer_parameter(
    name: &'static str,
    vr: ValueRef,
    start: i32,
    description: &'static str,
) -> Variable {
    Variable {
        name,
        vr,
        description,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        ty: VarType::Integer {
            start: Some(start),
            min: None,
            max: None,
        },
        depends_on: &[],
    }
}

pub const fn enum_parameter(
    name: &'static str,
    vr: ValueRef,
    declared: &'static EnumType,
    start: i32,
    description: &'static str,
) -> Variable {
    Variable {
        name,
        vr,
        description,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        ty: VarType::Enumeration {
            declared,
            start: Some(start),
        },
        depends_on: &[],
    }
}

/// A continuous real input with start value 0.
pub const fn input(
    name: &'static str,
    vr: ValueRef,
    unit: &'static Unit,
    description: &'static str,
) -> Variable {
    Variable {
        name,
        vr,
        description,
        causality: Causality::Input,
        variability: Variability::Continuous,
        ty: VarType::Real {
            unit: Some(unit),
            start: Some(0.0),
            min: None,
            max: None,
            nominal: None,
        },
        depends_on: &[],
    }
}

/// A continuous real output (calculated) that depends on the inputs `depends_on`.
pub const fn output(
    name: &'static str,
    vr: ValueRef,
    unit: Option<&'static Unit>,
    depends_on: &'static [ValueRef],
    description: &'static str,
) -> Variable {
    Variable {
        name,
        vr,
        description,
        causality: Causality::Output,
        variability: Variability::Continuous,
        ty: VarType::Real {
            unit,
            start: None,
            min: None,
            max: None,
            nominal: None,
        },
        depends_on,
    }
}
