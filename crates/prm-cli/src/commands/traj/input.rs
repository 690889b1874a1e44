//! Parsing of `prm traj` values: comma lists, per-joint broadcasting, waypoint CSV files.

use std::path::Path;

use super::scene_path::{Label, json_labels, labels};
use crate::error::{CliError, CliResult};

/// Parses one number of `flag`.
pub fn number(flag: &str, cell: &str) -> CliResult<f64> {
    let cell = cell.trim();
    let v: f64 = cell
        .parse()
        .map_err(|_| CliError::input(format!("{flag}: '{cell}' is not a number")))?;
    if !v.is_finite() {
        return Err(CliError::input(format!(
            "{flag} value {cell} is not finite"
        )));
    }
    Ok(v)
}

/// Parses a comma list of numbers given to `flag`.
pub fn list(flag: &str, s: &str) -> CliResult<Vec<f64>> {
    if s.trim().is_empty() {
        return Err(CliError::input(format!("{flag} needs at least one number")));
    }
    s.split(',')
        .enumerate()
        .map(|(i, c)| {
            if c.trim().is_empty() {
                // (`0,,1` or `0,1,`: a comma too many, not a value that is '')
                return Err(CliError::input(crate::args::empty_value(flag, i)));
            }
            number(flag, c)
        })
        .collect()
}

/// Parses exactly one number given to `flag`.
pub fn scalar(flag: &str, s: &str) -> CliResult<f64> {
    let v = list(flag, s)?;
    if v.len() != 1 {
        return Err(CliError::input(format!(
            "{flag} takes one number, got {} ({s})",
            v.len()
        )));
    }
    Ok(v[0])
}

/// Parses a `;`-separated group of comma lists (one per joint); with several, an error names
/// the joint (`--q joint 2: ...`), and an empty one where it is (`0,30;`: joint 2, after the
/// last `;`).
pub fn groups(flag: &str, s: &str) -> CliResult<Vec<Vec<f64>>> {
    let parts: Vec<&str> = s.split(';').collect();
    if parts.len() == 1 {
        return Ok(vec![list(flag, s)?]);
    }
    let last = parts.len() - 1;
    parts
        .iter()
        .enumerate()
        .map(|(j, g)| {
            if g.trim().is_empty() {
                let place = match j {
                    0 => "before the first ';'".to_string(),
                    j if j == last => "after the last ';'".to_string(),
                    j => format!(
                        "between the {} and the {} ';'",
                        crate::args::ordinal(j),
                        crate::args::ordinal(j + 1)
                    ),
                };
                return Err(CliError::input(format!(
                    "{flag} has no numbers for joint {} ({place}): every joint needs its comma list",
                    j + 1
                )));
            }
            list(&format!("{flag} joint {}", j + 1), g)
        })
        .collect()
}

/// `v` broadcast to `n` joints: one value for all, or exactly `n`.
pub fn per_joint(flag: &str, v: Vec<f64>, n: usize, reference: &str) -> CliResult<Vec<f64>> {
    match v.len() {
        1 => Ok(vec![v[0]; n]),
        m if m == n => Ok(v),
        m => Err(CliError::input(format!(
            "{flag} has {} but {reference} has {n}",
            crate::output::count(m as u32, "value")
        ))),
    }
}

/// `v` must have exactly `n` values (lists that define the joints).
pub fn exactly(flag: &str, v: Vec<f64>, n: usize, reference: &str) -> CliResult<Vec<f64>> {
    if v.len() == n {
        Ok(v)
    } else {
        Err(CliError::input(format!(
            "{flag} has {} but {reference} has {n}",
            crate::output::count(v.len() as u32, "value")
        )))
    }
}

/// Every value of `flag` must be strictly positive.
pub fn positive(flag: &str, v: &[f64]) -> CliResult<()> {
    match v.iter().find(|x| **x <= 0.0) {
        Some(x) => Err(CliError::input(format!(
            "{flag} {} must be positive",
            super::emit::num(*x)
        ))),
        None => Ok(()),
    }
}

/// `tf` must be greater than `t0`, and the duration `tf - t0` a finite number.
pub fn interval(t0: f64, tf: f64) -> CliResult<()> {
    let num = super::emit::num;
    if tf <= t0 {
        Err(CliError::input(format!(
            "--tf {} must be greater than --t0 {}",
            num(tf),
            num(t0)
        )))
    } else if !(tf - t0).is_finite() {
        Err(CliError::input(format!(
            "the duration --tf {} minus --t0 {} overflows: it must be a finite number of seconds",
            num(tf),
            num(t0)
        )))
    } else {
        Ok(())
    }
}

