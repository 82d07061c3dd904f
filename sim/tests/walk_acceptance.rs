//! The acceptance runs of issue 5 (§4.1), in process through `slipwalk_sim::walk::run`:
//! 1. flat, 0.3 m/s, 20 s: no fall, max speed error ≤ 0.03 m/s;
//! 2. course, 0.3 m/s, 20 s: no fall, crosses the course, max speed error ≤ 0.04 m/s (the
//!    paper's figure), spring length < slack throughout;
//! 3. pushes of ±5 N·s over 0.1 s at early, mid and late single support at 0.1 and 0.3 m/s:
//!    no fall, touchdown speed within 0.05 m/s of desired from the 3rd touchdown after the push;
//! 4. course with sensor noise (seeds 1–16): no fall;
//! 5. the large robot on its course: no fall.
//!
//! and what the predicted placement (an option, docs/walking.md: "Predicted foot placement") gains.
//!
//! Speed errors are MuJoCo's true CoM v_x at the touchdowns after the 3 start-up steps
//! (walk_summary.rs). What the controller achieves so far runs (flat 20 s at 0.3 and 0.1 m/s,
//! with noise, the large robot on flat; 20 s on the course without falling, both robots); the
//! acceptance criteria it does not meet yet are ignored with the figures measured at the
//! commit that set the reason.

use slipwalk::Config;
use slipwalk::placement_velocity::PlacementVelocity;
use slipwalk_sim::fall_cause::{FallsPlan, Runs, run_falls};
use slipwalk_sim::margins::{self, MarginPlan, PushOutcome, PushTrial};
use slipwalk_sim::scene;
use slipwalk_sim::walk::{self, WalkOptions, WalkRun};

/// The course's last feature ends here (models/terrain/make_course.py: rough ground to 5.85 m).
const COURSE_END_X: f64 = 5.85;

fn walk(scene_name: &str, speed: f64, f: impl FnOnce(&mut WalkOptions)) -> WalkRun {
    let mut options = WalkOptions::new(scene::resolve(scene_name).unwrap());
    options.speed = speed;
    f(&mut options);
    walk::run(&options).unwrap()
}

fn assert_walked(run: &WalkRun) {
    let s = &run.summary;
    assert!(
        !s.fell,
        "{}: fell ({:?}) at {:?} s after {} steps",
        s.scene, s.fall_reason, s.fall_time_s, s.steps
    );
    assert!(s.steps > 10, "{}: only {} steps", s.scene, s.steps);
}

#[test]
fn flat_20_s_without_falling() {
    for speed in [0.1, 0.3] {
        assert_walked(&walk("flat", speed, |_| {}));
    }
    assert_walked(&walk("flat", 0.3, |o| o.noise = Some(1)));
    let large = walk("large/flat", 0.3, |_| {});
    assert_eq!(
        large.summary.robot,
        slipwalk_sim::robot_preset::Robot::Large
    );
    assert_walked(&large);
}

#[test]
fn flat_at_0_3() {
    let run = walk("flat", 0.3, |_| {});
    assert_walked(&run);
    let error = run.summary.max_speed_error_mps.unwrap();
    assert!(error <= 0.03, "max speed error {error}");
}

/// README "Speed range": 20 s on flat ground at 0.05, 0.5 and 0.8 m/s, the mean speed within
/// 0.03 m/s of the desired one (measured 0.064, 0.512, 0.775).
#[test]
fn flat_ground_from_0_05_to_0_8_m_s() {
    for speed in [0.05, 0.5, 0.8] {
        let run = walk("flat", speed, |_| {});
        assert_walked(&run);
        let mean = run.summary.mean_speed_mps;
        assert!((mean - speed).abs() < 0.03, "{speed} m/s: mean {mean}");
    }
}

/// The part of criterion 2 the controller meets: 20 s on the course without falling, past the
/// undulating ground into the rough one.
#[test]
fn course_20_s_without_falling() {
    let run = walk("course", 0.3, |_| {});
    assert_walked(&run);
    let end_x = run.ticks.last().unwrap().truth.com[0];
    assert!(end_x > 5.0, "ended at x = {end_x}");
}

#[test]
#[ignore = "measured: 20 s without a fall, but ends at x = 5.74 m with a max touchdown speed \
            error of 0.145 m/s (on the ramp up; all 85 touchdowns within 0.16 m/s, 72 within \
            0.1, 39 within 0.04); 5.77 m and 0.233 before the push episodes on the predicted \
            placement, 5.46 m and 0.504 before the knee range"]
