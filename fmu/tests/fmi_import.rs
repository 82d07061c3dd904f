//! The packaged `.fmu` loaded through the `fmi` crate's import API (what a Rust master does):
//! instantiate, initialize, step 1 s of a standing pose, and step back with an FMUstate.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::CoSimulation;
use fmi::fmi2::instance::Common as _;
use fmi::traits::{FmiImport, FmiInstance, FmiStatus};
use slipwalk_fmu::package::{built_library, write_fmu};

/// Packages the cdylib cargo built beside this test into a temporary `.fmu`.
fn packaged_fmu() -> std::path::PathBuf {
    let exe = std::env::current_exe().unwrap();
    let profile = exe.parent().and_then(|d| d.parent()).unwrap();
    let fmu = profile.join("fmu-test/SlipwalkController.fmu");
    write_fmu(&built_library(profile), &fmu).expect("the cdylib is built with the tests");
    fmu
}

const INPUTS: [u32; 12] = [15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26];
const POSE: [f64; 12] = [
    -0.512045, 0.764686, -0.25264, 0.764686, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 9.81,
];
const TORQUES: [u32; 4] = [29, 30, 31, 32];

#[test]
fn the_fmi_crate_loads_and_steps_the_packaged_fmu() {
    let import: Fmi2Import = fmi::import::from_path(packaged_fmu()).expect("import");
    assert_eq!(import.model_description().guid, slipwalk_fmu::guid());
    let mut fmu = import
        .instantiate_cs("rust-master", false, true)
        .expect("instantiate");
    assert_eq!(FmiInstance::get_version(&fmu), "2.0");
    fmu.set_real(&INPUTS, &POSE).unwrap();
    fmu.set_boolean(&[27, 28], &[1, 1]).unwrap();
    FmiInstance::enter_initialization_mode(&mut fmu, None, 0.0, Some(1.0)).unwrap();
    FmiInstance::exit_initialization_mode(&mut fmu).unwrap();
    let mut torque = [0.0; 4];
    let mut status = [0];
    let mut t = 0.0;
    for _ in 0..250 {
        fmu.do_step(t, 0.002, true).unwrap();
        t += 0.002;
    }
    fmu.get_real(&TORQUES, &mut torque).unwrap();
    fmu.get_integer(&[42], &mut status).unwrap();
    assert!(torque.iter().all(|v| v.is_finite()) && torque.iter().any(|v| *v != 0.0));
    assert_eq!(status[0], 0, "standing on the held pose");

    let state = fmu.get_fmu_state().unwrap();
    let bytes = fmu.serialize_fmu_state(&state).unwrap();
    for _ in 0..100 {
        fmu.do_step(t, 0.002, true).unwrap();
        t += 0.002;
    }
    let mut ahead = [0.0; 4];
    fmu.get_real(&TORQUES, &mut ahead).unwrap();
    let restored = fmu.deserialize_fmu_state(&bytes).unwrap();
    fmu.set_fmu_state(&restored).ok().expect("restore");
    t = 0.5;
    for _ in 0..100 {
        fmu.do_step(t, 0.002, true).unwrap();
        t += 0.002;
    }
    let mut again = [0.0; 4];
    fmu.get_real(&TORQUES, &mut again).unwrap();
    assert_eq!(again, ahead);
    // An illegal call through the import API is refused, not fatal.
    assert!(FmiInstance::enter_initialization_mode(&mut fmu, None, 0.0, None).is_err());
    FmiInstance::terminate(&mut fmu).unwrap();
}
