//! Checks of a parsed scene that need no file: ranges, keys that exclude or need each other, keys
//! that do not apply, unique names, one kind of emission. Each error names the key and its line.
//!
//! Longer than most files (about 800 lines, 210 of them tests): one concern whose parts share
//! its private helpers; the tests beside them check each case the file handles.

use super::locate::Context;
use super::raw::{GeneratorKind, RawGenerator, RawPointSource, RawReceiver, RawScene, RawSurface, RawTransform, Shape};
use super::receiver::{grid_cells, grid_frame, receiver_quantity, MAX_RECEIVER_POINTS};
use super::setup::{
    AnalysisOptions, ReceiverKind, DEFAULT_RECEIVER_SUBDIVISIONS, DEFAULT_SEGMENTS, DEFAULT_SUBDIVISIONS,
    MAX_RAYS_PER_PATCH, MAX_RESOLUTION,
};
use lampyr::lamp::MAX_SEGMENTS_AROUND;
use lampyr::photometry::file::{PhotometryFormat, FORMATS};
use lampyr::Result;

/// Most cells (quadrilaterals or triangles) one primitive generator may make.
pub const MAX_GENERATED_CELLS: usize = 10_000_000;
/// Most cells the primitive generators of a scene may make in all, and most points its grid and
/// sphere receivers may have in all: a scene file of a few lines must not ask for unbounded memory
/// (a cell takes about 0.5 kB once traced, a point about 0.2 kB with its results and files).
pub const MAX_SCENE_CELLS: usize = 20_000_000;
pub const MAX_SCENE_POINTS: usize = 20_000_000;

/// Checks everything that can be checked before any file is read or mesh made.
pub(crate) fn validate(scene: &RawScene, cx: &Context) -> Result<()> {
    for (i, surface) in scene.surface.iter().enumerate() {
        check_surface(surface, &format!("surface[{i}]"), cx)?;
    }
    unique_names(cx, "surface", scene.surface.iter().map(|s| s.name.as_str()))?;
    for (i, source) in scene.point_source.iter().enumerate() {
        check_point_source(source, &format!("point_source[{i}]"), cx)?;
    }
    unique_names(cx, "point_source", scene.point_source.iter().map(|s| s.name.as_str()))?;
    for (i, receiver) in scene.receiver.iter().enumerate() {
        check_receiver(receiver, &format!("receiver[{i}]"), cx)?;
    }
    unique_names(cx, "receiver", scene.receiver.iter().map(|s| s.name.as_str()))?;
    unique_names(cx, "luminaire_array", scene.luminaire_array.iter().map(|a| a.name.as_str()))?;
    unique_names(cx, "observer", scene.observer.iter().map(|o| o.name.as_str()))?;
    unique_names(cx, "ray_source", scene.ray_source.iter().map(|r| r.name.as_str()))?;
    check_totals(scene, cx)?;
    check_emission_kind(scene, cx)?;
    if scene.point_source.is_empty()
        && scene.luminaire_array.is_empty()
        && scene.ray_source.is_empty()
        && scene.surface.iter().all(|s| s.emit.is_none())
    {
        return Err(cx.file_error("nothing emits: give a surface an emit table, or add a point_source"));
    }
    check_analysis(&scene.analysis, cx)?;
    if let Some(r) = &scene.radiosity {
        check_radiosity(r, cx)?;
    }
    Ok(())
}

fn check_radiosity(r: &super::setup::RadiosityOptions, cx: &Context) -> Result<()> {
    if !(r.tolerance.is_finite() && r.tolerance > 0.0 && r.tolerance < 1.0) {
        return Err(cx.error("radiosity.tolerance", format!("must lie between 0 and 1, got {}", r.tolerance)));
    }
    if r.max_iterations == 0 {
        return Err(cx.error("radiosity.max_iterations", "must be at least 1"));
    }
    for (key, res) in [
        ("radiosity.resolution", r.resolution),
        ("radiosity.lamp_resolution", r.lamp_resolution),
        ("radiosity.receiver_resolution", r.receiver_resolution),
    ] {
        if !(2..=MAX_RESOLUTION).contains(&res) {
            return Err(cx.error(key, format!("must be between 2 and {MAX_RESOLUTION}, got {res}")));
        }
    }
    if !(r.memory_limit_gib.is_finite() && r.memory_limit_gib > 0.0) {
        return Err(cx.error("radiosity.memory_limit_gib", format!("must be positive, got {}", r.memory_limit_gib)));
    }
    if r.storage == lampyr::radiosity::Storage::OnDemand && r.solver == lampyr::radiosity::Solver::GaussSeidel {
        return Err(cx.error(
            "radiosity.storage",
            "on-demand form factors need solver = \"progressive\" (Gauss-Seidel sweeps need them stored)",
        ));
    }
    Ok(())
}

