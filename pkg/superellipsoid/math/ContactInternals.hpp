// Small helpers that several contact files share (PairContact, ContactRejection, ContactHertzRadii); not part of the
// interface: included by those .cpp files only.
#pragma once
#include "ContactPoint.hpp"
#include <cmath>

namespace sqmath {
namespace detail {

	// Orthonormal basis of the plane perpendicular to the unit vector n (Duff et al. 2017, "Building an orthonormal
	// basis, revisited"). Callers only use basis-independent quantities, so its discontinuity at n.z = 0 is harmless.
	inline Mat32 tangentBasis(const Vec3& n)
	{
		const double sign = std::copysign(1.0, n.z());
		const double a    = -1.0 / (sign + n.z());
		const double b    = n.x() * n.y() * a;
		Mat32        t;
		t.col(0) = Vec3(1 + sign * n.x() * n.x() * a, sign * b, -sign * n.x());
		t.col(1) = Vec3(b, sign + n.y() * n.y() * a, -n.y());
		return t;
	}

	// Eigenvalues (ascending) of a symmetric 2x2 matrix, closed form.
	inline Vec2 symmetricEigenvalues(const Mat2& m)
	{
		const double mean = 0.5 * (m(0, 0) + m(1, 1));
		const double diff = 0.5 * (m(0, 0) - m(1, 1));
		const double half = std::sqrt(diff * diff + m(0, 1) * m(0, 1));
		return Vec2(mean - half, mean + half);
	}

	// Unit eigenvectors (columns, in the order of the ascending eigenvalues `eig`) of a symmetric 2x2 matrix: the longer
	// row of m - eig[1] I is orthogonal to the eigenvector of eig[1] (no row: m is a multiple of I, any basis will do).
	inline Mat2 symmetricEigenvectors(const Mat2& m, const Vec2& eig)
	{
		const Vec2  r0(m(0, 0) - eig[1], m(0, 1)), r1(m(0, 1), m(1, 1) - eig[1]);
		const Vec2& r  = r0.squaredNorm() >= r1.squaredNorm() ? r0 : r1;
		const Vec2  v1 = r.squaredNorm() > 0 ? Vec2(Vec2(-r[1], r[0]).normalized()) : Vec2::UnitX();
		Mat2        v;
		v << -v1[1], v1[0], v1[0], v1[1];
		return v;
	}

	// Direction of the ray from the centre through x; the centre itself has none, any direction will do there.
	inline Vec3 rayThrough(const Vec3& x) { return x.squaredNorm() > 0 ? x : Vec3::UnitX(); }

	// Extent of a placed shape along the unit (global) axis u, from its centre of mass.
	inline double extentAlong(const ShapeParams& s, const Quat& orientation, const Vec3& u) { return supportValue(s, orientation.conjugate() * u); }

	// A placed poly-super-ellipsoid seen from its octant origin (shape.octantOrigin zero, pose at that origin), where the
	// gauge is homogeneous: the contact solvers, which project points along rays from the centre, work on this.
	struct OctantCentred {
		ShapeParams shape;
		Pose        pose;
	};

	inline OctantCentred octantCentred(const ShapeParams& s, const Pose& p)
	{
		OctantCentred c { s, p };
		c.shape.octantOrigin = Vec3::Zero();
		c.pose.position      = p.position + p.orientation * s.octantOrigin;
		return c;
	}

} // namespace detail
} // namespace sqmath
