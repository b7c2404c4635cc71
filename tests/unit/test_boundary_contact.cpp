// Unit tests of the contacts with planes, triangles and boxes (BoundaryContact) against closed forms (support
// function, sphere against triangle and box) and sampled references.
#include "BoundaryContact.hpp"
#include "ContactTestSupport.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

using namespace sqmath;
using namespace contacttest;

namespace {

// Finite, or the "no contact here" of a facet whose coplanar neighbour takes the contact.
bool finiteOrNone(const ContactPoint& c) { return c.depth == noContactDepth ? !c.overlapping : allFinite(c); }

} // namespace

// ------------------------------------------------------------------ plane

TEST(Plane, EllipsoidMatchesSupportFunctionClosedForm)
{
	std::mt19937      rng(9);
	const ShapeParams e = shape(0.5, 0.3, 0.2, 2, 2);
	for (int k = 0; k < 50; ++k) {
		const Pose         p          = pose(Vec3(0.1, 0.2, 0.3), randomRotation(rng));
		const Vec3         n          = randomUnit(rng);
		const Mat3         R          = p.orientation.toRotationMatrix();
		const Mat3         M          = R * Vec3(0.25, 0.09, 0.04).asDiagonal() * R.transpose(); // R diag(a^2) R^T
		const double       h          = std::sqrt(n.dot(M * n));                                 // support function along n
		const Vec3         planePoint = p.position - (h - 0.01) * n + 0.7 * n.unitOrthogonal();
		const ContactPoint c          = superellipsoidPlane(e, p, planePoint, n);
		EXPECT_TRUE(c.overlapping);
		EXPECT_NEAR(c.depth, 0.01, 1e-13);
		EXPECT_LT((c.contactPoint - (p.position - M * n / h)).norm(), 1e-13);
		EXPECT_LT((c.normal - n).norm(), 1e-15);
		EXPECT_NEAR((c.point1 - planePoint).dot(n), 0, 1e-13);
	}
	EXPECT_FALSE(superellipsoidPlane(e, pose(Vec3(0, 0, 0.3)), Vec3::Zero(), Vec3::UnitZ()).overlapping);
}

// ------------------------------------------------------------------ triangle

TEST(Triangle, SphereFaceEdgeAndVertexMatchClosedForms)
{
	const double      r    = 0.5;
	const ShapeParams ball = sphere(r);
	const Vec3        v0(0, 0, 0), v1(1, 0, 0), v2(0, 1, 0);
	struct Case {
		Vec3 centre, closest; // closest triangle point to the centre
	};
	const Case cases[] = {
		{ Vec3(0.2, 0.2, 0.4), Vec3(0.2, 0.2, 0) },   // face, front
		{ Vec3(0.3, 0.1, -0.45), Vec3(0.3, 0.1, 0) }, // face, back side
		{ Vec3(0.5, -0.3, 0.2), Vec3(0.5, 0, 0) },    // edge v0 v1
		{ Vec3(0.7, 0.7, -0.1), Vec3(0.5, 0.5, 0) },  // edge v1 v2
		{ Vec3(-0.3, -0.2, 0.1), v0 },                // vertex
		{ Vec3(1.2, -0.1, 0.25), v1 },                // vertex
	};
	for (const Case& k : cases) {
		const ContactPoint c    = superellipsoidTriangle(ball, pose(k.centre, Quat(0.6, 0.0, 0.8, 0.0)), v0, v1, v2);
		const double       dist = (k.centre - k.closest).norm();
		const Vec3         n    = (k.centre - k.closest) / dist;
		EXPECT_TRUE(c.overlapping);
		EXPECT_NEAR(c.depth, r - dist, 1e-10) << k.centre.transpose();
		EXPECT_LT((c.normal - n).norm(), 1e-9) << k.centre.transpose();
		EXPECT_LT((c.point1 - k.closest).norm(), 1e-8) << k.centre.transpose();
		EXPECT_LT((c.contactPoint - (k.centre - r * n)).norm(), 1e-8) << k.centre.transpose();
	}
	EXPECT_FALSE(superellipsoidTriangle(ball, pose(Vec3(0.2, 0.2, 0.6)), v0, v1, v2).overlapping);
	EXPECT_FALSE(superellipsoidTriangle(ball, pose(Vec3(-0.4, -0.4, 0)), v0, v1, v2).overlapping);
}

