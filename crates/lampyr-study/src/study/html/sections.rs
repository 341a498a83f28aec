//! The sections of `report.html`: the summary and the installation, the luminaire data sheet, one
//! for each receiver, the energy balance and glare, the 3D view and how the figures were computed.
//! A `page` section starts a printed page; a `part` follows the one before it on its page.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use base64::Engine as _;
use serde_json::Value;

use super::cells::{cell, escape, figure, fixed, has, row, text, text_cell, Shown};
use crate::study::names;
use lampyr::photometry::file::read_luminaire;
use lampyr::Result;

/// What the page is built from.
pub struct Page<'a> {
    pub report: &'a Value,
    /// The path of a file the report lists, where it can be inlined.
    pub listed: &'a dyn Fn(&str) -> Option<PathBuf>,
    /// The files the report lists that the folder lacks.
    pub missing: &'a [String],
}

/// The units of a photometric or a radiometric study: the report's key suffixes, and the units
/// as written.
struct Units {
    keys: crate::study::report::Units,
    /// "Luminous" or "Radiant" (intensity).
    i_name: &'static str,
    flux: &'static str,
    e: &'static str,
    i: &'static str,
    /// Intensity per 1000 of the lamp's flux, as catalogues give it.
    i_per_k: &'static str,
    l: &'static str,
}

impl Units {
    fn of(report: &Value) -> Units {
        let radiometric = text(report, "/units") == "radiometric";
        let keys = crate::study::report::Units::of(radiometric);
        if radiometric {
            Units { keys, i_name: "Radiant", flux: "W", e: "W/m²", i: "W/sr", i_per_k: "W/sr/kW", l: "W/(m² sr)" }
        } else {
            Units { keys, i_name: "Luminous", flux: "lm", e: "lx", i: "cd", i_per_k: "cd/klm", l: "cd/m²" }
        }
    }
}

/// A base64 data URI of the file at `path` as `mime`, or `None` where it cannot be read.
fn data_uri(path: &Path, mime: &str) -> Option<String> {
    let bytes = std::fs::read(path).ok()?;
    Some(format!("data:{mime};base64,{}", base64::engine::general_purpose::STANDARD.encode(bytes)))
}

/// The SVG file at `path` for inlining: without its XML declaration.
fn inline_svg(path: &Path) -> Option<String> {
    let text = std::fs::read_to_string(path).ok()?;
    let start = text.find("<svg")?;
    Some(text[start..].to_string())
}

/// "illuminance", or "cylindrical illuminance" and the like for a receiver's `quantity`.
fn quantity_name(quantity: &str, u: &Units) -> String {
    if quantity == "planar" {
        u.keys.illuminance_name().to_string()
    } else {
        format!("{quantity} {}", u.keys.illuminance_name())
    }
}

/// The names of the lamp's emitting surfaces (none without a lamp).
fn lamp_surfaces(report: &Value) -> Vec<String> {
    let names = report.pointer("/lamp/surfaces").and_then(Value::as_array).map_or(&[][..], Vec::as_slice);
    names.iter().filter_map(Value::as_str).map(String::from).collect()
}

/// A pass or a fail, as a badge.
fn verdict(pass: bool) -> &'static str {
    if pass {
        "<span class=\"pass\">pass</span>"
    } else {
        "<span class=\"fail\">fail</span>"
    }
}

