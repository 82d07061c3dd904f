//! The figures of a walk, as the paper's Figs. 7–9: `fig7.png` (stiffness and damping per
//! step, spring length and CoM velocity over time), `fig8.png` (step period), `fig9.png`
//! (step length); and `contact.png`, the stance foot's contact force against MuJoCo's and
//! against the friction cone (Eq. 15).

use std::path::Path;

use plotters::style::RGBColor;

use crate::plot::{Panel, Series, panels_png};
use crate::walk::{StepRecord, WalkRun};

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
        markers,
    }
}

fn per_step(run: &WalkRun, f: impl Fn(&StepRecord) -> f64) -> Vec<(f64, f64)> {
    run.steps
        .iter()
        .map(|s| (s.time, f(s)))
        .filter(|p| p.1.is_finite())
        .collect()
}

/// `contact.png`: in single support, (a) the stance foot's normal force as the WBC asks it and
/// as MuJoCo's touch sensor measures it, (b) its F_x/F_z against ±μ. Values are clipped to 3
/// weights and ±2μ, so the spikes of a fall do not flatten the walk.
fn contact_figure(dir: &Path, run: &WalkRun) -> Result<(), String> {
    let config = run.summary.robot.config();
    let mu = config.robot.friction;
    let weight = config.slip.mass * config.slip.gravity;
    let clip = |v: f64, limit: f64| v.clamp(-limit, limit);
    let stance = || {
        run.ticks
            .iter()
            .filter_map(|t| t.diagnostics.stance.map(|f| (t, f.index())))
    };
    let normal = stance()
        .map(|(t, k)| {
            (
                t.time,
                clip(t.diagnostics.contact_force[2 * k + 1], 3.0 * weight),
            )
        })
        .collect();
    let touch = stance()
        .map(|(t, k)| (t.time, clip(t.touch[k], 3.0 * weight)))
        .collect();
    let ratio = stance()
        .map(|(t, k)| (t, k, t.diagnostics.contact_force[2 * k + 1]))
        .filter(|&(_, _, fz)| fz > 0.0)
        .map(|(t, k, fz)| {
            (
                t.time,
                clip(t.diagnostics.contact_force[2 * k] / fz, 2.0 * mu),
            )
        })
        .collect();
    let (t0, t1) = (
        run.ticks.first().map_or(0.0, |t| t.time),
        run.ticks.last().map_or(0.0, |t| t.time),
    );
    let panels = [
        Panel {
            title: "(a) stance foot normal force (clipped at 3 m g)",
            x_label: "t (s)",
            y_label: "N",
            series: vec![
                series("WBC F_z", normal, BLUE, false),
                series("MuJoCo touch", touch, RED, false),
            ],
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
    let desired = run.summary.desired_speed_mps;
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
                    all().map(|t| (t.time, desired)).collect(),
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
