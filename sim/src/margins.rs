//! The robustness margins of issue 5: the largest push (§4.1: ±5 N·s over 0.1 s in single
//! support) and the highest single step up and down the controller still walks.
//!
//! - A push trial walks `models/scenes/push.xml` at a speed, pushes the torso at a fraction of
//!   the stance that starts at the 6th touchdown of the unpushed run (steady walking), and
//!   passes when the robot does not fall and every touchdown from the 3rd after the push is
//!   within 0.05 m/s of the desired speed (true CoM v_x).
//! - A step trial walks a flat floor with one step of a given height at x = 1.5 m — up onto a
//!   long box, or down from a platform reached over a gentle 8° ramp — for 12 s, with exact
//!   sensors and with sensor noise of several seeds: it passes when it does not fall.

use std::fmt::Write as _;
use std::path::Path;

use crate::parallel::parallel;
use crate::push::Push;
use crate::scene::{Scene, scenes_dir};
use crate::walk::{self, WalkError, WalkOptions, WalkRun};
use slipwalk::placement_velocity::PlacementVelocity;

/// Where a single step meets the walk, m (the robot is in steady walking there).
pub const STEP_X: f64 = 1.5;
/// Duration of a step trial, s: the step is reached at about 5.5 s.
pub const STEP_TRIAL_S: f64 = 12.0;
/// The touchdown whose stance a push trial hits (steady walking, after the start-up).
const PUSHED_STANCE: usize = 5;
/// A push trial passes when touchdown speeds from this one after the push are recovered.
const RECOVERED_FROM: usize = 2;
/// Speed band of a recovered touchdown, m/s.
pub const RECOVERY_BAND: f64 = 0.05;

/// One push: when in the stance, how hard, at what walking speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushTrial {
    /// Desired walking speed, m/s.
    pub speed: f64,
    /// Where in the pushed stance the push starts (0 = touchdown, 1 = next touchdown).
    pub fraction: f64,
    /// Impulse, N·s (sign = direction), spread over 0.1 s.
    pub impulse: f64,
    pub placement: PlacementVelocity,
}

/// What a push trial did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushOutcome {
    pub fell: bool,
    /// Largest |v_x − desired| over the touchdowns from the 3rd after the push, m/s (NaN when
    /// fewer than 5 touchdowns followed it).
    pub max_error: f64,
    /// Ticks on which a level of the whole-body QP failed (summary.json's `hqp_failed_ticks`).
    pub hqp_failed_ticks: usize,
}

impl PushOutcome {
    pub fn passed(&self) -> bool {
        !self.fell && self.max_error <= RECOVERY_BAND
    }
}

fn walk_scene(
    scene: Scene,
    speed: f64,
    placement: PlacementVelocity,
    f: impl FnOnce(&mut WalkOptions),
) -> Result<WalkRun, WalkError> {
    let mut options = WalkOptions::new(scene);
    options.speed = speed;
    options.placement = placement;
    f(&mut options);
    walk::run(&options)
}

fn push_scene() -> Scene {
    Scene {
        path: scenes_dir().join("push.xml"),
        name: "push".into(),
    }
}

/// The touchdown times of an unpushed 8 s walk at `speed` on the push scene.
pub fn touchdowns(speed: f64, placement: PlacementVelocity) -> Result<Vec<f64>, WalkError> {
    let run = walk_scene(push_scene(), speed, placement, |o| o.duration = 8.0)?;
    Ok(run.steps.iter().map(|s| s.time).collect())
}

/// The push of `trial` placed in the stance after touchdown 6 of `touchdowns`.
pub fn push_for(trial: &PushTrial, touchdowns: &[f64]) -> Option<Push> {
    let (start, end) = (
        *touchdowns.get(PUSHED_STANCE)?,
        *touchdowns.get(PUSHED_STANCE + 1)?,
    );
    Some(Push {
        time: start + trial.fraction * (end - start),
        impulse: trial.impulse,
        duration: 0.1,
    })
}

