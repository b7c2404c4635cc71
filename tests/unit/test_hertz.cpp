// Unit tests of ellipticalHertz against an independent evaluation of Johnson's equations: complete elliptic integrals by
// Gauss-Legendre quadrature (not the library's arithmetic-geometric mean), the eccentricity by bisection (not its
// table), the radii from a, b and F as Johnson writes them (not its reduced formulas); plus closed limits and the
// flat-face bound.
#include "HertzContact.hpp"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

using namespace sqmath;

namespace {

const double pi  = std::acos(-1.0);
const double inf = std::numeric_limits<double>::infinity();
const double nan = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------- independent reference

// Gauss-Legendre nodes and weights on [-1, 1] by Newton's method on the Legendre polynomial.
struct GaussLegendre {
	static constexpr int n = 12;
	double               node[n], weight[n];
	GaussLegendre()
	{
		for (int i = 0; i < n; ++i) {
			double x = std::cos(pi * (i + 0.75) / (n + 0.5)), derivative = 0;
			for (int iteration = 0; iteration < 100; ++iteration) {
				double p0 = 1, p1 = x; // P_0, P_1, recurrence up to P_n
				for (int k = 2; k <= n; ++k) {
					const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
					p0              = p1;
					p1              = p2;
				}
				derivative      = n * (x * p1 - p0) / (x * x - 1);
				const double dx = p1 / derivative;
				x -= dx;
				if (std::abs(dx) < 1e-16) break;
			}
			node[i]   = x;
			weight[i] = 2 / ((1 - x * x) * derivative * derivative);
		}
	}
};

// Integral over phi in [0, pi/2] of g(phi), on panels [pi/2^(j+1), pi/2^j] halving towards phi = 0 where the
// integrands below peak (width ~ b/a): every panel is resolved whatever the width.
template <class G> double integrate(const G& g)
{
	static const GaussLegendre rule;
	double                     total = 0, hi = pi / 2;
	for (int panel = 0; panel <= 80; ++panel) {
		const double lo = panel == 80 ? 0 : hi / 2, half = (hi - lo) / 2, mid = (hi + lo) / 2;
		for (int i = 0; i < GaussLegendre::n; ++i)
			total += half * rule.weight[i] * g(mid + half * rule.node[i]);
		hi = lo;
	}
	return total;
}

// Complete elliptic integrals for the axis ratio q = b/a (e^2 = 1 - q^2), with theta = pi/2 - phi:
// K = int dtheta / sqrt(1 - e^2 sin^2 theta) = int dphi / sqrt(sin^2 phi + q^2 cos^2 phi), E likewise.
struct Elliptic {
	double K, E;
};
Elliptic quadratureKE(double q)
{
	const auto delta = [q](double phi) { return std::sqrt(std::pow(std::sin(phi), 2) + q * q * std::pow(std::cos(phi), 2)); };
	return { integrate([&](double phi) { return 1 / delta(phi); }), integrate(delta) };
}

// Johnson's B/A = ((a^2/b^2) E - K) / (K - E), increasing as q = b/a decreases.
double referenceRatio(double q)
{
	const Elliptic i = quadratureKE(q);
	return (i.E / (q * q) - i.K) / (i.K - i.E);
}

struct Reference {
	double forceRadius, contactRadius, axisRatio;
};

// For k1 = 1 (A = 1/2), depth 1 and E* = 1: e by bisection on B/A, then a^2 = depth (K - E)/(K e^2 A), b = q a,
// F = 2 pi/3 E* depth a / K, and the radii from F = 4/3 E* sqrt(R) depth^1.5 and a b = R depth.
Reference reference(double ratio)
{
	double lo = std::log(1e-9), hi = 0; // ln q
	for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
		const double mid                                  = 0.5 * (lo + hi);
		(referenceRatio(std::exp(mid)) > ratio ? lo : hi) = mid;
	}
	const double   q = std::exp(0.5 * (lo + hi)), e2 = 1 - q * q, A = 0.5;
	const Elliptic i = quadratureKE(q);
	const double   a = std::sqrt((i.K - i.E) / (i.K * e2 * A)), F = 2 * pi / 3 * a / i.K;
	return { std::pow(3 * F / 4, 2), a * q * a, q };
}

