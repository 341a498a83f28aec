//! Key paths into a scene file, as its error messages spell them (`surface[0].generator.pitch_mm`,
//! `receiver[1].size_m[0]`, `analysis.tolerance`), and setting the value at one in a TOML document
//! that keeps the rest of its text as written.

use toml_edit::{DocumentMut, Item, Table, Value};

/// One step of a key path.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Step {
    Key(String),
    Index(usize),
}

/// Parses `path`: keys joined by `.`, each bare (`a-z`, `A-Z`, `0-9`, `_`, `-`) or in double
/// quotes, each followed by any number of `[index]`.
pub(crate) fn parse(path: &str) -> Result<Vec<Step>, String> {
    let mut steps = Vec::new();
    let mut rest = path;
    loop {
        // A key.
        let (key, after) = if let Some(quoted) = rest.strip_prefix('"') {
            let end = quoted.find('"').ok_or("a quoted key has no closing quote")?;
            (quoted[..end].to_string(), &quoted[end + 1..])
        } else {
            let end = rest.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '-')).unwrap_or(rest.len());
            if end == 0 {
                return Err(format!("expected a key at `{rest}`"));
            }
            (rest[..end].to_string(), &rest[end..])
        };
        steps.push(Step::Key(key));
        rest = after;
        // Its indices.
        while let Some(inner) = rest.strip_prefix('[') {
            let end = inner.find(']').ok_or("an index has no closing `]`")?;
            let index =
                inner[..end].parse().map_err(|_| format!("`[{}]` is not an index (0, 1, 2, ...)", &inner[..end]))?;
            steps.push(Step::Index(index));
            rest = &inner[end + 1..];
        }
        match rest.strip_prefix('.') {
            Some(after) => rest = after,
            None if rest.is_empty() => return Ok(steps),
            None => return Err(format!("expected `.` or `[` at `{rest}`")),
        }
    }
}

