//! [`Fmu`]: an imported FMU (its unpacked files, description and loaded binary), variables
//! by name, and pre-checked [`Selection`]s of value references for the per-step calls.

use std::collections::HashMap;
use std::ffi::CString;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::Arc;

use super::binding::{binary_path, Binding, Origin};
use super::description::{Causality, ModelDescription, ScalarType, ScalarVariable};
use super::error::{FmiError, ImportError};
use super::instance::{Instance, InstanceOptions};
use super::rules;
use super::status::PhaseSet;
use super::unpack::{unpack, UnpackLimits, Unpacked};
use super::uri::file_uri;

/// How to open an FMU.
#[derive(Clone, Debug, Default)]
pub struct OpenOptions {
    pub limits: UnpackLimits,
    /// Where the private temporary directory is created (default: the system's temporary
    /// directory). It must allow executing mapped files for the binary to load.
    pub temp_parent: Option<PathBuf>,
}

/// An imported FMU. Cheap to clone and shareable between threads; each thread creates its
/// own [`Instance`]. The unpacked files are deleted when the last clone and the last instance
/// are gone.
#[derive(Clone)]
pub struct Fmu {
    pub(crate) shared: Arc<Shared>,
}

pub(crate) struct Shared {
    pub(crate) id: u64,
    pub(crate) binding: Binding,
    pub(crate) description: ModelDescription,
    /// (base type, value reference) → indices of the variables (aliases) with it.
    refs: HashMap<(ScalarType, u32), Vec<usize>>,
    pub(crate) resource_uri: CString,
    resource_uri_text: String,
    pub(crate) live_instances: AtomicUsize,
    /// Set by an `fmi2Fatal` from any instance: the standard allows no further calls.
    pub(crate) fatal: AtomicBool,
    // Declared last: the directory is removed after the library is closed.
    unpacked: Unpacked,
}

static NEXT_ID: AtomicU64 = AtomicU64::new(1);

impl Fmu {
    /// Unpacks, reads and loads the `.fmu` at `path` with the default limits.
    pub fn open(path: impl AsRef<Path>) -> Result<Fmu, ImportError> {
        Self::open_with(path, &OpenOptions::default())
    }

    pub fn open_with(path: impl AsRef<Path>, options: &OpenOptions) -> Result<Fmu, ImportError> {
        let fmu = path.as_ref();
        let unpacked = unpack(fmu, &options.limits, options.temp_parent.as_deref())?;
        let root = unpacked.root();
        let description_path = root.join("modelDescription.xml");
        let bytes = fs::read(&description_path).map_err(|source| match source.kind() {
            io::ErrorKind::NotFound => ImportError::MissingModelDescription {
                fmu: fmu.to_owned(),
            },
            _ => ImportError::Io {
                path: description_path.clone(),
                action: "reading",
                source,
            },
        })?;
        let description = ModelDescription::from_bytes(&bytes).map_err(|source| {
            ImportError::ModelDescription {
                fmu: fmu.to_owned(),
                source: Box::new(source),
            }
        })?;
        let expected = binary_path(&description.co_simulation.model_identifier);
        let library = root.join(&expected);
        if !library.is_file() {
            return Err(ImportError::MissingBinary {
                fmu: fmu.to_owned(),
                expected,
                platforms: platforms(root),
            });
        }
        let binding = Binding::load(
            &library,
            &Origin {
                fmu: fmu.to_owned(),
                binary: expected,
            },
        )?;
        let resources = root.join("resources");
        let io_error = |action, source| ImportError::Io {
            path: resources.clone(),
            action,
            source,
        };
        fs::create_dir_all(&resources).map_err(|e| io_error("creating", e))?;
        let resources = fs::canonicalize(&resources).map_err(|e| io_error("resolving", e))?;
        let resource_uri_text = file_uri(&resources, true);
        let resource_uri = CString::new(resource_uri_text.clone()).map_err(|_| {
            io_error(
                "encoding",
                io::Error::new(io::ErrorKind::InvalidInput, "NUL byte in the path"),
            )
        })?;
        let mut refs: HashMap<(ScalarType, u32), Vec<usize>> = HashMap::new();
        for (index, variable) in description.variables.iter().enumerate() {
            refs.entry((variable.scalar_type().base(), variable.value_reference))
                .or_default()
                .push(index);
        }
        log::debug!(target: "railsim::fmi", "imported {} from {} into {}", description.model_name, fmu.display(), root.display());
        Ok(Fmu {
            shared: Arc::new(Shared {
                id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
                binding,
                description,
                refs,
                resource_uri,
                resource_uri_text,
                live_instances: AtomicUsize::new(0),
                fatal: AtomicBool::new(false),
                unpacked,
            }),
        })
    }

    pub fn description(&self) -> &ModelDescription {
        &self.shared.description
    }

    pub fn model_name(&self) -> &str {
        &self.shared.description.model_name
    }

    /// The `.fmu` file this was opened from.
    pub fn source(&self) -> &Path {
        self.shared.unpacked.source()
    }

    /// The private directory the FMU was unpacked into.
    pub fn root(&self) -> &Path {
        self.shared.unpacked.root()
    }

    /// The loaded binary.
    pub fn binary(&self) -> &Path {
        &self.shared.binding.path
    }

    /// The `fmuResourceLocation` passed to `fmi2Instantiate` (`file:///…/resources/`).
    pub fn resources_uri(&self) -> &str {
        &self.shared.resource_uri_text
    }

    /// The variable called `name`, or an error listing similar names.
    pub fn variable(&self, name: &str) -> Result<&ScalarVariable, FmiError> {
        self.shared.variable(name)
    }

    /// A checked selection of variables by name, all of one base type (Integer and
    /// Enumeration count as one), for `Instance::set_real` and friends.
    pub fn select<S: AsRef<str>>(&self, names: &[S]) -> Result<Selection, FmiError> {
        self.shared.select(names)
    }