/// The scene's generated cells and receiver points in all, each within its limit; the error names
/// the surface or receiver that takes the total past it.
fn check_totals(scene: &RawScene, cx: &Context) -> Result<()> {
    let shapes = scene.surface.iter().enumerate().map(|(i, s)| (format!("surface[{i}]"), s.shape()));
    let receiver_shapes = scene.receiver.iter().enumerate().map(|(i, r)| (format!("receiver[{i}]"), r.shape()));
    let mut cells = 0usize;
    for (key, shape) in shapes.chain(receiver_shapes) {
        let Some(Some(n)) = shape.generator.and_then(generator_cells) else { continue };
        cells = cells.saturating_add(n);
        if cells > MAX_SCENE_CELLS {
            return Err(cx.error(
                &format!("{key}.generator"),
                format!(
                    "takes the scene's generated cells to {cells}, more than the {MAX_SCENE_CELLS} a scene may have"
                ),
            ));
        }
    }
    let mut points = 0usize;
    for (i, r) in scene.receiver.iter().enumerate() {
        let n = match r.kind {
            ReceiverKind::Grid => {
                let [nx, ny] = grid_cells(r.size_m.unwrap_or([1.0; 2]), r.cells, r.spacing_m);
                nx.saturating_mul(ny)
            }
            ReceiverKind::Sphere => r.subdivisions.unwrap_or(DEFAULT_RECEIVER_SUBDIVISIONS).saturating_pow(2) * 20,
            ReceiverKind::Mesh => 0,
        };
        points = points.saturating_add(n);
        if points > MAX_SCENE_POINTS {
            return Err(cx.error(
                &format!("receiver[{i}]"),
                format!(
                    "takes the scene's receivers to {points} points, more than the {MAX_SCENE_POINTS} a scene may have"
                ),
            ));
        }
    }
    Ok(())
}

/// `value` must be positive and finite.
fn positive(cx: &Context, key: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(cx.error(key, format!("must be positive, got {value}")))
    }
}

/// `value` must lie in [0, 1].
fn fraction(cx: &Context, key: &str, value: f64) -> Result<()> {
    if (0.0..=1.0).contains(&value) {
        Ok(())
    } else {
        Err(cx.error(key, format!("must be between 0 and 1, got {value}")))
    }
}

/// Every component must be finite.
fn finite(cx: &Context, key: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(cx.error(&format!("{key}[{i}]"), format!("must be a finite number, got {}", values[i]))),
        None => Ok(()),
    }
}

/// A count must be at least `least`.
fn at_least(cx: &Context, key: &str, value: usize, least: usize) -> Result<()> {
    if value >= least {
        Ok(())
    } else {
        Err(cx.error(key, format!("must be at least {least}, got {value}")))
    }
}

fn not_empty(cx: &Context, key: &str, value: &str) -> Result<()> {
    if value.trim().is_empty() {
        Err(cx.error(key, "must not be empty"))
    } else {
        Ok(())
    }
}

/// Names must be unique within a section.
fn unique_names<'a>(cx: &Context, section: &str, names: impl Iterator<Item = &'a str>) -> Result<()> {
    let names: Vec<&str> = names.collect();
    for (i, name) in names.iter().enumerate() {
        if let Some(first) = names[..i].iter().position(|n| n == name) {
            return Err(cx.error(
                &format!("{section}[{i}].name"),
                format!(
                    "{name:?} is already the name of {section}[{first}]{}",
                    cx.line_note(&format!("{section}[{first}].name"))
                ),
            ));
        }
    }
    Ok(())
}

/// ρ + τ ≤ 1 (to rounding).
fn sum_at_most_one(cx: &Context, key: &str, reflectance: f64, transmittance: f64) -> Result<()> {
    let sum = reflectance + transmittance;
    if sum <= 1.0 + 1e-12 {
        Ok(())
    } else {
        Err(cx.error(
            key,
            format!("reflectance + transmittance must be at most 1, got {reflectance} + {transmittance} = {sum}"),
        ))
    }
}

fn check_surface(surface: &RawSurface, key: &str, cx: &Context) -> Result<()> {
    not_empty(cx, &format!("{key}.name"), &surface.name)?;
    check_shape(surface.shape(), key, cx)?;
    fraction(cx, &format!("{key}.reflectance"), surface.reflectance)?;
    fraction(cx, &format!("{key}.transmittance"), surface.transmittance)?;
    sum_at_most_one(cx, &format!("{key}.transmittance"), surface.reflectance, surface.transmittance)?;
    if let Some(size) = surface.patch_size_m {
        positive(cx, &format!("{key}.patch_size_m"), size)?;
    }
    if let Some(emit) = &surface.emit {
        let given = emit.given();
        match given.as_slice() {
            [] => {
                return Err(cx.error(
                    &format!("{key}.emit"),
                    "give one of flux_lm, exitance_lm_m2, luminance_cd_m2, flux_w, exitance_w_m2, radiance_w_m2_sr",
                ))
            }
            [(name, value, _)] => positive(cx, &format!("{key}.emit.{name}"), *value)?,
            [(first, ..), (second, ..), ..] => {
                return Err(cx.error(
                    &format!("{key}.emit.{second}"),
                    format!("give one emission key, not both {first} and {second}"),
                ))
            }
        }
    }
    if let Some(objects) = &surface.emit_objects {
        let k = format!("{key}.emit_objects");
        if surface.emit.is_none() {
            return Err(cx.error(&k, "says which objects emit, but the surface has no emit table"));
        }
        if objects.is_empty() {
            return Err(cx.error(&k, "must name at least one object"));
        }
        for (j, object) in objects.iter().enumerate() {
            not_empty(cx, &format!("{k}[{j}]"), object)?;
        }
    }
    for (j, part) in surface.part.iter().enumerate() {
        let k = format!("{key}.part[{j}]");
        not_empty(cx, &format!("{k}.object"), &part.object)?;
        if let Some(first) = surface.part[..j].iter().position(|p| p.object == part.object) {
            return Err(cx.error(
                &format!("{k}.object"),
                format!("object {:?} already has a part: {key}.part[{first}]", part.object),
            ));
        }
        let reflectance = part.reflectance.unwrap_or(surface.reflectance);
        let transmittance = part.transmittance.unwrap_or(surface.transmittance);
        if let Some(r) = part.reflectance {
            fraction(cx, &format!("{k}.reflectance"), r)?;
        }
        if let Some(t) = part.transmittance {
            fraction(cx, &format!("{k}.transmittance"), t)?;
        }
        let at = if part.transmittance.is_some() { "transmittance" } else { "reflectance" };
        sum_at_most_one(cx, &format!("{k}.{at}"), reflectance, transmittance)?;
    }
    Ok(())
}

