//! The scene file schema (TOML, or JSON with the same keys) and its raw serde structs.
//!
//! ```toml
//! name = "narrow-passage"              # optional
//! [robot]
//! kind = "point"                       # "point" | "planar-arm"
//! bounds = [[0.0, 10.0], [0.0, 10.0]]  # [lo, hi] per configuration coordinate
//! radius = 0.0                         # point only, default 0
//! # planar-arm: links = [1.0, 1.0] (required); base = [0.0, 0.0], link_radius = 0.0,
//! # self_collision = false (optional, these are the defaults); bounds has one entry per
//! # link (joint angle limits)
//! [[obstacles]]                        # any number, in order (indices are 0-based)
//! shape = "box"                        # "box" | "circle" (2-D) | "sphere" (3-D) | "polygon" (2-D)
//! name = "wall"                        # optional, used in messages
//! min = [4.9, 0.0]
//! max = [5.1, 4.85]
//! # circle/sphere: center = [..], radius = .. (> 0); polygon: points = [[x, y], ...] (convex)
//! [query]                              # optional; either end may be left to the command line
//! start = [1.0, 1.0]
//! goal = [9.0, 9.0]
//! [planner]                            # every key optional; command-line flags override
//! samples = 1000       # at most prm_core::MAX_SAMPLES (2^31 - 1)
//! k = 10
//! seed = 0
//! resolution = 0.01    # default: arms 0.01, points the bounds' diagonal / 1000
//! metric = "euclidean"   # "euclidean" | "max" | "workspace-euclidean" | "workspace-max"
//! sampler = "uniform"    # "uniform" | "gaussian" | "bridge"
//! max_samples = 100000
//! timeout = 10.0         # seconds (inf: no limit)
//! connect = "graph"      # "graph" | "forest"
//! edge_check = "certified" # arms: "certified" (default) | "sampled"
//! ```
//!
//! Unknown keys are errors in every table.

use crate::error::LoadSceneError;
use crate::scene::PlannerSection;
use serde::{Deserialize, Serialize};

/// The whole file.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawScene {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    pub robot: RawRobot,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<RawObstacle>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub query: Option<RawQuery>,
    #[serde(default, skip_serializing_if = "PlannerSection::is_empty")]
    pub planner: PlannerSection,
}

/// `[robot]`.
#[derive(Debug, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub(crate) enum RawRobot {
    Point {
        bounds: Vec<Vec<f64>>,
        #[serde(default)]
        radius: f64,
    },
    PlanarArm {
        bounds: Vec<Vec<f64>>,
        #[serde(default)]
        base: Option<Vec<f64>>,
        links: Vec<f64>,
        #[serde(default)]
        link_radius: f64,
        #[serde(default)]
        self_collision: bool,
    },
}

/// `[[obstacles]]`.
#[derive(Debug, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "kebab-case", deny_unknown_fields)]
pub(crate) enum RawObstacle {
    Box {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        min: Vec<f64>,
        max: Vec<f64>,
    },
    Circle {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        center: Vec<f64>,
        radius: f64,
    },
    Sphere {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        center: Vec<f64>,
        radius: f64,
    },
    Polygon {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        points: Vec<Vec<f64>>,
    },
}

/// `[query]`.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawQuery {
    /// (a `[query]` may give one end only: the command line gives the other)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal: Option<Vec<f64>>,
}

/// The whole numbers `[planner].samples` takes, in words: from 1 to prm-core's
/// [`MAX_SAMPLES`](prm_core::MAX_SAMPLES).
struct SampleCount;

impl std::fmt::Display for SampleCount {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "a whole number from 1 to {}", prm_core::MAX_SAMPLES)
    }
}

impl serde::de::Expected for SampleCount {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Display::fmt(self, f)
    }
}

/// Reads `[planner].samples`, refusing a count above what the roadmap options accept
/// ([`MAX_SAMPLES`](prm_core::MAX_SAMPLES)) as an invalid value, so that the error points at
/// it in the file as a type error does (0 is left to the check after parsing).
pub(crate) fn roadmap_samples<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> Result<Option<usize>, D::Error> {
    let samples = Option::<u64>::deserialize(d)?;
    match samples.map(|n| (n, usize::try_from(n))) {
        None => Ok(None),
        Some((_, Ok(n))) if n <= prm_core::MAX_SAMPLES => Ok(Some(n)),
        Some((n, _)) => Err(serde::de::Error::invalid_value(
            serde::de::Unexpected::Unsigned(n),
            &SampleCount,
        )),
    }
}

/// 1-based line and column (in characters) of byte offset `at` in `text`.
pub(crate) fn line_column(text: &str, at: usize) -> (usize, usize) {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    (line, column)
}

/// The first `` `quoted` `` word of a serde message.
fn quoted(message: &str) -> Option<(String, String)> {
    let start = message.find('`')? + 1;
    let len = message[start..].find('`')?;
    let word = message[start..start + len].to_string();
    let rest = message[start + len + 1..].trim_end_matches('.').to_string();
    Some((word, rest))
}

/// Sorts a serde message into the error variants for unknown keys, unknown values, missing
/// keys, and everything else (syntax or type errors).
pub(crate) fn classify(origin: &str, line: usize, column: usize, message: &str) -> LoadSceneError {
    let message = message.trim().trim_end_matches('.');
    let origin = origin.to_string();
    if message.starts_with("unknown field")
        && let Some((key, expected)) = quoted(message)
    {
        return LoadSceneError::UnknownKey {
            origin,
            line,
            column,
            key,
            expected,
        };
    }
    if message.starts_with("unknown variant")
        && let Some((value, expected)) = quoted(message)
    {
        return LoadSceneError::UnknownVariant {
            origin,
            line,
            column,
            key: None,
            value,
            expected,
        };
    }
    if message.starts_with("missing field")
        && let Some((key, _)) = quoted(message)
    {
        return LoadSceneError::MissingKey {
            origin,
            line,
            column,
            key,
        };
    }
    LoadSceneError::Syntax {
        origin,
        line,
        column,
        message: lowercase_start(message),
    }
}