double relativeError(double value, double exact) { return std::abs(value / exact - 1); }

// Force with the elliptical solution over the force with the geometric-mean radius R* = 1/sqrt(k1 k2), same depth.
double forceRatioToGeometricMean(double k1, double k2) { return std::sqrt(ellipticalHertz(k1, k2, 1e-6, inf, inf).forceRadius * std::sqrt(k1 * k2)); }

// ---------------------------------------------------------------- tests

TEST(EllipticalHertz, SphereLimitIsExact)
{
	for (double k : { 1e-3, 0.37, 1.0, 7.0, 2e6 }) {
		const HertzRadii r = ellipticalHertz(k, k, 1e-3 / k, inf, inf);
		EXPECT_NEAR(r.forceRadius * k, 1, 1e-12) << k;
		EXPECT_NEAR(r.contactRadius * k, 1, 1e-12) << k;
		EXPECT_NEAR(r.axisRatio, 1, 1e-12) << k;
	}
	// Two spheres R1 = 2 mm, R2 = 5 mm: R* = R1 R2/(R1 + R2).
	const double k = 1 / 2e-3 + 1 / 5e-3;
	EXPECT_NEAR(ellipticalHertz(k, k, 1e-6, inf, inf).forceRadius / (2e-3 * 5e-3 / 7e-3), 1, 1e-12);
}

TEST(EllipticalHertz, ReferenceQuadratureIsAccurate)
{
	// The reference itself: K = E = pi/2 for the circle, and at e^2 = 1/2 (q = 1/sqrt 2) K = Gamma(1/4)^2/(4 sqrt pi)
	// with E from Legendre's relation 2 E K - K^2 = pi/2.
	const Elliptic circle = quadratureKE(1);
	EXPECT_NEAR(circle.K, pi / 2, 1e-14);
	EXPECT_NEAR(circle.E, pi / 2, 1e-14);
	const Elliptic i = quadratureKE(std::sqrt(0.5));
	const double   K = std::pow(std::tgamma(0.25), 2) / (4 * std::sqrt(pi));
	EXPECT_NEAR(i.K, K, 1e-14);
	EXPECT_NEAR(i.E, (pi / 2 + K * K) / (2 * K), 1e-14);
}

TEST(EllipticalHertz, MatchesIndependentQuadrature)
{
	double worst = 0;
	for (double ratio : { 1.01, 1.5, 2.0, 4.0, 10.0, 25.0, 100.0, 1e4, 1e8, 1e12 }) {
		const Reference ref = reference(ratio);
		for (double k1 : { 1.0, 3.5e3 }) { // and scaled: radii ~ 1/k
			const HertzRadii r        = ellipticalHertz(k1, ratio * k1, 1e-9, inf, inf);
			const double     errors[] = { relativeError(r.forceRadius * k1, ref.forceRadius),
				                      relativeError(r.contactRadius * k1, ref.contactRadius),
				                      relativeError(r.axisRatio, ref.axisRatio) };
			for (double error : errors) {
				EXPECT_LT(error, 1e-6) << "B/A = " << ratio << ", k1 = " << k1;
				worst = std::max(worst, error);
			}
		}
		// The order of k1, k2 does not matter.
		const HertzRadii swapped = ellipticalHertz(ratio, 1, 1e-9, inf, inf);
		EXPECT_LT(relativeError(swapped.forceRadius, ref.forceRadius), 1e-6);
	}
	std::printf("worst relative error at the listed B/A: %.1e\n", worst);
}

TEST(EllipticalHertz, DenseScanIsAccurateToInterpolationError)
{
	// Many B/A between the table's nodes, from 1 to the cap, much tighter than the 1e-6 asked for.
	double worst = 0;
	for (int i = 1; i <= 120; ++i) {
		const double     ratio = std::pow(1e12, (i - 0.37) / 120);
		const Reference  ref   = reference(ratio);
		const HertzRadii r     = ellipticalHertz(1, ratio, 1e-9, inf, inf);
		worst                  = std::max({ worst,
		                                    relativeError(r.forceRadius, ref.forceRadius),
		                                    relativeError(r.contactRadius, ref.contactRadius),
		                                    relativeError(r.axisRatio, ref.axisRatio) });
	}
	EXPECT_LT(worst, 1e-10);
	std::printf("worst relative error over 120 B/A in [1, 1e12]: %.1e\n", worst);
}