/// Parses the text of a waypoint CSV named `name` (for messages).
#[cfg(test)]
fn parse_waypoints(text: &str, name: &str) -> CliResult<Vec<Vec<f64>>> {
    Ok(parse_rows(text, name, "waypoints")?
        .into_iter()
        .map(|(_, r)| r)
        .collect())
}

/// Reads a CSV of numbers (a recorded joint path, or poses): one row per line,
/// comma-separated, an optional header line first (names, no number), blank lines and lines
/// starting with `#` skipped; each row comes with its line number (from 1).
/// `what` names the rows in the message for a file without any (`waypoints`, `poses`). The
/// file is an input of the command: no output may replace it.
pub fn rows_csv(path: &Path, what: &str) -> CliResult<Vec<(usize, Vec<f64>)>> {
    let text = read_input(path, what)?;
    parse_rows(&text, &path.display().to_string(), what)
}

/// The text of the input file `path` of `what` (`waypoints`, `poses`), without a byte-order
/// mark (which some editors write): read with the scene loader's checks, and noted as an
/// input that no output may replace.
fn read_input(path: &Path, what: &str) -> CliResult<String> {
    let text = prm_scene::input::read_text_file(path, &format!("a {what} file"))
        .map_err(|e| CliError::input(format!("cannot read {}: {e}", path.display())))?;
    crate::output::note_input(path, format!("the {what} file"));
    Ok(match text.strip_prefix('\u{feff}') {
        Some(t) => t.to_string(),
        None => text,
    })
}

/// Whether `text` is JSON rather than CSV: its first character other than white space is
/// `{` (a CSV row cannot start so).
pub fn is_json_object(text: &str) -> bool {
    text.trim_start().starts_with('{')
}

/// Reads a waypoints file: a CSV of configurations (see [`rows_csv`]), or the JSON answer of
/// `prm plan --json` or `prm query --json` (a file whose first character other than white
/// space is `{`), whose "path" array holds them. Each waypoint comes with its label for
/// messages (its CSV line, or its index in the "path" array).
///
/// # Errors
/// Exit 2 naming the file and the line, column or element at fault; a JSON answer of no path
/// (its "path" empty) is refused with its reason.
pub fn waypoints(path: &Path) -> CliResult<(Vec<Vec<f64>>, Vec<Label>)> {
    let text = read_input(path, "waypoints")?;
    let name = path.display().to_string();
    if is_json_object(&text) {
        let (rows, reason) = crate::commands::render::parse_path_json(&text, &name)?;
        if rows.is_empty() {
            return Err(CliError::input(format!(
                "{name} holds no path{}: there are no waypoints to time",
                reason.map_or_else(String::new, |r| format!(" (no path: {r})"))
            )));
        }
        let labels = json_labels("waypoint", rows.len());
        return Ok((rows, labels));
    }
    let rows = parse_rows(&text, &name, "waypoints")?;
    let labels = labels("waypoint", &rows);
    Ok((rows.into_iter().map(|r| r.1).collect(), labels))
}

