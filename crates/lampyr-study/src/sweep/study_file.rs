//! The study file: a base scene and the keys to vary (`docs/design-study.md`).
//!
//! ```toml
//! base = "scene.toml"    # relative to the study file; left out, the built-in default scene
//! combine = "product"    # every combination of the values (the default), or "zip"
//!
//! [vary]
//! "surface[0].generator.pitch_mm" = [12, 14, 16, 18]
//! "surface[0].generator.tube_diameter_mm" = { start = 10, stop = 14, step = 2 }
//! ```
//!
//! Everything is checked before any variant runs: the file's keys, each list and range, that every
//! key can be set in the base scene, and every variant's scene by the scene file's own checks (a
//! `limbs` on a spiral lamp, a negative pitch, a string for a length are refused here, naming the
//! study file's line). What only the lamp model finds when it builds the lamp (a pitch so small
//! that the turns touch) is the variant's own failure: it is recorded, and the others run.

use std::path::{Path, PathBuf};

use toml_edit::{DocumentMut, Item, Value};

use super::key_path::{self, Step};
use super::{Job, Plan};
use crate::scene_file::locate::Context;
use crate::scene_file::{SceneFile, DEFAULT_SCENE_TOML};
use lampyr::{Error, Result};

/// Most variants one study may have.
pub const MAX_VARIANTS: usize = 100_000;

/// How the keys' values are combined into variants.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Combine {
    /// Every combination, the first key varying slowest.
    Product,
    /// The i-th value of every key (the lists must be equally long).
    Zip,
}

/// One key and its values.
struct Swept {
    key: String,
    /// The key's path in the study file (`vary."surface[0].generator.pitch_mm"`), for lines.
    study_key: String,
    steps: Vec<Step>,
    values: Vec<Value>,
}

/// A number of a range: its value and whether it was written as an integer.
fn number(item: Option<&Item>, key: &str, cx: &Context) -> Result<(f64, bool)> {
    let value =
        item.and_then(Item::as_value).ok_or_else(|| cx.error(key, "is missing: a range needs start, stop and step"))?;
    match number_of(value) {
        Some(v) if v.is_finite() => Ok((v, value.is_integer())),
        _ => Err(cx.error(key, "must be a finite number")),
    }
}

/// The values of a range {start, stop, step}, stop included where the steps reach it (to 1e-9 of
/// a step). Integers where all three are integers; else numbers rounded to 12 significant digits of
/// the range's largest magnitude.
fn range_values(table: &dyn toml_edit::TableLike, study_key: &str, cx: &Context) -> Result<Vec<Value>> {
    let table = match table.get("range").and_then(Item::as_table_like) {
        Some(inner) if table.len() == 1 => inner,
        _ => table,
    };
    if let Some((other, _)) = table.iter().find(|(k, _)| !["start", "stop", "step"].contains(k)) {
        return Err(cx.error(
            &format!("{study_key}.{other}"),
            format!("unknown key `{other}`: a range has start, stop and step"),
        ));
    }
    let (start, i0) = number(table.get("start"), &format!("{study_key}.start"), cx)?;
    let (stop, i1) = number(table.get("stop"), &format!("{study_key}.stop"), cx)?;
    let (step, i2) = number(table.get("step"), &format!("{study_key}.step"), cx)?;
    if step == 0.0 {
        return Err(cx.error(&format!("{study_key}.step"), "must not be 0"));
    }
    let count = ((stop - start) / step + 1e-9).floor();
    if count.is_nan() || count < 0.0 {
        return Err(cx.error(study_key, format!("the range from {start} to {stop} in steps of {step} is empty")));
    }
    if count >= MAX_VARIANTS as f64 {
        return Err(cx.error(study_key, format!("the range has more than {MAX_VARIANTS} values")));
    }
    let integers = i0 && i1 && i2;
    // 12 significant digits of the range's largest magnitude: 0.1 + 2 × 0.1 reads 0.3, and
    // −0.3 + 3 × 0.1 reads 0.
    let magnitude = start.abs().max(stop.abs()).max(step.abs());
    let digits = 12 - magnitude.log10().ceil() as i32;
    let round = |v: f64| -> f64 {
        let r = if digits >= 0 {
            let f = 10f64.powi(digits.min(300));
            (v * f).round() / f
        } else {
            let f = 10f64.powi((-digits).min(300));
            (v / f).round() * f
        };
        if r.is_finite() {
            r + 0.0
        } else {
            v
        }
    };
    Ok((0..=count as usize)
        .map(|i| {
            let v = start + i as f64 * step;
            if integers {
                Value::from(v.round() as i64)
            } else {
                Value::from(round(v))
            }
        })
        .collect())
}