TEST(EllipticalHertz, ThinEllipseLimit)
{
	// Closed asymptotics for b/a = q -> 0 (errors O(q^2 ln q)): K = ln(4/q), E = 1, hence B/A = 1/(q^2 (ln(4/q) - 1)),
	// D = K - 1, forceRadius k1 = pi^2 (K - 1)/(2 K^3), contactRadius k1 = 2 (K - 1) q / K.
	const HertzRadii r = ellipticalHertz(1, 1e10, 1e-9, inf, inf);
	const double     q = r.axisRatio, K = std::log(4 / q);
	EXPECT_LT(relativeError(1 / (q * q * (K - 1)), 1e10), 1e-8);
	EXPECT_LT(relativeError(r.forceRadius, pi * pi * (K - 1) / (2 * K * K * K)), 1e-8);
	EXPECT_LT(relativeError(r.contactRadius, 2 * (K - 1) * q / K), 1e-8);
}

TEST(EllipticalHertz, ElongatedBodiesAgainstGeometricMean)
{
	// Prolate spheroid, semi-axes a = aspect b, b, b, lying on its side on a flat: principal curvatures at the equator
	// 1/b (around) and b/a^2 (along), B/A = aspect^2. Two identical ones side by side, axes parallel: both sums double,
	// same B/A. Crossed at 90 degrees: each direction gets 1/b + b/a^2, a circle, where R* is exact.
	const double b = 1e-3;
	for (double aspect : { 2.0, 5.0 }) {
		const double a = aspect * b, along = b / (a * a), around = 1 / b;
		const double onFlat = forceRatioToGeometricMean(along, around);
		EXPECT_NEAR(forceRatioToGeometricMean(2 * along, 2 * around), onFlat, 1e-12);
		EXPECT_NEAR(forceRatioToGeometricMean(along + around, around + along), 1, 1e-12);
		// Against the independent reference at the same B/A (its F ratio is sqrt(forceRadius sqrt(B/A)) for k1 = 1).
		EXPECT_NEAR(onFlat, std::sqrt(reference(aspect * aspect).forceRadius * aspect), 1e-8);
		std::printf("aspect %g: F / F(R*) = %.5f, contact b/a = %.4f\n", aspect, onFlat, ellipticalHertz(along, around, 1e-6, inf, inf).axisRatio);
	}
	// The stated values: +3.98 % force for aspect 2 (B/A = 4), +21.20 % for aspect 5 (B/A = 25).
	EXPECT_NEAR(forceRatioToGeometricMean(1, 4), 1.03980, 1e-5);
	EXPECT_NEAR(forceRatioToGeometricMean(1, 25), 1.21201, 1e-5);
}

TEST(EllipticalHertz, BothFlatGivesForceLinearInDepth)
{
	// Equal widths: k_i = depth/w^2, a circle: forceRadius = contactRadius = w^2/depth, F = 4/3 E* w depth.
	const double w = 2e-3;
	for (double depth : { 1e-9, 1e-6, 1e-4 }) {
		const HertzRadii r = ellipticalHertz(0, 0, depth, w, w);
		EXPECT_NEAR(r.forceRadius * depth / (w * w), 1, 1e-12);
		EXPECT_NEAR(std::sqrt(r.contactRadius * depth), w, 1e-12 * w); // sqrt(a b) stays at the width
	}
	// Unequal widths: F/depth = 4/3 E* sqrt(forceRadius depth) is the same at every depth.
	const double w1 = 3e-3, w2 = 1e-3;
	const double reference = std::sqrt(ellipticalHertz(0, 0, 1e-6, w1, w2).forceRadius * 1e-6);
	for (double depth : { 1e-10, 1e-8, 1e-5, 1e-3 }) {
		EXPECT_NEAR(std::sqrt(ellipticalHertz(0, 0, depth, w1, w2).forceRadius * depth) / reference, 1, 1e-12) << depth;
		EXPECT_NEAR(std::sqrt(ellipticalHertz(0, 0, depth, w2, w1).forceRadius * depth) / reference, 1, 1e-12) << depth;
	}
	// One flat direction, the other curved: finite, and the force still grows with depth.
	const HertzRadii edge = ellipticalHertz(0, 1e3, 1e-6, w1, inf);
	EXPECT_TRUE(std::isfinite(edge.forceRadius) && edge.forceRadius > 0);
}

