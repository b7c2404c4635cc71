// Rejection tests of pairs, see ContactRejection.hpp.
#include "ContactRejection.hpp"
#include "ContactInternals.hpp"
#include <cmath>

namespace sqmath {
using namespace detail;

namespace {
	[[gnu::noinline]] Vec3 polyEnclosingBox(const ShapeParams& s)
	{
		return (s.halfLengths + s.octantOrigin).cwiseMax(negativeSideHalfLengths(s) - s.octantOrigin);
	}

	// Whether s is known to be an ordinary super-ellipsoid, or found to be one.
	template <class Shapes> bool ordinaryShape(const ShapeParams& s) { return Shapes::ordinary || isOrdinary(s); }

	// Radius of a sphere about the centre enclosing the shape enlarged to the box of half-extents e: e's largest
	// component for an ordinary ellipsoid (whose enlarged box holds it with margin to spare), else the box's corner.
	template <class Shapes> double enclosingRadius(const ShapeParams& s, const Vec3& e)
	{
		return ordinaryShape<Shapes>(s) && isEllipsoid(s) ? e.maxCoeff() : e.norm();
	}

	// Half-extents of the box about the centre of mass, along the body axes, that holds the shape enlarged by margin:
	// each axis' farther side from there.
	template <class Shapes> Vec3 enclosingBox(const ShapeParams& s, double margin)
	{
		if (ordinaryShape<Shapes>(s)) return s.halfLengths.array() + margin;
		return polyEnclosingBox(s).array() + margin;
	}

	// Whether the unit axis u separates the two shapes (exact: support functions, each towards the other).
	template <class Shapes> bool separatedAlong(const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, const Pose& p2, const Vec3& u, double margin)
	{
		if constexpr (Shapes::ordinary) // centrally symmetric: either sign of u
			return std::abs((p2.position - p1.position).dot(u))
			        > extentAlong<Shapes>(s1, p1.orientation, u) + extentAlong<Shapes>(s2, p2.orientation, u) + 2 * margin;
		const double along = (p2.position - p1.position).dot(u);
		const Vec3   v     = along < 0 ? Vec3(-u) : u; // from body 1 towards body 2
		return std::abs(along) > extentAlong<Shapes>(s1, p1.orientation, v) + extentAlong<Shapes>(s2, p2.orientation, -v) + 2 * margin;
	}

	// Inlined into mayOverlap for ordinary shapes, so that they pay no call for the dispatch.
	template <class Shapes>
	[[gnu::always_inline]] inline bool
	mayOverlapAs(const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, const Pose& p2, double margin, const Vec3& hintAxis)
	{
		// The shape lies in its box (|x_i| <= halfLength_i for s >= 2, each side's about the octant origin): test
		// enclosing spheres, the exact extents along the centre line and the hint, then the 15 separating axes of the two
		// oriented boxes.
		const Vec3 e1 = enclosingBox<Shapes>(s1, margin), e2 = enclosingBox<Shapes>(s2, margin);
		const Vec3 d = p2.position - p1.position;
		if (d.norm() > enclosingRadius<Shapes>(s1, e1) + enclosingRadius<Shapes>(s2, e2)) return false;
		if (d.squaredNorm() > 0 && separatedAlong<Shapes>(s1, p1, s2, p2, d.normalized(), margin)) return false;
		if (hintAxis.squaredNorm() > 0 && separatedAlong<Shapes>(s1, p1, s2, p2, hintAxis.normalized(), margin)) return false;
		const Mat3 R1 = p1.orientation.toRotationMatrix();
		const Mat3 R  = R1.transpose() * p2.orientation.toRotationMatrix(); // box 2's axes in box 1's frame
		const Vec3 t  = R1.transpose() * d;
		const Mat3 A  = R.cwiseAbs().array() + 1e-12; // keeps the edge-edge axes safe when edges are parallel
		for (int i = 0; i < 3; ++i)
			if (std::abs(t[i]) > e1[i] + A.row(i).dot(e2)) return false;
		for (int j = 0; j < 3; ++j)
			if (std::abs(R.col(j).dot(t)) > A.col(j).dot(e1) + e2[j]) return false;
		for (int i = 0; i < 3; ++i) {
			const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
			for (int j = 0; j < 3; ++j) {
				const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
				if (std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j))
				    > e1[i1] * A(i2, j) + e1[i2] * A(i1, j) + e2[j1] * A(i, j2) + e2[j2] * A(i, j1))
					return false;
			}
		}
		return true;
	}
}

namespace {
	[[gnu::noinline]] bool polyMayOverlap(const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, const Pose& p2, double margin, const Vec3& hintAxis)
	{
		return mayOverlapAs<AnyShapes>(s1, p1, s2, p2, margin, hintAxis);
	}
}

bool mayOverlap(const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, const Pose& p2, double margin, const Vec3& hintAxis)
{
	if (!(isOrdinary(s1) && isOrdinary(s2))) return polyMayOverlap(s1, p1, s2, p2, margin, hintAxis);
	return mayOverlapAs<OrdinaryShapes>(s1, p1, s2, p2, margin, hintAxis);
}

} // namespace sqmath
