// Micro-benchmark of the boundary contacts: ns per call of superellipsoidTriangle (face and edge contacts) and
// superellipsoidBox (face and edge contacts), s = 2, 4, 8, for ordinary super-ellipsoids and then poly-super-ellipsoids
// (six half-lengths), whose cost is to stay close to the ordinary one. Best of several passes: robust to a busy machine.
#include "BoundaryContact.hpp"
#include "SuperellipsoidGeometry.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <random>
#include <vector>

using namespace sqmath;

namespace {

struct Placed {
	ShapeParams shape;
	Pose        pose;
};

double uniform(std::mt19937& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

Quat randomRotation(std::mt19937& rng)
{
	std::normal_distribution<double> normal;
	return Quat(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
}

Vec3 randomHalfLengths(std::mt19937& rng) { return Vec3(uniform(rng, 0.3, 1), uniform(rng, 0.3, 1), uniform(rng, 0.3, 1)); }

ShapeParams randomShape(std::mt19937& rng, double index, bool poly)
{
	ShapeParams s;
	s.halfLengths = randomHalfLengths(rng);
	s.s1 = s.s2 = index;
	return poly ? polySuperellipsoid(s.halfLengths, randomHalfLengths(rng), index, index) : s;
}

// The triangle and the box every case is against: a triangle about the size of the particles in the z = 0 plane, and a
// box of half-extents 1 x 0.8 x 0.6 about the origin, rotated.
const Vec3 triangle[3] = { Vec3(-1.2, -0.8, 0), Vec3(1.3, -0.7, 0), Vec3(0.1, 1.4, 0) };
const Vec3 boxHalf(1, 0.8, 0.6);
const Quat boxOrientation = Quat(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()));

bool onTriangleFace(const Vec3& q)
{
	for (int k = 0; k < 3; ++k) {
		const Vec3 &a = triangle[k], &b = triangle[(k + 1) % 3];
		if ((b - a).cross(q - a).z() < 1e-9) return false;
	}
	return true;
}

bool onBoxFace(const Vec3& q) // q global: on a face of the box away from its edges
{
	const Vec3 local   = (boxOrientation.conjugate() * q).cwiseAbs();
	int        onFaces = 0;
	for (int k = 0; k < 3; ++k)
		onFaces += local[k] > boxHalf[k] - 1e-9;
	return onFaces == 1;
}

// Random overlapping placements (rejection sampling of positions around the body) whose deepest point of the
// boundary is on a face (`face`) or on an edge or vertex.
std::vector<Placed> placements(
        double                                            index,
        bool                                              poly,
        int                                               n,
        bool                                              face,
        const std::function<ContactPoint(const Placed&)>& contact,
        const std::function<bool(const Vec3&)>&           onFace,
        double                                            spread)
{
	std::mt19937        rng(7);
	std::vector<Placed> out;
	while (int(out.size()) < n) {
		Placed k { randomShape(rng, index, poly), Pose() };
		k.pose.orientation   = randomRotation(rng);
		k.pose.position      = Vec3(uniform(rng, -spread, spread), uniform(rng, -spread, spread), uniform(rng, -spread, spread));
		const ContactPoint c = contact(k);
		if (c.overlapping && c.depth < 0.05 * smallestHalfLength(k.shape) && onFace(c.point1) == face) out.push_back(k);
	}
	return out;
}

double nsPerCall(const std::vector<Placed>& cases, const std::function<ContactPoint(const Placed&)>& contact)
{
	double best = 1e300, sink = 0;
	for (int r = 0; r < 20; ++r) {
		const auto start = std::chrono::steady_clock::now();
		for (const Placed& k : cases)
			sink += contact(k).depth;
		best = std::min(best, std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count());
	}
	if (sink == 12345.678) std::printf(" "); // keeps the calls from being optimised away
	return best / cases.size();
}

} // namespace

int main()
{
	const auto onTriangle = [](const Placed& k) { return superellipsoidTriangle(k.shape, k.pose, triangle[0], triangle[1], triangle[2]); };
	const auto onBox      = [](const Placed& k) { return superellipsoidBox(k.shape, k.pose, Vec3::Zero(), boxOrientation, boxHalf); };
	const int  n          = 2000;
	for (const bool poly : { false, true })
		for (const double index : { 2.0, 4.0, 8.0 }) {
			std::printf("%ss = %g (%d overlapping placements each)\n", poly ? "poly " : "", index, n);
			for (const bool face : { true, false }) {
				const auto tri = placements(index, poly, n, face, onTriangle, onTriangleFace, 1.5);
				const auto box = placements(index, poly, n, face, onBox, onBoxFace, 2.2);
				std::printf(
				        "  triangle %-4s %6.0f ns/call   box %-4s %6.0f ns/call\n",
				        face ? "face" : "edge",
				        nsPerCall(tri, onTriangle),
				        face ? "face" : "edge",
				        nsPerCall(box, onBox));
			}
		}
	return 0;
}