/// `message` with its first word in lower case, as prm's sentences start (`Expected value`
/// becomes `expected value`), unless that word is an acronym or a name written in capitals,
/// which keeps its case (`EOF while parsing` stays so, not `eOF`; `TOML`, `JSON`, `I/O`).
pub(crate) fn lowercase_start(message: &str) -> String {
    let word = message
        .split(|c: char| c.is_whitespace())
        .next()
        .unwrap_or("");
    // (a capital after the first letter: an acronym, or a name such as `McLaren`)
    let capitals_inside = word.chars().skip(1).any(char::is_uppercase);
    let mut chars = message.chars();
    match chars.next() {
        Some(first) if first.is_uppercase() && !capitals_inside => {
            first.to_lowercase().chain(chars).collect()
        }
        _ => message.to_string(),
    }
}

/// Parses TOML text into the raw structs.
pub(crate) fn parse_toml(text: &str, origin: &str) -> Result<RawScene, LoadSceneError> {
    toml::from_str::<RawScene>(text).map_err(|e| {
        let (mut line, mut column) = e.span().map_or((1, 1), |s| line_column(text, s.start));
        let mut message = e.message().to_string();
        // a key inside an internally tagged table (`[robot]`, an obstacle), which serde
        // reports at the table's own line: the message then points at the key's line
        let mut tagged_key: Option<String> = None;
        // the indices of the wrong element within that key's value (`[1][0]`), if any
        let mut element: Vec<usize> = Vec::new();
        let value = toml::from_str::<toml::Table>(text)
            .ok()
            .and_then(|t| serde_json::to_value(t).ok());
        if let Some((path, obstacle)) = value.as_ref().and_then(|v| mistyped(v, &message)) {
            // (the key without the indices within its value)
            let last = path.rsplit('.').next().unwrap_or("");
            tagged_key = last.split('[').next().map(str::to_string);
            element = indices(last);
            message = format!("{path}: {message}");
            // the obstacle's own `[[obstacles]]` line, or `[robot]`'s (the reported span is
            // a table's, not always the right one), from where the key's line is found below
            let header = match obstacle {
                Some(i) => header_line(text, "[[obstacles]]", i),
                None => header_line(text, "[robot]", 0),
            };
            if let Some(l) = header {
                (line, column) = (l, 1);
            }
        } else if names_no_key(&message)
            && let Some(key) = e.span().and_then(|s| key_of_value(text, s.start))
        {
            // elsewhere serde's span is the value itself: the key is on its line
            if message == "wanted string or table" {
                // (what toml says of a number given for a named choice, `sampler = 3`)
                message = "invalid type: not a name, expected a name in quotes".to_string();
            }
            message = format!("{key}: {message}");
        } else if message.trim_end_matches('.') == "duplicate key"
            && let Some(s) = e.span()
        {
            // the span is the repeated key itself, or a repeated table's name
            let line_start = text
                .get(..s.start)
                .map_or(0, |t| t.rfind('\n').map_or(0, |i| i + 1));
            let line_text = text[line_start..].lines().next().unwrap_or("");
            if let Some(table) = table_header(line_text) {
                message = format!("the table [{table}] is given twice: each table once");
            } else if let Some(key) = text.get(s).and_then(|k| dotted(text, line_start, k)) {
                message = format!("duplicate key '{key}': each key once per table");
            }
        }
        if message.starts_with("unknown field") {
            tagged_key = quoted(&message).map(|(k, _)| k);
        }
        if let Some(at) = tagged_key.and_then(|k| key_line(text, line, &k)) {
            if at.0 != line {
                (line, column) = at;
            }
            // and within its value, the element at fault, on whichever line of a
            // multi-line array it is
            if !element.is_empty()
                && let Some(found) =
                    value_after_key(text, at).and_then(|v| element_at(text, v, &element))
            {
                (line, column) = line_column(text, found);
            }
        }
        let mut error = classify(origin, line, column, &counts(&plain_types(&message)));
        match &mut error {
            LoadSceneError::UnknownVariant { key, .. } => {
                // the span is the value: its key is on its line
                *key = e.span().and_then(|s| key_of_value(text, s.start));
            }
            LoadSceneError::MissingKey {
                key, line, column, ..
            } => {
                // reported at an `[[obstacles]]` line, not always the obstacle's own (toml
                // gave the first one's for a key missing from the second): the obstacle is
                // the first that does not parse for want of this key
                let obstacle = missing_from_obstacle(value.as_ref(), key)
                    .map(|i| (i, header_line(text, "[[obstacles]]", i)))
                    .or_else(|| {
                        (0..)
                            .map_while(|i| {
                                header_line(text, "[[obstacles]]", i).map(|l| (i, Some(l)))
                            })
                            .find(|&(_, l)| l == Some(*line))
                    });
                if let Some((i, at)) = obstacle {
                    *key = format!("obstacles[{i}].{key}");
                    if let Some(l) = at {
                        (*line, *column) = (l, 1);
                    }
                }
            }
            _ => {}
        }
        error
    })
}

/// Parses JSON text into the raw structs.
pub(crate) fn parse_json(text: &str, origin: &str) -> Result<RawScene, LoadSceneError> {
    // (a byte-order mark, which some editors write, is not JSON; TOML allows it)
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    serde_json::from_str::<RawScene>(text).map_err(|e| {
        let full = e.to_string();
        // serde_json appends " at line L column C"
        let mut message = match full.rfind(" at line ") {
            Some(i) => full[..i].to_string(),
            None => full.clone(),
        };
        let value = serde_json::from_str::<serde_json::Value>(text).ok();
        let kind = |v: &serde_json::Value| match v {
            serde_json::Value::Array(_) => "an array",
            serde_json::Value::String(_) => "a string",
            serde_json::Value::Number(_) => "a number",
            serde_json::Value::Bool(_) => "true or false",
            _ => "null",
        };
        if let Some(v) = value.as_ref().filter(|v| !v.is_object()) {
            message = format!(
                "a scene is a JSON object (with \"robot\" and its other tables), not {}",
                kind(v)
            );
        } else if let Some((path, _)) = value.as_ref().and_then(|v| mistyped(v, &message)) {
            message = format!("{path}: {message}");
        } else if names_no_key(&message)
            && let Some(path) = json_key_at(text, e.line(), e.column())
        {
            // elsewhere the position is at the value: the keys of the objects around it
            message = format!("{path}: {message}");
        } else if (message == "expected value" || message == "invalid number")
            && json_non_finite_at(text, e.line(), e.column())
        {
            message = "JSON has no NaN or infinity: give a finite number (a timeout without a limit is \"inf\")".to_string();
            if let Some(path) = json_key_at(text, e.line(), e.column()) {
                message = format!("{path}: {message}");
            }
        }
        let mut error = classify(
            origin,
            e.line().max(1),
            e.column().max(1),
            &counts(&plain_types(&message)),
        );
        match &mut error {
            LoadSceneError::UnknownVariant { key, .. } => {
                *key = json_key_at(text, e.line(), e.column());
            }
            LoadSceneError::MissingKey { key, .. } => {
                if let Some(i) = missing_from_obstacle(value.as_ref(), key) {
                    *key = format!("obstacles[{i}].{key}");
                }
            }
            _ => {}
        }
        error
    })
}

