// Unit tests of poly-super-ellipsoids (eight octant pieces with their own half-lengths, Zhao & Zhao 2019) and of the
// guarantee that an ordinary super-ellipsoid gives bit for bit the results it gave before they were added.
#include "BoundaryContact.hpp"
#include "ContactHertzRadii.hpp"
#include "ContactRejection.hpp"
#include "ContactTestSupport.hpp"
#include "DeepestPointReference.hpp"
#include "PairContact.hpp"
#include "SurfaceMesh.hpp"

#include <algorithm>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

using namespace sqmath;
using contacttest::randomRotation;
using contacttest::randomUnit;
using contacttest::uniform;

namespace {

// ------------------------------------------------------------------ mirror-symmetric shapes: results unchanged

// FNV-1a hash of the bit patterns of the doubles fed to it: one per function, over many evaluations.
class BitHash {
public:
	void add(double x)
	{
		std::uint64_t bits;
		std::memcpy(&bits, &x, sizeof bits);
		for (int k = 0; k < 8; ++k) {
			value ^= (bits >> (8 * k)) & 0xff;
			value *= 0x100000001b3ull;
		}
	}
	template <class M> void add(const Eigen::MatrixBase<M>& m)
	{
		for (Eigen::Index i = 0; i < m.size(); ++i)
			add(m.derived().coeff(i));
	}
	void add(const ContactPoint& c)
	{
		for (const double x : { double(c.overlapping), double(c.converged), double(c.iterations), c.depth })
			add(x);
		add(c.point1);
		add(c.point2);
		add(c.contactPoint);
		add(c.normal);
	}
	std::uint64_t value { 0xcbf29ce484222325ull };
};

// Shapes of every code path (ellipsoid, equal indices with integer fast paths, mixed, fractional), points and
// directions in general position and on the coordinate planes and axes (signed zeros included).
std::vector<ShapeParams> fingerprintShapes()
{
	std::mt19937             rng(2024);
	std::vector<ShapeParams> shapes {
		{ Vec3(1, 1, 1), 2, 2 }, { Vec3(2, 1, 0.7), 2, 2 }, { Vec3(2, 1, 0.7), 4, 4 }, { Vec3(0.5, 1.5, 1), 3, 8 }, { Vec3(1, 2, 0.5), 7, 2 }
	};
	for (int k = 0; k < 20; ++k) {
		const double s1 = uniform(rng, 2, 10), s2 = k % 3 ? uniform(rng, 2, 10) : s1;
		shapes.push_back({ Vec3(uniform(rng, 0.2, 1), uniform(rng, 0.2, 1), uniform(rng, 0.2, 1)), s1, s2 });
	}
	return shapes;
}

std::vector<Vec3> fingerprintVectors(std::mt19937& rng, const ShapeParams& p)
{
	std::vector<Vec3> v { Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(-0.0, 0.0, 1), Vec3(0.3, -0.0, -0.4), Vec3(0, 0.5, 0.5) };
	for (int k = 0; k < 6; ++k)
		v.push_back(uniform(rng, 0.2, 1.5) * randomUnit(rng).cwiseProduct(p.halfLengths));
	return v;
}

// Hashes of every public function over fingerprintShapes, each shape passed through `build`, as {name, hash}.
template <class Build> std::vector<std::pair<std::string, std::uint64_t>> fingerprints(const Build& build)
{
	const std::vector<std::string> names { "gauge",
		                               "insideOutside",
		                               "insideOutsideGradient",
		                               "outwardNormal",
		                               "scaledPotential",
		                               "supportPoint",
		                               "supportValue",
		                               "supportValues",
		                               "aabbHalfExtents",
		                               "boundingRadius",
		                               "curvatureAlong",
		                               "surfacePoint",
		                               "volume",
		                               "principalInertia",
		                               "surfaceMesh",
		                               "pair",
		                               "separatingAxis",
		                               "overlapDepth",
		                               "mayOverlap",
		                               "plane",
		                               "triangle",
		                               "box",
		                               "hertzRadii" };
	std::vector<BitHash>           h(names.size());
	std::mt19937                   rng(7);
	std::vector<ShapeParams>       shapes;
	for (const ShapeParams& p : fingerprintShapes())
		shapes.push_back(build(p));
	for (size_t n = 0; n < shapes.size(); ++n) {
		const ShapeParams& p = shapes[n];
		const Quat         q = randomRotation(rng);
		for (const Vec3& x : fingerprintVectors(rng, p)) {
			h[0].add(gauge(p, x));
			h[1].add(insideOutside(p, x));
			h[2].add(insideOutsideGradient(p, x));
			h[3].add(outwardNormal(p, x));
			const Potential psi = scaledPotential(p, x);
			h[4].add(psi.value);
			h[4].add(psi.gradient);
			h[4].add(psi.hessian);
			h[5].add(supportPoint(p, x));
			h[6].add(supportValue(p, x));
			h[7].add(supportValues(p, q, Mat3::Identity() + x * x.transpose()));
			Mat32 d;
			d << 1, 0.2, -0.3, 1, 0.1, 0.4;
			h[10].add(curvatureAlong(p, x, d));
			h[11].add(surfacePoint(p, x[0], 3 * x[1]));
		}
		h[8].add(aabbHalfExtents(p, q));
		h[9].add(boundingRadius(p));
		h[12].add(volume(p));
		h[13].add(principalInertia(p, 1000));
		const SurfaceMesh mesh = surfaceMesh(p, 4);
		for (size_t k = 0; k < mesh.vertices.size(); ++k) {
			h[14].add(mesh.vertices[k]);
			h[14].add(mesh.normals[k]);
		}
		// Against the next shape: near contact, overlapping and deep.
		const ShapeParams& other = shapes[(n + 1) % shapes.size()];
		for (const double overlap : { -0.02, 0.05, 0.3 }) {
			Pose p1, p2;
			p1.orientation     = q;
			p2.orientation     = randomRotation(rng);
			const Vec3   u     = randomUnit(rng);
			const double reach = supportValue(p, q.conjugate() * u) + supportValue(other, p2.orientation.conjugate() * u);
			p1.position        = Vec3(0.1, -0.2, 0.3);
			p2.position        = p1.position + (reach - overlap * std::min(p.halfLengths.minCoeff(), other.halfLengths.minCoeff())) * u;
			PairWarmStart      warm;
			const ContactPoint c = superellipsoidPair(p, p1, other, p2, warm, {}, u);
			h[15].add(c);
			h[15].add(warm.local1);
			h[15].add(warm.local2);
			p2.position += 1e-4 * randomUnit(rng);
			h[15].add(superellipsoidPair(p, p1, other, p2, warm, {}, u)); // warm-started
			h[16].add(separatingAxisContact(p, p1, other, p2, u));
			h[17].add(overlapDepth(p, p1, other, p2));
			h[18].add(double(mayOverlap(p, p1, other, p2, 0.01, u)));
			h[19].add(superellipsoidPlane(p, p1, p1.position - (reach * 0.5 - overlap) * u, u));
			const Vec3 w = p1.position - (supportValue(p, q.conjugate() * u) - overlap) * u, t1 = u.unitOrthogonal(), t2 = u.cross(t1);
			h[20].add(superellipsoidTriangle(p, p1, w - 0.3 * t1, w + 0.5 * t1 - 0.2 * t2, w + 0.4 * t2));
			h[20].add(superellipsoidTriangle(p, p1, w + 0.2 * t1, w + 0.9 * t1 - 0.2 * t2, w + 0.5 * t1 + 0.6 * t2, 1u));
			h[21].add(superellipsoidBox(p, p1, w - 0.2 * u + 0.1 * t1, p2.orientation, Vec3(0.3, 0.2, 0.25)));
			if (c.converged && c.overlapping) {
				const HertzRadii r = contactHertzRadii(surfaceAt(p, p1, c.point1), surfaceAt(other, p2, c.point2), c.normal, c.depth, 1e-3);
				for (const double x : { r.forceRadius, r.contactRadius, r.forceExponent })
					h[22].add(x);
			}
		}
	}
	std::vector<std::pair<std::string, std::uint64_t>> values;
	for (size_t k = 0; k < names.size(); ++k)
		values.emplace_back(names[k], h[k].value);
	return values;
}

// The hashes of the results of the code before poly-super-ellipsoids were added (Debian 12, x86-64, the build's flags:
// a different libm may change them, and then the comparison is to be recorded anew from that code). Triangle and box
// recorded anew when an ellipsoid's edge minimiser became exact (closed form for Newton's: the deepest points' gauges
// agree to 2e-15 over 20 000 random placements, the depths to 2e-9 of the size).
const std::vector<std::pair<std::string, std::uint64_t>> recordedFingerprints { { "gauge", 0x230d1eb0bc2e6ac0ull },
	                                                                        { "insideOutside", 0xb65b92caeb7f6e2aull },
	                                                                        { "insideOutsideGradient", 0x465f38f07dd44ab9ull },
	                                                                        { "outwardNormal", 0x6c9bb5331023d155ull },
	                                                                        { "scaledPotential", 0x67d770593e8fdaa0ull },
	                                                                        { "supportPoint", 0x3167c53a0e21065cull },
	                                                                        { "supportValue", 0xcea97a1d48aea903ull },
	                                                                        { "supportValues", 0xb1e2226050850f3bull },
	                                                                        { "aabbHalfExtents", 0xe9747872d41d8813ull },
	                                                                        { "boundingRadius", 0xe8484e8b34f5091eull },
	                                                                        { "curvatureAlong", 0x2e45ad86bd2a9d9aull },
	                                                                        { "surfacePoint", 0xf369eeabf2e12ba8ull },
	                                                                        { "volume", 0x2755e197645ed7fbull },
	                                                                        { "principalInertia", 0x353153f72680f282ull },
	                                                                        { "surfaceMesh", 0xd3403bac57be1505ull },
	                                                                        { "pair", 0x958592d9a52dd135ull },
	                                                                        { "separatingAxis", 0x3957e171bce6ea1cull },
	                                                                        { "overlapDepth", 0x443eacd75d2c5a50ull },
	                                                                        { "mayOverlap", 0xdebdfe823ef356e5ull },
	                                                                        { "plane", 0x9e6fd0bc3917ec87ull },
	                                                                        { "triangle", 0x330a2c83f0478422ull },
	                                                                        { "box", 0x867d2162f09d76dcull },
	                                                                        { "hertzRadii", 0x5f0a7fd3f1e75995ull } };

} // namespace