TEST(Triangle, ContactIsContinuousAcrossAnEdge)
{
	// A rotated blocky particle slides off the edge y = 0: depth and normal vary at most like the translation.
	const Vec3 v0(-2, 0, 0), v1(2, 0, 0), v2(0, 3, 0);
	for (const double s : { 2.0, 4.0, 8.0 }) {
		const ShapeParams q = shape(0.5, 0.3, 0.2, s, s);
		const Quat        orientation(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()));
		const double      step = 1e-5;
		ContactPoint      previous;
		double            maxDepthRate = 0, maxNormalRate = 0;
		int               faceSteps = 0, edgeSteps = 0;
		const double      height = reach(q, orientation, -Vec3::UnitZ()) - 0.03;
		for (int k = 0; k <= 60000; ++k) {
			const Vec3         centre(0.1, 0.4 - k * step, height);
			const ContactPoint c = superellipsoidTriangle(q, pose(centre, orientation), v0, v1, v2);
			ASSERT_TRUE(allFinite(c));
			if (c.overlapping) (c.normal.z() > 1 - 1e-12 ? faceSteps : edgeSteps) += 1;
			if (k > 0) {
				maxDepthRate  = std::max(maxDepthRate, std::abs(c.depth - previous.depth) / step);
				maxNormalRate = std::max(maxNormalRate, (c.normal - previous.normal).norm() / step);
			}
			previous = c;
		}
		EXPECT_GT(faceSteps, 1000);
		EXPECT_GT(edgeSteps, 1000);
		EXPECT_LT(maxDepthRate, 1.01) << "s=" << s; // smooth: < 0.5; a jump of 1e-5 would show as 1
		EXPECT_LT(maxNormalRate, 20) << "s=" << s;  // smooth: < 5; a jump of 2e-4 would show as 20
	}
}

TEST(Triangle, FaceContactEqualsThePlaneContact)
{
	std::mt19937 rng(11);
	const Vec3   v0(-1, -1, 0.1), v1(2, -1, 0.3), v2(0, 2, 0.2);
	const Vec3   n = (v1 - v0).cross(v2 - v0).normalized();
	for (int k = 0; k < 100; ++k) {
		const ShapeParams  q = randomShape(rng, 0.3);
		const Pose         p = pose(Vec3(0.2, 0.1, 0.2) + uniform(rng, -0.2, 0.2) * n, randomRotation(rng));
		const ContactPoint t = superellipsoidTriangle(q, p, v0, v1, v2);
		const ContactPoint f = superellipsoidPlane(q, p, v0, (p.position - v0).dot(n) > 0 ? n : Vec3(-n));
		EXPECT_EQ(t.overlapping, f.overlapping);
		EXPECT_NEAR(t.depth, f.depth, 1e-12);
		EXPECT_LT((t.normal - f.normal).norm(), 1e-9);
		EXPECT_LT((t.contactPoint - f.contactPoint).norm(), 1e-12);
		EXPECT_NEAR((t.point1 - v0).dot(n), 0, 1e-12); // the triangle's deepest point lies on it
	}
}

TEST(Triangle, CentreOnThePlaneAndDeepOverlapsStayFinite)
{
	const Vec3        v0(0, 0, 0), v1(1, 0, 0), v2(0, 1, 0);
	const ShapeParams q = shape(0.3, 0.2, 0.1, 4, 4);
	for (const Vec3& centre : { Vec3(0.2, 0.2, 0), Vec3(0.5, 0, 0), Vec3(0, 0, 0), Vec3(0.2, 0.2, 1e-300), Vec3(-0.1, 0.3, 0), Vec3(0.2, 0.2, 0.01) }) {
		const ContactPoint c = superellipsoidTriangle(q, pose(centre, Quat(Eigen::AngleAxisd(0.3, Vec3::UnitY()))), v0, v1, v2);
		ASSERT_TRUE(allFinite(c)) << centre.transpose();
		EXPECT_TRUE(c.overlapping) << centre.transpose();
		EXPECT_NEAR(c.normal.norm(), 1, 1e-12);
	}
	// centred inside the face: the depth is the support reach along the face normal
	const ContactPoint c = superellipsoidTriangle(q, pose(Vec3(0.2, 0.2, 0)), v0, v1, v2);
	EXPECT_NEAR(c.depth, 0.1, 1e-12);
	EXPECT_NEAR(std::abs(c.normal.z()), 1, 1e-12);
}

