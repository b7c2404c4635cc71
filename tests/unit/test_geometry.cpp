// Unit tests of SuperellipsoidGeometry against independent references: closed forms (sphere, ellipsoid, l_p balls via
// Dirichlet integrals), Monte Carlo integration, finite differences of Barr's formula written out directly, and dense
// sampling of the surface.
#include "SuperellipsoidGeometry.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

using namespace sqmath;

namespace {

const double pi = std::acos(-1.0);

ShapeParams shape(double a, double b, double c, double s1, double s2) { return { Vec3(a, b, c), s1, s2 }; }

// A spread of valid shapes: sphere, ellipsoid, mixed indices, near-box, and millimetre size.
std::vector<ShapeParams> testShapes()
{
	return { shape(1, 1, 1, 2, 2),   shape(2, 1, 0.7, 2, 2),          shape(2, 1, 0.7, 3, 5), shape(1, 1, 1, 10, 10), shape(0.5, 1.5, 1, 2, 6),
		 shape(1, 2, 0.5, 7, 2), shape(3e-3, 1e-3, 2e-3, 4, 2.5), shape(2, 1, 0.7, 4, 4), shape(0.7, 2, 1, 8, 8), shape(1, 0.6, 2, 2.5, 2.5) };
}

// Barr's formula written out directly (the reference the library is checked against): F + 1, kept apart from F to
// avoid the cancellation of "- 1 + 1" deep inside the shape.
double referenceFPlusOne(const ShapeParams& p, const Vec3& x)
{
	const Vec3& h = p.halfLengths;
	return std::pow(std::pow(std::abs(x[0] / h[0]), p.s2) + std::pow(std::abs(x[1] / h[1]), p.s2), p.s1 / p.s2) + std::pow(std::abs(x[2] / h[2]), p.s1);
}

double referenceF(const ShapeParams& p, const Vec3& x) { return referenceFPlusOne(p, x) - 1; }

double referencePsi(const ShapeParams& p, const Vec3& x) { return std::pow(referenceFPlusOne(p, x), 2 / p.s1) - 1; }

Vec3 finiteDifferenceGradient(const std::function<double(const Vec3&)>& f, const Vec3& x, double h)
{
	Vec3 g;
	for (int i = 0; i < 3; ++i) {
		const Vec3 dx = h * Vec3::Unit(i);
		g[i]          = (f(x + dx) - f(x - dx)) / (2 * h);
	}
	return g;
}

Mat3 finiteDifferenceJacobian(const std::function<Vec3(const Vec3&)>& f, const Vec3& x, double h)
{
	Mat3 J;
	for (int i = 0; i < 3; ++i) {
		const Vec3 dx = h * Vec3::Unit(i);
		J.col(i)      = (f(x + dx) - f(x - dx)) / (2 * h);
	}
	return J;
}

// Surface point on the ray through direction v (in scaled coordinates), from the reference formula.
Vec3 referenceSurfacePointAlong(const ShapeParams& p, const Vec3& v)
{
	const Vec3   x = v.cwiseProduct(p.halfLengths);
	const double G = std::pow(referenceFPlusOne(p, x), 1 / p.s1);
	return x / G;
}

std::vector<Vec3> randomSurfacePoints(const ShapeParams& p, int count, unsigned seed)
{
	std::mt19937                     rng(seed);
	std::normal_distribution<double> normal;
	std::vector<Vec3>                points;
	for (int i = 0; i < count; ++i)
		points.push_back(referenceSurfacePointAlong(p, Vec3(normal(rng), normal(rng), normal(rng))));
	return points;
}

// Points inside, outside and near the surface, some very close to the coordinate planes and the z-axis.
std::vector<Vec3> randomProbePoints(const ShapeParams& p, int count, unsigned seed)
{
	std::mt19937                           rng(seed);
	std::uniform_real_distribution<double> uniform(-1.5, 1.5);
	std::vector<Vec3>                      points;
	for (int i = 0; i < count; ++i) {
		Vec3 u(uniform(rng), uniform(rng), uniform(rng));
		if (i % 4 == 1) u[i % 3] = 1e-3 * uniform(rng);
		if (i % 4 == 2) u.head<2>() *= 1e-3;
		if (u.norm() < 0.2) u *= 0.2 / u.norm();
		points.push_back(u.cwiseProduct(p.halfLengths));
	}
	return points;
}

Quat randomRotation(std::mt19937& rng)
{
	std::normal_distribution<double> normal;
	return Quat(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
}

// Finite-difference step: small against the shape, and against the distance to the nearest coordinate plane, where
// the higher derivatives of |x|^s grow.
double finiteDifferenceStep(const ShapeParams& p, const Vec3& x) { return std::min(1e-7 * p.halfLengths.maxCoeff(), 1e-3 * x.cwiseAbs().minCoeff()); }

double parallelism(const Vec3& u, const Vec3& v) { return u.normalized().dot(v.normalized()); }

// ------------------------------------------------------------------ validation

TEST(Validation, AcceptsSupportedRangeIncludingBounds)
{
	EXPECT_EQ(validationError(Vec3(1, 2, 3), 2, 10), "");
	EXPECT_EQ(validationError(Vec3(1e-4, 1, 1), 10, 2), "");
	EXPECT_EQ(validationError(Vec3(1, 1, 1), 3.5, 7.25), "");
}

TEST(Validation, RejectsEachBadInputKindWithMessage)
{
	const auto expectMessage = [](const std::string& message, const std::vector<std::string>& parts) {
		EXPECT_FALSE(message.empty());
		for (const std::string& part : parts)
			EXPECT_NE(message.find(part), std::string::npos) << message << " lacks " << part;
	};
	const double nan = std::nan(""), inf = INFINITY;
	expectMessage(validationError(Vec3(0, 1, 1), 2, 2), { "a", "0", "> 0" });
	expectMessage(validationError(Vec3(1, -2, 1), 2, 2), { "b", "-2" });
	expectMessage(validationError(Vec3(1, 1, nan), 2, 2), { "c", "finite" });
	expectMessage(validationError(Vec3(1, 1, inf), 2, 2), { "c", "finite" });
	expectMessage(validationError(Vec3(1, 1, 1), nan, 2), { "s1", "finite", "[2, 10]" });
	expectMessage(validationError(Vec3(1, 1, 1), 2, inf), { "s2", "finite", "[2, 10]" });
	expectMessage(validationError(Vec3(1, 1, 1), 0.5, 2), { "s1", "0.5", "non-convex", "[2, 10]" });
	expectMessage(validationError(Vec3(1, 1, 1), 2, 1.5), { "s2", "1.5", "convex", "Newton", "[2, 10]" });
	expectMessage(validationError(Vec3(1, 1, 1), 12, 2), { "s1", "12", "[2, 10]" });
	expectMessage(validationError(Vec3(1, 1, 1), 2, 10.001), { "s2", "10.001" });
	EXPECT_EQ(validationError(Vec3(1, 1, 1), 1.5, 2).find("non-convex"), std::string::npos);
}

// ------------------------------------------------------------------ volume and inertia

TEST(MassProperties, SphereClosedForm)
{
	const double      r = 0.3, rho = 2500;
	const ShapeParams p = shape(r, r, r, 2, 2);
	const double      m = rho * 4.0 / 3 * pi * r * r * r;
	EXPECT_NEAR(volume(p), 4.0 / 3 * pi * r * r * r, 1e-13);
	const Vec3 I = principalInertia(p, rho);
	for (int i = 0; i < 3; ++i)
		EXPECT_NEAR(I[i], 0.4 * m * r * r, 1e-12 * m * r * r);
}

TEST(MassProperties, EllipsoidClosedForm)
{
	const double      a = 2, b = 1, c = 0.7, rho = 3;
	const ShapeParams p = shape(a, b, c, 2, 2);
	const double      m = rho * 4.0 / 3 * pi * a * b * c;
	EXPECT_NEAR(volume(p), 4.0 / 3 * pi * a * b * c, 1e-12);
	const Vec3 I = principalInertia(p, rho);
	EXPECT_NEAR(I[0], m * (b * b + c * c) / 5, 1e-12 * m);
	EXPECT_NEAR(I[1], m * (a * a + c * c) / 5, 1e-12 * m);
	EXPECT_NEAR(I[2], m * (a * a + b * b) / 5, 1e-12 * m);
}

// For s1 = s2 = p the shape is the l_p ball; Dirichlet's integral gives its volume and second moments:
// int_{sum |x_i|^p <= 1} prod |x_i|^(alpha_i - 1) = 2^3 prod Gamma(alpha_i/p) / (p^3 Gamma(1 + sum alpha_i / p)).
double dirichletIntegral(double p, const Vec3& alpha)
{
	return 8 * std::tgamma(alpha[0] / p) * std::tgamma(alpha[1] / p) * std::tgamma(alpha[2] / p) / (p * p * p * std::tgamma(1 + alpha.sum() / p));
}

TEST(MassProperties, EqualIndicesMatchLpBallDirichletIntegrals)
{
	const double a = 1.3, b = 0.8, c = 0.5, rho = 7;
	for (double s : { 2.0, 3.0, 4.5, 10.0, 50.0 }) {
		const ShapeParams p   = shape(a, b, c, s, s);
		const double      abc = a * b * c;
		const double      V   = abc * dirichletIntegral(s, Vec3(1, 1, 1));
		EXPECT_NEAR(volume(p), V, 1e-11 * V) << "s = " << s;
		const double xx = rho * abc * a * a * dirichletIntegral(s, Vec3(3, 1, 1)); // rho int x^2
		const double yy = rho * abc * b * b * dirichletIntegral(s, Vec3(1, 3, 1));
		const double zz = rho * abc * c * c * dirichletIntegral(s, Vec3(1, 1, 3));
		const Vec3   I  = principalInertia(p, rho);
		EXPECT_NEAR(I[0], yy + zz, 1e-10 * I[0]) << "s = " << s;
		EXPECT_NEAR(I[1], xx + zz, 1e-10 * I[1]) << "s = " << s;
		EXPECT_NEAR(I[2], xx + yy, 1e-10 * I[2]) << "s = " << s;
	}
}

TEST(MassProperties, LargeIndicesTendToBoxCylinderAndSquarePrism)
{
	const double a = 1.5, b = 1, c = 0.4, abc = a * b * c;
	// Box 8abc: the gap shrinks with s; at s = 10 the l_10 ball still misses 4 % (Dirichlet: Gamma(1.1)^3 / Gamma(1.3)).
	double previousGap = 1;
	for (double s : { 4.0, 10.0, 100.0, 1000.0 }) {
		const double gap = 1 - volume(shape(a, b, c, s, s)) / (8 * abc);
		EXPECT_LT(gap, previousGap);
		EXPECT_GT(gap, 0);
		previousGap = gap;
	}
	EXPECT_NEAR(volume(shape(a, b, c, 10, 10)) / (8 * abc), 0.9594045, 1e-6);
	EXPECT_LT(previousGap, 3e-3);
	// s1 -> inf, s2 = 2: elliptic cylinder 2 pi abc.  s1 = 2, s2 -> inf: {max(|x|,|y|)^2 + z^2 <= 1}, volume 16/3 abc.
	EXPECT_NEAR(volume(shape(a, b, c, 1e4, 2)) / (2 * pi * abc), 1, 1e-3);
	EXPECT_NEAR(volume(shape(a, b, c, 2, 1e4)) / (16.0 / 3 * abc), 1, 1e-3);
	// Cylinder inertia about z: m (a^2 + b^2) / 4.
	const double m = 2 * pi * abc;
	EXPECT_NEAR(principalInertia(shape(a, b, c, 1e4, 2), 1)[2] / (m * (a * a + b * b) / 4), 1, 2e-3);
}

TEST(MassProperties, MonteCarloVolumeAndMomentsForMixedIndices)
{
	for (const ShapeParams& p : { shape(2, 1, 0.7, 3, 5), shape(0.6, 1.1, 1.4, 8, 2.5), shape(1, 0.5, 2, 2, 9) }) {
		constexpr int                          samples = 2000000;
		std::mt19937                           rng(12345);
		std::uniform_real_distribution<double> unit(-1, 1);
		const double                           boxVolume = 8 * p.halfLengths.prod();
		// Estimators per sample: box * indicator, box * indicator * (y^2 + z^2), ...: mean and standard error.
		Eigen::Vector4d sum = Eigen::Vector4d::Zero(), sumSq = Eigen::Vector4d::Zero();
		for (int i = 0; i < samples; ++i) {
			const Vec3 x = Vec3(unit(rng), unit(rng), unit(rng)).cwiseProduct(p.halfLengths);
			if (referenceF(p, x) >= 0) continue;
			const Vec3            x2 = x.cwiseAbs2();
			const Eigen::Vector4d v  = boxVolume * Eigen::Vector4d(1, x2[1] + x2[2], x2[0] + x2[2], x2[0] + x2[1]);
			sum += v;
			sumSq += v.cwiseAbs2();
		}
		const Eigen::Vector4d mean   = sum / samples;
		const Eigen::Vector4d stdErr = ((sumSq / samples - mean.cwiseAbs2()) / samples).cwiseSqrt();
		const Vec3            I      = principalInertia(p, 1);
		const Eigen::Vector4d computed(volume(p), I[0], I[1], I[2]);
		for (int k = 0; k < 4; ++k)
			EXPECT_NEAR(computed[k], mean[k], 5 * stdErr[k]) << "quantity " << k << " s1=" << p.s1;
	}
}

// ------------------------------------------------------------------ function values and derivatives

TEST(Potential, ValuesMatchBarrFormulaAndGaugeIsHomogeneous)
{
	for (const ShapeParams& p : testShapes())
		for (const Vec3& x : randomProbePoints(p, 200, 1)) {
			EXPECT_NEAR(insideOutside(p, x), referenceF(p, x), 1e-12 * (1 + std::abs(referenceF(p, x))));
			EXPECT_NEAR(scaledPotential(p, x).value, referencePsi(p, x), 1e-12 * (1 + std::abs(referencePsi(p, x))));
			EXPECT_NEAR(gauge(p, 3.7 * x), 3.7 * gauge(p, x), 1e-13 * gauge(p, x));
		}
}

TEST(Potential, EllipsoidPotentialIsTheQuadraticForm)
{
	const ShapeParams p = shape(2, 1, 0.7, 2, 2);
	const Vec3        x(0.3, -0.8, 0.25);
	const Potential   psi = scaledPotential(p, x);
	const Vec3        invH2(1 / 4.0, 1.0, 1 / 0.49);
	EXPECT_NEAR(psi.value, x.cwiseAbs2().dot(invH2) - 1, 1e-15);
	EXPECT_LT((psi.gradient - 2 * x.cwiseProduct(invH2)).norm(), 1e-14);
	EXPECT_LT((psi.hessian - Mat3((2 * invH2).asDiagonal())).norm(), 1e-14);
}

TEST(Potential, GradientsMatchFiniteDifferencesOfBarrFormula)
{
	for (const ShapeParams& p : testShapes()) {
		for (const Vec3& x : randomProbePoints(p, 300, 2)) {
			const double h    = finiteDifferenceStep(p, x);
			const Vec3   gF   = finiteDifferenceGradient([&](const Vec3& y) { return referenceF(p, y); }, x, h);
			const Vec3   gPsi = finiteDifferenceGradient([&](const Vec3& y) { return referencePsi(p, y); }, x, h);
			EXPECT_LT((insideOutsideGradient(p, x) - gF).norm(), 1e-6 * (1 + gF.norm())) << x.transpose();
			EXPECT_LT((scaledPotential(p, x).gradient - gPsi).norm(), 1e-6 * gPsi.norm()) << x.transpose();
		}
	}
}

TEST(Potential, HessianMatchesFiniteDifferencesOfGradient)
{
	for (const ShapeParams& p : testShapes()) {
		for (const Vec3& x : randomProbePoints(p, 300, 3)) {
			const double h  = finiteDifferenceStep(p, x);
			const Mat3   H  = scaledPotential(p, x).hessian;
			const Mat3   fd = finiteDifferenceJacobian([&](const Vec3& y) { return scaledPotential(p, y).gradient; }, x, h);
			EXPECT_LT((H - fd).norm(), 1e-5 * H.norm()) << "s1=" << p.s1 << " s2=" << p.s2 << " x=" << x.transpose();
			EXPECT_LT((H - H.transpose()).norm(), 1e-12 * H.norm());
		}
	}
}

TEST(Potential, HessianOfPsiMatchesSecondDifferencesOfBarrFormula)
{
	// Independent of the analytic gradient: second differences of the reference psi (looser, h^2 + eps/h^2 error).
	for (const ShapeParams& p : testShapes()) {
		const double h = 1e-4 * p.halfLengths.minCoeff();
		for (const Vec3& x : randomSurfacePoints(p, 50, 4)) {
			if (x.cwiseQuotient(p.halfLengths).cwiseAbs().minCoeff() < 0.05) continue; // keep the stencil off the planes
			const auto f = [&](const Vec3& y) { return referencePsi(p, y); };
			Mat3       fd;
			for (int i = 0; i < 3; ++i)
				for (int j = 0; j < 3; ++j) {
					const Vec3 di = h * Vec3::Unit(i), dj = h * Vec3::Unit(j);
					fd(i, j) = (f(x + di + dj) - f(x + di - dj) - f(x - di + dj) + f(x - di - dj)) / (4 * h * h);
				}
			const Mat3 H = scaledPotential(p, x).hessian;
			EXPECT_LT((H - fd).norm(), 1e-4 * H.norm()) << "s1=" << p.s1 << " s2=" << p.s2 << " x=" << x.transpose();
		}
	}
}

TEST(Potential, FiniteAndContinuousOnCoordinatePlanesAndAxes)
{
	for (const ShapeParams& p : testShapes()) {
		const Vec3 h = p.halfLengths;
		// On a plane / axis versus a hair off it. The z-axis Hessian is direction-dependent when s1 = 2 < s2.
		const bool                               zAxisHessianContinuous = p.s1 > 2 || p.s2 == 2;
		const std::vector<std::pair<Vec3, Vec3>> pairs {
			{ Vec3(0, 0.5 * h[1], 0.6 * h[2]), Vec3(1e-9 * h[0], 0.5 * h[1], 0.6 * h[2]) },
			{ Vec3(0.4 * h[0], 0, 0.7 * h[2]), Vec3(0.4 * h[0], -1e-9 * h[1], 0.7 * h[2]) },
			{ Vec3(0.4 * h[0], 0.3 * h[1], 0), Vec3(0.4 * h[0], 0.3 * h[1], 1e-9 * h[2]) },
			{ Vec3(0.9 * h[0], 0, 0), Vec3(0.9 * h[0], 1e-9 * h[1], -1e-9 * h[2]) },
			{ Vec3(0, 0, 0.9 * h[2]), Vec3(1e-9 * h[0], 1e-9 * h[1], 0.9 * h[2]) },
		};
		for (std::size_t k = 0; k < pairs.size(); ++k) {
			const Potential on = scaledPotential(p, pairs[k].first), off = scaledPotential(p, pairs[k].second);
			ASSERT_TRUE(std::isfinite(on.value) && on.gradient.allFinite() && on.hessian.allFinite()) << k;
			EXPECT_TRUE(insideOutsideGradient(p, pairs[k].first).allFinite());
			EXPECT_LT((on.gradient - off.gradient).norm(), 1e-6 * on.gradient.norm()) << k;
			if (k < 4 || zAxisHessianContinuous) {
				EXPECT_LT((on.hessian - off.hessian).norm(), 1e-3 * on.hessian.norm()) << "s1=" << p.s1 << " s2=" << p.s2 << " k=" << k;
			}
		}
		const Potential centre = scaledPotential(p, Vec3::Zero());
		EXPECT_EQ(centre.value, -1);
		EXPECT_TRUE(centre.gradient.isZero());
		EXPECT_LT((centre.hessian - Mat3((2 * h.cwiseAbs2().cwiseInverse()).asDiagonal())).norm(), 1e-12 * centre.hessian.norm())
		        << "documented convention at the centre: the ellipsoid's Hessian";
		EXPECT_TRUE(insideOutsideGradient(p, Vec3::Zero()).isZero());
	}
}

TEST(Potential, OutwardNormalIsUnitAndAlongGradient)
{
	for (const ShapeParams& p : testShapes())
		for (const Vec3& x : randomProbePoints(p, 200, 5)) {
			const Vec3 n = outwardNormal(p, x);
			EXPECT_NEAR(n.norm(), 1, 1e-14);
			EXPECT_NEAR(parallelism(n, insideOutsideGradient(p, x)), 1, 1e-14);
			EXPECT_GT(n.dot(x), 0); // convex, star-shaped about the centre
		}
}

// ------------------------------------------------------------------ support points

TEST(SupportPoint, OnSurfaceNormalAlongDirectionAndMaximal)
{
	for (const ShapeParams& p : testShapes()) {
		const std::vector<Vec3>          surface = randomSurfacePoints(p, 20000, 6);
		std::vector<Vec3>                dirs { Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(1, -1, 0), Vec3(0, 2, 3), Vec3(-1, 0, 1e-12) };
		std::mt19937                     rng(7);
		std::normal_distribution<double> normal;
		for (int i = 0; i < 100; ++i)
			dirs.emplace_back(normal(rng), normal(rng), normal(rng));
		for (const Vec3& d : dirs) {
			const Vec3 s = supportPoint(p, 5.0 * d);
			EXPECT_LT(std::abs(referenceF(p, s)), 1e-10) << d.transpose();
			EXPECT_NEAR(parallelism(outwardNormal(p, s), d), 1, 1e-10) << d.transpose();
			double best = -INFINITY;
			for (const Vec3& y : surface)
				best = std::max(best, d.dot(y));
			EXPECT_GE(d.dot(s), best - 1e-12 * p.halfLengths.maxCoeff()) << d.transpose();
			EXPECT_NEAR(supportValue(p, 5.0 * d), 5.0 * d.dot(s), 1e-13 * d.norm() * p.halfLengths.maxCoeff()) << d.transpose();
		}
	}
}

TEST(SupportPoint, AxisDirectionsAndSphereClosedForm)
{
	const ShapeParams p = shape(2, 1, 0.7, 3, 5);
	EXPECT_LT((supportPoint(p, Vec3(3, 0, 0)) - Vec3(2, 0, 0)).norm(), 1e-15);
	EXPECT_LT((supportPoint(p, Vec3(0, -1, 0)) - Vec3(0, -1, 0)).norm(), 1e-15);
	EXPECT_LT((supportPoint(p, Vec3(0, 0, -1)) - Vec3(0, 0, -0.7)).norm(), 1e-15);
	const Vec3 zeroDir = supportPoint(p, Vec3::Zero());
	EXPECT_TRUE(zeroDir.allFinite());
	EXPECT_LT(std::abs(referenceF(p, zeroDir)), 1e-12);
	const ShapeParams sphere = shape(0.3, 0.3, 0.3, 2, 2);
	const Vec3        d(1, -2, 0.5);
	EXPECT_LT((supportPoint(sphere, d) - 0.3 * d.normalized()).norm(), 1e-15);
}

// ------------------------------------------------------------------ AABB and bounding sphere

TEST(Aabb, EllipsoidClosedForm)
{
	// Rotated ellipsoid: half-extent along global k is sqrt(sum_j (R_kj h_j)^2).
	const ShapeParams p       = shape(2, 1, 0.7, 2, 2);
	const Quat        q       = Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, -0.5).normalized()));
	const Mat3        R       = q.toRotationMatrix();
	const Vec3        extents = aabbHalfExtents(p, q);
	for (int k = 0; k < 3; ++k)
		EXPECT_NEAR(extents[k], R.row(k).transpose().cwiseProduct(p.halfLengths).norm(), 1e-14);
}