/// The index of the first obstacle of the scene `value` that does not parse for want of
/// `key` (the one serde's "missing field" is about).
fn missing_from_obstacle(value: Option<&serde_json::Value>, key: &str) -> Option<usize> {
    let missing = format!("missing field `{key}`");
    value?.get("obstacles")?.as_array()?.iter().position(|o| {
        serde_json::from_value::<RawObstacle>(o.clone())
            .is_err_and(|e| e.to_string().starts_with(&missing))
    })
}

/// Whether the JSON text at 1-based `line` and `column` (where serde_json stopped: in the
/// value, or just past it) is a word for NaN or an infinity, which JSON does not have.
fn json_non_finite_at(text: &str, line: usize, column: usize) -> bool {
    let Some(l) = text.lines().nth(line.saturating_sub(1)) else {
        return false;
    };
    let chars: Vec<char> = l.chars().collect();
    let word = |c: char| c.is_ascii_alphanumeric() || c == '-' || c == '+';
    let mut at = column.saturating_sub(1).min(chars.len());
    if at == chars.len() || !word(chars[at]) {
        at = at.saturating_sub(1);
    }
    let (mut from, mut to) = (at, at);
    while from > 0 && chars.get(from - 1).is_some_and(|&c| word(c)) {
        from -= 1;
    }
    while chars.get(to).is_some_and(|&c| word(c)) {
        to += 1;
    }
    let token: String = chars[from..to.max(from)].iter().collect();
    let bare = token.trim_start_matches(['-', '+']).to_ascii_lowercase();
    ["nan", "inf", "infinity"].contains(&bare.as_str())
}

/// Whether a message of the TOML or JSON parser is about a value without naming its key: a
/// value of the wrong type, or a number beyond what a float holds (`1e400`).
fn names_no_key(message: &str) -> bool {
    message.contains("invalid type")
        || message.contains("invalid value")
        || message == "wanted string or table"
        || message.starts_with("number out of range")
        || message.starts_with("floating-point number overflowed")
}

/// What a key of `[robot]` or of an obstacle must hold.
#[derive(Clone, Copy)]
enum Kind {
    Number,
    Numbers,
    NumberLists,
    Text,
    Flag,
}

impl Kind {
    fn of_key(key: &str) -> Option<Self> {
        Some(match key {
            "radius" | "link_radius" => Kind::Number,
            "base" | "links" | "min" | "max" | "center" => Kind::Numbers,
            "bounds" | "points" => Kind::NumberLists,
            "kind" | "shape" | "name" => Kind::Text,
            "self_collision" => Kind::Flag,
            _ => return None,
        })
    }

    fn holds(self, v: &serde_json::Value) -> bool {
        let numbers = |v: &serde_json::Value| {
            v.as_array()
                .is_some_and(|a| a.iter().all(serde_json::Value::is_number))
        };
        match self {
            Kind::Number => v.is_number(),
            Kind::Numbers => numbers(v),
            Kind::NumberLists => v.as_array().is_some_and(|a| a.iter().all(numbers)),
            Kind::Text => v.is_string(),
            Kind::Flag => v.is_boolean(),
        }
    }

    /// Where inside a value that does not hold this kind the first wrong element is, as
    /// indices (`[1]`, `[1][0]`); empty when the value as a whole is of the wrong type.
    fn wrong_at(self, v: &serde_json::Value) -> String {
        let first_not_number = |a: &[serde_json::Value]| a.iter().position(|x| !x.is_number());
        match (self, v.as_array()) {
            (Kind::Numbers, Some(a)) => {
                first_not_number(a).map_or_else(String::new, |i| format!("[{i}]"))
            }
            (Kind::NumberLists, Some(a)) => a
                .iter()
                .enumerate()
                .find_map(|(i, x)| match x.as_array() {
                    None => Some(format!("[{i}]")),
                    Some(inner) => first_not_number(inner).map(|j| format!("[{i}][{j}]")),
                })
                .unwrap_or_default(),
            _ => String::new(),
        }
    }
}

/// For a type error of serde (`invalid type: ...`) inside `[robot]` or an obstacle, which
/// serde reports at the enclosing table without the key (both are tagged by a key of their
/// own, `kind` and `shape`): the path of the first key holding the wrong kind of value, e.g.
/// `obstacles[1].radius`, and the obstacle's index.
fn mistyped(scene: &serde_json::Value, message: &str) -> Option<(String, Option<usize>)> {
    if !message.contains("invalid type") {
        return None;
    }
    let wrong = |table: &serde_json::Value| -> Option<String> {
        table.as_object()?.iter().find_map(|(key, value)| {
            Kind::of_key(key)
                .filter(|k| !k.holds(value))
                .map(|k| format!("{key}{}", k.wrong_at(value)))
        })
    };
    if let Some(key) = scene.get("robot").and_then(wrong) {
        return Some((format!("robot.{key}"), None));
    }
    let obstacles = scene.get("obstacles")?.as_array()?;
    obstacles
        .iter()
        .enumerate()
        .find_map(|(i, o)| wrong(o).map(|key| (format!("obstacles[{i}].{key}"), Some(i))))
}

