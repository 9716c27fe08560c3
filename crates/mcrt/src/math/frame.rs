//! Orthonormal frames: the local shading coordinate system (z = normal).

use super::Vec3;

/// An orthonormal basis `(s, t, n)`; `to_local` maps world directions into it (z = `n`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub s: Vec3,
    pub t: Vec3,
    pub n: Vec3,
}

impl Frame {
    /// A frame around the unit vector `n`, built without branches on the sign of `n.z`
    /// (Duff et al. 2017, "Building an orthonormal basis, revisited").
    #[inline]
    pub fn from_normal(n: Vec3) -> Self {
        let sign = 1.0f32.copysign(n.z);
        let a = -1.0 / (sign + n.z);
        let b = n.x * n.y * a;
        let s = Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
        let t = Vec3::new(b, sign + n.y * n.y * a, -n.y);
        Frame { s, t, n }
    }

    /// The frame about the unit normal `n` whose first tangent `s` is `dp_du` made
    /// orthogonal to `n` (Gram–Schmidt), `t = n × s`: Mitsuba's shading frame, which orients
    /// anisotropic roughness along a surface's `u` direction. Falls back to
    /// [`Frame::from_normal`] where `dp_du` is (nearly) parallel to `n` or zero.
    pub fn from_normal_tangent(n: Vec3, dp_du: Vec3) -> Self {
        let s = dp_du - n * n.dot(dp_du);
        let len = s.length();
        if len.is_nan() || len <= 1e-6 * dp_du.length() || !len.is_finite() {
            return Frame::from_normal(n);
        }
        let s = s / len;
        Frame { s, t: n.cross(s), n }
    }

    #[inline]
    pub fn to_local(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.dot(self.s), v.dot(self.t), v.dot(self.n))
    }

    #[inline]
    pub fn to_world(&self, v: Vec3) -> Vec3 {
        self.s * v.x + self.t * v.y + self.n * v.z
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tangent_frame_follows_dp_du() {
        let n = Vec3::new(0.3, -0.5, 0.8).normalize();
        let f = Frame::from_normal_tangent(n, Vec3::new(1.0, 2.0, 0.5));
        assert!((f.s.length() - 1.0).abs() < 1e-6 && f.s.dot(n).abs() < 1e-6 && (f.t - n.cross(f.s)).length() < 1e-6);
        // s is dp_du's part along the surface, in its direction
        let along = Vec3::new(1.0, 2.0, 0.5) - n * n.dot(Vec3::new(1.0, 2.0, 0.5));
        assert!((f.s - along.normalize()).length() < 1e-6);
        // degenerate tangents fall back to the normal's own basis
        assert_eq!(Frame::from_normal_tangent(n, n * 2.0), Frame::from_normal(n));
        assert_eq!(Frame::from_normal_tangent(n, Vec3::ZERO), Frame::from_normal(n));
    }

    #[test]
    fn frames_are_orthonormal_and_invertible() {
        let dirs = [Vec3::Z, -Vec3::Z, Vec3::X, Vec3::new(0.3, -0.4, 0.866).normalize(), Vec3::new(1e-8, 0.0, -1.0).normalize()];
        for n in dirs {
            let f = Frame::from_normal(n);
            assert!((f.s.length() - 1.0).abs() < 1e-5);
            assert!((f.t.length() - 1.0).abs() < 1e-5);
            assert!(f.s.dot(f.t).abs() < 1e-5 && f.s.dot(n).abs() < 1e-5 && f.t.dot(n).abs() < 1e-5);
            // right-handed: s x t = n
            assert!((f.s.cross(f.t) - n).length() < 1e-5);
            let v = Vec3::new(0.2, 0.5, -0.7);
            assert!((f.to_world(f.to_local(v)) - v).length() < 1e-5);
        }
    }
}
