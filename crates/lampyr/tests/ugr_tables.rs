//! UGR tables against the published ones: CIE 190:2010's worked example and the tables DIALux
//! and Relux print for eleven luminaires (`tests/data/ugr/README.md`).

use std::path::{Path, PathBuf};

use lampyr::glare::{ugr_table, LuminousShape, UgrTable};
use lampyr::photometry::LdtFile;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ugr").join(name)
}

fn table_of(sample: usize, spacing_to_height: f64) -> UgrTable {
    let path = data(&format!("sample_{sample:02}.ldt"));
    let ldt = LdtFile::read(&path).unwrap();
    let shape = LuminousShape::from_eulumdat(&ldt.luminous_area).expect("a luminous area");
    ugr_table(&ldt.luminous_intensity().unwrap(), shape, spacing_to_height).unwrap()
}

/// A published cell: a value, or "<10.0" (below a bound).
#[derive(Clone, Copy, Debug)]
enum Cell {
    Value(f64),
    Below(f64),
}

fn reference(name: &str) -> Vec<[Cell; 10]> {
    let text = std::fs::read_to_string(data(name)).unwrap();
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v: Vec<Cell> = l
                .split(',')
                .map(|x| match x.trim().strip_prefix('<') {
                    Some(bound) => Cell::Below(bound.parse().unwrap()),
                    None => Cell::Value(x.trim().parse().unwrap()),
                })
                .collect();
            v.try_into().unwrap()
        })
        .collect()
}

/// Largest and mean |difference| against a reference table (for a "<10" cell, how far above 10).
fn deviation(t: &UgrTable, r: &[[Cell; 10]]) -> (f64, f64, (usize, usize)) {
    assert_eq!(t.rows.len(), r.len());
    let (mut worst, mut sum, mut at) = (0.0f64, 0.0, (0, 0));
    for (i, (row, rrow)) in t.rows.iter().zip(r).enumerate() {
        for (j, (v, w)) in row.iter().zip(rrow).enumerate() {
            let v = v.expect("every cell rated");
            let d = match *w {
                Cell::Value(w) => (v - w).abs(),
                Cell::Below(b) => (v - b).max(0.0),
            };
            if d > worst {
                (worst, at) = (d, (i, j));
            }
            sum += d;
        }
    }
    (worst, sum / (10 * r.len()) as f64, at)
}

#[test]
fn the_cie_190_worked_example_is_reproduced() {
    // CIE 190:2010's example luminaire (sample_11) at a spacing of 1 H, against its published
    // table: within 0.2 UGR everywhere (0.11 measured), 0.1 on average (0.04).
    let (worst, mean, at) = deviation(&table_of(11, 1.0), &reference("ugr_table_11_cie190.csv"));
    assert!(worst <= 0.2 && mean <= 0.1, "largest {worst} at {at:?}, mean {mean}");
}

#[test]
fn eleven_luminaires_agree_with_relux_within_half_a_unit() {
    // Relux's catalogue tables at the standard spacing 0.25 H: within 0.5 UGR in every cell of
    // all eleven (0.37 the largest measured), 0.25 on average in each.
    for s in 1..=11 {
        let (worst, mean, at) = deviation(&table_of(s, 0.25), &reference(&format!("ugr_table_{s:02}_Relux.csv")));
        assert!(worst <= 0.5 && mean <= 0.25, "sample {s}: largest {worst} at {at:?}, mean {mean}");
    }
}

#[test]
fn and_with_dialux_within_the_spread_known_between_the_programs() {
    // DIALux rates small rooms up to about one unit below Relux (a known difference between the
    // two); lampyr follows CIE 190 and so Relux: largest 1.02 and mean 0.33 measured.
    for s in 1..=11 {
        let (worst, mean, at) = deviation(&table_of(s, 0.25), &reference(&format!("ugr_table_{s:02}_Dialux.csv")));
        assert!(worst <= 1.1 && mean <= 0.4, "sample {s}: largest {worst} at {at:?}, mean {mean}");
    }
}

#[test]
fn a_brighter_luminaire_rates_higher_by_the_formulas_step() {
    // Twice the intensity: four times Σ L²ω, twice L_b, so + 8 log₁₀ 2 in every cell.
    let ldt = LdtFile::read(data("sample_03.ldt")).unwrap();
    let shape = LuminousShape::from_eulumdat(&ldt.luminous_area).unwrap();
    let d = ldt.luminous_intensity().unwrap();
    let (one, two) = (ugr_table(&d, shape, 0.25).unwrap(), ugr_table(&d.scaled(2.0), shape, 0.25).unwrap());
    for (a, b) in one.rows.iter().zip(&two.rows) {
        for (a, b) in a.iter().zip(b) {
            assert!((b.unwrap() - a.unwrap() - 8.0 * 2f64.log10()).abs() < 1e-9, "{a:?} {b:?}");
        }
    }
    // A smaller luminous area for the same light: brighter, so more glare everywhere.
    let LuminousShape::Rectangle { length, width, sides } = shape else { panic!("{shape:?}") };
    let small = LuminousShape::Rectangle { length: length / 2.0, width, sides };
    let smaller = ugr_table(&d, small, 0.25).unwrap();
    for (a, b) in one.rows.iter().zip(&smaller.rows) {
        for (a, b) in a.iter().zip(b) {
            assert!(b.unwrap() > a.unwrap(), "{a:?} {b:?}");
        }
    }
}
