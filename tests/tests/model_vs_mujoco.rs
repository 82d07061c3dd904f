//! The planar rigid-body model (controller/src/model) against MuJoCo 3.17 as the peer, on
//! models/biped.xml and models/biped_large.xml at 250 random states (q, q̇) each.
//!
//! Relative error of a quantity A (a matrix or vector, ours) against the reference B:
//!   rel(A, B) = max_ij |A_ij - B_ij| / max_ij |B_ij|,
//! the element-wise max-norm of the difference over the max-norm of the reference (entry-wise
//! relative errors are meaningless for entries that are zero). Every check requires
//! rel ≤ 1e-9 at every state; the worst value per quantity is printed (`--nocapture`).
//!
//! References: D vs mj_fullM; h vs qfrc_bias; feet (site foot_r/foot_l) position vs site_xpos,
//! Jacobian vs mj_jacSite; CoM vs subtree_com of `torso` (the root of the robot), CoM Jacobian
//! vs mj_jacSubtreeCom; posture Jacobian vs the y row of the torso's rotational mj_jacBody;
//! foot J̇ q̇ vs mj_jacDot · q̇ and vs a finite difference of MuJoCo's J q̇ along q̇; CoM J̇ q̇
//! vs the finite difference of mj_jacSubtreeCom · q̇ (MuJoCo has no subtree J̇); the
//! angular momentum about the CoM vs subtree_angmom of `torso` (y, after mj_subtreeVel).

use mujoco_rs::mujoco_c::mj_jacDot;
use mujoco_rs::prelude::*;
use slipwalk::model::{Foot, Jacobian2, ModelTerms, RobotModel, Vector7};
use slipwalk::params::RobotParams;
use slipwalk_tests::{Rng, models_dir};

const STATES: usize = 250;
const TOLERANCE: f64 = 1e-9;
const FD_STEP: f64 = 1e-3;

fn rel(ours: &[f64], reference: &[f64]) -> f64 {
    assert_eq!(ours.len(), reference.len());
    let diff = ours
        .iter()
        .zip(reference)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let scale = reference.iter().map(|b| b.abs()).fold(0.0, f64::max);
    assert!(scale > 0.0, "reference is identically zero");
    diff / scale
}

/// Random states for the comparison.
trait States {
    fn state(&mut self) -> (Vector7, Vector7);
}

impl States for Rng {
    /// Hip x in [-1, 1] m, z in [0.2, 1.2] m, angles in [-π, π], q̇ in [-3, 3].
    fn state(&mut self) -> (Vector7, Vector7) {
        let pi = std::f64::consts::PI;
        let mut q = Vector7::zeros();
        q[0] = self.uniform(-1.0, 1.0);
        q[1] = self.uniform(0.2, 1.2);
        for i in 2..7 {
            q[i] = self.uniform(-pi, pi);
        }
        let qd = Vector7::from_fn(|_, _| self.uniform(-3.0, 3.0));
        (q, qd)
    }
}

/// MuJoCo's view of the robot at one state.
struct Peer<'m> {
    data: MjData<&'m MjModel>,
    torso: usize,
    foot_sites: [usize; 2],
    foot_bodies: [usize; 2],
}

impl<'m> Peer<'m> {
    fn new(model: &'m MjModel) -> Self {
        let body = |n| model.name_to_id(MjtObjBase::mjOBJ_BODY, n).expect(n);
        let site = |n| model.name_to_id(MjtObjBase::mjOBJ_SITE, n).expect(n);
        let foot_sites = [site("foot_r"), site("foot_l")];
        let foot_bodies = foot_sites.map(|s| model.site_bodyid()[s] as usize);
        Self {
            data: model.make_data(),
            torso: body("torso"),
            foot_sites,
            foot_bodies,
        }
    }

    fn set(&mut self, q: &Vector7, qd: &Vector7) {
        self.data.qpos_mut().copy_from_slice(q.as_slice());
        self.data.qvel_mut().copy_from_slice(qd.as_slice());
        self.data.forward();
    }

    /// Rows x and z of a 3×nv row-major Jacobian, flattened (x row, then z row).
    fn planar(j3: &[f64]) -> Vec<f64> {
        let nv = j3.len() / 3;
        assert!(
            j3[nv..2 * nv].iter().all(|v| *v == 0.0),
            "motion out of the x–z plane"
        );
        [&j3[..nv], &j3[2 * nv..]].concat()
    }

    fn foot_jacobian(&self, foot: usize) -> Vec<f64> {
        Self::planar(&self.data.jac_site(true, false, self.foot_sites[foot]).0)
    }

    fn com_jacobian(&mut self) -> Vec<f64> {
        let torso = self.torso;
        Self::planar(&self.data.jac_subtree_com(torso))
    }

    /// J q̇ of the tracked points: feet then CoM, each (x, z).
    fn jacobian_times_qdot(&mut self, qd: &Vector7) -> Vec<f64> {
        let mut out = Vec::new();
        let mut mul = |j: Vec<f64>| {
            for row in j.chunks(7) {
                out.push(row.iter().zip(qd.iter()).map(|(a, b)| a * b).sum());
            }
        };
        mul(self.foot_jacobian(0));
        mul(self.foot_jacobian(1));
        mul(self.com_jacobian());
        out
    }