TEST(Symmetric, EveryFunctionGivesTheResultsOfBeforeBitForBit)
{
	EXPECT_EQ(fingerprints([](const ShapeParams& p) { return p; }), recordedFingerprints);
}

TEST(Symmetric, APolyShapeWithEqualSidesGivesTheSameBits)
{
	// Its six half-lengths given explicitly: every select picks the same number, the octant origin is +0.
	EXPECT_EQ(fingerprints([](const ShapeParams& p) { return polySuperellipsoid(p.halfLengths, p.halfLengths, p.s1, p.s2); }), recordedFingerprints);
}

namespace {

const double pi = std::acos(-1.0);

// ------------------------------------------------------------------ independent references

// A random poly-super-ellipsoid: indices in [2, 10] (every fourth with index 2, where the Hessian jumps across the
// octants' planes), six half-lengths in [0.2, 1] (ratios up to 5).
ShapeParams randomPoly(std::mt19937& rng, double scale = 1)
{
	const auto   half  = [&]() -> Vec3 { return scale * Vec3(uniform(rng, 0.2, 1), uniform(rng, 0.2, 1), uniform(rng, 0.2, 1)); };
	const bool   round = rng() % 4 == 0;
	const double s1 = round ? 2 : uniform(rng, 2, 10), s2 = round ? 2 : uniform(rng, 2, 10);
	const Vec3   up = half(), down = half();
	return polySuperellipsoid(up, down, s1, s2);
}

// Barr's F + 1 written out with the half-lengths of y's octant (y from the octant origin).
double referenceFPlusOne(const ShapeParams& p, const Vec3& y)
{
	Vec3 h;
	for (int i = 0; i < 3; ++i)
		h[i] = y[i] < 0 ? p.negativeHalfLengths[i] : p.halfLengths[i];
	const Vec3 u = y.cwiseQuotient(h).cwiseAbs();
	return std::pow(std::pow(u[0], p.s2) + std::pow(u[1], p.s2), p.s1 / p.s2) + std::pow(u[2], p.s1);
}

// Body-frame surface point on the ray along d from the octant origin: F + 1 is homogeneous of degree s1 there.
Vec3 referenceSurfacePoint(const ShapeParams& p, const Vec3& d) { return p.octantOrigin + d * std::pow(referenceFPlusOne(p, d), -1 / p.s1); }

// Dense surface samples: the rays through an (n+1) x (n+1) grid on each face of the box of the six half-lengths.
std::vector<Vec3> surfaceSamples(const ShapeParams& p, int n)
{
	std::vector<Vec3> points;
	for (int axis = 0; axis < 3; ++axis)
		for (const double side : { -1.0, 1.0 })
			for (int i = 0; i <= n; ++i)
				for (int j = 0; j <= n; ++j) {
					Vec3 t;
					t[axis]           = side;
					t[(axis + 1) % 3] = -1 + 2.0 * i / n;
					t[(axis + 2) % 3] = -1 + 2.0 * j / n;
					Vec3 d;
					for (int k = 0; k < 3; ++k)
						d[k] = t[k] * (t[k] < 0 ? p.negativeHalfLengths[k] : p.halfLengths[k]);
					points.push_back(referenceSurfacePoint(p, d));
				}
	return points;
}

} // namespace

