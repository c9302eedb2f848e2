//! One co-simulation slave: an FMI 2.0 CS FMU loaded from its `.fmu` file through the `fmi`
//! crate's importer, with its variables looked up by name.
//!
//! This is the only place the master touches FMI; everything above it works with names and
//! plain numbers.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, FmuState, InstanceCS};
use fmi::fmi2::{Fmi2Error, Fmi2Status};
use fmi::schema::fmi2::{Causality, ScalarVariableElement};
use fmi::traits::{FmiImport, FmiInstance, FmiStatus};

use super::MasterError;

/// Outcome of one `fmi2DoStep` that the master can act on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepOutcome {
    Completed,
    /// The slave refused the step (e.g. film collapse); its state is as before the step's end
    /// is unknown, so the master restores a saved state.
    Discarded,
}

/// A loaded, instantiated FMU.
pub struct Slave {
    // Field order matters: the instance (and its loaded library) is dropped before the import,
    // which deletes the unpacked archive.
    instance: InstanceCS,
    _import: Fmi2Import,
    path: PathBuf,
    real_refs: HashMap<String, u32>,
    /// The Real inputs' value references, in modelDescription order.
    real_inputs: Vec<u32>,
    integer_refs: HashMap<String, u32>,
    /// For each Enumeration variable, its items' names and values (from its declaredType).
    enumeration_items: HashMap<String, Vec<(String, i32)>>,
    saved: Option<FmuState>,
}

