//! Where things sit in a scene file: the key path (`surface[1].emit.flux_lm`) at a byte offset, and
//! the line of a key path, from the spans the TOML parser records for every key and value.

use std::ops::Range;
use std::path::{Path, PathBuf};

use toml::de::{DeTable, DeValue};
use toml::Spanned;

use lampyr::lamp::LampOptions;
use lampyr::Error;

/// One key or array element of the document.
#[derive(Debug)]
struct Entry {
    /// Key path: `surface[1].emit.flux_lm`, `receiver[0].size_m[1]`.
    path: String,
    /// Byte range of the key (`None` for array elements).
    key: Option<Range<usize>>,
    /// Byte range of the value (for a table opened by a header, the header).
    value: Range<usize>,
}

/// The key paths of a document with their spans, and its line starts.
#[derive(Debug, Default)]
pub(crate) struct Locator {
    entries: Vec<Entry>,
    /// Byte offset of the start of each line.
    line_starts: Vec<usize>,
}

impl Locator {
    /// Indexes `text`; a document that does not parse gives only line numbers.
    pub fn new(text: &str) -> Locator {
        let line_starts =
            std::iter::once(0).chain(text.char_indices().filter(|(_, c)| *c == '\n').map(|(i, _)| i + 1)).collect();
        let mut locator = Locator { entries: Vec::new(), line_starts };
        if let Ok(root) = DeTable::parse(text) {
            locator.add_table(root.get_ref(), "");
        }
        locator
    }

    fn add_table(&mut self, table: &DeTable<'_>, prefix: &str) {
        for (key, value) in table.iter() {
            let path = join(prefix, key.get_ref());
            self.entries.push(Entry { path: path.clone(), key: Some(key.span()), value: value.span() });
            self.add_value(value, &path);
        }
    }

    fn add_value(&mut self, value: &Spanned<DeValue<'_>>, path: &str) {
        match value.get_ref() {
            DeValue::Table(table) => self.add_table(table, path),
            DeValue::Array(array) => {
                for (i, element) in array.iter().enumerate() {
                    let path = format!("{path}[{i}]");
                    self.entries.push(Entry { path: path.clone(), key: None, value: element.span() });
                    self.add_value(element, &path);
                }
            }
            _ => {}
        }
    }

    /// The 1-based line holding byte `offset`.
    pub fn line_of_offset(&self, offset: usize) -> usize {
        self.line_starts.partition_point(|&start| start <= offset).max(1)
    }

    /// The 1-based line of `path` (of its key where it has one), or of its nearest ancestor that the
    /// file spells out; `None` when not even the top-level key is in the file.
    pub fn line(&self, path: &str) -> Option<usize> {
        let mut path = path;
        loop {
            if let Some(entry) = self.entries.iter().find(|e| e.path == path) {
                let span = entry.key.as_ref().unwrap_or(&entry.value);
                return Some(self.line_of_offset(span.start));
            }
            path = parent(path)?;
        }
    }

    /// The keys directly under table `path`, with the byte range of each one's value.
    pub fn children(&self, path: &str) -> Vec<(&str, Range<usize>)> {
        let prefix = format!("{path}.");
        self.entries
            .iter()
            .filter(|e| e.path.strip_prefix(&prefix).is_some_and(|rest| !rest.contains(['.', '['])))
            .map(|e| (e.path.as_str(), e.value.clone()))
            .collect()
    }

    /// The key path of the innermost key or value that holds byte `offset` (empty if none does).
    pub fn path_at(&self, offset: usize) -> String {
        let holds = |span: &Range<usize>| span.contains(&offset) || (span.is_empty() && span.start == offset);
        self.entries
            .iter()
            .flat_map(|e| e.key.iter().chain(std::iter::once(&e.value)).filter(|s| holds(s)).map(move |s| (s.len(), e)))
            .min_by(|(a, x), (b, y)| a.cmp(b).then(y.path.len().cmp(&x.path.len())))
            .map(|(_, e)| e.path.clone())
            .unwrap_or_default()
    }
}

/// `prefix.key`, quoting a key that is not a bare TOML key.
pub(crate) fn join(prefix: &str, key: &str) -> String {
    let bare = !key.is_empty() && key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    let key = if bare { key.to_string() } else { format!("{key:?}") };
    if prefix.is_empty() {
        key
    } else {
        format!("{prefix}.{key}")
    }
}

/// The path one level up: `a.b[2]` → `a.b`, `a.b` → `a`, `a` → `None`.
fn parent(path: &str) -> Option<&str> {
    let cut = path.rfind(['.', '['])?;
    Some(&path[..cut])
}

/// What errors of one scene file need: its name for messages, its folder for relative paths, and
/// where its keys sit.
#[derive(Debug)]
pub(crate) struct Context {
    /// The scene file as named in messages.
    pub path: PathBuf,
    /// The folder relative paths inside the scene are taken from.
    pub dir: PathBuf,
    pub locator: Locator,
}