    /// mj_jacDot · q̇ at a foot site, (x, z).
    fn foot_jdot_qdot(&self, foot: usize, qd: &Vector7) -> Vec<f64> {
        let model = self.data.model();
        let point = self.data.site_xpos()[self.foot_sites[foot]];
        let mut jacp = vec![0.0; 3 * 7];
        // SAFETY: model and data are valid and forward() has run (cdof_dot is current); jacp
        // holds 3 × nv entries; jacr may be null; the body id is in range.
        unsafe {
            mj_jacDot(
                model.ffi(),
                self.data.ffi(),
                jacp.as_mut_ptr(),
                std::ptr::null_mut(),
                &point,
                self.foot_bodies[foot] as i32,
            );
        }
        Self::planar(&jacp)
            .chunks(7)
            .map(|row| row.iter().zip(qd.iter()).map(|(a, b)| a * b).sum())
            .collect()
    }
}

/// Fourth-order central difference of f along s at 0.
fn derivative(mut f: impl FnMut(f64) -> Vec<f64>, h: f64) -> Vec<f64> {
    let (m2, m1, p1, p2) = (f(-2.0 * h), f(-h), f(h), f(2.0 * h));
    (0..m2.len())
        .map(|i| (m2[i] - p2[i] + 8.0 * (p1[i] - m1[i])) / (12.0 * h))
        .collect()
}

fn planar_point(p: &[f64; 3]) -> Vec<f64> {
    vec![p[0], p[2]]
}

fn matrix_rows(m: &Jacobian2) -> Vec<f64> {
    m.transpose().as_slice().to_vec()
}

/// The worst relative error of each compared quantity.
#[derive(Default)]
struct Worst(Vec<(&'static str, f64)>);

impl Worst {
    fn record(&mut self, name: &'static str, err: f64) {
        match self.0.iter_mut().find(|(n, _)| *n == name) {
            Some((_, e)) => *e = e.max(err),
            None => self.0.push((name, err)),
        }
    }
}

fn check_robot(file: &str, params: RobotParams, seed: u64) {
    let path = models_dir().join(file);
    let model = MjModel::from_xml(&path).unwrap_or_else(|e| panic!("{}: {e:?}", path.display()));
    assert_eq!((model.ffi().nq, model.ffi().nv), (7, 7));
    let ours = RobotModel::new(&params).expect("valid params");
    let mut peer = Peer::new(&model);
    let mut rng = Rng(seed);
    let mut worst = Worst::default();
    let mut terms = ModelTerms::default();
    let mut full_m = [0.0; 49];

    for _ in 0..STATES {
        let (q, qd) = rng.state();
        ours.compute(&q, &qd, &mut terms).unwrap();
        peer.set(&q, &qd);

        peer.data.full_m(&mut full_m).unwrap();
        // Row-major from MuJoCo; D is symmetric, compare as stored (transpose = itself).
        let d_ours: Vec<f64> = terms.mass_matrix.transpose().as_slice().to_vec();
        worst.record("D vs mj_fullM", rel(&d_ours, &full_m));
        worst.record(
            "h vs qfrc_bias",
            rel(terms.bias.as_slice(), peer.data.qfrc_bias()),
        );

        for foot in Foot::BOTH {
            let i = foot.index();
            let t = terms.foot(foot);
            let site = planar_point(&peer.data.site_xpos()[peer.foot_sites[i]]);
            worst.record(
                "foot position vs site_xpos",
                rel(t.position.as_slice(), &site),
            );
            worst.record(
                "foot J vs mj_jacSite",
                rel(&matrix_rows(&t.jacobian), &peer.foot_jacobian(i)),
            );
            worst.record(
                "foot J̇q̇ vs mj_jacDot·q̇",
                rel(t.jdot_qdot.as_slice(), &peer.foot_jdot_qdot(i, &qd)),
            );
        }
        let com = planar_point(&peer.data.subtree_com()[peer.torso]);
        worst.record(
            "CoM vs subtree_com",
            rel(terms.com.position.as_slice(), &com),
        );
        worst.record(
            "CoM J vs mj_jacSubtreeCom",
            rel(&matrix_rows(&terms.com.jacobian), &peer.com_jacobian()),
        );
        peer.data.subtree_vel();
        let angmom = peer.data.subtree_angmom()[peer.torso][1];
        worst.record(
            "L about the CoM vs subtree_angmom",
            rel(&[terms.centroidal_angular_momentum()], &[angmom]),
        );
        let jr = peer.data.jac_body(false, true, peer.torso).1;
        worst.record(
            "posture J vs mj_jacBody (rot y)",
            rel(terms.posture.jacobian.as_slice(), &jr[7..14]),
        );

        // J̇ q̇ against the finite difference of MuJoCo's J q̇ along q(s) = q + s q̇.
        let fd = derivative(
            |s| {
                peer.set(&(q + qd * s), &qd);
                peer.jacobian_times_qdot(&qd)
            },
            FD_STEP,
        );
        let (r, l) = (terms.feet[0].jdot_qdot, terms.feet[1].jdot_qdot);
        worst.record("foot J̇q̇ vs FD of MuJoCo J q̇", rel(&[r.x, r.y], &fd[0..2]));
        worst.record("foot J̇q̇ vs FD of MuJoCo J q̇", rel(&[l.x, l.y], &fd[2..4]));
        worst.record(
            "CoM J̇q̇ vs FD of MuJoCo J q̇",
            rel(terms.com.jdot_qdot.as_slice(), &fd[4..6]),
        );
    }

    eprintln!("{file}: worst relative error over {STATES} states");
    for (name, err) in &worst.0 {
        eprintln!("  {name:34} {err:.3e}");
    }
    for (name, err) in &worst.0 {
        assert!(
            *err <= TOLERANCE,
            "{file}: {name}: relative error {err:e} > {TOLERANCE:e}"
        );
    }
}

#[test]
fn small_robot_matches_mujoco() {
    check_robot("biped.xml", RobotParams::table2(), 0x5EED_0001);
}

#[test]
fn large_robot_matches_mujoco() {
    check_robot("biped_large.xml", RobotParams::large(), 0x5EED_0002);
}