TEST(Aabb, SupportValuesAlongShearedDirections)
{
	// Rows of a sheared cell's inverse shear (not unit, not orthogonal): for an ellipsoid h(d) = |A R^T d|; for all test
	// shapes h(d) bounds d . x over dense surface samples, tightly.
	Mat3 unshear;
	unshear << 1, -0.4, 0.1, 0, 1.2, -0.3, 0.05, 0, 0.9;
	const Quat        q = Quat(Eigen::AngleAxisd(1.1, Vec3(-0.3, 1, 0.4).normalized()));
	const Mat3        R = q.toRotationMatrix();
	const ShapeParams e = shape(2, 1, 0.7, 2, 2);
	const Vec3        h = supportValues(e, q, unshear);
	for (int k = 0; k < 3; ++k)
		EXPECT_NEAR(h[k], (R.transpose() * unshear.row(k).transpose()).cwiseProduct(e.halfLengths).norm(), 1e-14);
	for (const ShapeParams& p : testShapes()) {
		const Vec3 values = supportValues(p, q, unshear);
		Vec3       best   = Vec3::Constant(-1e300);
		for (const Vec3& y : randomSurfacePoints(p, 50000, 5))
			best = best.cwiseMax(unshear * (R * y));
		for (int k = 0; k < 3; ++k) {
			EXPECT_GE(values[k], best[k] - 1e-12 * p.halfLengths.maxCoeff());
			EXPECT_LT(values[k], best[k] * (1 + 2e-3)) << "not tight, s1=" << p.s1 << " k=" << k;
		}
	}
}

