//! Generates `modelDescription.xml` and `documentation/index.html` from a [`ModelInfo`].
//!
//! Generated rather than hand-written so that the XML cannot drift from the table the layer
//! enforces; the committed copy under `modelDescription/` is compared with this output by a
//! test, and `cargo xtask xml` rewrites it. (fmi-schema's serializer is not used: its output
//! fails fmpy's schema check.)
#![forbid(unsafe_code)]

use super::logging::Category;
use super::variables::{Causality, ModelInfo, VarType, Variability, Variable, POSITIVE};
use std::fmt::Write;

/// Escapes text for an XML attribute value or element content.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for ch in text.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            _ => out.push(ch),
        }
    }
    out
}

/// Shortest decimal that parses back to the same f64 (Rust's Debug form: `2e-5`, `0.0117`)
/// — valid xs:double.
fn real(value: f64) -> String {
    format!("{value:?}")
}

fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
    }
}

fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Continuous => "continuous",
        Variability::Discrete => "discrete",
    }
}

/// `initial` is written explicitly (the defaults of the standard's table would give the same)
/// so a reader of the XML need not look them up.
fn initial(v: &Variable) -> Option<&'static str> {
    match v.causality {
        Causality::Parameter => Some("exact"),
        Causality::Output => Some("calculated"),
        Causality::Input => None, // inputs must not have `initial`
    }
}

fn scalar_variable(out: &mut String, v: &Variable) {
    let _ = write!(
        out,
        "    <ScalarVariable name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{}\" variability=\"{}\"",
        escape(v.name),
        v.vr,
        escape(v.description),
        causality(v.causality),
        variability(v.variability)
    );
    if let Some(initial) = initial(v) {
        let _ = write!(out, " initial=\"{initial}\"");
    }
    out.push_str(">\n      ");
    match v.ty {
        VarType::Real {
            unit,
            start,
            min,
            max,
            nominal,
        } => {
            out.push_str("<Real");
            if let Some(unit) = unit {
                let _ = write!(out, " unit=\"{}\"", escape(unit.name));
            }
            // The schema's attribute order: unit, min, max, nominal, start.
            for (name, value) in [("min", min), ("max", max), ("nominal", nominal)] {
                if let Some(value) = value {
                    let _ = write!(out, " {name}=\"{}\"", real(value));
                }
            }
            if let Some(start) = start {
                let _ = write!(out, " start=\"{}\"", real(start));
            }
        }
        VarType::Integer { start, min, max } => {
            out.push_str("<Integer");
            for (name, value) in [("min", min), ("max", max)] {
                if let Some(value) = value {
                    let _ = write!(out, " {name}=\"{value}\"");
                }
            }
            if let Some(start) = start {
                let _ = write!(out, " start=\"{start}\"");
            }
        }
        VarType::Boolean { start } => {
            out.push_str("<Boolean");
            if let Some(start) = start {
                let _ = write!(out, " start=\"{start}\"");
            }
        }
        VarType::Enumeration { declared, start } => {
            let _ = write!(
                out,
                "<Enumeration declaredType=\"{}\"",
                escape(declared.name)
            );
            if let Some(start) = start {
                let _ = write!(out, " start=\"{start}\"");
            }
        }
    }
    out.push_str("/>\n    </ScalarVariable>\n");
}

fn indices(info: &ModelInfo, variables: impl Iterator<Item = &'static Variable>) -> String {
    let list: Vec<String> = variables
        .filter_map(|v| info.index_of(v.ty.access(), v.vr))
        .map(|i| i.to_string())
        .collect();
    list.join(" ")
}

fn model_structure(out: &mut String, info: &ModelInfo) {
    let outputs: Vec<&'static Variable> = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect();
    let real_input = |vr: &u32| {
        info.variables
            .iter()
            .find(|v| v.vr == *vr && v.causality == Causality::Input)
    };
    out.push_str("  <ModelStructure>\n    <Outputs>\n");
    for v in &outputs {
        let index = info.index_of(v.ty.access(), v.vr).unwrap_or(0);
        let deps = indices(info, v.depends_on.iter().filter_map(real_input));
        let _ = writeln!(
            out,
            "      <Unknown index=\"{index}\" dependencies=\"{deps}\"/>"
        );
    }
    out.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    // During initialization the parameters are knowns too, and every output depends on them.
    let parameters = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Parameter);
    for v in &outputs {
        let index = info.index_of(v.ty.access(), v.vr).unwrap_or(0);
        let mut knowns: Vec<&'static Variable> = parameters.clone().collect();
        knowns.extend(v.depends_on.iter().filter_map(real_input));
        let deps = indices(info, knowns.into_iter());
        let _ = writeln!(
            out,
            "      <Unknown index=\"{index}\" dependencies=\"{deps}\"/>"
        );
    }
    out.push_str("    </InitialUnknowns>\n  </ModelStructure>\n");
}