/// Runs `trial` for 10 s given the unpushed run's `touchdowns` at the same speed.
pub fn push_trial(trial: &PushTrial, touchdowns: &[f64]) -> Result<PushOutcome, WalkError> {
    let push = push_for(trial, touchdowns)
        .ok_or_else(|| WalkError::Walker("the unpushed run has too few touchdowns".into()))?;
    let run = walk_scene(push_scene(), trial.speed, trial.placement, |o| {
        o.duration = 10.0;
        o.pushes = vec![push];
    })?;
    let after: Vec<_> = run
        .steps
        .iter()
        .filter(|s| s.time > push.time + push.duration)
        .collect();
    let max_error = if after.len() > RECOVERED_FROM + 2 {
        after[RECOVERED_FROM..]
            .iter()
            .map(|s| (s.com_vel[0] - trial.speed).abs())
            .fold(0.0, f64::max)
    } else {
        f64::NAN
    };
    Ok(PushOutcome {
        fell: run.summary.fell,
        max_error,
        hqp_failed_ticks: run.summary.hqp_failed_ticks,
    })
}

/// MJCF of a flat floor with one step of `height` m at [`STEP_X`]: up onto a box, or down off
/// a platform reached over an 8° ramp from x = 0.4 m. Includes the robot and the plugin from
/// `models`.
pub fn step_scene(models: &Path, height: f64, up: bool) -> String {
    let geoms = if up {
        format!(
            r#"<geom name="step" type="box" pos="{x} 0 {h2}" size="1.5 0.25 {h2}"/>"#,
            x = STEP_X + 1.5,
            h2 = 0.5 * height
        )
    } else {
        let angle = 8f64.to_radians();
        let length = height / angle.sin();
        let (top, start) = (0.4 + length * angle.cos(), 0.4);
        let (s, c) = (0.5 * angle).sin_cos();
        format!(
            r#"<geom name="ramp" type="box" pos="{rx:.5} 0 {rz:.5}" quat="{c:.8} 0 {s:.8} 0" size="{half:.5} 0.25 0.05"/>
    <geom name="platform" type="box" pos="{px:.5} 0 {h2}" size="{pw:.5} 0.25 {h2}"/>"#,
            rx = start + 0.5 * length * angle.cos() + 0.05 * angle.sin(),
            rz = 0.5 * height - 0.05 * angle.cos(),
            s = -s,
            half = 0.5 * length,
            px = 0.5 * (top + STEP_X),
            pw = 0.5 * (STEP_X - top),
            h2 = 0.5 * height
        )
    };
    format!(
        r#"<mujoco model="step_{dir}_{cm}cm">
  <include file="{robot}"/>
  <include file="{walker}"/>
  <worldbody>
    <light name="sun" pos="3 -3 4" dir="-0.4 0.6 -0.7" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05"/>
    {geoms}
  </worldbody>
</mujoco>
"#,
        dir = if up { "up" } else { "down" },
        cm = (height * 100.0).round(),
        robot = models.join("biped.xml").display(),
        walker = models.join("walker.xml").display(),
    )
}

/// Walks a step scene written to `path` with sensor noise `seed` (`None`: exact sensors):
/// whether the robot did not fall, and on how many ticks a level of the whole-body QP failed.
pub fn step_trial(
    path: &Path,
    seed: Option<u64>,
    placement: PlacementVelocity,
) -> Result<(bool, usize), WalkError> {
    let scene = Scene {
        path: path.to_path_buf(),
        name: path
            .file_stem()
            .map_or_else(String::new, |s| s.to_string_lossy().into_owned()),
    };
    let run = walk_scene(scene, 0.3, placement, |o| {
        o.duration = STEP_TRIAL_S;
        o.noise = seed;
    })?;
    Ok((!run.summary.fell, run.summary.hqp_failed_ticks))
}

/// What `slipwalk margins` tries.
#[derive(Debug, Clone, PartialEq)]
pub struct MarginPlan {
    pub speeds: Vec<f64>,
    pub fractions: Vec<f64>,
    /// Push magnitudes, N·s; each is tried forward and backward.
    pub impulses: Vec<f64>,
    /// Step heights, m.
    pub heights: Vec<f64>,
    /// Noise seeds of each step trial besides the exact-sensor one.
    pub seeds: u64,
    pub placement: PlacementVelocity,
}

impl Default for MarginPlan {
    fn default() -> Self {
        Self {
            speeds: vec![0.1, 0.3],
            fractions: vec![0.1, 0.4, 0.7],
            impulses: vec![1.0, 2.0, 3.0, 4.0, 5.0, 7.5, 10.0],
            heights: (1..=10).map(|cm| f64::from(cm) / 100.0).collect(),
            seeds: 8,
            placement: PlacementVelocity::default(),
        }
    }
}

