//! Scenario files: the bundled paper scenario with one numeric value replaced by a hostile
//! one (the error must name that key), and whole-text mutations of it for the loader
//! (bytes cut, repeated, swapped or inserted, lines moved, sections renamed). A loaded
//! scenario's run (at most 2 ms) must be a finite `Ok` or a typed error.

use crate::pair::{check_error, check_run};
use crate::tally::{Outcome, hostile, run};
use geardyn::{Error, Scenario};
use proptest::prelude::*;

/// The bundled paper scenario.
const PAPER: &str = include_str!("../../examples/scenarios/paper.toml");

/// The key (`section.name`) of each line holding a numeric value.
fn numeric_lines() -> Vec<(usize, String)> {
    let mut section = String::new();
    let mut out = Vec::new();
    for (i, l) in PAPER.lines().enumerate() {
        let l = l.split('#').next().unwrap().trim();
        if l.starts_with('[') {
            section = l.trim_matches(['[', ']']).to_string();
        } else if let Some((k, v)) = l.split_once('=')
            && v.trim().parse::<f64>().is_ok()
        {
            out.push((i, format!("{section}.{}", k.trim())));
        }
    }
    out
}

/// TOML's spelling of `value`.
fn toml_number(value: f64) -> String {
    if value.is_nan() {
        "nan".into()
    } else if value.is_infinite() {
        if value > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        }
    } else {
        format!("{value:e}")
    }
}

/// Loads `text` and runs what it describes for at most 2 ms.
fn load_and_run(text: &str) -> Result<Outcome, Error> {
    let s = Scenario::from_toml(text)?;
    let (pair, sim) = (s.pair()?, s.simulation()?);
    let t_end = sim.get_t_end().min(2e-3);
    Ok(check_run(&pair, sim.t_end(t_end)))
}

fn one_value(&(line, ref key, value): &(usize, String, f64)) -> Outcome {
    let text: Vec<String> = PAPER
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == line {
                let k = l.split('=').next().unwrap();
                format!("{k}= {}", toml_number(value))
            } else {
                l.to_string()
            }
        })
        .collect();
    match load_and_run(&text.join("\n")) {
        Ok(o) => o,
        Err(e @ Error::Scenario { .. }) if !names_key(&e, key) => {
            Outcome::Finding(format!("named the wrong key for `{key}`: {e}"))
        }
        Err(e) => check_error(&e),
    }
}

/// Whether a scenario error names `key` (or one component of it).
fn names_key(e: &Error, key: &str) -> bool {
    let Error::Scenario { key: named, .. } = e else {
        return true;
    };
    // A list key written as one number is named by its first component; the gear
    // geometry's interference checks name the whole `[gears]` section, since they
    // involve the module, the teeth, the pressure angle and the addendum together.
    named == key
        || named
            .strip_prefix(key)
            .is_some_and(|rest| rest.starts_with('.'))
        || (named == "gears" && key.starts_with("gears."))
}

fn value_case() -> impl Strategy<Value = (usize, String, f64)> {
    (prop::sample::select(numeric_lines()), hostile()).prop_map(|((l, k), v)| (l, k, v))
}

/// Pieces of TOML and hostile text to insert.
const TOKENS: &[&str] = &[
    "[",
    "]",
    "[[",
    "]]",
    "=",
    "\"",
    "'",
    "\n",
    "#",
    ",",
    ".",
    "-",
    "1e999",
    "nan",
    "inf",
    "0x1F",
    "1_0",
    "true",
    "[gears]",
    "[[gears]]",
    "[drives]",
    "[run]",
    "module = 1",
    "teeth = [1, 2]",
    "k_single = 1e9",
    "exponent = 10",
    "{}",
    "\u{0}",
    "é",
    "9999999999999999999999",
];

/// One edit of the text, applied at byte positions taken modulo its length.
#[derive(Debug, Clone)]
enum Edit {
    Cut(usize, usize),
    Repeat(usize, usize),
    Insert(usize, usize),
    SwapLines(usize, usize),
    Byte(usize, u8),
}

fn apply(text: &mut Vec<u8>, edit: &Edit) {
    let n = text.len().max(1);
    match *edit {
        Edit::Cut(at, len) => {
            let at = at % n;
            let end = (at + len % 64).min(text.len());
            text.drain(at.min(end)..end);
        }
        Edit::Repeat(at, len) => {
            let at = at % n;
            let end = (at + len % 256).min(text.len());
            let piece = text[at.min(end)..end].to_vec();
            text.splice(at..at, piece);
        }
        Edit::Insert(at, token) => {
            let at = (at % n).min(text.len());
            text.splice(at..at, TOKENS[token % TOKENS.len()].bytes());
        }
        Edit::SwapLines(a, b) => {
            let s = String::from_utf8_lossy(text).into_owned();
            let mut lines: Vec<&str> = s.lines().collect();
            let m = lines.len().max(1);
            if !lines.is_empty() {
                lines.swap(a % m, b % m);
            }
            *text = lines.join("\n").into_bytes();
        }
        Edit::Byte(at, b) => {
            if !text.is_empty() {
                text[at % n] = b;
            }
        }
    }
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, l)| Edit::Cut(a, l)),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, l)| Edit::Repeat(a, l)),
        3 => (any::<usize>(), any::<usize>()).prop_map(|(a, t)| Edit::Insert(a, t)),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::SwapLines(a, b)),
        1 => (any::<usize>(), any::<u8>()).prop_map(|(a, b)| Edit::Byte(a, b)),
    ]
}

fn mutated_text(edits: &Vec<Edit>) -> Outcome {
    let mut text = PAPER.as_bytes().to_vec();
    for e in edits {
        apply(&mut text, e);
    }
    let Ok(text) = String::from_utf8(text) else {
        return Outcome::Answered;
    };
    match load_and_run(&text) {
        Ok(o) => o,
        Err(e) => check_error(&e),
    }
}

fn text_case() -> impl Strategy<Value = Vec<Edit>> {
    prop::collection::vec(edit(), 1..6)
}

#[test]
fn mutated_values_are_answered() {
    assert!(numeric_lines().len() > 20);
    run("scenario values", crate::CI_CASES, value_case(), one_value);
}

#[test]
fn mutated_texts_are_answered() {
    run("loader texts", crate::CI_CASES, text_case(), mutated_text);
}

#[test]
#[ignore = "the full campaign; see the binary's docs"]
fn mutated_values_are_answered_campaign() {
    run(
        "scenario values",
        crate::campaign_cases(),
        value_case(),
        one_value,
    );
}

#[test]
#[ignore = "the full campaign; see the binary's docs"]
fn mutated_texts_are_answered_campaign() {
    run(
        "loader texts",
        crate::campaign_cases(),
        text_case(),
        mutated_text,
    );
}
