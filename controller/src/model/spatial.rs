//! Planar spatial algebra in the world frame (Featherstone, *Rigid Body Dynamics Algorithms*,
//! ch. 2, restricted to the x–z plane and rotation about y).
//!
//! A motion vector is `[ω, v_x, v_z]`: the angular rate about +y and the velocity of the
//! body-fixed point that is momentarily at the world origin. A force vector is `[n, f_x, f_z]`:
//! the moment about +y at the world origin and the force. All quantities are in world
//! coordinates, so no frame transforms appear in the recursive algorithms.

use nalgebra::{Matrix3, Vector2, Vector3};

/// Velocity of the world point `p` moving with twist `t`: v_o + ω ŷ × p.
#[inline]
pub(crate) fn point_velocity(t: &Vector3<f64>, p: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(t[1] + t[0] * p.y, t[2] - t[0] * p.x)
}

/// Classical acceleration of the body-fixed world point `p` of a body with twist `v` and
/// spatial acceleration `a`: a_o + α ŷ × p + ω ŷ × v_p.
#[inline]
pub(crate) fn point_acceleration(
    a: &Vector3<f64>,
    v: &Vector3<f64>,
    p: &Vector2<f64>,
) -> Vector2<f64> {
    let vp = point_velocity(v, p);
    point_velocity(a, p) + Vector2::new(v[0] * vp.y, -v[0] * vp.x)
}

/// Motion cross product a ×m b (the derivative of a motion vector b carried by twist a).
#[inline]
pub(crate) fn cross_motion(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(0.0, a[0] * b[2] - b[0] * a[2], b[0] * a[1] - a[0] * b[1])
}

/// Force cross product v ×* f.
#[inline]
pub(crate) fn cross_force(v: &Vector3<f64>, f: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v[2] * f[1] - v[1] * f[2], v[0] * f[2], -v[0] * f[1])
}

/// Spatial inertia (world frame, about the origin) of a body with mass `m`, CoM at world
/// position `c` and moment of inertia `i_c` about its CoM: ½ tᵀ M t is the kinetic energy.
#[inline]
pub(crate) fn inertia(m: f64, c: &Vector2<f64>, i_c: f64) -> Matrix3<f64> {
    let (mx, mz) = (m * c.x, m * c.y);
    Matrix3::new(i_c + mx * c.x + mz * c.y, mz, -mx, mz, m, 0.0, -mx, 0.0, m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inertia_gives_kinetic_energy_of_the_body() {
        let (m, c, i_c) = (1.7, Vector2::new(0.3, -0.2), 0.05);
        let t = Vector3::new(0.9, -0.4, 1.3);
        let vc = point_velocity(&t, &c);
        let expected = 0.5 * m * vc.norm_squared() + 0.5 * i_c * t[0] * t[0];
        let got = 0.5 * t.dot(&(inertia(m, &c, i_c) * t));
        assert!((got - expected).abs() < 1e-14);
    }

    #[test]
    fn force_cross_is_the_dual_of_motion_cross() {
        // (v ×* f) · m = -f · (v ×m m) for all m, f.
        let v = Vector3::new(0.7, -1.1, 0.4);
        let f = Vector3::new(-0.3, 2.0, 0.9);
        let m = Vector3::new(1.2, 0.5, -0.8);
        let lhs = cross_force(&v, &f).dot(&m);
        let rhs = -f.dot(&cross_motion(&v, &m));
        assert!((lhs - rhs).abs() < 1e-14);
    }

    #[test]
    fn point_acceleration_of_a_spinning_body_is_centripetal() {
        // Pure rotation ω about the origin, no angular acceleration: a_p = -ω² p.
        let w = 2.0;
        let v = Vector3::new(w, 0.0, 0.0);
        let p = Vector2::new(0.5, -0.25);
        let a = point_acceleration(&Vector3::zeros(), &v, &p);
        assert!((a + w * w * p).norm() < 1e-14);
    }
}