impl Slave {
    /// Unpacks `path`, reads its modelDescription.xml and instantiates it for co-simulation.
    /// Each way this can fail has its own message: no such file, not a zip archive (corrupt
    /// or truncated), no or invalid modelDescription.xml, no co-simulation interface, no
    /// binary for this platform, a binary that does not load, an instance the binary refuses
    /// (typically a GUID that does not match it).
    pub fn load(path: &Path, instance_name: &str) -> Result<Self, MasterError> {
        let fail = |reason: String| MasterError::FmuLoad {
            path: path.to_path_buf(),
            reason,
        };
        if !path.is_file() {
            return Err(fail("no such file".into()));
        }
        // The description alone first: its errors are clearer than those of a full unpack.
        fmi::import::peek_descr_path(path).map_err(|e| fail(import_error(e)))?;
        let import: Fmi2Import = fmi::import::from_path(path).map_err(|e| fail(import_error(e)))?;
        let description = import.model_description();
        let Some(co_simulation) = &description.co_simulation else {
            return Err(fail(
                "modelDescription.xml declares no <CoSimulation> interface".into(),
            ));
        };
        let identifier = &co_simulation.model_identifier;
        let binary = import
            .shared_lib_path(identifier)
            .map_err(|e| fail(e.to_string()))?;
        if !import.archive_path().join(&binary).is_file() {
            return Err(fail(format!(
                "the archive has no binary {} for model identifier '{identifier}' on this \
                 platform (binaries in the archive: {})",
                binary.display(),
                binaries(import.archive_path())
            )));
        }
        let mut real_refs = HashMap::new();
        let mut real_inputs = Vec::new();
        let mut integer_refs = HashMap::new();
        for variable in description.get_model_variables() {
            match variable.elem {
                ScalarVariableElement::Real(_) => {
                    real_refs.insert(variable.name.clone(), variable.value_reference);
                    if variable.causality == Causality::Input {
                        real_inputs.push(variable.value_reference);
                    }
                }
                ScalarVariableElement::Integer(_) | ScalarVariableElement::Enumeration => {
                    integer_refs.insert(variable.name.clone(), variable.value_reference);
                }
                _ => {}
            }
        }
        let enumeration_items =
            enumeration_items(&import.archive_path().join("modelDescription.xml")).map_err(fail)?;
        let instance = import
            .instantiate_cs(instance_name, false, true)
            .map_err(|e| match e {
                fmi::Error::Instantiation => fail(format!(
                    "fmi2Instantiate refused to create an instance for GUID {} of \
                     modelDescription.xml; the FMU logged why (at error level, log target \
                     '{instance_name}'). The usual cause is a modelDescription.xml and a binary \
                     from different builds (GUID mismatch)",
                    description.guid
                )),
                e => fail(format!("cannot load the binary {}: {e}", binary.display())),
            })?;
        Ok(Self {
            instance,
            _import: import,
            path: path.to_path_buf(),
            real_refs,
            real_inputs,
            integer_refs,
            enumeration_items,
            saved: None,
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// True when the FMU declares a Real variable of this name.
    pub fn has_real(&self, name: &str) -> bool {
        self.real_refs.contains_key(name)
    }

    /// Value references of Real variables, in the order of `names`.
    pub fn real_refs(&self, names: &[&str]) -> Result<Vec<u32>, MasterError> {
        names
            .iter()
            .map(|name| {
                self.real_refs
                    .get(*name)
                    .copied()
                    .ok_or_else(|| self.unknown(name))
            })
            .collect()
    }

    fn unknown(&self, name: &str) -> MasterError {
        MasterError::UnknownVariable {
            fmu: self.path.clone(),
            name: name.to_string(),
        }
    }

    pub fn set_reals(&mut self, refs: &[u32], values: &[f64]) -> Result<(), MasterError> {
        let status = self.instance.set_real(refs, values);
        self.check(status, "fmi2SetReal")
    }

    pub fn get_reals(&mut self, refs: &[u32], values: &mut [f64]) -> Result<(), MasterError> {
        let status = self.instance.get_real(refs, values);
        self.check(status, "fmi2GetReal")
    }

    /// Sets a Real parameter by name.
    pub fn set_real_by_name(&mut self, name: &str, value: f64) -> Result<(), MasterError> {
        let vr = self.real_refs(&[name])?;
        self.set_reals(&vr, &[value])
    }

    /// Sets an Integer or Enumeration parameter by name.
    /// Sets an Enumeration variable to the item called `item` in its declared type.
    pub fn set_enumeration_by_name(&mut self, name: &str, item: &str) -> Result<(), MasterError> {
        let items = self
            .enumeration_items
            .get(name)
            .ok_or_else(|| self.unknown(name))?;
        let Some(&(_, value)) = items.iter().find(|(item_name, _)| item_name == item) else {
            let known: Vec<&str> = items.iter().map(|(n, _)| n.as_str()).collect();
            return Err(MasterError::Protocol(format!(
                "{}: enumeration '{name}' has no item '{item}' (its items: {})",
                self.path.display(),
                known.join(", ")
            )));
        };
        self.set_integer_by_name(name, value)
    }

    pub fn set_integer_by_name(&mut self, name: &str, value: i32) -> Result<(), MasterError> {
        let vr = *self
            .integer_refs
            .get(name)
            .ok_or_else(|| self.unknown(name))?;
        let status = self.instance.set_integer(&[vr], &[value]);
        self.check(status, "fmi2SetInteger")
    }

    /// setupExperiment + enterInitializationMode; parameters go in between this and `exit_init`.
    pub fn enter_init(&mut self, start_s: f64, stop_s: f64) -> Result<(), MasterError> {
        let result =
            FmiInstance::enter_initialization_mode(&mut self.instance, None, start_s, Some(stop_s));
        self.check(result, "fmi2EnterInitializationMode")
    }

    pub fn exit_init(&mut self) -> Result<(), MasterError> {
        let result = FmiInstance::exit_initialization_mode(&mut self.instance);
        self.check(result, "fmi2ExitInitializationMode")
    }

    pub fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<StepOutcome, MasterError> {
        match self.instance.do_step(t_s, h_s, true) {
            Ok(_) => Ok(StepOutcome::Completed),
            Err(Fmi2Error::Discard) => Ok(StepOutcome::Discarded),
            Err(e) => Err(self.call_failed("fmi2DoStep", e)),
        }
    }

    /// d(unknowns)/d(known) for one known input, by fmi2GetDirectionalDerivative.
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        known: u32,
        out: &mut [f64],
    ) -> Result<(), MasterError> {
        // The importer (fmi 0.8) asserts as many knowns as unknowns, which the standard does
        // not ask. Each known is passed once: the seed direction is completed with the FMU's
        // other Real inputs at seed 0 (they do not change the product), and a request for
        // more unknowns than the FMU has inputs is split into calls of that width.
        let mut knowns = vec![known];
        knowns.extend(self.real_inputs.iter().copied().filter(|&vr| vr != known));
        let mut seed = vec![0.0; knowns.len()];
        seed[0] = 1.0;
        let width = knowns.len();
        for (part, values) in unknowns.chunks(width).zip(out.chunks_mut(width)) {
            let n = part.len();
            let result =
                self.instance
                    .get_directional_derivative(part, &knowns[..n], &seed[..n], values);
            self.check(result, "fmi2GetDirectionalDerivative")?;
        }
        Ok(())
    }

    /// Saves the slave's state in its one reusable slot (fmi2GetFMUstate).
    pub fn save_state(&mut self) -> Result<(), MasterError> {
        match &self.saved {
            Some(state) => {
                let status = self.instance.update_fmu_state(state);
                self.check(status.ok(), "fmi2GetFMUstate")
            }
            None => {
                let state = self
                    .instance
                    .get_fmu_state()
                    .map_err(|e| self.call_failed("fmi2GetFMUstate", e))?;
                self.saved = Some(state);
                Ok(())
            }
        }
    }

    /// Restores the state saved by [`Slave::save_state`] (fmi2SetFMUstate).
    pub fn restore_state(&mut self) -> Result<(), MasterError> {
        let Some(state) = &self.saved else {
            return Err(MasterError::Protocol(
                "restore_state called before save_state".into(),
            ));
        };
        let status: Fmi2Status = self.instance.set_fmu_state(state);
        self.check(status.ok(), "fmi2SetFMUstate")
    }

    pub fn terminate(&mut self) -> Result<(), MasterError> {
        let result = FmiInstance::terminate(&mut self.instance);
        self.check(result, "fmi2Terminate")
    }

    fn check<T>(
        &self,
        result: Result<T, Fmi2Error>,
        call: &'static str,
    ) -> Result<(), MasterError> {
        result.map(|_| ()).map_err(|e| self.call_failed(call, e))
    }

    fn call_failed(&self, call: &'static str, status: Fmi2Error) -> MasterError {
        MasterError::FmiCall {
            fmu: self.path.clone(),
            call,
            status: status.to_string(),
        }
    }
}

/// What went wrong opening an FMU archive, in words that point at the file.
/// The items of every Enumeration variable's declared type, read from modelDescription.xml
/// (the `fmi` schema keeps neither the declaredType nor the items). An item's value is its
/// `value` attribute, or its 1-based position when that is absent (FMI 2.0 section 2.2.3).
fn enumeration_items(path: &Path) -> Result<HashMap<String, Vec<(String, i32)>>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let document = roxmltree::Document::parse(&text)
        .map_err(|e| format!("modelDescription.xml is not well-formed XML: {e}"))?;
    let element = |node: &roxmltree::Node, name: &str| node.is_element() && node.has_tag_name(name);
    let mut types: HashMap<&str, Vec<(String, i32)>> = HashMap::new();
    for simple_type in document.descendants().filter(|n| element(n, "SimpleType")) {
        let Some(enumeration) = simple_type.children().find(|n| element(n, "Enumeration")) else {
            continue;
        };
        let mut items = Vec::new();
        for (position, item) in enumeration
            .children()
            .filter(|n| element(n, "Item"))
            .enumerate()
        {
            let value = match item.attribute("value") {
                Some(v) => v
                    .parse()
                    .map_err(|_| format!("enumeration item value '{v}'"))?,
                None => position as i32 + 1,
            };
            items.push((
                item.attribute("name").unwrap_or_default().to_string(),
                value,
            ));
        }
        types.insert(simple_type.attribute("name").unwrap_or_default(), items);
    }
    let mut variables = HashMap::new();
    for variable in document
        .descendants()
        .filter(|n| element(n, "ScalarVariable"))
    {
        let Some(declared) = variable
            .children()
            .find(|n| element(n, "Enumeration"))
            .and_then(|e| e.attribute("declaredType"))
        else {
            continue;
        };
        let items = types.get(declared).ok_or_else(|| {
            format!(
                "enumeration type '{declared}' is used but not declared in modelDescription.xml"
            )
        })?;
        let name = variable.attribute("name").unwrap_or_default().to_string();
        variables.insert(name, items.clone());
    }
    Ok(variables)
}

fn import_error(error: fmi::Error) -> String {
    match error {
        fmi::Error::Zip(e) => {
            format!("not a valid .fmu (zip) archive, perhaps truncated or corrupt: {e}")
        }
        fmi::Error::ArchiveStructure(e) => format!("no readable modelDescription.xml: {e}"),
        fmi::Error::Schema(e) => format!("modelDescription.xml is invalid: {e}"),
        fmi::Error::Io(e) => format!("cannot unpack the archive: {e}"),
        e => e.to_string(),
    }
}

/// The files under `binaries/` of an unpacked FMU, for an error message.
fn binaries(archive: &Path) -> String {
    let platforms = std::fs::read_dir(archive.join("binaries"))
        .into_iter()
        .flatten();
    let mut found: Vec<String> = platforms
        .flatten()
        .flat_map(|platform| {
            let name = platform.file_name().to_string_lossy().into_owned();
            std::fs::read_dir(platform.path())
                .into_iter()
                .flatten()
                .flatten()
                .map(move |file| format!("{name}/{}", file.file_name().to_string_lossy()))
        })
        .collect();
    found.sort();
    if found.is_empty() {
        "none".into()
    } else {
        found.join(", ")
    }
}