/// A mesh file or a generator, exactly one, and a valid transform.
fn check_shape(shape: Shape<'_>, key: &str, cx: &Context) -> Result<()> {
    match (shape.mesh, shape.generator) {
        (Some(_), Some(_)) => {
            return Err(cx.error(
                &format!("{key}.generator"),
                format!("give either mesh or generator, not both (mesh{})", cx.line_note(&format!("{key}.mesh"))),
            ))
        }
        (None, None) => return Err(cx.error(key, "give a mesh file (mesh = \"...\") or a generator")),
        (Some(mesh), None) => not_empty(cx, &format!("{key}.mesh"), mesh)?,
        (None, Some(generator)) => {
            if shape.unit.is_some() {
                return Err(cx.error(&format!("{key}.unit"), "applies only to a mesh file (generators make metres)"));
            }
            check_generator(generator, &format!("{key}.generator"), cx)?;
        }
    }
    if let Some(transform) = shape.transform {
        check_transform(transform, &format!("{key}.transform"), cx)?;
    }
    Ok(())
}

pub(crate) fn check_transform(transform: &RawTransform, key: &str, cx: &Context) -> Result<()> {
    positive(cx, &format!("{key}.scale"), transform.scale)?;
    finite(cx, &format!("{key}.rotate_deg"), &transform.rotate_deg)?;
    finite(cx, &format!("{key}.translate_m"), &transform.translate_m)
}

fn check_generator(g: &RawGenerator, key: &str, cx: &Context) -> Result<()> {
    use GeneratorKind::*;
    // Keys of no kind.
    if let Some(name) = g.unknown.keys().next() {
        // The keys of this kind of generator only.
        let known: Vec<String> = g
            .given()
            .iter()
            .filter(|(_, _, kinds)| kinds.contains(&g.kind))
            .map(|(k, _, _)| format!("`{k}`"))
            .collect();
        return Err(cx.error(
            &format!("{key}.{name}"),
            format!(
                "unknown field `{name}`, expected one of `kind`, {} (the keys of a {} generator)",
                known.join(", "),
                g.kind.name()
            ),
        ));
    }
    // Keys of other kinds.
    for (name, given, kinds) in g.given() {
        if given && !kinds.contains(&g.kind) {
            let names: Vec<&str> = kinds.iter().map(|k| k.name()).collect();
            return Err(cx.error(
                &format!("{key}.{name}"),
                format!("does not apply to a {} generator (only to {})", g.kind.name(), names.join(", ")),
            ));
        }
    }
    // Keys that exclude each other.
    if let Some((first, second)) = g.lamp.conflicting() {
        let what = if first == "base" { "base = false" } else { first };
        return Err(cx.error(&format!("{key}.{second}"), format!("cannot be given with {what}")));
    }
    // Lengths and numbers.
    for (name, value) in g.lamp.lengths_mm() {
        if let Some(value) = value {
            let k = format!("{key}.{name}");
            match name {
                // Zero or negative values of these are the lamp's to judge: its message names the limit.
                "leg_length_mm" | "bend_radius_mm" | "bridge_height_mm" | "bridge_bend_radius_mm" => {
                    finite(cx, &k, &[value])?
                }
                _ => positive(cx, &k, value)?,
            }
        }
    }
    if let Some(gap) = g.lamp.base_gap_mm {
        positive(cx, &format!("{key}.base_gap_mm"), gap)?;
    }
    for (name, value) in [("t_number", g.lamp.t_number), ("turns", g.lamp.turns)] {
        if let Some(value) = value {
            positive(cx, &format!("{key}.{name}"), value)?;
        }
    }
    if let Some(n) = g.lamp.segments_around {
        if !(3..=MAX_SEGMENTS_AROUND).contains(&n) {
            return Err(cx.error(
                &format!("{key}.segments_around"),
                format!("must be between 3 and {MAX_SEGMENTS_AROUND}, got {n}"),
            ));
        }
    }
    if let Some(n) = g.lamp.segments_along {
        at_least(cx, &format!("{key}.segments_along"), n, 1)?;
    }
    // The primitives' sizes and counts.
    let required: &[(&str, bool)] = match g.kind {
        Rectangle => &[("width_m", g.width_m.is_some()), ("height_m", g.height_m.is_some())],
        Disk | Sphere => &[("radius_m", g.radius_m.is_some())],
        Box => &[("size_m", g.size_m.is_some())],
        Cylinder => &[("radius_m", g.radius_m.is_some()), ("length_m", g.length_m.is_some())],
        Spiral | UTube | Straight | Globe => &[],
    };
    if let Some((name, _)) = required.iter().find(|(_, given)| !given) {
        return Err(cx.error(key, format!("a {} generator needs {name}", g.kind.name())));
    }
    for (name, value) in
        [("width_m", g.width_m), ("height_m", g.height_m), ("radius_m", g.radius_m), ("length_m", g.length_m)]
    {
        if let Some(value) = value {
            positive(cx, &format!("{key}.{name}"), value)?;
        }
    }
    if let Some(size) = g.size_m {
        for (i, s) in size.iter().enumerate() {
            positive(cx, &format!("{key}.size_m[{i}]"), *s)?;
        }
    }
    for (name, value, least) in [
        ("nx", g.nx, 1),
        ("ny", g.ny, 1),
        ("rings", g.rings, 1),
        ("segments", g.segments, 3),
        ("subdivisions", g.subdivisions, 1),
    ] {
        if let Some(value) = value {
            at_least(cx, &format!("{key}.{name}"), value, least)?;
        }
    }
    if let Some(cells) = g.cells {
        for (i, c) in cells.iter().enumerate() {
            at_least(cx, &format!("{key}.cells[{i}]"), *c, 1)?;
        }
    }
    match generator_cells(g) {
        Some(Some(n)) if n > MAX_GENERATED_CELLS => {
            Err(cx.error(key, format!("asks for {n} cells, more than the {MAX_GENERATED_CELLS} a generator may make")))
        }
        Some(None) => {
            Err(cx.error(key, format!("asks for more cells than the {MAX_GENERATED_CELLS} a generator may make")))
        }
        _ => Ok(()),
    }
}

