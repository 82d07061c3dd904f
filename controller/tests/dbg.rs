mod common;
use common::*;
use nalgebra::*;
use slipwalk::hqp::*;
fn recursive_pinv(p: &HqpProblem, mut x: DVector<f64>, mut proj: DMatrix<f64>) -> DVector<f64> {
    for t in p.tasks() {
        let ap = t.a() * &proj;
        let pinv = ap.clone().pseudo_inverse(1e-9).unwrap();
        x += &pinv * (t.b() - t.a() * &x);
        proj -= &pinv * ap;
        println!("rec x {:?} res {}", x.as_slice(), (t.a() * &x - t.b()).norm());
    }
    x
}
#[test]
fn dbg() {
    for rows in [vec![2,1,2]] {
        let (p, _) = random_stack(&mut Rng::new(2602319788069131495), 4, &rows, 0);
        let mut s = HqpSolver::new(&p, QpBackend::ActiveSet, HqpSettings::default());
        let sol = s.solve(&p).unwrap();
        println!("{rows:?} x {:?}", sol.x.as_slice());
        for l in &sol.levels { println!("{} {} {}", l.residual, l.rank, l.null_dim_in); }
        recursive_pinv(&p, DVector::zeros(4), DMatrix::identity(4,4));
    }
}
#[test]
fn dbg2() {
        let (p, _) = random_stack(&mut Rng::new(2602319788069131495), 4, &[2,1,2], 0);
        let mut s = HqpSolver::new(&p, QpBackend::ActiveSet, HqpSettings::default());
        let sol = s.solve(&p).unwrap();
        for t in p.tasks() { println!("final res {}", (t.a() * &sol.x - t.b()).norm()); 
          let sv = t.a().clone().svd(false,false).singular_values; println!("sv {:?}", sv.as_slice()); }
}
#[test]
fn dbg3() {
        let (p, _) = random_stack(&mut Rng::new(2602319788069131495), 4, &[2,1,2], 0);
        let x = recursive_pinv(&p, DVector::zeros(4), DMatrix::identity(4,4));
        for t in p.tasks() { println!("recfinal res {}", (t.a() * &x - t.b()).norm()); }
}
#[test]
fn dbg4() {
        let (p, _) = random_stack(&mut Rng::new(2602319788069131495), 4, &[2,1,2], 0);
        let mut x = DVector::zeros(4); let mut proj = DMatrix::<f64>::identity(4,4);
        for t in p.tasks() {
        let ap = t.a() * &proj;
        let pinv = ap.transpose().pseudo_inverse(1e-9).unwrap().transpose();
        let pinv2 = ap.clone().pseudo_inverse(1e-9).unwrap();
        println!("diff {}", (&pinv - &pinv2).norm());
        x += &pinv * (t.b() - t.a() * &x);
        proj -= &pinv * ap;
        }
        for t in p.tasks() { println!("recfinal res {}", (t.a() * &x - t.b()).norm()); }
}
#[test]
fn dbg5() {
        let (p, _) = random_stack(&mut Rng::new(2602319788069131495), 4, &[2,1,2], 0);
        let mut proj = DMatrix::<f64>::identity(4,4);
        for t in p.tasks() {
        let ap = t.a() * &proj;
        println!("sv {:?} projsym {}", ap.clone().svd(false,false).singular_values.as_slice(), (&proj - proj.transpose()).norm());
        let pinv = ap.clone().pseudo_inverse(1e-9).unwrap();
        proj -= &pinv * ap;
        }
}
#[test]
fn dbg6() {
        let (p, _) = random_stack(&mut Rng::new(2602319788069131495), 4, &[2,1,2], 0);
        let mut proj = DMatrix::<f64>::identity(4,4);
        let a1 = p.tasks()[0].a().clone();
        for t in p.tasks() {
        let ap = t.a() * &proj;
        let pinv = ap.clone().pseudo_inverse(1e-9).unwrap();
        println!("A1 pinv {} A1 P {}", (&a1 * &pinv).norm(), (&a1*&proj).norm());
        let svd = ap.clone().svd(true,true);
        println!("U {} V {}", svd.u.as_ref().unwrap(), svd.v_t.as_ref().unwrap());
        proj -= &pinv * ap;
        }
}