TEST(Triangle, SplitRectangleReportsTheMergedFaceContactOnce)
{
	// A 2 x 1 rectangle split along its diagonal v0 v2 into two coplanar facets, placed obliquely. Tilted elongated and
	// blocky particles cross the diagonal in steps of 1e-4 at its middle and near both ends, where the deepest point of
	// the merged face can lie on an outer edge of one facet while the particle's deepest point towards the plane lies
	// beyond the diagonal, over the other. At every position exactly one facet reports the contact, with the depth of
	// the merged face: the plane's when its deepest point lies in the rectangle, else that of the deeper of the two
	// facets taken alone (the deepest point over the union).
	const Quat   placement(Eigen::AngleAxisd(0.7, Vec3(1, -2, 0.5).normalized()));
	const Vec3   origin(0.2, -0.4, 1.1);
	const auto   at = [&](double x, double y) { return Vec3(origin + placement * Vec3(x, y, 0)); };
	const Vec3   v0 = at(-1, -0.5), v1 = at(1, -0.5), v2 = at(1, 0.5), v3 = at(-1, 0.5);
	const Vec3   up        = placement * Vec3::UnitZ();
	const Vec3   across    = placement * Vec3(-1, 2, 0).normalized(); // perpendicular to the diagonal, in the plane
	const double step      = 1e-4;
	int          faceSteps = 0, edgeSteps = 0;
	for (const ShapeParams& q : { shape(0.3, 0.08, 0.06, 2, 2), shape(0.25, 0.1, 0.05, 8, 8), shape(0.3, 0.12, 0.06, 4, 10) })
		for (const double tilt : { 0.3, 0.8, 1.3 })
			for (const Vec3& crossing : { at(0, 0), at(0.85, 0.425), at(0.95, 0.475), at(-0.9, -0.45) })
				for (const double overlap : { 0.02, 0.05 }) {
					const Quat   orientation = Quat(Eigen::AngleAxisd(tilt, placement * Vec3(1, 1, 0.2).normalized())) * placement;
					const double height      = reach(q, orientation, -up) - overlap;
					ContactPoint previous;
					bool         hadPrevious = false;
					for (int k = -2500; k <= 2500; ++k) {
						const Pose         p  = pose(crossing + k * step * across + height * up, orientation);
						const ContactPoint a  = superellipsoidTriangle(q, p, v0, v1, v2, 1u << 2),
						                   b  = superellipsoidTriangle(q, p, v0, v2, v3, 1u << 0);
						const ContactPoint a0 = superellipsoidTriangle(q, p, v0, v1, v2), b0 = superellipsoidTriangle(q, p, v0, v2, v3);
						const ContactPoint plane   = superellipsoidPlane(q, p, v0, up);
						const ContactPoint& merged = psiAt(q, p, a0.point1) <= psiAt(q, p, b0.point1) ? a0 : b0;
						ASSERT_TRUE(finiteOrNone(a) && finiteOrNone(b));
						ASSERT_EQ(a.overlapping + b.overlapping, merged.overlapping ? 1 : 0)
						        << "k=" << k << " merged depth " << merged.depth;
						if (merged.overlapping) // the other facet makes no contact at all: an existing one ends at once
							ASSERT_EQ((a.depth == noContactDepth) + (b.depth == noContactDepth), 1) << "k=" << k;
						if (!merged.overlapping) {
							hadPrevious = false;
							continue;
						}
						const ContactPoint& c = a.overlapping ? a : b;
						// the plane's deepest point, the support point scaled onto the plane, in the rectangle: a face contact
						const Vec3 s       = plane.point2 - p.position;
						const Vec3 inPlane = placement.conjugate() * (p.position + (p.position - v0).dot(up) / -s.dot(up) * s - origin);
						const bool face    = std::abs(inPlane.x()) < 1 - 1e-9 && std::abs(inPlane.y()) < 0.5 - 1e-9;
						const double error = std::abs(c.depth - (face ? plane.depth : merged.depth));
						(face ? faceSteps : edgeSteps) += 1;
						EXPECT_LT(error, 1e-12) << "k=" << k << (face ? " face" : " edge") << " depth " << c.depth << " merged "
						                        << merged.depth << " relative deficit " << (merged.depth - c.depth) / merged.depth;
						EXPECT_LT((c.normal - (face ? plane.normal : merged.normal)).norm(), 1e-9) << "k=" << k;
						// continuous across the diagonal: the depth varies at most like the translation (a jump shows as 2)
						if (hadPrevious) {
							EXPECT_LT(std::abs(c.depth - previous.depth), 2 * step) << "k=" << k;
						}
						previous    = c;
						hadPrevious = true;
					}
				}
	RecordProperty("splitRectangleFaceSteps", faceSteps);
	RecordProperty("splitRectangleEdgeSteps", edgeSteps);
	EXPECT_GT(faceSteps, 10000);
	EXPECT_GT(edgeSteps, 1000);
}

