//! Parse and schema errors located in the scenario text: the key, its line and column.

use crate::error::Error;

/// The sections of a scenario file.
const SECTIONS: [&str; 8] = [
    "gears",
    "inertia",
    "bearings",
    "mesh",
    "friction",
    "drive",
    "gear_load",
    "run",
];

/// Longest piece of the input (a quoted value or key) an error message repeats.
const MAX_QUOTED: usize = 40;

/// `message` with every backquoted piece longer than [`MAX_QUOTED`] characters cut, so a
/// huge value in the file does not come back whole in the error.
pub(super) fn shorten(message: &str) -> String {
    let mut out = String::with_capacity(message.len().min(512));
    for (i, part) in message.split('`').enumerate() {
        if i > 0 {
            out.push('`');
        }
        if i % 2 == 1 && part.chars().count() > MAX_QUOTED {
            out.extend(part.chars().take(MAX_QUOTED));
            out.push_str(&format!("... ({} bytes)", part.len()));
        } else {
            out.push_str(part);
        }
    }
    out
}

/// `" at line L, column C"` for a byte offset of `text` (1-based, columns in characters).
pub(super) fn location(text: &str, span: Option<std::ops::Range<usize>>) -> String {
    let Some(span) = span else {
        return String::new();
    };
    let pos = span.start.min(text.len());
    let pos = (0..=pos)
        .rev()
        .find(|&p| text.is_char_boundary(p))
        .unwrap_or(0);
    let line = text[..pos].matches('\n').count() + 1;
    let start = text[..pos].rfind('\n').map_or(0, |i| i + 1);
    let column = text[start..pos].chars().count() + 1;
    format!(" at line {line}, column {column}")
}

/// A TOML syntax error, with the key on the offending line when there is one.
pub(super) fn syntax_error(text: &str, e: &toml::de::Error) -> Error {
    Error::Scenario {
        key: key_at(text, e.span().map_or(0, |s| s.start)),
        reason: format!(
            "{}{}",
            shorten(e.message().trim()),
            location(text, e.span())
        ),
    }
}

/// An error of the schema (unknown, missing or mistyped key), at the path
/// `serde_path_to_error` tracked.
pub(super) fn schema_error(text: &str, e: serde_path_to_error::Error<toml::de::Error>) -> Error {
    let path = e.path().to_string();
    let inner = e.into_inner();
    schema_error_at(&path, inner.message(), &location(text, inner.span()))
}

/// An error of the schema at the dotted `path` (`"."` for the top level), with the
/// deserializer's `message` and the `location` text (empty when there is no text, as for
/// a scenario deserialized from a value).
pub(super) fn schema_error_at(path: &str, message: &str, location: &str) -> Error {
    let message = message.trim();
    // serde's message for an untagged enum names the Rust type; say what the file needs.
    let message = if message.contains("untagged enum PerDirection") {
        "expected one number or a list of four numbers [pinion_x, gear_x, pinion_y, gear_y]"
    } else {
        message
    };
    // `[[gears]]` (an array of tables) where the table `[gears]` belongs: serde reads the
    // struct from a sequence and fails inside it, at `gears[0]`.
    if let Some((section, _)) = path.split_once('[')
        && SECTIONS.contains(&section)
    {
        return Error::Scenario {
            key: section.to_string(),
            reason: format!(
                "expected one table `[{section}]`, found an array of tables `[[{section}]]`{location}"
            ),
        };
    }
    let base = if path == "." { "" } else { path };
    // Unknown and missing fields are reported at the table that holds them.
    let field = ["unknown field `", "missing field `"]
        .iter()
        .find_map(|p| message.strip_prefix(p))
        .and_then(|rest| rest.split('`').next());
    let key = match field {
        Some(f) if base.is_empty() => f.to_string(),
        // serde_path_to_error already ends the path at an unknown field.
        Some(f) if base == f || base.ends_with(&format!(".{f}")) => base.to_string(),
        Some(f) => format!("{base}.{f}"),
        None if base.is_empty() => "(top level)".to_string(),
        None => base.to_string(),
    };
    Error::Scenario {
        key: shorten_key(&key),
        reason: format!("{}{location}", shorten(message)),
    }
}

/// A key cut to [`MAX_QUOTED`] characters per dotted part.
pub(super) fn shorten_key(key: &str) -> String {
    let key = key
        .split('.')
        .map(|part| {
            if part.chars().count() > MAX_QUOTED {
                format!("{}...", part.chars().take(MAX_QUOTED).collect::<String>())
            } else {
                part.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join(".");
    // Many short parts are as long as one long one: cut the whole key too.
    if key.chars().count() > 2 * MAX_QUOTED {
        format!(
            "{}...",
            key.chars().take(2 * MAX_QUOTED).collect::<String>()
        )
    } else {
        key
    }
}

/// The dotted key at byte `pos` of `text` for a syntax error: the key on that line in its
/// section, else the section, else `(top level)`.
pub(super) fn key_at(text: &str, pos: usize) -> String {
    let pos = pos.min(text.len());
    let pos = (0..=pos)
        .rev()
        .find(|&p| text.is_char_boundary(p))
        .unwrap_or(0);
    let section = section_before(text, pos);
    let start = text[..pos].rfind('\n').map_or(0, |i| i + 1);
    let end = text[pos..].find('\n').map_or(text.len(), |i| pos + i);
    let line = text[start..end].trim();
    if !line.starts_with('[')
        && let Some((field, _)) = line.split_once('=')
        && !field.trim().is_empty()
    {
        let field = field.trim();
        let key = if section.is_empty() || SECTIONS.contains(&field) {
            field.to_string()
        } else {
            format!("{section}.{field}")
        };
        return shorten_key(&key);
    }
    if section.is_empty() {
        "(top level)".to_string()
    } else {
        shorten_key(&section)
    }
}

/// The `[section]` header in force at byte `pos` of `text` (empty at top level).
pub(super) fn section_before(text: &str, pos: usize) -> String {
    let mut section = String::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        if offset > pos {
            break;
        }
        let trimmed = line.trim();
        if trimmed.starts_with('[')
            && !trimmed.starts_with("[[")
            && let Some(end) = trimmed.find(']')
        {
            section = trimmed[1..end].trim().to_string();
        }
        offset += line.len();
    }
    section
}
