//! modelDescription/<id>.xml against the code: the committed file must be what the generator
//! writes from the variable table, and an independent XML parser (roxmltree) must read back
//! the table's names, value references, causality, variability, types, units and start values.

use lubejoint::fmi2::logging::Category;
use lubejoint::fmi2::{xml, Causality, ModelInfo, VarType, Variability};
use lubejoint::fmus::REGISTRY;
use std::path::PathBuf;

fn committed(info: &ModelInfo) -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("modelDescription")
        .join(format!("{}.xml", info.model_identifier));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn committed_model_descriptions_are_up_to_date() {
    for entry in REGISTRY {
        assert!(
            committed(entry.info) == xml::model_description(entry.info),
            "modelDescription/{}.xml is stale: run `cargo xtask xml`",
            entry.info.model_identifier
        );
    }
}

/// docs/fmus.md carries each FMU's variable table between markers (`cargo xtask xml`).
#[test]
fn the_fmu_guide_lists_the_current_variables() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/fmus.md");
    let guide = std::fs::read_to_string(path).expect("docs/fmus.md");
    for entry in REGISTRY {
        let id = entry.info.model_identifier;
        let begin = format!("<!-- begin variables {id} -->\n");
        let end = format!("<!-- end variables {id} -->");
        let from = guide
            .find(&begin)
            .unwrap_or_else(|| panic!("no {begin:?} in docs/fmus.md"));
        let to = guide
            .find(&end)
            .unwrap_or_else(|| panic!("no {end:?} in docs/fmus.md"));
        assert!(
            guide[from + begin.len()..to] == xml::variables_markdown(entry.info),
            "the {id} table in docs/fmus.md is stale: run `cargo xtask xml`"
        );
    }
}

fn attr<'a>(node: roxmltree::Node<'a, 'a>, name: &str) -> Option<&'a str> {
    node.attribute(name)
}

#[test]
fn the_xml_declares_exactly_the_code_table() {
    for entry in REGISTRY {
        let info = entry.info;
        let text = committed(info);
        let doc = roxmltree::Document::parse(&text).expect("well-formed XML");
        let root = doc.root_element();
        assert_eq!(attr(root, "fmiVersion"), Some("2.0"));
        assert_eq!(attr(root, "guid"), Some(info.guid));
        let child = |name: &str| {
            root.children()
                .find(|n| n.has_tag_name(name))
                .unwrap_or_else(|| panic!("<{name}>"))
        };
        let cs = child("CoSimulation");
        assert_eq!(attr(cs, "modelIdentifier"), Some(info.model_identifier));
        for flag in [
            "canHandleVariableCommunicationStepSize",
            "canGetAndSetFMUstate",
            "canSerializeFMUstate",
        ] {
            assert_eq!(attr(cs, flag), Some("true"), "{flag}");
        }
        let dd = info.provides_directional_derivative.to_string();
        assert_eq!(attr(cs, "providesDirectionalDerivative"), Some(dd.as_str()));

        let units: Vec<&str> = child("UnitDefinitions")
            .children()
            .filter(|n| n.has_tag_name("Unit"))
            .filter_map(|n| attr(n, "name"))
            .collect();
        let types: Vec<&str> = child("TypeDefinitions")
            .children()
            .filter(|n| n.has_tag_name("SimpleType"))
            .filter_map(|n| attr(n, "name"))
            .collect();
        let categories: Vec<&str> = child("LogCategories")
            .children()
            .filter(|n| n.has_tag_name("Category"))
            .filter_map(|n| attr(n, "name"))
            .collect();
        let expected: Vec<&str> = Category::ALL.iter().map(|c| c.name()).collect();
        assert_eq!(categories, expected);

        let scalars: Vec<_> = child("ModelVariables")
            .children()
            .filter(|n| n.has_tag_name("ScalarVariable"))
            .collect();
        assert_eq!(scalars.len(), info.variables.len());
        for (node, v) in scalars.iter().zip(info.variables) {
            assert_eq!(attr(*node, "name"), Some(v.name));
            assert_eq!(
                attr(*node, "valueReference"),
                Some(v.vr.to_string().as_str())
            );
            let causality = match v.causality {
                Causality::Parameter => "parameter",
                Causality::Input => "input",
                Causality::Output => "output",
            };
            assert_eq!(attr(*node, "causality"), Some(causality), "{}", v.name);
            let variability = match v.variability {
                Variability::Fixed => "fixed",
                Variability::Tunable => "tunable",
                Variability::Continuous => "continuous",
                Variability::Discrete => "discrete",
            };
            assert_eq!(attr(*node, "variability"), Some(variability), "{}", v.name);
            let element = node
                .children()
                .find(|n| n.is_element())
                .expect("type element");
            let start = attr(element, "start");
            match v.ty {
                VarType::Real {
                    unit,
                    start: s,
                    min,
                    max,
                    nominal,
                } => {
                    assert!(element.has_tag_name("Real"), "{}", v.name);
                    assert_eq!(attr(element, "unit"), unit.map(|u| u.name), "{}", v.name);
                    if let Some(u) = unit {
                        assert!(units.contains(&u.name), "unit {} declared", u.name);
                    }
                    assert_eq!(start.map(|s| s.parse::<f64>().unwrap()), s, "{}", v.name);
                    let real = |name| attr(element, name).map(|s| s.parse::<f64>().unwrap());
                    assert_eq!(real("min"), min, "{} min", v.name);
                    assert_eq!(real("max"), max, "{} max", v.name);
                    assert_eq!(real("nominal"), nominal, "{} nominal", v.name);
                }
                VarType::Integer { start: s, min, max } => {
                    assert!(element.has_tag_name("Integer"), "{}", v.name);
                    assert_eq!(start.map(|s| s.parse::<i32>().unwrap()), s, "{}", v.name);
                    let integer = |name| attr(element, name).map(|s| s.parse::<i32>().unwrap());
                    assert_eq!(integer("min"), min, "{} min", v.name);
                    assert_eq!(integer("max"), max, "{} max", v.name);
                }
                VarType::Boolean { start: s } => {
                    assert!(element.has_tag_name("Boolean"), "{}", v.name);
                    assert_eq!(start.map(|s| s == "true"), s, "{}", v.name);
                }
                VarType::Enumeration { declared, start: s } => {
                    assert!(element.has_tag_name("Enumeration"), "{}", v.name);
                    assert_eq!(attr(element, "declaredType"), Some(declared.name));
                    assert!(types.contains(&declared.name));
                    assert_eq!(start.map(|s| s.parse::<i32>().unwrap()), s, "{}", v.name);
                }
            }
        }

        // ModelStructure/Outputs: every output once, depending on exactly its inputs.
        let index_of = |vr: u32| 1 + info.variables.iter().position(|v| v.vr == vr).unwrap();
        let outputs: Vec<_> = child("ModelStructure")
            .children()
            .find(|n| n.has_tag_name("Outputs"))
            .expect("<Outputs>")
            .children()
            .filter(|n| n.has_tag_name("Unknown"))
            .map(|n| {
                let index: usize = attr(n, "index").unwrap().parse().unwrap();
                let deps: Vec<usize> = attr(n, "dependencies")
                    .unwrap()
                    .split_whitespace()
                    .map(|d| d.parse().unwrap())
                    .collect();
                (index, deps)
            })
            .collect();
        let expected: Vec<(usize, Vec<usize>)> = info
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .map(|v| {
                (
                    index_of(v.vr),
                    v.depends_on.iter().map(|&d| index_of(d)).collect(),
                )
            })
            .collect();
        assert_eq!(outputs, expected);
    }
}
