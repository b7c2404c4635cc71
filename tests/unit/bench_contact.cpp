// Micro-benchmark of the pair contact solver: ns per call and Newton iterations, for new contacts (centre-line start)
// and warm-started ones (the previous step's solution, after a relative move of ~1e-4 of the size), s = 2, 4, 8, for
// ordinary super-ellipsoids and for poly-super-ellipsoids (six half-lengths each), whose cost is to stay close to the
// ordinary one: the two are timed in alternated rounds (benchsupport::pairedCost), which prints their ratio.
#include "BenchSupport.hpp"
#include "ContactHertzRadii.hpp"
#include "ContactRejection.hpp"
#include "ContactTestSupport.hpp"
#include "PairContact.hpp"

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

using namespace sqmath;
using contacttest::randomRotation;
using contacttest::randomUnit;
using contacttest::uniform;

namespace {

struct Pair {
	ShapeParams   s1, s2;
	Pose          p1, p2, moved2;
	PairWarmStart warm; // solution at (p1, p2)
};


double reach(const ShapeParams& s, const Quat& q, const Vec3& u) { return u.dot(q * supportPoint(s, q.conjugate() * u)); }

Vec3 randomHalfLengths(std::mt19937& rng) { return Vec3(uniform(rng, 0.3, 1), uniform(rng, 0.3, 1), uniform(rng, 0.3, 1)); }

// Random pairs with an overlap of up to 5% of the smaller half-length along a random direction.
std::vector<Pair> makePairs(double index, int n, bool poly)
{
	std::mt19937      rng(42);
	std::vector<Pair> pairs;
	while (int(pairs.size()) < n) {
		Pair k;
		k.s1.halfLengths = randomHalfLengths(rng);
		k.s2.halfLengths = randomHalfLengths(rng);
		k.s1.s1 = k.s1.s2 = k.s2.s1 = k.s2.s2 = index;
		if (poly) {
			k.s1 = polySuperellipsoid(k.s1.halfLengths, randomHalfLengths(rng), index, index);
			k.s2 = polySuperellipsoid(k.s2.halfLengths, randomHalfLengths(rng), index, index);
		}
		k.p1.orientation     = randomRotation(rng);
		k.p2.orientation     = randomRotation(rng);
		const Vec3   u       = randomUnit(rng);
		const double overlap = uniform(rng, 0, 0.05) * smallestHalfLength(k.s1);
		k.p2.position        = (reach(k.s1, k.p1.orientation, u) + reach(k.s2, k.p2.orientation, -u) - overlap) * u;
		const ContactPoint c = superellipsoidPair(k.s1, k.p1, k.s2, k.p2, k.warm);
		if (!c.converged || !c.overlapping) continue;
		const double size    = smallestHalfLength(k.s2);
		k.moved2.position    = k.p2.position + 1e-4 * size * randomUnit(rng);
		k.moved2.orientation = (Quat(Eigen::AngleAxisd(1e-4, randomUnit(rng))) * k.p2.orientation).normalized();
		pairs.push_back(k);
	}
	return pairs;
}

// Newton iterations of both sub-problems per pair, and the pairs that did not converge.
struct Iterations {
	double mean { 0 };
	int    max { 0 }, notConverged { 0 };
};

template <class Solve> Iterations iterations(const std::vector<Pair>& pairs, Solve solve)
{
	Iterations it;
	long       total = 0;
	for (const Pair& k : pairs) {
		const ContactPoint c = solve(k);
		total += c.iterations;
		it.max = std::max(it.max, c.iterations);
		it.notConverged += !c.converged;
	}
	it.mean = double(total) / pairs.size();
	return it;
}

// Times a solve on the ordinary and the poly pairs alternately, and counts the iterations of each.
template <class Solve> void report(const char* what, const std::vector<Pair>& ordinary, const std::vector<Pair>& poly, Solve solve)
{
	benchsupport::printPairedCost(what, benchsupport::pairedCost(ordinary, poly, [&](const Pair& k) { return solve(k).depth; }));
	const Iterations o = iterations(ordinary, solve), p = iterations(poly, solve);
	if (o.max > 0)
		std::printf(
		        "  %-14s iterations per pair (both sub-problems): ordinary mean %.2f max %d, poly mean %.2f max %d; not converged %d, %d\n",
		        "",
		        o.mean,
		        o.max,
		        p.mean,
		        p.max,
		        o.notConverged,
		        p.notConverged);
}

} // namespace

int main()
{
	const int n = 2000;
	for (const double index : { 2.0, 4.0, 8.0 }) {
		const std::vector<Pair> ordinary = makePairs(index, n, false), poly = makePairs(index, n, true);
		std::printf("s = %g (%d overlapping random pairs of each kind)\n", index, n);
		report("new", ordinary, poly, [](const Pair& k) {
			PairWarmStart fresh;
			return superellipsoidPair(k.s1, k.p1, k.s2, k.moved2, fresh);
		});
		report("warm", ordinary, poly, [](const Pair& k) {
			PairWarmStart warm = k.warm;
			return superellipsoidPair(k.s1, k.p1, k.s2, k.moved2, warm);
		});
		report("warm + radii", ordinary, poly, [](const Pair& k) {
			PairWarmStart    warm = k.warm;
			ContactPoint     c    = superellipsoidPair(k.s1, k.p1, k.s2, k.moved2, warm);
			const HertzRadii r    = contactHertzRadii(surfaceAt(k.s1, k.p1, c.point1), surfaceAt(k.s2, k.moved2, c.point2), c.normal, c.depth, 0);
			c.depth += r.forceRadius;
			return c;
		});
		report("check", ordinary, poly, [](const Pair& k) {
			ContactPoint c;
			c.depth = mayOverlap(k.s1, k.p1, k.s2, k.moved2);
			return c;
		});
	}
	return 0;
}
