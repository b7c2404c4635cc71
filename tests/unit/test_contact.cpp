// Unit tests of the contact solver against closed forms (spheres, aligned shapes, planes, sphere-triangle) and against
// the defining optimality conditions of the deepest points (You & Zhao 2018) for general shapes.
#include "ContactSolver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace sqmath;

namespace {

ShapeParams shape(double a, double b, double c, double s1, double s2)
{
	ShapeParams p;
	p.halfLengths = Vec3(a, b, c);
	p.s1          = s1;
	p.s2          = s2;
	return p;
}

ShapeParams sphere(double r) { return shape(r, r, r, 2, 2); }

Pose pose(const Vec3& position, const Quat& orientation = Quat::Identity())
{
	Pose p;
	p.position    = position;
	p.orientation = orientation;
	return p;
}

Vec3 randomUnit(std::mt19937& rng)
{
	std::normal_distribution<double> normal;
	Vec3                             v;
	do
		v = Vec3(normal(rng), normal(rng), normal(rng));
	while (v.norm() < 1e-6);
	return v.normalized();
}

Quat randomRotation(std::mt19937& rng)
{
	std::normal_distribution<double> normal;
	return Quat(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
}

double uniform(std::mt19937& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

Vec3 toLocal(const Pose& p, const Vec3& x) { return p.orientation.conjugate() * (x - p.position); }

// Scaled potential of a placed shape at a global point, and its global gradient.
double psiAt(const ShapeParams& s, const Pose& p, const Vec3& x) { return scaledPotential(s, toLocal(p, x)).value; }
Vec3   gradientAt(const ShapeParams& s, const Pose& p, const Vec3& x) { return p.orientation * scaledPotential(s, toLocal(p, x)).gradient; }

// Global surface point on the ray from the centre along the local direction d.
Vec3 surfaceAlong(const ShapeParams& s, const Pose& p, const Vec3& localDir) { return p.position + p.orientation * (localDir / gauge(s, localDir)); }

bool allFinite(const ContactPoint& c)
{
	return c.point1.allFinite() && c.point2.allFinite() && c.contactPoint.allFinite() && c.normal.allFinite() && std::isfinite(c.depth);
}

// Finite, or the "no contact here" of a facet whose coplanar neighbour takes the contact.
bool finiteOrNone(const ContactPoint& c) { return c.depth == noContactDepth ? !c.overlapping : allFinite(c); }

ContactPoint solveNew(const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, const Pose& p2)
{
	PairWarmStart warm;
	return superellipsoidPair(s1, p1, s2, p2, warm);
}

ShapeParams randomShape(std::mt19937& rng, double scale = 1)
{
	return shape(
	        scale * uniform(rng, 0.2, 1),
	        scale * uniform(rng, 0.2, 1),
	        scale * uniform(rng, 0.2, 1),
	        uniform(rng, minShapeIndex, maxShapeIndex),
	        uniform(rng, minShapeIndex, maxShapeIndex));
}

// Support function of a placed shape along the global unit direction u.
double reach(const ShapeParams& s, const Quat& q, const Vec3& u) { return u.dot(q * supportPoint(s, q.conjugate() * u)); }

// Pose of body 2 (random orientation) whose extent along a random direction u overlaps body 1's by `overlap`.
Pose partnerAlong(std::mt19937& rng, const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, double overlap)
{
	const Vec3 u = randomUnit(rng);
	const Quat q = randomRotation(rng);
	return pose(p1.position + (reach(s1, p1.orientation, u) + reach(s2, q, u) - overlap) * u, q);
}

// A centre inside the other body: the deep regime, flagged rather than solved.
bool centreInside(const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, const Pose& p2)
{
	return gauge(s1, toLocal(p1, p2.position)) < 1 || gauge(s2, toLocal(p2, p1.position)) < 1;
}


// Smallest psi2 over a dense sample of body 1's surface: the rays through an n x n grid on each face of its bounding
// box, projected onto the surface. Negative when the bodies overlap (that point of body 1 is strictly inside body 2).
// An independent check of the solver: no Newton, no support functions.
// Smallest value of f over an (n+1) x (n+1) grid on each face of the cube [-1, 1]^3.
template <class F> double minOverCubeSurface(int n, const F& f)
{
	double best = std::numeric_limits<double>::infinity();
	for (int axis = 0; axis < 3; ++axis)
		for (const double side : { -1.0, 1.0 })
			for (int i = 0; i <= n; ++i)
				for (int j = 0; j <= n; ++j) {
					Vec3 u;
					u[axis]           = side;
					u[(axis + 1) % 3] = -1 + 2.0 * i / n;
					u[(axis + 2) % 3] = -1 + 2.0 * j / n;
					best              = std::min(best, f(u));
				}
	return best;
}

double sampledMinPotential(const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, const Pose& p2, int n)
{
	return minOverCubeSurface(n, [&](const Vec3& u) { return psiAt(s2, p2, surfaceAlong(s1, p1, u.cwiseProduct(s1.halfLengths))); });
}

// Blocky rods (half-lengths 1, 0.2, 0.2) crossed near contact, found by a randomised search over poses near contact:
// cold Newton starts that failed (a NaN step on a singular tangent Hessian, an ascent step, or 30 iterations on two flat
// faces), and all overlap. In the "L" cases the two ends overlap by a corner and the centre line runs diagonally past
// both, so the overlap along it is a gap of about one half-length.
struct CrossedRods {
	double s;
	Quat   q1, q2;
	Vec3   c2;
};

const Quat quarterTurnZ(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));

const CrossedRods crossedRods[] = {
	// "L": the ends overlap by a corner
	{ 9.3053130585317589, Quat::Identity(), quarterTurnZ, Vec3(-1.1391178299865716, 1.1316612922320839, -0.00092802685699764416) },
	{ 8.101712037869147, Quat::Identity(), quarterTurnZ, Vec3(1.1814365442808183, -1.0299236877583364, 0.00021091005085459403) },
	{ 8.1238108313814514,
	  Quat(0.36045485544954553, -0.51602409839285723, -0.59711592401583968, 0.49723636265602711),
	  Quat(-0.096719131286619742, -0.78710885825533505, -0.057340579796807956, 0.6064792764866006),
	  Vec3(0.51906845636153687, -1.0566506578807149, -1.0391717610947495) },
	// "T": an end face pressed into a side face
	{ 9.167280646546029, Quat::Identity(), quarterTurnZ, Vec3(-0.00039398343948913853, -1.1560419796529604, 0.086334783931673778) },
	{ 9.0156739871401612,
	  Quat(-0.34302591025826223, -0.8146778772061779, -0.21941894261826847, 0.4129025416519102),
	  Quat(-0.53452213443753194, -0.7312168737013095, 0.42091162920899022, 0.049410239904921327),
	  Vec3(-0.58733187151158939, 0.018340114606862724, 1.0292057448886403) },
};

ShapeParams blockyRod(double s) { return shape(1, 0.2, 0.2, s, s); }

} // namespace

// ------------------------------------------------------------------ pairs: closed forms

TEST(Pair, SpheresMatchClosedForm)
{
	std::mt19937      rng(1);
	const double      r1 = 0.5, r2 = 0.3;
	const ShapeParams s1 = sphere(r1), s2 = sphere(r2);
	for (const double gap : { -0.05, -1e-4, 0.02 }) {
		for (int k = 0; k < 20; ++k) {
			const Vec3         u = randomUnit(rng), c1(0.1, -0.2, 0.3), c2 = c1 + (r1 + r2 + gap) * u;
			const ContactPoint c = solveNew(s1, pose(c1, randomRotation(rng)), s2, pose(c2, randomRotation(rng)));
			ASSERT_TRUE(c.converged);
			EXPECT_EQ(c.overlapping, gap < 0);
			EXPECT_NEAR(c.depth, -gap, 1e-12);
			EXPECT_LT((c.normal - u).norm(), 1e-10);
			EXPECT_LT((c.point1 - (c1 + r1 * u)).norm(), 1e-10);
			EXPECT_LT((c.point2 - (c2 - r2 * u)).norm(), 1e-10);
			EXPECT_LT((c.contactPoint - 0.5 * (c.point1 + c.point2)).norm(), 1e-15);
		}
	}
}

TEST(Pair, AlignedShapesAlongEachAxisMatchSumOfHalfLengths)
{
	for (const double s : { 2.0, 4.0, 8.0 }) {
		const ShapeParams s1 = shape(0.6, 0.4, 0.3, s, s), s2 = shape(0.5, 0.35, 0.2, s, s);
		for (int k = 0; k < 3; ++k)
			for (const double sign : { 1.0, -1.0 }) {
				const double       overlap = 0.01;
				const Vec3         axis    = sign * Vec3::Unit(k);
				const Vec3         c1(1, 2, 3);
				const Vec3         c2 = c1 + (s1.halfLengths[k] + s2.halfLengths[k] - overlap) * axis;
				const ContactPoint c  = solveNew(s1, pose(c1), s2, pose(c2));
				ASSERT_TRUE(c.converged) << "s=" << s << " axis " << k;
				EXPECT_TRUE(c.overlapping);
				EXPECT_NEAR(c.depth, overlap, 1e-11);
				EXPECT_LT((c.normal - axis).norm(), 1e-10);
				EXPECT_LT((c.point1 - (c1 + s1.halfLengths[k] * axis)).norm(), 1e-9);
				EXPECT_LT((c.point2 - (c2 - s2.halfLengths[k] * axis)).norm(), 1e-9);
			}
	}
}

TEST(Pair, SwappingBodiesGivesSameContactAndOppositeNormal)
{
	std::mt19937 rng(2);
	for (int k = 0; k < 200; ++k) {
		const ShapeParams  s1 = randomShape(rng), s2 = randomShape(rng);
		const Pose         p1 = pose(Vec3::Zero(), randomRotation(rng));
		const Pose         p2 = partnerAlong(rng, s1, p1, s2, uniform(rng, -0.05, 0.1) * s1.halfLengths.minCoeff());
		const ContactPoint c = solveNew(s1, p1, s2, p2), d = solveNew(s2, p2, s1, p1);
		if (!c.converged || !d.converged) continue;
		EXPECT_EQ(c.overlapping, d.overlapping);
		const double size = std::min(s1.halfLengths.minCoeff(), s2.halfLengths.minCoeff());
		EXPECT_NEAR(c.depth, d.depth, 1e-9 * size);
		EXPECT_LT((c.contactPoint - d.contactPoint).norm(), 1e-8 * size);
		EXPECT_LT((c.normal + d.normal).norm(), 1e-8);
	}
}

// ------------------------------------------------------------------ pairs: general shapes, optimality conditions

// P1 minimises psi2 over surface 1: on surface 1, gradients anti-parallel, and no sampled point of surface 1 is deeper.
void expectDeepestPoint(const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, const Pose& p2, const Vec3& P1, std::mt19937& rng)
{
	EXPECT_LT(std::abs(psiAt(s1, p1, P1)), 1e-9);
	const Vec3 g1 = gradientAt(s1, p1, P1), g2 = gradientAt(s2, p2, P1);
	EXPECT_LT(g1.normalized().dot(g2.normalized()), -1 + 1e-9);
	const double deepest = psiAt(s2, p2, P1);
	const Vec3   local   = toLocal(p1, P1);
	for (int k = 0; k < 4000; ++k) {
		const Vec3 far  = randomUnit(rng);
		const Vec3 near = local + 0.05 * s1.halfLengths.minCoeff() * randomUnit(rng);
		EXPECT_LE(deepest, psiAt(s2, p2, surfaceAlong(s1, p1, far)) + 1e-12);
		EXPECT_LE(deepest, psiAt(s2, p2, surfaceAlong(s1, p1, near)) + 1e-12);
	}
}

TEST(Pair, RotatedShapesSatisfyKktConditionsAndAreOptimal)
{
	std::mt19937 rng(3);
	int          checked = 0;
	for (int k = 0; k < 40; ++k) {
		const ShapeParams  s1 = k < 20 ? shape(0.6, 0.3, 0.2, 2, 2) : randomShape(rng);
		const ShapeParams  s2 = k < 20 ? shape(0.4, 0.4, 0.15, 2, 2) : randomShape(rng);
		const Pose         p1 = pose(Vec3(0.3, 0.1, -0.2), randomRotation(rng));
		const Pose         p2 = partnerAlong(rng, s1, p1, s2, uniform(rng, -0.05, 0.1) * s1.halfLengths.minCoeff());
		const ContactPoint c  = solveNew(s1, p1, s2, p2);
		ASSERT_TRUE(c.converged) << k;
		expectDeepestPoint(s1, p1, s2, p2, c.point1, rng);
		expectDeepestPoint(s2, p2, s1, p1, c.point2, rng);
		EXPECT_EQ(c.overlapping, psiAt(s2, p2, c.point1) < 0);
		++checked;
	}
	EXPECT_EQ(checked, 40);
}

TEST(Pair, BlockyNearParallelFacesGiveFaceNormalAndDepth)
{
	// Two blocky cubes face to face, offset sideways, the upper one slightly tilted: the depth lies between the untilted
	// overlap and that plus the dip of the lower edge (tilt * half-width); the normal stays close to the face normal of
	// the lower cube, on which the tilted face rests by its edge region (deepest points that are not opposite each other
	// must not tilt it).
	for (const double s : { 8.0, 10.0 })
		for (const double tilt : { 0.0, 1e-4, 1e-3, 1e-2 }) {
			const ShapeParams  cube    = shape(0.5, 0.5, 0.5, s, s);
			const double       overlap = 0.01;
			const Pose         p1      = pose(Vec3::Zero());
			const Pose         p2      = pose(Vec3(0.2, 0.1, 1 - overlap), Quat(Eigen::AngleAxisd(tilt, Vec3::UnitX())));
			const ContactPoint c       = solveNew(cube, p1, cube, p2);
			ASSERT_TRUE(c.converged) << "s=" << s << " tilt=" << tilt;
			EXPECT_TRUE(c.overlapping);
			EXPECT_GT(c.depth, overlap - 1e-4);
			EXPECT_LT(c.depth, overlap + 0.5 * tilt + 1e-4);
			EXPECT_LT(std::acos(std::min(1.0, c.normal.z())), 1e-4 + 0.1 * tilt);
		}
}

// ------------------------------------------------------------------ pairs: warm start, scales, robustness

TEST(Pair, WarmStartedSequenceNeedsFewIterations)
{
	for (const double s : { 2.0, 4.0, 8.0 }) {
		const ShapeParams s1 = shape(0.5, 0.3, 0.2, s, s), s2 = shape(0.4, 0.25, 0.25, s, s);
		PairWarmStart     warm;
		long              total = 0, worst = 0, steps = 0;
		for (int k = 0; k <= 2000; ++k) {
			// body 2 orbits body 1 while spinning: per step ~1e-3 of the size in translation, 2e-3 rad in rotation
			const double       t    = 2e-3 * k;
			const Vec3         axis = Vec3(std::cos(t), std::sin(0.7 * t), 0.3 * std::cos(1.3 * t)).normalized();
			const Pose         p1   = pose(Vec3::Zero(), Quat(Eigen::AngleAxisd(0.5 * t, Vec3::UnitZ())));
			const Pose         p2   = pose(0.55 * axis, Quat(Eigen::AngleAxisd(t, Vec3(1, 2, 3).normalized())));
			const ContactPoint c    = superellipsoidPair(s1, p1, s2, p2, warm);
			ASSERT_TRUE(c.converged) << "s=" << s << " step " << k;
			if (k == 0) continue; // the cold start
			// a warm solve accepts a step below sqrt(tol) size after one iteration: it agrees with a cold solve to the
			// specified tolerance, relativeTolerance * the smallest half-length (0.2e-6 m here)
			const ContactPoint cold      = solveNew(s1, p1, s2, p2);
			const double       tolLength = SolverSettings().relativeTolerance * 0.2;
			EXPECT_NEAR(c.depth, cold.depth, tolLength);
			EXPECT_LT((c.normal - cold.normal).norm(), 10 * SolverSettings().relativeTolerance);
			total += c.iterations;
			worst = std::max<long>(worst, c.iterations);
			++steps;
		}
		const double meanPerSubProblem = 0.5 * double(total) / steps;
		RecordProperty("meanWarmIterations_s" + std::to_string(int(s)), std::to_string(meanPerSubProblem));
		EXPECT_LE(meanPerSubProblem, s == 2 ? 3.0 : 3.5) << "s=" << s;
		EXPECT_LE(worst, 12) << "s=" << s;
	}
}

TEST(Pair, IsScaleInvariantForTinyBodies)
{
	std::mt19937 rng(4);
	for (int k = 0; k < 50; ++k) {
		const ShapeParams  s1 = randomShape(rng), s2 = randomShape(rng);
		const Pose         p1   = pose(Vec3(0.1, 0.2, 0.3), randomRotation(rng));
		const Pose         p2   = partnerAlong(rng, s1, p1, s2, uniform(rng, -0.05, 0.1) * s1.halfLengths.minCoeff());
		const ContactPoint unit = solveNew(s1, p1, s2, p2);
		const double       f    = 1e-4;
		ShapeParams        t1 = s1, t2 = s2;
		t1.halfLengths *= f;
		t2.halfLengths *= f;
		const ContactPoint tiny = solveNew(t1, pose(f * p1.position, p1.orientation), t2, pose(f * p2.position, p2.orientation));
		ASSERT_EQ(unit.converged, tiny.converged);
		if (!unit.converged) continue;
		EXPECT_NEAR(tiny.depth, f * unit.depth, 1e-8 * f);
		EXPECT_LT((tiny.normal - unit.normal).norm(), 1e-7);
		EXPECT_LT((tiny.contactPoint - f * unit.contactPoint).norm(), 1e-8 * f);
	}
}

TEST(Pair, SizeRatioOfAThousandConverges)
{
	std::mt19937 rng(5);
	for (int k = 0; k < 100; ++k) {
		const ShapeParams big = randomShape(rng), small = randomShape(rng, 1e-3);
		const Pose        p1 = pose(Vec3::Zero(), randomRotation(rng));
		const Pose        p2 = partnerAlong(rng, big, p1, small, uniform(rng, -0.05, 0.2) * small.halfLengths.minCoeff());
		for (const bool swap : { false, true }) {
			const ContactPoint c = swap ? solveNew(small, p2, big, p1) : solveNew(big, p1, small, p2);
			ASSERT_TRUE(c.converged) << k;
			ASSERT_TRUE(allFinite(c));
			EXPECT_LT(std::abs(psiAt(swap ? small : big, swap ? p2 : p1, c.point1)), 1e-9);
			EXPECT_EQ(c.overlapping, psiAt(swap ? big : small, swap ? p1 : p2, c.point1) < 0);
		}
	}
}

TEST(Pair, DeepOverlapsConvergeOrAreFlagged)
{
	std::mt19937 rng(6);
	int          converged = 0, total = 0;
	for (int k = 0; k < 500; ++k) {
		const ShapeParams  s1 = randomShape(rng), s2 = randomShape(rng);
		const Pose         p1      = pose(Vec3::Zero(), randomRotation(rng));
		const double       overlap = uniform(rng, 0.1, 1.0) * (s1.halfLengths.minCoeff() + s2.halfLengths.minCoeff());
		const Pose         p2      = partnerAlong(rng, s1, p1, s2, overlap);
		const ContactPoint c       = solveNew(s1, p1, s2, p2);
		ASSERT_TRUE(allFinite(c));
		if (centreInside(s1, p1, s2, p2)) {
			EXPECT_TRUE(c.overlapping && !c.converged) << k;
			continue;
		}
		++total;
		if (!c.converged) continue;
		++converged;
		if (psiAt(s2, p2, c.point1) < 0) {
			EXPECT_TRUE(c.overlapping) << k;
		}
		EXPECT_LT(std::abs(psiAt(s1, p1, c.point1)), 1e-9);
		EXPECT_LT(std::abs(psiAt(s2, p2, c.point2)), 1e-9);
	}
	RecordProperty("deepConvergedFraction", std::to_string(double(converged) / total));
	EXPECT_GT(total, 100);
	EXPECT_GT(converged, 0.95 * total);
	// centres coinciding exactly
	const ContactPoint same = solveNew(shape(0.5, 0.3, 0.2, 4, 3), pose(Vec3::Zero()), shape(0.4, 0.4, 0.1, 2, 6), pose(Vec3::Zero()));
	EXPECT_TRUE(allFinite(same));
	EXPECT_TRUE(same.overlapping && !same.converged);
}

TEST(Pair, FuzzNeverProducesNaNAndMayOverlapNeverRejectsOverlap)
{
	std::mt19937 rng(7);
	int          failed = 0, overlapping = 0, shallow = 0;
	for (int k = 0; k < 3000; ++k) {
		const ShapeParams  s1 = randomShape(rng), s2 = randomShape(rng);
		const Pose         p1 = pose(Vec3(uniform(rng, -1, 1), 0, 0), randomRotation(rng));
		const Pose         p2 = pose(p1.position + uniform(rng, 0, 2.2) * randomUnit(rng), randomRotation(rng));
		PairWarmStart      warm;
		const ContactPoint c = superellipsoidPair(s1, p1, s2, p2, warm);
		ASSERT_TRUE(allFinite(c)) << k;
		if (c.overlapping) {
			EXPECT_TRUE(mayOverlap(s1, p1, s2, p2)) << k;
		}
		if (centreInside(s1, p1, s2, p2)) {
			EXPECT_TRUE(c.overlapping && !c.converged);
			continue;
		}
		++shallow;
		if (!c.converged) {
			++failed;
			continue;
		}
		EXPECT_LT(std::abs(psiAt(s1, p1, c.point1)), 1e-9);
		EXPECT_LT(std::abs(psiAt(s2, p2, c.point2)), 1e-9);
		EXPECT_NEAR(c.normal.norm(), 1, 1e-12);
		overlapping += c.overlapping;
		// the warm start after a small move stays converged
		Pose moved = p2;
		moved.position += 1e-3 * randomUnit(rng);
		const ContactPoint again = superellipsoidPair(s1, p1, s2, moved, warm);
		ASSERT_TRUE(allFinite(again));
		if (!centreInside(s1, p1, s2, moved)) {
			EXPECT_TRUE(again.converged) << k;
		}
	}
	RecordProperty("fuzzNotConverged", failed);
	EXPECT_LT(failed, shallow / 100);
	EXPECT_GT(overlapping, shallow / 10);
}

TEST(Pair, ColdStartOnCrossedBlockyRodsFindsTheDeepestPoints)
{
	for (const CrossedRods& k : crossedRods) {
		const ShapeParams rod = blockyRod(k.s);
		const Pose        p1 = pose(Vec3::Zero(), k.q1), p2 = pose(k.c2, k.q2);
		const double      sampled1 = sampledMinPotential(rod, p1, rod, p2, 100), sampled2 = sampledMinPotential(rod, p2, rod, p1, 100);
		ASSERT_LT(sampled1, 0) << "the case overlaps";
		const ContactPoint c = solveNew(rod, p1, rod, p2);
		ASSERT_TRUE(c.converged) << "s=" << k.s;
		EXPECT_TRUE(c.overlapping);
		EXPECT_GT(c.depth, 0);
		// on the surfaces, and at least as deep as every sampled surface point
		EXPECT_LT(std::abs(psiAt(rod, p1, c.point1)), 1e-9);
		EXPECT_LT(std::abs(psiAt(rod, p2, c.point2)), 1e-9);
		EXPECT_LE(psiAt(rod, p2, c.point1), sampled1 + 1e-9) << "s=" << k.s;
		EXPECT_LE(psiAt(rod, p1, c.point2), sampled2 + 1e-9) << "s=" << k.s;
		// with the normal as the hint axis (as the previous step's normal would be): the same contact
		PairWarmStart      cold;
		const ContactPoint hinted = superellipsoidPair(rod, p1, rod, p2, cold, {}, c.normal);
		ASSERT_TRUE(hinted.converged);
		EXPECT_NEAR(hinted.depth, c.depth, 1e-9);
	}
}

TEST(Pair, ColdStartsOfCrossedBlockyRodsNearContactConverge)
{
	// The randomised search that found the cases above: before the retries and the singular-Hessian guard about 5 in
	// 10^4 of these cold starts failed.
	std::mt19937 rng(12);
	int          failed = 0, total = 0;
	for (int k = 0; k < 20000; ++k) {
		const ShapeParams rod = blockyRod(uniform(rng, 6, 10));
		const Quat        q1  = k % 2 ? randomRotation(rng) : Quat::Identity();
		const Quat        q2  = q1 * quarterTurnZ;
		const Vec3        u   = randomUnit(rng);
		const Pose        p1  = pose(Vec3::Zero(), q1);
		const Pose        p2  = pose((reach(rod, q1, u) + reach(rod, q2, u) - uniform(rng, -0.004, 0.06)) * u, q2);
		if (centreInside(rod, p1, rod, p2)) continue;
		++total;
		const ContactPoint c = solveNew(rod, p1, rod, p2);
		if (c.converged) continue;
		++failed;
		if (sampledMinPotential(rod, p1, rod, p2, 100) < 0) {
			EXPECT_TRUE(separatingAxisContact(rod, p1, rod, p2).overlapping) << k;
		}
	}
	RecordProperty("crossedRodsNotConverged", failed);
	EXPECT_GT(total, 19000);
	EXPECT_LE(failed, total / 10000);
}

TEST(Fallback, NeverReportsAGapBetweenOverlappingBodies)
{
	for (const CrossedRods& k : crossedRods) {
		const ShapeParams rod = blockyRod(k.s);
		const Pose        p1 = pose(Vec3::Zero(), k.q1), p2 = pose(k.c2, k.q2);
		ASSERT_LT(sampledMinPotential(rod, p1, rod, p2, 100), 0) << "the case overlaps";
		for (const Vec3& hint : { Vec3(Vec3::Zero()), Vec3(Vec3::UnitZ()) }) {
			const ContactPoint c = separatingAxisContact(rod, p1, rod, p2, hint);
			ASSERT_TRUE(allFinite(c));
			EXPECT_TRUE(c.overlapping) << "s=" << k.s << " depth " << c.depth;
			EXPECT_GT(c.depth, 0) << "s=" << k.s;
			// in the overlap (within both bodies enlarged by 5 %), not on the centre line far from it
			EXPECT_LT(gauge(rod, toLocal(p1, c.contactPoint)), 1.05) << "s=" << k.s;
			EXPECT_LT(gauge(rod, toLocal(p2, c.contactPoint)), 1.05) << "s=" << k.s;
		}
	}
}

TEST(Fallback, SeparatingAxisOverlapAgreesWithTheRealOverlap)
{
	// Spheres: the centre line is the separating axis, the overlap exact.
	std::mt19937 rng(13);
	for (const double gap : { -0.1, -1e-3, 0.05 }) {
		const Vec3         u = randomUnit(rng), c1(0.3, -0.1, 0.2), c2 = c1 + (0.5 + 0.3 + gap) * u;
		const ContactPoint c = separatingAxisContact(sphere(0.5), pose(c1, randomRotation(rng)), sphere(0.3), pose(c2, randomRotation(rng)));
		EXPECT_NEAR(c.depth, -gap, 1e-12);
		EXPECT_LT((c.normal - u).norm(), 1e-12);
		EXPECT_EQ(c.overlapping, gap < 0);
	}
	// General shapes near contact: never a gap when a sampled point of one body is inside the other, a gap only when
	// really apart (a separating axis proves it); finite and bounded by the extents.
	int overlapping = 0, apart = 0;
	for (int k = 0; k < 200; ++k) {
		const ShapeParams  s1 = k % 3 ? randomShape(rng) : shape(1, 0.2, 0.2, uniform(rng, 2, 10), uniform(rng, 2, 10));
		const ShapeParams  s2 = k % 3 ? randomShape(rng) : shape(0.2, 1, 0.2, uniform(rng, 2, 10), uniform(rng, 2, 10));
		const Pose         p1 = pose(Vec3(0.1, 0.2, -0.3), randomRotation(rng));
		const Pose         p2 = partnerAlong(rng, s1, p1, s2, uniform(rng, -0.1, 0.5) * s1.halfLengths.minCoeff());
		const ContactPoint c  = separatingAxisContact(s1, p1, s2, p2, k % 2 ? randomUnit(rng) : Vec3(Vec3::Zero()));
		ASSERT_TRUE(allFinite(c));
		EXPECT_NEAR(c.normal.norm(), 1, 1e-12);
		EXPECT_LE(c.depth, 2 * (s1.halfLengths.maxCoeff() + s2.halfLengths.maxCoeff()));
		EXPECT_NEAR((c.point1 - c.point2).dot(c.normal), c.depth, 1e-12);
		const double sampled = std::min(sampledMinPotential(s1, p1, s2, p2, 30), sampledMinPotential(s2, p2, s1, p1, 30));
		if (sampled < 0) {
			EXPECT_TRUE(c.overlapping) << k;
			++overlapping;
		}
		if (!c.overlapping) {
			EXPECT_GT(sampled, 0) << k;
			++apart;
		}
	}
	EXPECT_GT(overlapping, 50);
	EXPECT_GT(apart, 10);
}

// ------------------------------------------------------------------ mayOverlap

TEST(MayOverlap, RejectsFarPairsIncludingBySeparatingAxis)
{
	std::mt19937      rng(8);
	const ShapeParams a = shape(0.5, 0.3, 0.2, 4, 4), b = shape(0.4, 0.1, 0.3, 2, 8);
	for (int k = 0; k < 100; ++k) {
		const Pose p1  = pose(Vec3::Zero(), randomRotation(rng));
		const Pose far = pose((a.halfLengths.norm() + b.halfLengths.norm() + 1e-3) * randomUnit(rng), randomRotation(rng));
		EXPECT_FALSE(mayOverlap(a, p1, b, far));
	}
	// parallel rods side by side: bounding spheres intersect, a face axis separates them; the margin bridges the gap
	const ShapeParams rod = shape(2, 0.1, 0.1, 2, 2);
	EXPECT_FALSE(mayOverlap(rod, pose(Vec3::Zero()), rod, pose(Vec3(0.5, 0.25, 0))));
	EXPECT_TRUE(mayOverlap(rod, pose(Vec3::Zero()), rod, pose(Vec3(0.5, 0.25, 0)), 0.03));
	// crossed rods (radius 0.1) one above the other: apart at 0.25 (the boxes of the tilted rods overlap there, the
	// exact extents along the centre line do not), touching at 0.19
	const Quat quarter(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
	const Quat tilt(Eigen::AngleAxisd(M_PI / 4, Vec3::UnitX()));
	EXPECT_FALSE(mayOverlap(rod, pose(Vec3::Zero(), tilt), rod, pose(Vec3(0, 0, 0.3), quarter * tilt)));
	EXPECT_FALSE(mayOverlap(rod, pose(Vec3::Zero(), tilt), rod, pose(Vec3(0, 0, 0.25), quarter * tilt)));
	EXPECT_TRUE(mayOverlap(rod, pose(Vec3::Zero(), tilt), rod, pose(Vec3(0, 0, 0.19), quarter * tilt)));
	// a hint axis that separates: the previous step's normal of two side-by-side rods
	EXPECT_FALSE(mayOverlap(rod, pose(Vec3::Zero()), rod, pose(Vec3(1.0, 0.21, 0)), 0, Vec3::UnitY()));
	EXPECT_TRUE(mayOverlap(rod, pose(Vec3::Zero()), rod, pose(Vec3(1.0, 0.19, 0)), 0, Vec3::UnitY()));
}

TEST(OverlapDepth, AgreesWithACommonPointSearch)
{
	// Random pairs near contact. A grid of 32^3 points over body 1's box finds a point inside both bodies only if they
	// overlap, so every such pair must get a depth > 0; a depth well above the grid's diagonal spacing (the lens of the
	// overlap is then thicker than it) must come with such a point; apart pairs get exactly 0.
	std::mt19937 rng(31);
	int          found = 0, apart = 0, deep = 0;
	const int    n = 32;
	for (int k = 0; k < 300; ++k) {
		const ShapeParams s1 = randomShape(rng), s2 = randomShape(rng);
		const Pose        p1     = pose(Vec3::Zero(), randomRotation(rng));
		const Pose        p2     = partnerAlong(rng, s1, p1, s2, uniform(rng, -0.1, 0.3));
		const double      depth  = overlapDepth(s1, p1, s2, p2);
		bool              common = false;
		for (int i = 0; i < n && !common; ++i)
			for (int j = 0; j < n && !common; ++j)
				for (int l = 0; l < n && !common; ++l) {
					const Vec3 local
					        = s1.halfLengths.cwiseProduct(Vec3(2 * (i + 0.5) / n - 1, 2 * (j + 0.5) / n - 1, 2 * (l + 0.5) / n - 1));
					common = insideOutside(s1, local) < 0 && insideOutside(s2, toLocal(p2, p1.position + p1.orientation * local)) < 0;
				}
		const double spacing = 2 * s1.halfLengths.maxCoeff() / n * std::sqrt(3.0);
		if (common) EXPECT_GT(depth, 0) << k;
		if (depth > 1.5 * spacing) {
			EXPECT_TRUE(common) << k << " depth " << depth;
			++deep;
		}
		EXPECT_GE(depth, 0) << k;
		found += common;
		apart += depth == 0;
	}
	EXPECT_GT(found, 50);
	EXPECT_GT(apart, 50);
	EXPECT_GT(deep, 30);
	EXPECT_NEAR(overlapDepth(sphere(1), pose(Vec3::Zero()), sphere(0.5), pose(Vec3(1.4, 0, 0))), 0.1, 1e-12);
}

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

// ------------------------------------------------------------------ curvature and Hertz radius

TEST(Hertz, SpheresEllipsoidAndFlatClosedForms)
{
	const double         r1 = 0.5, r2 = 0.2, depth = 1e-4;
	const Vec3           n     = Vec3(1, 2, -2).normalized();
	const Pose           p1    = pose(Vec3(0.1, 0.2, 0.3), Quat(Eigen::AngleAxisd(1.0, Vec3::UnitY())));
	const Pose           p2    = pose(p1.position + (r1 + r2) * n);
	const Vec3           touch = p1.position + r1 * n;
	const ShapeParams    s1 = sphere(r1), s2 = sphere(r2);
	const ContactSurface b1 = surfaceAt(s1, p1, touch), b2 = surfaceAt(s2, p2, touch);
	const HertzRadii     pair = contactHertzRadii(b1, b2, n, depth, 1e-6);
	EXPECT_NEAR(pair.forceRadius, r1 * r2 / (r1 + r2), 1e-12);
	EXPECT_NEAR(pair.contactRadius, r1 * r2 / (r1 + r2), 1e-12);
	EXPECT_NEAR(contactHertzRadii(b1, ContactSurface {}, n, depth, 1e-6).forceRadius, r1, 1e-12);
	EXPECT_NEAR(contactHertzRadii(ContactSurface {}, b1, n, depth, 1e-6).forceRadius, r1, 1e-12);
	EXPECT_EQ(contactHertzRadii(b1, b2, n, depth, 0.3).forceRadius, 0.3);
	// a sphere flagged as such (constant curvature) gives the same radii as its shape's curvature tensor
	const HertzRadii flagged = contactHertzRadii(surfaceAt(s1, p1, touch, true), surfaceAt(s2, p2, touch, true), n, depth, 1e-6);
	EXPECT_NEAR(flagged.forceRadius, pair.forceRadius, 1e-12);
	EXPECT_NEAR(flagged.contactRadius, pair.contactRadius, 1e-12);
	// rotated ellipsoid at the end of its a axis on a flat: principal curvatures a/b^2, a/c^2, Hertz's elliptical solution
	const double      a = 0.6, b = 0.3, c = 0.2;
	const ShapeParams e        = shape(a, b, c, 2, 2);
	const Pose        pe       = pose(Vec3(1, 1, 1), Quat(Eigen::AngleAxisd(0.7, Vec3(1, 1, 0).normalized())));
	const Vec3        axis     = pe.orientation * Vec3::UnitX();
	const Vec3        tip      = pe.position + a * axis * (1 + 1e-9); // slightly off the surface: projected back
	const HertzRadii  expected = ellipticalHertz(a / (b * b), a / (c * c), depth, 1e300, 1e300);
	const HertzRadii  got      = contactHertzRadii(ContactSurface {}, surfaceAt(e, pe, tip), axis, depth, 1e-6);
	EXPECT_NEAR(got.forceRadius / expected.forceRadius, 1, 1e-7);
	EXPECT_NEAR(got.contactRadius / expected.contactRadius, 1, 1e-7);
}

TEST(Hertz, FlatFacesAreBoundedByTheBodysWidth)
{
	// a blocky particle lying on its large face: zero curvature at the face centre, the contact as wide as the face
	const ShapeParams    block = shape(0.3, 0.2, 0.1, 8, 8);
	const Quat           turn(Eigen::AngleAxisd(0.4, Vec3::UnitZ()));
	const Vec3           down = -Vec3::UnitZ();
	const ContactSurface face = surfaceAt(block, pose(Vec3::Zero(), turn), Vec3(0, 0, -0.1));
	EXPECT_LT(curvatureAlong(block, face.localPoint, Mat32::Identity()).norm(), 1e-9);
	for (double depth : { 1e-5, 1e-4 }) {
		const HertzRadii r = contactHertzRadii(ContactSurface {}, face, down, depth, 1e-6);
		// curvatures depth/0.3^2 and depth/0.2^2 along the face's axes, whatever the turn about the normal
		const HertzRadii expected = ellipticalHertz(depth / 0.09, depth / 0.04, depth, 1e300, 1e300);
		EXPECT_NEAR(r.forceRadius / expected.forceRadius, 1, 1e-9) << depth;
		EXPECT_NEAR(r.contactRadius / expected.contactRadius, 1, 1e-9) << depth;
	}
	// the narrower of two bodies bounds the contact
	const ShapeParams    narrow   = shape(0.05, 0.05, 0.1, 8, 8);
	const ContactSurface other    = surfaceAt(narrow, pose(Vec3(0, 0, -0.2), turn), Vec3(0, 0, -0.1));
	const HertzRadii     both     = contactHertzRadii(other, face, down, 1e-4, 1e-6);
	const HertzRadii     expected = ellipticalHertz(1e-4 / 0.0025, 1e-4 / 0.0025, 1e-4, 1e300, 1e300);
	EXPECT_NEAR(both.forceRadius / expected.forceRadius, 1, 1e-9);
}

TEST(Hertz, EllipsoidPairsOfAspectOneToFiveMatchTheEllipticalSolution)
{
	// two identical prolate ellipsoids (a, b, b) touching side by side at their equators, parallel or crossed at
	// 90 degrees: the radii from the surfaces' curvature tensors equal Hertz's elliptical solution for the analytic
	// principal relative curvatures (parallel: 2 b/a^2 and 2/b; crossed: b/a^2 + 1/b in both directions)
	const double b = 0.01, depth = 1e-5;
	for (double aspect : { 1.0, 2.0, 3.0, 5.0 }) {
		const double      a     = aspect * b;
		const ShapeParams e     = shape(a, b, b, 2, 2);
		const Vec3        n     = Vec3::UnitZ();
		const Pose        lower = pose(Vec3(0, 0, -b)), parallel = pose(Vec3(0, 0, b));
		const Pose        crossed = pose(Vec3(0, 0, b), Quat(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ())));
		for (const bool cross : { false, true }) {
			const Pose&      upper    = cross ? crossed : parallel;
			const HertzRadii got      = contactHertzRadii(surfaceAt(e, lower, Vec3::Zero()), surfaceAt(e, upper, Vec3::Zero()), n, depth, 1e-9);
			const HertzRadii expected = cross ? ellipticalHertz(b / (a * a) + 1 / b, b / (a * a) + 1 / b, depth, 1e300, 1e300)
			                                  : ellipticalHertz(2 * b / (a * a), 2 / b, depth, 1e300, 1e300);
			EXPECT_NEAR(got.forceRadius / expected.forceRadius, 1, 1e-9) << aspect << (cross ? " crossed" : " parallel");
			EXPECT_NEAR(got.contactRadius / expected.contactRadius, 1, 1e-9) << aspect << (cross ? " crossed" : " parallel");
		}
	}
}

// Ig2_Superellipsoid_Newton.hertzRadiiTolerance keeps a contact's radii while its points move by up to tol * c (c the
// smallest half-length) on each surface: over the whole surface of prolate and oblate ellipsoids of aspect up to 5, and
// of s = 4 bodies, such a move changes the normal force (sqrt of the force radius) against a flat by at most
// ratePerTolerance * tol, the figure the attribute's docstring states. The flat-face bound is a separate matter: radii
// that depend on the overlap are flagged and never kept.
TEST(Hertz, RadiiChangeLittleWithinTheReuseTolerance)
{
	const double tol = 1e-4, depth = 1e-6, ratePerTolerance = 5;
	double       worst = 0;
	for (const ShapeParams& body : { shape(2, 1, 1, 2, 2), shape(5, 1, 1, 2, 2), shape(1, 5, 5, 2, 2), shape(3, 2, 1, 2, 2), shape(2, 1, 1, 4, 4) }) {
		const double c = body.halfLengths.minCoeff();
		for (int i = 1; i < 40; ++i)
			for (int j = 0; j < 40; ++j) {
				const Vec3 x = surfacePoint(body, M_PI * (i / 40.0 - 0.5), 2 * M_PI * j / 40.0);
				const Vec3 n = outwardNormal(body, x);
				const Vec3 t = n.unitOrthogonal(), u = n.cross(t);
				auto       radius = [&](const Vec3& at) {
                                        const ContactSurface s = surfaceAt(body, pose(Vec3::Zero()), at);
                                        return contactHertzRadii(ContactSurface {}, s, outwardNormal(body, s.localPoint), depth, 0);
				};
				const HertzRadii here = radius(x);
				if (here.dependsOnDepth) continue;
				for (const Vec3& along : { t, u, (t + u).normalized() }) {
					const double moved = std::sqrt(radius(x + tol * c * along).forceRadius / here.forceRadius);
					worst              = std::max(worst, std::abs(moved - 1));
				}
			}
	}
	EXPECT_LT(worst, ratePerTolerance * tol);
	EXPECT_GT(worst, 0.1 * tol); // the bound is not loose by orders of magnitude
	std::printf("largest relative change of the normal force over a move of %g c: %.3g (%.2f x tol)\n", tol, worst, worst / tol);
}
