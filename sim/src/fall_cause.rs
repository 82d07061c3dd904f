//! `slipwalk falls`: walks a scene with `--noise` seeds (or, with exact sensors, from start
//! positions shifted along x) and says where and how each fall began, from MuJoCo's true state
//! (the noise-row figures of docs/walking.md).
//!
//! - **Where**: the box of a corner landing, else the terrain feature under the last foothold
//!   ([`Terrain::under`]; under the CoM if the walk never stepped).
//! - **How**, the first that applies:
//!   - `corner`: one of the last [`LAST_TOUCHDOWNS`] touchdowns put the foot sphere on the
//!     corner of a flat box top ([`Terrain::corner`]);
//!   - `slide`: the stance foot moved faster than [`SLIDE_SPEED`] within [`SLIDE_WINDOW`]
//!     before the first torque of at least [`BIG_TORQUE`] in the last second (or before the
//!     fall, if there is none);
//!   - `other`.

use std::fmt::Write as _;

use crate::parallel::parallel;
use crate::scene::Scene;
use crate::terrain::Terrain;
use crate::walk::{self, TickRecord, WalkError, WalkOptions, WalkRun, stance_pairs};
use slipwalk::placement_velocity::PlacementVelocity;

/// Touchdowns before the fall checked for a corner landing.
pub const LAST_TOUCHDOWNS: usize = 3;
/// Stance-foot speed that counts as sliding, m/s.
pub const SLIDE_SPEED: f64 = 1.0;
/// How long before the first big torque a slide counts, s.
pub const SLIDE_WINDOW: f64 = 0.2;
/// A joint torque of at least this marks the controller fighting the fall, N·m.
pub const BIG_TORQUE: f64 = 60.0;

/// How a fall began.
#[derive(Debug, Clone, PartialEq)]
pub enum Cause {
    /// A touchdown on the corner of the box `feature`, the foot centre at `foot` = [x, z].
    Corner {
        feature: String,
        foot: [f64; 2],
    },
    Slide,
    Other,
}

impl Cause {
    /// Its column in [`FallsReport::counts`].
    pub fn column(&self) -> usize {
        match self {
            Cause::Corner { .. } => 0,
            Cause::Slide => 1,
            Cause::Other => 2,
        }
    }

    /// The report's wording.
    pub fn describe(&self) -> String {
        match self {
            Cause::Corner {
                feature,
                foot: [x, z],
            } => format!("corner of {feature} (foot at x {x:.3}, z {z:.3})"),
            Cause::Slide => "slide".into(),
            Cause::Other => "other".into(),
        }
    }
}

/// One fall.
#[derive(Debug, Clone, PartialEq)]
pub struct Fall {
    /// The run's id in its [`Runs`]: the noise seed, or the shift's k.
    pub run: u64,
    /// When it was detected, s.
    pub time: f64,
    /// True CoM x then, m.
    pub x: f64,
    /// Where it began (see the module doc).
    pub feature: String,
    pub cause: Cause,
}

/// The true centre of the new stance foot at each touchdown of `ticks`, the last first.
fn footholds(ticks: &[TickRecord]) -> impl Iterator<Item = [f64; 2]> + '_ {
    ticks.iter().rev().filter_map(|t| {
        t.diagnostics.touchdown?;
        Some(t.truth.feet[t.diagnostics.stance?.index()])
    })
}

/// Whether the stance foot slid in the window before the first big torque of the last second.
fn slid(ticks: &[TickRecord]) -> bool {
    let Some(end) = ticks.last().map(|t| t.time) else {
        return false;
    };
    let last_second = &ticks[ticks.partition_point(|t| t.time < end - 1.0)..];
    let onset = last_second
        .iter()
        .find(|t| t.torque.iter().any(|tau| tau.abs() >= BIG_TORQUE))
        .map_or(end, |t| t.time);
    stance_pairs(last_second).any(|(a, b, foot)| {
        let (p, q) = (a.truth.feet[foot.index()], b.truth.feet[foot.index()]);
        let speed = (q[0] - p[0]).hypot(q[1] - p[1]) / (b.time - a.time);
        (onset - SLIDE_WINDOW..=onset).contains(&b.time) && speed > SLIDE_SPEED
    })
}

/// Where and how `run` (the run `id` of its [`Runs`]) fell; `None` if it walked.
/// `foot_radius` is the robot's foot sphere, m.
pub fn classify(id: u64, run: &WalkRun, terrain: &Terrain, foot_radius: f64) -> Option<Fall> {
    if !run.summary.fell {
        return None;
    }
    let last = run.ticks.last()?;
    let corner = footholds(&run.ticks)
        .take(LAST_TOUCHDOWNS)
        .find_map(|foot| Some((terrain.corner(foot, foot_radius)?, foot)));
    let (feature, cause) = match corner {
        Some((f, foot)) => (
            f.name.clone(),
            Cause::Corner {
                feature: f.name.clone(),
                foot,
            },
        ),
        None => {
            let x = footholds(&run.ticks)
                .next()
                .map_or(last.truth.com[0], |foot| foot[0]);
            let cause = if slid(&run.ticks) {
                Cause::Slide
            } else {
                Cause::Other
            };
            (terrain.under(x).to_owned(), cause)
        }
    };
    Some(Fall {
        run: id,
        time: last.time,
        x: last.truth.com[0],
        feature,
        cause,
    })
}