TEST(Triangle, SplitSquareTiesGoToOneFacet)
{
	// Symmetric particles right above the diagonal of a split square, and beyond its corner along the diagonal: both
	// facets hold the deepest point (on the shared edge, or the shared corner), exactly one reports it. Both winding
	// orders of the second facet.
	const Vec3 v0(0, 0, 0), v1(1, 0, 0), v2(1, 1, 0), v3(0, 1, 0);
	const Quat diagonal(Eigen::AngleAxisd(M_PI / 4, Vec3::UnitZ()));
	for (const ShapeParams& q : { sphere(0.2), shape(0.3, 0.3, 0.1, 4, 4), shape(0.3, 0.1, 0.1, 2, 2) })
		for (const bool flipped : { false, true })
			for (int i = 1; i < 150; ++i) {
				const double       t = i / 100.0; // beyond the corner (1, 1) from t = 1 on
				const Pose         p = pose(Vec3(t, t, 0.9 * q.halfLengths.z()), diagonal);
				const ContactPoint a = superellipsoidTriangle(q, p, v0, v1, v2, 1u << 2);
				const ContactPoint b
				        = flipped ? superellipsoidTriangle(q, p, v2, v0, v3, 1u << 0) : superellipsoidTriangle(q, p, v0, v2, v3, 1u << 0);
				const ContactPoint alone = superellipsoidTriangle(q, p, v0, v1, v2);
				EXPECT_EQ(a.overlapping + b.overlapping, alone.overlapping ? 1 : 0) << "t=" << t << " flipped " << flipped;
				if (a.overlapping || b.overlapping) {
					EXPECT_NEAR((a.overlapping ? a : b).depth, alone.depth, 1e-12) << "t=" << t;
				}
			}
}

// ------------------------------------------------------------------ box

TEST(Box, LargeBoxActsAsThePlaneOfItsNearestFace)
{
	std::mt19937      rng(10);
	const ShapeParams q = shape(0.3, 0.2, 0.15, 4, 3);
	const Quat        boxOrientation(Eigen::AngleAxisd(0.3, Vec3(1, -1, 2).normalized()));
	const Vec3        boxCentre(1, 2, 3), half(10, 10, 1);
	const Mat3        B = boxOrientation.toRotationMatrix();
	for (int k = 0; k < 50; ++k) {
		const Pose         p   = pose(boxCentre + B * Vec3(uniform(rng, -5, 5), uniform(rng, -5, 5), 1 + uniform(rng, -0.1, 0.3)), randomRotation(rng));
		const ContactPoint box = superellipsoidBox(q, p, boxCentre, boxOrientation, half);
		const ContactPoint plane = superellipsoidPlane(q, p, boxCentre + B * Vec3(0, 0, 1), B.col(2));
		EXPECT_EQ(box.overlapping, plane.overlapping);
		EXPECT_NEAR(box.depth, plane.depth, 1e-12);
		EXPECT_LT((box.normal - plane.normal).norm(), 1e-12);
		EXPECT_LT((box.contactPoint - plane.contactPoint).norm(), 1e-12);
	}
	// a side face and the bottom face
	const Pose         side = pose(boxCentre + B * Vec3(-10.1, 0, 0), boxOrientation);
	const ContactPoint s    = superellipsoidBox(q, side, boxCentre, boxOrientation, half);
	EXPECT_TRUE(s.overlapping);
	EXPECT_LT((s.normal + B.col(0)).norm(), 1e-12);
	EXPECT_NEAR(s.depth, 0.2, 1e-12);
	EXPECT_FALSE(superellipsoidBox(q, pose(boxCentre + B * Vec3(0, 0, -1.2)), boxCentre, boxOrientation, half).overlapping);
}

namespace {
// Smallest psi of the particle over a grid of the box surface (n x n per face): negative when they overlap.
double sampledMinOverBox(const ShapeParams& q, const Pose& p, const Vec3& centre, const Quat& orientation, const Vec3& half, int n)
{
	return minOverCubeSurface(n, [&](const Vec3& u) { return psiAt(q, p, centre + orientation * u.cwiseProduct(half)); });
}
} // namespace

