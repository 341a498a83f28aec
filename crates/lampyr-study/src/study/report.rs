//! `report.json`: every number of a study, with its unit in its key (`flux_lm`, `illuminance_lx`;
//! `flux_w`, `irradiance_w_m2` in radiometric studies), the inputs echoed, the version, the method
//! and the timings.

use serde_json::{json, Map, Value};

use super::Study;

/// The version of this file's layout, in its key `report_format`: what `report.html` is built
/// from (`lampyr report DIR`) checks it.
pub const REPORT_FORMAT: u64 = 2;

/// Unit suffixes of a study's keys.
#[derive(Clone, Copy, Debug)]
pub struct Units {
    pub flux: &'static str,
    pub illuminance: &'static str,
    pub intensity: &'static str,
    pub exitance: &'static str,
    pub luminance: &'static str,
}

impl Units {
    pub fn of(radiometric: bool) -> Units {
        if radiometric {
            Units { flux: "w", illuminance: "w_m2", intensity: "w_sr", exitance: "w_m2", luminance: "w_m2_sr" }
        } else {
            Units { flux: "lm", illuminance: "lx", intensity: "cd", exitance: "lm_m2", luminance: "cd_m2" }
        }
    }
    /// The name of the illuminance quantity: "illuminance" or "irradiance".
    pub fn illuminance_name(&self) -> &'static str {
        if self.flux == "w" {
            "irradiance"
        } else {
            "illuminance"
        }
    }
}

/// A fraction as a percentage with `decimals` decimals and " %" ("12.5 %"); what rounds to zero
/// prints as "0.000 %", never "-0.000 %".
pub fn percent(fraction: f64, decimals: usize) -> String {
    let text = format!("{:.*}", decimals, 100.0 * fraction);
    let zero = text.trim_start_matches('-').chars().all(|c| c == '0' || c == '.');
    format!("{} %", if zero { text.trim_start_matches('-') } else { &text })
}

/// Finite numbers as numbers (a negative zero as 0), others as null (JSON has no NaN).
fn num(v: f64) -> Value {
    if v.is_finite() {
        json!(v + 0.0)
    } else {
        Value::Null
    }
}