// ------------------------------------------------------------------ construction and validation

TEST(PolyValidation, SixHalfLengthsPositiveAndFinite)
{
	EXPECT_EQ(validationError(Vec3(1, 2, 3), Vec3(0.5, 2, 4), 2, 10), "");
	const std::string m = validationError(Vec3(1, 0, 1), Vec3(1, 1, std::nan("")), 2, 12);
	for (const char* part : { "along +y = 0", "along -z = nan", "finite and > 0", "s2 = 12", "[2, 10]" })
		EXPECT_NE(m.find(part), std::string::npos) << m << " lacks " << part;
	EXPECT_EQ(m.find("along +x"), std::string::npos) << m;
	EXPECT_NE(validationError(Vec3(1, 1, 1), Vec3(-1, 1, 1), 2, 2).find("along -x = -1"), std::string::npos);
	EXPECT_NE(validationError(Vec3(1, 1, 1), Vec3(1, INFINITY, 1), 2, 2).find("along -y = inf"), std::string::npos);
}

TEST(PolyShape, HelperSetsTheSidesAndPutsTheCentreOfMassAtTheOrigin)
{
	std::mt19937 rng(1);
	for (int k = 0; k < 50; ++k) {
		const ShapeParams p = randomPoly(rng);
		EXPECT_FALSE(isOrdinary(p));
		EXPECT_FALSE(isMirrorSymmetric(p));
		EXPECT_EQ(negativeSideHalfLengths(p), p.negativeHalfLengths);
		EXPECT_LT(centroid(p).norm(), 1e-14);
		EXPECT_EQ(smallestHalfLength(p), std::min(p.halfLengths.minCoeff(), p.negativeHalfLengths.minCoeff()));
		EXPECT_EQ(largestHalfLength(p), std::max(p.halfLengths.maxCoeff(), p.negativeHalfLengths.maxCoeff()));
	}
	// A zero component of negativeHalfLengths is its positive side's; one asymmetric axis shifts the origin along it only.
	const ShapeParams q = polySuperellipsoid(Vec3(1, 2, 3), Vec3(1, 2, 1), 3, 4);
	EXPECT_EQ(q.octantOrigin[0], 0);
	EXPECT_EQ(q.octantOrigin[1], 0);
	EXPECT_LT(q.octantOrigin[2], 0) << "the pieces' centroid lies on the longer side, the octant origin on the other";
	EXPECT_EQ(octantHalfLengths(q, Vec3(-1, 1, -1)), Vec3(1, 2, 1));
	ShapeParams r { Vec3(1, 2, 3), 2, 2, Vec3(0, 5, 0) };
	EXPECT_EQ(negativeSideHalfLengths(r), Vec3(1, 5, 3));
}

// ------------------------------------------------------------------ mass properties

TEST(PolyMass, TwoHalfSpheroidsClosedForm)
{
	// A unit hemisphere on +z and a half-spheroid of semi-axis 2 on -z: V = 2 pi, centroid 3/8 below the joint.
	const ShapeParams p = polySuperellipsoid(Vec3(1, 1, 1), Vec3(1, 1, 2), 2, 2);
	EXPECT_NEAR(volume(p), 2 * pi, 1e-13);
	EXPECT_NEAR(p.octantOrigin[2], 3.0 / 8, 1e-15);
	// Second moments about the joint: int x^2 = 2 pi / 15 (1 + 2), int z^2 = 2 pi / 15 (1 + 8); then about the centroid.
	const double xx = 2 * pi / 5, zz = 6 * pi / 5 - 2 * pi * 9.0 / 64;
	const Mat3   I = inertiaTensor(p, 2);
	EXPECT_NEAR(I(0, 0), 2 * (xx + zz), 1e-12);
	EXPECT_NEAR(I(1, 1), 2 * (xx + zz), 1e-12);
	EXPECT_NEAR(I(2, 2), 2 * 2 * xx, 1e-12);
	EXPECT_EQ(I(0, 1), 0);
	EXPECT_EQ(I(0, 2), 0);
	EXPECT_EQ(I(1, 2), 0);
}

TEST(PolyMass, OctantFormulasAgreeWithTheOrdinaryClosedForms)
{
	// Sides differing by 1e-12: the octant sums against the mirror-symmetric closed forms.
	std::mt19937 rng(2);
	for (int k = 0; k < 30; ++k) {
		const ShapeParams o = { Vec3(uniform(rng, 0.2, 1), uniform(rng, 0.2, 1), uniform(rng, 0.2, 1)), uniform(rng, 2, 10), uniform(rng, 2, 10) };
		const ShapeParams p = polySuperellipsoid(o.halfLengths, o.halfLengths * (1 + 1e-12), o.s1, o.s2);
		EXPECT_NEAR(volume(p) / volume(o), 1, 1e-10);
		const Mat3 I = inertiaTensor(p, 1000), J = Vec3(principalInertia(o, 1000)).asDiagonal();
		EXPECT_LT((I - J).norm(), 1e-10 * J.norm()) << k;
	}
}

namespace {

// Monte Carlo estimates over the box of the six half-lengths (shape frame, from the octant origin), with their standard
// errors: volume, first moments and second moments about the octant origin.
struct MonteCarlo {
	double volume, volumeError;
	Vec3   first, firstError;
	Mat3   second, secondError;
};

MonteCarlo monteCarlo(const ShapeParams& p, int samples, std::mt19937& rng)
{
	const Vec3   lo = -p.negativeHalfLengths, hi = p.halfLengths;
	const double box = (hi - lo).prod();
	double       n0  = 0;
	Vec3         s1 = Vec3::Zero(), q1 = Vec3::Zero();
	Mat3         s2 = Mat3::Zero(), q2 = Mat3::Zero();
	for (int k = 0; k < samples; ++k) {
		const Vec3 y(uniform(rng, lo[0], hi[0]), uniform(rng, lo[1], hi[1]), uniform(rng, lo[2], hi[2]));
		if (referenceFPlusOne(p, y) > 1) continue;
		n0 += 1;
		s1 += y;
		q1 += y.cwiseAbs2();
		const Mat3 yy = y * y.transpose();
		s2 += yy;
		q2 += yy.cwiseAbs2();
	}
	const auto mean  = [&](double sum) { return box * sum / samples; };
	const auto error = [&](double sum, double squares) { // of box * mean of f, f = the integrand times the indicator
		const double m = sum / samples;
		return box * std::sqrt((squares / samples - m * m) / samples);
	};
	MonteCarlo r;
	r.volume      = mean(n0);
	r.volumeError = error(n0, n0);
	for (int i = 0; i < 3; ++i) {
		r.first[i]      = mean(s1[i]);
		r.firstError[i] = error(s1[i], q1[i]);
		for (int j = 0; j < 3; ++j) {
			r.second(i, j)      = mean(s2(i, j));
			r.secondError(i, j) = error(s2(i, j), q2(i, j));
		}
	}
	return r;
}

} // namespace