TEST(Box, SphereAtFacesEdgesAndCornersMatchesTheClosestPoint)
{
	// A sphere against a box: the deepest box point is the box point closest to the centre (the centre clamped to the
	// box in its frame), depth = r - distance, including the gaps diagonal to an edge or a corner.
	const double r = 0.25;
	const Quat   boxOrientation(Eigen::AngleAxisd(0.4, Vec3(1, 2, -1).normalized()));
	const Vec3   boxCentre(0.5, -1, 2), half(1, 0.6, 0.3);
	const Mat3   B       = boxOrientation.toRotationMatrix();
	const Vec3   local[] = {
		  Vec3(0.3, -0.2, 0.5),    // face
		  Vec3(1.1, 0.2, 0.4),     // edge, overlapping
		  Vec3(1.2, -0.7, 0.0),    // edge, overlapping
		  Vec3(1.2, 0.8, 0.1),     // edge: each face plane alone is penetrated by 0.05, the edge is 0.283 away: a gap
		  Vec3(-1.15, -0.7, -0.4), // corner, overlapping
		  Vec3(1.16, 0.76, 0.46),  // corner: a gap, each face plane penetrated by 0.09
	};
	for (const Vec3& x : local) {
		const Vec3         closest = x.cwiseMax(-half).cwiseMin(half);
		const double       dist    = (x - closest).norm();
		const Vec3         n       = B * (x - closest) / dist;
		const ContactPoint c       = superellipsoidBox(sphere(r), pose(boxCentre + B * x, Quat(0.6, 0.0, 0.8, 0.0)), boxCentre, boxOrientation, half);
		ASSERT_TRUE(allFinite(c));
		EXPECT_EQ(c.overlapping, dist < r) << x.transpose();
		EXPECT_NEAR(c.depth, r - dist, 1e-10) << x.transpose();
		EXPECT_LT((c.normal - n).norm(), 1e-9) << x.transpose();
		EXPECT_LT((c.point1 - (boxCentre + B * closest)).norm(), 1e-8) << x.transpose();
	}
}

TEST(Box, NoContactAcrossTheGapBeyondAnEdgeOrCorner)
{
	// Blocky and elongated particles placed beyond an edge or a corner, each within reach of the face planes: overlapping
	// exactly when a sampled point of the box surface is inside the particle (up to the sampling resolution).
	std::mt19937 rng(14);
	const Quat   boxOrientation(Eigen::AngleAxisd(-0.3, Vec3(2, 1, 1).normalized()));
	const Vec3   boxCentre(-1, 0.5, 0.2), half(0.8, 0.5, 0.4);
	const Mat3   B    = boxOrientation.toRotationMatrix();
	int          gaps = 0, contacts = 0, gapsWithinFaceReach = 0;
	for (int k = 0; k < 300; ++k) {
		const ShapeParams q = k % 2 ? shape(0.3, 0.15, 0.1, uniform(rng, 2, 10), uniform(rng, 2, 10)) : randomShape(rng, 0.3);
		Vec3              x;
		for (int i = 0; i < 3; ++i) // beyond two or three faces, within 0.3 of them
			x[i] = (i == k % 3 && k % 4 ? uniform(rng, -1, 1) * half[i] : half[i] + uniform(rng, 0, 0.3)) * (uniform(rng, -1, 1) < 0 ? -1 : 1);
		const Pose         p = pose(boxCentre + B * x, randomRotation(rng));
		const ContactPoint c = superellipsoidBox(q, p, boxCentre, boxOrientation, half);
		ASSERT_TRUE(allFinite(c));
		const double sampled = sampledMinOverBox(q, p, boxCentre, boxOrientation, half, 40);
		if (std::abs(sampled) < 0.05) continue; // too close to touching for the sampling to decide
		EXPECT_EQ(c.overlapping, sampled < 0) << k << " depth " << c.depth << " sampled psi " << sampled;
		(c.overlapping ? contacts : gaps) += 1;
		double leastFacePenetration = std::numeric_limits<double>::infinity(); // the old rule: the box as its nearest face's plane
		for (int i = 0; i < 3; ++i)
			for (const double sign : { 1.0, -1.0 })
				leastFacePenetration = std::min(
				        leastFacePenetration, superellipsoidPlane(q, p, boxCentre + sign * half[i] * B.col(i), sign * B.col(i)).depth);
		gapsWithinFaceReach += !c.overlapping && leastFacePenetration > 0;
		// The deepest box point is at least as deep as every sampled one. A face contact is the plane contact, whose
		// deepest point, the minimiser of psi over the plane, is the support point scaled towards the centre.
		Vec3 deepest = c.point1;
		for (int i = 0; i < 3; ++i)
			for (const double sign : { 1.0, -1.0 })
				if ((c.normal - sign * B.col(i)).norm() < 1e-12) {
					const ContactPoint plane = superellipsoidPlane(q, p, boxCentre + sign * half[i] * B.col(i), sign * B.col(i));
					EXPECT_EQ(c.depth, plane.depth) << k;
					const double h = (p.position - boxCentre).dot(sign * B.col(i)) - half[i];
					deepest        = p.position + h / (p.position - plane.point2).dot(sign * B.col(i)) * (plane.point2 - p.position);
				}
		const Vec3 onBox = B.transpose() * (deepest - boxCentre);
		EXPECT_NEAR((onBox.cwiseAbs() - half).maxCoeff(), 0, 1e-12) << k;
		EXPECT_LE(psiAt(q, p, deepest), sampled + 1e-12) << k;
	}
	RecordProperty("boxGapsWithinFaceReach", gapsWithinFaceReach);
	EXPECT_GT(gaps, 50);
	EXPECT_GT(gapsWithinFaceReach, 20);
	EXPECT_GT(contacts, 50);
}

