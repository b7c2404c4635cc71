// Unit tests of poly-super-ellipsoids (eight octant pieces with their own half-lengths, Zhao & Zhao 2019) and of the
// guarantee that an ordinary super-ellipsoid gives bit for bit the results it gave before they were added.
#include "BoundaryContact.hpp"
#include "ContactHertzRadii.hpp"
#include "ContactRejection.hpp"
#include "PairContact.hpp"
#include "SurfaceMesh.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>

using namespace sqmath;

namespace {

double uniform(std::mt19937& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

Vec3 randomUnit(std::mt19937& rng)
{
	std::normal_distribution<double> normal;
	return Vec3(normal(rng), normal(rng), normal(rng)).normalized();
}

Quat randomRotation(std::mt19937& rng)
{
	std::normal_distribution<double> normal;
	return Quat(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
}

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
// a different libm may change them, and then the comparison is to be recorded anew from that code).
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
	                                                                        { "triangle", 0xf95e3a0c7ca1d5dfull },
	                                                                        { "box", 0x5b5ee0f2d41e1285ull },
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

} // namespace