/// What a step lands on while walking the document.
enum Node<'a> {
    Item(&'a mut Item),
    Table(&'a mut Table),
    Value(&'a mut Value),
}

/// Sets the value at `steps` in `doc` to `value`, creating the tables on the way that the file
/// leaves out. An index must name an element that is there.
pub(crate) fn set(doc: &mut DocumentMut, steps: &[Step], value: Value) -> Result<(), String> {
    set_in(Node::Table(doc.as_table_mut()), steps, value, "")
}

fn describe(path: &str) -> &str {
    if path.is_empty() {
        "the document"
    } else {
        path
    }
}

fn set_in(node: Node<'_>, steps: &[Step], value: Value, path: &str) -> Result<(), String> {
    let Some((step, rest)) = steps.split_first() else {
        // The value replaces what is there, keeping its spacing and comment.
        let replace = |old: &mut Value, mut value: Value| {
            *value.decor_mut() = old.decor().clone();
            *old = value;
        };
        return match node {
            Node::Table(_) | Node::Value(Value::InlineTable(_)) => Err(table_not_value(path)),
            Node::Item(item) if item.is_table_like() || item.is_array_of_tables() => Err(table_not_value(path)),
            Node::Item(Item::Value(old)) | Node::Value(old) => {
                replace(old, value);
                Ok(())
            }
            Node::Item(item) => {
                *item = Item::Value(value);
                Ok(())
            }
        };
    };
    match step {
        Step::Key(key) => {
            let here = if path.is_empty() { key.clone() } else { format!("{path}.{key}") };
            match node {
                Node::Table(table) => {
                    if !table.contains_key(key) && matches!(rest.first(), Some(Step::Index(_))) {
                        return Err(format!("the base scene has no {here} (is it misspelt?)"));
                    }
                    if !table.contains_key(key) {
                        // A placeholder the next step replaces.
                        let new = if rest.is_empty() { Item::Value(Value::from(0)) } else { Item::Table(Table::new()) };
                        table.insert(key, new);
                    }
                    set_in(Node::Item(table.get_mut(key).expect("inserted")), rest, value, &here)
                }
                Node::Item(Item::ArrayOfTables(_)) => {
                    Err(format!("{path} is a list of tables: name one of them, as {path}[0].{key}"))
                }
                Node::Item(item) => {
                    if let Some(table) = item.as_table_mut() {
                        return set_in(Node::Table(table), steps, value, path);
                    }
                    match item.as_value_mut() {
                        Some(v) => set_in(Node::Value(v), steps, value, path),
                        None => Err(format!("{} is not a table", describe(path))),
                    }
                }
                Node::Value(Value::InlineTable(table)) => {
                    if !table.contains_key(key) {
                        let empty =
                            if rest.is_empty() { Value::from(0) } else { Value::InlineTable(Default::default()) };
                        table.insert(key, empty);
                        // Spaced as `{ a = 1, b = 2 }`, the new key included.
                        table.fmt();
                    }
                    set_in(Node::Value(table.get_mut(key).expect("inserted")), rest, value, &here)
                }
                Node::Value(_) => Err(format!("{} is not a table", describe(path))),
            }
        }
        Step::Index(i) => {
            let here = format!("{path}[{i}]");
            match node {
                Node::Item(Item::ArrayOfTables(array)) => {
                    let n = array.len();
                    let table = array.get_mut(*i).ok_or_else(|| past_end(path, *i, n))?;
                    set_in(Node::Table(table), rest, value, &here)
                }
                Node::Item(Item::Value(v)) | Node::Value(v) => match v {
                    Value::Array(array) => {
                        let n = array.len();
                        let element = array.get_mut(*i).ok_or_else(|| past_end(path, *i, n))?;
                        set_in(Node::Value(element), rest, value, &here)
                    }
                    _ => Err(format!("{path} is not a list")),
                },
                _ => Err(format!("{path} is not a list")),
            }
        }
    }
}

fn table_not_value(path: &str) -> String {
    format!("{path} is a table in the base scene, not a value: vary the keys inside it")
}

fn past_end(path: &str, i: usize, n: usize) -> String {
    format!("index {i} is past the end: the base scene has {n} {path}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn edited(text: &str, path: &str, value: Value) -> Result<String, String> {
        let mut doc: DocumentMut = text.parse().unwrap();
        set(&mut doc, &parse(path)?, value)?;
        Ok(doc.to_string())
    }

    #[test]
    fn key_paths_parse_as_messages_spell_them() {
        use Step::*;
        let k = |s: &str| Key(s.to_string());
        assert_eq!(
            parse("surface[0].generator.pitch_mm").unwrap(),
            vec![k("surface"), Index(0), k("generator"), k("pitch_mm")]
        );
        assert_eq!(parse("receiver[1].size_m[0]").unwrap(), vec![k("receiver"), Index(1), k("size_m"), Index(0)]);
        assert_eq!(parse("\"odd key\".x").unwrap(), vec![k("odd key"), k("x")]);
        for bad in ["", "a..b", "a[x]", "a[1", "a.", "a b", "\"a"] {
            assert!(parse(bad).is_err(), "{bad:?} parsed");
        }
    }

    #[test]
    fn values_are_set_keeping_the_rest_of_the_text() {
        let text =
            "# a lamp\n[[surface]]\nname = \"lamp\"  # its name\ngenerator = { kind = \"spiral\", pitch_mm = 12 }\n\
                    transform = { translate_m = [0, 0, 1] }\n";
        let out = edited(text, "surface[0].generator.pitch_mm", Value::from(16)).unwrap();
        assert_eq!(out, text.replace("pitch_mm = 12", "pitch_mm = 16"));
        // A key the file leaves out is added where it belongs.
        let out = edited(text, "surface[0].generator.turns", Value::from(3.5)).unwrap();
        assert!(out.contains("generator = { kind = \"spiral\", pitch_mm = 12, turns = 3.5 }"), "{out}");
        let out = edited(text, "surface[0].transform.translate_m[2]", Value::from(2.5)).unwrap();
        assert!(out.contains("translate_m = [0, 0, 2.5]"), "{out}");
        let out = edited(text, "surface[0].name", Value::from("bulb")).unwrap();
        assert!(out.contains("name = \"bulb\"  # its name"), "{out}");
        // A table the file leaves out is made.
        let out = edited(text, "analysis.tolerance", Value::from(0.01)).unwrap();
        let parsed: toml::Table = toml::from_str(&out).unwrap();
        assert_eq!(parsed["analysis"]["tolerance"].as_float(), Some(0.01));
        // What cannot be set says why.
        let err = edited(text, "surface[1].name", Value::from("x")).unwrap_err();
        assert_eq!(err, "index 1 is past the end: the base scene has 1 surface");
        let err = edited(text, "surface[0].name.first", Value::from("x")).unwrap_err();
        assert_eq!(err, "surface[0].name is not a table");
        let err = edited(text, "surface[0].generator[0]", Value::from(1)).unwrap_err();
        assert_eq!(err, "surface[0].generator is not a list");
        let err = edited(text, "surface[0]", Value::from(1)).unwrap_err();
        assert_eq!(err, "surface[0] is a table in the base scene, not a value: vary the keys inside it");
        let err = edited(text, "surface[0].generator", Value::from(1)).unwrap_err();
        assert!(err.starts_with("surface[0].generator is a table in the base scene"), "{err}");
        let err = edited(text, "receiver[0].name", Value::from("x")).unwrap_err();
        assert_eq!(err, "the base scene has no receiver (is it misspelt?)");
        let err = edited(text, "surface.name", Value::from("x")).unwrap_err();
        assert_eq!(err, "surface is a list of tables: name one of them, as surface[0].name");
    }
}