/// A value's number, where it is one.
fn number_of(value: &Value) -> Option<f64> {
    match value {
        Value::Integer(i) => Some(*i.value() as f64),
        Value::Float(f) => Some(*f.value()),
        _ => None,
    }
}

/// A value with no comments or spacing of its own, as it is written into a variant's scene.
fn bare(value: &Value) -> Value {
    let mut value = value.clone();
    value.decor_mut().clear();
    if let Value::Array(array) = &mut value {
        array.fmt();
    }
    if let Value::InlineTable(table) = &mut value {
        table.fmt();
    }
    value
}

/// The value as the sweep table writes it: strings bare, everything else as TOML.
pub(crate) fn shown(value: &Value) -> String {
    match value.as_str() {
        Some(s) => s.to_string(),
        None => bare(value).to_string().trim().to_string(),
    }
}

/// Reads the study file at `path` and expands it into its variants; see the module's docs.
pub fn read(path: &Path) -> Result<Plan> {
    parse(&crate::scene_file::read_text(path)?, path)
}

/// Parses study `text` (read from `path`, which names it in messages and whose folder a relative
/// `base` is taken from) and expands it into its variants.
pub fn parse(text: &str, path: &Path) -> Result<Plan> {
    let cx = Context::new(text, path);
    let doc: DocumentMut = text.parse().map_err(|e: toml_edit::TomlError| {
        let line = e.span().map(|s| cx.locator.line_of_offset(s.start));
        Error::Scene { path: path.to_path_buf(), line, key: String::new(), message: e.message().trim().to_string() }
    })?;
    if let Some((key, _)) = doc.iter().find(|(k, _)| !["base", "combine", "vary"].contains(k)) {
        return Err(cx.error(key, format!("unknown key `{key}`, expected `base`, `combine` or `vary`")));
    }

    // The base scene.
    let (base_text, scene_path) = match doc.get("base") {
        None => (DEFAULT_SCENE_TOML.to_string(), PathBuf::from(super::DEFAULT_SCENE_PATH)),
        Some(item) => {
            let written = item.as_str().ok_or_else(|| cx.error("base", "must be the path of a scene file"))?;
            let base = cx.resolve(written);
            let text = crate::scene_file::read_text(&base)
                .map_err(|e| cx.error("base", format!("cannot read the scene file: {e}")))?;
            (text, base)
        }
    };
    SceneFile::parse(&base_text, &scene_path)?;
    let base: DocumentMut = base_text.parse().map_err(|e| cx.error("base", format!("does not parse: {e}")))?;

    let combine = match doc.get("combine").map(|c| c.as_str()) {
        None | Some(Some("product")) => Combine::Product,
        Some(Some("zip")) => Combine::Zip,
        Some(_) => return Err(cx.error("combine", "must be \"product\" or \"zip\"")),
    };

    // The keys and their values.
    let vary = doc.get("vary").and_then(Item::as_table_like).ok_or_else(|| {
        cx.file_error("has no [vary] table: name the keys to vary, e.g. \"surface[0].generator.pitch_mm\" = [12, 14]")
    })?;
    let mut swept = Vec::new();
    for (key, item) in vary.iter() {
        let study_key = crate::scene_file::locate::join("vary", key);
        let steps =
            key_path::parse(key).map_err(|m| cx.error(&study_key, format!("is not a key path of a scene: {m}")))?;
        let values: Vec<Value> = if let Some(array) = item.as_array() {
            array.iter().map(bare).collect()
        } else if let Some(table) = item.as_table_like() {
            if !table.iter().any(|(k, _)| ["start", "stop", "step", "range"].contains(&k)) {
                let (inner, _) = table.iter().next().unwrap_or(("…", item));
                return Err(cx.error(
                    &study_key,
                    format!(
                        "is a table, not a list or a range: write a key path in quotes, \"{key}.{inner}\" = [...], \
                         or a range {{ start, stop, step }}"
                    ),
                ));
            }
            range_values(table, &study_key, &cx)?
        } else {
            return Err(cx.error(&study_key, "must be a list of values or a range { start, stop, step }"));
        };
        if values.is_empty() {
            return Err(cx.error(&study_key, "has no values"));
        }
        // Numbers compare as numbers: 24 and 24.0 are one value.
        let same = |a: &Value, b: &Value| match (number_of(a), number_of(b)) {
            (Some(x), Some(y)) => x == y,
            _ => shown(a) == shown(b),
        };
        if let Some((i, twice)) = values.iter().enumerate().find(|(i, v)| values[..*i].iter().any(|w| same(v, w))) {
            let first = values[..i].iter().find(|w| same(twice, w)).map(shown).unwrap_or_default();
            return Err(cx.error(&study_key, format!("has the value {first} twice (again as {})", shown(twice))));
        }
        // The key can be set in the base scene.
        let mut probe = base.clone();
        key_path::set(&mut probe, &steps, values[0].clone()).map_err(|m| cx.error(&study_key, m))?;
        swept.push(Swept { key: key.to_string(), study_key, steps, values });
    }
    if swept.is_empty() {
        return Err(cx.error("vary", "names no key to vary"));
    }

    // The variants: each one's index into every key's values.
    let choices: Vec<Vec<usize>> = match combine {
        Combine::Zip => {
            let n = swept[0].values.len();
            if let Some(s) = swept.iter().find(|s| s.values.len() != n) {
                return Err(cx.error(
                    &s.study_key,
                    format!(
                        "has {} values, but {} has {n}: zipped keys need as many values each",
                        s.values.len(),
                        swept[0].key
                    ),
                ));
            }
            (0..n).map(|i| vec![i; swept.len()]).collect()
        }
        Combine::Product => {
            let total =
                swept.iter().try_fold(1usize, |n, s| n.checked_mul(s.values.len()).filter(|&n| n <= MAX_VARIANTS));
            if total.is_none() {
                return Err(cx.file_error(format!("the keys' values combine into more than {MAX_VARIANTS} variants")));
            }
            let mut all = vec![Vec::new()];
            for s in &swept {
                all = all
                    .into_iter()
                    .flat_map(|c: Vec<usize>| (0..s.values.len()).map(move |i| [c.clone(), vec![i]].concat()))
                    .collect();
            }
            all
        }
    };

    let mut jobs = Vec::with_capacity(choices.len());
    for (index, choice) in choices.iter().enumerate() {
        let mut doc = base.clone();
        for (s, &i) in swept.iter().zip(choice) {
            key_path::set(&mut doc, &s.steps, s.values[i].clone()).map_err(|m| cx.error(&s.study_key, m))?;
        }
        let scene_text = doc.to_string();
        let values: Vec<String> = swept.iter().zip(choice).map(|(s, &i)| shown(&s.values[i])).collect();
        if let Err(e) = SceneFile::parse(&scene_text, &scene_path) {
            return Err(variant_error(&e, &swept, &values, &cx));
        }
        jobs.push(Job::new(index, values, scene_text, scene_path.clone()));
    }
    Ok(Plan { keys: swept.into_iter().map(|s| s.key).collect(), combine, jobs })
}