TEST(Aabb, ContainsAndTouchesDenseSamplesUnderRandomRotations)
{
	std::mt19937 rng(8);
	for (const ShapeParams& p : testShapes()) {
		const std::vector<Vec3> surface = randomSurfacePoints(p, 50000, 9);
		for (int trial = 0; trial < 5; ++trial) {
			const Quat q       = randomRotation(rng);
			const Mat3 R       = q.toRotationMatrix();
			const Vec3 extents = aabbHalfExtents(p, q);
			Vec3       maxAbs  = Vec3::Zero();
			for (const Vec3& y : surface)
				maxAbs = maxAbs.cwiseMax((R * y).cwiseAbs());
			const double scale = p.halfLengths.maxCoeff();
			for (int k = 0; k < 3; ++k) {
				EXPECT_GE(extents[k], maxAbs[k] - 1e-12 * scale);
				EXPECT_LT(extents[k], maxAbs[k] * (1 + 2e-3)) << "not tight, s1=" << p.s1 << " k=" << k;
				// the extent is reached by a surface point on both sides
				const Vec3 touch = supportPoint(p, R.row(k).transpose());
				EXPECT_LT(std::abs(referenceF(p, touch)), 1e-10);
				EXPECT_NEAR((R * touch)[k], extents[k], 1e-12 * scale);
				EXPECT_NEAR((R * supportPoint(p, -R.row(k).transpose()))[k], -extents[k], 1e-12 * scale);
			}
		}
	}
}

