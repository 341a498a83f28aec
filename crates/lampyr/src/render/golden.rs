//! Golden pictures: a map and a polar diagram drawn from closed-form inputs, compared with the
//! pictures kept in `tests/data/golden/` within a tolerance, never byte for byte (a rasteriser's
//! rounding may move an edge by a level). `LAMPYR_BLESS_GOLDEN=1 cargo test golden` writes them
//! anew after a change that is meant.

use std::path::PathBuf;

use super::image::{read_png, Image};
use super::{illuminance_map, polar_intensity_plot, MapOpts, PolarCurve, PolarOpts};

/// Largest mean difference over every channel of every pixel, levels of 255.
const MEAN_LEVELS: f64 = 0.5;
/// Largest share of pixels that differ by more than [`FAR_LEVELS`] in a channel.
const FAR_SHARE: f64 = 0.002;
const FAR_LEVELS: i32 = 40;

fn compare(name: &str, image: &Image) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/golden").join(name);
    if std::env::var_os("LAMPYR_BLESS_GOLDEN").is_some() {
        image.save_png(&path).unwrap();
        return;
    }
    let want = read_png(&path);
    assert_eq!((image.width, image.height), (want.width, want.height), "{name}: size");
    let (mut sum, mut far) = (0u64, 0usize);
    for (a, b) in image.pixels.iter().zip(&want.pixels) {
        let d: Vec<i32> = (0..3).map(|k| (a[k] as i32 - b[k] as i32).abs()).collect();
        sum += d.iter().map(|&x| x as u64).sum::<u64>();
        far += usize::from(d.iter().any(|&x| x > FAR_LEVELS));
    }
    let mean = sum as f64 / (3 * image.pixels.len()) as f64;
    let share = far as f64 / image.pixels.len() as f64;
    assert!(
        mean <= MEAN_LEVELS && share <= FAR_SHARE,
        "{name}: mean difference {mean:.3} levels (at most {MEAN_LEVELS}), {:.3} % of pixels far off (at most {} %)",
        100.0 * share,
        100.0 * FAR_SHARE
    );
}

#[test]
fn a_map_of_a_bell_with_a_luminaire_matches_its_golden_picture() {
    // 100 + 300 exp(−r²/0.8) lx about (2, 1.2) m over 4 m × 2.4 m, cells of 0.2 m.
    let (nx, ny) = (20, 12);
    let values: Vec<f64> = (0..nx * ny)
        .map(|k| {
            let (u, v) = (0.2 * ((k % nx) as f64 + 0.5), 0.2 * ((k / nx) as f64 + 0.5));
            100.0 + 300.0 * (-((u - 2.0).powi(2) + (v - 1.2).powi(2)) / 0.8).exp()
        })
        .collect();
    let opts = MapOpts {
        width: 640,
        height: 440,
        title: "work plane: illuminance (Ē 160 lx)".into(),
        subtitle: "seen from above".into(),
        markers: vec![[2.0, 1.2]],
        ..Default::default()
    };
    compare("map.png", &illuminance_map(&values, nx, ny, [0.0, 4.0, 0.0, 2.4], &opts).unwrap());
}

#[test]
fn a_polar_diagram_of_a_cosine_lobe_matches_its_golden_picture() {
    // I = 318 cos γ cd/klm below, nothing above; C90 – C270 a narrower cos² lobe.
    let lobe = |p: f64| -> Vec<(f64, f64)> {
        (0..=180)
            .map(|g| (g as f64, if g <= 90 { 318.0 * (g as f64).to_radians().cos().powf(p) } else { 0.0 }))
            .collect()
    };
    let curves = vec![
        PolarCurve { label: "C0 – C180".into(), right: lobe(1.0), left: lobe(1.0), dashed: false },
        PolarCurve { label: "C90 – C270".into(), right: lobe(2.0), left: lobe(2.0), dashed: true },
    ];
    let opts = PolarOpts { width: 420, height: 460, title: "cosine: intensity".into(), ..Default::default() };
    compare("polar.png", &polar_intensity_plot(&curves, &opts).unwrap());
}
