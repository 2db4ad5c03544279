//! `documentation/index.html`: the model's own text and the variable list
//! generated from the table.

use crate::table::Table;
use crate::xml::{escape, start_literal};

/// The whole page around `body` (HTML from [`crate::Model::documentation`]).
pub fn index_html<B>(table: &Table<B>, body: &str) -> String {
    index_html_for(table, body, "FMI 2.0")
}

/// [`index_html`] for the edition named in the title (`FMI 2.0`, `FMI 3.0`).
pub fn index_html_for<B>(table: &Table<B>, body: &str, edition: &str) -> String {
    let id = table.description.model_identifier;
    let interfaces = if table.states().is_empty() { "Co-Simulation" } else { "Co-Simulation and Model Exchange" };
    let mut rows = String::new();
    for v in table.variables() {
        let start = start_literal(v).map(|s| escape(&s)).unwrap_or_else(|| "&ndash;".into());
        let range = v.range.map(|r| escape(&r.to_string())).unwrap_or_default();
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&v.name),
            v.value_reference,
            v.causality.as_str(),
            v.ty.as_str(),
            escape(v.unit),
            start,
            range,
            escape(&v.description)
        ));
    }
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{id}</title>\
<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}td,th{{border:1px solid #ccc;padding:2px 6px;vertical-align:top}}table{{border-collapse:collapse}}</style>\
</head><body><h1>{id} &mdash; {edition} {interfaces}</h1>{body}\
<h2>Variables</h2><table><tr><th>name</th><th>vr</th><th>causality</th><th>type</th><th>unit</th><th>start</th><th>allowed</th><th>description</th></tr>\n{rows}</table>\
<p>Instantiation token (GUID): <code>{}</code></p></body></html>\n",
        table.guid
    )
}
