//! Matching the error each broken file of the corpus gives against the one it must give: the
//! file's path, then the expected text, in which a `…` stands for any text.

use std::path::Path;

/// For each `(name, expected)` of `cases` under `corpus`, the mismatch between `error_of(path)` and
/// the path followed by `expected`, as lines for the test's message; empty when every file fits.
pub fn mismatches(corpus: &Path, cases: &[(&str, &str)], error_of: impl Fn(&Path) -> String) -> Vec<String> {
    let mut wrong = Vec::new();
    for &(name, expected) in cases {
        let path = corpus.join(name);
        let message = error_of(&path);
        let want = format!("{}{expected}", path.display());
        let fits = match want.split_once('…') {
            Some((start, end)) => message.starts_with(start) && message[start.len()..].ends_with(end),
            None => message == want,
        };
        if !fits {
            wrong.push(format!("{name}:\n   got  {message}\n   want {want}"));
        }
    }
    wrong
}