TEST(PolyMass, VolumeCentroidAndInertiaAgreeWithMonteCarlo)
{
	// 4e5 samples per shape; every estimate within 5 of its standard errors (a wrong octant factor or sign in the
	// closed forms is off by tens of them). The library's inertia tensor about the centre of mass is turned back into
	// second moments about the octant origin: S = tr(I)/(2 rho) 1 - I/rho, plus V c c^T with c = -octantOrigin.
	std::mt19937 rng(3);
	for (int k = 0; k < 7; ++k) {
		// the last: index 2 along z with a square section, where I_xy changes sign
		const ShapeParams p  = k < 6 ? randomPoly(rng) : polySuperellipsoid(Vec3(1, 0.9, 0.6), Vec3(0.3, 0.35, 0.4), 2, 10);
		const MonteCarlo  mc = monteCarlo(p, 400000, rng);
		const double      V  = volume(p);
		EXPECT_NEAR(V, mc.volume, 5 * mc.volumeError) << k;
		const Vec3 c = -p.octantOrigin; // the centroid from the octant origin
		for (int i = 0; i < 3; ++i)
			EXPECT_NEAR(V * c[i], mc.first[i], 5 * mc.firstError[i] + 1e-12) << k << " axis " << i;
		const double rho = 1000;
		const Mat3   I   = inertiaTensor(p, rho);
		EXPECT_LT((I - I.transpose()).norm(), 1e-15 * I.norm());
		const Mat3 S = (0.5 * I.trace() / rho) * Mat3::Identity() - I / rho + V * c * c.transpose();
		for (int i = 0; i < 3; ++i)
			for (int j = 0; j < 3; ++j)
				EXPECT_NEAR(S(i, j), mc.second(i, j), 5 * mc.secondError(i, j) + 1e-12) << k << " (" << i << ", " << j << ")";
	}
}

TEST(PolyMass, ProductsOfInertiaVanishWithOneAsymmetricAxisNotWithTwo)
{
	// I_xy = -rho (a+^2 - a-^2)(b+^2 - b-^2)(c+ + c-) cov(x, y over the unit octant): the covariance is negative for
	// most indices, positive where s2 >> s1 (a square section tapering along z).
	const ShapeParams one = polySuperellipsoid(Vec3(1, 0.5, 0.7), Vec3(0.4, 0.5, 0.7), 4, 3);
	EXPECT_TRUE(inertiaTensor(one, 1).isDiagonal(0));
	const PrincipalInertia oneAxes = principalInertiaAxes(one, 1);
	EXPECT_EQ(oneAxes.axes, Mat3::Identity());
	EXPECT_EQ(oneAxes.moments, Vec3(inertiaTensor(one, 1).diagonal()));

	const ShapeParams two = polySuperellipsoid(Vec3(1, 0.8, 0.7), Vec3(0.4, 0.3, 0.7), 4, 3);
	const Mat3        I   = inertiaTensor(two, 1);
	EXPECT_GT(I(0, 1), 1e-4 * I.trace()) << "a+ > a-, b+ > b-: products of opposite sign to the covariance";
	EXPECT_EQ(I(0, 2), 0);
	EXPECT_EQ(I(1, 2), 0);
	const ShapeParams mixed = polySuperellipsoid(Vec3(1, 0.3, 0.7), Vec3(0.4, 0.8, 0.7), 4, 3);
	EXPECT_LT(inertiaTensor(mixed, 1)(0, 1), 0);
	const ShapeParams tapering = polySuperellipsoid(Vec3(1, 0.8, 0.7), Vec3(0.4, 0.3, 0.7), 2, 10);
	EXPECT_LT(inertiaTensor(tapering, 1)(0, 1), -1e-4 * inertiaTensor(tapering, 1).trace());
	const ShapeParams threeAxes = polySuperellipsoid(Vec3(1, 0.8, 0.7), Vec3(0.4, 0.3, 0.2), 4, 3);
	const Mat3        J         = inertiaTensor(threeAxes, 1);
	EXPECT_GT(std::min({ J(0, 1), J(0, 2), J(1, 2) }), 1e-4 * J.trace());
}

TEST(PolyMass, PrincipalAxesDiagonaliseTheTensorWithTheSmallestTurn)
{
	// The axes diagonalise the tensor, and of the 24 rotations made of them (each order, each way) the one returned
	// turns least from the body's frame (the largest trace).
	std::mt19937 rng(4);
	for (int k = 0; k < 50; ++k) {
		const ShapeParams      p = randomPoly(rng);
		const Mat3             I = inertiaTensor(p, 2500);
		const PrincipalInertia m = principalInertiaAxes(p, 2500);
		EXPECT_LT((m.axes.transpose() * m.axes - Mat3::Identity()).norm(), 1e-13);
		EXPECT_NEAR(m.axes.determinant(), 1, 1e-13);
		EXPECT_LT((m.axes * m.moments.asDiagonal() * m.axes.transpose() - I).norm(), 1e-12 * I.norm());
		EXPECT_EQ(principalInertia(p, 2500), m.moments);
		EXPECT_GT(m.moments.minCoeff(), 0);
		int order[3] = { 0, 1, 2 };
		do {
			for (int signs = 0; signs < 8; ++signs) {
				Mat3 other;
				for (int c = 0; c < 3; ++c)
					other.col(c) = (signs >> c & 1 ? -1.0 : 1.0) * m.axes.col(order[c]);
				if (other.determinant() > 0) EXPECT_LE(other.trace(), m.axes.trace() + 1e-12) << k;
			}
		} while (std::next_permutation(order, order + 3));
	}
}

// ------------------------------------------------------------------ potential and its derivatives

TEST(PolyPotential, ValuesMatchBarrFormulaInEveryOctant)
{
	std::mt19937 rng(5);
	for (int k = 0; k < 200; ++k) {
		const ShapeParams p = randomPoly(rng);
		const Vec3        x = uniform(rng, 0.1, 1.5) * randomUnit(rng);
		const double      F = referenceFPlusOne(p, x - p.octantOrigin);
		EXPECT_NEAR(insideOutside(p, x), F - 1, 1e-12 * F) << k;
		EXPECT_NEAR(gauge(p, x), std::pow(F, 1 / p.s1), 1e-13) << k;
		EXPECT_NEAR(scaledPotential(p, x).value, std::pow(F, 2 / p.s1) - 1, 1e-12 * (1 + F)) << k;
		// homogeneous about the octant origin
		EXPECT_NEAR(gauge(p, p.octantOrigin + 2.5 * (x - p.octantOrigin)), 2.5 * gauge(p, x), 1e-13) << k;
	}
}