/// The dotted path of the key whose value begins at byte `at` of the TOML `text`: the key
/// before the last `=` ahead of `at` on its line (after an inline table's `{` or `,`), under
/// the last table header above that line, e.g. `planner.k`. `None` when no `=` precedes `at`
/// on its line (a value continued from an earlier line).
fn key_at(text: &str, at: usize) -> Option<String> {
    let at = (0..=at.min(text.len()))
        .rev()
        .find(|&i| text.is_char_boundary(i))?;
    let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let before = &text[line_start..at];
    let eq = before.rfind('=')?;
    let key_from = before[..eq].rfind(['{', ',']).map_or(0, |i| i + 1);
    dotted(text, line_start, &before[key_from..eq])
}

/// [`key_at`], also for a value on a later line of a multi-line array (`start = [\n 1.0,\n
/// "a"]`): the key of the array around it.
fn key_of_value(text: &str, at: usize) -> Option<String> {
    key_at(text, at).or_else(|| key_at(text, array_around(text, at)?))
}

/// The byte offset of the `[` that opens the outermost array holding byte `at` of the TOML
/// `text`, from a scan of the text before it (strings and comments skipped; a table
/// header's brackets close on its line); `None` outside any array.
fn array_around(text: &str, at: usize) -> Option<usize> {
    let bytes = text.as_bytes();
    let at = at.min(bytes.len());
    let mut open: Vec<usize> = Vec::new();
    let mut i = 0;
    while i < at {
        match bytes[i] {
            b'#' => i = text[i..].find('\n').map_or(bytes.len(), |n| i + n),
            b'"' | b'\'' => i = past_string(text, i),
            b'[' => {
                open.push(i);
                i += 1;
            }
            b']' => {
                open.pop();
                i += 1;
            }
            _ => i += 1,
        }
    }
    open.first().copied()
}

/// The byte offset just past the TOML string that starts at byte `at` of `text` (at its
/// first quote: basic, literal, or either multi-line form), or the end of the text.
fn past_string(text: &str, at: usize) -> usize {
    let bytes = text.as_bytes();
    let quote = bytes[at];
    let triple = bytes.get(at..at + 3) == Some(&[quote; 3][..]);
    let mut i = at + if triple { 3 } else { 1 };
    while i < bytes.len() {
        match bytes[i] {
            b'\\' if quote == b'"' => i += 2,
            b'\n' if !triple => return i,
            q if q == quote => {
                if !triple {
                    return i + 1;
                }
                if bytes.get(i..i + 3) == Some(&[quote; 3][..]) {
                    // (a closing triple quote may be followed by up to two more quotes,
                    // which belong to the string)
                    let mut end = i + 3;
                    while end < bytes.len() && end < i + 5 && bytes[end] == quote {
                        end += 1;
                    }
                    return end;
                }
                i += 1;
            }
            _ => i += 1,
        }
    }
    bytes.len()
}

/// The indices at the end of a key of a message's path (`bounds[1][0]`: 1 and 0).
fn indices(key: &str) -> Vec<usize> {
    key.split('[')
        .skip(1)
        .map_while(|i| i.strip_suffix(']')?.parse().ok())
        .collect()
}

/// The byte offset of the value of the key at 1-based `line` and `column` (in characters)
/// of the TOML `text`: the first character after its `=` other than a space.
fn value_after_key(text: &str, (line, column): (usize, usize)) -> Option<usize> {
    let line_start = if line <= 1 {
        0
    } else {
        text.match_indices('\n').nth(line - 2)?.0 + 1
    };
    let key_start = line_start
        + text[line_start..]
            .char_indices()
            .nth(column.saturating_sub(1))?
            .0;
    let eq = key_start + text[key_start..].find('=')?;
    let rest = &text[eq + 1..];
    Some(eq + 1 + (rest.len() - rest.trim_start_matches([' ', '\t']).len()))
}

/// The byte offset of the element `indices` (`[1, 0]`: the first of the second) of the TOML
/// array value that starts at byte `open` of `text`, across lines, comments and nested
/// arrays; `None` when it has no such element.
fn element_at(text: &str, open: usize, indices: &[usize]) -> Option<usize> {
    let Some((&wanted, inner)) = indices.split_first() else {
        return Some(open);
    };
    let bytes = text.as_bytes();
    if bytes.get(open) != Some(&b'[') {
        return None;
    }
    // (the element being read, the nesting within it, and whether the next character other
    // than a space or a comment starts an element)
    let (mut index, mut depth, mut starts) = (0, 0usize, true);
    let mut i = open + 1;
    while i < bytes.len() {
        let c = bytes[i];
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        if c == b'#' {
            i = text[i..].find('\n').map_or(bytes.len(), |n| i + n);
            continue;
        }
        if depth == 0 && starts {
            if c == b']' || c == b',' {
                return None;
            }
            if index == wanted {
                return element_at(text, i, inner);
            }
            starts = false;
        }
        match c {
            b'"' | b'\'' => i = past_string(text, i),
            b'[' | b'{' => {
                depth += 1;
                i += 1;
            }
            b']' | b'}' if depth == 0 => return None,
            b']' | b'}' => {
                depth -= 1;
                i += 1;
            }
            b',' if depth == 0 => {
                index += 1;
                starts = true;
                i += 1;
            }
            _ => i += 1,
        }
    }
    None
}

/// `key` (spaces and quotes trimmed) under the last table header above byte `line_start`
/// of `text`, dotted (`planner.k`); `None` for an empty key.
fn dotted(text: &str, line_start: usize, key: &str) -> Option<String> {
    let key = key.trim().trim_matches(['"', '\'']);
    if key.is_empty() {
        return None;
    }
    let above = &text[..line_start];
    let header = above.lines().rev().find(|l| table_header(l).is_some());
    let table = header.and_then(table_header);
    Some(match (table, header) {
        // an array of tables (`[[obstacles]]`): which one, by the headers up to this one
        (Some(t), Some(h)) if h.trim_start().starts_with("[[") => {
            let index = above
                .lines()
                .filter(|l| l.trim_start().starts_with("[[") && table_header(l) == Some(t))
                .count()
                .saturating_sub(1);
            format!("{t}[{index}].{key}")
        }
        (Some(t), _) if !t.is_empty() => format!("{t}.{key}"),
        _ => key.to_string(),
    })
}

