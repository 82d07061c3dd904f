//! The figures of a walk, as the paper's Figs. 7–9: `fig7.png` (stiffness and damping per
//! step, spring length and CoM velocity over time), `fig8.png` (step period), `fig9.png`
//! (step length); and `contact.png`, the stance foot's contact force against MuJoCo's and
//! against the friction cone (Eq. 15).

use std::path::Path;

use plotters::style::RGBColor;

use crate::plot::{Panel, Series, Style, panels_png};
use crate::walk::{StepRecord, WalkRun, stance_pairs};

const BLUE: RGBColor = RGBColor(31, 119, 180);
const RED: RGBColor = RGBColor(214, 39, 40);
const GREY: RGBColor = RGBColor(120, 120, 120);

fn series<'a>(
    name: &'a str,
    points: Vec<(f64, f64)>,
    color: RGBColor,
    markers: bool,
) -> Series<'a> {
    Series {
        name,
        points,
        color,
        style: if markers {
            Style::LineAndMarkers
        } else {
            Style::Line
        },
    }
}

fn per_step(run: &WalkRun, f: impl Fn(&StepRecord) -> f64) -> Vec<(f64, f64)> {
    run.steps
        .iter()
        .map(|s| (s.time, f(s)))
        .filter(|p| p.1.is_finite())
        .collect()
}

/// `contact.png`, in single support: (a) MuJoCo's touch sensor on the next tick minus the normal
/// force the WBC asked of the stance foot, in robot weights (0 when MuJoCo delivers what the WBC
/// asks; spikes at impacts), (b) the WBC's F_x/F_z against ±μ (Eq. 15). Clipped at ±1 weight and
/// ±2μ, so the spikes of a fall do not flatten the walk.
fn contact_figure(dir: &Path, run: &WalkRun) -> Result<(), String> {
    let config = run.summary.robot.config();
    let mu = config.robot.friction;
    let weight = config.slip.mass * config.slip.gravity;
    let stance = || stance_pairs(&run.ticks).map(|(now, next, foot)| (now, next, foot.index()));
    let mismatch = stance()
        .map(|(now, next, k)| {
            let asked = now.diagnostics.contact_force[2 * k + 1];
            (
                now.time,
                ((next.touch[k] - asked) / weight).clamp(-1.0, 1.0),
            )
        })
        .collect();
    let ratio = stance()
        .filter_map(|(now, _, k)| {
            let f = &now.diagnostics.contact_force;
            (f[2 * k + 1] > 0.0).then(|| {
                let r = f[2 * k] / f[2 * k + 1];
                (now.time, r.clamp(-2.0 * mu, 2.0 * mu))
            })
        })
        .collect();
    let (t0, t1) = (
        run.ticks.first().map_or(0.0, |t| t.time),
        run.ticks.last().map_or(0.0, |t| t.time),
    );
    let panels = [
        Panel {
            title: "(a) stance foot: MuJoCo touch - WBC F_z (clipped at ±1)",
            x_label: "t (s)",
            y_label: "robot weights",
            series: vec![series("next tick's touch - F_z", mismatch, RED, false)],
        },
        Panel {
            title: "(b) stance foot F_x / F_z against ±μ (clipped at ±2μ)",
            x_label: "t (s)",
            y_label: "F_x / F_z",
            series: vec![
                series("WBC", ratio, BLUE, false),
                series("+μ", vec![(t0, mu), (t1, mu)], GREY, false),
                series("−μ", vec![(t0, -mu), (t1, -mu)], GREY, false),
            ],
        },
    ];
    panels_png(&dir.join("contact.png"), (1400, 500), 2, &panels)
}

/// Write `fig7.png`, `fig8.png`, `fig9.png` and `contact.png` into `dir`.
pub fn write_figures(dir: &Path, run: &WalkRun) -> Result<(), String> {
    let stance = || run.ticks.iter().filter(|t| t.diagnostics.stance.is_some());
    let true_length: Vec<(f64, f64)> = stance()
        .map(|t| {
            let foot = t.truth.feet[t.diagnostics.stance.map_or(0, |f| f as usize)];
            let l = (t.truth.com[0] - foot[0]).hypot(t.truth.com[1] - foot[1]);
            (t.time, l)
        })
        .collect();
    let estimated_length = stance()
        .map(|t| (t.time, t.diagnostics.spring_length))
        .collect();
    let all = || run.ticks.iter();
    let fig7 = [
        Panel {
            title: "(a) stiffness at touchdown",
            x_label: "t (s)",
            y_label: "N/m",
            series: vec![
                series("ks1", per_step(run, |s| s.spring[0]), BLUE, true),
                series("ks2", per_step(run, |s| s.spring[1]), RED, true),
            ],
        },
        Panel {
            title: "(b) damping at touchdown",
            x_label: "t (s)",
            y_label: "N s/m",
            series: vec![
                series("b1", per_step(run, |s| s.spring[2]), BLUE, true),
                series("b2", per_step(run, |s| s.spring[3]), RED, true),
            ],
        },
        Panel {
            title: "(c) virtual spring length",
            x_label: "t (s)",
            y_label: "m",
            series: vec![
                series("true", true_length, BLUE, false),
                series("estimate", estimated_length, RED, false),
            ],
        },
        Panel {
            title: "(d) CoM velocity",
            x_label: "t (s)",
            y_label: "v_x (m/s)",
            series: vec![
                series(
                    "true",
                    all().map(|t| (t.time, t.truth.com_vel[0])).collect(),
                    BLUE,
                    false,
                ),
                series(
                    "estimate",
                    all()
                        .map(|t| (t.time, t.diagnostics.com_estimate[2]))
                        .collect(),
                    RED,
                    false,
                ),
                series(
                    "desired",
                    all().map(|t| (t.time, t.desired_speed)).collect(),
                    GREY,
                    false,
                ),
            ],
        },
    ];
    panels_png(&dir.join("fig7.png"), (1400, 1000), 2, &fig7)?;
    let single = |title, y_label, points| {
        [Panel {
            title,
            x_label: "t (s)",
            y_label,
            series: vec![series("per step", points, BLUE, true)],
        }]
    };
    panels_png(
        &dir.join("fig8.png"),
        (900, 500),
        1,
        &single("step period", "s", per_step(run, |s| s.period)),
    )?;
    panels_png(
        &dir.join("fig9.png"),
        (900, 500),
        1,
        &single("step length", "m", per_step(run, |s| s.length)),
    )?;
    contact_figure(dir, run)
}
