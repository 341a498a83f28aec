use lampyr::formfactor::contour::polygon_area_factor;
use lampyr::formfactor::pair_rule::PatchRules;
use lampyr::geometry::DVec3;
use lampyr::patch::patches;
use lampyr::primitives::{box_mesh, Facing};
use std::time::Instant;
fn main() {
    let mesh = box_mesh(DVec3::ONE, [24; 3], Facing::Inward).unwrap();
    let p = patches(&mesh);
    let rules = PatchRules::new(&p);
    // a far pair: patch 0 (face 0) and a patch on the opposite face
    let (i, j) = (0usize, 24 * 24 + 300);
    let n = 20000;
    let t = Instant::now();
    let mut acc = 0.0;
    for _ in 0..n {
        acc += polygon_area_factor(&p[i].polygons[0], &p[j].polygons[0]);
    }
    println!("contour {:.0} ns {acc:e}", t.elapsed().as_secs_f64() / n as f64 * 1e9);
    for m in 1..=6 {
        let t = Instant::now();
        let mut acc = 0.0;
        for _ in 0..n {
            acc += rules.area_factor(i, p[i].normal, j, p[j].normal, DVec3::ZERO, m);
        }
        let ns = t.elapsed().as_secs_f64() / n as f64 * 1e9;
        println!("m{m} {ns:.0} ns = {:.2} ns/eval {acc:e}", ns / (m as f64).powi(4));
    }
}
