// Micro-benchmark of the pair contact solver: ns per call and Newton iterations, for new contacts (centre-line start)
// and warm-started ones (the previous step's solution, after a relative move of ~1e-4 of the size), s = 2, 4, 8; then
// the same for pairs of poly-super-ellipsoids (six half-lengths each), whose cost is to stay close to the ordinary one.
#include "ContactHertzRadii.hpp"
#include "ContactRejection.hpp"
#include "ContactTestSupport.hpp"
#include "PairContact.hpp"

#include <algorithm>
#include <chrono>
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

struct Stats {
	double nsPerCall { 0 }, meanIterations { 0 };
	int    maxIterations { 0 }, notConverged { 0 };
};

// Best time of `repeats` passes over all pairs (robust to a busy machine); iterations from the first pass.
template <class Solve> Stats measure(const std::vector<Pair>& pairs, int repeats, Solve solve)
{
	Stats  st;
	long   iterations = 0;
	double sink = 0, bestNs = 1e300;
	for (int r = 0; r < repeats; ++r) {
		const auto start = std::chrono::steady_clock::now();
		for (const Pair& k : pairs) {
			const ContactPoint c = solve(k);
			sink += c.depth;
			if (r > 0) continue;
			iterations += c.iterations;
			st.maxIterations = std::max(st.maxIterations, c.iterations);
			st.notConverged += !c.converged;
		}
		bestNs = std::min(bestNs, std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count());
	}
	st.nsPerCall      = bestNs / pairs.size();
	st.meanIterations = double(iterations) / pairs.size();
	if (sink == 12345.678) std::printf(" "); // keeps the calls from being optimised away
	return st;
}

void report(const char* what, const Stats& s)
{
	std::printf(
	        "  %-6s %8.0f ns/call   iterations per pair (both sub-problems): mean %.2f max %d   not converged %d\n",
	        what,
	        s.nsPerCall,
	        s.meanIterations,
	        s.maxIterations,
	        s.notConverged);
}

} // namespace

int main()
{
	const int n = 2000, repeats = 20;
	for (const bool poly : { false, true })
		for (const double index : { 2.0, 4.0, 8.0 }) {
			const std::vector<Pair> pairs = makePairs(index, n, poly);
			std::printf("%ss = %g (%d overlapping random pairs)\n", poly ? "poly " : "", index, n);
			report("new", measure(pairs, repeats, [](const Pair& k) {
				       PairWarmStart fresh;
				       return superellipsoidPair(k.s1, k.p1, k.s2, k.moved2, fresh);
			       }));
			report("warm", measure(pairs, repeats, [](const Pair& k) {
				       PairWarmStart warm = k.warm;
				       return superellipsoidPair(k.s1, k.p1, k.s2, k.moved2, warm);
			       }));
			report("radii", measure(pairs, repeats, [](const Pair& k) {
				       PairWarmStart    warm = k.warm;
				       ContactPoint     c    = superellipsoidPair(k.s1, k.p1, k.s2, k.moved2, warm);
				       const HertzRadii r
				               = contactHertzRadii(surfaceAt(k.s1, k.p1, c.point1), surfaceAt(k.s2, k.moved2, c.point2), c.normal, c.depth, 0);
				       c.depth += r.forceRadius;
				       return c;
			       }));
			report("check", measure(pairs, repeats, [](const Pair& k) {
				       ContactPoint c;
				       c.depth = mayOverlap(k.s1, k.p1, k.s2, k.moved2);
				       return c;
			       }));
		}
	return 0;
}