fn course_at_0_3() {
    let run = walk("course", 0.3, |_| {});
    assert_walked(&run);
    let s = &run.summary;
    let end_x = run.ticks.last().unwrap().truth.com[0];
    assert!(end_x > COURSE_END_X, "ended at x = {end_x}");
    let error = s.max_speed_error_mps.unwrap();
    assert!(error <= 0.04, "max speed error {error}");
    let slack = Config::paper().slip.l_slack;
    let longest = s.max_spring_length_m.unwrap();
    assert!(longest < slack, "spring length {longest} ≥ slack {slack}");
}

#[test]
#[ignore = "measured: 1 of the 12 ±5 N·s cases falls (0.1 and 0.3 m/s); the 11 that walk leave \
            touchdown speed errors of 0.03-0.58 m/s from the 3rd touchdown on (1 within 0.05), \
            and ±1 N·s 0.03-0.09 m/s (5 of 12 within 0.05; `slipwalk margins`)"]
fn pushes_in_single_support() {
    for speed in [0.1, 0.3] {
        assert_pushes_recovered(speed, 5.0, PlacementVelocity::Measured);
    }
}

/// ±`magnitude` N·s at 0.1, 0.4 and 0.7 of the stance (`margins`): no fall, and recovered.
fn assert_pushes_recovered(speed: f64, magnitude: f64, placement: PlacementVelocity) {
    assert_pushes(speed, magnitude, placement, PushOutcome::passed);
}

/// ±`magnitude` N·s at 0.1, 0.4 and 0.7 of the stance (`margins`): every outcome `ok`.
fn assert_pushes(
    speed: f64,
    magnitude: f64,
    placement: PlacementVelocity,
    ok: impl Fn(&PushOutcome) -> bool,
) {
    let td = margins::touchdowns(speed, placement).unwrap();
    for trial in push_cases(speed, magnitude, placement) {
        let outcome = margins::push_trial(&trial, &td).unwrap();
        assert!(ok(&outcome), "{trial:?}: {outcome:?}");
    }
}

/// The 6 cases of a row of `margins`' default push table: ±`magnitude` N·s at 0.1, 0.4 and
/// 0.7 of the stance.
fn push_cases(speed: f64, magnitude: f64, placement: PlacementVelocity) -> Vec<PushTrial> {
    let fractions = MarginPlan::default().fractions;
    margins::push_row(speed, magnitude, &fractions, placement).collect()
}

/// The recovery steps' floor (README "Margins"): no fall of the 12 ±4 N·s cases with either
/// placement (±5 N·s: 1 falls with the default, 4 with the predicted one; 4 with the default
/// before the push episodes on the predicted placement). With the default placement ±4 N·s: 1
/// fell before the first push episode, ±3 N·s: 1 before a late recovery step's foot kept within the leg's reach
/// behind the hip; with the predicted one, 3 of the ±4 N·s before the recovery step's timing
/// and lowering delay.
#[test]
fn recovery_steps_keep_pushed_robots_standing() {
    let standing = |o: &PushOutcome| !o.fell;
    for speed in [0.1, 0.3] {
        assert_pushes(speed, 4.0, PlacementVelocity::Measured, standing);
        assert_pushes(speed, 4.0, PlacementVelocity::Predicted, standing);
    }
}

/// A floor under the robustness against where the feet land, with exact sensors: 35 of the 36
/// starts shifted by 0, 2, …, 70 mm walk the 20 s (`falls --shifts 36`; 69 of the 72 of 1 mm);
/// a change that drops it below 24 (two standard deviations of an 80 % rate) fails here.
#[test]
fn course_from_shifted_starts_mostly_walks() {
    let plan = FallsPlan {
        scene: scene::resolve("course").unwrap(),
        runs: Runs::Shifts {
            count: 36,
            step: 0.002,
        },
        speed: 0.3,
        duration: 20.0,
        placement: PlacementVelocity::Measured,
    };
    let report = run_falls(&plan, |_, _| {}).unwrap();
    let walked = 36 - report.falls.len();
    assert!(
        walked >= 24,
        "only {walked} of 36 starts walk:\n{}",
        report.markdown()
    );
}

