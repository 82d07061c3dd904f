//! controller/src/params/robot.rs and the MJCF robots must describe the same robot: every
//! number the planar model uses is read from the compiled MuJoCo model (not from the XML text)
//! and compared with the params preset. Also checks the structure the model assumes (joint
//! order, types and axes, anchors at body origins, aligned inertia frames, no armature,
//! damping, friction loss or stiffness), so editing one side without the other fails here.

use mujoco_rs::prelude::*;
use slipwalk::params::{LinkParams, RobotParams};
use slipwalk_tests::models_dir;

/// Relative agreement for numbers both sides write with the same decimals.
const TOLERANCE: f64 = 1e-12;

fn close(what: &str, mujoco: f64, params: f64) {
    let err = (mujoco - params).abs() / params.abs().max(1.0);
    assert!(err <= TOLERANCE, "{what}: MJCF {mujoco} vs params {params}");
}

struct Robot {
    model: MjModel,
}

impl Robot {
    fn load(file: &str) -> Self {
        let path = models_dir().join(file);
        let model =
            MjModel::from_xml(&path).unwrap_or_else(|e| panic!("{}: {e:?}", path.display()));
        Self { model }
    }

    fn id(&self, kind: MjtObjBase, name: &str) -> usize {
        self.model
            .name_to_id(kind, name)
            .unwrap_or_else(|| panic!("no {kind:?} named {name}"))
    }

    /// A body's mass properties and placement against a link and the expected parent offset.
    fn check_link(&self, body: &str, link: &LinkParams, parent: &str, offset_z: f64) {
        let m = &self.model;
        let b = self.id(MjtObjBase::mjOBJ_BODY, body);
        close(&format!("{body} mass"), m.body_mass()[b], link.mass);
        close(
            &format!("{body} inertia (y)"),
            m.body_inertia()[b][1],
            link.inertia,
        );
        let ipos = m.body_ipos()[b];
        close(&format!("{body} CoM x"), ipos[0], link.com.x);
        close(&format!("{body} CoM z"), ipos[2], link.com.y);
        assert_eq!(ipos[1], 0.0, "{body}: CoM off the body's x–z plane");
        assert_eq!(
            m.body_iquat()[b],
            [1.0, 0.0, 0.0, 0.0],
            "{body}: inertia frame not aligned"
        );
        assert_eq!(
            m.body_quat()[b],
            [1.0, 0.0, 0.0, 0.0],
            "{body}: body frame rotated"
        );
        assert_eq!(
            m.body_parentid()[b] as usize,
            self.id(MjtObjBase::mjOBJ_BODY, parent)
        );
        let pos = m.body_pos()[b];
        assert_eq!(pos[0], 0.0, "{body}: joint not on the parent's axis");
        close(&format!("{body} offset z"), pos[2], offset_z);
    }
}