TEST(PolyPotential, ContinuousAcrossTheOctantsPlanes)
{
	// Value and gradient are continuous (C1) across each coordinate plane through the octant origin: their jumps over
	// 2 eps are O(eps) with the Hessian's bound (~2 / h^2 <= 50), though the Hessian itself may jump.
	std::mt19937 rng(6);
	const double eps = 1e-9;
	for (int k = 0; k < 300; ++k) {
		const ShapeParams p = randomPoly(rng);
		Vec3              y = 0.8 * randomUnit(rng);
		const int         i = k % 3;
		y[i]                = 0;
		const Vec3      a = p.octantOrigin + y + eps * Vec3::Unit(i), b = p.octantOrigin + y - eps * Vec3::Unit(i);
		const Potential pa = scaledPotential(p, a), pb = scaledPotential(p, b), on = scaledPotential(p, p.octantOrigin + y);
		EXPECT_LT(std::abs(pa.value - pb.value), 200 * eps) << k;
		EXPECT_LT((pa.gradient - pb.gradient).norm(), 200 * eps) << k;
		EXPECT_LT((on.gradient - pa.gradient).norm(), 200 * eps) << k;
		EXPECT_LT(std::abs(insideOutside(p, a) - insideOutside(p, b)), 1e3 * eps) << k;
		EXPECT_LT(std::abs(gauge(p, a) - gauge(p, b)), 100 * eps) << k;
		EXPECT_LT((outwardNormal(p, a) - outwardNormal(p, b)).norm(), 1e3 * eps) << k;
	}
}

TEST(PolyPotential, GradientAndHessianMatchFiniteDifferencesInsideEachOctant)
{
	std::mt19937 rng(7);
	for (int k = 0; k < 400; ++k) {
		const ShapeParams p = randomPoly(rng);
		Vec3 y = uniform(rng, 0.5, 1.3) * randomUnit(rng).cwiseProduct(octantHalfLengths(p, Vec3(k & 1 ? -1 : 1, k & 2 ? -1 : 1, k & 4 ? -1 : 1)));
		for (int i = 0; i < 3; ++i)
			y[i] = std::copysign(std::max(std::abs(y[i]), 0.05), k >> i & 1 ? -1.0 : 1.0); // in octant k % 8, off its planes
		const Vec3      x   = p.octantOrigin + y;
		const double    h   = 1e-6;
		const Potential psi = scaledPotential(p, x);
		Vec3            fdGradient, fdF;
		Mat3            fdHessian;
		for (int i = 0; i < 3; ++i) {
			const Vec3 dx    = h * Vec3::Unit(i);
			fdGradient[i]    = (scaledPotential(p, x + dx).value - scaledPotential(p, x - dx).value) / (2 * h);
			fdF[i]           = (insideOutside(p, x + dx) - insideOutside(p, x - dx)) / (2 * h);
			fdHessian.col(i) = (scaledPotential(p, x + dx).gradient - scaledPotential(p, x - dx).gradient) / (2 * h);
		}
		EXPECT_LT((psi.gradient - fdGradient).norm(), 1e-6 * (1 + psi.gradient.norm())) << k;
		EXPECT_LT((insideOutsideGradient(p, x) - fdF).norm(), 1e-6 * (1 + fdF.norm())) << k;
		EXPECT_LT((psi.hessian - fdHessian).norm(), 1e-4 * (1 + psi.hessian.norm())) << k;
		EXPECT_LT((outwardNormal(p, x) - psi.gradient.normalized()).norm(), 1e-14) << k;
	}
}

TEST(PolyPotential, CurvatureIsThePiecesInItsOctant)
{
	std::mt19937 rng(8);
	for (int k = 0; k < 100; ++k) {
		const ShapeParams p = randomPoly(rng);
		const Vec3        y = randomUnit(rng);
		const ShapeParams piece { octantHalfLengths(p, y), p.s1, p.s2 };
		Mat32             d;
		d.col(0)     = randomUnit(rng);
		d.col(1)     = randomUnit(rng);
		const Mat2 K = curvatureAlong(p, p.octantOrigin + y, d), ref = curvatureAlong(piece, y, d);
		EXPECT_LT((K - ref).norm(), 1e-12 * (1 + ref.norm())) << k;
	}
}

// ------------------------------------------------------------------ support function, bounds, parametric surface

TEST(PolySupport, MaximalOverDenseSurfaceSamples)
{
	std::mt19937 rng(9);
	for (int k = 0; k < 20; ++k) {
		const ShapeParams       p       = randomPoly(rng);
		const std::vector<Vec3> samples = surfaceSamples(p, 80);
		for (int j = 0; j < 20; ++j) {
			const Vec3   d    = randomUnit(rng);
			const double h    = supportValue(p, d);
			double       best = -INFINITY;
			for (const Vec3& x : samples)
				best = std::max(best, d.dot(x));
			EXPECT_GE(h, best - 1e-13) << k << " " << j << ": a sample beyond the support plane";
			EXPECT_LT(h, best + 2e-3) << k << " " << j << ": the samples' spacing bounds the gap";
			const Vec3 s = supportPoint(p, d);
			EXPECT_NEAR(referenceFPlusOne(p, s - p.octantOrigin), 1, 1e-12) << "on the surface";
			EXPECT_NEAR(d.dot(s), h, 1e-14);
			EXPECT_NEAR(halfWidth(p, d), 0.5 * (h + supportValue(p, -d)), 1e-15);
		}
	}
}

TEST(PolySupport, BoundingRadiusAndAabbAgainstDenseSamples)
{
	std::mt19937 rng(10);
	for (int k = 0; k < 20; ++k) {
		const ShapeParams       p       = randomPoly(rng);
		const std::vector<Vec3> samples = surfaceSamples(p, 100);
		double                  far     = 0;
		for (const Vec3& x : samples)
			far = std::max(far, x.norm());
		const double r = boundingRadius(p);
		EXPECT_GE(r, far) << k << ": never smaller than the true value";
		EXPECT_LT(r, far * (1 + 1e-3)) << k;

		const Quat q     = randomRotation(rng);
		const Mat3 R     = q.toRotationMatrix();
		const Vec3 upper = supportValues(p, q, Mat3::Identity());
		const Vec3 lower = supportValues(p, q, -Mat3::Identity());
		Vec3       sMax = Vec3::Constant(-INFINITY), sMin = Vec3::Constant(INFINITY);
		for (const Vec3& x : samples) {
			sMax = sMax.cwiseMax(R * x);
			sMin = sMin.cwiseMin(R * x);
		}
		for (int i = 0; i < 3; ++i) {
			EXPECT_GE(upper[i], sMax[i] - 1e-13);
			EXPECT_LT(upper[i], sMax[i] + 2e-3);
			EXPECT_GE(lower[i], -sMin[i] - 1e-13);
			EXPECT_LT(lower[i], -sMin[i] + 2e-3);
		}
		EXPECT_EQ(aabbHalfExtents(p, q), upper.cwiseMax(lower));
	}
}