// Max |x| by zooming grids over the octant in spherical angles of the scaled direction (a parametrisation different
// from Barr's angles used by the library).
double zoomedMaxRadius(const ShapeParams& p)
{
	const auto radiusAt = [&p](double theta, double phi) {
		return referenceSurfacePointAlong(p, Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta))).norm();
	};
	double lo0 = 0, hi0 = pi / 2, lo1 = 0, hi1 = pi / 2, best = 0;
	for (int level = 0; level < 8; ++level) {
		constexpr int n  = 120;
		double        bt = 0, bp = 0;
		for (int i = 0; i <= n; ++i)
			for (int j = 0; j <= n; ++j) {
				const double t = lo0 + (hi0 - lo0) * i / n, ph = lo1 + (hi1 - lo1) * j / n, r = radiusAt(t, ph);
				if (r > best) {
					best = r;
					bt   = t;
					bp   = ph;
				}
			}
		const double w0 = 4 * (hi0 - lo0) / n, w1 = 4 * (hi1 - lo1) / n;
		if (bt == 0 && bp == 0 && level > 0) continue;
		lo0 = std::max(0.0, bt - w0);
		hi0 = std::min(pi / 2, bt + w0);
		lo1 = std::max(0.0, bp - w1);
		hi1 = std::min(pi / 2, bp + w1);
	}
	return best;
}