/// The report of `study`; `files` are the names of the files written beside it.
pub fn report(study: &Study, files: &[String]) -> Value {
    let u = Units::of(study.setup.radiometric);
    let k = |base: &str, unit: &str| format!("{base}_{unit}");
    let mut root = Map::new();
    root.insert("lampyr_version".into(), json!(env!("CARGO_PKG_VERSION")));
    // The layout of this file, which `report.html` is built from (lampyr report DIR).
    root.insert("report_format".into(), json!(REPORT_FORMAT));
    root.insert(
        "scene".into(),
        json!(study.setup.source.as_ref().map_or("built-in default scene".to_string(), |p| p.display().to_string())),
    );
    root.insert("units".into(), json!(if study.setup.radiometric { "radiometric" } else { "photometric" }));
    root.insert(
        "method".into(),
        json!({
            "illuminance": study.params.method.name(),
            "illuminance_used": {
                "method": study.method_used.name(),
                "points": study.receivers.iter().map(|r| r.illuminance.len()).sum::<usize>(),
            },
            "resolution": study.params.resolution,
            "tolerance": study.params.tolerance,
            "rays_per_patch": study.setup.analysis.rays_per_patch,
            "seed": study.setup.seed,
            "light": if study.interreflection.is_some() {
                "direct light of the lamp (after interreflection within the lamp) and point sources, plus the light of every surface after interreflection between all of them"
            } else {
                "direct light of the lamp (after interreflection within the lamp) and point sources; other surfaces block"
            },
        }),
    );

    // Inputs echoed.
    let surfaces: Vec<Value> = study
        .setup
        .surfaces
        .iter()
        .map(|s| {
            let mut m = Map::new();
            m.insert("name".into(), json!(s.name));
            m.insert("triangles".into(), json!(s.mesh.len()));
            m.insert("area_m2".into(), num(s.mesh.area()));
            m.insert("emitting_area_m2".into(), num(s.emitting_area_m2()));
            if let Some(lamp) = &s.lamp {
                m.insert("lamp_kind".into(), json!(lamp.kind()));
            }
            if let Some(e) = s.emission {
                let (key, value) = match e {
                    crate::scene_file::Emission::Flux(v) => (k("flux", u.flux), v),
                    crate::scene_file::Emission::Exitance(v) => (k("exitance", u.exitance), v),
                    crate::scene_file::Emission::Luminance(v) => (k("luminance", u.luminance), v),
                };
                m.insert("emit".into(), json!({ key: value }));
            }
            let mean = |v: &[f64]| if v.is_empty() { 0.0 } else { v.iter().sum::<f64>() / v.len() as f64 };
            m.insert("reflectance_mean".into(), num(mean(&s.reflectance)));
            m.insert("transmittance_mean".into(), num(mean(&s.transmittance)));
            m.insert("patch_size_m".into(), s.patch_size_m.map_or(Value::Null, num));
            Value::Object(m)
        })
        .collect();
    let point_sources: Vec<Value> = study
        .setup
        .point_sources
        .iter()
        .map(|p| {
            json!({
                "name": p.name,
                "position_m": [p.position.x, p.position.y, p.position.z],
                k("flux", u.flux): num(p.distribution.total_flux()),
                k("max_intensity", u.intensity): num(p.distribution.max_intensity()),
            })
        })
        .collect();
    let ray_sources: Vec<Value> = study
        .setup
        .ray_sources
        .iter()
        .map(|r| {
            json!({
                "name": r.name,
                "file": r.file.display().to_string(),
                "rays": r.rays.origins.len(),
                k("flux", u.flux): num(r.rays.total_flux()),
            })
        })
        .collect();
    let mut inputs = json!({ "surfaces": surfaces, "point_sources": point_sources, "ray_sources": ray_sources });
    if let Some(r) = &study.setup.room {
        let room = &r.room;
        inputs["room"] = json!({
            "size_m": [num(room.length), num(room.width), num(room.height)],
            "origin_m": r.origin.to_array().map(num),
            "ceiling_reflectance": num(room.ceiling_reflectance),
            "wall_reflectance": num(room.wall_reflectance),
            "floor_reflectance": num(room.floor_reflectance),
            "openings": room.openings.len(),
        });
    }
    root.insert("inputs".into(), inputs);

    // The lamp.
    if let Some(lamp) = &study.lamp {
        let mut m = Map::new();
        m.insert("surfaces".into(), json!(lamp.surfaces));
        m.insert("triangles".into(), json!(lamp.mesh.len()));
        m.insert(k("flux", u.flux), num(lamp.flux));
        m.insert("emitting_area_m2".into(), num(lamp.emitting_area));
        if lamp.emitting_area > 0.0 {
            let exitance = lamp.flux / lamp.emitting_area;
            m.insert(k("mean_exitance", u.exitance), num(exitance));
            m.insert(k("mean_luminance", u.luminance), num(exitance / std::f64::consts::PI));
        }
        match &lamp.interception {
            Some(i) => {
                m.insert("self_interception".into(), num(i.self_interception));
                m.insert("geometric_escape_efficiency".into(), num(i.geometric_escape_efficiency));
                m.insert("escape_efficiency".into(), num(i.escape_efficiency));
                m.insert(k("escaped_flux", u.flux), num(i.escaped_flux));
                m.insert(k("absorbed_flux", u.flux), num(i.emitted_flux - i.escaped_flux));
                m.insert("patches".into(), json!(i.patch_area.len()));
                m.insert("rays".into(), json!(i.rays));
                m.insert("radiosity_iterations".into(), json!(i.iterations));
                m.insert("radiosity_relative_change".into(), num(i.residual));
            }
            None => {
                m.insert("self_interception".into(), Value::Null);
                m.insert("escape_efficiency".into(), Value::Null);
            }
        }
        root.insert("lamp".into(), Value::Object(m));
    }

    // The intensity distribution.
    if let Some(i) = &study.intensity {
        let d = &i.distribution;
        let escaped = study.lamp.as_ref().map_or(0.0, |l| l.escaped_flux());
        root.insert(
            "intensity".into(),
            json!({
                "frame": "C = 0 along +x, C = 90 along +y, gamma = 0 along -z (down)",
                "c_step_deg": study.setup.analysis.c_step_deg,
                "gamma_step_deg": study.setup.analysis.gamma_step_deg,
                k("max", u.intensity): num(d.max_intensity()),
                k("nadir", u.intensity): num(d.intensity_at(0.0, 0.0)),
                k("horizontal_c0", u.intensity): num(d.intensity_at(0.0, 90.0)),
                k("zenith", u.intensity): num(d.intensity_at(0.0, 180.0)),
                k("flux", u.flux): num(i.flux),
                "flux_over_escaped_flux": num(if escaped > 0.0 { i.flux / escaped } else { f64::NAN }),
                "downward_fraction": num(d.downward_fraction()),
            }),
        );
    }

    // Near field against far field.
    if let Some(d) = &study.distance {
        let curves: Vec<Value> = d
            .curves
            .iter()
            .map(|c| {
                json!({
                    "c_deg": c.c_deg,
                    "gamma_deg": c.gamma_deg,
                    k("intensity", u.intensity): num(c.intensity_cd),
                    "photometric_distance_m": c.photometric_distance_m.map_or(Value::Null, num),
                    "dark": c.dark,
                    "distance_m": c.distance_m,
                    k("near_field", u.illuminance): c.near_field_lx,
                    k("far_field", u.illuminance): c.far_field_lx,
                })
            })
            .collect();
        root.insert(
            "photometric_distance".into(),
            json!({
                "tolerance": d.tolerance,
                "distance_m": d.photometric_distance_m.map_or(Value::Null, num),
                "worst_direction": d.worst_direction().map_or(Value::Null, |c| json!({
                    "c_deg": c.c_deg,
                    "gamma_deg": c.gamma_deg,
                })),
                "range_m": d.range_m().map_or(Value::Null, |(low, high)| json!([num(low), num(high)])),
                "directions": curves,
            }),
        );
    }

    // Receivers.
    let mf = study.setup.analysis.maintenance_factor;
    let receivers: Vec<Value> = study
        .receivers
        .iter()
        .zip(&study.setup.receivers)
        .map(|(r, setup)| {
            let mut v = json!({
                "name": r.name,
                "kind": format!("{:?}", r.kind).to_lowercase(),
                "quantity": setup.quantity.name(),
                "facing": setup.quantity.facing().map(|f| f.to_array().map(num)),
                "points": r.illuminance.len(),
                // Where a grid lies: its centre, its sides along u and v, its cells and normal.
                "grid": setup.grid.as_ref().map(|g| json!({
                    "centre_m": g.centre.to_array().map(num),
                    "size_m": g.size_m.map(num),
                    "cells": [g.nx, g.ny],
                    "normal": g.normal().to_array().map(num),
                })),
                "area_m2": num(r.areas.iter().sum()),
                k("flux", u.flux): num(r.flux),
                k(u.illuminance_name(), u.illuminance): { "min": num(r.min), "mean": num(r.mean), "max": num(r.max) },
                "uniformity": num(r.uniformity),
                // E_min / E_max (0 where nothing is lit).
                "min_over_max": num(if r.max > 0.0 { r.min / r.max } else { 0.0 }),
                "utilisation": num(r.utilisation),
                "interreflection": r.direct.is_some(),
                "maintained": {
                    "maintenance_factor": study.setup.analysis.maintenance_factor,
                    k(u.illuminance_name(), u.illuminance): {
                        "min": num(mf * r.min), "mean": num(mf * r.mean), "max": num(mf * r.max)
                    },
                },
            });
            // Σ E A is a flux only for a plane's own illuminance.
            let planar = setup.quantity == lampyr::lighting::Quantity::Planar;
            if !planar {
                v[k("flux", u.flux)] = Value::Null;
                v["utilisation"] = Value::Null;
            }
            v["requirement"] = match &setup.requirement {
                Some(req) => {
                    super::requirement::to_json(&super::requirement::checks(req, r, mf, study.setup.radiometric))
                }
                None => Value::Null,
            };
            // The direct light's estimated error (relative, over the points with light).
            v["estimated_error"] = match r.direct_light_error() {
                Some((largest, mean)) => json!({ "of": "direct light", "largest": num(largest), "mean": num(mean) }),
                None => Value::Null,
            };
            if let Some(d) = &r.direct {
                v["direct"] = json!({
                    k("flux", u.flux): num(d.flux),
                    k(u.illuminance_name(), u.illuminance): { "min": num(d.min), "mean": num(d.mean), "max": num(d.max) },
                    "uniformity": num(d.uniformity),
                    "utilisation": num(d.utilisation),
                });
                if !planar {
                    v["direct"][k("flux", u.flux)] = Value::Null;
                    v["direct"]["utilisation"] = Value::Null;
                }
            }
            v
        })
        .collect();
    let checked: Vec<&Value> = receivers.iter().filter(|r| !r["requirement"].is_null()).collect();
    if !checked.is_empty() {
        let failed: Vec<&Value> =
            checked.iter().filter(|r| r["requirement"]["pass"] == json!(false)).map(|r| &r["name"]).collect();
        root.insert(
            "requirements".into(),
            json!({ "checked": checked.len(), "pass": failed.is_empty(), "failed": failed }),
        );
    }
    root.insert("receivers".into(), Value::Array(receivers));

    // Glare at the observers.
    if !study.observers.is_empty() {
        let observers: Vec<Value> = study
            .observers
            .iter()
            .map(|o| {
                let total: f64 = o.seen.iter().map(|s| s.term.weight()).sum();
                let seen: Vec<Value> = o
                    .seen
                    .iter()
                    .map(|s| {
                        json!({
                            "name": s.name,
                            "luminance_cd_m2": num(s.term.luminance),
                            "solid_angle_sr": num(s.term.solid_angle),
                            "position_index": num(s.term.position_index),
                            "share": num(s.term.weight() / total),
                        })
                    })
                    .collect();
                json!({
                    "name": o.setup.name,
                    "position_m": o.setup.eye.to_array().map(num),
                    "line_of_sight": o.setup.view.sight.to_array().map(num),
                    "ugr": o.ugr.map_or(Value::Null, num),
                    // CIE 117's scale runs from 10 to 30.
                    "ugr_within_cie_117_scale": o.ugr.map(|u| (10.0..=30.0).contains(&u)),
                    "background_luminance_cd_m2": num(o.background_luminance),
                    "background_from": o.background_source.name(),
                    "luminaires_seen": seen,
                })
            })
            .collect();
        root.insert("observers".into(), Value::Array(observers));
    }

    // Interreflection and the energy balance.
    if let Some(inter) = &study.interreflection {
        let r = &inter.solution;
        let o = &inter.options;
        let surfaces: Vec<Value> = r
            .surfaces
            .iter()
            .zip(inter.system.surfaces())
            .map(|(e, s)| {
                json!({
                    "name": e.name,
                    "kind": format!("{:?}", s.kind).to_lowercase(),
                    "patches": s.patches.end - s.patches.start,
                    "area_m2": num(e.area_m2),
                    "reflectance": num(s.reflectance),
                    "transmittance": num(s.transmittance),
                    k("emitted", u.flux): num(e.emitted_lm),
                    k("received", u.flux): num(e.received_lm),
                    k("received_direct", u.flux): num(e.received_direct_lm),
                    k("absorbed", u.flux): num(e.absorbed_lm),
                    k(&format!("mean_{}", u.illuminance_name()), u.illuminance): num(e.mean_illuminance_lx),
                    k(&format!("mean_direct_{}", u.illuminance_name()), u.illuminance): num(e.mean_direct_illuminance_lx),
                })
            })
            .collect();
        let balance = (r.emitted_lm - r.absorbed_lm - r.escaped_lm - r.unshot_lm) / r.emitted_lm;
        root.insert(
            "energy".into(),
            json!({
                k("emitted", u.flux): num(r.emitted_lm),
                k("emitted_by_point_sources", u.flux): num(r.point_source_lm),
                k("absorbed", u.flux): num(r.absorbed_lm),
                k("escaped", u.flux): num(r.escaped_lm),
                k("unshot", u.flux): num(r.unshot_lm),
                "balance_relative_error": num(balance),
                "note": "emitted = absorbed + escaped + unshot (received, not yet passed on when the solve stopped), as booked; escaped is the light that lands on no surface: through openings, and in a closed room only the discretisation error of the form factors and of the point sources' light on the patches (which may make it slightly negative)",
                "surfaces": surfaces,
            }),
        );
        root.insert(
            "radiosity".into(),
            json!({
                "solver": o.solver.name(),
                "storage": o.storage.name(),
                "form_factors_stored": r.stored,
                "form_factor_bytes": r.form_factor_bytes,
                "hemicubes": r.hemicubes,
                "resolution": o.resolution,
                "lamp_resolution": o.lamp_resolution,
                "receiver_resolution": o.receiver_resolution,
                "patches": inter.system.patch_count(),
                "tolerance": o.tolerance,
                "residual": num(r.residual),
                "iterations": r.iterations,
                "converged": r.converged,
                "warning": r.warning(o.tolerance),
                "form_factor_s": num(r.form_factor_seconds),
                "form_factor_device": r.form_factor_device.name(),
                "solve_s": num(r.solve_seconds),
            }),
        );
    }
    let timings: Map<String, Value> = study.timings.iter().map(|(n, s)| (n.clone(), num(*s))).collect();
    root.insert("timings_s".into(), Value::Object(timings));
    root.insert("files".into(), json!(files));
    Value::Object(root)
}

#[cfg(test)]
mod tests {
    use super::percent;

    #[test]
    fn percentages_round_and_never_show_a_negative_zero() {
        assert_eq!(percent(0.125, 1), "12.5 %");
        assert_eq!(percent(1.0, 3), "100.000 %");
        assert_eq!(percent(-0.0, 3), "0.000 %");
        assert_eq!(percent(-2e-9, 3), "0.000 %");
        assert_eq!(percent(-0.02, 1), "-2.0 %");
    }
}