TEST(PolySurface, ParametricPointsOnTheSurfaceInTheirOctant)
{
	std::mt19937 rng(11);
	for (int k = 0; k < 300; ++k) {
		const ShapeParams p   = randomPoly(rng);
		const double      eta = uniform(rng, -pi / 2, pi / 2), omega = uniform(rng, -pi, pi);
		const Vec3        y = surfacePoint(p, eta, omega) - p.octantOrigin;
		EXPECT_NEAR(referenceFPlusOne(p, y), 1, 1e-12) << k;
		EXPECT_GE(y[0] * std::cos(omega), 0);
		EXPECT_GE(y[1] * std::sin(omega), 0);
		EXPECT_GE(y[2] * std::sin(eta), 0);
	}
}

TEST(PolySurface, MeshOnTheSurfaceEnclosingTheVolume)
{
	std::mt19937 rng(12);
	for (int k = 0; k < 8; ++k) {
		const ShapeParams p    = randomPoly(rng);
		const SurfaceMesh mesh = surfaceMesh(p, 12);
		for (const Vec3& v : mesh.vertices)
			ASSERT_NEAR(referenceFPlusOne(p, v - p.octantOrigin), 1, 1e-11);
		const double coarse = enclosedVolume(mesh) / volume(p) - 1, fine = enclosedVolume(surfaceMesh(p, 24)) / volume(p) - 1;
		EXPECT_LT(coarse, 0) << k;
		EXPECT_GT(coarse, -0.01) << k;
		EXPECT_LT(std::abs(fine), std::abs(coarse) / 3) << k;
	}
}

// ------------------------------------------------------------------ contacts

namespace {

using deepref::RandomPair;

// A poly pair (body 2 an ordinary super-ellipsoid when `ordinary2`) with extents overlapping by overlapFraction of the
// smallest half-length along a random direction, body 2 shifted sideways as in deepref::randomDeepPair.
RandomPair randomPolyPair(std::mt19937& rng, bool ordinary2, double minFraction, double maxFraction)
{
	RandomPair k;
	k.s1 = randomPoly(rng);
	k.s2 = ordinary2 ? ShapeParams { Vec3(uniform(rng, 0.2, 1), uniform(rng, 0.2, 1), uniform(rng, 0.2, 1)), uniform(rng, 2, 10), uniform(rng, 2, 10) }
	                 : randomPoly(rng);
	k.p1.orientation      = randomRotation(rng);
	k.p2.orientation      = randomRotation(rng);
	k.p1.position         = Vec3(0.3, -0.1, 0.2);
	const Vec3 u          = randomUnit(rng);
	k.overlapFraction     = uniform(rng, minFraction, maxFraction);
	const double overlap  = k.overlapFraction * std::min(smallestHalfLength(k.s1), smallestHalfLength(k.s2));
	const Vec3   support1 = k.p1.position + k.p1.orientation * supportPoint(k.s1, k.p1.orientation.conjugate() * u);
	const Vec3   support2 = k.p2.orientation * supportPoint(k.s2, k.p2.orientation.conjugate() * -u);
	k.p2.position         = support1 - support2 - overlap * u;
	return k;
}

bool allFinite(const ContactPoint& c)
{
	return c.point1.allFinite() && c.point2.allFinite() && c.contactPoint.allFinite() && c.normal.allFinite() && std::isfinite(c.depth);
}

// Scaled potential of a placed shape at a global point.
double psiAt(const ShapeParams& s, const Pose& p, const Vec3& x) { return scaledPotential(s, p.orientation.conjugate() * (x - p.position)).value; }

} // namespace

TEST(PolyPair, ColdSolvesFindTheBruteForceDeepestPoints)
{
	// Poly-poly and poly-ordinary pairs overlapping by up to half the smallest half-length, against the brute-force
	// minimum of the other body's gauge over each surface (DeepestPointReference.hpp): none wrong, none flagged.
	std::mt19937 rng(20);
	int          pairs = 0, wrong = 0, flagged = 0;
	while (pairs < 300) {
		const RandomPair k = randomPolyPair(rng, pairs % 3 == 0, 0.02, 0.5);
		const auto       c = deepref::compare(k, deepref::coldSolve(k));
		if (c.reference1.gauge >= 1) continue; // apart or contained
		++pairs;
		ASSERT_TRUE(allFinite(c.contact)) << pairs;
		if (!c.contact.converged) ++flagged;
		else if (c.excess() > 1e-9) {
			++wrong;
			ADD_FAILURE() << "pair " << pairs << ": excess " << c.excess1 << ", " << c.excess2;
		}
	}
	EXPECT_EQ(wrong, 0);
	EXPECT_EQ(flagged, 0);
}

TEST(PolyPair, NewtonConvergesWhereTheHessianJumps)
{
	// Poly ellipsoids (index 2: the Hessian of psi jumps across the octants' planes) with sides up to 5 apart, shallow
	// overlaps as in a packing: Newton's iterates are those of each piece's smooth potential until one crosses a plane;
	// the line search keeps psi decreasing there, and the KKT point, on either side or on the plane, is reached as fast.
	std::mt19937 rng(21);
	int          iterations = 0, most = 0;
	for (int n = 0; n < 500; ++n) {
		RandomPair k         = randomPolyPair(rng, false, 0, 0.05);
		k.s1                 = polySuperellipsoid(k.s1.halfLengths, k.s1.negativeHalfLengths, 2, 2);
		k.s2                 = polySuperellipsoid(k.s2.halfLengths, k.s2.negativeHalfLengths, 2, 2);
		const Vec3   u       = randomUnit(rng); // place again with the new shapes
		const double overlap = 0.03 * std::min(smallestHalfLength(k.s1), smallestHalfLength(k.s2));
		k.p2.position        = k.p1.position + k.p1.orientation * supportPoint(k.s1, k.p1.orientation.conjugate() * u)
		        - k.p2.orientation * supportPoint(k.s2, k.p2.orientation.conjugate() * -u) - overlap * u;
		PairWarmStart      warm;
		const ContactPoint c = superellipsoidPair(k.s1, k.p1, k.s2, k.p2, warm);
		ASSERT_TRUE(c.converged) << n;
		EXPECT_TRUE(c.overlapping) << n;
		EXPECT_GT(c.depth, 0.5 * overlap) << n;
		iterations += c.iterations;
		most = std::max(most, c.iterations);
		// warm-started after a small move: one or two iterations per sub-problem
		Pose moved = k.p2;
		moved.position += 1e-4 * smallestHalfLength(k.s2) * randomUnit(rng);
		const ContactPoint w = superellipsoidPair(k.s1, k.p1, k.s2, moved, warm);
		EXPECT_TRUE(w.converged) << n;
		EXPECT_LE(w.iterations, 6) << n;
	}
	RecordProperty("meanIterations", std::to_string(iterations / 500.0));
	EXPECT_LT(iterations / 500.0, 12);
	EXPECT_LE(most, 2 * SolverSettings().maxIterations);
}

