//! The scene file's error messages: where in the text, and what the
//! format has instead.

use crate::brdf::ModelKind;

pub(super) fn model_names() -> Vec<&'static str> {
    ModelKind::ALL.iter().map(|k| k.name()).collect()
}

pub(super) fn quoted(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// One line for a TOML error: where, and either the syntax error
/// ("malformed TOML") or what the scene format does not have (an unknown
/// table or key, a missing or mistyped field), with what it does have.
pub(super) fn toml_message(text: &str, e: &toml::de::Error) -> String {
    let at = e.span().map(|s| {
        let before = &text[..s.start.min(text.len())];
        let line = before.matches('\n').count() + 1;
        let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
        format!("line {line}, column {column}: ")
    });
    let at = at.unwrap_or_default();
    let msg = e.message().trim().replace('\n', " ");
    if let Some(rest) = msg.strip_prefix("unknown field ") {
        let (name, expected) = rest.split_once(", expected").unwrap_or((rest, ""));
        let expected = expected.trim_start_matches(" one of").trim();
        return format!(
            "{at}unknown table or key {name} in a glint scene file (valid here: {})",
            expected.replace('`', "")
        );
    }
    let schema = [
        "missing field",
        "invalid type",
        "unknown variant",
        "invalid value",
        "invalid length",
    ];
    if schema.iter().any(|p| msg.starts_with(p)) {
        format!("{at}{msg}")
    } else {
        format!("{at}malformed TOML: {msg}")
    }
}
