//! `modelDescription.xml` of the FMI 3.0 edition, from the same table and
//! capabilities as the FMI 2.0 one: typed variable elements (`Float64`,
//! `Int32`, `Boolean`, `String`), the independent variable `time`, and the
//! model structure by value reference.

use std::fmt::Write;

use fmi2_export::xml::{double, escape, log_categories, start_literal, unit_definitions, Capabilities};
use fmi2_export::{Causality, Table, Type, Variable};

use crate::{time_value_reference, types};

fn variable_element<B>(v: &Variable<B>) -> String {
    let mut attrs = format!(
        " name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{}\" variability=\"{}\"",
        escape(&v.name),
        v.value_reference,
        escape(&v.description),
        v.causality.as_str(),
        v.variability()
    );
    attrs.push_str(match v.causality {
        Causality::Parameter => " initial=\"exact\"",
        // States start from the model's initialisation (at rest), derivatives follow.
        Causality::CalculatedParameter | Causality::Local => " initial=\"calculated\"",
        Causality::Input | Causality::Output => "",
    });
    let start = start_literal(v);
    if v.ty != Type::String {
        if let Some(s) = &start {
            let _ = write!(attrs, " start=\"{}\"", escape(s));
        }
    }
    if v.ty == Type::Real && !v.unit.is_empty() {
        let _ = write!(attrs, " unit=\"{}\"", escape(v.unit));
        if let Some(d) = v.display_unit {
            let _ = write!(attrs, " displayUnit=\"{}\"", escape(d));
        }
    }
    if matches!(v.ty, Type::Real | Type::Integer) {
        if let Some(r) = v.range {
            attrs.push_str(&r.xml_attributes());
        }
    }
    if let Some(nominal) = v.nominal {
        let _ = write!(attrs, " nominal=\"{}\"", double(nominal));
    }
    if let Some(state) = v.derivative_of {
        // FMI 3.0 names the state by its value reference.
        let _ = write!(attrs, " derivative=\"{state}\"");
    }
    let element = types::name(v.ty);
    match (v.ty, start) {
        (Type::String, Some(s)) => format!("<{element}{attrs}><Start value=\"{}\"/></{element}>", escape(&s)),
        _ => format!("<{element}{attrs}/>"),
    }
}

fn unknowns(w: &mut String, element: &str, list: &[(u32, Vec<u32>)]) {
    for (vr, deps) in list {
        let deps: Vec<String> = deps.iter().map(u32::to_string).collect();
        let _ = writeln!(w, "    <{element} valueReference=\"{vr}\" dependencies=\"{}\"/>", deps.join(" "));
    }
}