impl Page<'_> {
    fn r(&self) -> &Value {
        self.report
    }

    /// The whole page.
    pub fn html(&self, style: &str, viewer: &str) -> Result<String> {
        let r = self.r();
        let scene = text(r, "/scene");
        let mut body = String::new();
        body.push_str(&self.summary());
        body.push_str(&self.installation());
        body.push_str(&self.luminaire()?);
        body.push_str(&self.receivers());
        body.push_str(&self.energy());
        body.push_str(&self.glare());
        let (view, model) = self.model_view();
        body.push_str(&view);
        body.push_str(&self.method());
        let mut page = String::new();
        let _ = write!(
            page,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; \
             style-src 'unsafe-inline'; script-src 'unsafe-inline'\">\n\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
             <meta name=\"generator\" content=\"lampyr {version}\">\n\
             <title>lampyr report: {title}</title>\n<style>\n{style}</style>\n</head>\n<body>\n{body}",
            version = env!("CARGO_PKG_VERSION"),
            title = escape(scene),
        );
        if let Some((glb, cull)) = model {
            let cull = if cull { " data-cull=\"back\"" } else { "" };
            let _ = writeln!(
                page,
                "<script id=\"model\" type=\"application/octet-stream\" data-encoding=\"base64\"{cull}>{glb}</script>"
            );
        }
        let _ = write!(page, "<script>\n{viewer}\n</script>\n</body>\n</html>\n");
        Ok(page)
    }

    /// The summary: what was computed and the figures a reader looks for first.
    fn summary(&self) -> String {
        let r = self.r();
        let u = Units::of(r);
        let mut s = String::new();
        let _ = writeln!(
            s,
            "<section class=\"page\" id=\"summary\">\n<header><h1>Lighting report</h1>\n<p class=\"scene\">{}</p>\
             <p class=\"meta\">lampyr {} · {} units · page written {}</p></header>\n<h2>Summary</h2>\n",
            escape(text(r, "/scene")),
            escape(text(r, "/lampyr_version")),
            escape(text(r, "/units")),
            lampyr::photometry::computed::today()
        );
        // Requirements first: they are what a client asks.
        if has(r, "/requirements") {
            let pass = r.pointer("/requirements/pass").and_then(Value::as_bool).unwrap_or(false);
            let failed: Vec<&str> = r
                .pointer("/requirements/failed")
                .and_then(Value::as_array)
                .map(|a| a.iter().filter_map(Value::as_str).collect())
                .unwrap_or_default();
            let _ = writeln!(
                s,
                "<p class=\"requirements\">Requirements (EN 12464-1): {} {}</p>",
                verdict(pass),
                if pass {
                    "met by every receiver.".to_string()
                } else {
                    format!("not met by {}.", escape(&failed.join(", ")))
                }
            );
        }
        s.push_str("<table class=\"figures\">\n");
        if has(r, "/lamp") {
            s.push_str(&row("Lamp flux", r, &format!("/lamp/flux_{}", u.keys.flux), Shown::new(1, u.flux)));
            s.push_str(&row("Escaped flux", r, &format!("/lamp/escaped_flux_{}", u.keys.flux), Shown::new(1, u.flux)));
            s.push_str(&row("Escape efficiency", r, "/lamp/escape_efficiency", Shown::percent(2)));
            s.push_str(&row("Self-interception", r, "/lamp/self_interception", Shown::percent(2)));
        }
        for (i, rec) in r.pointer("/receivers").and_then(Value::as_array).into_iter().flatten().enumerate() {
            let name = escape(rec.get("name").and_then(Value::as_str).unwrap_or("receiver"));
            let quantity = quantity_name(rec.get("quantity").and_then(Value::as_str).unwrap_or("planar"), &u);
            let key = format!("/receivers/{i}/{}_{}/mean", u.keys.illuminance_name(), u.keys.illuminance);
            s.push_str(&row(&format!("{name}: mean {quantity}"), r, &key, Shown::new(1, u.e)));
            let mf = rec.pointer("/maintained/maintenance_factor").and_then(Value::as_f64).unwrap_or(1.0);
            if mf < 1.0 {
                let key =
                    format!("/receivers/{i}/maintained/{}_{}/mean", u.keys.illuminance_name(), u.keys.illuminance);
                s.push_str(&row(
                    &format!("{name}: maintained mean Ē<sub>m</sub> (MF {mf})"),
                    r,
                    &key,
                    Shown::new(1, u.e),
                ));
            }
            s.push_str(&row(
                &format!("{name}: uniformity U<sub>0</sub>"),
                r,
                &format!("/receivers/{i}/uniformity"),
                Shown::new(3, ""),
            ));
        }
        if has(r, "/energy") {
            s.push_str(&row("Energy balance (relative)", r, "/energy/balance_relative_error", Shown::scientific(2)));
        }
        for (i, o) in r.pointer("/observers").and_then(Value::as_array).into_iter().flatten().enumerate() {
            let name = escape(o.get("name").and_then(Value::as_str).unwrap_or("observer"));
            s.push_str(&row(&format!("UGR at {name}"), r, &format!("/observers/{i}/ugr"), Shown::new(1, "")));
        }
        s.push_str("</table>\n</section>\n");
        s
    }

    /// What was designed: the room, the luminaires and emitting surfaces, the calculation surfaces
    /// and the observers, with where they are.
    fn installation(&self) -> String {
        let r = self.r();
        let u = Units::of(r);
        let mut s = String::from("<section class=\"part\" id=\"installation\">\n<h2>Installation</h2>\n");
        if has(r, "/inputs/room") {
            let _ = writeln!(
                s,
                "<p>Room {} × {} × {} m (length × width × height); reflectances: ceiling {}, walls {}, floor {}; {} opening(s).</p>",
                figure(r, "/inputs/room/size_m/0", Shown::new(2, ""), "span"),
                figure(r, "/inputs/room/size_m/1", Shown::new(2, ""), "span"),
                figure(r, "/inputs/room/size_m/2", Shown::new(2, ""), "span"),
                figure(r, "/inputs/room/ceiling_reflectance", Shown::new(2, ""), "span"),
                figure(r, "/inputs/room/wall_reflectance", Shown::new(2, ""), "span"),
                figure(r, "/inputs/room/floor_reflectance", Shown::new(2, ""), "span"),
                figure(r, "/inputs/room/openings", Shown::new(0, ""), "span"),
            );
        }
        let sources = r.pointer("/inputs/point_sources").and_then(Value::as_array).map_or(&[][..], Vec::as_slice);
        if !sources.is_empty() {
            let _ = write!(
                s,
                "<table class=\"grid\">\n<caption>Luminaires (photometric files and point sources): {}</caption>\n\
                 <thead><tr><th>name</th><th>x (m)</th><th>y (m)</th><th>z (m)</th><th>flux ({fl})</th><th>largest intensity ({i})</th></tr></thead>\n<tbody>\n",
                sources.len(),
                fl = u.flux,
                i = u.i
            );
            for (k, p) in sources.iter().enumerate() {
                let at = format!("/inputs/point_sources/{k}");
                let _ = writeln!(
                    s,
                    "<tr>{}{}{}{}{}{}</tr>",
                    text_cell(p.get("name").and_then(Value::as_str).unwrap_or("")),
                    cell(r, &format!("{at}/position_m/0"), Shown::new(2, "")),
                    cell(r, &format!("{at}/position_m/1"), Shown::new(2, "")),
                    cell(r, &format!("{at}/position_m/2"), Shown::new(2, "")),
                    cell(r, &format!("{at}/flux_{}", u.keys.flux), Shown::new(1, "")),
                    cell(r, &format!("{at}/max_intensity_{}", u.keys.intensity), Shown::new(1, "")),
                );
            }
            s.push_str("</tbody></table>\n");
        }
        let surfaces = r.pointer("/inputs/surfaces").and_then(Value::as_array).map_or(&[][..], Vec::as_slice);
        if !surfaces.is_empty() {
            s.push_str(
                "<table class=\"grid\">\n<caption>Surfaces</caption>\n<thead><tr><th>name</th><th>emits</th>\
                 <th>triangles</th><th>area (m²)</th><th>mean reflectance</th><th>mean transmittance</th></tr></thead>\n<tbody>\n",
            );
            for (k, surface) in surfaces.iter().enumerate() {
                let at = format!("/inputs/surfaces/{k}");
                let emits = match surface.get("emit").and_then(Value::as_object).and_then(|e| e.iter().next()) {
                    Some((key, value)) => format!("{key} = {value}"),
                    None => "no".to_string(),
                };
                let _ = writeln!(
                    s,
                    "<tr>{}{}{}{}{}{}</tr>",
                    text_cell(surface.get("name").and_then(Value::as_str).unwrap_or("")),
                    text_cell(&emits),
                    cell(r, &format!("{at}/triangles"), Shown::new(0, "")),
                    cell(r, &format!("{at}/area_m2"), Shown::new(3, "")),
                    cell(r, &format!("{at}/reflectance_mean"), Shown::new(2, "")),
                    cell(r, &format!("{at}/transmittance_mean"), Shown::new(2, "")),
                );
            }
            s.push_str("</tbody></table>\n");
        }
        let receivers = r.pointer("/receivers").and_then(Value::as_array).map_or(&[][..], Vec::as_slice);
        if receivers.iter().any(|rec| has(rec, "/grid")) {
            s.push_str(
                "<table class=\"grid\">\n<caption>Calculation surfaces (grids)</caption>\n<thead><tr><th>name</th>\
                 <th>measures</th><th>centre x, y, z (m)</th><th>size (m)</th><th>cells</th></tr></thead>\n<tbody>\n",
            );
            for (k, rec) in receivers.iter().enumerate().filter(|(_, rec)| has(rec, "/grid")) {
                let g = format!("/receivers/{k}/grid");
                let _ = writeln!(
                    s,
                    "<tr>{}{}<td class=\"num\">{}, {}, {}</td><td class=\"num\">{} × {}</td><td class=\"num\">{} × {}</td></tr>",
                    text_cell(rec.get("name").and_then(Value::as_str).unwrap_or("")),
                    text_cell(&quantity_name(rec.get("quantity").and_then(Value::as_str).unwrap_or("planar"), &u)),
                    figure(r, &format!("{g}/centre_m/0"), Shown::new(2, ""), "span"),
                    figure(r, &format!("{g}/centre_m/1"), Shown::new(2, ""), "span"),
                    figure(r, &format!("{g}/centre_m/2"), Shown::new(2, ""), "span"),
                    figure(r, &format!("{g}/size_m/0"), Shown::new(2, ""), "span"),
                    figure(r, &format!("{g}/size_m/1"), Shown::new(2, ""), "span"),
                    figure(r, &format!("{g}/cells/0"), Shown::new(0, ""), "span"),
                    figure(r, &format!("{g}/cells/1"), Shown::new(0, ""), "span"),
                );
            }
            s.push_str("</tbody></table>\n");
        }
        let observers = r.pointer("/observers").and_then(Value::as_array).map_or(&[][..], Vec::as_slice);
        if !observers.is_empty() {
            s.push_str(
                "<table class=\"grid\">\n<caption>Observers</caption>\n<thead><tr><th>name</th><th>eye x, y, z (m)</th>\
                 <th>line of sight</th></tr></thead>\n<tbody>\n",
            );
            for (k, o) in observers.iter().enumerate() {
                let at = format!("/observers/{k}");
                let _ = writeln!(
                    s,
                    "<tr>{}<td class=\"num\">{}, {}, {}</td><td class=\"num\">{}, {}, {}</td></tr>",
                    text_cell(o.get("name").and_then(Value::as_str).unwrap_or("")),
                    figure(r, &format!("{at}/position_m/0"), Shown::new(2, ""), "span"),
                    figure(r, &format!("{at}/position_m/1"), Shown::new(2, ""), "span"),
                    figure(r, &format!("{at}/position_m/2"), Shown::new(2, ""), "span"),
                    figure(r, &format!("{at}/line_of_sight/0"), Shown::new(2, ""), "span"),
                    figure(r, &format!("{at}/line_of_sight/1"), Shown::new(2, ""), "span"),
                    figure(r, &format!("{at}/line_of_sight/2"), Shown::new(2, ""), "span"),
                );
            }
            s.push_str("</tbody></table>\n");
        }
        s.push_str("</section>\n");
        s
    }

    /// The luminaire data sheet: flux, efficiency, self-interception, the intensity table and the
    /// polar diagram, the photometric distance.
    fn luminaire(&self) -> Result<String> {
        let r = self.r();
        if !has(r, "/lamp") && !has(r, "/intensity") {
            return Ok(String::new());
        }
        let u = Units::of(r);
        let mut s = String::from("<section class=\"page\" id=\"luminaire\">\n<h2>Luminaire data sheet</h2>\n");
        let surfaces = lamp_surfaces(r);
        if !surfaces.is_empty() {
            let _ = writeln!(s, "<p>Emitting surfaces: {}.</p>", escape(&surfaces.join(", ")));
        }
        s.push_str("<div class=\"columns\"><table class=\"figures\">\n");
        if has(r, "/lamp") {
            s.push_str(&row("Lamp flux", r, &format!("/lamp/flux_{}", u.keys.flux), Shown::new(1, u.flux)));
            s.push_str(&row(
                "Emitting area",
                r,
                "/lamp/emitting_area_m2",
                Shown { decimals: 2, scale: 1e4, unit: "cm²", scientific: false },
            ));
            s.push_str(&row(
                "Mean luminance",
                r,
                &format!("/lamp/mean_luminance_{}", u.keys.luminance),
                Shown::new(0, u.l),
            ));
            s.push_str(&row("Self-interception", r, "/lamp/self_interception", Shown::percent(2)));
            s.push_str(&row("Escape efficiency", r, "/lamp/escape_efficiency", Shown::percent(2)));
            s.push_str(&row(
                "Escape efficiency, black tube",
                r,
                "/lamp/geometric_escape_efficiency",
                Shown::percent(2),
            ));
            s.push_str(&row("Escaped flux", r, &format!("/lamp/escaped_flux_{}", u.keys.flux), Shown::new(1, u.flux)));
        }
        if has(r, "/intensity") {
            s.push_str(&row(
                "Largest intensity",
                r,
                &format!("/intensity/max_{}", u.keys.intensity),
                Shown::new(1, u.i),
            ));
            s.push_str(&row(
                "Intensity at nadir",
                r,
                &format!("/intensity/nadir_{}", u.keys.intensity),
                Shown::new(1, u.i),
            ));
            s.push_str(&row("∮ I dω", r, &format!("/intensity/flux_{}", u.keys.flux), Shown::new(1, u.flux)));
            s.push_str(&row("Downward fraction", r, "/intensity/downward_fraction", Shown::percent(1)));
        }
        if has(r, "/photometric_distance") {
            s.push_str(&row("Photometric distance", r, "/photometric_distance/distance_m", Shown::new(2, "m")));
        }
        s.push_str("</table>\n");
        if let Some(svg) = (self.listed)(names::POLAR_SVG).and_then(|p| inline_svg(&p)) {
            let _ = writeln!(
                s,
                "<figure class=\"plot polar\">{svg}<figcaption>Intensity distribution, {} of the lamp flux.</figcaption></figure>",
                u.i_per_k
            );
        }
        s.push_str("</div>\n");
        // The intensity table, read back from the IES file the study wrote.
        let lamp_files = names::lamp_files(&surfaces);
        if let Some(ies) = (self.listed)(&lamp_files.ies) {
            let flux = r.pointer(&format!("/lamp/flux_{}", u.keys.flux)).and_then(Value::as_f64).unwrap_or(0.0);
            if let (Ok(d), true) = (read_luminaire(&ies), flux > 0.0) {
                s.push_str(&intensity_table(&d, flux, &u));
            }
        }
        if let Some(svg) = (self.listed)(names::DISTANCE_SVG).and_then(|p| inline_svg(&p)) {
            let _ = writeln!(
                s,
                "<figure class=\"plot\">{svg}<figcaption>Near field over far field against distance: the lamp acts as a \
                 point source (E = I / d²) where its line stays within the tolerance of 1. Close to a lamp the near field differs \
                 from the far field; the largest distance over the directions (often along the axis of a coil, which hides \
                 its own turns) is the photometric distance.</figcaption></figure>"
            );
        }
        s.push_str("</section>\n");
        Ok(s)
    }

    /// One section per receiver: its figures, what it must reach, and its plan.
    fn receivers(&self) -> String {
        let r = self.r();
        let u = Units::of(r);
        let mut s = String::new();
        for (i, rec) in r.pointer("/receivers").and_then(Value::as_array).into_iter().flatten().enumerate() {
            let name = rec.get("name").and_then(Value::as_str).unwrap_or("receiver");
            let quantity = rec.get("quantity").and_then(Value::as_str).unwrap_or("planar");
            let heading = quantity_name(quantity, &u);
            let _ = write!(
                s,
                "<section class=\"page receiver\" id=\"receiver-{i}\">\n<h2>{}: {}</h2>\n<p>{} {} points, {}.</p>\n",
                escape(name),
                escape(&heading),
                escape(rec.get("kind").and_then(Value::as_str).unwrap_or("")),
                figure(r, &format!("/receivers/{i}/points"), Shown::new(0, ""), "span"),
                if rec.get("interreflection").and_then(Value::as_bool) == Some(true) {
                    "direct light and interreflection"
                } else {
                    "direct light only"
                },
            );
            let e = format!("/receivers/{i}/{}_{}", u.keys.illuminance_name(), u.keys.illuminance);
            let m = format!("/receivers/{i}/maintained/{}_{}", u.keys.illuminance_name(), u.keys.illuminance);
            let _ = writeln!(
                s,
                "<table class=\"grid\">\n<thead><tr><th></th><th>Ē</th><th>E<sub>min</sub></th><th>E<sub>max</sub></th>\
                 <th>U<sub>0</sub> = E<sub>min</sub>/Ē</th><th>E<sub>min</sub>/E<sub>max</sub></th></tr></thead>\n<tbody>\n\
                 <tr><th scope=\"row\">new ({unit})</th>{}{}{}{}{}</tr>\n\
                 <tr><th scope=\"row\">maintained, MF {} ({unit})</th>{}{}{}<td></td><td></td></tr>",
                cell(r, &format!("{e}/mean"), Shown::new(1, "")),
                cell(r, &format!("{e}/min"), Shown::new(1, "")),
                cell(r, &format!("{e}/max"), Shown::new(1, "")),
                cell(r, &format!("/receivers/{i}/uniformity"), Shown::new(3, "")),
                cell(r, &format!("/receivers/{i}/min_over_max"), Shown::new(3, "")),
                figure(r, &format!("/receivers/{i}/maintained/maintenance_factor"), Shown::new(2, ""), "span"),
                cell(r, &format!("{m}/mean"), Shown::new(1, "")),
                cell(r, &format!("{m}/min"), Shown::new(1, "")),
                cell(r, &format!("{m}/max"), Shown::new(1, "")),
                unit = u.e,
            );
            if has(rec, "/direct") {
                let d = format!("/receivers/{i}/direct/{}_{}", u.keys.illuminance_name(), u.keys.illuminance);
                let _ = writeln!(
                    s,
                    "<tr><th scope=\"row\">direct light only ({})</th>{}{}{}{}<td></td></tr>",
                    u.e,
                    cell(r, &format!("{d}/mean"), Shown::new(1, "")),
                    cell(r, &format!("{d}/min"), Shown::new(1, "")),
                    cell(r, &format!("{d}/max"), Shown::new(1, "")),
                    cell(r, &format!("/receivers/{i}/direct/uniformity"), Shown::new(3, "")),
                );
            }
            s.push_str("</tbody></table>\n");
            let mut facts = String::new();
            if has(rec, &format!("/flux_{}", u.keys.flux)) {
                let _ = write!(
                    facts,
                    "flux received {}",
                    figure(r, &format!("/receivers/{i}/flux_{}", u.keys.flux), Shown::new(2, u.flux), "span")
                );
                let _ = write!(
                    facts,
                    ", utilisation {}",
                    figure(r, &format!("/receivers/{i}/utilisation"), Shown::new(4, ""), "span")
                );
            }
            let exact = rec.pointer("/estimated_error/largest").and_then(Value::as_f64) == Some(0.0);
            if exact {
                let _ = write!(
                    facts,
                    "{}the direct light is exact (point sources and surfaces in full view)",
                    if facts.is_empty() { "" } else { "; " }
                );
            } else if has(rec, "/estimated_error") {
                let _ = write!(
                    facts,
                    "{}estimated error of the direct light at most {}",
                    if facts.is_empty() { "" } else { "; " },
                    figure(r, &format!("/receivers/{i}/estimated_error/largest"), Shown::percent(3), "span")
                );
            }
            if !facts.is_empty() {
                let _ = writeln!(
                    s,
                    "<p>Area {}; {facts}.</p>",
                    figure(r, &format!("/receivers/{i}/area_m2"), Shown::new(2, "m²"), "span")
                );
            }
            s.push_str(&self.requirement(i, rec, &u));
            let stem = names::receiver_stem(u.keys.illuminance_name(), name);
            if let Some(svg) = (self.listed)(&format!("{stem}.svg")).and_then(|p| inline_svg(&p)) {
                let _ = writeln!(s, "<figure class=\"plot plan\">{svg}</figure>");
            }
            s.push_str("</section>\n");
        }
        s
    }

    /// A receiver's requirement, checked, where it has one.
    fn requirement(&self, i: usize, rec: &Value, u: &Units) -> String {
        let Some(req) = rec.get("requirement").filter(|v| v.is_object()) else { return String::new() };
        let r = self.r();
        let mut s = String::from(
            "<table class=\"requirement\">\n<thead><tr><th>requirement</th><th>required</th><th>achieved</th>\
             <th>margin</th><th></th></tr></thead>\n<tbody>\n",
        );
        let maintained = format!("maintained_{}", u.keys.illuminance);
        for (key, name, shown) in [
            (maintained.as_str(), "Ē<sub>m</sub>, maintained mean", Shown::new(1, u.e)),
            ("uniformity", "U<sub>0</sub>", Shown::new(3, "")),
        ] {
            let Some(check) = req.get(key) else { continue };
            let p = format!("/receivers/{i}/requirement/{key}");
            let _ = writeln!(
                s,
                "<tr><th scope=\"row\">{name}</th>{}{}{}<td>{}</td></tr>",
                cell(r, &format!("{p}/required"), shown),
                cell(r, &format!("{p}/achieved"), shown),
                cell(r, &format!("{p}/margin"), shown),
                verdict(check.get("pass").and_then(Value::as_bool).unwrap_or(false)),
            );
        }
        s.push_str("</tbody></table>\n");
        s
    }

    /// The energy balance of the interreflection, per surface.
    fn energy(&self) -> String {
        let r = self.r();
        if !has(r, "/energy") {
            return String::new();
        }
        let u = Units::of(r);
        let f = u.keys.flux;
        let mut s = format!(
            "<section class=\"page\" id=\"energy\">\n<h2>Energy balance</h2>\n<p>{}</p>\n<table class=\"figures\">\n",
            escape(text(r, "/energy/note"))
        );
        for (name, key) in
            [("emitted", "emitted"), ("absorbed", "absorbed"), ("escaped", "escaped"), ("unshot", "unshot")]
        {
            s.push_str(&row(name, r, &format!("/energy/{key}_{f}"), Shown::new(2, u.flux)));
        }
        s.push_str(&row("relative error of the balance", r, "/energy/balance_relative_error", Shown::scientific(2)));
        let _ = write!(
            s,
            "</table>\n<table class=\"grid\">\n<thead><tr><th>surface</th><th>ρ</th><th>received ({fl})</th>\
             <th>absorbed ({fl})</th><th>mean {en} ({e})</th><th>direct ({e})</th></tr></thead>\n<tbody>\n",
            fl = u.flux,
            en = u.keys.illuminance_name(),
            e = u.e
        );
        for (k, surface) in r.pointer("/energy/surfaces").and_then(Value::as_array).into_iter().flatten().enumerate() {
            let p = format!("/energy/surfaces/{k}");
            let _ = writeln!(
                s,
                "<tr>{}{}{}{}{}{}</tr>",
                text_cell(surface.get("name").and_then(Value::as_str).unwrap_or("")),
                cell(r, &format!("{p}/reflectance"), Shown::new(2, "")),
                cell(r, &format!("{p}/received_{f}"), Shown::new(2, "")),
                cell(r, &format!("{p}/absorbed_{f}"), Shown::new(2, "")),
                cell(r, &format!("{p}/mean_{}_{}", u.keys.illuminance_name(), u.keys.illuminance), Shown::new(1, "")),
                cell(
                    r,
                    &format!("{p}/mean_direct_{}_{}", u.keys.illuminance_name(), u.keys.illuminance),
                    Shown::new(1, "")
                ),
            );
        }
        s.push_str("</tbody></table>\n");
        if has(r, "/radiosity") {
            let _ = writeln!(
                s,
                "<p>Radiosity: {} patches, solver {}, residual {} after {} iterations.</p>",
                figure(r, "/radiosity/patches", Shown::new(0, ""), "span"),
                escape(text(r, "/radiosity/solver")),
                figure(r, "/radiosity/residual", Shown::scientific(2), "span"),
                figure(r, "/radiosity/iterations", Shown::new(0, ""), "span"),
            );
        }
        s.push_str("</section>\n");
        s
    }

    /// The observers' glare ratings.
    fn glare(&self) -> String {
        let r = self.r();
        let Some(observers) = r.pointer("/observers").and_then(Value::as_array).filter(|o| !o.is_empty()) else {
            return String::new();
        };
        let mut s = String::from(
            "<section class=\"part\" id=\"glare\">\n<h2>Discomfort glare (CIE 117)</h2>\n<table class=\"grid\">\n\
             <thead><tr><th>observer</th><th>UGR</th><th>background (cd/m²)</th><th>from</th><th>luminaires seen</th></tr></thead>\n<tbody>\n",
        );
        for (i, o) in observers.iter().enumerate() {
            let seen = o.get("luminaires_seen").and_then(Value::as_array).map_or(0, Vec::len);
            let _ = writeln!(
                s,
                "<tr>{}{}{}{}<td>{seen}</td></tr>",
                text_cell(o.get("name").and_then(Value::as_str).unwrap_or("")),
                cell(r, &format!("/observers/{i}/ugr"), Shown::new(1, "")),
                cell(r, &format!("/observers/{i}/background_luminance_cd_m2"), Shown::new(1, "")),
                text_cell(o.get("background_from").and_then(Value::as_str).unwrap_or("")),
            );
        }
        s.push_str(
            "</tbody></table>\n<p>CIE 117's scale runs from 10 (no discomfort) to 30 (intolerable).</p>\n</section>\n",
        );
        s
    }

    /// The 3D view's section and the model it shows (base64 GLB, and whether faces are seen from
    /// their front only): the room where there is one, else the lamp.
    fn model_view(&self) -> (String, Option<(String, bool)>) {
        let r = self.r();
        let surfaces = lamp_surfaces(r);
        let lamp = names::lamp_files(&surfaces);
        let candidates = [
            (names::ROOM_GLB, names::ROOM_PNG, "The room coloured by illuminance with interreflection."),
            (lamp.glb.as_str(), lamp.self_interception_png.as_str(), "The lamp coloured by self-interception."),
        ];
        for (glb, png, caption) in candidates {
            let Some(path) = (self.listed)(glb) else { continue };
            let Ok(bytes) = std::fs::read(&path) else { continue };
            let encoded = base64::engine::general_purpose::STANDARD.encode(bytes);
            // On paper the view is the study's picture, which the printer can draw.
            let picture = (self.listed)(png).and_then(|p| data_uri(&p, "image/png")).map_or(String::new(), |uri| {
                format!("<img class=\"print-only\" src=\"{uri}\" alt=\"{}\">", escape(caption))
            });
            let section = format!(
                "<section class=\"page\" id=\"model-view\">\n<h2>3D view</h2>\n<figure id=\"view\">\
                 <canvas id=\"view3d\" width=\"800\" height=\"600\" class=\"screen-only\"></canvas>{picture}\
                 <figcaption>{} <span class=\"screen-only\">Drag to turn, wheel to zoom, double-click to return. Model: {}.</span></figcaption></figure>\n</section>\n",
                escape(caption),
                escape(glb)
            );
            // A room is seen from inside its faces: cull their backs for a cut-away from outside.
            return (section, Some((encoded, glb == names::ROOM_GLB)));
        }
        (String::new(), None)
    }

    /// How the figures were computed, and the files beside the page.
    fn method(&self) -> String {
        let r = self.r();
        let mut s = String::from(
            "<section class=\"part\" id=\"method\">\n<h2>Method and files</h2>\n<table class=\"figures\">\n",
        );
        let _ = writeln!(s, "<tr><th scope=\"row\">light</th>{}</tr>", text_cell(text(r, "/method/light")));
        let _ = writeln!(
            s,
            "<tr><th scope=\"row\">illuminance method</th>{}</tr>",
            text_cell(&format!(
                "{} (used: {})",
                text(r, "/method/illuminance"),
                text(r, "/method/illuminance_used/method")
            ))
        );
        s.push_str(&row("tolerance", r, "/method/tolerance", Shown::scientific(1)));
        // A seed is a whole number up to 2⁶⁴, written as it is.
        let seed = r.pointer("/method/seed").map_or(String::new(), Value::to_string);
        let _ = writeln!(s, "<tr><th scope=\"row\">seed</th>{}</tr>", text_cell(&seed));
        let total: f64 =
            r.get("timings_s").and_then(Value::as_object).map_or(0.0, |t| t.values().filter_map(Value::as_f64).sum());
        let _ = writeln!(s, "<tr><th scope=\"row\">computing time</th><td>{} s</td></tr>", fixed(total, 1));
        s.push_str("</table>\n<p>Files of the study beside this page:</p>\n<ul class=\"files\">\n");
        let files = r.get("files").and_then(Value::as_array).into_iter().flatten().filter_map(Value::as_str);
        for f in files.filter(|f| !self.missing.iter().any(|m| m == f)) {
            let _ = writeln!(s, "<li>{}</li>", escape(f));
        }
        s.push_str("</ul>\n");
        if !self.missing.is_empty() {
            let _ = writeln!(
                s,
                "<p class=\"missing\">The report lists files that were not beside it when this page was written, so \
                 their parts are left out: {}.</p>",
                escape(&self.missing.join(", "))
            );
        }
        s.push_str("</section>\n");
        s
    }
}

/// The intensity table in cd/klm (W/sr/kW) of the lamp flux `flux`: γ every 10° down the rows, the C planes
/// of the catalogues (0°, 45°, 90°, …) across.
fn intensity_table(d: &lampyr::photometry::IntensityDistribution, flux: f64, u: &Units) -> String {
    let cs = [0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0];
    let mut s = format!(
        "<table class=\"grid intensity\">\n<caption>{} intensity, {}</caption>\n<thead><tr><th>γ</th>",
        u.i_name, u.i_per_k
    );
    for c in cs {
        let _ = write!(s, "<th>C{c}</th>");
    }
    s.push_str("</tr></thead>\n<tbody>\n");
    for k in 0..=18 {
        let gamma = 10.0 * k as f64;
        let _ = write!(s, "<tr><th scope=\"row\">{gamma}°</th>");
        for c in cs {
            let _ = write!(s, "<td class=\"num\">{}</td>", fixed(1000.0 * d.intensity_at(c, gamma) / flux, 1));
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</tbody></table>\n");
    s
}