TEST(EllipticalHertz, BoundLeavesCurvedSurfacesAlone)
{
	// k_i > depth/width_i^2: bit-identical to the unbounded solution.
	const HertzRadii bounded = ellipticalHertz(2, 30, 1e-4, 0.1, 0.05), free = ellipticalHertz(2, 30, 1e-4, inf, inf);
	EXPECT_EQ(bounded.forceRadius, free.forceRadius);
	EXPECT_EQ(bounded.contactRadius, free.contactRadius);
	EXPECT_EQ(bounded.axisRatio, free.axisRatio);
}

TEST(EllipticalHertz, BoundIsContinuousWhereItSwitchesOn)
{
	// k1 = 2, width1 = 0.1: the bound acts from depth = k1 width1^2 = 0.02 on.
	const double     k1 = 2, k2 = 50, w1 = 0.1, onset = k1 * w1 * w1;
	const HertzRadii below = ellipticalHertz(k1, k2, onset * (1 - 1e-10), w1, inf);
	const HertzRadii above = ellipticalHertz(k1, k2, onset * (1 + 1e-10), w1, inf);
	EXPECT_LT(relativeError(above.forceRadius, below.forceRadius), 1e-9);
	EXPECT_LT(relativeError(above.contactRadius, below.contactRadius), 1e-9);
	EXPECT_LT(relativeError(above.axisRatio, below.axisRatio), 1e-9);
	EXPECT_LT(above.forceRadius, below.forceRadius); // now shrinking with depth
	// Force sqrt(forceRadius) depth^1.5 keeps increasing with depth through the onset, also when both bounds act.
	for (double w2 : { inf, 0.01 }) { // the second bound from depth = k2 w2^2 = 0.005 on
		double previous = 0;
		for (int i = 0; i <= 400; ++i) {
			const double depth = onset * std::pow(10.0, -2 + 4.0 * i / 400);
			const double force = std::sqrt(ellipticalHertz(k1, k2, depth, w1, w2).forceRadius) * std::pow(depth, 1.5);
			EXPECT_GT(force, previous) << depth;
			previous = force;
		}
	}
}

TEST(EllipticalHertz, RadiiNeverIncreaseWithCurvature)
{
	// Scan one curvature over 20 decades with the other fixed at 1: through k1 = k2, and with finite widths through the
	// flat-face bound (at depth/w^2 = 1e-2), without them through the B/A cap (at 1e-12).
	const double depth = 1e-6;
	for (double w : { 1e-2, inf })
		for (bool scanFirst : { true, false }) {
			HertzRadii previous { inf, inf, 1 };
			for (int i = 0; i <= 2000; ++i) {
				const double     k = std::pow(10.0, -14 + 20.0 * i / 2000);
				const HertzRadii r = scanFirst ? ellipticalHertz(k, 1, depth, w, w) : ellipticalHertz(1, k, depth, w, w);
				EXPECT_LE(r.forceRadius, previous.forceRadius) << k << " " << w;
				EXPECT_LE(r.contactRadius, previous.contactRadius) << k << " " << w;
				EXPECT_GT(r.forceRadius, 0);
				previous = r;
			}
		}
}

