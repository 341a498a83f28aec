//! The page's numbers: each one read from `report.json` by its JSON pointer and written with the
//! pointer and the exact value beside it (`data-key`, `data-value`), so that a reader's script, a
//! test or a person checking the page can find where every figure comes from.

use serde_json::Value;

/// `text` with HTML's special characters escaped (for text and attribute values).
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// `value` with `decimals` decimals, a minus as '-', never "-0".
pub fn fixed(value: f64, decimals: usize) -> String {
    let text = format!("{:.*}", decimals, value);
    if text.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        text.trim_start_matches('-').to_string()
    } else {
        text
    }
}

/// How a figure is shown.
#[derive(Clone, Copy, Debug)]
pub struct Shown<'a> {
    /// Decimals written.
    pub decimals: usize,
    /// Multiplies the value for showing (100 for a fraction shown in %); the `data-scale` attribute
    /// says so where it is not 1.
    pub scale: f64,
    /// The unit written after the number (and a space), or "" for none.
    pub unit: &'a str,
}

impl<'a> Shown<'a> {
    pub fn new(decimals: usize, unit: &'a str) -> Shown<'a> {
        Shown { decimals, scale: 1.0, unit }
    }
    /// A fraction shown in % with `decimals` decimals.
    pub fn percent(decimals: usize) -> Shown<'static> {
        Shown { decimals, scale: 100.0, unit: "%" }
    }
}

/// The number at `pointer` in `report`, as an element `tag` (`td`, `span`) holding it shown as
/// `shown`, with its pointer and exact value; a missing or null value shows as "–" with
/// `data-value="null"`.
pub fn figure(report: &Value, pointer: &str, shown: Shown, tag: &str) -> String {
    let value = report.pointer(pointer).and_then(Value::as_f64);
    let class = if tag == "td" { " class=\"num\"" } else { " class=\"figure\"" };
    let scale = if shown.scale != 1.0 { format!(" data-scale=\"{}\"", shown.scale) } else { String::new() };
    match value {
        Some(v) => {
            // The value exactly as report.json writes it.
            let exact = report.pointer(pointer).map_or(String::new(), Value::to_string);
            let unit = if shown.unit.is_empty() { String::new() } else { format!("\u{a0}{}", escape(shown.unit)) };
            format!(
                "<{tag}{class} data-key=\"{}\" data-value=\"{}\"{scale}>{}{unit}</{tag}>",
                escape(pointer),
                escape(&exact),
                fixed(v * shown.scale, shown.decimals)
            )
        }
        None => format!("<{tag}{class} data-key=\"{}\" data-value=\"null\"{scale}>–</{tag}>", escape(pointer)),
    }
}

/// [`figure`] in a table cell.
pub fn cell(report: &Value, pointer: &str, shown: Shown) -> String {
    figure(report, pointer, shown, "td")
}

/// A row of a two-column table of figures: the name, then the figure.
pub fn row(name: &str, report: &Value, pointer: &str, shown: Shown) -> String {
    format!("<tr><th scope=\"row\">{name}</th>{}</tr>\n", cell(report, pointer, shown))
}

/// A table cell holding text that is not a figure of the report.
pub fn text_cell(text: &str) -> String {
    format!("<td>{}</td>", escape(text))
}

/// The string at `pointer`, or "".
pub fn text<'a>(report: &'a Value, pointer: &str) -> &'a str {
    report.pointer(pointer).and_then(Value::as_str).unwrap_or("")
}

/// Whether `pointer` holds something other than null.
pub fn has(report: &Value, pointer: &str) -> bool {
    report.pointer(pointer).is_some_and(|v| !v.is_null())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn figures_carry_their_pointer_and_exact_value() {
        let r = json!({ "a": { "b": 33.41281386276829, "f": 0.5435 }, "n": null });
        let c = cell(&r, "/a/b", Shown::new(1, "lx"));
        assert_eq!(c, "<td class=\"num\" data-key=\"/a/b\" data-value=\"33.41281386276829\">33.4\u{a0}lx</td>");
        let p = figure(&r, "/a/f", Shown::percent(2), "span");
        assert!(p.contains("data-scale=\"100\"") && p.contains(">54.35\u{a0}%</span>"), "{p}");
        assert!(cell(&r, "/n", Shown::new(1, "")).contains("data-value=\"null\">–<"));
        assert!(cell(&r, "/missing", Shown::new(1, "")).contains("data-value=\"null\""));
        assert_eq!(fixed(-0.0001, 2), "0.00");
        assert_eq!(escape("<a href=\"x\">&'"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;");
    }
}