TEST(BoundingRadius, ClosedFormsEllipsoidAndLpBallCorner)
{
	EXPECT_NEAR(boundingRadius(shape(2, 1, 0.7, 2, 2)), 2, 1e-8);
	EXPECT_NEAR(boundingRadius(shape(0.5, 0.5, 0.5, 2, 2)), 0.5, 1e-9);
	// l_p ball, p > 2: farthest points are the corners (t, t, t), 3 t^p = 1.
	for (double s : { 3.0, 10.0 })
		EXPECT_NEAR(boundingRadius(shape(1, 1, 1, s, s)), std::sqrt(3.0) * std::pow(3, -1 / s), 1e-8);
}

TEST(BoundingRadius, NeverBelowSamplesAndTightAgainstZoomedSearch)
{
	std::vector<ShapeParams> shapes = testShapes();
	shapes.push_back(shape(2, 1, 1, 2, 3));    // maximum off the axes in the x-y plane
	shapes.push_back(shape(1, 1, 3, 2.2, 10)); // long along z, square-ish section
	shapes.push_back(shape(1, 1.02, 0.3, 9, 9));
	for (const ShapeParams& p : shapes) {
		const double R = boundingRadius(p);
		for (const Vec3& y : randomSurfacePoints(p, 30000, 10))
			ASSERT_GE(R, y.norm()) << "s1=" << p.s1;
		const double reference = zoomedMaxRadius(p);
		EXPECT_GE(R, reference) << "s1=" << p.s1 << " s2=" << p.s2;
		EXPECT_LT(R, reference * (1 + 1e-6)) << "s1=" << p.s1 << " s2=" << p.s2;
	}
}