impl MarginPlan {
    /// Checks the push times (fractions of the stance in [0, 1)) and magnitudes (> 0).
    pub fn validate(&self) -> Result<(), String> {
        if let Some(f) = self.fractions.iter().find(|f| !(0.0..1.0).contains(*f)) {
            return Err(format!("--fractions: {f} is not in [0, 1)"));
        }
        if let Some(i) = self.impulses.iter().find(|i| !(i.is_finite() && **i > 0.0)) {
            return Err(format!("--impulses: {i} is not a finite impulse > 0"));
        }
        Ok(())
    }
}

fn cell(passed: bool) -> String {
    (if passed { "pass" } else { "fall" }).into()
}

/// The trials of one row of the push table: ±`magnitude` N·s at each of `fractions` of the
/// stance, in the table's column order.
pub fn push_row(
    speed: f64,
    magnitude: f64,
    fractions: &[f64],
    placement: PlacementVelocity,
) -> impl Iterator<Item = PushTrial> + '_ {
    fractions.iter().flat_map(move |&fraction| {
        [magnitude, -magnitude].map(|impulse| PushTrial {
            speed,
            fraction,
            impulse,
            placement,
        })
    })
}

/// Runs `plan` (scenes written to `dir`) and returns the report as Markdown; `progress(done,
/// total)` after each run.
pub fn run_margins(
    plan: &MarginPlan,
    dir: &Path,
    progress: impl Fn(usize, usize) + Sync,
) -> Result<String, WalkError> {
    let models = scenes_dir().join("..");
    // Push trials.
    let touchdowns: Vec<Vec<f64>> = plan
        .speeds
        .iter()
        .map(|&v| touchdowns(v, plan.placement))
        .collect::<Result<_, _>>()?;
    let mut trials = Vec::new();
    for (k, &speed) in plan.speeds.iter().enumerate() {
        for &magnitude in &plan.impulses {
            let row = push_row(speed, magnitude, &plan.fractions, plan.placement);
            trials.extend(row.map(|t| (k, t)));
        }
    }
    // Step trials.
    let mut steps = Vec::new();
    for &h in &plan.heights {
        for up in [true, false] {
            let path = dir.join(format!(
                "step_{}_{}cm.xml",
                if up { "up" } else { "down" },
                (h * 100.0).round()
            ));
            std::fs::write(&path, step_scene(&models, h, up))
                .map_err(|e| WalkError::Walker(format!("cannot write {}: {e}", path.display())))?;
            for seed in std::iter::once(None).chain((1..=plan.seeds).map(Some)) {
                steps.push((h, up, path.clone(), seed));
            }
        }
    }
    let total = trials.len() + steps.len();
    let pushes = parallel(
        &trials,
        |(k, t)| push_trial(t, &touchdowns[*k]),
        |d, _| progress(d, total),
    );
    let stepped = parallel(
        &steps,
        |(_, _, path, seed)| step_trial(path, *seed, plan.placement),
        |d, _| progress(trials.len() + d, total),
    );
    let mut report = format!(
        "## Push recovery (push.xml, 0.1 s pushes in single support, {} placement)\n\n",
        plan.placement
    );
    let columns: Vec<String> = plan
        .fractions
        .iter()
        .flat_map(|f| [format!("+ at {f}"), format!("− at {f}")])
        .collect();
    for (k, &speed) in plan.speeds.iter().enumerate() {
        let mut rows = Vec::new();
        let mut largest = None;
        for &magnitude in &plan.impulses {
            let cells: Vec<(bool, String)> = trials
                .iter()
                .zip(&pushes)
                .filter(|((kk, t), _)| *kk == k && t.impulse.abs() == magnitude)
                .map(|(_, r)| {
                    r.as_ref().map_or((false, "error".into()), |o| {
                        (
                            o.passed(),
                            if o.fell {
                                "fall".into()
                            } else {
                                format!("{:.2}", o.max_error)
                            },
                        )
                    })
                })
                .collect();
            if cells.iter().all(|(p, _)| *p) && largest.is_none_or(|l| l < magnitude) {
                largest = Some(magnitude);
            }
            rows.push((
                format!("{magnitude} N·s"),
                cells.into_iter().map(|(_, c)| c).collect(),
            ));
        }
        let _ = writeln!(
            report,
            "{speed} m/s — cells: fall, or the largest touchdown speed error from the 3rd \
             touchdown after the push (pass ≤ {RECOVERY_BAND}); largest impulse passing every \
             case: {}\n",
            largest.map_or("none".into(), |l| format!("{l} N·s"))
        );
        report.push_str(&markdown_table("impulse", &columns, &rows));
        report.push('\n');
    }
    let _ = writeln!(
        report,
        "## Single steps at x = {STEP_X} m ({STEP_TRIAL_S} s at 0.3 m/s): runs without a fall, \
         exact sensors and {} noise seeds\n",
        plan.seeds
    );
    let mut rows = Vec::new();
    for &h in &plan.heights {
        let mut cells = Vec::new();
        for up in [true, false] {
            let runs: Vec<bool> = steps
                .iter()
                .zip(&stepped)
                .filter(|((hh, uu, _, _), _)| *hh == h && *uu == up)
                .map(|(_, r)| matches!(r, Ok((true, _))))
                .collect();
            cells.push(cell(runs[0]));
            cells.push(format!(
                "{}/{}",
                runs[1..].iter().filter(|p| **p).count(),
                runs.len() - 1
            ));
        }
        rows.push((format!("{:.0} cm", h * 100.0), cells));
    }
    let columns = ["up, exact", "up, noise", "down, exact", "down, noise"].map(String::from);
    report.push_str(&markdown_table("height", &columns, &rows));
    let failed: usize = pushes
        .iter()
        .flatten()
        .map(|o| o.hqp_failed_ticks)
        .chain(stepped.iter().flatten().map(|s| s.1))
        .sum();
    let _ = writeln!(
        report,
        "\nA level of the whole-body QP failed on {failed} ticks of the push and step trials."
    );
    Ok(report)
}

