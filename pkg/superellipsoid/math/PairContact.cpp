// Contact of two super-ellipsoids, see PairContact.hpp.
//
// Pairs (You & Zhao 2018): the deepest point P1 of body 1 minimises psi2 over the surface psi1 = 0, found by Newton on
// the KKT system of L = psi2 + lambda psi1 in body 1's frame; P2 likewise with the roles swapped. Every iterate is put
// back on the surface exactly along its ray from the centre (the gauge is homogeneous), each step is solved in the
// tangent plane, made a descent step when the Lagrangian Hessian is indefinite, and backtracked on psi2.
// Deviation from the paper, for blocky shapes: normal = normalize(n1(P1) - n2(P2)) from the two outward surface normals,
// depth = (P1 - P2) . normal, because P1 and P2 need not lie on a common normal (see superellipsoidPair).
#include "PairContact.hpp"
#include "ContactRejection.hpp"
#include "PairSolver.hpp"
#include <Eigen/Cholesky>

namespace sqmath {
using namespace detail;

ContactPoint superellipsoidPair(
        const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, const Pose& p2, PairWarmStart& warm, const SolverSettings& settings, const Vec3& hintAxis)
{
	if (isOrdinary(s1) && isOrdinary(s2)) return pairContact<OrdinaryShapes>(s1, p1, s2, p2, warm, settings, hintAxis);
	return polyPairContact(s1, p1, s2, p2, warm, settings, hintAxis);
}

ContactPoint separatingAxisContact(const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, const Pose& p2, const Vec3& hintAxis)
{
	// Candidate axes: the centre line, the hint, the principal axes of both bodies and their cross products (the
	// edge-edge axes of blocky shapes crossing).
	const Mat3        R1 = p1.orientation.toRotationMatrix(), R2 = p2.orientation.toRotationMatrix();
	const Vec3        d = p2.position - p1.position;
	std::vector<Vec3> axes { normalizedOr(d, Vec3::Zero()), normalizedOr(hintAxis, Vec3::Zero()) };
	for (int i = 0; i < 3; ++i) {
		axes.push_back(R1.col(i));
		axes.push_back(R2.col(i));
		for (int j = 0; j < 3; ++j)
			axes.push_back(R1.col(i).cross(R2.col(j)));
	}
	// Along each axis: the overlap of the two extents (body 1's towards body 2 plus body 2's towards body 1, minus the
	// centre distance) and the middle of their common part (of the gap when apart). The contact point fits these
	// middles by least squares, the narrow overlaps weighing most: it then sits in the overlap region (at the crossing
	// of two long bodies, not on their centre line). An ordinary shape's extents are the same both ways.
	const double tiny = 1e-6 * std::min(smallestHalfLength(s1), smallestHalfLength(s2));
	ContactPoint c;
	c.depth           = std::numeric_limits<double>::infinity();
	Mat3 normalMatrix = Mat3::Zero();
	Vec3 rhs          = Vec3::Zero();
	for (const Vec3& axis : axes) {
		if (!(axis.norm() > 1e-6)) continue; // none: centres coincide, no hint, parallel axes
		const Vec3   u   = d.dot(axis) < 0 ? Vec3(-axis.normalized()) : Vec3(axis.normalized());
		const double up1 = extentAlong<AnyShapes>(s1, p1.orientation, u), down1 = isOrdinary(s1) ? up1 : extentAlong<AnyShapes>(s1, p1.orientation, -u);
		const double up2 = extentAlong<AnyShapes>(s2, p2.orientation, u), down2 = isOrdinary(s2) ? up2 : extentAlong<AnyShapes>(s2, p2.orientation, -u);
		const double c1 = p1.position.dot(u), c2 = p2.position.dot(u);
		const double overlap = up1 + down2 - (c2 - c1);
		const double middle  = 0.5 * (std::max(c1 - down1, c2 - down2) + std::min(c1 + up1, c2 + up2));
		const double weight  = 1 / (overlap * overlap + tiny * tiny);
		normalMatrix += weight * u * u.transpose();
		rhs += weight * middle * u;
		if (overlap < c.depth) {
			c.depth  = overlap;
			c.normal = u;
		}
	}
	c.contactPoint = normalMatrix.ldlt().solve(rhs); // positive definite: body 1's axes are among the candidates
	c.point1       = c.contactPoint + 0.5 * c.depth * c.normal;
	c.point2       = c.contactPoint - 0.5 * c.depth * c.normal;
	c.overlapping  = c.depth > 0;
	return c;
}

double overlapDepth(const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, const Pose& p2)
{
	if (!mayOverlap(s1, p1, s2, p2)) return 0;
	PairWarmStart      cold;
	const ContactPoint c     = superellipsoidPair(s1, p1, s2, p2, cold);
	const double       depth = c.converged ? c.depth : separatingAxisContact(s1, p1, s2, p2).depth;
	return depth > 0 ? depth : 0;
}

} // namespace sqmath