fn check(file: &str, p: RobotParams) {
    let r = Robot::load(file);
    let m = &r.model;
    let total: f64 = m.body_mass().iter().sum();
    close("total mass", total, p.total_mass());

    // Joint layout the tree in controller/src/model/tree.rs assumes.
    let names = ["x", "z", "pitch", "hip_r", "knee_r", "hip_l", "knee_l"];
    let (slide, hinge) = (MjtJoint::mjJNT_SLIDE, MjtJoint::mjJNT_HINGE);
    let types = [slide, slide, hinge, hinge, hinge, hinge, hinge];
    let axes = [
        [1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ];
    assert_eq!(m.ffi().njnt, 7);
    for (j, name) in names.iter().enumerate() {
        assert_eq!(
            r.id(MjtObjBase::mjOBJ_JOINT, name),
            j,
            "joint {name} out of order"
        );
        assert_eq!(m.jnt_type()[j], types[j], "joint {name} type");
        assert_eq!(m.jnt_axis()[j], axes[j], "joint {name} axis");
        assert_eq!(
            m.jnt_pos()[j],
            [0.0; 3],
            "joint {name} anchor not at its body origin"
        );
        assert_eq!(m.jnt_stiffness()[j], 0.0, "joint {name} stiffness");
        assert_eq!(m.dof_armature()[j], 0.0, "dof {name} armature");
        assert_eq!(m.dof_damping()[j], 0.0, "dof {name} damping");
        assert_eq!(m.dof_frictionloss()[j], 0.0, "dof {name} friction loss");
    }
    assert!(
        m.body_gravcomp().iter().all(|g| *g == 0.0),
        "gravity compensation"
    );
    close("gravity", -m.opt().gravity[2], p.gravity);
    assert_eq!([m.opt().gravity[0], m.opt().gravity[1]], [0.0, 0.0]);

    // The torso body may start anywhere, but q_x, q_z must be the hip's world position: the
    // slides' reference positions equal the body position (qpos = body pos + qpos - ref).
    let torso = r.id(MjtObjBase::mjOBJ_BODY, "torso");
    let start = m.body_pos()[torso];
    assert_eq!(
        [m.qpos0()[0], m.qpos0()[1]],
        [start[0], start[2]],
        "slide refs ≠ torso position"
    );
    r.check_link("torso", &p.torso, "world", start[2]);
    let torso_geom = r.id(MjtObjBase::mjOBJ_GEOM, "torso");
    close(
        "torso length (capsule)",
        2.0 * m.geom_size()[torso_geom][1],
        p.torso.length,
    );
    close(
        "torso capsule centre",
        m.geom_pos()[torso_geom][2],
        0.5 * p.torso.length,
    );
    let imu = r.id(MjtObjBase::mjOBJ_SITE, "imu");
    close("imu x", m.site_pos()[imu][0], p.imu_position.x);
    close("imu z", m.site_pos()[imu][2], p.imu_position.y);

    for side in ["r", "l"] {
        r.check_link(&format!("thigh_{side}"), &p.thigh, "torso", 0.0);
        r.check_link(
            &format!("shank_{side}"),
            &p.shank,
            &format!("thigh_{side}"),
            -p.thigh.length,
        );
        let shank = r.id(MjtObjBase::mjOBJ_BODY, &format!("shank_{side}"));
        let site = r.id(MjtObjBase::mjOBJ_SITE, &format!("foot_{side}"));
        assert_eq!(m.site_bodyid()[site] as usize, shank);
        let sp = m.site_pos()[site];
        assert_eq!(sp[0], 0.0);
        close("foot site z", sp[2], -p.shank.length);
        let geom = r.id(MjtObjBase::mjOBJ_GEOM, &format!("foot_{side}"));
        assert_eq!(
            m.geom_pos()[geom],
            sp,
            "foot sphere not centred on the foot site"
        );
        close("foot radius", m.geom_size()[geom][0], p.foot_radius);
        close("foot friction", m.geom_friction()[geom][0], p.friction);
        assert!(
            m.geom_priority()[geom] > 0,
            "foot friction must win over the terrain's"
        );
    }

    assert_eq!(m.ffi().nu, 4);
    for (a, name) in ["hip_r", "knee_r", "hip_l", "knee_l"].iter().enumerate() {
        assert_eq!(r.id(MjtObjBase::mjOBJ_ACTUATOR, name), a);
        assert_eq!(
            m.actuator_trnid()[a][0] as usize,
            r.id(MjtObjBase::mjOBJ_JOINT, name)
        );
        assert_eq!(m.actuator_gear()[a][0], 1.0);
        let t = p.torque_limit;
        assert_eq!(
            m.actuator_forcerange()[a],
            [-t, t],
            "actuator {name} force range"
        );
        assert_eq!(
            m.actuator_ctrlrange()[a],
            [-t, t],
            "actuator {name} control range"
        );
    }
}

#[test]
fn table2_params_match_biped_xml() {
    check("biped.xml", RobotParams::table2());
}

#[test]
fn large_params_match_biped_large_xml() {
    check("biped_large.xml", RobotParams::large());
}

#[test]
fn mismatched_params_are_detected() {
    // The check is not vacuous: the small robot's file against the large preset must fail.
    let result = std::panic::catch_unwind(|| check("biped.xml", RobotParams::large()));
    assert!(result.is_err());
    let mut p = RobotParams::table2();
    p.thigh.com.y *= 1.001;
    assert!(std::panic::catch_unwind(|| check("biped.xml", p)).is_err());
}