/// Cells a primitive generator makes (`Some(None)` past `usize`), or `None` for a lamp's.
fn generator_cells(g: &RawGenerator) -> Option<Option<usize>> {
    use GeneratorKind::*;
    match g.kind {
        Rectangle => Some(g.nx.unwrap_or(1).checked_mul(g.ny.unwrap_or(1))),
        Disk => Some(g.rings.unwrap_or(1).checked_mul(g.segments.unwrap_or(DEFAULT_SEGMENTS))),
        Sphere => Some(g.subdivisions.unwrap_or(DEFAULT_SUBDIVISIONS).checked_pow(2).and_then(|n| n.checked_mul(20))),
        Box => {
            let [i, j, k] = g.cells.unwrap_or([1; 3]);
            Some((|| i.checked_mul(j)?.checked_add(j.checked_mul(k)?)?.checked_add(k.checked_mul(i)?)?.checked_mul(2))())
        }
        Cylinder => Some(g.segments.unwrap_or(DEFAULT_SEGMENTS).checked_mul(g.rings.unwrap_or(1).saturating_add(2))),
        Spiral | UTube | Straight | Globe => None,
    }
}

fn check_point_source(source: &RawPointSource, key: &str, cx: &Context) -> Result<()> {
    not_empty(cx, &format!("{key}.name"), &source.name)?;
    finite(cx, &format!("{key}.position_m"), &source.position_m)?;
    finite(cx, &format!("{key}.rotate_deg"), &source.rotate_deg)?;
    match (source.intensity_cd, &source.photometry) {
        (Some(_), Some(_)) => {
            return Err(cx.error(&format!("{key}.photometry"), "give either intensity_cd or photometry, not both"))
        }
        (None, None) => {
            return Err(cx.error(key, format!("give intensity_cd (a uniform source) or photometry ({FORMATS})")))
        }
        (Some(intensity), None) => {
            positive(cx, &format!("{key}.intensity_cd"), intensity)?;
            if source.flux_lm.is_some() {
                return Err(cx.error(
                    &format!("{key}.flux_lm"),
                    "rescales a photometry file; a uniform source of flux Φ has intensity_cd = Φ / (4π)",
                ));
            }
        }
        (None, Some(file)) => {
            let k = format!("{key}.photometry");
            not_empty(cx, &k, file)?;
            if PhotometryFormat::of(std::path::Path::new(file)).is_none() {
                return Err(cx.error(&k, format!("expected {FORMATS}, got {file:?}")));
            }
        }
    }
    if let Some(flux) = source.flux_lm {
        positive(cx, &format!("{key}.flux_lm"), flux)?;
    }
    Ok(())
}