impl Context {
    pub fn new(text: &str, path: &Path) -> Context {
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        Context { path: path.to_path_buf(), dir, locator: Locator::new(text) }
    }

    /// An error at key path `key` (its line looked up), saying `message`.
    pub fn error(&self, key: &str, message: impl Into<String>) -> Error {
        Error::Scene { path: self.path.clone(), line: self.locator.line(key), key: key.into(), message: message.into() }
    }

    /// An error about the whole file.
    pub fn file_error(&self, message: impl Into<String>) -> Error {
        Error::Scene { path: self.path.clone(), line: None, key: String::new(), message: message.into() }
    }

    /// The parser's error in `text`, at its span's line and the key path there. The parser reads a
    /// generator's lamp options as one flattened table, so a wrong type there points at the whole
    /// generator: each lamp option of that generator is then read again alone, and the first that
    /// fails names its own key and line.
    pub fn toml_error(&self, text: &str, error: &toml::de::Error) -> Error {
        let Some(span) = error.span() else {
            return Error::Scene {
                path: self.path.clone(),
                line: None,
                key: String::new(),
                message: error.message().trim().to_string(),
            };
        };
        let key = self.locator.path_at(span.start);
        if key.ends_with(".generator") {
            for (option, value) in self.locator.children(&key) {
                let name = option.rsplit('.').next().unwrap_or_default();
                if !LampOptions::keys().contains(&name) {
                    continue;
                }
                let Some(written) = text.get(value.clone()) else { continue };
                if let Err(e) = toml::from_str::<LampOptions>(&format!("{name} = {written}")) {
                    return Error::Scene {
                        path: self.path.clone(),
                        line: Some(self.locator.line_of_offset(value.start)),
                        key: option.to_string(),
                        message: e.message().trim().to_string(),
                    };
                }
            }
        }
        Error::Scene {
            path: self.path.clone(),
            line: Some(self.locator.line_of_offset(span.start)),
            key,
            message: error.message().trim().to_string(),
        }
    }

    /// A path written in the scene: relative ones are taken from the scene file's folder.
    pub fn resolve(&self, written: &str) -> PathBuf {
        let path = Path::new(written);
        if path.is_absolute() {
            path.to_path_buf()
        } else {
            self.dir.join(path)
        }
    }

    /// The line of `key` for messages that point at a second place: " (line 12)", or empty.
    pub fn line_note(&self, key: &str) -> String {
        self.locator.line(key).map(|l| format!(" (line {l})")).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "[settings]\nseed = 3\n\n[[surface]]\nname = \"a\"\nemit = { flux_lm = 1500 }\n\
                        transform.rotate_deg = [0, 1, 2]\n\n[[surface]]\nname = \"b\"\n[surface.emit]\nflux_lm = -3\n\
                        [[surface.part]]\nobject = \"x\"\n";

    #[test]
    fn lines_are_found_by_key_path() {
        let l = Locator::new(TEXT);
        assert_eq!(l.line("settings.seed"), Some(2));
        assert_eq!(l.line("surface[0]"), Some(4));
        assert_eq!(l.line("surface[0].emit.flux_lm"), Some(6));
        assert_eq!(l.line("surface[0].transform.rotate_deg[2]"), Some(7));
        assert_eq!(l.line("surface[1].emit"), Some(11));
        assert_eq!(l.line("surface[1].emit.flux_lm"), Some(12));
        assert_eq!(l.line("surface[1].part[0].object"), Some(14));
        // Keys the file leaves out fall back to their nearest ancestor.
        assert_eq!(l.line("surface[1].part[0].reflectance"), Some(13));
        assert_eq!(l.line("surface[1].transform.scale"), Some(9));
        assert_eq!(l.line("receiver[0]"), None);
    }

    #[test]
    fn key_paths_are_found_by_offset() {
        let l = Locator::new(TEXT);
        let at = |needle: &str| l.path_at(TEXT.find(needle).unwrap());
        assert_eq!(at("-3"), "surface[1].emit.flux_lm");
        assert_eq!(at("1500"), "surface[0].emit.flux_lm");
        assert_eq!(at("{ flux_lm"), "surface[0].emit");
        assert_eq!(at("2]"), "surface[0].transform.rotate_deg[2]");
        assert_eq!(at("seed"), "settings.seed");
        assert_eq!(at("[[surface]]"), "surface[0]");
        assert_eq!(at("[[surface.part]]"), "surface[1].part[0]");
        assert_eq!(l.line_of_offset(0), 1);
        assert_eq!(l.line_of_offset(TEXT.find("seed").unwrap()), 2);
    }

    #[test]
    fn odd_keys_are_quoted_and_parents_cut() {
        assert_eq!(join("a", "b c"), "a.\"b c\"");
        assert_eq!(join("", "flux_lm"), "flux_lm");
        assert_eq!(parent("a.b[2]"), Some("a.b"));
        assert_eq!(parent("a.b"), Some("a"));
        assert_eq!(parent("a"), None);
    }
}