// ------------------------------------------------------------------ curvature

// Two orthonormal tangents at the surface point x.
Mat32 tangentsAt(const ShapeParams& p, const Vec3& x)
{
	const Vec3 n = outwardNormal(p, x), t1 = n.unitOrthogonal();
	Mat32      t;
	t << t1, n.cross(t1);
	return t;
}

TEST(Curvature, SpherePrincipalCurvaturesAreInverseRadius)
{
	const double      r = 0.25;
	const ShapeParams p = shape(r, r, r, 2, 2);
	const Vec3        x = r * Vec3(1, -2, 2).normalized();
	const Mat2        K = curvatureAlong(p, x, tangentsAt(p, x));
	EXPECT_LT((K - Mat2::Identity() / r).norm(), 1e-12);
	// directions off the tangent plane are projected on it: the normal itself sees no curvature
	Mat32 offPlane;
	offPlane << x.normalized(), tangentsAt(p, x).col(0);
	EXPECT_NEAR(curvatureAlong(p, x, offPlane)(0, 0), 0, 1e-12);
	EXPECT_NEAR(curvatureAlong(p, x, offPlane)(1, 1), 1 / r, 1e-12);
}

TEST(Curvature, EllipsoidAtAxisPolesClosedForm)
{
	const double      a = 2, b = 1, c = 0.7;
	const ShapeParams p = shape(a, b, c, 2, 2);
	Mat32             yz, xy;
	yz << 0, 0, 1, 0, 0, 1;
	xy << 1, 0, 0, 1, 0, 0;
	const Mat2 atA = curvatureAlong(p, Vec3(a, 0, 0), yz);
	EXPECT_NEAR(atA(0, 0), a / (b * b), 1e-12);
	EXPECT_NEAR(atA(1, 1), a / (c * c), 1e-12);
	EXPECT_NEAR(atA(0, 1), 0, 1e-12);
	const Mat2 atC = curvatureAlong(p, Vec3(0, 0, -c), xy);
	EXPECT_NEAR(atC(0, 0), c / (a * a), 1e-12);
	EXPECT_NEAR(atC(1, 1), c / (b * b), 1e-12);
}