/// The complete modelDescription.xml (FMI 2.0, co-simulation only), as committed under
/// modelDescription/: `version` is the crate version, and no generationDateAndTime, so the
/// file depends on the source only.
pub fn model_description(info: &ModelInfo) -> String {
    model_description_generated(info, None)
}

/// [`model_description`] with `generationDateAndTime` = `generated` (an xs:dateTime such as
/// `2026-12-15T15:37:20Z`), as packaged: the xtask stamps the commit time there, so the same
/// commit packages the same bytes.
pub fn model_description_generated(info: &ModelInfo, generated: Option<&str>) -> String {
    let generated = generated
        .map(|date| format!(" generationDateAndTime=\"{}\"", escape(date)))
        .unwrap_or_default();
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    out.push_str("<!-- Generated from the variable table in src/fmus by `cargo xtask xml`; do not edit. -->\n");
    let _ = writeln!(
        out,
        "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{}\" guid=\"{}\" description=\"{}\" \
         version=\"{version}\" generationTool=\"lubejoint {version}\"{generated} \
         variableNamingConvention=\"flat\" numberOfEventIndicators=\"0\">",
        escape(info.model_name),
        escape(info.guid),
        escape(info.description),
        version = env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        out,
        "  <CoSimulation modelIdentifier=\"{}\" needsExecutionTool=\"false\" \
         canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\" \
         maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\" \
         canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\" \
         canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" \
         providesDirectionalDerivative=\"{}\"/>",
        escape(info.model_identifier),
        info.provides_directional_derivative
    );
    out.push_str("  <UnitDefinitions>\n");
    const BASE: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
    for unit in info.units {
        let _ = write!(
            out,
            "    <Unit name=\"{}\">\n      <BaseUnit",
            escape(unit.name)
        );
        for (name, exponent) in BASE.iter().zip(unit.base) {
            if exponent != 0 {
                let _ = write!(out, " {name}=\"{exponent}\"");
            }
        }
        out.push_str("/>\n    </Unit>\n");
    }
    out.push_str("  </UnitDefinitions>\n  <TypeDefinitions>\n");
    for ty in info.enum_types {
        let _ = writeln!(
            out,
            "    <SimpleType name=\"{}\" description=\"{}\">\n      <Enumeration>",
            escape(ty.name),
            escape(ty.description)
        );
        for item in ty.items {
            let _ = writeln!(
                out,
                "        <Item name=\"{}\" value=\"{}\" description=\"{}\"/>",
                escape(item.name),
                item.value,
                escape(item.description)
            );
        }
        out.push_str("      </Enumeration>\n    </SimpleType>\n");
    }
    out.push_str("  </TypeDefinitions>\n  <LogCategories>\n");
    for category in Category::ALL {
        let _ = writeln!(
            out,
            "    <Category name=\"{}\" description=\"{}\"/>",
            category.name(),
            escape(category.description())
        );
    }
    let e = info.default_experiment;
    let _ = writeln!(
        out,
        "  </LogCategories>\n  <DefaultExperiment startTime=\"{}\" stopTime=\"{}\" tolerance=\"{}\" stepSize=\"{}\"/>",
        real(e.start_time),
        real(e.stop_time),
        real(e.tolerance),
        real(e.step_size)
    );
    out.push_str("  <ModelVariables>\n");
    for (i, v) in info.variables.iter().enumerate() {
        let _ = writeln!(out, "    <!-- index {} -->", i + 1);
        scalar_variable(&mut out, v);
    }
    out.push_str("  </ModelVariables>\n");
    model_structure(&mut out, info);
    out.push_str("</fmiModelDescription>\n");
    out
}

