//! The shell's variable types under their FMI 3.0 names, and the checks of a
//! typed get or set in those names: the reused instance checks again, in the
//! FMI 2.0 names, which a call that passed here never meets.

use fmi2_export::{Table, Type};

use crate::time_value_reference;

/// `Float64` for Real, `Int32` for Integer: the FMI 3.0 types of the FMI 2.0 ones.
pub fn name(ty: Type) -> &'static str {
    match ty {
        Type::Real => "Float64",
        Type::Integer => "Int32",
        Type::Boolean => "Boolean",
        Type::String => "String",
    }
}

/// The name of the variable behind `vr`, `time` included.
pub fn variable_name<B>(table: &Table<B>, vr: u32) -> Option<&str> {
    if vr == time_value_reference(table) {
        return Some("time");
    }
    table.variables().get(vr as usize).map(|v| v.name.as_str())
}

fn unknown<B>(table: &Table<B>, vr: u32) -> String {
    format!("value reference {vr} is unknown: valid value references are 0 to {} (the last is the independent variable time)", time_value_reference(table))
}

/// Every value reference known and of the FMI 3.0 type `wanted` (`Float32`, `Int32`, …).
pub fn check<B>(table: &Table<B>, vrs: &[u32], wanted: &str) -> Result<(), String> {
    let time = time_value_reference(table);
    for &vr in vrs {
        let (variable, have) = match table.variables().get(vr as usize) {
            Some(v) => (v.name.as_str(), name(v.ty)),
            None if vr == time => ("time", "Float64"),
            None => return Err(unknown(table, vr)),
        };
        if have != wanted {
            return Err(format!("variable {variable} (value reference {vr}) is of type {have}, not {wanted}"));
        }
    }
    Ok(())
}

/// Every variable here is a scalar: one value per value reference.
pub fn check_count(n_value_references: usize, n_values: usize) -> Result<(), String> {
    if n_values != n_value_references {
        return Err(format!("nValues = {n_values} does not match nValueReferences = {n_value_references}: every variable of this FMU is a scalar (one value each)"));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tests::table;

    #[test]
    fn types_are_checked_in_fmi3_names_and_time_is_a_float64() {
        let t = table();
        assert_eq!(check(&t, &[0, 1, 8], "Float64"), Ok(()), "time (value reference 8) is a Float64");
        assert_eq!(check(&t, &[2], "Int32"), Ok(()));
        assert_eq!(check(&t, &[0], "Float32").unwrap_err(), "variable u (value reference 0) is of type Float64, not Float32");
        assert_eq!(check(&t, &[1, 2], "Float64").unwrap_err(), "variable n (value reference 2) is of type Int32, not Float64");
        let e = check(&t, &[9], "Float64").unwrap_err();
        assert!(e.contains("value reference 9 is unknown") && e.contains("0 to 8"), "{e}");
        assert_eq!(check(&t, &[4], "String"), Ok(()));
        assert_eq!(variable_name(&t, 8), Some("time"));
        assert!(check_count(2, 3).unwrap_err().contains("nValues = 3"));
    }
}