TEST(Curvature, AtTheZAxisPoleFromAxisSections)
{
	// The sections y = 0 and x = 0 through the pole (0, 0, c) are the curves |x/a|^s1 + |z/c|^s1 = 1 (resp. y, b):
	// curvature c/a^2 (resp. c/b^2) for s1 = 2, whatever s2; flat for s1 > 2.
	const double a = 0.8, b = 1.3, c = 0.6;
	Mat32        xy;
	xy << 1, 0, 0, 1, 0, 0;
	for (double s2 : { 2.0, 3.0, 6.0 }) {
		const Mat2 K = curvatureAlong(shape(a, b, c, 2, s2), Vec3(0, 0, c), xy);
		EXPECT_NEAR(K(0, 0), c / (a * a), 1e-12) << "s2=" << s2;
		EXPECT_NEAR(K(1, 1), c / (b * b), 1e-12) << "s2=" << s2;
		EXPECT_NEAR(K(0, 1), 0, 1e-12);
		EXPECT_LT(curvatureAlong(shape(a, b, c, 3, s2), Vec3(0, 0, -c), xy).norm(), 1e-12);
	}
}

// Normal curvature along a tangent t at x (Meusnier): -w''(0) of the normal section x + h t + w(h) n on the surface,
// with w(h) found by bisection on the reference formula.
double sectionCurvature(const ShapeParams& p, const Vec3& x, const Vec3& n, const Vec3& t, double h)
{
	const auto offset = [&](double along) {
		double lo = -0.5 * p.halfLengths.maxCoeff(), hi = 0.5 * p.halfLengths.maxCoeff();
		for (int i = 0; i < 200; ++i) {
			const double mid                                       = 0.5 * (lo + hi);
			(referenceF(p, x + along * t + mid * n) < 0 ? lo : hi) = mid;
		}
		return 0.5 * (lo + hi);
	};
	return -(offset(h) - 2 * offset(0) + offset(-h)) / (h * h);
}