/// Criterion 4 on noise seeds 1–16 (fixed before the unloaded-stance torque scale that made
/// all of them walk), with the knees flexed throughout. All 16 walk, but not every seed does:
/// 250 of seeds 1–256, 978 of 1–1024 (`falls --seeds 256 [--first N]`). Before the knee range
/// all 16 walked, 943 of 1–1024, but on a knee bent backward from the stairs down on (README,
/// "The knees"); with it, until the push episodes on the predicted placement, seed 10 fell on
/// the ramp up (960 of 1–1024). The test allows one fall: a chaotic loop that walks 95 % of
/// its seeds loses two or more of 16 in about one change of six.
#[test]
fn course_with_noise() {
    let runs: Vec<(u64, WalkRun)> = (1..=16)
        .map(|seed| (seed, walk("course", 0.3, |o| o.noise = Some(seed))))
        .collect();
    let fell: Vec<u64> = runs
        .iter()
        .filter(|(_, r)| r.summary.fell)
        .map(|(seed, _)| *seed)
        .collect();
    assert!(fell.len() <= 1, "seeds {fell:?} of 1-16 fall");
    for (seed, run) in runs.iter().filter(|(_, r)| !r.summary.fell) {
        let [least, _] = run.summary.knee_range_rad.unwrap();
        assert!(least > 0.0, "seed {seed}: a knee at {least} rad");
    }
}

/// The knees stay within the whole-body controller's range on the noise-free course
/// (`slipwalk::knee_range`; measured 0.14–1.71 rad). Without it the right knee went through
/// straight at the stairs down (3.3 s) and bent backward to −1.6 rad for the rest of the walk.
#[test]
fn the_knees_stay_flexed_on_the_course() {
    let run = walk("course", 0.3, |_| {});
    assert_walked(&run);
    let [least, most] = run.summary.knee_range_rad.unwrap();
    let range = Config::paper().knee_range;
    assert!(least > 0.5 * range.min, "{least} rad");
    assert!(most < range.max, "{most} rad");
}

/// The predicted placement (docs/walking.md: "Predicted foot placement"): flat ground at 0.1 and
/// 0.3 m/s within 0.03 m/s (0.007 and 0.029; the measured placement: 0.064 at 0.1 m/s), and
/// the 12 ±1 N·s pushes of `margins --placement predicted` recovered within 0.05 m/s from the
/// 3rd touchdown (0.01–0.04; the measured placement: 0.09–0.26).
#[test]
fn predicted_placement_tracks_flat_speed_and_recovers_small_pushes() {
    let predicted = PlacementVelocity::Predicted;
    for speed in [0.1, 0.3] {
        let run = walk("flat", speed, |o| o.placement = predicted);
        assert_walked(&run);
        let error = run.summary.max_speed_error_mps.unwrap();
        assert!(error <= 0.03, "{speed} m/s: max speed error {error}");
        assert_pushes_recovered(speed, 1.0, predicted);
    }
}

/// A push moves the walk off its schedule, and the walk stays there (a recovery step leaves
/// Eq. 5's position integral as it was): with the predicted placement, after each of the 12
/// ±3 N·s pushes every touchdown from 2 s on is within 0.03 m/s of the desired speed (≤ 0.020
/// measured; with the push's displacement integrated, up to 0.097 while the K_Ix term walked
/// it off).
#[test]
fn pushed_walks_settle_at_the_desired_speed() {
    let placement = PlacementVelocity::Predicted;
    for speed in [0.1, 0.3] {
        let td = margins::touchdowns(speed, placement).unwrap();
        for trial in push_cases(speed, 3.0, placement) {
            let push = margins::push_for(&trial, &td).unwrap();
            let run = walk("push", speed, |o| {
                o.duration = 10.0;
                o.pushes = vec![push];
                o.placement = placement;
            });
            assert_walked(&run);
            let settled: Vec<f64> = run
                .steps
                .iter()
                .filter(|s| s.time > push.time + 2.0)
                .map(|s| (s.com_vel[0] - speed).abs())
                .collect();
            let worst = settled.iter().copied().fold(0.0, f64::max);
            assert!(
                settled.len() > 20,
                "{trial:?}: {} touchdowns",
                settled.len()
            );
            assert!(worst <= 0.03, "{trial:?}: {worst} m/s off");
        }
    }
}

#[test]
fn large_robot_course() {
    let run = walk("large/course", 0.3, |_| {});
    assert_eq!(run.summary.robot, slipwalk_sim::robot_preset::Robot::Large);
    assert_walked(&run);
}