TEST(PolyPair, SwappingBodiesGivesTheSameContact)
{
	std::mt19937 rng(22);
	for (int n = 0; n < 200; ++n) {
		const RandomPair   k = randomPolyPair(rng, n % 2 == 0, 0.01, 0.3);
		PairWarmStart      w12, w21;
		const ContactPoint a = superellipsoidPair(k.s1, k.p1, k.s2, k.p2, w12), b = superellipsoidPair(k.s2, k.p2, k.s1, k.p1, w21);
		ASSERT_TRUE(a.converged && b.converged) << n;
		const double size = std::min(smallestHalfLength(k.s1), smallestHalfLength(k.s2));
		EXPECT_NEAR(a.depth, b.depth, 1e-8 * size) << n;
		EXPECT_LT((a.normal + b.normal).norm(), 1e-6) << n;
		EXPECT_LT((a.point1 - b.point2).norm(), 1e-5 * size) << n;
		EXPECT_LT((a.point2 - b.point1).norm(), 1e-5 * size) << n;
	}
}

TEST(PolyPair, FuzzStaysFiniteAndRejectionsAndFallbackAreSafe)
{
	// Random placements, apart to deep: no NaN; mayOverlap never rejects a pair that overlaps (a point of body 1's
	// surface inside body 2, by the reference); the separating-axis fallback never reports a gap for it.
	std::mt19937 rng(23);
	for (int n = 0; n < 400; ++n) {
		RandomPair k = randomPolyPair(rng, n % 4 == 0, -0.3, 1.5);
		if (n % 5 == 0) k.p2.position = k.p1.position + uniform(rng, 0, 2) * randomUnit(rng);
		PairWarmStart      warm;
		const ContactPoint c = superellipsoidPair(k.s1, k.p1, k.s2, k.p2, warm, {}, randomUnit(rng));
		ASSERT_TRUE(allFinite(c)) << n;
		const ContactPoint f = separatingAxisContact(k.s1, k.p1, k.s2, k.p2);
		ASSERT_TRUE(allFinite(f)) << n;
		const bool overlapping = deepref::surfaceMinimum(k.s1, k.p1, k.s2, k.p2).gauge < 1;
		if (!overlapping) continue;
		EXPECT_TRUE(mayOverlap(k.s1, k.p1, k.s2, k.p2)) << n;
		EXPECT_GT(f.depth, 0) << n;
		EXPECT_GT(overlapDepth(k.s1, k.p1, k.s2, k.p2), 0) << n;
		if (c.converged) {
			EXPECT_TRUE(c.overlapping) << n;
			const HertzRadii r = contactHertzRadii(surfaceAt(k.s1, k.p1, c.point1), surfaceAt(k.s2, k.p2, c.point2), c.normal, c.depth, 1e-4);
			EXPECT_TRUE(std::isfinite(r.forceRadius) && r.forceRadius > 0) << n;
		}
	}
}

TEST(PolyBoundary, PlaneDepthIsTheDeepestSurfaceSample)
{
	std::mt19937 rng(24);
	for (int k = 0; k < 20; ++k) {
		const ShapeParams       s       = randomPoly(rng);
		const std::vector<Vec3> samples = surfaceSamples(s, 80);
		for (int j = 0; j < 10; ++j) {
			Pose p;
			p.position                    = Vec3(0.1, 0.2, -0.3);
			p.orientation                 = randomRotation(rng);
			const Vec3         n          = randomUnit(rng);
			const Vec3         planePoint = p.position + uniform(rng, -0.5, 0.5) * n;
			const ContactPoint c          = superellipsoidPlane(s, p, planePoint, n);
			double             deepest    = -INFINITY;
			for (const Vec3& x : samples)
				deepest = std::max(deepest, (planePoint - (p.position + p.orientation * x)).dot(n));
			EXPECT_GE(c.depth, deepest - 1e-13) << k << " " << j;
			EXPECT_LT(c.depth, deepest + 2e-3) << k << " " << j;
			EXPECT_NEAR(psiAt(s, p, c.point2), 0, 1e-12);
		}
	}
}

namespace {

// Smallest psi of a placed particle over an n x n grid of the triangle (barycentric), and its point.
std::pair<double, Vec3> deepestTrianglePoint(const ShapeParams& s, const Pose& p, const Vec3& v0, const Vec3& v1, const Vec3& v2, int n)
{
	std::pair<double, Vec3> best { INFINITY, Vec3::Zero() };
	for (int i = 0; i <= n; ++i)
		for (int j = 0; i + j <= n; ++j) {
			const Vec3   x   = v0 + (double(i) / n) * (v1 - v0) + (double(j) / n) * (v2 - v0);
			const double psi = psiAt(s, p, x);
			if (psi < best.first) best = { psi, x };
		}
	return best;
}

} // namespace

TEST(PolyBoundary, TriangleContactHoldsTheTrianglesDeepestPoint)
{
	// The facet point deepest in the particle (point1) against a dense grid of the triangle; with the particle's
	// octant origin off its centre of mass the contact is the one of the shape seen from that origin.
	std::mt19937 rng(25);
	int          touching = 0;
	for (int k = 0; k < 200; ++k) {
		const ShapeParams s = randomPoly(rng);
		Pose              p;
		p.orientation       = randomRotation(rng);
		const Vec3   n      = randomUnit(rng);
		const double reach  = supportValue(s, p.orientation.conjugate() * -n);
		const Vec3   centre = p.position - (reach - uniform(rng, -0.05, 0.2)) * n, t1 = n.unitOrthogonal(), t2 = n.cross(t1);
		const Vec3   v0 = centre + uniform(rng, -0.6, 0.2) * t1 + uniform(rng, -0.6, 0.2) * t2, v1 = v0 + uniform(rng, 0.2, 0.8) * t1,
		           v2        = v0 + uniform(rng, 0.2, 0.8) * t2 + uniform(rng, -0.3, 0.3) * t1;
		const ContactPoint c = superellipsoidTriangle(s, p, v0, v1, v2);
		ASSERT_TRUE(allFinite(c)) << k;
		const auto ref = deepestTrianglePoint(s, p, v0, v1, v2, 300);
		EXPECT_LE(psiAt(s, p, c.point1), ref.first + 1e-9) << k;
		EXPECT_EQ(c.overlapping, ref.first < 0 || psiAt(s, p, c.point1) < 0) << k;
		touching += c.overlapping;
		if (c.overlapping) EXPECT_NEAR(psiAt(s, p, c.point2), 0, 1e-10) << k;
	}
	EXPECT_GT(touching, 50);
}