/// The error for a variant whose scene the scene file's checks refuse, at the swept key it is
/// about.
fn variant_error(error: &Error, swept: &[Swept], values: &[String], cx: &Context) -> Error {
    let (key, message) = match error {
        Error::Scene { key, message, .. } => (key.as_str(), message.as_str()),
        _ => ("", ""),
    };
    let about = swept
        .iter()
        .find(|s| key == s.key || key.starts_with(&format!("{}.", s.key)) || s.key.starts_with(&format!("{key}.")));
    match about {
        Some(s) if s.key == key => cx.error(&s.study_key, message),
        Some(s) => cx.error(&s.study_key, format!("{key}: {message}")),
        None => {
            let given: Vec<String> = swept.iter().zip(values).map(|(s, v)| format!("{} = {v}", s.key)).collect();
            cx.file_error(format!("the variant with {} is not a valid scene: {error}", given.join(", ")))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A lamp scene quick to check (its values only matter to the runs in `local`'s tests).
    const BASE: &str = "[[surface]]\nname = \"lamp\"\ngenerator = { kind = \"spiral\", preset = \"23W\" }\n\
                        emit = { flux_lm = 1500 }\n\n[[receiver]]\nname = \"floor\"\nkind = \"grid\"\n\
                        centre_m = [0, 0, -1]\nsize_m = [2, 2]\n";

    fn plan(study: &str) -> Result<Plan> {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("scene.toml"), BASE).unwrap();
        let path = dir.path().join("study.toml");
        std::fs::write(&path, study).unwrap();
        read(&path)
    }

    /// The line and the message of a study's error.
    fn error(study: &str) -> (Option<usize>, String, String) {
        match plan(study).unwrap_err() {
            Error::Scene { path, line, key, message } => {
                assert!(path.ends_with("study.toml"), "{}", path.display());
                (line, key, message)
            }
            other => panic!("not a study error: {other}"),
        }
    }

    #[test]
    fn products_ranges_and_zips_expand_in_the_files_order() {
        let p = plan(
            "base = \"scene.toml\"\n[vary]\n\"surface[0].generator.pitch_mm\" = [24, 28]\n\
             \"surface[0].generator.tube_diameter_mm\" = { start = 9, stop = 11, step = 1 }\n",
        )
        .unwrap();
        assert_eq!(p.keys, ["surface[0].generator.pitch_mm", "surface[0].generator.tube_diameter_mm"]);
        let values: Vec<Vec<&str>> = p.jobs.iter().map(|j| j.values.iter().map(String::as_str).collect()).collect();
        assert_eq!(values, [["24", "9"], ["24", "10"], ["24", "11"], ["28", "9"], ["28", "10"], ["28", "11"]]);
        // Each variant's scene has its values, and a name of its own.
        assert!(p.jobs[4].scene_text.contains("pitch_mm = 28"), "{}", p.jobs[4].scene_text);
        assert!(p.jobs[4].scene_text.contains("tube_diameter_mm = 10"));
        let mut ids: Vec<&str> = p.jobs.iter().map(|j| j.id.as_str()).collect();
        ids.dedup();
        assert_eq!(ids.len(), 6);
        assert!(p.jobs.iter().all(|j| j.id.len() == 16 && j.scene_path.ends_with("scene.toml")));

        // Float ranges read as written; `range = {...}` says the same; zip pairs values.
        let p = plan(
            "combine = \"zip\"\n[vary]\n\"analysis.tolerance\" = { range = { start = 0.1, stop = 0.3, step = 0.1 } }\n\
             \"analysis.c_step_deg\" = [5, 10, 15]\n",
        )
        .unwrap();
        let values: Vec<Vec<&str>> = p.jobs.iter().map(|j| j.values.iter().map(String::as_str).collect()).collect();
        assert_eq!(values, [["0.1", "5"], ["0.2", "10"], ["0.3", "15"]]);
        // Without a base, the default scene.
        assert_eq!(p.jobs[0].scene_path, PathBuf::from(crate::sweep::DEFAULT_SCENE_PATH));
        assert!(p.jobs[0].scene_text.contains("preset = \"23W\""));
        // The same study gives the same names.
        let again = plan(
            "combine = \"zip\"\n[vary]\n\"analysis.tolerance\" = { start = 0.1, stop = 0.3, step = 0.1 }\n\
             \"analysis.c_step_deg\" = [5, 10, 15]\n",
        )
        .unwrap();
        assert_eq!(again.jobs, p.jobs);
    }

    #[test]
    fn bad_studies_are_refused_at_their_line_before_anything_runs() {
        let base = "base = \"scene.toml\"\n[vary]\n";
        let cases = [
            // An unknown key of a generator, and one of another kind of lamp.
            ("\"surface[0].generator.pich_mm\" = [24]\n", 3, "unknown field `pich_mm`"),
            ("\"surface[0].generator.limbs\" = [2, 3]\n", 3, "does not apply to a spiral generator (only to u-tube)"),
            // An unknown key of a table the scene checks with serde.
            ("\"receiver[0].sise_m\" = [[1, 1]]\n", 3, "unknown field `sise_m`"),
            ("\"x\" = 1\n\"analysis.c_step_deg\" = { start = 10, stop = 5, step = 5 }\n", 3, "must be a list"),
            ("\"analysis.c_step_deg\" = { start = 10, stop = 5, step = 5 }\n", 3, "is empty"),
            ("\"analysis.c_step_deg\" = { start = 10, stop = 20, step = 0 }\n", 3, "must not be 0"),
            ("\"analysis.c_step_deg\" = { start = 10, stop = 20 }\n", 3, "is missing"),
            ("\"analysis.c_step_deg\" = { start = 10, stop = 20, step = 5, by = 1 }\n", 3, "unknown key `by`"),
            ("\"analysis.c_step_deg\" = []\n", 3, "has no values"),
            ("\"surface[2].name\" = [\"a\"]\n", 3, "index 2 is past the end: the base scene has 1 surface"),
            ("\"surface[0].generator..pitch_mm\" = [1]\n", 3, "is not a key path"),
            // A value of the wrong type, a misspelt name, a table replaced, a duplicate value.
            ("\"surface[0].generator.pitch_mm\" = [24, \"wide\"]\n", 3, "invalid type"),
            ("\"surface[0].generator.kind\" = [\"spirall\"]\n", 3, "unknown variant"),
            ("\"surface[0].generator\" = [1]\n", 3, "is a table in the base scene"),
            ("\"surface[0].generator.pitch_mm\" = [24, 26, 24]\n", 3, "has the value 24 twice"),
            ("\"surface[0].generator.pitch_mm\" = [24, 24.0]\n", 3, "has the value 24 twice (again as 24.0)"),
            // An unquoted key path is a table of TOML.
            ("analysis.tolerance = [0.01]\n", 3, "write a key path in quotes, \"analysis.tolerance\""),
        ];
        for (vary, line, wanted) in cases {
            let (got_line, _, message) = error(&format!("{base}{vary}"));
            assert!(message.contains(wanted), "{vary}: {message}");
            assert_eq!(got_line, Some(line), "{vary}: {message}");
        }
        // A misspelt lamp option is told the options of its own kind of lamp.
        let (_, _, message) = error(&format!("{base}\"surface[0].generator.pich_mm\" = [24]\n"));
        assert!(message.contains("`pitch_mm`") && message.contains("(the keys of a spiral generator)"), "{message}");
        assert!(!message.contains("width_m") && !message.contains("limbs"), "{message}");
        let (line, key, message) =
            error("combine = \"zip\"\n[vary]\n\"analysis.c_step_deg\" = [5, 10]\n\"analysis.gamma_step_deg\" = [5]\n");
        assert_eq!((line, key.as_str()), (Some(4), "vary.\"analysis.gamma_step_deg\""));
        assert!(message.contains("has 1 values, but analysis.c_step_deg has 2"), "{message}");
        let (line, _, message) = error("bsae = \"scene.toml\"\n[vary]\n\"analysis.c_step_deg\" = [5]\n");
        assert_eq!(line, Some(1));
        assert!(message.contains("unknown key `bsae`"), "{message}");
        let (_, _, message) = error("base = \"scene.toml\"\n");
        assert!(message.contains("has no [vary] table"), "{message}");
        let (line, _, message) = error("combine = \"all\"\n[vary]\n\"analysis.c_step_deg\" = [5]\n");
        assert_eq!(line, Some(1));
        assert!(message.contains("\"product\" or \"zip\""), "{message}");
        // Ranges that cross zero give zero, not a rounding error.
        let p = plan(
            "[vary]\n\"settings.seed\" = [1]\n\"surface[0].transform.translate_m[0]\" = \
                      { start = -0.3, stop = 0.3, step = 0.1 }\n",
        )
        .unwrap();
        let x: Vec<&str> = p.jobs.iter().map(|j| j.values[1].as_str()).collect();
        assert_eq!(x, ["-0.3", "-0.2", "-0.1", "0.0", "0.1", "0.2", "0.3"]);
        // A base given by a relative path is read from the study's folder, and its variants carry
        // its path from the root (for workers in other folders).
        let p = plan("base = \"./scene.toml\"\n[vary]\n\"analysis.c_step_deg\" = [5]\n").unwrap();
        assert!(p.jobs[0].scene_path.is_absolute(), "{}", p.jobs[0].scene_path.display());
        // A value the scene's checks refuse is the study's error; one that only the lamp model
        // refuses (turns that would touch) is the variant's, which records it.
        let (line, _, message) = error("base = \"scene.toml\"\n[vary]\n\"surface[0].generator.pitch_mm\" = [24, -3]\n");
        assert_eq!(line, Some(3));
        assert!(message.contains("must be positive, got -3"), "{message}");
        let p = plan("base = \"scene.toml\"\n[vary]\n\"surface[0].generator.pitch_mm\" = [8, 24]\n").unwrap();
        assert_eq!(p.jobs.len(), 2);
        // A base that is not there is named at its line.
        let (line, _, message) = error("base = \"nope.toml\"\n[vary]\n\"analysis.c_step_deg\" = [5]\n");
        assert_eq!(line, Some(1));
        assert!(message.contains("cannot read the scene file") && message.contains("nope.toml"), "{message}");
    }

    #[test]
    fn the_studies_of_the_documentation_and_the_benchmark_expand() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        for (file, variants) in [
            ("docs/design-study/spiral.toml", 16),
            ("docs/design-study/u-tube.toml", 12),
            ("benches/sweep/study.toml", 48),
        ] {
            let plan = read(&root.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
            assert_eq!(plan.jobs.len(), variants, "{file}");
        }
    }
}