fn check_receiver(r: &RawReceiver, key: &str, cx: &Context) -> Result<()> {
    use ReceiverKind::*;
    not_empty(cx, &format!("{key}.name"), &r.name)?;
    let shape = r.shape();
    let options: [(&str, bool, &[ReceiverKind]); 15] = [
        ("centre_m", r.centre_m.is_some(), &[Grid, Sphere]),
        ("normal", r.normal.is_some(), &[Grid]),
        ("u_axis", r.u_axis.is_some(), &[Grid]),
        ("size_m", r.size_m.is_some(), &[Grid]),
        ("cells", r.cells.is_some(), &[Grid]),
        ("spacing_m", r.spacing_m.is_some(), &[Grid]),
        ("mesh", shape.mesh.is_some(), &[Mesh]),
        ("generator", shape.generator.is_some(), &[Mesh]),
        ("transform", shape.transform.is_some(), &[Mesh]),
        ("unit", shape.unit.is_some(), &[Mesh]),
        ("flip", r.flip.is_some(), &[Mesh]),
        ("radius_m", r.radius_m.is_some(), &[Sphere]),
        ("subdivisions", r.subdivisions.is_some(), &[Sphere]),
        ("quantity", r.quantity.is_some(), &[Grid]),
        ("facing", r.facing.is_some(), &[Grid]),
    ];
    let kind_name = |k: ReceiverKind| match k {
        Grid => "grid",
        Mesh => "mesh",
        Sphere => "sphere",
    };
    for (name, given, kinds) in options {
        if given && !kinds.contains(&r.kind) {
            let names: Vec<&str> = kinds.iter().map(|&k| kind_name(k)).collect();
            return Err(cx.error(
                &format!("{key}.{name}"),
                format!("does not apply to a {} receiver (only to {})", kind_name(r.kind), names.join(", ")),
            ));
        }
    }
    if let Some(centre) = r.centre_m {
        finite(cx, &format!("{key}.centre_m"), &centre)?;
    }
    receiver_quantity(r, key, cx)?;
    match r.kind {
        Grid => {
            let Some(size) = r.size_m else {
                return Err(cx.error(key, "a grid receiver needs size_m = [width, height]"));
            };
            for (i, s) in size.iter().enumerate() {
                positive(cx, &format!("{key}.size_m[{i}]"), *s)?;
            }
            if let Some(normal) = r.normal {
                finite(cx, &format!("{key}.normal"), &normal)?;
            }
            if let Some(u) = r.u_axis {
                finite(cx, &format!("{key}.u_axis"), &u)?;
            }
            if let Err(message) = grid_frame(r.normal, r.u_axis) {
                let at = if r.u_axis.is_some() { "u_axis" } else { "normal" };
                return Err(cx.error(&format!("{key}.{at}"), message));
            }
            if r.cells.is_some() && r.spacing_m.is_some() {
                return Err(cx.error(&format!("{key}.spacing_m"), "cannot be given with cells"));
            }
            if let Some(cells) = r.cells {
                for (i, c) in cells.iter().enumerate() {
                    at_least(cx, &format!("{key}.cells[{i}]"), *c, 1)?;
                }
            }
            if let Some(spacing) = r.spacing_m {
                positive(cx, &format!("{key}.spacing_m"), spacing)?;
            }
            let [nx, ny] = grid_cells(size, r.cells, r.spacing_m);
            if nx.saturating_mul(ny) > MAX_RECEIVER_POINTS {
                let at = if r.cells.is_some() { "cells" } else { "spacing_m" };
                return Err(cx.error(
                    &format!("{key}.{at}"),
                    format!("asks for {nx} × {ny} points, more than the {MAX_RECEIVER_POINTS} a receiver may have"),
                ));
            }
        }
        Mesh => check_shape(shape, key, cx)?,
        Sphere => {
            let Some(radius) = r.radius_m else {
                return Err(cx.error(key, "a sphere receiver needs radius_m"));
            };
            positive(cx, &format!("{key}.radius_m"), radius)?;
            let n = r.subdivisions.unwrap_or(DEFAULT_RECEIVER_SUBDIVISIONS);
            at_least(cx, &format!("{key}.subdivisions"), n, 1)?;
            if n.checked_pow(2).and_then(|n2| n2.checked_mul(20)).map_or(true, |t| t > MAX_RECEIVER_POINTS) {
                return Err(cx.error(
                    &format!("{key}.subdivisions"),
                    format!("{n} gives more than the {MAX_RECEIVER_POINTS} points a receiver may have"),
                ));
            }
        }
    }
    Ok(())
}

/// A scene's emission is all photometric or all radiometric; point sources are photometric.
fn check_emission_kind(scene: &RawScene, cx: &Context) -> Result<()> {
    let mut photometric = None;
    let mut radiometric = None;
    for (i, surface) in scene.surface.iter().enumerate() {
        for (name, _, is_radiometric) in surface.emit.iter().flat_map(|e| e.given()) {
            let slot = if is_radiometric { &mut radiometric } else { &mut photometric };
            slot.get_or_insert(format!("surface[{i}].emit.{name}"));
        }
    }
    if let Some(source) = scene.point_source.first() {
        let name = if source.intensity_cd.is_some() { "intensity_cd" } else { "photometry" };
        photometric.get_or_insert(format!("point_source[0].{name}"));
    }
    if let Some(k) = scene.luminaire_array.iter().position(|a| a.photometry.is_some()) {
        photometric.get_or_insert(format!("luminaire_array[{k}].photometry"));
    }
    if !scene.ray_source.is_empty() {
        photometric.get_or_insert("ray_source[0].file".to_string());
    }
    match (photometric, radiometric) {
        (Some(photometric), Some(radiometric)) => Err(cx.error(
            &radiometric,
            format!(
                "radiometric emission (W) mixed with photometric {photometric}{}: a scene is either \
                 photometric or radiometric",
                cx.line_note(&photometric)
            ),
        )),
        _ => Ok(()),
    }
}

/// A step (degrees) that divides `range` into a whole number of at most 10⁵ steps.
fn divides(step: f64, range: f64) -> bool {
    let n = range / step;
    step > 0.0 && n.is_finite() && (n - n.round()).abs() <= 1e-9 * n.max(1.0) && n.round() <= 1e5
}

