//! Text drawn into a rendered RGB frame: a panel of lines at the top left and an optional
//! banner across the bottom (a fall), with plotters' text on the frame's own buffer.

use plotters::prelude::*;

/// The panel's background.
pub const PANEL: [u8; 3] = [24, 24, 28];
/// The text colour.
pub const TEXT: [u8; 3] = [255, 255, 255];
/// The banner's background.
pub const BANNER: [u8; 3] = [200, 30, 30];
/// Every colour the overlay draws (anti-aliased text adds blends of these).
pub const COLOURS: [[u8; 3]; 3] = [PANEL, TEXT, BANNER];

fn colour(c: [u8; 3]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

/// Draw `lines` in a panel at the top left of the `size` px RGB frame `rgb` and `banner`, if
/// any, across its bottom. The font is 1/20 of the frame high (at least 9 px).
pub fn draw(
    rgb: &mut [u8],
    size: (u32, u32),
    lines: &[String],
    banner: Option<&str>,
) -> Result<(), String> {
    let (w, h) = size;
    if rgb.len() != (w as usize) * (h as usize) * 3 {
        return Err(format!(
            "an RGB frame of {} bytes is not {w}x{h}",
            rgb.len()
        ));
    }
    let root = BitMapBackend::with_buffer(rgb, size).into_drawing_area();
    let px = (h / 20).max(9);
    let font = ("sans-serif", px).into_font().color(&colour(TEXT));
    let line_height = (px * 5 / 4) as i32;
    let margin = (px / 2) as i32;
    let text_width = |s: &str| {
        root.estimate_text_size(s, &font)
            .map(|(tw, _)| tw as i32)
            .map_err(|e| e.to_string())
    };
    let mut widest = 0;
    for line in lines {
        widest = widest.max(text_width(line)?);
    }
    if !lines.is_empty() {
        let bottom = margin + line_height * lines.len() as i32 + margin / 2;
        root.draw(&Rectangle::new(
            [(0, 0), (widest + 2 * margin, bottom)],
            colour(PANEL).filled(),
        ))
        .map_err(|e| e.to_string())?;
        for (i, line) in lines.iter().enumerate() {
            root.draw(&Text::new(
                line.as_str(),
                (margin, margin / 2 + line_height * i as i32 + margin / 2),
                font.clone(),
            ))
            .map_err(|e| e.to_string())?;
        }
    }
    if let Some(text) = banner {
        let top = h as i32 - line_height - margin;
        root.draw(&Rectangle::new(
            [(0, top), (w as i32, h as i32)],
            colour(BANNER).filled(),
        ))
        .map_err(|e| e.to_string())?;
        let x = ((w as i32 - text_width(text)?) / 2).max(margin);
        root.draw(&Text::new(text, (x, top + margin / 2), font.clone()))
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn count(rgb: &[u8], c: [u8; 3], rows: std::ops::Range<usize>, w: usize) -> usize {
        rows.flat_map(|y| (0..w).map(move |x| 3 * (y * w + x)))
            .filter(|&i| rgb[i..i + 3] == c)
            .count()
    }

    #[test]
    fn the_panel_holds_text_and_the_banner_sits_at_the_bottom() {
        let (w, h) = (320usize, 180usize);
        let mut rgb = vec![128u8; w * h * 3];
        let lines = ["t 1.00 s".to_owned(), "v 0.30 m/s".to_owned()];
        draw(&mut rgb, (w as u32, h as u32), &lines, Some("FALL")).unwrap();
        assert!(count(&rgb, PANEL, 0..20, w) > 100, "no panel");
        // Within the panel (x < 30), pixels well above its dark background are text.
        let text = (0..25)
            .flat_map(|y| (0..30).map(move |x| 3 * (y * w + x)))
            .filter(|&i| rgb[i..i + 3].iter().all(|&c| c > 100))
            .count();
        assert!(text > 10, "no text in the panel");
        assert!(count(&rgb, BANNER, h - 10..h, w) > w, "no banner");
        assert_eq!(
            count(&rgb, BANNER, 0..h / 2, w),
            0,
            "banner not at the bottom"
        );
        // Untouched in the middle of the frame.
        let mid = 3 * ((h / 2) * w + w / 2);
        assert_eq!(&rgb[mid..mid + 3], &[128, 128, 128]);
    }

    #[test]
    fn a_wrong_buffer_is_an_error() {
        assert!(draw(&mut [0; 10], (4, 4), &[], None).is_err());
    }
}
