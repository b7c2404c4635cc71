// Cold solves of deep overlaps against the brute-force reference (DeepestPointReference.hpp): a part of the fuzz of
// tests/unit/fuzz_deep.cpp (issue 27, item 5), and checks of the reference itself.
#include "DeepestPointReference.hpp"

#include <gtest/gtest.h>

#include <string>

using namespace deepref;

namespace {

// A solver result counts as a wrong depth when the gauge of its deepest point in the other body exceeds the reference
// minimum by more than this. Correct results agree with the reference to ~3e-15 (the largest excess over 10^4 fuzz
// pairs, rounding), while a depth error of 1e-9 of the body's size matters to no contact force.
constexpr double wrongDepthTolerance = 1e-9;

struct FuzzCounts {
	int pairs { 0 }, flagged { 0 }, wrong { 0 };
};

// Cold solves of `pairs` overlapping pairs drawn by `draw` (drawn again when no point of body 1's surface is inside
// body 2: apart, or body 2 contained), against the reference.
template <class Draw> FuzzCounts fuzz(int pairs, Draw draw)
{
	FuzzCounts n;
	while (n.pairs < pairs) {
		const RandomPair pair = draw(n.pairs);
		const Comparison c    = compare(pair, coldSolve(pair));
		if (c.reference1.gauge >= 1) continue;
		++n.pairs;
		if (!c.contact.converged) ++n.flagged;
		else if (c.excess() > wrongDepthTolerance) {
			++n.wrong;
			ADD_FAILURE() << "pair " << n.pairs << ": gauges in the other body " << c.reference1.gauge + c.excess1 << ", "
			              << c.reference2.gauge + c.excess2 << " where the reference finds " << c.reference1.gauge << ", " << c.reference2.gauge;
		}
	}
	return n;
}

Pose at(const Vec3& position)
{
	Pose p;
	p.position = position;
	return p;
}

} // namespace

TEST(Reference, SpheresMatchTheClosedForm)
{
	ShapeParams s1, s2;
	s1.halfLengths = Vec3::Constant(0.7);
	s2.halfLengths = Vec3::Constant(0.4);
	const Vec3 c2  = Vec3(0.3, -0.5, 0.6).normalized() * 0.9;
	// the point of sphere 1 nearest c2 is (|c2| - r1) from it
	EXPECT_NEAR(surfaceMinimum(s1, at(Vec3::Zero()), s2, at(c2)).gauge, (0.9 - 0.7) / 0.4, 1e-12);
	EXPECT_NEAR(surfaceMinimum(s2, at(c2), s1, at(Vec3::Zero())).gauge, (0.9 - 0.4) / 0.7, 1e-12);
}

TEST(Reference, AgreesWithADenserSearch)
{
	// Four times the lattice density and twice the starts find nothing deeper: the default misses no basin.
	std::mt19937 rng(3);
	for (int k = 0; k < 20; ++k) {
		const RandomPair     pair = randomDeepPair(rng, k % 2 == 0, 0.1, 1.0);
		const SurfaceMinimum m = surfaceMinimum(pair.s1, pair.p1, pair.s2, pair.p2), dense = surfaceMinimum(pair.s1, pair.p1, pair.s2, pair.p2, 32, 8);
		EXPECT_LT(m.gauge, dense.gauge + wrongDepthTolerance) << k;
		// on the surface, and its gauge is the one of that point
		EXPECT_NEAR(gauge(pair.s1, m.local), 1, 1e-12);
		EXPECT_DOUBLE_EQ(
		        gauge(pair.s2, pair.p2.orientation.conjugate() * (pair.p1.position + pair.p1.orientation * m.local - pair.p2.position)), m.gauge);
	}
}

TEST(Deep, ColdSolvesOfDeepOverlapsFindTheDeepestPoints)
{
	// Extents overlapping by 0.1 to 0.5 of the smallest half-length: no centre is inside the other body, so every solve
	// should converge (none flagged in 10^4 fuzz pairs). A converged point with lambda >= 0 is a KKT point of the convex
	// problem "minimise psi2 over solid body 1", so the global minimum whenever body 2's centre is outside body 1: a
	// wrong depth would take a false convergence.
	std::mt19937     rng(1);
	const FuzzCounts n = fuzz(500, [&](int k) { return randomDeepPair(rng, k % 2 == 0, 0.1, 0.5); });
	RecordProperty("flagged", n.flagged);
	EXPECT_EQ(n.wrong, 0);
	EXPECT_EQ(n.flagged, 0);
}

TEST(Deep, ColdSolvesOfDeeperOverlapsFindTheDeepestPointsOrAreFlagged)
{
	// Up to 1.5 of the smallest half-length: some centres are inside the other body, which the solver flags.
	std::mt19937     rng(2);
	const FuzzCounts n = fuzz(200, [&](int k) { return randomDeepPair(rng, k % 2 == 0, 0.1, 1.5); });
	RecordProperty("flagged", n.flagged);
	EXPECT_EQ(n.wrong, 0);
	EXPECT_LT(n.flagged, n.pairs / 10);
}

TEST(Deep, ColdSolvesWithACentreJustOutsideTheOtherBodyFindTheDeepestPointsOrAreFlagged)
{
	// The deepest overlaps the solver still answers: every unflagged result is right. About half have the other centre
	// inside and are flagged, some of them with points far off the reference (the YADE adapter uses its fallback then).
	std::mt19937     rng(3);
	const FuzzCounts n = fuzz(200, [&](int k) { return randomPairCentreNearSurface(rng, k % 2 == 0); });
	RecordProperty("flagged", n.flagged);
	EXPECT_EQ(n.wrong, 0);
	EXPECT_LT(n.flagged, 0.7 * n.pairs);
}
