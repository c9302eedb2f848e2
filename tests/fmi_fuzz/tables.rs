//! The FMUs' variable tables and log categories, read from the packaged modelDescription.xml
//! with an independent parser.

use super::*;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Ty {
    Real,
    Integer,
    Boolean,
    String,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Causality {
    Parameter,
    Input,
    Output,
    Other,
}

#[derive(Debug, Clone)]
pub(crate) struct Var {
    pub(crate) name: String,
    pub(crate) vr: u32,
    pub(crate) ty: Ty,
    pub(crate) causality: Causality,
    pub(crate) start: Option<f64>,
}

/// What the reference needs from a modelDescription.xml, read with an independent parser.
pub(crate) struct Table {
    pub(crate) guid: String,
    pub(crate) vars: Vec<Var>,
    pub(crate) directional: bool,
}

/// The log categories, in the order the reference keeps their switches.
pub(crate) const CATEGORIES: [&str; 6] = [
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logAll",
];
pub(crate) const WARNING: usize = 1;
pub(crate) const DISCARD: usize = 2;
pub(crate) const ERROR: usize = 3;
pub(crate) const FATAL: usize = 4;

impl Table {
    pub(crate) fn parse(xml: &str) -> Self {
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

    pub(crate) fn of(&self, ty: Ty) -> impl Iterator<Item = &Var> {
        self.vars.iter().filter(move |v| v.ty == ty)
    }

    pub(crate) fn find(&self, ty: Ty, vr: u32) -> Option<&Var> {
        self.of(ty).find(|v| v.vr == vr)
    }

    /// The start value of `vr` (0 if it has none or does not exist).
    pub(crate) fn start(&self, ty: Ty, vr: u32) -> f64 {
        self.find(ty, vr).and_then(|v| v.start).unwrap_or(0.0)
    }

    pub(crate) fn vr(&self, name: &str) -> u32 {
        self.vars
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{name} declared"))
            .vr
    }
}

/// The two packaged FMUs (index 0 JournalBearing, 1 SliderCrank) and their tables.
pub(crate) struct World {
    pub(crate) fmus: [RawFmu; 2],
    pub(crate) tables: [Table; 2],
}

pub(crate) const BEARING: usize = 0;