TEST(Box, ContactIsContinuousFromFaceOverEdgeToCorner)
{
	// A rotated blocky particle slides off the top face over an edge, then along the edge over a corner: depth and
	// normal vary at most like the translation, and the face stretch is the plane contact.
	const Quat boxOrientation(Eigen::AngleAxisd(0.2, Vec3(0, 1, 1).normalized()));
	const Vec3 boxCentre(0.3, 0.1, -0.2), half(1, 0.8, 0.5);
	const Mat3 B = boxOrientation.toRotationMatrix();
	for (const double s : { 2.0, 4.0, 8.0 }) {
		const ShapeParams q = shape(0.5, 0.3, 0.2, s, s);
		const Quat        orientation(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()));
		const double      height = reach(q, boxOrientation.conjugate() * orientation, -Vec3::UnitZ()) - 0.05;
		const double      step   = 1e-5;
		ContactPoint      previous;
		double            maxDepthRate = 0, maxNormalRate = 0;
		int               faceSteps = 0, otherSteps = 0, cornerSteps = 0;
		for (int k = 0; k <= 100000; ++k) {
			// 0.45 along x over the edge x = 1, then 0.55 along y over the corner (1, 0.8)
			const double       t = k * step;
			const Vec3         local(0.6 + std::min(t, 0.45), 0.45 + std::max(0.0, t - 0.45), half.z() + height);
			const Pose         p = pose(boxCentre + B * local, boxOrientation * orientation);
			const ContactPoint c = superellipsoidBox(q, p, boxCentre, boxOrientation, half);
			ASSERT_TRUE(allFinite(c));
			if (c.overlapping) {
				const ContactPoint plane = superellipsoidPlane(q, p, boxCentre + half.z() * B.col(2), B.col(2));
				if ((c.normal - B.col(2)).norm() < 1e-12) {
					++faceSteps;
					EXPECT_EQ(c.depth, plane.depth);
				} else {
					++otherSteps;
					EXPECT_LT(c.depth, plane.depth + 1e-12);
					cornerSteps += (B.transpose() * (c.point1 - boxCentre) - half).norm() < 1e-9;
				}
			}
			if (k > 0) {
				maxDepthRate  = std::max(maxDepthRate, std::abs(c.depth - previous.depth) / step);
				maxNormalRate = std::max(maxNormalRate, (c.normal - previous.normal).norm() / step);
			}
			previous = c;
		}
		RecordProperty("boxPathFaceSteps_s" + std::to_string(int(s)), faceSteps);
		RecordProperty("boxPathEdgeOrCornerSteps_s" + std::to_string(int(s)), otherSteps);
		RecordProperty("boxPathCornerSteps_s" + std::to_string(int(s)), cornerSteps);
		EXPECT_GT(faceSteps, 1000) << "s=" << s;
		EXPECT_GT(otherSteps, 1000) << "s=" << s;
		EXPECT_GT(cornerSteps, 200) << "s=" << s;
		RecordProperty("boxPathMaxDepthRate_s" + std::to_string(int(s)), std::to_string(maxDepthRate));
		RecordProperty("boxPathMaxNormalRate_s" + std::to_string(int(s)), std::to_string(maxNormalRate));
		EXPECT_LT(maxDepthRate, 2) << "s=" << s;   // smooth: < 1.2 (the curvature of blocky shapes); a jump of 2e-5 shows as 2
		EXPECT_LT(maxNormalRate, 50) << "s=" << s; // a jump of 5e-4 would show as 50
	}
}

TEST(Box, RandomPosesIncludingInsideStayFinite)
{
	std::mt19937 rng(15);
	const Vec3   half(0.7, 0.4, 0.2);
	const Quat   boxOrientation(Eigen::AngleAxisd(1.0, Vec3(1, 1, 1).normalized()));
	for (int k = 0; k < 3000; ++k) {
		const ShapeParams q = randomShape(rng, 0.4);
		Vec3              x(uniform(rng, -1.5, 1.5), uniform(rng, -1.2, 1.2), uniform(rng, -1, 1));
		if (k % 5 == 0) x = x.cwiseMax(-half).cwiseMin(half); // on the surface: faces, edges, corners, and inside
		if (k % 7 == 0) x = Vec3(half.x(), half.y(), half.z()).cwiseProduct(Vec3(k % 2 ? 1 : -1, 1, -1));
		const ContactPoint c = superellipsoidBox(q, pose(boxOrientation * x, randomRotation(rng)), Vec3::Zero(), boxOrientation, half);
		ASSERT_TRUE(allFinite(c)) << k;
		EXPECT_NEAR(c.normal.norm(), 1, 1e-12) << k;
		EXPECT_EQ(c.overlapping, c.depth > 0);
		EXPECT_LT(c.depth, 2 * (q.halfLengths.maxCoeff() + half.maxCoeff()));
	}
}