/// documentation/index.html: the variable table and the model's conventions.
pub fn documentation(info: &ModelInfo) -> String {
    let mut out = String::new();
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{0}</title>\n\
         <style>body{{font-family:sans-serif;max-width:60em;margin:auto}}table{{border-collapse:collapse}}\
         td,th{{border:1px solid #999;padding:2px 6px;text-align:left}}</style>\n</head>\n<body>\n\
         <h1>{0}</h1>\n<p>{1}</p>\n<p>FMI 2.0 co-simulation, GUID <code>{2}</code>.</p>\n",
        escape(info.model_name),
        escape(info.description),
        escape(info.guid)
    );
    out.push_str(info.documentation_html);
    out.push_str(
        "<h2>Variables</h2>\n<table>\n<tr><th>name</th><th>value reference</th><th>causality</th>\
         <th>type</th><th>unit</th><th>start</th><th>range</th><th>description</th></tr>\n",
    );
    for v in info.variables {
        let (ty, unit, start) = type_unit_start(v);
        let _ = writeln!(
            out,
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(v.name),
            v.vr,
            causality(v.causality),
            escape(&ty),
            escape(&unit),
            escape(&start),
            escape(&range(v)),
            escape(v.description)
        );
    }
    out.push_str("</table>\n<h2>Log categories</h2>\n<ul>\n");
    for category in Category::ALL {
        let _ = writeln!(
            out,
            "<li><code>{}</code>: {}</li>",
            category.name(),
            escape(category.description())
        );
    }
    out.push_str("</ul>\n</body>\n</html>\n");
    out
}

/// A variable's type (with an enumeration's items), unit and start value as documentation text.
fn type_unit_start(v: &Variable) -> (String, String, String) {
    match v.ty {
        VarType::Real { unit, start, .. } => (
            "Real".to_string(),
            unit.map_or("1", |u| u.name).to_string(),
            start.map(real).unwrap_or_default(),
        ),
        VarType::Integer { start, .. } => (
            "Integer".into(),
            String::new(),
            start.map(|s| s.to_string()).unwrap_or_default(),
        ),
        VarType::Boolean { start } => (
            "Boolean".into(),
            String::new(),
            start.map(|s| s.to_string()).unwrap_or_default(),
        ),
        VarType::Enumeration { declared, start } => {
            let items: Vec<String> = declared
                .items
                .iter()
                .map(|i| format!("{} = {}", i.value, i.name))
                .collect();
            let start = start
                .and_then(|s| declared.item(s))
                .map(|i| i.name.to_string())
                .unwrap_or_default();
            (
                format!("Enumeration ({})", items.join(", ")),
                String::new(),
                start,
            )
        }
    }
}

/// The declared range (and nominal value) as documentation text: `> 0` for the strictly
/// positive minimum, brackets for inclusive bounds.
fn range(v: &Variable) -> String {
    let text = |value: f64| {
        if value == POSITIVE {
            "0".to_string()
        } else {
            real(value)
        }
    };
    let (min, max, nominal) = match v.ty {
        VarType::Real {
            min, max, nominal, ..
        } => (min.map(text), max.map(text), nominal),
        VarType::Integer { min, max, .. } => {
            (min.map(|m| m.to_string()), max.map(|m| m.to_string()), None)
        }
        _ => (None, None, None),
    };
    let positive = matches!(
        v.ty,
        VarType::Real {
            min: Some(POSITIVE),
            ..
        }
    );
    let open = if positive { "(" } else { "[" };
    let mut out = match (min, max) {
        (Some(low), Some(high)) => format!("{open}{low}, {high}]"),
        (Some(_), None) if positive => "> 0".to_string(),
        (Some(low), None) => format!(">= {low}"),
        (None, Some(high)) => format!("<= {high}"),
        (None, None) => String::new(),
    };
    if let Some(nominal) = nominal {
        if !out.is_empty() {
            out.push_str("; ");
        }
        out.push_str(&format!("nominal {}", real(nominal)));
    }
    out
}

/// The variable table as Markdown, for docs/fmus.md (`cargo xtask xml` keeps it current).
pub fn variables_markdown(info: &ModelInfo) -> String {
    let cell = |text: &str| text.replace('|', "\\|");
    let mut out = String::from(
        "| name | vr | causality | type | unit | start | range | description |\n|---|---|---|---|---|---|---|---|\n",
    );
    for v in info.variables {
        let (ty, unit, start) = type_unit_start(v);
        let _ = writeln!(
            out,
            "| `{}` | {} | {} | {} | {} | {} | {} | {} |",
            v.name,
            v.vr,
            causality(v.causality),
            cell(&ty),
            cell(&unit),
            cell(&start),
            cell(&range(v)),
            cell(v.description)
        );
    }
    out
}