TEST(EllipticalHertz, DegenerateInputNeverGivesNaN)
{
	const double special[] = { nan, -inf, -1, 0, 4.9e-324, DBL_MIN, 1e-3, 1, 1e300, DBL_MAX, inf };
	for (double k1 : special)
		for (double k2 : special)
			for (double depth : special)
				for (double w1 : special)
					for (double w2 : special) {
						const HertzRadii r = ellipticalHertz(k1, k2, depth, w1, w2);
						ASSERT_TRUE(std::isfinite(r.forceRadius) && r.forceRadius >= 0)
						        << k1 << " " << k2 << " " << depth << " " << w1 << " " << w2 << ": " << r.forceRadius;
						ASSERT_TRUE(std::isfinite(r.contactRadius) && r.contactRadius >= 0)
						        << k1 << " " << k2 << " " << depth << " " << w1 << " " << w2 << ": " << r.contactRadius;
						ASSERT_TRUE(r.axisRatio > 0 && r.axisRatio <= 1)
						        << k1 << " " << k2 << " " << depth << " " << w1 << " " << w2 << ": " << r.axisRatio;
					}
	// The documented clamps.
	const HertzRadii none = ellipticalHertz(0, 0, 1e-6, inf, inf); // flat on flat with no width: no force
	EXPECT_EQ(none.forceRadius, 0);
	EXPECT_EQ(none.contactRadius, 0);
	EXPECT_EQ(none.axisRatio, 1);
	EXPECT_EQ(ellipticalHertz(0, 0, 0, 1, 1).forceRadius, 0); // zero depth on flat faces
	EXPECT_EQ(ellipticalHertz(-3, 2, 1e-6, inf, inf).forceRadius, ellipticalHertz(0, 2, 1e-6, inf, inf).forceRadius);
	EXPECT_EQ(ellipticalHertz(nan, 2, 1e-6, inf, inf).forceRadius, ellipticalHertz(0, 2, 1e-6, inf, inf).forceRadius);
	EXPECT_EQ(ellipticalHertz(1, 2, nan, 1, 1).forceRadius, ellipticalHertz(1, 2, 0, 1, 1).forceRadius);
	// B/A beyond 1e12 is capped: a line contact (k1 = 0) behaves like k1 = 1e-12 k2.
	EXPECT_EQ(ellipticalHertz(0, 5, 1e-6, inf, inf).forceRadius, ellipticalHertz(5e-12, 5, 1e-6, inf, inf).forceRadius);
}

} // namespace

TEST(Hertz, ForceExponentIsTheLogDerivativeOfTheForce)
{
	// F ~ sqrt(forceRadius(depth)) depth^1.5: d ln F / d ln depth by central differences against forceExponent, for
	// curved surfaces (1.5), two flat faces (1) and one flat direction (in between), also across the table's pieces.
	struct Case {
		double k1, k2, width1, width2, depth;
	};
	const double inf     = std::numeric_limits<double>::infinity();
	const Case   cases[] = { { 100, 250, inf, inf, 1e-5 }, { 0, 0, 0.01, 0.02, 1e-5 },      { 0, 250, 0.01, inf, 1e-5 },
		                 { 300, 0, inf, 0.005, 2e-6 }, { 1e-3, 40, 0.004, 0.02, 3e-6 }, { 0, 5e3, 0.02, inf, 1e-4 } };
	for (const Case& c : cases) {
		auto logForce = [&](double depth) {
			return 0.5 * std::log(ellipticalHertz(c.k1, c.k2, depth, c.width1, c.width2).forceRadius) + 1.5 * std::log(depth);
		};
		const double h       = 1e-5;
		const double numeric = (logForce(c.depth * (1 + h)) - logForce(c.depth * (1 - h))) / (std::log1p(h) - std::log1p(-h));
		const double exact   = ellipticalHertz(c.k1, c.k2, c.depth, c.width1, c.width2).forceExponent;
		EXPECT_NEAR(exact, numeric, 1e-6) << c.k1 << " " << c.k2 << " " << c.width1 << " " << c.width2 << " " << c.depth;
		EXPECT_GE(exact, 1 - 1e-12);
		EXPECT_LE(exact, 1.5 + 1e-12);
	}
	EXPECT_EQ(ellipticalHertz(100, 250, 1e-5, inf, inf).forceExponent, 1.5);
	EXPECT_NEAR(ellipticalHertz(0, 0, 1e-5, 0.01, 0.02).forceExponent, 1.0, 1e-12);
}
