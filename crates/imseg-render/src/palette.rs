//! Segment colours: K. L. Kelly, "Twenty-two colors of maximum contrast", Color Engineering
//! 3(6), 1965 (the first 20 entries: his list without white and black), and golden-angle hue
//! steps beyond them.

const KELLY: [[u8; 3]; 20] = [
    [0xF3, 0xC3, 0x00], // vivid yellow
    [0x87, 0x56, 0x92], // strong purple
    [0xF3, 0x84, 0x00], // vivid orange
    [0xA1, 0xCA, 0xF1], // very light blue
    [0xBE, 0x00, 0x32], // vivid red
    [0xC2, 0xB2, 0x80], // greyish yellow
    [0x84, 0x84, 0x82], // medium grey
    [0x00, 0x88, 0x56], // vivid green
    [0xE6, 0x8F, 0xAC], // strong purplish pink
    [0x00, 0x67, 0xA5], // strong blue
    [0xF9, 0x93, 0x79], // strong yellowish pink
    [0x60, 0x4E, 0x97], // strong violet
    [0xF6, 0xA6, 0x00], // vivid orange yellow
    [0xB3, 0x44, 0x6C], // strong purplish red
    [0xDC, 0xD3, 0x00], // vivid greenish yellow
    [0x88, 0x2D, 0x17], // strong reddish brown
    [0x8D, 0xB6, 0x00], // vivid yellowish green
    [0x65, 0x45, 0x22], // deep yellowish brown
    [0xE2, 0x58, 0x22], // vivid reddish orange
    [0x2B, 0x3D, 0x26], // dark olive green
];

/// The first `n` colours of the segment palette: Kelly's 22 colours of maximum contrast
/// without white and black (20 colours), then golden-angle hue steps with cycling saturation
/// and value. `palette(n)` is a prefix of `palette(n + 1)`.
#[must_use]
pub fn palette(n: usize) -> Vec<[u8; 3]> {
    (0..n).map(palette_color).collect()
}

/// One colour per label: [`palette()`] entry `labels[i]` for face `i` (`#F` entries in, `#F`
/// colours out). Labels need not be contiguous; each colour is computed directly, so a large
/// label costs nothing extra.
#[must_use]
pub fn label_colors(labels: &[u32]) -> Vec<[u8; 3]> {
    labels.iter().map(|&l| palette_color(l as usize)).collect()
}

fn palette_color(i: usize) -> [u8; 3] {
    if let Some(&c) = KELLY.get(i) {
        return c;
    }
    let j = i - KELLY.len();
    // The golden angle spreads hues evenly for any count; cycling saturation and value keeps
    // colours apart once hues start to crowd.
    let golden_angle = 180.0 * (3.0 - 5f64.sqrt());
    let hue = (j as f64 * golden_angle).rem_euclid(360.0);
    let sat = [0.70, 0.45, 0.90][j % 3];
    let val = [0.92, 0.72, 0.55][(j / 3) % 3];
    hsv_to_rgb(hue, sat, val)
}

/// HSV (hue in degrees, saturation and value in 0..=1) to 8-bit RGB.
fn hsv_to_rgb(h: f64, s: f64, v: f64) -> [u8; 3] {
    let c = v * s;
    let hp = h / 60.0;
    let x = c * (1.0 - (hp.rem_euclid(2.0) - 1.0).abs());
    let (r, g, b) = match hp as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = v - c;
    let to8 = |t: f64| ((t + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    [to8(r), to8(g), to8(b)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palette_is_distinct_and_stable() {
        let p = palette(60);
        assert_eq!(&p[..20], &KELLY[..]);
        assert_eq!(palette(7), p[..7]);
        for i in 0..p.len() {
            for j in 0..i {
                let d: i32 = (0..3)
                    .map(|k| (p[i][k] as i32 - p[j][k] as i32).abs())
                    .sum();
                assert!(
                    d >= 12,
                    "colours {j} {:?} and {i} {:?} too close",
                    p[j],
                    p[i]
                );
            }
        }
        assert_eq!(label_colors(&[3, 0, 3, 45]), vec![p[3], p[0], p[3], p[45]]);
        assert_eq!(hsv_to_rgb(0.0, 1.0, 1.0), [255, 0, 0]);
        assert_eq!(hsv_to_rgb(240.0, 1.0, 0.5), [0, 0, 128]);
    }
}