/// Parses the text of a CSV of numbers named `name`: `(line number, row)` for every data
/// line, all rows of the same length, an optional header line first; `what` names the rows
/// when there are none.
pub fn parse_rows(text: &str, name: &str, what: &str) -> CliResult<Vec<(usize, Vec<f64>)>> {
    let mut rows: Vec<(usize, Vec<f64>)> = Vec::new();
    let mut first_line: Option<usize> = None;
    let mut seen_content = false;
    // (line, columns) of the header, whose width the rows must have
    let mut header: Option<(usize, usize)> = None;
    for (i, line) in crate::args::csv_lines(text).enumerate() {
        let line_no = i + 1;
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = crate::args::csv_cells(line);
        let parsed: Vec<Option<f64>> = cells.iter().map(|c| c.parse::<f64>().ok()).collect();
        if !seen_content {
            seen_content = true;
            if !crate::args::has_number(&cells) {
                // a header line: names only (a first row with a number in it and a typo
                // elsewhere is an error below, not a skipped header)
                header = Some((line_no, cells.len()));
                continue;
            }
        }
        if let Some((h, width)) = header
            && cells.len() != width
        {
            return Err(CliError::input(format!(
                "{name} line {line_no} has {} but its header (line {h}) names {width}",
                crate::output::count(cells.len() as u32, "column")
            )));
        }
        let mut row = Vec::with_capacity(cells.len());
        for (col, (cell, v)) in cells.iter().zip(&parsed).enumerate() {
            match v {
                Some(v) if v.is_finite() => row.push(*v),
                Some(_) => {
                    return Err(CliError::input(format!(
                        "{name} line {line_no}, column {}: '{cell}' is not finite",
                        col + 1
                    )));
                }
                None => {
                    return Err(CliError::input(format!(
                        "{name} line {line_no}, column {}: '{cell}' is not a number",
                        col + 1
                    )));
                }
            }
        }
        if let (Some(first), Some((_, r0))) = (first_line, rows.first())
            && r0.len() != row.len()
        {
            return Err(CliError::input(format!(
                "{name} line {line_no} has {} but line {first} has {}",
                crate::output::count(row.len() as u32, "column"),
                r0.len()
            )));
        }
        if first_line.is_none() {
            first_line = Some(line_no);
        }
        rows.push((line_no, row));
    }
    if rows.is_empty() {
        return Err(CliError::input(format!("{name} has no {what}")));
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists() {
        assert_eq!(list("--q0", "1, -2,3e1").unwrap(), vec![1.0, -2.0, 30.0]);
        assert_eq!(
            list("--q0", "1,x").unwrap_err().message,
            "--q0: 'x' is not a number"
        );
        assert_eq!(
            list("--q0", "inf").unwrap_err().message,
            "--q0 value inf is not finite"
        );
        assert_eq!(
            per_joint("--v0", vec![0.0], 3, "--q0").unwrap(),
            vec![0.0; 3]
        );
        assert!(per_joint("--v0", vec![0.0, 1.0], 3, "--q0").is_err());
        assert_eq!(groups("--q", "0,1;2,3").unwrap().len(), 2);
        // the joint that is empty, or at fault, is named
        assert_eq!(
            groups("--q", "0,30;").unwrap_err().message,
            "--q has no numbers for joint 2 (after the last ';'): every joint needs its comma list"
        );
        assert_eq!(
            groups("--q", ";0,30").unwrap_err().message,
            "--q has no numbers for joint 1 (before the first ';'): every joint needs its comma list"
        );
        assert_eq!(
            groups("--q", "0;;1;2").unwrap_err().message,
            "--q has no numbers for joint 2 (between the 1st and the 2nd ';'): every joint needs its comma list"
        );
        assert_eq!(
            groups("--q", "0,1;0,x").unwrap_err().message,
            "--q joint 2: 'x' is not a number"
        );
        assert_eq!(
            groups("--q", "0,1;0,,2").unwrap_err().message,
            "--q joint 2 has an empty value after its 1st number"
        );
        assert_eq!(
            list("--q0", "1,2,").unwrap_err().message,
            "--q0 has an empty value after its 2nd number"
        );
        assert_eq!(
            groups("--q", "").unwrap_err().message,
            "--q needs at least one number"
        );
    }

    #[test]
    fn csv() {
        let w = parse_waypoints("q1,q2\n0,0\n\n1,2\n", "f.csv").unwrap();
        assert_eq!(w, vec![vec![0.0, 0.0], vec![1.0, 2.0]]);
        // \r\n and lone \r end lines too
        for text in ["q1,q2\r\n0,0\r\n1,2\r\n", "q1,q2\r0,0\r1,2\r"] {
            assert_eq!(parse_waypoints(text, "f.csv").unwrap(), w, "{text:?}");
        }
        let e = parse_waypoints("0,0\r1\r", "f.csv").unwrap_err();
        assert_eq!(e.message, "f.csv line 2 has 1 column but line 1 has 2");
        let e = parse_waypoints("q1,q2\n0,0\n1,zz\n", "f.csv").unwrap_err();
        assert_eq!(e.message, "f.csv line 3, column 2: 'zz' is not a number");
        let e = parse_waypoints("0,0\n1\n", "f.csv").unwrap_err();
        assert_eq!(e.message, "f.csv line 2 has 1 column but line 1 has 2");
        assert!(parse_waypoints("a,b\n", "f.csv").is_err());
        let r = parse_rows("# poses\nx,y\n1,2\n\n3,4\n", "p.csv", "poses").unwrap();
        assert_eq!(r, vec![(3, vec![1.0, 2.0]), (5, vec![3.0, 4.0])]);
        // a mistyped first row is an error, not a header; quoted cells are their content
        let e = parse_waypoints("0,0x\n3,4\n", "f.csv").unwrap_err();
        assert_eq!(e.message, "f.csv line 1, column 2: '0x' is not a number");
        let w = parse_waypoints("\"q1\",\"q2\"\n\"1\",\"2\"\n3, \"4\"\n", "f.csv").unwrap();
        assert_eq!(w, vec![vec![1.0, 2.0], vec![3.0, 4.0]]);
        let e = parse_rows("x,y\n", "p.csv", "poses").unwrap_err();
        assert_eq!(e.message, "p.csv has no poses");
        // `inf` reads as a number, not a name (as in the queries file)
        let e = parse_waypoints("inf,x\n0,0\n", "f.csv").unwrap_err();
        assert_eq!(e.message, "f.csv line 1, column 1: 'inf' is not finite");
    }
}