fn check_analysis(a: &AnalysisOptions, cx: &Context) -> Result<()> {
    if !divides(a.c_step_deg, 360.0) {
        return Err(cx.error(
            "analysis.c_step_deg",
            format!("must divide 360° (into at most 100000 steps), got {}", a.c_step_deg),
        ));
    }
    if !divides(a.gamma_step_deg, 180.0) {
        return Err(cx.error(
            "analysis.gamma_step_deg",
            format!("must divide 180° (into at most 100000 steps), got {}", a.gamma_step_deg),
        ));
    }
    if !(1..=MAX_RESOLUTION).contains(&a.resolution) {
        return Err(
            cx.error("analysis.resolution", format!("must be between 1 and {MAX_RESOLUTION}, got {}", a.resolution))
        );
    }
    if lampyr::lighting::check_tolerance(a.tolerance).is_err() {
        return Err(cx.error(
            "analysis.tolerance",
            format!("must be a relative error in (0, 0.5] (1e-3 is 0.1 %), got {}", a.tolerance),
        ));
    }
    if !(a.maintenance_factor > 0.0 && a.maintenance_factor <= 1.0) {
        return Err(
            cx.error("analysis.maintenance_factor", format!("must lie in (0, 1], got {}", a.maintenance_factor))
        );
    }
    if !(1..=MAX_RAYS_PER_PATCH).contains(&a.rays_per_patch) {
        return Err(cx.error(
            "analysis.rays_per_patch",
            format!("must be between 1 and {MAX_RAYS_PER_PATCH}, got {}", a.rays_per_patch),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use crate::scene_file::SceneFile;
    use lampyr::Error;

    /// Four lines: a surface that emits, for snippets that test something else.
    const EMITTER: &str =
        "[[surface]]\nname = \"e\"\ngenerator = { kind = \"disk\", radius_m = 1 }\nemit = { flux_lm = 1 }\n";

    /// The error parsing `text` gives, as (line, key, message).
    fn error(text: &str) -> (Option<usize>, String, String) {
        match SceneFile::parse(text, "scene.toml").expect_err("the snippet is refused") {
            Error::Scene { path, line, key, message } => {
                assert_eq!(path, std::path::Path::new("scene.toml"));
                (line, key, message)
            }
            other => panic!("not a scene error: {other}"),
        }
    }

    #[test]
    fn negative_flux_names_its_line_and_key() {
        let text = format!("{EMITTER}\n[[surface]]\nname = \"b\"\ngenerator = {{ kind = \"disk\", radius_m = 1 }}\n[surface.emit]\nflux_lm = -3\n");
        let err = SceneFile::parse(&text, "scene.toml").unwrap_err().to_string();
        assert_eq!(err, "scene.toml:10: surface[1].emit.flux_lm: must be positive, got -3");
    }

    #[test]
    fn reflectance_and_transmittance_may_not_sum_above_one() {
        let text = format!("{EMITTER}reflectance = 0.7\ntransmittance = 0.5\n");
        let (line, key, message) = error(&text);
        assert_eq!((line, key.as_str()), (Some(6), "surface[0].transmittance"));
        assert!(message.contains("0.7 + 0.5 = 1.2"), "{message}");
        // In a part, the surface's value counts where the part gives none.
        let text = format!("{EMITTER}reflectance = 0.7\n[[surface.part]]\nobject = \"disk\"\ntransmittance = 0.4\n");
        assert_eq!(error(&text).0, Some(8));
        assert_eq!(error(&text).1, "surface[0].part[0].transmittance");
        let (line, key, message) = error(&format!("{EMITTER}reflectance = 1.5\n"));
        assert_eq!(
            (line, key.as_str(), message.as_str()),
            (Some(5), "surface[0].reflectance", "must be between 0 and 1, got 1.5")
        );
    }

    #[test]
    fn unknown_and_misspelt_keys_are_refused_where_they_are() {
        let (line, key, message) = error(&format!("{EMITTER}\n[analysis]\nintensity = true\nc_stepdeg = 5\n"));
        assert_eq!((line, key.as_str()), (Some(8), "analysis.c_stepdeg"));
        assert!(message.starts_with("unknown field `c_stepdeg`, expected one of"), "{message}");
        let text =
            "[[surface]]\nname = \"s\"\ngenerator = { kind = \"spiral\", pich_mm = 25 }\nemit = { flux_lm = 1 }\n";
        let (line, key, _) = error(text);
        assert_eq!((line, key.as_str()), (Some(3), "surface[0].generator.pich_mm"));
        let (line, key, _) = error(&format!("{EMITTER}emit_object = [\"disk\"]\n"));
        assert_eq!((line, key.as_str()), (Some(5), "surface[0].emit_object"));
        let (line, key, _) = error(&format!("{EMITTER}[[recever]]\nname = \"r\"\n"));
        assert_eq!((line, key.as_str()), (Some(5), "recever"));
    }

    #[test]
    fn wrong_types_missing_keys_and_bad_syntax_are_located() {
        let (line, key, message) = error(&format!("{EMITTER}reflectance = \"high\"\n"));
        assert_eq!((line, key.as_str()), (Some(5), "surface[0].reflectance"));
        assert!(message.contains("expected f64"), "{message}");
        let (line, key, message) = error(&format!("{EMITTER}\n[[receiver]]\nkind = \"grid\"\nsize_m = [1, 1]\n"));
        assert_eq!((line, key.as_str(), message.as_str()), (Some(6), "receiver[0]", "missing field `name`"));
        let (line, key, _) = error(&format!("{EMITTER}transform = {{ rotate_deg = [1, 2] }}\n"));
        assert_eq!((line, key.as_str()), (Some(5), "surface[0].transform.rotate_deg"));
        let (line, _, message) = error(&format!("{EMITTER}reflectance = = 0.5\n"));
        assert_eq!(line, Some(5), "{message}");
        let (line, key, message) = error(&format!("{EMITTER}\n[settings]\nseed = -1\n"));
        assert_eq!((line, key.as_str()), (Some(7), "settings.seed"));
        assert!(message.contains("u64"), "{message}");
        let (line, key, _) = error(&format!("{EMITTER}unit = \"km\"\n"));
        assert_eq!((line, key.as_str()), (Some(5), "surface[0].unit"));
        let (line, key, _) = error(&format!("{EMITTER}\n[analysis]\nilluminance_method = \"radiosity\"\n"));
        assert_eq!((line, key.as_str()), (Some(7), "analysis.illuminance_method"));
    }

    #[test]
    fn a_lamp_option_of_the_wrong_type_is_located_at_its_own_key() {
        let text = "[[surface]]\nname = \"s\"\ngenerator = { kind = \"spiral\",\n  turns = 3,\n  pitch_mm = \"wide\" }\nemit = { flux_lm = 1 }\n";
        let (line, key, message) = error(text);
        assert_eq!((line, key.as_str()), (Some(5), "surface[0].generator.pitch_mm"));
        assert!(message.contains("expected f64"), "{message}");
        let text = "[[surface]]\nname = \"s\"\ngenerator = { kind = \"spiral\", winding = \"triple\" }\nemit = { flux_lm = 1 }\n";
        let (line, key, message) = error(text);
        assert_eq!((line, key.as_str()), (Some(3), "surface[0].generator.winding"));
        assert!(message.contains("winding must be \"single\" or \"double\""), "{message}");
    }

    #[test]
    fn a_shape_needs_exactly_one_of_mesh_and_generator() {
        let text = "[[surface]]\nname = \"s\"\nmesh = \"a.obj\"\ngenerator = { kind = \"disk\", radius_m = 1 }\nemit = { flux_lm = 1 }\n";
        let (line, key, message) = error(text);
        assert_eq!((line, key.as_str()), (Some(4), "surface[0].generator"));
        assert_eq!(message, "give either mesh or generator, not both (mesh (line 3))");
        let text = format!("{EMITTER}\n[[surface]]\nname = \"s\"\nreflectance = 0.5\n");
        let (line, key, _) = error(&text);
        assert_eq!((line, key.as_str()), (Some(6), "surface[1]"));
        let text = format!("{EMITTER}\n[[receiver]]\nname = \"r\"\nkind = \"mesh\"\n");
        assert_eq!(error(&text).1, "receiver[0]");
        let text = format!("{EMITTER}unit = \"mm\"\n");
        assert_eq!(error(&text).1, "surface[0].unit");
    }

    #[test]
    fn photometric_and_radiometric_emission_do_not_mix() {
        let text = format!("{EMITTER}\n[[surface]]\nname = \"b\"\ngenerator = {{ kind = \"disk\", radius_m = 1 }}\nemit = {{ flux_w = 2 }}\n");
        let err = SceneFile::parse(&text, "scene.toml").unwrap_err().to_string();
        assert_eq!(
            err,
            "scene.toml:9: surface[1].emit.flux_w: radiometric emission (W) mixed with photometric \
             surface[0].emit.flux_lm (line 4): a scene is either photometric or radiometric"
        );
        let text = "[[surface]]\nname = \"b\"\ngenerator = { kind = \"disk\", radius_m = 1 }\nemit = { radiance_w_m2_sr = 2 }\n\
                    [[point_source]]\nname = \"p\"\nposition_m = [0, 0, 1]\nintensity_cd = 5\n";
        let (line, key, message) = error(text);
        assert_eq!((line, key.as_str()), (Some(4), "surface[0].emit.radiance_w_m2_sr"));
        assert!(message.contains("point_source[0].intensity_cd (line 8)"), "{message}");
    }

    #[test]
    fn emission_takes_exactly_one_key_and_something_must_emit() {
        let text = "[[surface]]\nname = \"s\"\ngenerator = { kind = \"disk\", radius_m = 1 }\nemit = { flux_lm = 1, luminance_cd_m2 = 3 }\n";
        let (line, key, message) = error(text);
        assert_eq!((line, key.as_str()), (Some(4), "surface[0].emit.luminance_cd_m2"));
        assert_eq!(message, "give one emission key, not both flux_lm and luminance_cd_m2");
        assert_eq!(
            error("[[surface]]\nname = \"s\"\ngenerator = { kind = \"disk\", radius_m = 1 }\nemit = {}\n").1,
            "surface[0].emit"
        );
        let err = SceneFile::parse(
            "[[surface]]\nname = \"s\"\ngenerator = { kind = \"disk\", radius_m = 1 }\n",
            "scene.toml",
        )
        .unwrap_err()
        .to_string();
        assert_eq!(err, "scene.toml: nothing emits: give a surface an emit table, or add a point_source");
        let (_, key, _) = error(
            "[[surface]]\nname = \"s\"\ngenerator = { kind = \"disk\", radius_m = 1 }\nemit_objects = [\"disk\"]\n",
        );
        assert_eq!(key, "surface[0].emit_objects");
    }

    #[test]
    fn keys_of_another_kind_are_refused() {
        let text =
            "[[surface]]\nname = \"g\"\ngenerator = { kind = \"globe\", pitch_mm = 25 }\nemit = { flux_lm = 1 }\n";
        let (line, key, message) = error(text);
        assert_eq!((line, key.as_str()), (Some(3), "surface[0].generator.pitch_mm"));
        assert_eq!(message, "does not apply to a globe generator (only to spiral)");
        let (_, key, message) =
            error(&format!("{EMITTER}\n[[receiver]]\nname = \"r\"\nkind = \"grid\"\nsize_m = [1, 1]\nradius_m = 2\n"));
        assert_eq!(key, "receiver[0].radius_m");
        assert_eq!(message, "does not apply to a grid receiver (only to sphere)");
        let text = "[[surface]]\nname = \"s\"\ngenerator = { kind = \"spiral\", tube_diameter_mm = 9, t_number = 3 }\nemit = { flux_lm = 1 }\n";
        assert_eq!(error(text).1, "surface[0].generator.t_number");
        let text =
            "[[surface]]\nname = \"s\"\ngenerator = { kind = \"rectangle\", width_m = 1 }\nemit = { flux_lm = 1 }\n";
        let (_, key, message) = error(text);
        assert_eq!((key.as_str(), message.as_str()), ("surface[0].generator", "a rectangle generator needs height_m"));
        let text = "[[surface]]\nname = \"s\"\ngenerator = { kind = \"rectangle\", width_m = 1, height_m = 1, nx = 100000, ny = 1000 }\nemit = { flux_lm = 1 }\n";
        assert!(error(text).2.contains("100000000 cells"));
        let text =
            "[[surface]]\nname = \"s\"\ngenerator = { kind = \"box\", size_m = [1, 0, 1] }\nemit = { flux_lm = 1 }\n";
        assert_eq!(error(text).1, "surface[0].generator.size_m[1]");
    }

    #[test]
    fn names_are_unique_and_receivers_checked() {
        let text = format!("{EMITTER}\n[[surface]]\nname = \"e\"\nmesh = \"x.obj\"\n");
        let (line, key, message) = error(&text);
        assert_eq!((line, key.as_str()), (Some(7), "surface[1].name"));
        assert_eq!(message, "\"e\" is already the name of surface[0] (line 2)");
        let grid =
            |extra: &str| format!("{EMITTER}\n[[receiver]]\nname = \"r\"\nkind = \"grid\"\nsize_m = [2, 1]\n{extra}");
        assert_eq!(error(&grid("normal = [0, 0, 0]\n")).1, "receiver[0].normal");
        assert_eq!(error(&grid("u_axis = [0, 0, 2]\n")).1, "receiver[0].u_axis");
        assert_eq!(error(&grid("cells = [2, 2]\nspacing_m = 0.1\n")).1, "receiver[0].spacing_m");
        assert_eq!(error(&grid("cells = [0, 2]\n")).1, "receiver[0].cells[0]");
        let (line, key, _) = error(&grid("spacing_m = 0.00001\n"));
        assert_eq!((line, key.as_str()), (Some(10), "receiver[0].spacing_m"));
        let text = format!("{EMITTER}\n[[receiver]]\nname = \"s\"\nkind = \"sphere\"\n");
        assert_eq!(error(&text).2, "a sphere receiver needs radius_m");
        let text = format!("{EMITTER}\n[[point_source]]\nname = \"p\"\nposition_m = [0, 0, 1]\nintensity_cd = 5\nphotometry = \"a.ies\"\n");
        assert_eq!(error(&text).1, "point_source[0].photometry");
        let text =
            format!("{EMITTER}\n[[point_source]]\nname = \"p\"\nposition_m = [0, 0, 1]\nphotometry = \"a.txt\"\n");
        assert_eq!(error(&text).1, "point_source[0].photometry");
        let text = format!(
            "{EMITTER}\n[[point_source]]\nname = \"p\"\nposition_m = [0, 0, 1]\nintensity_cd = 5\nflux_lm = 3\n"
        );
        assert_eq!(error(&text).1, "point_source[0].flux_lm");
    }

    #[test]
    fn analysis_steps_must_divide_their_ranges() {
        let (line, key, message) = error(&format!("{EMITTER}\n[analysis]\nc_step_deg = 7\n"));
        assert_eq!((line, key.as_str()), (Some(7), "analysis.c_step_deg"));
        assert!(message.starts_with("must divide 360°"), "{message}");
        assert_eq!(error(&format!("{EMITTER}\n[analysis]\ngamma_step_deg = 0\n")).1, "analysis.gamma_step_deg");
        assert_eq!(error(&format!("{EMITTER}\n[analysis]\nresolution = 0\n")).1, "analysis.resolution");
        for bad in ["0", "0.6", "-1e-3", "nan"] {
            let (_, key, message) = error(&format!("{EMITTER}\n[analysis]\ntolerance = {bad}\n"));
            assert_eq!(key, "analysis.tolerance", "{message}");
            assert!(message.contains("(0, 0.5]"), "{message}");
        }
        assert_eq!(error(&format!("{EMITTER}\n[analysis]\nrays_per_patch = 0\n")).1, "analysis.rays_per_patch");
        assert!(SceneFile::parse(
            &format!("{EMITTER}\n[analysis]\nc_step_deg = 2.5\ngamma_step_deg = 0.5\n"),
            "s.toml"
        )
        .is_ok());
    }
}