    /// A checked selection by value reference, as the `fmi2Get…`/`fmi2Set…` functions take them.
    pub fn select_refs(
        &self,
        scalar_type: ScalarType,
        value_references: &[u32],
    ) -> Result<Selection, FmiError> {
        self.shared.select_refs(scalar_type, value_references)
    }

    /// A new instance named `name` with the default options (log captured, not visible, FMU
    /// debug logging off).
    pub fn instantiate(&self, name: &str) -> Result<Instance, FmiError> {
        self.instantiate_with(name, &InstanceOptions::default())
    }

    pub fn instantiate_with(
        &self,
        name: &str,
        options: &InstanceOptions,
    ) -> Result<Instance, FmiError> {
        Instance::new(Arc::clone(&self.shared), name, options)
    }
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmu")
            .field("model_name", &self.model_name())
            .field("source", &self.source())
            .field("root", &self.root())
            .finish_non_exhaustive()
    }
}

/// The platform directories under `binaries/`, for "missing binary" errors.
fn platforms(root: &Path) -> Vec<String> {
    let mut found: Vec<String> = fs::read_dir(root.join("binaries"))
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.file_type().is_ok_and(|t| t.is_dir()))
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    found.sort();
    found
}

impl Shared {
    pub(crate) fn variable(&self, name: &str) -> Result<&ScalarVariable, FmiError> {
        Ok(&self.description.variables[self.index_of(name)?])
    }

    fn index_of(&self, name: &str) -> Result<usize, FmiError> {
        self.description
            .variable_index(name)
            .ok_or_else(|| FmiError::UnknownVariable {
                name: name.to_owned(),
                model: self.description.model_name.clone(),
                suggestions: self
                    .description
                    .similar_names(name, 3)
                    .into_iter()
                    .map(str::to_owned)
                    .collect(),
            })
    }

    pub(crate) fn select<S: AsRef<str>>(&self, names: &[S]) -> Result<Selection, FmiError> {
        let mut selection = Selection::empty(self.id, None);
        for name in names {
            let name = name.as_ref();
            let index = self.index_of(name)?;
            let variable = &self.description.variables[index];
            let base = variable.scalar_type().base();
            match selection.base {
                None => selection.base = Some(base),
                Some(first_base) if first_base != base => {
                    let first = &self.description.variables[selection.indices[0]];
                    return Err(FmiError::MixedTypes {
                        first: first.name.clone(),
                        first_type: first.scalar_type(),
                        other: variable.name.clone(),
                        other_type: variable.scalar_type(),
                    });
                }
                Some(_) => {}
            }
            selection.push(index, variable, rules::settable_in(variable));
        }
        Ok(selection)
    }

    pub(crate) fn select_refs(
        &self,
        scalar_type: ScalarType,
        value_references: &[u32],
    ) -> Result<Selection, FmiError> {
        let base = scalar_type.base();
        let mut selection = Selection::empty(self.id, Some(base));
        for &value_reference in value_references {
            let aliases = self.refs.get(&(base, value_reference)).ok_or_else(|| {
                FmiError::UnknownValueReference {
                    value_reference,
                    scalar_type: base,
                    model: self.description.model_name.clone(),
                }
            })?;
            // Aliases share the value: it may be set whenever any of them may be. The alias
            // that is settable longest names the value in error messages.
            let mut settable = PhaseSet::EMPTY;
            let mut widest = (0, aliases[0]);
            for &index in aliases {
                let phases = rules::settable_in(&self.description.variables[index]);
                widest = widest.max((phases.len(), index));
                settable = settable.union(phases);
            }
            selection.push(widest.1, &self.description.variables[widest.1], settable);
        }
        Ok(selection)
    }
}

/// Variables of one base type, checked against the description once, to be set or read
/// many times: the per-call checks are then a few comparisons.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Selection {
    pub(crate) fmu_id: u64,
    /// `None` only while empty and built by name.
    pub(crate) base: Option<ScalarType>,
    pub(crate) refs: Vec<u32>,
    /// Variable indices, for error messages and the causality checks of derivative calls.
    pub(crate) indices: Vec<usize>,
    /// Phases in which all of them may be set.
    pub(crate) settable: PhaseSet,
    /// The causality they all have (`None` if they differ or there are none):
    /// the derivative calls check it once, not per variable and call.
    pub(crate) causality: Option<Causality>,
}

impl Selection {
    fn empty(fmu_id: u64, base: Option<ScalarType>) -> Selection {
        Selection {
            fmu_id,
            base,
            refs: Vec::new(),
            indices: Vec::new(),
            settable: rules::SET_VALUES,
            causality: None,
        }
    }

    fn push(&mut self, index: usize, variable: &ScalarVariable, settable: PhaseSet) {
        self.causality = match self.indices.is_empty() {
            true => Some(variable.causality),
            false => self.causality.filter(|&c| c == variable.causality),
        };
        self.refs.push(variable.value_reference);
        self.indices.push(index);
        self.settable = self.settable.intersection(settable);
    }

    pub fn len(&self) -> usize {
        self.refs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.refs.is_empty()
    }

    pub fn value_references(&self) -> &[u32] {
        &self.refs
    }

    /// The base type (`Enumeration` selections report `Integer`); `None` for an empty
    /// selection by name, which fits every type.
    pub fn scalar_type(&self) -> Option<ScalarType> {
        self.base
    }

    /// Positions of the selected variables in `ModelDescription::variables`.
    pub fn variable_indices(&self) -> &[usize] {
        &self.indices
    }

    /// Phases in which all selected variables may be set.
    pub fn settable_in(&self) -> PhaseSet {
        self.settable
    }
}