/// What differs between the runs of a plan.
#[derive(Debug, Clone, PartialEq)]
pub enum Runs {
    /// Noise seeds, every σ times `scale` ([`WalkOptions::noise_scale`]).
    Noise {
        seeds: std::ops::RangeInclusive<u64>,
        scale: f64,
    },
    /// Exact sensors, the robot's start moved along x by k·`step` m for k = 0..`count`
    /// ([`WalkOptions::start_shift`]): `count` · `step` of one step length samples every phase
    /// of the gait against the terrain.
    Shifts { count: u64, step: f64 },
}

impl Runs {
    /// The runs' ids: the seeds, or k.
    pub fn ids(&self) -> Vec<u64> {
        match self {
            Runs::Noise { seeds, .. } => seeds.clone().collect(),
            Runs::Shifts { count, .. } => (0..*count).collect(),
        }
    }

    /// `base` changed for the run `id`.
    pub fn options(&self, id: u64, base: WalkOptions) -> WalkOptions {
        match *self {
            Runs::Noise { scale, .. } => WalkOptions {
                noise: Some(id),
                noise_scale: scale,
                ..base
            },
            Runs::Shifts { step, .. } => WalkOptions {
                start_shift: id as f64 * step,
                ..base
            },
        }
    }

    /// The report title's words for the runs.
    fn describe(&self) -> String {
        match self {
            Runs::Noise { seeds, scale } if *scale == 1.0 => {
                format!("noise seeds {}–{}", seeds.start(), seeds.end())
            }
            Runs::Noise { seeds, scale } => {
                format!(
                    "noise seeds {}–{} (σ × {scale})",
                    seeds.start(),
                    seeds.end()
                )
            }
            Runs::Shifts { count, step } => format!(
                "exact sensors, start shifted by 0–{} mm in steps of {} mm",
                shortest(1e3 * (count.saturating_sub(1)) as f64 * step),
                shortest(1e3 * step)
            ),
        }
    }

    /// What names a run: "seed" or "shift (mm)".
    pub fn column(&self) -> &'static str {
        match self {
            Runs::Noise { .. } => "seed",
            Runs::Shifts { .. } => "shift (mm)",
        }
    }

    /// The run `id` in the unit of [`Runs::column`].
    pub fn value(&self, id: u64) -> f64 {
        match self {
            Runs::Noise { .. } => id as f64,
            Runs::Shifts { step, .. } => 1e3 * id as f64 * step,
        }
    }

    /// [`Runs::value`] as the report prints it.
    pub fn label(&self, id: u64) -> String {
        shortest(self.value(id))
    }
}

/// `v` to 3 decimals without trailing zeros: 14.3, not 14.299999999999999.
fn shortest(v: f64) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// What `slipwalk falls` runs.
#[derive(Debug, Clone, PartialEq)]
pub struct FallsPlan {
    pub scene: Scene,
    pub runs: Runs,
    pub speed: f64,
    pub duration: f64,
    pub placement: PlacementVelocity,
}

/// The falls of a plan.
#[derive(Debug, Clone, PartialEq)]
pub struct FallsReport {
    pub plan: FallsPlan,
    /// Every run's id and its true CoM x at the end (the fall's, or after the duration), m.
    pub ends: Vec<(u64, f64)>,
    pub falls: Vec<Fall>,
    /// Ticks of all runs on which a level of the whole-body QP failed (summary.json's
    /// `hqp_failed_ticks`, summed).
    pub hqp_failed_ticks: usize,
}

/// Walks every run of `plan` in process; `progress(done, total)` after each run.
pub fn run_falls(
    plan: &FallsPlan,
    progress: impl Fn(usize, usize) + Sync,
) -> Result<FallsReport, WalkError> {
    let model = walk::load_model(&plan.scene.path, walk::Driver::InProcess)?;
    let terrain = Terrain::new(&model);
    let ids = plan.runs.ids();
    let results = parallel(
        &ids,
        |&id| {
            let base = WalkOptions {
                speed: plan.speed,
                duration: plan.duration,
                placement: plan.placement,
                ..WalkOptions::new(plan.scene.clone())
            };
            walk::run(&plan.runs.options(id, base)).map(|run| {
                let radius = run.summary.robot.config().robot.foot_radius;
                let end = run.ticks.last().map_or(f64::NAN, |t| t.truth.com[0]);
                let fall = classify(id, &run, &terrain, radius);
                ((id, end), fall, run.summary.hqp_failed_ticks)
            })
        },
        progress,
    );
    let results = results.into_iter().collect::<Result<Vec<_>, _>>()?;
    Ok(FallsReport {
        plan: plan.clone(),
        ends: results.iter().map(|r| r.0).collect(),
        hqp_failed_ticks: results.iter().map(|r| r.2).sum(),
        falls: results.into_iter().filter_map(|r| r.1).collect(),
    })
}

