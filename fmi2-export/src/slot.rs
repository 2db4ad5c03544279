//! FMU states behind the host's opaque pointers (`fmi2FMUstate`, and FMI
//! 3.0's `fmi3FMUState`: both `void*`): made, read, overwritten, serialised
//! and freed here, for either edition's C boundary. Each function checks its
//! pointers; the caller vouches that a non-NULL state is one this FMU made.

use std::ffi::c_void;
use std::ptr;

use crate::ffi::{input_slice, output_slice};
use crate::instance::Instance;
use crate::model::Model;
use crate::snapshot::Snapshot;

/// What the host holds: NULL or a `Box<Snapshot<M>>` made here.
pub type Slot = *mut c_void;

/// Puts `snapshot` into the host's slot: a new state if the slot is NULL,
/// else the state it holds is overwritten (FMI 2.0, 2.1.8; FMI 3.0, 2.2.6.4).
///
/// # Safety
/// `slot` is non-NULL, valid, and holds NULL or a state this FMU made.
unsafe fn store<M: Model>(slot: *mut Slot, snapshot: Snapshot<M>) {
    // SAFETY: per the contract.
    let slot = unsafe { &mut *slot };
    if slot.is_null() {
        *slot = Box::into_raw(Box::new(snapshot)) as Slot;
    } else {
        // SAFETY: a non-NULL slot holds a Snapshot<M> made by Box::into_raw here.
        unsafe { *(*slot as *mut Snapshot<M>) = snapshot };
    }
}

/// The state behind a non-NULL pointer.
///
/// # Safety
/// `state` is NULL or a state this FMU made and has not freed.
unsafe fn snapshot<'a, M: Model>(state: Slot) -> Result<&'a Snapshot<M>, String> {
    if state.is_null() {
        return Err("argument FMUstate is NULL".into());
    }
    // SAFETY: per the contract.
    Ok(unsafe { &*(state as *const Snapshot<M>) })
}

/// `GetFMUstate`.
///
/// # Safety
/// `slot` is NULL or valid, holding NULL or a state this FMU made.
pub unsafe fn get<M: Model>(instance: &Instance<M>, slot: *mut Slot) -> Result<(), String> {
    if slot.is_null() {
        return Err("argument FMUstate is NULL".into());
    }
    // SAFETY: the host's valid slot.
    unsafe { store(slot, instance.capture()) };
    Ok(())
}

/// `SetFMUstate`.
///
/// # Safety
/// `state` is NULL or a state this FMU made and has not freed.
pub unsafe fn set<M: Model>(instance: &mut Instance<M>, state: Slot) -> Result<(), String> {
    // SAFETY: per the contract.
    let snapshot = unsafe { snapshot::<M>(state) }?;
    restorable(instance, snapshot)?;
    instance.restore(snapshot);
    Ok(())
}

/// Refuses a state of the other interface's own modes: it has no meaning in
/// `instance`. Deserialising refuses it too, so that a state the FMU accepts
/// is one it can set.
fn restorable<M: Model>(instance: &Instance<M>, snapshot: &Snapshot<M>) -> Result<(), String> {
    match snapshot.state.interface().filter(|&i| i != instance.interface) {
        Some(theirs) => Err(format!(
            "FMUstate was taken in state {} of {}: it cannot be restored into this instance of {}",
            snapshot.state,
            theirs.name(),
            instance.interface.name()
        )),
        None => Ok(()),
    }
}

/// `FreeFMUstate`: frees the state in the slot and empties the slot; NULL is a no-op.
///
/// # Safety
/// `slot` is NULL or valid, holding NULL or a state this FMU made.
pub unsafe fn free<M: Model>(slot: *mut Slot) -> Result<(), String> {
    if slot.is_null() {
        return Ok(());
    }
    // SAFETY: valid pointer to the host's slot.
    let slot = unsafe { &mut *slot };
    if !slot.is_null() {
        // SAFETY: made by Box::into_raw in this FMU and freed once.
        drop(unsafe { Box::from_raw(*slot as *mut Snapshot<M>) });
        *slot = ptr::null_mut();
    }
    Ok(())
}

/// `SerializedFMUstateSize`.
///
/// # Safety
/// `state` as for [`set`]; `size` NULL or writable.
pub unsafe fn serialized_size<M: Model>(instance: &Instance<M>, state: Slot, size: *mut usize) -> Result<(), String> {
    // SAFETY: per the contract.
    let data = instance.serialize(unsafe { snapshot::<M>(state) }?);
    // SAFETY: per the contract.
    unsafe { output_slice(size, 1, "size") }?[0] = data.len();
    Ok(())
}

/// `SerializeFMUstate`: the bytes into the host's buffer of `size` bytes.
///
/// # Safety
/// `state` as for [`set`]; `bytes` has room for `size` bytes.
pub unsafe fn serialize<M: Model>(instance: &Instance<M>, state: Slot, bytes: *mut u8, size: usize) -> Result<(), String> {
    // SAFETY: per the contract.
    let data = instance.serialize(unsafe { snapshot::<M>(state) }?);
    if size < data.len() {
        return Err(format!("size = {size} is too small: the serialised state needs {} bytes (fmi2SerializedFMUstateSize)", data.len()));
    }
    // SAFETY: `bytes` has room for `size` >= data.len() bytes.
    unsafe { output_slice(bytes, data.len(), "serializedState") }?.copy_from_slice(&data);
    Ok(())
}

/// `DeSerializeFMUstate`: a state from `size` bytes into the host's slot.
///
/// # Safety
/// `bytes` holds `size` bytes; `slot` as for [`get`].
pub unsafe fn deserialize<M: Model>(instance: &Instance<M>, bytes: *const u8, size: usize, slot: *mut Slot) -> Result<(), String> {
    if slot.is_null() {
        return Err("argument FMUstate is NULL".into());
    }
    // SAFETY: `bytes` holds `size` bytes.
    let snapshot = instance.deserialize(unsafe { input_slice(bytes, size, "serializedState") }?)?;
    restorable(instance, &snapshot)?;
    // SAFETY: the host's valid slot.
    unsafe { store(slot, snapshot) };
    Ok(())
}