// ------------------------------------------------------------------ triangle separation (the facets' cheap rejection)

namespace {
// A random blocky or elongated particle at the origin and a random triangle near it (within a few half-lengths).
struct ParticleNearTriangle {
	ShapeParams s;
	Pose        p;
	Vec3        v0, v1, v2;
};
ParticleNearTriangle particleNearTriangle(std::mt19937& rng)
{
	const ShapeParams s  = shape(uniform(rng, 0.2, 1), uniform(rng, 0.2, 1), uniform(rng, 0.2, 1), uniform(rng, 2, 10), uniform(rng, 2, 10));
	const double      r  = s.halfLengths.maxCoeff();
	const Vec3        v0 = randomUnit(rng) * uniform(rng, 0.2, 1.5) * r * 1.2;
	return {
		s, pose(Vec3::Zero(), randomRotation(rng)), v0, v0 + randomUnit(rng) * uniform(rng, 0.3, 3) * r, v0 + randomUnit(rng) * uniform(rng, 0.3, 3) * r
	};
}

// The smallest inside-outside value of the particle over the triangle, sampled on a barycentric grid (vertices and
// edges included): > 0 when no sampled point is inside.
double smallestPsiOnTriangle(const ShapeParams& s, const Pose& p, const Vec3& v0, const Vec3& v1, const Vec3& v2)
{
	double    smallest = std::numeric_limits<double>::infinity();
	const int n        = 120;
	for (int i = 0; i <= n; ++i)
		for (int j = 0; i + j <= n; ++j)
			smallest = std::min(smallest, psiAt(s, p, v0 + (double(i) / n) * (v1 - v0) + (double(j) / n) * (v2 - v0)));
	return smallest;
}

// The farthest a point within boundingRadius of the centre moved from one pose to the other: the centre's
// displacement plus the chord of the turn, 2 R sin(angle / 2).
double largestDisplacement(const Pose& from, const Pose& to, double boundingRadius)
{
	const double cosHalfTurn = std::min(1.0, std::abs(from.orientation.coeffs().dot(to.orientation.coeffs())));
	return (to.position - from.position).norm() + 2 * boundingRadius * std::sqrt(1 - cosHalfTurn * cosHalfTurn);
}

// The triangle's point nearest x, from a fine barycentric grid (independent of the library's region tests).
Vec3 closestOnTriangleByBruteForce(const Vec3& x, const Vec3& v0, const Vec3& v1, const Vec3& v2)
{
	Vec3      best = v0;
	const int n    = 400;
	for (int i = 0; i <= n; ++i)
		for (int j = 0; i + j <= n; ++j) {
			const Vec3 y = v0 + (double(i) / n) * (v1 - v0) + (double(j) / n) * (v2 - v0);
			if ((y - x).squaredNorm() < (best - x).squaredNorm()) best = y;
		}
	return best;
}
}

// Where triangleClearance is positive no point of the triangle is inside the particle and the contact solver finds no
// overlap; it is positive for most pairs that are clearly apart (88-92 % of them over the seeds 1-5 and 17: at least
// 80 % asked), and never for an overlapping pair.
TEST(Triangle, ClearanceIsExactWhereItRejects)
{
	std::mt19937 rng(17);
	int          rejected = 0, apart = 0;
	for (int k = 0; k < 400; ++k) {
		const auto [s, p, v0, v1, v2] = particleNearTriangle(rng);
		const double       smallest   = smallestPsiOnTriangle(s, p, v0, v1, v2);
		const bool         separated  = triangleClearance(s, boundingRadius(s), p, v0, v1, v2) > 0;
		const ContactPoint c          = superellipsoidTriangle(s, p, v0, v1, v2);
		if (separated) {
			++rejected;
			EXPECT_GT(smallest, 0) << "case " << k << ": a triangle point inside a particle said to be apart";
			EXPECT_FALSE(c.overlapping) << "case " << k;
		}
		if (c.overlapping) EXPECT_FALSE(separated) << "case " << k;
		apart += smallest > 0.1; // the sampled triangle clearly outside: gauge > 1.05
	}
	EXPECT_GT(apart, 100);
	std::printf("triangleClearance: %d rejected of %d clearly apart\n", rejected, apart);
	EXPECT_GT(rejected, 0.8 * apart) << rejected << " rejected of " << apart << " clearly apart";
}

