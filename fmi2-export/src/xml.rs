//! `modelDescription.xml`, generated from a [`Description`].

use std::fmt::Write;

use crate::table::Table;
use crate::variable::{Causality, Type, Variable, LOG_CATEGORIES};

/// XML-escapes an attribute value (or text).
pub fn escape(s: &str) -> String {
    // Line breaks and tabs as references: an XML parser turns literal ones in an attribute into spaces.
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;").replace('\n', "&#10;").replace('\r', "&#13;").replace('\t', "&#9;")
}

/// An `xs:double` literal: shortest round-trip decimal, `INF`/`-INF` for infinities.
pub fn double(v: f64) -> String {
    if v == f64::INFINITY {
        "INF".into()
    } else if v == f64::NEG_INFINITY {
        "-INF".into()
    } else {
        format!("{v:?}")
    }
}

/// Exponents of the SI base units `[kg, m, s, rad]` of a unit used in a table.
pub fn base_unit(unit: &str) -> Option<[i32; 4]> {
    Some(match unit {
        "1" => [0, 0, 0, 0],
        "m" => [0, 1, 0, 0],
        "1/m" => [0, -1, 0, 0],
        "rad" => [0, 0, 0, 1],
        "s" => [0, 0, 1, 0],
        "1/s" => [0, 0, -1, 0],
        "m/s" => [0, 1, -1, 0],
        "rad/s" => [0, 0, -1, 1],
        "rad/s2" => [0, 0, -2, 1],
        "N/s" => [1, 1, -3, 0],
        "m2/s3" => [0, 2, -3, 0],
        "m2/s4" => [0, 2, -4, 0],
        "m/s2" => [0, 1, -2, 0],
        "kg" => [1, 0, 0, 0],
        "kg.m2" => [1, 2, 0, 0],
        "N" => [1, 1, -2, 0],
        "N.m" => [1, 2, -2, 0],
        "N/m" => [1, 0, -2, 0],
        "N.s/m" => [1, 0, -1, 0],
        "Pa" => [1, -1, -2, 0],
        "W" => [1, 2, -3, 0],
        _ => return None,
    })
}

/// The start value as the XML and the documentation write it (not escaped).
pub fn start_literal<B>(v: &Variable<B>) -> Option<String> {
    if v.ty == Type::String {
        return v.text_start.clone();
    }
    v.start.map(|s| match v.ty {
        Type::Real => double(s),
        Type::Integer => (s as i64).to_string(),
        Type::Boolean | Type::String => (s != 0.0).to_string(),
    })
}

/// What the FMU offers beyond Co-Simulation, for the XML.
#[derive(Debug, Clone, Default)]
pub struct Capabilities {
    pub max_output_derivative_order: u32,
    /// `<ModelExchange>` beside `<CoSimulation>`.
    pub model_exchange: bool,
    pub directional_derivatives: bool,
    /// `ModelStructure/Derivatives`: each derivative's value reference with its dependencies.
    pub derivative_dependencies: Vec<(u32, Vec<u32>)>,
}

fn type_element<B>(v: &Variable<B>) -> String {
    let mut attrs = String::new();
    if let Some(state) = v.derivative_of {
        // 1-based position in ModelVariables (value reference = position).
        let _ = write!(attrs, " derivative=\"{}\"", state + 1);
    }
    if let Some(nominal) = v.nominal {
        let _ = write!(attrs, " nominal=\"{}\"", double(nominal));
    }
    if let Some(start) = start_literal(v) {
        let _ = write!(attrs, " start=\"{}\"", escape(&start));
    }
    if v.ty == Type::Real && !v.unit.is_empty() {
        let _ = write!(attrs, " unit=\"{}\"", escape(v.unit));
        if let Some(d) = v.display_unit {
            let _ = write!(attrs, " displayUnit=\"{}\"", escape(d));
        }
    }
    if !matches!(v.ty, Type::Boolean | Type::String) {
        if let Some(r) = v.range {
            attrs.push_str(&r.xml_attributes());
        }
    }
    format!("<{}{attrs}/>", v.ty.as_str())
}

/// `<UnitDefinitions>` of every unit the table uses, with its display units
/// (the same element in FMI 2.0 and 3.0). Panics on a unit without a base-unit definition.
pub fn unit_definitions<B>(table: &Table<B>) -> String {
    let d = &table.description;
    let mut units: Vec<&str> = table.variables().iter().map(|v| v.unit).filter(|u| !u.is_empty()).collect();
    units.sort_unstable();
    units.dedup();
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, "  <UnitDefinitions>");
    for u in units {
        let e = base_unit(u).unwrap_or_else(|| panic!("unit {u} has no base-unit definition"));
        let mut base = String::new();
        for (name, exp) in ["kg", "m", "s", "rad"].iter().zip(e) {
            if exp != 0 {
                let _ = write!(base, " {name}=\"{exp}\"");
            }
        }
        let _ = writeln!(w, "    <Unit name=\"{}\">", escape(u));
        let _ = writeln!(w, "      <BaseUnit{base}/>");
        for (unit, display, factor) in &d.display_units {
            if *unit == u {
                let _ = writeln!(w, "      <DisplayUnit name=\"{}\" factor=\"{}\"/>", escape(display), double(*factor));
            }
        }
        let _ = writeln!(w, "    </Unit>");
    }
    let _ = writeln!(w, "  </UnitDefinitions>");
    x
}