/// The whole document; `dependencies` as from [`fmi2_export::Model::output_dependencies`]
/// (value references, which FMI 3.0 uses as they are).
pub fn model_description_xml<B>(table: &Table<B>, dependencies: &[(u32, Vec<u32>)], capabilities: &Capabilities) -> String {
    let d = &table.description;
    let id = d.model_identifier;
    let derivatives = capabilities.directional_derivatives;
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="{id}" instantiationToken="{}" description="{}" version="{}" generationTool="fmi3-export {}" license="MIT OR Apache-2.0" variableNamingConvention="structured">"#,
        table.guid,
        escape(&d.description),
        d.version,
        env!("CARGO_PKG_VERSION")
    );
    // Adjoint derivatives are the transposed products of the same exact matrices.
    let common = format!(
        r#"modelIdentifier="{id}" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="{derivatives}" providesAdjointDerivatives="{derivatives}" providesEvaluateDiscreteStates="false""#
    );
    if capabilities.model_exchange {
        let _ = writeln!(w, r#"  <ModelExchange {common} needsCompletedIntegratorStep="false"/>"#);
    }
    let _ = writeln!(
        w,
        r#"  <CoSimulation {common} canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="{}" hasEventMode="false" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false"/>"#,
        capabilities.max_output_derivative_order
    );
    w.push_str(&unit_definitions(table));
    w.push_str(&log_categories());
    let (stop, step) = d.default_experiment;
    let _ = writeln!(w, "  <DefaultExperiment startTime=\"0.0\" stopTime=\"{}\" stepSize=\"{}\"/>", double(stop), double(step));

    let _ = writeln!(w, "  <ModelVariables>");
    // In seconds where the table defines the unit (UnitDefinitions lists only the table's units).
    let seconds = if table.variables().iter().any(|v| v.unit == "s") { " unit=\"s\"" } else { "" };
    let _ = writeln!(
        w,
        "    <Float64 name=\"time\" valueReference=\"{}\" description=\"Simulation time (the independent variable)\" causality=\"independent\" variability=\"continuous\"{seconds}/>",
        time_value_reference(table)
    );
    for v in table.variables() {
        let _ = writeln!(w, "    {}", variable_element(v));
    }
    let _ = writeln!(w, "  </ModelVariables>");

    let _ = writeln!(w, "  <ModelStructure>");
    unknowns(w, "Output", dependencies);
    unknowns(w, "ContinuousStateDerivative", &capabilities.derivative_dependencies);
    for v in table.variables().iter().filter(|v| matches!(v.causality, Causality::Output | Causality::CalculatedParameter | Causality::Local)) {
        let _ = writeln!(w, "    <InitialUnknown valueReference=\"{}\"/>", v.value_reference);
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tests::table;

    #[test]
    fn variables_are_typed_elements_and_time_is_independent() {
        let t = table();
        let caps = Capabilities { model_exchange: true, directional_derivatives: true, derivative_dependencies: vec![(6, vec![0, 5])], ..Capabilities::default() };
        let x = model_description_xml(&t, &[(7, vec![0])], &caps);
        assert!(x.contains(r#"fmiVersion="3.0""#) && x.contains(&format!(r#"instantiationToken="{}""#, t.guid)));
        assert!(x.contains(r#"<Float64 name="time" valueReference="8" "#) && x.contains(r#"causality="independent" variability="continuous" unit="s"/>"#));
        assert!(x.contains(r#"<Float64 name="k" valueReference="1" description="a parameter" causality="parameter" variability="fixed" initial="exact" start="2.5" unit="N/m" min="0.0"/>"#), "{x}");
        assert!(x.contains(r#"<Int32 name="n" valueReference="2" description="a count" causality="parameter" variability="fixed" initial="exact" start="1" min="0" max="3"/>"#), "{x}");
        assert!(x.contains(r#"<Boolean name="on" valueReference="3" description="a switch" causality="parameter" variability="fixed" initial="exact" start="true"/>"#), "{x}");
        assert!(x.contains(r#"initial="exact"><Start value="a&amp;b"/></String>"#), "{x}");
        // The derivative names its state by value reference (5), not by index.
        assert!(x.contains(r#"<Float64 name="der(x)" valueReference="6" "#) && x.contains(r#" derivative="5"/>"#), "{x}");
        assert!(x.contains(r#"<Float64 name="x" valueReference="5" "#) && x.contains(r#" nominal="0.01"/>"#), "{x}");
        assert!(x.contains(r#"<Output valueReference="7" dependencies="0"/>"#));
        assert!(x.contains(r#"<ContinuousStateDerivative valueReference="6" dependencies="0 5"/>"#));
        for vr in [5, 6, 7] {
            assert!(x.contains(&format!(r#"<InitialUnknown valueReference="{vr}"/>"#)), "{vr}");
        }
        assert!(x.contains(r#"<ModelExchange modelIdentifier="M""#) && x.contains(r#"providesAdjointDerivatives="true""#) && x.contains(r#"hasEventMode="false""#));
    }

    #[test]
    fn co_simulation_only_has_no_model_exchange_element() {
        let x = model_description_xml(&table(), &[], &Capabilities::default());
        assert!(!x.contains("<ModelExchange") && x.contains(r#"providesDirectionalDerivatives="false""#));
    }
}