// The clearance is a distance the particle may travel: moved and turned so that its largestDisplacement is 0.98 of the
// clearance (the translation straight at the triangle's nearest point, the worst direction, and a random turn), it
// still misses the triangle; moved 1.5 times the clearance that way (and not turned) it reaches the triangle in some
// cases (the bound is tight where the nearest point is a face point and the support value exact).
TEST(Triangle, ClearanceBoundsTheTravelThatKeepsItApart)
{
	std::mt19937 rng(23);
	int          tested = 0, reachedBeyond = 0;
	for (int k = 0; k < 600 && tested < 150; ++k) {
		const auto [s, p, v0, v1, v2] = particleNearTriangle(rng);
		const double R                = boundingRadius(s);
		const double clearance        = triangleClearance(s, R, p, v0, v1, v2);
		if (!(clearance > 0)) continue;
		++tested;
		const Vec3   toTriangle = (closestOnTriangleByBruteForce(p.position, v0, v1, v2) - p.position).normalized();
		const double share      = uniform(rng, 0, 1); // of the allowed travel taken by the translation
		const double chord      = (1 - share) * 0.98 * clearance;
		const Quat   turn(Eigen::AngleAxisd(2 * std::asin(std::min(1.0, chord / (2 * R))), randomUnit(rng)));
		const Pose   moved = pose(p.position + share * 0.98 * clearance * toTriangle, turn * p.orientation);
		EXPECT_NEAR(largestDisplacement(p, moved, R), 0.98 * clearance, 1e-9 * R) << "case " << k;
		EXPECT_GT(smallestPsiOnTriangle(s, moved, v0, v1, v2), 0) << "case " << k << ": moved within its clearance, it reaches the triangle";
		reachedBeyond += smallestPsiOnTriangle(s, pose(p.position + 1.5 * clearance * toTriangle, p.orientation), v0, v1, v2) <= 0;
	}
	EXPECT_GE(tested, 100);
	EXPECT_GT(reachedBeyond, 0) << "the clearance is never tight: of " << tested;
}

// Poses within one collider stride (centres within the sweep length of the reference along each axis, orientations
// within the rotation margin of the reference, drawn at the limits as often as inside them): the surface points of a
// random particle moved from one pose to another, sampled, never move farther than strideTravel of the first, which the
// largest displacement reaches within 2 % at the limits; a sphere's surface (no turn counted: it turns onto itself)
// likewise.
TEST(Triangle, StrideTravelBoundsTheMotionWithinAStride)
{
	std::mt19937 rng(29);
	double       closest = 0;
	for (int k = 0; k < 300; ++k) {
		const bool        sphere = k % 3 == 0;
		const double      r      = uniform(rng, 0.2, 1);
		const ShapeParams s
		        = sphere ? shape(r, r, r, 2, 2) : shape(uniform(rng, 0.2, 1), uniform(rng, 0.2, 1), r, uniform(rng, 2, 10), uniform(rng, 2, 10));
		const double sweep = uniform(rng, 0, 0.1), margin = uniform(rng, 0, 0.3);
		const Vec3   refPosition = Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
		const Quat   ref         = randomRotation(rng);
		const bool   atLimit     = k % 2 == 0;
		const auto   within      = [&](double sign, double& displaced, double& turned) {
                        const Vec3 offset = sweep
                                * (atLimit ? Vec3(0.999999 * sign * Vec3(1, -1, 1)) : Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)));
                        turned    = atLimit ? margin : uniform(rng, 0, margin);
                        displaced = offset.norm();
                        return pose(refPosition + offset, Quat(Eigen::AngleAxisd(sign * turned, atLimit ? Vec3::UnitZ() : randomUnit(rng))) * ref);
		};
		double       displaced, turned, unused1, unused2;
		const Pose   from = within(1, displaced, turned), to = within(-1, unused1, unused2);
		const double R        = boundingRadius(s);
		const double bound    = strideTravel(displaced, sweep, sphere ? 0 : turned, sphere ? 0 : margin, R);
		double       farthest = (to.position - from.position).norm(); // a sphere's surface, whatever it turns
		for (int i = 0; i < 400 && !sphere; ++i) {
			const Vec3 local = surfacePoint(s, uniform(rng, -M_PI / 2, M_PI / 2), uniform(rng, -M_PI, M_PI));
			farthest         = std::max(farthest, (to.position + to.orientation * local - from.position - from.orientation * local).norm());
		}
		EXPECT_LE(farthest, bound * (1 + 1e-12)) << "case " << k;
		if (!sphere) EXPECT_LE(largestDisplacement(from, to, R), bound * (1 + 1e-12)) << "case " << k;
		if (atLimit && !sphere) closest = std::max(closest, largestDisplacement(from, to, R) / bound);
	}
	EXPECT_GT(closest, 0.98) << "strideTravel is never approached";
}
