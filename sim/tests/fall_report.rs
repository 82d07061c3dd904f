//! `slipwalk falls` against independent runs: it reports exactly the seeds that fall, each
//! once, and its counts add up.

use slipwalk_sim::fall_cause::{FallsPlan, FallsReport, run_falls};
use slipwalk_sim::scene;
use slipwalk_sim::walk::{self, WalkOptions};

#[test]
fn the_report_lists_the_seeds_that_fall() {
    let course = scene::resolve("course").unwrap();
    let plan = FallsPlan {
        scene: course.clone(),
        seeds: 1..=12,
        speed: 0.3,
        duration: 20.0,
        noise_scale: 1.0,
    };
    let report = run_falls(&plan, |_, _| {}).unwrap();
    let fell: Vec<u64> = plan
        .seeds
        .clone()
        .filter(|&seed| {
            let options = WalkOptions {
                noise: Some(seed),
                ..WalkOptions::new(course.clone())
            };
            walk::run(&options).unwrap().summary.fell
        })
        .collect();
    let reported: Vec<u64> = report.falls.iter().map(|f| f.seed).collect();
    assert_eq!(reported, fell);
    assert!(
        !fell.is_empty(),
        "no seed of 1-12 falls (2 and 10 did when this was written): pick seeds that do"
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
    for f in &report.falls {
        assert!(
            md.contains(&format!("| {} | {:.2} |", f.seed, f.time)),
            "{md}"
        );
    }
    assert!(
        md.starts_with("# Falls: course, noise seeds 1–12, 0.3 m/s"),
        "{md}"
    );
    // A scaled noise says so in the title.
    let scaled = FallsReport {
        plan: FallsPlan {
            noise_scale: 0.1,
            ..plan
        },
        falls: Vec::new(),
    };
    let md = scaled.markdown();
    assert!(
        md.starts_with("# Falls: course, noise seeds 1–12 (σ × 0.1), 0.3 m/s"),
        "{md}"
    );
    assert!(md.contains("12 of 12 walk"), "{md}");
}
