//! Whole controller ticks allocate nothing (DESIGN.md: "A tick must not allocate"): 5 s of
//! walking on models/scenes/flat.xml in MuJoCo — standing, the start-up push, touchdowns with
//! their Eq. 7 optimizations, swing, a stop (speed 0 at 1.5 s) and a new start (0.3 m/s at
//! 3.5 s) — with allocations counted on the test's own thread and only inside
//! `Controller::step`.

use mujoco_rs::prelude::*;
use slipwalk::{Config, Controller, Status};
use slipwalk_sim::actuator_map::ActuatorMap;
use slipwalk_sim::scene;
use slipwalk_sim::sensor_map::{self, SensorMap};
use slipwalk_sim::walk::{self, Driver};

#[path = "../../controller/tests/support/counting_alloc.rs"]
mod counting_alloc;

use counting_alloc::allocations;

#[global_allocator]
static GLOBAL: counting_alloc::Counting = counting_alloc::Counting;

#[test]
fn walking_ticks_do_not_allocate() {
    let path = scene::resolve("flat").unwrap().path;
    let model = walk::load_model(&path, Driver::InProcess).unwrap();
    let sensors = SensorMap::new(&model).unwrap();
    let actuators = ActuatorMap::new(&model).unwrap();
    let threshold = sensor_map::contact_threshold(&model);
    let key = model
        .name_to_id(MjtObjBase::mjOBJ_KEY, "walk_start")
        .unwrap();
    let mut data = model.make_data();
    data.reset_keyframe(key).unwrap();
    let mut controller = Controller::new(Config::paper()).unwrap();
    let substeps = (0.002 / model.opt().timestep).round() as usize;
    let (mut inside, mut touchdowns, mut stood) = (0, 0, false);
    for k in 0..2500 {
        match k {
            750 => controller.set_speed(0.0).unwrap(),
            1750 => controller.set_speed(0.3).unwrap(),
            _ => {}
        }
        data.forward();
        let s = sensors.read(&data).sensors(threshold);
        let before = allocations();
        let out = controller.step(&s);
        inside += allocations() - before;
        touchdowns += u32::from(out.diagnostics.touchdown.is_some());
        stood |= k > 1000 && out.status == Status::Standing;
        if k == 2499 {
            assert_eq!(out.status, Status::Walking);
        }
        actuators.write(&mut data, &out.torque);
        for _ in 0..substeps {
            data.step();
        }
    }
    let probe = std::hint::black_box(vec![1u8; 8]);
    assert!(allocations() > 0 && probe.len() == 8, "the counter counts");
    assert!(touchdowns >= 10, "only {touchdowns} touchdowns in 5 s");
    assert!(stood, "no stop");
    assert_eq!(inside, 0, "allocations inside Controller::step");
}