/// The dotted keys (`planner.k`) of the objects around the JSON value at 1-based `line` and
/// `column` (where serde_json reports a type error: at or just after the value), from a scan
/// of the text up to there; `None` outside any keyed value.
fn json_key_at(text: &str, line: usize, column: usize) -> Option<String> {
    let start = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum::<usize>();
    let rest = text.get(start..)?;
    let end = start
        + rest
            .char_indices()
            .nth(column.saturating_sub(1))
            .map_or(rest.len(), |(i, _)| i);
    // per open container: the key of the value being read (objects), `None` in arrays
    let mut stack: Vec<Option<String>> = Vec::new();
    let mut expecting_key = false;
    let mut chars = text.get(..end)?.chars();
    while let Some(c) = chars.next() {
        match c {
            '{' => {
                stack.push(None);
                expecting_key = true;
            }
            '[' => {
                stack.push(None);
                expecting_key = false;
            }
            '}' | ']' => {
                stack.pop();
                expecting_key = false;
            }
            ',' => expecting_key = matches!(stack.last(), Some(Some(_))),
            '"' => {
                let mut s = String::new();
                while let Some(c) = chars.next() {
                    match c {
                        '\\' => {
                            chars.next();
                        }
                        '"' => break,
                        c => s.push(c),
                    }
                }
                if expecting_key && let Some(top) = stack.last_mut() {
                    *top = Some(s);
                    expecting_key = false;
                }
            }
            _ => {}
        }
    }
    let keys: Vec<&str> = stack.iter().flatten().map(String::as_str).collect();
    (!keys.is_empty()).then(|| keys.join("."))
}

/// The table a TOML line opens (`[planner]`, `[[obstacles]]`: `planner`, `obstacles`), or
/// `None` for any other line, a row of a multi-line array (`[-3.0, 3.0],`) included.
fn table_header(line: &str) -> Option<&str> {
    let t = line.trim().trim_start_matches('\u{feff}');
    let inner = t.strip_prefix('[')?;
    let inner = inner.strip_prefix('[').unwrap_or(inner);
    let name = inner.split(']').next()?.trim();
    let first = name.chars().next()?;
    (first.is_alphabetic() || first == '_' || first == '"' || first == '\'')
        .then_some(name)
        .filter(|n| !n.contains(','))
}

/// The line and column (1-based) of the first line at or below `from` that sets `key`
/// (`key = ...`), before the next table header; `None` if there is none.
fn key_line(text: &str, from: usize, key: &str) -> Option<(usize, usize)> {
    for (i, l) in text.lines().enumerate().skip(from.saturating_sub(1)) {
        let t = l.trim_start();
        if i + 1 > from && table_header(t).is_some() {
            return None;
        }
        let rest = t.strip_prefix(key).or_else(|| {
            t.strip_prefix('"')
                .and_then(|r| r.strip_prefix(key))
                .and_then(|r| r.strip_prefix('"'))
        });
        if rest.is_some_and(|r| r.trim_start().starts_with('=')) {
            return Some((i + 1, l.chars().count() - t.chars().count() + 1));
        }
    }
    None
}

/// A type error of a count that must be at least 1 (`planner.samples`, `planner.k`,
/// `planner.max_samples`) asks for what the check after it accepts, not for any whole number
/// of 0 or more (the sample count, from 1 to its largest).
fn counts(message: &str) -> String {
    if message.starts_with("planner.samples:") {
        // (the sample count has an upper limit too, which a too large value is told)
        return message.replace("a whole number of 0 or more", &SampleCount.to_string());
    }
    let at_least_one = ["planner.k:", "planner.max_samples:"];
    if at_least_one.iter().any(|k| message.starts_with(k)) {
        message.replace("a whole number of 0 or more", "a whole number of 1 or more")
    } else {
        message.to_string()
    }
}

/// serde's Rust type names in a message said in words (`expected usize` is `expected a
/// whole number of 0 or more`, `a sequence` is `an array`).
fn plain_types(message: &str) -> String {
    // (toml reads integers beyond 64 bits as i128 and says so: `integer `N` as i128`)
    let message = &message.replace("` as i128", "`").replace("` as u128", "`");
    let Some(at) = message.rfind(", expected ") else {
        return message.to_string();
    };
    let (head, tail) = message.split_at(at + ", expected ".len());
    let words = match tail {
        "usize" | "u64" | "u32" | "u16" | "u8" => "a whole number of 0 or more",
        "isize" | "i64" | "i32" | "i16" | "i8" => "a whole number",
        "f64" | "f32" => "a number",
        "a sequence" => "an array",
        "a boolean" | "bool" => "true or false",
        "variant identifier" => "a name in quotes",
        t if t.starts_with("internally tagged enum") || t.starts_with("struct ") => {
            "a table (an object in JSON)"
        }
        t if t.starts_with("enum ") => "a name in quotes",
        other => other,
    };
    format!("{head}{words}")
}

