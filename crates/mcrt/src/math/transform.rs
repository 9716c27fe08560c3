//! Affine transforms (`to_world`) with their inverse, for points, vectors and normals.

use super::Vec3;
use glam::{Mat3, Mat4, Vec4};

/// An affine transform and its inverse. Built from a row-major 4x4 matrix acting on column
/// vectors, or from translate / rotate / scale steps (see `scene::build::transform`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    pub m: Mat4,
    pub inv: Mat4,
}

impl Default for Transform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Transform {
    pub const IDENTITY: Transform = Transform { m: Mat4::IDENTITY, inv: Mat4::IDENTITY };

    /// From a matrix; `None` when it is singular, not affine, or not finite.
    pub fn from_matrix(m: Mat4) -> Option<Self> {
        if !m.is_finite() || m.row(3) != Vec4::new(0.0, 0.0, 0.0, 1.0) {
            return None;
        }
        let lin = Mat3::from_mat4(m);
        let det = lin.determinant();
        let scale = lin.x_axis.length() * lin.y_axis.length() * lin.z_axis.length();
        let well_conditioned = det.abs() > 1e-12 * scale.max(1e-30);
        if !well_conditioned || det == 0.0 {
            return None;
        }
        Some(Transform { m, inv: m.inverse() })
    }

    /// From 4 rows (row-major, acting on column vectors).
    pub fn from_rows(rows: [[f32; 4]; 4]) -> Option<Self> {
        Self::from_matrix(Mat4::from_cols_array_2d(&rows).transpose())
    }

    pub fn translate(t: Vec3) -> Self {
        Transform { m: Mat4::from_translation(t.into()), inv: Mat4::from_translation((-t).into()) }
    }

    /// Right-handed rotation by `angle_deg` degrees about `axis` (need not be unit length).
    /// `None` for a zero axis.
    pub fn rotate(axis: Vec3, angle_deg: f32) -> Option<Self> {
        let a = axis.try_normalize()?;
        let m = Mat4::from_axis_angle(a.into(), angle_deg.to_radians());
        Some(Transform { m, inv: m.transpose() })
    }

    /// `None` when a factor is zero.
    pub fn scale(s: Vec3) -> Option<Self> {
        if s.x == 0.0 || s.y == 0.0 || s.z == 0.0 || !s.is_finite() {
            return None;
        }
        Some(Transform { m: Mat4::from_scale(s.into()), inv: Mat4::from_scale(s.recip().into()) })
    }

    /// `self * o`: `o` is applied first.
    pub fn then_after(&self, o: &Transform) -> Transform {
        Transform { m: self.m * o.m, inv: o.inv * self.inv }
    }

    #[inline]
    pub fn point(&self, p: Vec3) -> Vec3 {
        self.m.transform_point3a(p)
    }

    #[inline]
    pub fn vector(&self, v: Vec3) -> Vec3 {
        self.m.transform_vector3a(v)
    }

    /// Transforms a normal by the inverse transpose (not normalised).
    #[inline]
    pub fn normal(&self, n: Vec3) -> Vec3 {
        glam::Mat3A::from_mat4(self.inv).transpose() * n
    }

    /// Determinant of the linear part (negative for a mirroring transform).
    pub fn determinant(&self) -> f32 {
        Mat3::from_mat4(self.m).determinant()
    }

    /// Uniform scale factor when the linear part is a rotation times a uniform scale
    /// (up to relative tolerance `tol`), else `None`.
    pub fn uniform_scale(&self, tol: f32) -> Option<f32> {
        let l = Mat3::from_mat4(self.m);
        let s = l.x_axis.length();
        let ok = |v: glam::Vec3| (v.length() - s).abs() <= tol * s;
        let orth = l.x_axis.dot(l.y_axis).abs() <= tol * s * s
            && l.y_axis.dot(l.z_axis).abs() <= tol * s * s
            && l.z_axis.dot(l.x_axis).abs() <= tol * s * s;
        (ok(l.y_axis) && ok(l.z_axis) && orth).then_some(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_is_right_handed() {
        // rotate([1,0,0], 90) maps +y to +z and +z to -y
        let r = Transform::rotate(Vec3::X, 90.0).unwrap();
        assert!((r.vector(Vec3::Y) - Vec3::Z).length() < 1e-6);
        assert!((r.vector(Vec3::Z) + Vec3::Y).length() < 1e-6);
    }

    #[test]
    fn rows_are_row_major() {
        let t = Transform::from_rows([[1.0, 0.0, 0.0, 2.0], [0.0, 1.0, 0.0, 3.0], [0.0, 0.0, 1.0, 4.0], [0.0, 0.0, 0.0, 1.0]]).unwrap();
        assert_eq!(t.point(Vec3::ZERO), Vec3::new(2.0, 3.0, 4.0));
        assert!(Transform::from_rows([[0.0; 4], [0.0; 4], [0.0; 4], [0.0, 0.0, 0.0, 1.0]]).is_none());
    }

    #[test]
    fn chained_ops_apply_last_first() {
        // translate * rotate * scale: scale first
        let m = Transform::translate(Vec3::new(0.0, 0.99, 0.01))
            .then_after(&Transform::rotate(Vec3::X, 90.0).unwrap())
            .then_after(&Transform::scale(Vec3::new(0.23, 0.19, 0.19)).unwrap());
        let c0 = m.point(Vec3::new(-1.0, -1.0, 0.0));
        assert!((c0 - Vec3::new(-0.23, 0.99, -0.18)).length() < 1e-6, "{c0}");
        let p = m.point(Vec3::new(0.3, 0.2, 0.1));
        assert!((m.inv.transform_point3a(p) - Vec3::new(0.3, 0.2, 0.1)).length() < 1e-5);
    }
}
