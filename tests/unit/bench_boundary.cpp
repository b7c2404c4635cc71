// Micro-benchmark of the boundary contacts: ns per call of superellipsoidTriangle (face and edge contacts) and
// superellipsoidBox (face and edge contacts), s = 2, 4, 8, for ordinary super-ellipsoids and for poly-super-ellipsoids
// (six half-lengths), whose cost is to stay close to the ordinary one: the two are timed in alternated rounds
// (benchsupport::pairedCost), which prints their ratio.
#include "BenchSupport.hpp"
#include "BoundaryContact.hpp"
#include "ContactTestSupport.hpp"

#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

using namespace sqmath;
using contacttest::randomRotation;
using contacttest::uniform;

namespace {

struct Placed {
	ShapeParams shape;
	Pose        pose;
};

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

// Times one kind of boundary (its contact function, the face test of its deepest point, the spread of the positions)
// on ordinary and poly placements alike, and prints the ratio.
void compare(
        const char*                                       name,
        double                                            index,
        bool                                              face,
        const std::function<ContactPoint(const Placed&)>& contact,
        const std::function<bool(const Vec3&)>&           onFace,
        double                                            spread)
{
	const int  n       = 2000;
	const auto depthOf = [&contact](const Placed& k) { return contact(k).depth; };
	const auto cost    = benchsupport::pairedCost(
                placements(index, false, n, face, contact, onFace, spread), placements(index, true, n, face, contact, onFace, spread), depthOf);
	benchsupport::printPairedCost((std::string(name) + (face ? " face" : " edge")).c_str(), cost);
}

} // namespace

int main()
{
	const auto onTriangle = [](const Placed& k) { return superellipsoidTriangle(k.shape, k.pose, triangle[0], triangle[1], triangle[2]); };
	const auto onBox      = [](const Placed& k) { return superellipsoidBox(k.shape, k.pose, Vec3::Zero(), boxOrientation, boxHalf); };
	for (const double index : { 2.0, 4.0, 8.0 }) {
		std::printf("s = %g (2000 overlapping placements of each kind)\n", index);
		for (const bool face : { true, false }) {
			compare("triangle", index, face, onTriangle, onTriangleFace, 1.5);
			compare("box", index, face, onBox, onBoxFace, 2.2);
		}
	}
	return 0;
}