namespace {

// Smallest gauge of a placed particle along the segment a b, by golden-section search (the gauge is convex along it).
double smallestGaugeAlong(const ShapeParams& s, const Pose& p, const Vec3& a, const Vec3& b)
{
	const auto   at = [&](double t) { return gauge(s, p.orientation.conjugate() * (a + t * (b - a) - p.position)); };
	const double r  = 0.5 * (std::sqrt(5.0) - 1);
	double       lo = 0, hi = 1;
	for (int i = 0; i < 80; ++i) {
		const double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo);
		(at(x1) < at(x2) ? hi : lo) = at(x1) < at(x2) ? x2 : x1;
	}
	return std::min({ at(0), at(1), at(0.5 * (lo + hi)) });
}

} // namespace

TEST(PolyBoundary, EllipsoidTriangleContactsHoldTheEdgesDeepestPoint)
{
	// Ellipsoids and poly-ellipsoids, whose edge minimiser is a closed form over the stretches between the octants'
	// planes: the triangle's deepest point (point1) is at least as deep as a golden-section search finds on any edge.
	std::mt19937 rng(28);
	int          edges = 0;
	for (int k = 0; k < 400; ++k) {
		const Vec3        up(uniform(rng, 0.2, 1), uniform(rng, 0.2, 1), uniform(rng, 0.2, 1));
		const ShapeParams s = k % 2 ? polySuperellipsoid(up, Vec3(uniform(rng, 0.2, 1), uniform(rng, 0.2, 1), uniform(rng, 0.2, 1)), 2, 2)
		                            : contacttest::shape(up[0], up[1], up[2], 2, 2);
		Pose              p;
		p.orientation           = randomRotation(rng);
		p.position              = Vec3(uniform(rng, -1.5, 1.5), uniform(rng, -1.5, 1.5), uniform(rng, -0.6, 0.6));
		const Vec3         v[3] = { Vec3(-1.2, -0.8, 0), Vec3(1.3, -0.7, 0), Vec3(0.1, 1.4, 0) };
		const ContactPoint c    = superellipsoidTriangle(s, p, v[0], v[1], v[2]);
		const double       ref
		        = std::min({ smallestGaugeAlong(s, p, v[0], v[1]), smallestGaugeAlong(s, p, v[1], v[2]), smallestGaugeAlong(s, p, v[2], v[0]) });
		if (!(c.depth > noContactDepth)) continue;
		const double G = gauge(s, p.orientation.conjugate() * (c.point1 - p.position));
		EXPECT_LE(G, ref + 1e-12) << k;
		edges += G > ref - 1e-9; // the deepest point on an edge (a face's is deeper)
	}
	EXPECT_GT(edges, 100);
}

TEST(PolyBoundary, TriangleClearanceIsTheGapToTheSurfaceSamples)
{
	// A triangle whose point nearest the centre of mass is inside it: the clearance is the gap between the triangle and
	// the particle's side towards it (the piece of that side), a lower bound on the distance of every surface sample.
	std::mt19937 rng(27);
	for (int k = 0; k < 20; ++k) {
		const ShapeParams       s       = randomPoly(rng);
		const double            radius  = boundingRadius(s);
		const std::vector<Vec3> samples = surfaceSamples(s, 80);
		for (int j = 0; j < 10; ++j) {
			Pose p;
			p.position    = Vec3(0.1, -0.2, 0.3);
			p.orientation = randomRotation(rng);
			const Vec3 n = randomUnit(rng), t1 = n.unitOrthogonal(), t2 = n.cross(t1);
			const Vec3 centre = p.position + uniform(rng, 0.2, 1.5 * radius) * n;
			const Vec3 v0 = centre - t1 - t2, v1 = centre + 2 * t1 - t2, v2 = centre + 2 * t2 - t1;
			double     gap = INFINITY;
			for (const Vec3& x : samples)
				gap = std::min(gap, (centre - (p.position + p.orientation * x)).dot(n));
			const double clearance = triangleClearance(s, radius, p, v0, v1, v2);
			EXPECT_LE(clearance, gap + 1e-12) << k << " " << j;
			EXPECT_GT(clearance, std::min(gap, (centre - p.position).norm() - radius) - 2e-3) << k << " " << j;
		}
	}
}

TEST(PolyBoundary, BoxContactHoldsTheBoxsDeepestPoint)
{
	// The box point Q deepest in the particle against dense grids of the box faces. At edges and corners Q is point1; a
	// face contact is that face's plane contact, whose Q is where the ray from the particle's octant origin through its
	// support point (point2) meets the face.
	std::mt19937 rng(26);
	const Vec3   half(0.5, 0.3, 0.4);
	const Quat   boxOrientation(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
	const Mat3   B        = boxOrientation.toRotationMatrix();
	int          touching = 0, faces = 0;
	for (int k = 0; k < 150; ++k) {
		const ShapeParams s = randomPoly(rng, 0.5);
		Pose              p;
		p.orientation        = randomRotation(rng);
		const Vec3   outward = B * randomUnit(rng).cwiseProduct(half).normalized();
		const Vec3   local   = B.transpose() * outward;
		const Vec3   onBox   = B * (local / local.cwiseAbs().cwiseQuotient(half).maxCoeff()); // the box surface along outward
		const double reach   = supportValue(s, p.orientation.conjugate() * -outward);
		p.position           = onBox + (reach - uniform(rng, -0.02, 0.1)) * outward;
		const ContactPoint c = superellipsoidBox(s, p, Vec3::Zero(), boxOrientation, half);
		ASSERT_TRUE(allFinite(c)) << k;
		double deepest = INFINITY;
		for (int axis = 0; axis < 3; ++axis)
			for (const double side : { -1.0, 1.0 })
				for (int i = 0; i <= 120; ++i)
					for (int j = 0; j <= 120; ++j) {
						Vec3 u;
						u[axis]           = side;
						u[(axis + 1) % 3] = -1 + i / 60.0;
						u[(axis + 2) % 3] = -1 + j / 60.0;
						deepest           = std::min(deepest, psiAt(s, p, B * u.cwiseProduct(half)));
					}
		if (!(deepest < 0)) continue; // apart
		++touching;
		EXPECT_TRUE(c.overlapping) << k;
		Vec3       Q    = c.point1;
		const bool face = (B.transpose() * c.normal).cwiseAbs().maxCoeff() > 1 - 1e-12;
		if (face) {
			++faces;
			const Vec3 origin = p.position + p.orientation * s.octantOrigin, ray = c.point2 - origin;
			Q = origin + (c.point1 - origin).dot(c.normal) / ray.dot(c.normal) * ray;
		}
		EXPECT_LE(psiAt(s, p, Q), deepest + 1e-9) << k << (face ? " face" : " edge or corner");
	}
	EXPECT_GT(touching, 50);
	EXPECT_GT(faces, 10);
	EXPECT_LT(faces, touching - 10);
}
