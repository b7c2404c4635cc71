// Brute-force reference for the deepest points of two overlapping super-ellipsoids, and a fuzz of cold solves of deep
// overlaps against it (tests/unit/test_deep.cpp runs a part, tests/unit/fuzz_deep.cpp the whole).
// The reference is independent of the solver (no Newton, no support points; only the pair placement uses those): the
// gauge of body B sampled on a dense lattice of body A's surface, refined by Nelder-Mead from the few best separated
// samples. Every point it returns lies on A's surface,
// so its gauge in B bounds the true minimum from above: a solver result worse than it is wrong, never the reverse.
#pragma once
#include "PairContact.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

namespace deepref {

using namespace sqmath;

// Gauge in body B of the point of A's surface on the ray along d from A's octant origin (A's local frame; the centre
// for an ordinary super-ellipsoid), where the gauge is homogeneous.
struct GaugeOnSurface {
	const ShapeParams &a, &b;
	Pose               pa, pb;
	Vec3               surface(const Vec3& d) const { return a.octantOrigin + d / gauge(a, a.octantOrigin + d); }
	double             operator()(const Vec3& d) const
	{
		const Vec3 global = pa.position + pa.orientation * surface(d);
		return gauge(b, pb.orientation.conjugate() * (global - pb.position));
	}
};

struct SurfaceMinimum {
	double gauge { std::numeric_limits<double>::infinity() }; // of the point in the other body
	Vec3   local { Vec3::Zero() };                            // the point, local frame of its own body
};

// Nelder-Mead over the plane tangent to the sphere at the ray d0 (rays d0 + x t1 + y t2, put on the surface), from a
// simplex of edge h, restarted from its best vertex until a restart gains nothing: a stalled simplex ends up tiny.
inline SurfaceMinimum refine(const GaugeOnSurface& f, const Vec3& d0, double h)
{
	const Vec3 n = d0.normalized(), t1 = n.unitOrthogonal(), t2 = n.cross(t1);
	const auto at = [&](const Vec2& x) { return f(d0 + x[0] * t1 + x[1] * t2); };
	Vec2       best(0, 0);
	double     bestValue = at(best);
	for (int restart = 0; restart < 10; ++restart) {
		std::array<std::pair<double, Vec2>, 3> s { { { bestValue, best }, { 0, best + Vec2(h, 0) }, { 0, best + Vec2(0, h) } } };
		s[1].first = at(s[1].second);
		s[2].first = at(s[2].second);
		for (int it = 0; it < 500; ++it) {
			std::sort(s.begin(), s.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
			if ((s[2].second - s[0].second).norm() < 1e-12 * d0.norm()) break;
			const Vec2   centroid  = 0.5 * (s[0].second + s[1].second);
			const Vec2   reflected = 2 * centroid - s[2].second;
			const double fr        = at(reflected);
			if (fr < s[0].first) {
				const Vec2   expanded = 3 * centroid - 2 * s[2].second;
				const double fe       = at(expanded);
				s[2]                  = fe < fr ? std::make_pair(fe, expanded) : std::make_pair(fr, reflected);
			} else if (fr < s[1].first) {
				s[2] = { fr, reflected };
			} else {
				const Vec2   contracted = 0.5 * (centroid + (fr < s[2].first ? reflected : s[2].second));
				const double fc         = at(contracted);
				if (fc < std::min(fr, s[2].first)) s[2] = { fc, contracted };
				else
					for (int k = 1; k < 3; ++k) {
						s[k].second = 0.5 * (s[0].second + s[k].second);
						s[k].first  = at(s[k].second);
					}
			}
		}
		const auto lowest = std::min_element(s.begin(), s.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
		if (!(lowest->first < bestValue)) break;
		bestValue = lowest->first;
		best      = lowest->second;
		h *= 0.1;
	}
	return { bestValue, f.surface(d0 + best[0] * t1 + best[1] * t2) };
}

// Minimum over A's surface of B's gauge: the rays through a lattice of spacing ~ smallest half-length / perSmallest on
// the faces of A's bounding box (each side's half-lengths about the octant origin), then Nelder-Mead from the `starts` lowest samples at least 3 spacings apart (G on a
// surface may have several local minima: corners, faces, the far side).
inline SurfaceMinimum surfaceMinimum(const ShapeParams& a, const Pose& pa, const ShapeParams& b, const Pose& pb, int perSmallest = 8, int starts = 4)
{
	const GaugeOnSurface                 f { a, b, pa, pb };
	const double                         spacing = smallestHalfLength(a) / perSmallest;
	const Vec3                           up = a.halfLengths, down = negativeSideHalfLengths(a), width = up + down;
	const auto                           scaled = [&](int axis, double t) { return t * (t < 0 ? down : up)[axis]; }; // t in [-1, 1]
	std::vector<std::pair<double, Vec3>> samples;
	for (int axis = 0; axis < 3; ++axis) {
		const int i = (axis + 1) % 3, j = (axis + 2) % 3;
		const int ni = int(std::ceil(width[i] / spacing)), nj = int(std::ceil(width[j] / spacing));
		for (const double side : { -1.0, 1.0 })
			for (int ki = 0; ki <= ni; ++ki)
				for (int kj = 0; kj <= nj; ++kj) {
					Vec3 d;
					d[axis] = scaled(axis, side);
					d[i]    = scaled(i, -1 + 2.0 * ki / ni);
					d[j]    = scaled(j, -1 + 2.0 * kj / nj);
					samples.emplace_back(f(d), d);
				}
	}
	std::sort(samples.begin(), samples.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
	std::vector<Vec3> chosen;
	SurfaceMinimum    best;
	for (const auto& [value, d] : samples) {
		if (int(chosen.size()) == starts) break;
		const Vec3 x = f.surface(d);
		if (std::any_of(chosen.begin(), chosen.end(), [&](const Vec3& y) { return (x - y).norm() < 3 * spacing; })) continue;
		chosen.push_back(x);
		const SurfaceMinimum m = refine(f, d, spacing);
		if (m.gauge < best.gauge) best = m;
	}
	return best;
}

// Random blocky pairs: shapes with indices in [2, 10] and half-lengths in [0.2, 1] (aspect up to 5), random
// orientations; body 1 at the origin, body 2 placed by one of the functions below.
struct RandomPair {
	ShapeParams s1, s2;
	Pose        p1, p2;
	double      overlapFraction { 0 }; // of randomDeepPair; 0 for randomPairCentreNearSurface
};

inline Vec3 randomUnit(std::mt19937& rng)
{
	std::normal_distribution<double> normal;
	return Vec3(normal(rng), normal(rng), normal(rng)).normalized();
}

inline RandomPair randomShapes(std::mt19937& rng)
{
	std::uniform_real_distribution<double> half(0.2, 1), index(minShapeIndex, maxShapeIndex);
	std::normal_distribution<double>       normal;
	const auto                             shape = [&] {
                ShapeParams s;
                s.halfLengths = Vec3(half(rng), half(rng), half(rng));
                s.s1          = index(rng);
                s.s2          = index(rng);
                return s;
	};
	const auto rotation = [&] { return Quat(normal(rng), normal(rng), normal(rng), normal(rng)).normalized(); };
	RandomPair k;
	k.s1             = shape();
	k.s2             = shape();
	k.p1.orientation = rotation();
	k.p2.orientation = rotation();
	return k;
}

// Extents along a random direction u overlapping by overlapFraction (drawn from [minFraction, maxFraction]) of the
// smallest half-length of both. `centred`: body 2's centre on the line through body 1's along u (the bodies then need
// not touch: the extents overlap, the support points may miss each other); otherwise shifted sideways so that the
// support points along u meet before the overlap is applied: they then overlap by at least that much along u, and the
// centre line runs off the deepest points. Below one smallest half-length no centre is inside the other body.
inline RandomPair randomDeepPair(std::mt19937& rng, bool centred, double minFraction = 0.1, double maxFraction = 0.5)
{
	RandomPair k          = randomShapes(rng);
	const Vec3 u          = randomUnit(rng);
	k.overlapFraction     = std::uniform_real_distribution<double>(minFraction, maxFraction)(rng);
	const double overlap  = k.overlapFraction * std::min(k.s1.halfLengths.minCoeff(), k.s2.halfLengths.minCoeff());
	const Vec3   support1 = k.p1.orientation * supportPoint(k.s1, k.p1.orientation.conjugate() * u);
	const Vec3   support2 = k.p2.orientation * supportPoint(k.s2, k.p2.orientation.conjugate() * -u);
	const Vec3   offset   = support1 - support2 - overlap * u;
	k.p2.position         = k.p1.position + (centred ? Vec3(offset.dot(u) * u) : offset);
	return k;
}

// The deepest overlaps short of a centre inside the other body: one body's centre (body 2's when `second`, else
// body 1's) just outside the other's surface, on a random ray scaled by 1 + [0, maxGap]. About half the pairs then
// have the other centre inside, which the solver flags.
inline RandomPair randomPairCentreNearSurface(std::mt19937& rng, bool second, double maxGap = 0.1)
{
	RandomPair   k     = randomShapes(rng);
	const Vec3   d     = randomUnit(rng);
	const double scale = 1 + std::uniform_real_distribution<double>(0, maxGap)(rng);
	const Vec3   ray   = second ? Vec3(k.p1.orientation * (d / gauge(k.s1, d))) : Vec3(-(k.p2.orientation * (d / gauge(k.s2, d))));
	k.p2.position      = k.p1.position + scale * ray;
	return k;
}

// A solver result against the reference: the gauges of its deepest points in the other body minus the reference
// minima (positive: the solver's point is shallower).
struct Comparison {
	ContactPoint   contact;
	SurfaceMinimum reference1, reference2; // of body 1 in body 2, of body 2 in body 1
	double         excess1, excess2;
	double         excess() const { return std::max(excess1, excess2); }
};

inline Comparison compare(const RandomPair& k, const ContactPoint& contact)
{
	Comparison c;
	c.contact    = contact;
	c.reference1 = surfaceMinimum(k.s1, k.p1, k.s2, k.p2);
	c.reference2 = surfaceMinimum(k.s2, k.p2, k.s1, k.p1);
	c.excess1    = gauge(k.s2, k.p2.orientation.conjugate() * (c.contact.point1 - k.p2.position)) - c.reference1.gauge;
	c.excess2    = gauge(k.s1, k.p1.orientation.conjugate() * (c.contact.point2 - k.p1.position)) - c.reference2.gauge;
	return c;
}

inline ContactPoint coldSolve(const RandomPair& k)
{
	PairWarmStart cold;
	return superellipsoidPair(k.s1, k.p1, k.s2, k.p2, cold);
}

} // namespace deepref