/// `<LogCategories>` (the same element in FMI 2.0 and 3.0).
pub fn log_categories() -> String {
    let mut x = String::from("  <LogCategories>\n");
    for (name, description) in LOG_CATEGORIES {
        let _ = writeln!(x, "    <Category name=\"{name}\" description=\"{}\"/>", escape(description));
    }
    x.push_str("  </LogCategories>\n");
    x
}

/// The whole document; `dependencies` as from [`crate::Model::output_dependencies`].
/// Panics on a unit without a base-unit definition (a table bug, found when packaging).
pub fn model_description_xml<B>(table: &Table<B>, dependencies: &[(u32, Vec<u32>)], max_output_derivative_order: u32) -> String {
    model_description_xml_with(table, dependencies, &Capabilities { max_output_derivative_order, ..Capabilities::default() })
}

/// The whole document for an FMU with the given capabilities.
pub fn model_description_xml_with<B>(table: &Table<B>, dependencies: &[(u32, Vec<u32>)], capabilities: &Capabilities) -> String {
    let max_output_derivative_order = capabilities.max_output_derivative_order;
    let directional = capabilities.directional_derivatives;
    let d = &table.description;
    let vars = table.variables();
    let id = d.model_identifier;
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{id}" guid="{}" description="{}" version="{}" generationTool="fmi2-export {}" license="MIT OR Apache-2.0" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        table.guid,
        escape(&d.description),
        d.version,
        env!("CARGO_PKG_VERSION")
    );
    if capabilities.model_exchange {
        let _ = writeln!(
            w,
            r#"  <ModelExchange modelIdentifier="{id}" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="{directional}"/>"#
        );
    }
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{id}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="{}" maxOutputDerivativeOrder="{max_output_derivative_order}" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="{directional}"/>"#,
        d.can_interpolate_inputs
    );

    w.push_str(&unit_definitions(table));
    w.push_str(&log_categories());
    let (stop, step) = d.default_experiment;
    let _ = writeln!(w, "  <DefaultExperiment startTime=\"0.0\" stopTime=\"{}\" stepSize=\"{}\"/>", double(stop), double(step));

    let _ = writeln!(w, "  <ModelVariables>");
    for (i, v) in vars.iter().enumerate() {
        let initial = match v.causality {
            Causality::Parameter => " initial=\"exact\"",
            // States start from the model's initialisation (at rest), derivatives follow.
            Causality::CalculatedParameter | Causality::Local => " initial=\"calculated\"",
            Causality::Input | Causality::Output => "",
        };
        let _ = writeln!(w, "    <!-- index {} -->", i + 1);
        let _ = writeln!(
            w,
            "    <ScalarVariable name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{}\" variability=\"{}\"{initial}>",
            escape(&v.name),
            v.value_reference,
            escape(&v.description),
            v.causality.as_str(),
            v.variability()
        );
        let _ = writeln!(w, "      {}", type_element(v));
        let _ = writeln!(w, "    </ScalarVariable>");
    }
    let _ = writeln!(w, "  </ModelVariables>");

    // ModelStructure indices are 1-based positions in ModelVariables; the
    // value reference is the position, so index = vr + 1.
    let index = |vr: u32| vr + 1;
    let _ = writeln!(w, "  <ModelStructure>");
    let _ = writeln!(w, "    <Outputs>");
    for (vr, deps) in dependencies {
        let deps: Vec<String> = deps.iter().map(|&d| index(d).to_string()).collect();
        let _ = writeln!(w, "      <Unknown index=\"{}\" dependencies=\"{}\"/>", index(*vr), deps.join(" "));
    }
    let _ = writeln!(w, "    </Outputs>");
    if !capabilities.derivative_dependencies.is_empty() {
        let _ = writeln!(w, "    <Derivatives>");
        for (vr, deps) in &capabilities.derivative_dependencies {
            let deps: Vec<String> = deps.iter().map(|&d| index(d).to_string()).collect();
            let _ = writeln!(w, "      <Unknown index=\"{}\" dependencies=\"{}\"/>", index(*vr), deps.join(" "));
        }
        let _ = writeln!(w, "    </Derivatives>");
    }
    let _ = writeln!(w, "    <InitialUnknowns>");
    for v in vars.iter().filter(|v| matches!(v.causality, Causality::Output | Causality::CalculatedParameter | Causality::Local)) {
        let _ = writeln!(w, "      <Unknown index=\"{}\"/>", index(v.value_reference));
    }
    let _ = writeln!(w, "    </InitialUnknowns>");
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}
