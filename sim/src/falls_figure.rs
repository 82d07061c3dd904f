//! `falls.png` of `slipwalk falls`: (a) where each run ended along the course, by run (seed or
//! start shift) and by how it fell; (b) the falls per 10 cm of the course.

use std::path::Path;

use plotters::style::RGBColor;

use crate::fall_cause::{Cause, FallsReport};
use crate::plot::{Panel, Series, Style, panels_png};

/// Width of a bin of panel (b), m.
const BIN: f64 = 0.1;

/// Falls per [`BIN`] of CoM x, as (bin centre, count) for every bin from the first fall's to
/// the last's.
pub fn histogram(xs: &[f64]) -> Vec<(f64, f64)> {
    let bins: Vec<i64> = xs.iter().map(|x| (x / BIN).floor() as i64).collect();
    let (Some(&lo), Some(&hi)) = (bins.iter().min(), bins.iter().max()) else {
        return Vec::new();
    };
    (lo..=hi)
        .map(|b| {
            let n = bins.iter().filter(|&&k| k == b).count();
            ((b as f64 + 0.5) * BIN, n as f64)
        })
        .collect()
}

/// Write `falls.png` for `report` to `path`.
pub fn write(report: &FallsReport, path: &Path) -> Result<(), String> {
    let runs = &report.plan.runs;
    let fell = |cause: fn(&Cause) -> bool| -> Vec<(f64, f64)> {
        report
            .falls
            .iter()
            .filter(|f| cause(&f.cause))
            .map(|f| (runs.value(f.run), f.x))
            .collect()
    };
    let walked = report
        .ends
        .iter()
        .filter(|(id, _)| report.falls.iter().all(|f| f.run != *id))
        .map(|&(id, x)| (runs.value(id), x))
        .collect();
    let scatter = |name, points, color| Series {
        name,
        points,
        color,
        style: Style::Markers,
    };
    let xs: Vec<f64> = report.falls.iter().map(|f| f.x).collect();
    let panels = [
        Panel {
            title: "(a) where each run ended",
            x_label: runs.column(),
            y_label: "CoM x (m)",
            series: vec![
                scatter("walked", walked, RGBColor(150, 150, 150)),
                scatter(
                    "corner",
                    fell(|c| matches!(c, Cause::Corner { .. })),
                    RGBColor(214, 39, 40),
                ),
                scatter(
                    "slide",
                    fell(|c| *c == Cause::Slide),
                    RGBColor(31, 119, 180),
                ),
                scatter("other", fell(|c| *c == Cause::Other), RGBColor(0, 0, 0)),
            ],
        },
        Panel {
            title: "(b) falls per 10 cm of the course",
            x_label: "CoM x at the fall (m)",
            y_label: "falls",
            series: vec![Series {
                name: "falls",
                points: histogram(&xs),
                color: RGBColor(214, 39, 40),
                style: Style::LineAndMarkers,
            }],
        },
    ];
    panels_png(path, (1400, 500), 2, &panels)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_histogram_counts_every_fall_in_its_bin() {
        let h = histogram(&[0.77, 0.79, 1.03, 4.01]);
        assert_eq!(h.len(), 34);
        let bin = |i: usize, centre: f64, n: f64| (h[i].0 - centre).abs() < 1e-12 && h[i].1 == n;
        assert!(bin(0, 0.75, 2.0) && bin(1, 0.85, 0.0) && bin(3, 1.05, 1.0) && bin(33, 4.05, 1.0));
        assert_eq!(h.iter().map(|p| p.1).sum::<f64>(), 4.0);
        assert!(histogram(&[]).is_empty());
    }
}
