//! documentation/index.html of an FMU: the model's own prose plus a variable table generated
//! from the same table as modelDescription.xml, so the two always agree.

use super::guid::guid;
use super::model::FmuModel;
use super::xml::{format_real, start_values};
use quick_xml::escape::escape;

const STYLE: &str = "body{font-family:sans-serif;max-width:70em;margin:2em auto;padding:0 1em;\
line-height:1.4}table{border-collapse:collapse;width:100%}th,td{border:1px solid #bbb;\
padding:.25em .5em;text-align:left;vertical-align:top}th{background:#eee}td.num{font-family:\
monospace;white-space:nowrap}";

/// A self-contained documentation/index.html: title, the model's description, `prose_html`
/// (inserted as given — it is the model author's HTML), a table of every variable with its
/// start value, and the default experiment. Everything taken from the variable table is
/// HTML-escaped.
pub fn documentation_html<M: FmuModel>(prose_html: &str) -> String {
    let info = M::INFO;
    let starts = start_values::<M>();
    let mut html = String::new();
    html.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    html.push_str(&format!(
        "<title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n",
        escape(info.model_name)
    ));
    html.push_str(&format!(
        "<h1>{}</h1>\n<p>{}</p>\n",
        escape(info.model_name),
        escape(info.description)
    ));
    html.push_str(prose_html);
    html.push_str("\n<h2>Variables</h2>\n");
    if let Err(e) = &starts {
        html.push_str(&format!(
            "<p>Start values could not be read: {}</p>\n",
            escape(e.to_string())
        ));
    }
    html.push_str(
        "<table>\n<thead><tr><th>name</th><th>value reference</th><th>causality</th>\
         <th>variability</th><th>unit</th><th>start</th><th>description</th></tr></thead>\n<tbody>\n",
    );
    for (vr, var) in M::VARIABLES.iter().enumerate() {
        let start = starts
            .as_ref()
            .ok()
            .and_then(|s| s.get(vr).cloned().flatten())
            .unwrap_or_default();
        html.push_str(&format!(
            "<tr><td>{}</td><td class=\"num\">{vr}</td><td>{}</td><td>{}</td><td>{}</td>\
             <td class=\"num\">{}</td><td>{}</td></tr>\n",
            escape(var.name),
            var.causality.xml_name(),
            var.variability.xml_name(),
            escape(var.unit.unwrap_or("")),
            escape(&start),
            escape(var.description)
        ));
    }
    html.push_str("</tbody>\n</table>\n");
    let (start, stop, step) = info.default_experiment;
    html.push_str(&format!(
        "<h2>Default experiment</h2>\n<p>start time {} s, stop time {} s, \
         communication step {} s</p>\n",
        format_real(start),
        format_real(stop),
        format_real(step)
    ));
    html.push_str(&format!(
        "<p>modelIdentifier <code>{}</code>, GUID <code>{}</code>. The variable table above \
         is generated from the same source as modelDescription.xml.</p>\n</body>\n</html>\n",
        escape(info.model_identifier),
        escape(guid::<M>())
    ));
    html
}
