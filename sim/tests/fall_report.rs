//! `slipwalk falls` against independent runs: it reports exactly the seeds that fall, each
//! once, and its counts add up.

use slipwalk::placement_velocity::PlacementVelocity;
use slipwalk_sim::fall_cause::{FallsPlan, FallsReport, Runs, run_falls};
use slipwalk_sim::scene;
use slipwalk_sim::walk::{self, WalkOptions};

#[test]
fn the_report_lists_the_seeds_that_fall() {
    let course = scene::resolve("course").unwrap();
    let seeds = 53..=64;
    let plan = FallsPlan {
        scene: course.clone(),
        runs: Runs::Noise {
            seeds: seeds.clone(),
            scale: 1.0,
        },
        speed: 0.3,
        duration: 20.0,
        placement: PlacementVelocity::Measured,
    };
    let report = run_falls(&plan, |_, _| {}).unwrap();
    let summaries: Vec<(u64, _)> = seeds
        .clone()
        .map(|seed| {
            let options = WalkOptions {
                noise: Some(seed),
                ..WalkOptions::new(course.clone())
            };
            (seed, walk::run(&options).unwrap().summary)
        })
        .collect();
    let fell: Vec<u64> = summaries
        .iter()
        .filter(|(_, s)| s.fell)
        .map(|(seed, _)| *seed)
        .collect();
    let failed: usize = summaries.iter().map(|(_, s)| s.hqp_failed_ticks).sum();
    assert_eq!(report.hqp_failed_ticks, failed);
    let reported: Vec<u64> = report.falls.iter().map(|f| f.run).collect();
    assert_eq!(reported, fell);
    // Every run's end, a fall's where it fell.
    let ids: Vec<u64> = report.ends.iter().map(|e| e.0).collect();
    assert_eq!(ids, seeds.collect::<Vec<_>>());
    for f in &report.falls {
        assert!(report.ends.contains(&(f.run, f.x)), "{f:?}");
    }
    assert!(
        !fell.is_empty(),
        "no seed of 53-64 falls (53, 57 and 64 did when this was written): pick seeds that do"
    );
    let counted: usize = report
        .counts()
        .iter()
        .map(|(_, c)| c.iter().sum::<usize>())
        .sum();
    assert_eq!(counted, fell.len());
    let md = report.markdown();
    assert!(
        md.contains(&format!("{} of 12 walk", 12 - fell.len())),
        "{md}"
    );
    assert!(md.contains(&format!("QP failed on {failed} ticks")), "{md}");
    for f in &report.falls {
        assert!(
            md.contains(&format!("| {} | {:.2} |", f.run, f.time)),
            "{md}"
        );
    }
    assert!(
        md.starts_with("# Falls: course, noise seeds 53–64, 0.3 m/s"),
        "{md}"
    );
    // A scaled noise says so in the title.
    let scaled = FallsReport {
        plan: FallsPlan {
            runs: Runs::Noise {
                seeds: 1..=12,
                scale: 0.1,
            },
            ..plan
        },
        ends: Vec::new(),
        falls: Vec::new(),
        hqp_failed_ticks: 0,
    };
    let md = scaled.markdown();
    assert!(
        md.starts_with("# Falls: course, noise seeds 1–12 (σ × 0.1), 0.3 m/s"),
        "{md}"
    );
    assert!(md.contains("12 of 12 walk"), "{md}");
}

#[test]
fn the_report_lists_the_start_shifts_that_fall() {
    let course = scene::resolve("course").unwrap();
    // 0 and 37 mm: the 37 mm start lands on the far edge of the 10 cm stair and falls at
    // 3.25 s.
    let (count, step) = (2, 0.037);
    let runs = Runs::Shifts { count, step };
    let plan = FallsPlan {
        scene: course.clone(),
        runs: runs.clone(),
        speed: 0.3,
        duration: 5.0,
        placement: PlacementVelocity::Measured,
    };
    let report = run_falls(&plan, |_, _| {}).unwrap();
    let fell: Vec<u64> = (0..count)
        .filter(|&k| {
            let options = WalkOptions {
                duration: 5.0,
                start_shift: step * k as f64,
                ..WalkOptions::new(course.clone())
            };
            walk::run(&options).unwrap().summary.fell
        })
        .collect();
    let reported: Vec<u64> = report.falls.iter().map(|f| f.run).collect();
    assert_eq!(reported, fell);
    assert!(fell.contains(&1), "the 37 mm start walked: {fell:?}");
    let md = report.markdown();
    assert!(
        md.starts_with(
            "# Falls: course, exact sensors, start shifted by 0–37 mm in steps of 37 mm"
        ),
        "{md}"
    );
    assert!(md.contains("| shift (mm) | t (s) |"), "{md}");
    assert!(md.contains("| 37 | "), "{md}");
}
