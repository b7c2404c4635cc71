// Small helpers that several contact files share (PairContact, ContactRejection, ContactHertzRadii, BoundaryContact);
// not part of the interface: included by those .cpp files and SuperellipsoidGeometry.cpp only.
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

	// An ordinary super-ellipsoid's functions, without the public ones' test for a poly-super-ellipsoid (defined in
	// SuperellipsoidGeometry.cpp, the public ones' ordinary paths).
	double    ordinaryGauge(const ShapeParams& p, const Vec3& x);
	Potential ordinaryScaledPotential(const ShapeParams& p, const Vec3& x);
	Vec3      ordinarySupportPoint(const ShapeParams& p, const Vec3& dir);
	double    ordinarySupportValue(const ShapeParams& p, const Vec3& dir);
	Mat2      ordinaryCurvatureAlong(const ShapeParams& p, const Vec3& x, const Mat32& directions);

	// The shape functions of the contact solvers, which are templates on one of these two, picked once per contact:
	// OrdinaryShapes when every body is an ordinary super-ellipsoid (the code of before poly-super-ellipsoids, no test
	// per evaluation in the Newton loops, which the contact cost cannot afford), AnyShapes otherwise (each evaluation
	// picks its octant's piece, the pieces meeting at the body's local origin: see octantCentred).
	struct OrdinaryShapes {
		static constexpr bool ordinary = true;
		static double         gauge(const ShapeParams& s, const Vec3& x) { return ordinaryGauge(s, x); }
		static Potential      scaledPotential(const ShapeParams& s, const Vec3& x) { return ordinaryScaledPotential(s, x); }
		static Vec3           supportPoint(const ShapeParams& s, const Vec3& dir) { return ordinarySupportPoint(s, dir); }
		static double         supportValue(const ShapeParams& s, const Vec3& dir) { return ordinarySupportValue(s, dir); }
		static double         halfWidth(const ShapeParams& s, const Vec3& dir) { return ordinarySupportValue(s, dir); }
		static Mat2           curvatureAlong(const ShapeParams& s, const Vec3& x, const Mat32& d) { return ordinaryCurvatureAlong(s, x, d); }
		static Vec3           octantHalfLengths(const ShapeParams& s, const Vec3&) { return s.halfLengths; }
		static double         smallestHalfLength(const ShapeParams& s) { return s.halfLengths.minCoeff(); }
		static double         largestHalfLength(const ShapeParams& s) { return s.halfLengths.maxCoeff(); }
	};

	struct AnyShapes {
		static constexpr bool ordinary = false;
		static double         gauge(const ShapeParams& s, const Vec3& x) { return sqmath::gauge(s, x); }
		static Potential      scaledPotential(const ShapeParams& s, const Vec3& x) { return sqmath::scaledPotential(s, x); }
		static Vec3           supportPoint(const ShapeParams& s, const Vec3& dir) { return sqmath::supportPoint(s, dir); }
		static double         supportValue(const ShapeParams& s, const Vec3& dir) { return sqmath::supportValue(s, dir); }
		static double         halfWidth(const ShapeParams& s, const Vec3& dir) { return sqmath::halfWidth(s, dir); }
		static Mat2           curvatureAlong(const ShapeParams& s, const Vec3& x, const Mat32& d) { return sqmath::curvatureAlong(s, x, d); }
		static Vec3           octantHalfLengths(const ShapeParams& s, const Vec3& v) { return sqmath::octantHalfLengths(s, v); }
		static double         smallestHalfLength(const ShapeParams& s) { return sqmath::smallestHalfLength(s); }
		static double         largestHalfLength(const ShapeParams& s) { return sqmath::largestHalfLength(s); }
	};

	// Extent of a placed shape along the unit (global) axis u, from its centre of mass.
	template <class Shapes> double extentAlong(const ShapeParams& s, const Quat& orientation, const Vec3& u)
	{
		return Shapes::supportValue(s, orientation.conjugate() * u);
	}

	// A placed poly-super-ellipsoid seen from its octant origin (shape.octantOrigin zero, pose at that origin, `origin`
	// the octant origin that was), where the gauge is homogeneous: the contact solvers, which project points along rays
	// from the centre, work on this. Any other shape as it is (an ordinary one's octantOrigin is not used).
	struct OctantCentred {
		ShapeParams shape;
		Pose        pose;
		Vec3        origin { Vec3::Zero() };
	};

	inline OctantCentred octantCentred(const ShapeParams& s, const Pose& p)
	{
		OctantCentred c { s, p };
		if (!hasOctantOffset(s)) return c;
		c.origin             = s.octantOrigin;
		c.shape.octantOrigin = Vec3::Zero();
		c.pose.position      = p.position + p.orientation * s.octantOrigin;
		return c;
	}

} // namespace detail
} // namespace sqmath