/// The 1-based line of the `index`-th (from 0) line of `text` that starts with `header`.
fn header_line(text: &str, header: &str, index: usize) -> Option<usize> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| {
            l.trim_start()
                .trim_start_matches('\u{feff}')
                .starts_with(header)
        })
        .nth(index)
        .map(|(i, _)| i + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column() {
        let text = "a = 1\nbé = 2\n";
        assert_eq!(line_column(text, 0), (1, 1));
        assert_eq!(line_column(text, 6), (2, 1));
        assert_eq!(line_column(text, 9), (2, 3)); // after the two-byte é
        assert_eq!(line_column(text, 8), (2, 2)); // inside é: moved back to its start
        assert_eq!(line_column(text, 1000), (3, 1));
    }

    #[test]
    fn sentences_start_in_lower_case_but_acronyms_keep_theirs() {
        assert_eq!(lowercase_start("Expected value"), "expected value");
        assert_eq!(
            lowercase_start("EOF while parsing an object"),
            "EOF while parsing an object"
        );
        assert_eq!(lowercase_start("TOML parse error"), "TOML parse error");
        assert_eq!(lowercase_start("I/O error"), "I/O error");
        assert_eq!(lowercase_start("A value"), "a value");
        assert_eq!(lowercase_start("invalid type"), "invalid type");
        assert_eq!(lowercase_start("Écrit"), "écrit");
        assert_eq!(lowercase_start(""), "");
        // a truncated JSON scene: serde_json's "EOF while parsing an object" as it is
        let e = parse_json(r#"{"robot": {"kind": "point""#, "j.json").unwrap_err();
        assert!(
            e.to_string().contains(": EOF while parsing an object"),
            "{e}"
        );
    }

    #[test]
    fn type_errors_name_the_key() {
        let text = "[robot]\nkind = \"point\"\nbounds = [[0.0, 10.0], [0.0, 10.0]]\n\n[[obstacles]]\nshape = \"circle\"\ncenter = [1.0, 1.0]\nradius = 1.0\n\n[[obstacles]]\nshape = \"circle\"\ncenter = [5.0, 5.0]\nradius = \"1\"\n";
        let e = parse_toml(text, "s.toml").unwrap_err().to_string();
        assert!(
            e.starts_with("s.toml:13:1: obstacles[1].radius: invalid type"),
            "{e}"
        );
        let bad_robot = text.replace("[0.0, 10.0], [0.0, 10.0]", "[0.0, 10.0], [0.0, \"10\"]");
        let e = parse_toml(&bad_robot, "s.toml").unwrap_err().to_string();
        // the element at fault inside the value, where it is in the file
        assert!(
            e.starts_with("s.toml:3:30: robot.bounds[1][1]: invalid type"),
            "{e}"
        );
        let not_a_list = text.replace("[0.0, 10.0], [0.0, 10.0]", "[0.0, 10.0], 3.0");
        let e = parse_toml(&not_a_list, "s.toml").unwrap_err().to_string();
        assert!(e.contains("robot.bounds[1]: invalid type"), "{e}");
        let bad_center = text.replace("center = [5.0, 5.0]", "center = [5.0, true]");
        let e = parse_toml(&bad_center, "s.toml").unwrap_err().to_string();
        assert!(
            e.starts_with("s.toml:12:16: obstacles[1].center[1]: invalid type"),
            "{e}"
        );
        let json = r#"{"robot": {"kind": "point", "bounds": [[0, 1], [0, "1"]]}}"#;
        let e = parse_json(json, "s.json").unwrap_err().to_string();
        assert!(e.contains("robot.bounds[1][1]: invalid type"), "{e}");
        let json = r#"{"robot": {"kind": "point", "bounds": [[0, 1], [0, 1]]}, "obstacles": [{"shape": "circle", "center": [0.5, 0.5], "radius": "x"}]}"#;
        let e = parse_json(json, "s.json").unwrap_err().to_string();
        assert!(e.contains("obstacles[0].radius: invalid type"), "{e}");
        // outside [robot] and the obstacles: the key on the value's line, under its table
        let text = text.replace("radius = \"1\"", "radius = 1.0");
        let planner = format!("{text}\n[planner]\nseed = 1\nk = \"ten\"\n");
        let e = parse_toml(&planner, "s.toml").unwrap_err().to_string();
        assert_eq!(
            e,
            "s.toml:17:5: planner.k: invalid type: string \"ten\", expected a whole number of 1 or more"
        );
        let query = format!("{text}\n[query]\nstart = \"a\"\ngoal = [1.0, 2.0]\n");
        let e = parse_toml(&query, "s.toml").unwrap_err().to_string();
        assert_eq!(
            e,
            "s.toml:16:9: query.start: invalid type: string \"a\", expected an array"
        );
        let inline = format!("query = {{ goal = [1.0, 2.0], start = true }}\n{text}");
        let e = parse_toml(&inline, "s.toml").unwrap_err().to_string();
        assert!(e.contains("start: invalid type: boolean `true`"), "{e}");
        // a number for a named choice; a number too large for a float; not an object
        let sampler = format!("{text}\n[planner]\nsampler = 3\n");
        let e = parse_toml(&sampler, "s.toml").unwrap_err().to_string();
        assert!(
            e.contains("planner.sampler: invalid type: not a name, expected a name in quotes"),
            "{e}"
        );
        let huge = r#"{"robot": {"kind": "point", "bounds": [[0, 1e400], [0, 10]]}}"#;
        let e = parse_json(huge, "s.json").unwrap_err().to_string();
        assert!(e.contains("robot.bounds: number out of range"), "{e}");
        let huge = "[robot]\nkind = \"point\"\nbounds = [[0.0, 1e400], [0.0, 10.0]]\n";
        let e = parse_toml(huge, "s.toml").unwrap_err().to_string();
        assert!(
            e.contains("robot.bounds: floating-point number overflowed"),
            "{e}"
        );
        // JSON has no NaN or infinity (serde_json says only "expected value")
        for bad in ["NaN", "Infinity", "-Infinity"] {
            let json =
                format!(r#"{{"robot": {{"kind": "point", "bounds": [[0, {bad}], [0, 1]]}}}}"#);
            let e = parse_json(&json, "s.json").unwrap_err().to_string();
            assert!(
                e.contains("robot.bounds: JSON has no NaN or infinity: give a finite number"),
                "{bad}: {e}"
            );
        }
        let e = parse_json(r#"{"robot": nope}"#, "s.json")
            .unwrap_err()
            .to_string();
        assert!(!e.contains("NaN"), "{e}");
        // beyond 64 bits, toml's own integer type is not named
        let seed = format!("{text}\n[planner]\nseed = 18446744073709551616\n");
        let e = parse_toml(&seed, "s.toml").unwrap_err().to_string();
        assert!(
            e.contains("planner.seed: invalid type: integer `18446744073709551616`, expected"),
            "{e}"
        );
        // an obstacle without its shape says which
        let second = format!("{text}\n[[obstacles]]\nmin = [1.0, 1.0]\nmax = [2.0, 2.0]\n");
        let e = parse_toml(&second, "s.toml").unwrap_err().to_string();
        assert!(e.contains("missing key 'obstacles[2].shape'"), "{e}");
        // a key missing from a later obstacle names that one, at its own line (toml reports
        // the first obstacle's line)
        let later = "[robot]\nkind = \"point\"\nbounds = [[0.0, 10.0], [0.0, 10.0]]\n\n\
                     [[obstacles]]\nshape = \"box\"\nmin = [1.0, 1.0]\nmax = [2.0, 2.0]\n\n\
                     [[obstacles]]\nshape = \"circle\"\nradius = 1.0\n";
        let e = parse_toml(later, "s.toml").unwrap_err().to_string();
        assert_eq!(e, "s.toml:10:1: missing key 'obstacles[1].center'");
        let later = r#"{"robot": {"kind": "point", "bounds": [[0, 10], [0, 10]]},
            "obstacles": [{"shape": "box", "min": [1, 1], "max": [2, 2]},
                          {"shape": "circle", "radius": 1}]}"#;
        let e = parse_json(later, "s.json").unwrap_err().to_string();
        assert!(e.ends_with(": missing key 'obstacles[1].center'"), "{e}");
        // an unknown named value names its key
        let metric = format!("{text}\n[planner]\nmetric = \"bogus\"\n");
        let e = parse_toml(&metric, "s.toml").unwrap_err().to_string();
        assert!(e.contains(": planner.metric: unknown value 'bogus'"), "{e}");
        let shape = text.replacen("shape = \"circle\"", "shape = \"Box\"", 1);
        let e = parse_toml(&shape, "s.toml").unwrap_err().to_string();
        assert!(
            e.contains(": obstacles[0].shape: unknown value 'Box'"),
            "{e}"
        );
        let kind = r#"{"robot": {"kind": "pointy", "bounds": [[0, 1], [0, 1]]}}"#;
        let e = parse_json(kind, "s.json").unwrap_err().to_string();
        assert!(e.contains(": robot.kind: unknown value 'pointy'"), "{e}");
        let e = parse_json("[]", "s.json").unwrap_err().to_string();
        assert!(
            e.ends_with(
                "a scene is a JSON object (with \"robot\" and its other tables), not an array"
            ),
            "{e}"
        );
    }

    #[test]
    fn errors_point_at_the_key() {
        let robot = "[robot]\nkind = \"point\"\nradious = 1\nbounds = [[0, 1], [0, 1]]\n";
        let e = parse_toml(robot, "s.toml").unwrap_err().to_string();
        assert!(e.starts_with("s.toml:3:1: unknown key 'radious'"), "{e}");
        let typed = "[robot]\nkind = \"point\"\n  bounds = 3\n";
        let e = parse_toml(typed, "s.toml").unwrap_err().to_string();
        assert!(
            e.starts_with("s.toml:3:3: robot.bounds: invalid type: integer `3`, expected an array"),
            "{e}"
        );
        let twice = "[robot]\nkind = \"point\"\nbounds = [[0, 1]]\nbounds = [[0, 1]]\n";
        let e = parse_toml(twice, "s.toml").unwrap_err().to_string();
        assert!(
            e.starts_with("s.toml:4:1: duplicate key 'robot.bounds'"),
            "{e}"
        );
        let e = parse_toml("robot = 5\n", "s.toml").unwrap_err().to_string();
        assert!(e.ends_with("expected a table (an object in JSON)"), "{e}");
        let e = parse_toml("[robot]\nkind = 3\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.ends_with("expected a name in quotes"), "{e}");
        let planner = r#"{"robot": {"kind": "point", "bounds": [[0, 1], [0, 1]]}, "planner": {"seed": 1, "k": "ten"}}"#;
        let e = parse_json(planner, "s.json").unwrap_err().to_string();
        assert!(
            e.contains(": planner.k: invalid type: string \"ten\""),
            "{e}"
        );
        let query = "{\"robot\": {\"kind\": \"point\", \"bounds\": [[0, 1], [0, 1]]},\n \"query\": {\"start\": [0.5, \"x\"], \"goal\": [1, 1]}}";
        let e = parse_json(query, "s.json").unwrap_err().to_string();
        assert!(e.starts_with("s.json:2:"), "{e}");
        assert!(e.contains("query.start: invalid type"), "{e}");
        let json = "\u{feff}{\"robot\": {\"kind\": \"point\", \"bounds\": [[0, 1], [0, 1]]}}";
        assert!(
            parse_json(json, "s.json").is_ok(),
            "a byte-order mark is skipped"
        );
    }

    #[test]
    fn a_sample_count_above_the_roadmap_limit_is_refused_at_its_line() {
        let robot = "[robot]\nkind = \"point\"\nbounds = [[0.0, 10.0], [0.0, 10.0]]\n";
        let max = prm_core::MAX_SAMPLES;
        let at_max = format!("{robot}[planner]\nk = 3\nsamples = {max}\n");
        assert_eq!(
            parse_toml(&at_max, "s.toml").unwrap().planner.samples,
            Some(max)
        );
        let words = format!("expected a whole number from 1 to {max}");
        let above = format!("{robot}[planner]\nk = 3\nsamples = {}\n", max + 1);
        let e = parse_toml(&above, "s.toml").unwrap_err().to_string();
        assert_eq!(
            e,
            format!(
                "s.toml:6:11: planner.samples: invalid value: integer `{}`, {words}",
                max + 1
            )
        );
        // the largest TOML integer, an inline table, and JSON
        let huge = format!("{robot}[planner]\nsamples = 9223372036854775807\n");
        let e = parse_toml(&huge, "s.toml").unwrap_err().to_string();
        assert!(
            e.starts_with("s.toml:5:11: planner.samples: invalid value"),
            "{e}"
        );
        let inline = format!("planner = {{ samples = 3000000000 }}\n{robot}");
        let e = parse_toml(&inline, "s.toml").unwrap_err().to_string();
        // (in an inline table the key is named without its table, as for other keys)
        assert!(e.starts_with("s.toml:1:23: samples: invalid value"), "{e}");
        assert!(e.ends_with(&words), "{e}");
        let json = "{\"robot\": {\"kind\": \"point\", \"bounds\": [[0, 1], [0, 1]]},\n \"planner\": {\"samples\": 18446744073709551615}}";
        let e = parse_json(json, "s.json").unwrap_err().to_string();
        assert!(e.starts_with("s.json:2:"), "{e}");
        assert!(
            e.contains(": planner.samples: invalid value: integer `18446744073709551615`"),
            "{e}"
        );
        // a negative count is told the same range
        let negative = format!("{robot}[planner]\nsamples = -1\n");
        let e = parse_toml(&negative, "s.toml").unwrap_err().to_string();
        assert!(e.ends_with(&words), "{e}");
    }

    #[test]
    fn array_rows_are_not_tables() {
        let arm = "[robot]\nkind = \"planar-arm\"\nbase = [0, 0]\nbounds = [\n  [-3.0, 3.0],\n  [-3.0, 3.0],\n]\nlinks = [1, 1]\nlinks = [1, 1]\n";
        let e = parse_toml(arm, "s.toml").unwrap_err().to_string();
        assert!(e.contains("duplicate key 'robot.links'"), "{e}");
        let typo = arm.replacen("links = [1, 1]\n", "self_colision = true\n", 1);
        let e = parse_toml(&typo, "s.toml").unwrap_err().to_string();
        assert!(
            e.starts_with("s.toml:8:1: unknown key 'self_colision'"),
            "{e}"
        );
        let twice = "[robot]\nkind = \"point\"\nbounds = [[0, 1]]\n[[obstacles]]\nshape = \"circle\"\ncenter = [0, 0]\nradius = 1\n[robot]\n";
        let e = parse_toml(twice, "s.toml").unwrap_err().to_string();
        assert!(e.contains("the table [robot] is given twice"), "{e}");
        assert_eq!(table_header("  [-3.0, 3.0],"), None);
        assert_eq!(table_header("[[obstacles]]"), Some("obstacles"));
        assert_eq!(table_header("\u{feff}[planner] # comment"), Some("planner"));
    }

    #[test]
    fn errors_in_multi_line_arrays_point_at_the_value() {
        // in [robot] and the obstacles (which serde reports at their table): the element's
        // own line and column, past comments, strings and nested arrays
        let robot = "[robot]\nkind = \"point\"\nbounds = [\n  [0.0, 10.0], # a [comment], too\n  [0.0, \"x\"],\n]\n";
        let e = parse_toml(robot, "s.toml").unwrap_err().to_string();
        assert_eq!(
            e,
            "s.toml:5:9: robot.bounds[1][1]: invalid type: string \"x\", expected a number"
        );
        let obstacle = "[robot]\nkind = \"point\"\nbounds = [[0.0, 10.0], [0.0, 10.0]]\n\
                        [[obstacles]]\nshape = \"box\"\nmin = [0, 0]\nmax = [1, 1]\n\
                        [[obstacles]]\nshape = \"circle\"\nradius = 1.0\ncenter = [\n 1,\n\n  'q,]',\n]\n";
        let e = parse_toml(obstacle, "s.toml").unwrap_err().to_string();
        assert!(
            e.starts_with("s.toml:14:3: obstacles[1].center[1]: invalid type: string \"q,]\""),
            "{e}"
        );
        let row = robot.replace("  [0.0, \"x\"],", "  3.0,");
        let e = parse_toml(&row, "s.toml").unwrap_err().to_string();
        assert!(
            e.starts_with("s.toml:5:3: robot.bounds[1]: invalid type"),
            "{e}"
        );
        // elsewhere (serde's span is the value) the key of the array around it is named
        let query = "[robot]\nkind = \"point\"\nbounds = [[0.0, 10.0], [0.0, 10.0]]\n[query]\nstart = [\n  1.0,\n  \"a\",\n]\ngoal = [1, 1]\n";
        let e = parse_toml(query, "s.toml").unwrap_err().to_string();
        assert_eq!(
            e,
            "s.toml:7:3: query.start: invalid type: string \"a\", expected a number"
        );
        let overflow = "[robot]\nkind = \"point\"\nbounds = [[0.0, 10.0],\n [0.0, 1e400]]\n";
        let e = parse_toml(overflow, "s.toml").unwrap_err().to_string();
        assert_eq!(
            e,
            "s.toml:4:8: robot.bounds: floating-point number overflowed"
        );
        // the scanners, on their own
        let text = "a = [\n 1, # x, [\n [2, \"]\\\"\"],\n '''b\n,'''\n]\n";
        let open = text.find('[').unwrap();
        assert_eq!(element_at(text, open, &[0]), text.find('1'));
        assert_eq!(
            element_at(text, open, &[1]),
            text.find(" [2").map(|i| i + 1)
        );
        assert_eq!(element_at(text, open, &[1, 1]), text.find("\"]"));
        assert_eq!(element_at(text, open, &[2]), text.find("'''"));
        assert_eq!(element_at(text, open, &[3]), None);
        assert_eq!(element_at(text, open, &[0, 0]), None);
        assert_eq!(array_around(text, text.find("'''b").unwrap()), Some(open));
        assert_eq!(array_around(text, text.find('2').unwrap()), Some(open));
        assert_eq!(array_around("[t]\nk = 1\n", 8), None);
        assert_eq!(indices("bounds[1][0]"), vec![1, 0]);
        assert_eq!(indices("radius"), Vec::<usize>::new());
    }

    #[test]
    fn keys_and_type_words() {
        let text = "name = 1\n[planner]\nk = 'x'\n[[obstacles]]\nradius = [\n 1, 2]\n";
        assert_eq!(key_at(text, 7), Some("name".into()));
        assert_eq!(key_at(text, 22), Some("planner.k".into()));
        assert_eq!(
            key_at(text, text.find("[\n").unwrap()),
            Some("obstacles[0].radius".into())
        );
        let second = format!("{text}[[obstacles]]\nshape = 3\n");
        assert_eq!(
            key_at(&second, second.rfind('3').unwrap()),
            Some("obstacles[1].shape".into())
        );
        assert_eq!(key_at(text, text.find(" 1,").unwrap()), None);
        assert_eq!(
            plain_types("invalid type: string \"x\", expected f64"),
            "invalid type: string \"x\", expected a number"
        );
        assert_eq!(plain_types("no expectation"), "no expectation");
    }

    #[test]
    fn classifies_messages() {
        let e = classify("f", 1, 2, "unknown field `radiu`, expected one of `a`, `b`");
        assert!(
            matches!(e, LoadSceneError::UnknownKey { ref key, .. } if key == "radiu"),
            "{e}"
        );
        assert_eq!(
            e.to_string(),
            "f:1:2: unknown key 'radiu', expected one of `a`, `b`"
        );
        let e = classify("f", 1, 2, "unknown variant `boxx`, expected `box`");
        assert!(matches!(e, LoadSceneError::UnknownVariant { ref value, .. } if value == "boxx"));
        let e = classify("f", 1, 2, "missing field `kind`");
        assert!(matches!(e, LoadSceneError::MissingKey { ref key, .. } if key == "kind"));
        let e = classify("f", 3, 4, "Invalid type");
        assert_eq!(e.to_string(), "f:3:4: invalid type");
    }
}
