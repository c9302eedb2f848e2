//! The coupled system as SSP 1.0 archives, `fmu-build/SliderCrankBearing.ssp`: the committed
//! `modelDescription/SliderCrankBearing.ssd` (as `SystemStructure.ssd`) and its parameter set
//! `modelDescription/SliderCrankBearing.ssv`, with the FMUs the SSD names, fresh from `cargo xtask fmu`;
//! and one archive per further parameter set of [`VARIANTS`] (the same SSD and FMUs, that set
//! packed where the SSD binds its parameters).
//!
//! Before packing, the parameter set is checked against the FMUs' model descriptions, so that
//! what a tool applies from it is what we meant: every name is `<component>.<parameter>` of a
//! component in the SSD, the value's type is the variable's, and an enumeration is bound as
//! `ssv:Integer` with one of its items' values. SSP's own `ssv:Enumeration` (an item name) is
//! refused: OMSimulator cannot apply it and fmpy passes it to `int()`; FMI 2.0 sets an
//! enumeration through fmi2SetInteger, so its integer value is what every tool understands.

use crate::fmu::write_zip;
use crate::{root, Result};
use roxmltree::{Document, Node};
use std::collections::HashMap;
use std::fs;
use std::path::{Path, PathBuf};

const NAME: &str = "SliderCrankBearing";

/// Each shipped archive's name and the committed parameter set it binds.
pub const VARIANTS: [(&str, &str); 2] = [
    (NAME, "SliderCrankBearing.ssv"),
    // The finite film with mass-conserving cavitation, whose film content is a state.
    (
        "SliderCrankBearingMassConserving",
        "SliderCrankBearingMassConserving.ssv",
    ),
];

/// An FMU just built: its archive and its modelDescription.xml.
pub struct BuiltFmu {
    pub identifier: String,
    pub archive: PathBuf,
    pub model_description: String,
}

/// Writes every archive of [`VARIANTS`] into `out_dir`; returns their paths.
pub fn write_ssps(out_dir: &Path, fmus: &[BuiltFmu]) -> Result<Vec<PathBuf>> {
    VARIANTS
        .iter()
        .map(|&(archive, ssv)| write_ssp(out_dir, fmus, archive, ssv))
        .collect()
}

/// Writes `<out_dir>/<archive>.ssp` from the committed SSD, the committed parameter set `ssv`
/// (packed as the SSD's bound `resources/SliderCrankBearing.ssv`) and `fmus`.
fn write_ssp(out_dir: &Path, fmus: &[BuiltFmu], archive: &str, ssv: &str) -> Result<PathBuf> {
    let read = |path: PathBuf| {
        fs::read_to_string(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))
    };
    let ssd_path = root().join("modelDescription").join(format!("{NAME}.ssd"));
    let ssd_text = read(ssd_path.clone())?;
    let ssd = parse(&ssd_text, &ssd_path)?;
    let ssv_entry = format!("resources/{NAME}.ssv");
    let ssv_path = root().join("modelDescription").join(ssv);
    let ssv_text = read(ssv_path.clone())?;
    let ssv = parse(&ssv_text, &ssv_path)?;

    let bindings: Vec<&str> = elements(&ssd, "ParameterBinding")
        .filter_map(|b| b.attribute("source"))
        .collect();
    if bindings != [ssv_entry.as_str()] {
        return Err(format!(
            "{}: the system must bind exactly {ssv_entry}, not {bindings:?}",
            ssd_path.display()
        ));
    }

    // Each component's FMU, by the name the SSV uses for it.
    let mut components = HashMap::new();
    let mut entries: Vec<(String, Vec<u8>)> = vec![
        ("SystemStructure.ssd".into(), ssd_text.as_bytes().to_vec()),
        (ssv_entry.clone(), ssv_text.as_bytes().to_vec()),
    ];
    for component in elements(&ssd, "Component") {
        let (Some(name), Some(source)) =
            (component.attribute("name"), component.attribute("source"))
        else {
            return Err(format!(
                "{}: a Component without name or source",
                ssd_path.display()
            ));
        };
        let fmu = fmus
            .iter()
            .find(|f| source == format!("resources/{}.fmu", f.identifier))
            .ok_or_else(|| {
                format!(
                    "{}: component {name}: no FMU built for {source}",
                    ssd_path.display()
                )
            })?;
        let bytes = fs::read(&fmu.archive)
            .map_err(|e| format!("cannot read {}: {e}", fmu.archive.display()))?;
        components.insert(name, (parse(&fmu.model_description, &fmu.archive)?, fmu));
        entries.push((source.to_owned(), bytes));
    }

    for parameter in elements(&ssv, "Parameter") {
        let name = parameter.attribute("name").unwrap_or_default();
        check_parameter(name, parameter, &components)
            .map_err(|e| format!("{}: parameter {name}: {e}", ssv_path.display()))?;
    }

    let path = out_dir.join(format!("{archive}.ssp"));
    let entries: Vec<(String, &[u8])> = entries.iter().map(|(n, d)| (n.clone(), &d[..])).collect();
    write_zip(&path, &entries)?;
    Ok(path)
}