impl FallsReport {
    /// Falls by feature (in the order they first appear along x) and cause.
    pub fn counts(&self) -> Vec<(String, [usize; 3])> {
        let mut by_x: Vec<&Fall> = self.falls.iter().collect();
        by_x.sort_by(|a, b| a.x.total_cmp(&b.x));
        let mut rows: Vec<(String, [usize; 3])> = Vec::new();
        for f in by_x {
            let i = match rows.iter().position(|(name, _)| *name == f.feature) {
                Some(i) => i,
                None => {
                    rows.push((f.feature.clone(), [0; 3]));
                    rows.len() - 1
                }
            };
            rows[i].1[f.cause.column()] += 1;
        }
        rows
    }

    /// The report as Markdown: the counts, then one row per fall.
    pub fn markdown(&self) -> String {
        let p = &self.plan;
        let runs = p.runs.ids().len();
        let mut out = format!(
            "# Falls: {}, {}, {} m/s, {} s, {} placement\n\n{} of {runs} walk the {} s; {} fall.\n\n\
             A level of the whole-body QP failed on {} ticks of all runs.\n\n\
             | where (last foothold) | falls | corner | slide | other |\n|---|---|---|---|---|\n",
            p.scene.name,
            p.runs.describe(),
            p.speed,
            p.duration,
            p.placement,
            runs - self.falls.len(),
            p.duration,
            self.falls.len(),
            self.hqp_failed_ticks
        );
        for (feature, c) in self.counts() {
            let total: usize = c.iter().sum();
            let _ = writeln!(
                out,
                "| {feature} | {total} | {} | {} | {} |",
                c[0], c[1], c[2]
            );
        }
        out.push_str(
            "\ncorner: a foot centre within the sphere's radius past a flat box's top edge at one \
             of the last 3 touchdowns; slide: the stance foot faster than 1 m/s within 0.2 s \
             before the first torque ≥ 60 N·m.\n\n",
        );
        let _ = writeln!(
            out,
            "| {} | t (s) | CoM x (m) | where | how |\n|---|---|---|---|---|",
            p.runs.column()
        );
        for f in &self.falls {
            let _ = writeln!(
                out,
                "| {} | {:.2} | {:.2} | {} | {} |",
                p.runs.label(f.run),
                f.time,
                f.x,
                f.feature,
                f.cause.describe()
            );
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use slipwalk::model::Foot;

    /// 1 s of right-foot stance at 500 Hz; the foot moves at `foot_speed` (m/s) from 0.8 s on
    /// and the hip torque reaches 80 N·m at 0.9 s.
    fn stance(foot_speed: f64) -> Vec<TickRecord> {
        (0..500)
            .map(|k| {
                let time = 0.002 * f64::from(k);
                let mut t = TickRecord {
                    time,
                    sensors: Default::default(),
                    torque: [0.0; 4],
                    status: slipwalk::Status::Walking,
                    diagnostics: Default::default(),
                    truth: Default::default(),
                    tick_us: 0.0,
                    push_force: 0.0,
                    touch: [0.0; 2],
                    desired_speed: 0.3,
                };
                t.diagnostics.stance = Some(Foot::Right);
                t.truth.feet[0][0] = foot_speed * (time - 0.8).max(0.0);
                if time >= 0.9 {
                    t.torque[0] = 80.0;
                }
                t
            })
            .collect()
    }

    #[test]
    fn runs_are_named_in_their_unit() {
        let shifts = Runs::Shifts {
            count: 54,
            step: 0.0013,
        };
        assert_eq!(shifts.label(11), "14.3");
        assert_eq!(shifts.label(0), "0");
        let mm = Runs::Shifts {
            count: 101,
            step: 0.001,
        };
        assert_eq!(mm.label(100), "100");
        assert_eq!(
            shifts.describe(),
            "exact sensors, start shifted by 0–68.9 mm in steps of 1.3 mm"
        );
        let seeds = Runs::Noise {
            seeds: 3..=9,
            scale: 1.0,
        };
        assert_eq!((seeds.label(7), seeds.ids().len()), ("7".to_owned(), 7));
    }

    #[test]
    fn a_stance_foot_faster_than_the_threshold_before_the_torque_is_a_slide() {
        assert!(slid(&stance(2.0)));
        assert!(!slid(&stance(0.5)), "slower than SLIDE_SPEED");
        assert!(!slid(&stance(0.0)));
        // A slide that starts only after the big torque does not count.
        let mut late = stance(0.0);
        for t in late.iter_mut().filter(|t| t.time > 0.95) {
            t.truth.feet[0][0] = 2.0 * (t.time - 0.95);
        }
        assert!(!slid(&late));
    }
}