TEST(Curvature, NormalCurvaturesMatchNormalSections)
{
	for (const ShapeParams& p : testShapes()) {
		const double scale = p.halfLengths.minCoeff();
		for (const Vec3& x : randomSurfacePoints(p, 20, 11)) {
			if (x.cwiseQuotient(p.halfLengths).cwiseAbs().minCoeff() < 0.05) continue;
			const Mat32 tangents = tangentsAt(p, x);
			const Mat2  K        = curvatureAlong(p, x, tangents);
			const Vec3  n        = outwardNormal(p, x);
			EXPECT_LT(std::abs(K(0, 1) - K(1, 0)), 1e-12 * K.norm());
			for (const Vec2& along : { Vec2(1, 0), Vec2(0, 1), Vec2(Vec2(1, 1).normalized()) }) {
				const double kappa = sectionCurvature(p, x, n, tangents * along, 1e-3 * scale);
				EXPECT_NEAR(along.dot(K * along), kappa, 2e-3 * K.norm()) << "s1=" << p.s1 << " s2=" << p.s2 << " x=" << x.transpose();
			}
			Eigen::SelfAdjointEigenSolver<Mat2> eig(K);
			EXPECT_GE(eig.eigenvalues()[0], -1e-10 * K.norm()); // convex: non-negative principal curvatures
		}
	}
}

// ------------------------------------------------------------------ parametric surface

TEST(SurfacePoint, OnSurfaceAndAtExpectedPoles)
{
	std::mt19937                           rng(12);
	std::uniform_real_distribution<double> eta(-pi / 2, pi / 2), omega(-pi, pi);
	for (const ShapeParams& p : testShapes()) {
		for (int i = 0; i < 500; ++i)
			EXPECT_LT(std::abs(referenceF(p, surfacePoint(p, eta(rng), omega(rng)))), 1e-12);
		const Vec3& h = p.halfLengths;
		EXPECT_LT((surfacePoint(p, 0, 0) - Vec3(h[0], 0, 0)).norm(), 1e-15);
		EXPECT_LT((surfacePoint(p, 0, pi / 2) - Vec3(0, h[1], 0)).norm(), 1e-3 * h[1]); // cos(pi/2) != 0 in floating point
		EXPECT_NEAR(surfacePoint(p, -pi / 2, 0.3)[2], -h[2], 1e-15);
		EXPECT_GT(surfacePoint(p, 0.2, 2.0)[1], 0); // octant signs follow the angles
		EXPECT_LT(surfacePoint(p, 0.2, 2.0)[0], 0);
	}
}

} // namespace
