//! The variable table of one FMU while any of its instances lives, and the
//! GUID. The table is built when the first instance is made and freed with
//! the last: a process-wide heap static would be lost with the mapping when a
//! host unloads the library (`dlclose`, as fmpy and railsim do; see
//! tests/FUZZING.md, F5).

use std::sync::{Arc, Mutex, PoisonError, Weak};

use crate::variable::{Causality, Description, Type, Variable};

/// FNV-1a, 64 bit, from a given basis: small, dependency-free and stable.
pub fn fnv1a(basis: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(basis, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` from two FNV-1a hashes of `text`.
pub fn guid_of_text(text: &str) -> String {
    let a = fnv1a(0xcbf2_9ce4_8422_2325, text.as_bytes());
    let b = fnv1a(0x8422_2325_cbf2_9ce4, text.as_bytes());
    format!("{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}", a >> 32, (a >> 16) & 0xffff, a & 0xffff, b >> 48, b & 0xffff_ffff_ffff)
}

/// The GUID of a description: every field of every variable and the FMU's
/// identity, so that it changes whenever they change and never otherwise.
pub fn guid_of<B: std::fmt::Debug>(d: &Description<B>) -> String {
    if let Some(g) = &d.guid {
        return g.clone();
    }
    let mut text = format!("{}|{}|{:?}\n", d.model_identifier, d.version, d.state_magic);
    for v in &d.variables {
        text.push_str(&format!(
            "{}|{}|{:?}|{:?}|{}|{:?}|{:?}|{:?}|{:?}{}\n",
            v.name,
            v.value_reference,
            v.causality,
            v.ty,
            v.unit,
            v.display_unit,
            v.start.map(f64::to_bits),
            v.range,
            v.binding,
            // Only String parameters add a field, so other GUIDs stay as they were.
            v.text_start.as_ref().map(|s| format!("|{s:?}")).unwrap_or_default()
        ));
    }
    guid_of_text(&text)
}

pub struct Table<B> {
    pub description: Description<B>,
    pub guid: String,
    /// For each value reference, its index among the Real inputs.
    input_slot: Vec<Option<usize>>,
    /// How many of them are inputs (asked by every `fmi2SetRealInputDerivatives`).
    n_inputs: usize,
    /// Model Exchange: `(state, derivative)` value references, in the order of the state vector.
    states: Vec<(u32, u32)>,
}

impl<B: std::fmt::Debug> Table<B> {
    /// Checks the invariants the dispatch relies on: value reference = index,
    /// inputs Real with a start value.
    pub fn new(description: Description<B>) -> Table<B> {
        let mut next = 0;
        let mut input_slot = Vec::with_capacity(description.variables.len());
        for (i, v) in description.variables.iter().enumerate() {
            assert_eq!(v.value_reference as usize, i, "{}: value references must equal table positions", v.name);
            if v.causality == Causality::Input {
                assert!(v.ty == Type::Real, "{}: inputs must be Real", v.name);
                input_slot.push(Some(next));
                next += 1;
            } else {
                input_slot.push(None);
            }
        }
        let states: Vec<(u32, u32)> = description.variables.iter().filter_map(|v| v.derivative_of.map(|s| (s, v.value_reference))).collect();
        for &(s, d) in &states {
            let state = &description.variables[s as usize];
            assert!(state.causality == Causality::Local && state.ty == Type::Real, "{}: a state must be a Real local", state.name);
            assert_eq!(description.variables[d as usize].causality, Causality::Local, "derivatives are locals");
        }
        let guid = guid_of(&description);
        Table { description, guid, input_slot, n_inputs: next, states }
    }
}

impl<B> Table<B> {
    pub fn variables(&self) -> &[Variable<B>] {
        &self.description.variables
    }

    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }

    /// Model Exchange: `(state, derivative)` value references in state-vector order.
    pub fn states(&self) -> &[(u32, u32)] {
        &self.states
    }

    /// The position of a state in the state vector.
    pub fn state_index(&self, v: &Variable<B>) -> Option<usize> {
        self.states.iter().position(|&(s, _)| s == v.value_reference)
    }

    /// The position of a derivative's state in the state vector.
    pub fn derivative_index(&self, v: &Variable<B>) -> Option<usize> {
        self.states.iter().position(|&(_, d)| d == v.value_reference)
    }

    /// Index of `v` among the inputs, if it is one.
    pub fn input_slot(&self, v: &Variable<B>) -> Option<usize> {
        self.input_slot_of(v.value_reference)
    }

    /// Index among the inputs of the variable behind `vr`, if it is an input
    /// (and so a known Real): the whole check of an input's reference.
    pub fn input_slot_of(&self, vr: u32) -> Option<usize> {
        self.input_slot.get(vr as usize).copied().flatten()
    }

    /// Whether every value reference is known and of type `ty`: the cheap
    /// check of every `fmi2Get…`/`fmi2Set…` (the errors come from [`Table::variable`]).
    pub fn all_of_type(&self, vrs: &[u32], ty: Type) -> bool {
        let vars = self.variables();
        vrs.iter().all(|&vr| vars.get(vr as usize).is_some_and(|v| v.ty == ty))
    }

    /// The variable behind `vr`, if it has type `ty`; the error names both.
    pub fn variable(&self, vr: u32, ty: Type) -> Result<&Variable<B>, String> {
        let vars = self.variables();
        let v = vars.get(vr as usize).ok_or_else(|| format!("value reference {vr} is unknown: valid value references are 0 to {}", vars.len().saturating_sub(1)))?;
        if v.ty != ty {
            return Err(format!("variable {} (value reference {vr}) is of type {}, not {}", v.name, v.ty.as_str(), ty.as_str()));
        }
        Ok(v)
    }
}

/// The table while any instance lives (only a `Weak`, which holds no
/// allocation once reset); one per FMU, a static made by [`crate::export_fmu!`].
pub struct TableCache<B>(Mutex<Weak<Table<B>>>);

impl<B> TableCache<B> {
    pub const fn new() -> TableCache<B> {
        TableCache(Mutex::new(Weak::new()))
    }
}

impl<B> Default for TableCache<B> {
    fn default() -> Self {
        Self::new()
    }
}

/// One instance's hold on the table.
pub struct SharedTable<B: 'static> {
    table: Option<Arc<Table<B>>>,
    cache: &'static TableCache<B>,
}

impl<B: std::fmt::Debug + 'static> SharedTable<B> {
    pub fn acquire(cache: &'static TableCache<B>, build: impl FnOnce() -> Description<B>) -> SharedTable<B> {
        let mut current = cache.0.lock().unwrap_or_else(PoisonError::into_inner);
        let table = current.upgrade().unwrap_or_else(|| {
            let table = Arc::new(Table::new(build()));
            *current = Arc::downgrade(&table);
            table
        });
        SharedTable { table: Some(table), cache }
    }
}

impl<B: 'static> SharedTable<B> {
    /// A handle for the length of one call, so that variables can be
    /// borrowed while the instance changes.
    pub fn get(&self) -> Arc<Table<B>> {
        Arc::clone(self.held())
    }

    /// The table itself, for the hot calls: borrowed from this field alone,
    /// so the instance's other fields may change meanwhile (no reference count touched).
    pub fn borrow(&self) -> &Table<B> {
        self.held()
    }

    fn held(&self) -> &Arc<Table<B>> {
        self.table.as_ref().expect("taken only in drop")
    }
}

impl<B: 'static> Drop for SharedTable<B> {
    /// The last hold frees the table and resets the `Weak`, under the lock,
    /// so that no `acquire` upgrades it in between.
    fn drop(&mut self) {
        let mut current = self.cache.0.lock().unwrap_or_else(PoisonError::into_inner);
        drop(self.table.take());
        if current.strong_count() == 0 {
            *current = Weak::new();
        }
    }
}