fn parse<'a>(text: &'a str, path: &Path) -> Result<Document<'a>> {
    Document::parse(text).map_err(|e| format!("{}: {e}", path.display()))
}

/// The elements called `local_name` (any namespace) in document order.
fn elements<'a, 'i>(
    doc: &'a Document<'i>,
    local_name: &'a str,
) -> impl Iterator<Item = Node<'a, 'i>> {
    doc.descendants()
        .filter(move |n| n.is_element() && n.tag_name().name() == local_name)
}

fn check_parameter(
    name: &str,
    parameter: Node,
    components: &HashMap<&str, (Document, &BuiltFmu)>,
) -> Result {
    let (component, variable) = name.split_once('.').ok_or("not <component>.<variable>")?;
    let (description, fmu) = components
        .get(component)
        .ok_or_else(|| format!("no component '{component}' in the system"))?;
    let scalar = description
        .descendants()
        .find(|n| n.has_tag_name("ScalarVariable") && n.attribute("name") == Some(variable))
        .ok_or_else(|| format!("{} has no variable '{variable}'", fmu.identifier))?;
    if scalar.attribute("causality") != Some("parameter") {
        return Err(format!("{}.{variable} is not a parameter", fmu.identifier));
    }
    let declared = scalar
        .children()
        .find(Node::is_element)
        .ok_or("a ScalarVariable without a type")?;
    let bound = parameter
        .children()
        .find(Node::is_element)
        .ok_or("no value")?;
    let (declared_type, bound_type) = (declared.tag_name().name(), bound.tag_name().name());
    let value = bound.attribute("value").ok_or("no value attribute")?;
    match (declared_type, bound_type) {
        ("Real", "Real") => value
            .parse::<f64>()
            .map(drop)
            .map_err(|e| format!("'{value}': {e}")),
        ("Integer", "Integer") => value
            .parse::<i32>()
            .map(drop)
            .map_err(|e| format!("'{value}': {e}")),
        ("Boolean", "Boolean") | ("String", "String") => Ok(()),
        ("Enumeration", "Integer") => {
            let type_name = declared.attribute("declaredType").unwrap_or_default();
            let items: Vec<(&str, &str)> = description
                .descendants()
                .find(|n| n.has_tag_name("SimpleType") && n.attribute("name") == Some(type_name))
                .into_iter()
                .flat_map(|t| t.descendants().filter(|n| n.has_tag_name("Item")))
                .filter_map(|item| Some((item.attribute("value")?, item.attribute("name")?)))
                .collect();
            if items.iter().any(|(v, _)| *v == value) {
                Ok(())
            } else {
                Err(format!("{value} is not an item of {type_name} ({items:?})"))
            }
        }
        ("Enumeration", "Enumeration") => Err(format!(
            "bind the enumeration as <ssv:Integer> with the item's value, not the name '{value}' \
             (OMSimulator rejects ssv:Enumeration, fmpy cannot apply it)"
        )),
        _ => Err(format!(
            "{declared_type} variable bound as ssv:{bound_type}"
        )),
    }
}
