//! Whether a receiver reaches what it must, in EN 12464-1's terms: the maintained mean
//! Ē_m = MF × Ē of its quantity (MF the scene's maintenance factor) and the uniformity
//! U₀ = E_min / Ē, each against its required least value, with the margin achieved − required.
//!
//! With interreflection the figures are those of all the light, as the standard asks.

use serde_json::{json, Map, Value};

use super::ReceiverResult;
use crate::scene_file::Requirement;

/// One figure checked against its requirement.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    /// The key of the requirement: `maintained_lx` (`maintained_w_m2`) or `uniformity`.
    pub key: String,
    /// The least value asked for.
    pub required: f64,
    /// The value the study found.
    pub achieved: f64,
}

impl Check {
    /// Whether the value reaches the requirement (at least what is asked).
    pub fn pass(&self) -> bool {
        self.achieved >= self.required
    }
    /// achieved − required: positive or zero where it passes.
    pub fn margin(&self) -> f64 {
        self.achieved - self.required
    }
}

/// The checks of `requirement` on the figures `r` with maintenance factor `mf`, in the order
/// maintained illuminance (`maintained_w_m2` where the study is `radiometric`), uniformity.
pub fn checks(requirement: &Requirement, r: &ReceiverResult, mf: f64, radiometric: bool) -> Vec<Check> {
    let mut out = Vec::new();
    if let Some(required) = requirement.maintained {
        let key = if radiometric { "maintained_w_m2" } else { "maintained_lx" };
        out.push(Check { key: key.into(), required, achieved: mf * r.mean });
    }
    if let Some(required) = requirement.uniformity {
        out.push(Check { key: "uniformity".into(), required, achieved: r.uniformity });
    }
    out
}

/// The checks as `report.json` gives them: `{"pass": all pass, KEY: {"required", "achieved",
/// "margin", "pass"}, ...}`.
pub fn to_json(checks: &[Check]) -> Value {
    let mut o = Map::new();
    o.insert("pass".into(), json!(checks.iter().all(Check::pass)));
    for c in checks {
        o.insert(
            c.key.clone(),
            json!({ "required": c.required, "achieved": c.achieved, "margin": c.margin(), "pass": c.pass() }),
        );
    }
    Value::Object(o)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene_file::ReceiverKind;

    fn result(mean: f64, uniformity: f64) -> ReceiverResult {
        ReceiverResult {
            name: "work plane".into(),
            kind: ReceiverKind::Grid,
            illuminance: vec![],
            areas: vec![],
            min: uniformity * mean,
            mean,
            max: mean,
            uniformity,
            flux: 0.0,
            utilisation: 0.0,
            direct: None,
            estimated_error: None,
        }
    }

    #[test]
    fn maintained_values_take_the_maintenance_factor_and_margins_their_sign() {
        let req = Requirement { maintained: Some(500.0), uniformity: Some(0.6) };
        let c = checks(&req, &result(600.0, 0.55), 0.8, false);
        assert_eq!(c.len(), 2);
        assert_eq!((c[0].key.as_str(), c[0].achieved), ("maintained_lx", 480.0));
        assert!(!c[0].pass() && (c[0].margin() + 20.0).abs() < 1e-12);
        assert_eq!(c[1].key, "uniformity");
        assert!(!c[1].pass() && (c[1].margin() + 0.05).abs() < 1e-12);
        let c = checks(&req, &result(700.0, 0.6), 0.8, false);
        assert!(c.iter().all(Check::pass), "{c:?}");
        let radiometric =
            checks(&Requirement { maintained: Some(1.0), uniformity: None }, &result(2.0, 1.0), 1.0, true);
        assert_eq!(radiometric.len(), 1);
        assert_eq!(radiometric[0].key, "maintained_w_m2");
    }
}