/// A margin table as Markdown: one row per value, one column per case, "pass"/"fall" cells.
pub fn markdown_table(title: &str, columns: &[String], rows: &[(String, Vec<String>)]) -> String {
    let mut out = format!("| {title} | {} |\n|---|", columns.join(" | "));
    out.push_str(&"---|".repeat(columns.len()));
    out.push('\n');
    for (label, cells) in rows {
        let _ = writeln!(out, "| {label} | {} |", cells.join(" | "));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_push_lands_in_the_stance_after_touchdown_6() {
        let td = [0.5, 0.7, 0.9, 1.1, 1.3, 1.5, 1.8, 2.0];
        let trial = PushTrial {
            speed: 0.3,
            fraction: 0.5,
            impulse: -2.0,
            placement: PlacementVelocity::Measured,
        };
        let p = push_for(&trial, &td).unwrap();
        assert!((p.time - 1.65).abs() < 1e-12);
        assert_eq!((p.impulse, p.duration), (-2.0, 0.1));
        assert!(push_for(&trial, &td[..6]).is_none());
    }

    #[test]
    fn push_times_and_magnitudes_are_checked() {
        assert!(MarginPlan::default().validate().is_ok());
        for (fractions, impulses, bad) in [
            (vec![0.1, 1.0], vec![5.0], "--fractions: 1"),
            (vec![-0.1], vec![5.0], "--fractions: -0.1"),
            (vec![0.5], vec![0.0], "--impulses: 0"),
            (vec![0.5], vec![f64::NAN], "--impulses: NaN"),
        ] {
            let plan = MarginPlan {
                fractions,
                impulses,
                ..Default::default()
            };
            assert!(plan.validate().unwrap_err().starts_with(bad), "{bad}");
        }
    }

    #[test]
    fn step_scenes_put_the_edge_at_step_x() {
        let models = Path::new("/m");
        let up = step_scene(models, 0.05, true);
        assert!(
            up.contains(r#"pos="3 0 0.025" size="1.5 0.25 0.025""#),
            "{up}"
        );
        assert!(up.contains(r#"<include file="/m/biped.xml"/>"#));
        let down = step_scene(models, 0.04, false);
        // The platform's far edge is at STEP_X.
        let platform = down.split("name=\"platform\"").nth(1).unwrap();
        let field = |name: &str| -> f64 {
            let rest = platform.split(&format!("{name}=\"")).nth(1).unwrap();
            rest.split(' ').next().unwrap().parse().unwrap()
        };
        assert!(
            (field("pos") + field("size") - STEP_X).abs() < 1e-4,
            "{down}"
        );
    }
}
