// Geometry of one super-ellipsoid. Everything is written on the nested norm
//   G(u) = || ( ||(u1, u2)||_s2 , u3 ) ||_s1 ,  u = (y1/a, y2/b, y3/c),  y = x - octantOrigin,
// whose unit sphere is the shape, a, b, c being the half-lengths of y's octant (a poly-super-ellipsoid's pieces). Working with ratios |u_i| / norm (all in [0, 1]) keeps the formulas free of
// overflow, 0 * inf and 0 / 0 on the coordinate planes and the z-axis.
#include "SuperellipsoidGeometry.hpp"
#include "ContactInternals.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace sqmath {

namespace {

	// ---------------------------------------------------------------- validation

	std::string halfLengthError(const char* name, double value)
	{
		if (std::isfinite(value) && value > 0) return "";
		std::ostringstream out;
		out << "half-length " << name << " = " << value << " must be finite and > 0";
		return out.str();
	}

	std::string shapeIndexError(const char* name, double value)
	{
		std::ostringstream out;
		out << "shape index " << name << " = " << value;
		if (!std::isfinite(value)) out << " is not finite";
		else if (value < 1)
			out << " < 1 gives a non-convex shape";
		else if (value < minShapeIndex)
			out << " gives a convex shape with unbounded edge curvature, which the Newton contact solver cannot handle";
		else if (value > maxShapeIndex)
			out << " is too box-like (curvature too concentrated for the contact solver)";
		else
			return "";
		out << "; supported range [" << minShapeIndex << ", " << maxShapeIndex << "]";
		return out.str();
	}

	// ---------------------------------------------------------------- powers with integer-index fast paths

	// t^(s-2) for t in [0, 1]: a product for integer s (the common indices 3 to 10), which is several times faster than pow.
	double powIndexMinus2(double t, double s)
	{
		const double n = s - 2;
		if (n != std::floor(n)) return std::pow(t, n);
		double r = 1;
		for (int i = 0; i < int(n); ++i)
			r *= t;
		return r;
	}

	// x^(1/s) for x in [1, 3]: square and cube roots where s allows it.
	double rootIndex(double x, double s)
	{
		if (s == 2) return std::sqrt(x);
		if (s == 4) return std::sqrt(std::sqrt(x));
		if (s == 8) return std::sqrt(std::sqrt(std::sqrt(x)));
		if (s == 3) return std::cbrt(x);
		if (s == 6) return std::sqrt(std::cbrt(x));
		return std::pow(x, 1 / s);
	}

	// ---------------------------------------------------------------- 2-component p-norm with derivatives

	// N = ||(v1, v2)||_s, gradient w_i = sgn(v_i) (|v_i|/N)^(s-1), and d_i = (|v_i|/N)^(s-2), so that the Hessian is
	// (s-1)/N (diag(d) - w w^T). All zero for v = 0 (the caller handles that case).
	struct NormParts {
		double norm { 0 };
		Vec2   grad { 0, 0 };
		Vec2   ratioPow { 0, 0 };
	};

	NormParts pNorm2(double v1, double v2, double s)
	{
		NormParts out;
		if (v1 == 0 && v2 == 0) return out;
		if (s == 2) {
			out.norm     = std::sqrt(v1 * v1 + v2 * v2);
			out.grad     = Vec2(v1, v2) / out.norm;
			out.ratioPow = Vec2(1, 1);
			return out;
		}
		// Scale by the larger component: it contributes ratio 1 and costs no pow; no overflow for any magnitude.
		const bool   firstLarger = std::abs(v1) >= std::abs(v2);
		const double big = std::abs(firstLarger ? v1 : v2), small = std::abs(firstLarger ? v2 : v1);
		const double t = small / big, tPow = powIndexMinus2(t, s);
		const double sum = 1 + tPow * t * t;
		const double k   = rootIndex(sum, s); // N = big * k ; |v_i|/N = t_i / k ; (t_i/k)^(s-2) = t_i^(s-2) k^2 / sum
		const double kk  = k * k / sum;
		const Vec2   d   = firstLarger ? Vec2(kk, tPow * kk) : Vec2(tPow * kk, kk);
		const Vec2   t12 = firstLarger ? Vec2(1, t) : Vec2(t, 1);
		out.norm         = big * k;
		out.ratioPow     = d;
		out.grad         = Vec2(std::copysign(d[0] * t12[0] / k, v1), std::copysign(d[1] * t12[1] / k, v2));
		return out;
	}

	// Unit vector v (||v||_s = 1) maximising g . v, and the dual norm ||g||_q = max g . v (Hoelder), q = s/(s-1):
	// v_i = sgn(g_i) |g_i|^(q-1) / ||g||_q^(q-1). Zero vector and zero dual norm for g = 0.
	struct DualMaximizer {
		Vec2   unitMaximizer { 0, 0 };
		double dualNorm { 0 };
	};

	DualMaximizer dualMaximizer(double g1, double g2, double s)
	{
		DualMaximizer out;
		if (g1 == 0 && g2 == 0) return out;
		if (s == 2) {
			out.dualNorm      = std::sqrt(g1 * g1 + g2 * g2);
			out.unitMaximizer = Vec2(g1, g2) / out.dualNorm;
			return out;
		}
		const double qMinus1     = 1 / (s - 1);
		const bool   firstLarger = std::abs(g1) >= std::abs(g2);
		const double big = std::abs(firstLarger ? g1 : g2), small = std::abs(firstLarger ? g2 : g1);
		const double t = small / big, tPow = std::pow(t, qMinus1); // (|g_i|/big)^(q-1)
		const double sum     = 1 + tPow * t;                       // ||g/big||_q^q
		const double normPow = rootIndex(sum, s);                  // ||g/big||_q^(q-1), as (q-1)/q = 1/s
		const double vBig = 1 / normPow, vSmall = tPow / normPow;
		out.dualNorm = big * sum / normPow; // big * sum^(1/q)
		out.unitMaximizer
		        = firstLarger ? Vec2(std::copysign(vBig, g1), std::copysign(vSmall, g2)) : Vec2(std::copysign(vSmall, g1), std::copysign(vBig, g2));
		return out;
	}

	// ---------------------------------------------------------------- gauge with derivatives

	struct GaugeDerivatives {
		double value { 0 };
		Vec3   gradient { 0, 0, 0 };               // d G / d x
		Mat3   hessianTimesValue { Mat3::Zero() }; // G * d2 G / dx2: bounded (homogeneous of degree 0)
	};

	Vec3 scaledCoordinates(const ShapeParams& p, const Vec3& x) { return x.cwiseQuotient(p.halfLengths); }

	// G = ||u||_s when s1 = s2 = s, where the nested norm collapses into one: gradient (in u) w_i = sgn(u_i) (|u_i|/G)^(s-1)
	// and G H = (s-1) (diag(d) - w w^T), d_i = (|u_i|/G)^(s-2), from one root instead of two. Zero for x = 0.
	GaugeDerivatives equalIndexGaugeDerivatives(const ShapeParams& p, const Vec3& x, bool withHessian)
	{
		GaugeDerivatives out;
		const Vec3       u   = scaledCoordinates(p, x);
		const double     big = u.cwiseAbs().maxCoeff();
		if (big == 0) return out;
		const double s = p.s1;
		const Vec3   t = u.cwiseAbs() / big; // in [0, 1], the largest exactly 1: no overflow for any magnitude
		const Vec3   tPow(powIndexMinus2(t[0], s), powIndexMinus2(t[1], s), powIndexMinus2(t[2], s));
		const double sum = t.cwiseAbs2().dot(tPow); // ||t||_s^s in [1, 3]
		const double k   = rootIndex(sum, s);       // G = big k; (t_i/k)^(s-2) = t_i^(s-2) k^2 / sum
		const Vec3   d   = s == 2 ? Vec3::Ones() : Vec3(tPow * (k * k / sum));
		Vec3         w   = d.cwiseProduct(t) / k;
		for (int i = 0; i < 3; ++i)
			w[i] = std::copysign(w[i], u[i]);
		out.value    = big * k;
		out.gradient = w.cwiseQuotient(p.halfLengths);
		if (!withHessian) return out;
		const Vec3 invHalf    = p.halfLengths.cwiseInverse();
		const Mat3 GH         = (s - 1) * (Mat3(d.asDiagonal()) - w * w.transpose());
		out.hessianTimesValue = invHalf.asDiagonal() * GH * invHalf.asDiagonal();
		return out;
	}

	// G and its gradient; the Hessian (times G) only when asked, as it is the expensive part. Zero for x = 0.
	GaugeDerivatives gaugeDerivatives(const ShapeParams& p, const Vec3& x, bool withHessian)
	{
		if (p.s1 == p.s2) return equalIndexGaugeDerivatives(p, x, withHessian);
		GaugeDerivatives out;
		const Vec3       u     = scaledCoordinates(p, x);
		const NormParts  inner = pNorm2(u[0], u[1], p.s2);
		const NormParts  outer = pNorm2(inner.norm, u[2], p.s1);
		const double     G     = outer.norm;
		if (G == 0) return out;
		const double wr = outer.grad[0]; // dG/dr with r the inner norm
		const Vec3   gradU(wr * inner.grad[0], wr * inner.grad[1], outer.grad[1]);
		out.value    = G;
		out.gradient = gradU.cwiseQuotient(p.halfLengths);
		if (!withHessian) return out;

		// G H = (s1-1)(diag(d_o) - w_o w_o^T) pulled back through (r, u3), plus G dG/dr H_r for the inner norm,
		// where G dG/dr / r = d_o[0] removes the 1/r of the inner Hessian (no singularity on the z-axis).
		Eigen::Matrix<double, 2, 3> jacobian;
		jacobian << inner.grad[0], inner.grad[1], 0, 0, 0, 1;
		const Eigen::Matrix2d outerScaled = (p.s1 - 1) * (Eigen::Matrix2d(outer.ratioPow.asDiagonal()) - outer.grad * outer.grad.transpose());
		Mat3                  GH          = jacobian.transpose() * outerScaled * jacobian;
		if (inner.norm > 0) {
			GH.topLeftCorner<2, 2>()
			        += outer.ratioPow[0] * (p.s2 - 1) * (Eigen::Matrix2d(inner.ratioPow.asDiagonal()) - inner.grad * inner.grad.transpose());
		} else if (p.s1 == 2) {
			// On the z-axis with s1 = 2 the x-y block has a direction-dependent limit unless s2 = 2; take the
			// second derivatives along the x and y axes (exact for s2 = 2). For s1 > 2 the block tends to 0.
			GH.topLeftCorner<2, 2>() = Eigen::Matrix2d::Identity();
		}
		const Vec3 invHalf    = p.halfLengths.cwiseInverse();
		out.hessianTimesValue = invHalf.asDiagonal() * GH * invHalf.asDiagonal();
		return out;
	}

	// An ellipsoid's scaled potential from its inverse half-lengths: psi = |u|^2 - 1 exactly.
	[[gnu::always_inline]] inline Potential ellipsoidPotential(const Vec3& invHalf, const Vec3& x)
	{
		const Vec3 u = x.cwiseProduct(invHalf);
		return { u.squaredNorm() - 1, 2 * u.cwiseProduct(invHalf), Mat3((2 * invHalf.cwiseAbs2()).asDiagonal()) };
	}

	double signedPow(double base, double exponent) { return std::copysign(std::pow(std::abs(base), exponent), base); }

	double beta(double x, double y) { return std::exp(std::lgamma(x) + std::lgamma(y) - std::lgamma(x + y)); }

	// ---------------------------------------------------------------- poly-super-ellipsoids as octant pieces

	// A function of a point or direction evaluates a poly-super-ellipsoid's piece that holds it: on its closed octant
	// about the octant origin the shape is the ordinary super-ellipsoid with that octant's half-lengths.

	// Per component, `negative`'s where v < 0, else `positive`'s. By a bit mask rather than a branch (the signs of the
	// points of a contact search are unpredictable) or an index into a two-element array (which stalls on the store
	// just made).
	[[gnu::always_inline]] inline Vec3 selectBySign(const Vec3& v, const Vec3& positive, const Vec3& negative)
	{
		Vec3 r;
		for (int i = 0; i < 3; ++i) {
			std::uint64_t positiveBits, negativeBits;
			std::memcpy(&positiveBits, &positive[i], sizeof positiveBits);
			std::memcpy(&negativeBits, &negative[i], sizeof negativeBits);
			const std::uint64_t takeNegative = -std::uint64_t(v[i] < 0);
			const std::uint64_t bits         = (negativeBits & takeNegative) | (positiveBits & ~takeNegative);
			std::memcpy(&r[i], &bits, sizeof bits);
		}
		return r;
	}

	// The ordinary super-ellipsoid whose octant on the sides of v's signs is the shape's piece there.
	[[gnu::always_inline]] inline ShapeParams pieceToward(const ShapeParams& p, const Vec3& v)
	{
		return { selectBySign(v, p.halfLengths, negativeSideHalfLengths(p)), p.s1, p.s2 };
	}

	// The inverse half-lengths of the piece that holds y (from the octant origin), for an ellipsoid's pieces (the hot
	// case): both sides' inverses taken before the side is known, which keeps the divisions off the chain from the
	// point to its signs.
	[[gnu::always_inline]] inline Vec3 pieceInverseHalfLengths(const ShapeParams& p, const Vec3& y)
	{
		return selectBySign(y, p.halfLengths.cwiseInverse(), negativeSideHalfLengths(p).cwiseInverse());
	}

	// The body-frame point at y from the octant origin: y itself (signed zeros kept) when that origin is the centre.
	Vec3 fromOctantOrigin(const ShapeParams& p, const Vec3& y) { return hasOctantOffset(p) ? Vec3(y + p.octantOrigin) : y; }

	// ---------------------------------------------------------------- mass properties

	// Integral of y1^i y2^j y3^k over the first octant of the shape with unit half-lengths: Dirichlet's integral over the
	// s2-ball's quarter at each height, whose radius is (1 - y3^s1)^(1/s1), then a Beta function along y3.
	double octantMoment(const ShapeParams& p, int i, int j, int k)
	{
		const double planar = (i + j + 2) / p.s2;
		const double inner  = std::exp(std::lgamma((i + 1) / p.s2) + std::lgamma((j + 1) / p.s2) - std::lgamma(planar + 1)) / (p.s2 * p.s2);
		return inner * beta((k + 1) / p.s1, (i + j + 2) / p.s1 + 1) / p.s1;
	}

	// The pieces' volume, centroid (from the octant origin) and second moments about that centroid (integrals of
	// (y - c)(y - c)^T). Each octant is the unit octant scaled by its half-lengths, so every sum over the eight factorises
	// into sums per axis over its two sides: sum h, sum sign h^2, sum h^3. The products (i != j) are
	// (sum sign h_i^2)(sum sign h_j^2)(sum h_k) times the covariance of y_i and y_j over the unit octant: nonzero once
	// both axes are asymmetric (but for x-y on a curve of indices, s2 ~ 6 to 9 for s1 = 2 to 3).
	struct PieceMoments {
		double volume;
		Vec3   centroid;
		Mat3   second;
	};

	PieceMoments pieceMoments(const ShapeParams& p)
	{
		const Vec3   hp = p.halfLengths, hn = negativeSideHalfLengths(p);
		const Vec3   sum0 = hp + hn, sum1 = hp.cwiseAbs2() - hn.cwiseAbs2(), sum3 = hp.cwiseAbs2().cwiseProduct(hp) + hn.cwiseAbs2().cwiseProduct(hn);
		const double m0 = octantMoment(p, 0, 0, 0);
		const Vec3   m1(octantMoment(p, 1, 0, 0), octantMoment(p, 0, 1, 0), octantMoment(p, 0, 0, 1));
		const Vec3   m2(octantMoment(p, 2, 0, 0), octantMoment(p, 0, 2, 0), octantMoment(p, 0, 0, 2));
		const Vec3   m11(octantMoment(p, 0, 1, 1), octantMoment(p, 1, 0, 1), octantMoment(p, 1, 1, 0)); // by the missing axis
		PieceMoments out;
		out.volume = m0 * sum0.prod();
		for (int i = 0; i < 3; ++i) {
			const int j = (i + 1) % 3, k = (i + 2) % 3;
			out.centroid[i]  = m1[i] * sum1[i] / (m0 * sum0[i]);
			out.second(i, i) = sum0[j] * sum0[k] * (m2[i] * sum3[i] - m1[i] * m1[i] * sum1[i] * sum1[i] / (m0 * sum0[i]));
			out.second(j, k) = out.second(k, j) = sum1[j] * sum1[k] * sum0[i] * (m11[i] - m1[j] * m1[k] / m0);
		}
		return out;
	}

	// Principal moments of a mirror-symmetric shape about its axes (closed form).
	Vec3 symmetricPrincipalInertia(const ShapeParams& p, double density)
	{
		const double e1 = 2 / p.s1, e2 = 2 / p.s2;
		const double a = p.halfLengths[0], b = p.halfLengths[1], c = p.halfLengths[2];
		const double prefactor = 0.5 * density * a * b * c * e1 * e2;
		const double planar    = beta(1.5 * e2, e2 / 2) * beta(e1 / 2, 2 * e1 + 1);     // int x^2 (resp. y^2) / a^2 term
		const double axial     = 4 * beta(e2 / 2, e2 / 2 + 1) * beta(1.5 * e1, e1 + 1); // int z^2 / c^2 term
		return prefactor * Vec3(b * b * planar + c * c * axial, a * a * planar + c * c * axial, (a * a + b * b) * planar);
	}


} // namespace

namespace {
	std::string joined(const std::vector<std::string>& errors)
	{
		std::string message;
		for (const std::string& e : errors) {
			if (e.empty()) continue;
			if (!message.empty()) message += "; ";
			message += e;
		}
		return message;
	}
}

std::string validationError(const Vec3& halfLengths, double s1, double s2)
{
	return joined({ halfLengthError("a", halfLengths[0]),
	                halfLengthError("b", halfLengths[1]),
	                halfLengthError("c", halfLengths[2]),
	                shapeIndexError("s1", s1),
	                shapeIndexError("s2", s2) });
}

std::string validationError(const Vec3& halfLengths, const Vec3& negativeHalfLengths, double s1, double s2)
{
	return joined({ halfLengthError("along +x", halfLengths[0]),
	                halfLengthError("along +y", halfLengths[1]),
	                halfLengthError("along +z", halfLengths[2]),
	                halfLengthError("along -x", negativeHalfLengths[0]),
	                halfLengthError("along -y", negativeHalfLengths[1]),
	                halfLengthError("along -z", negativeHalfLengths[2]),
	                shapeIndexError("s1", s1),
	                shapeIndexError("s2", s2) });
}

Vec3 polyOctantHalfLengths(const ShapeParams& p, const Vec3& v) { return selectBySign(v, p.halfLengths, negativeSideHalfLengths(p)); }

double polySmallestHalfLength(const ShapeParams& p) { return std::min(p.halfLengths.minCoeff(), negativeSideHalfLengths(p).minCoeff()); }

ShapeParams polySuperellipsoid(const Vec3& halfLengths, const Vec3& negativeHalfLengths, double s1, double s2)
{
	ShapeParams p { halfLengths, s1, s2, negativeHalfLengths };
	p.octantOrigin = Vec3::Zero() - pieceMoments(p).centroid; // 0 - 0 = +0 on a symmetric axis, as for an ordinary shape
	return p;
}

namespace {
	// A poly-super-ellipsoid's gauge, scaled potential, support point and value: its piece's. Out of line, so that the
	// public functions' ordinary paths keep their short prologues. The Hessian jumps across the octants' planes where
	// an index is 2 and the two sides' half-lengths differ.
	[[gnu::noinline]] double pieceGauge(const ShapeParams& p, const Vec3& x)
	{
		const Vec3 y = x - p.octantOrigin;
		return detail::ordinaryGauge(pieceToward(p, y), y);
	}

	[[gnu::noinline]] Potential pieceScaledPotential(const ShapeParams& p, const Vec3& x)
	{
		const Vec3 y = x - p.octantOrigin;
		if (isEllipsoid(p)) return ellipsoidPotential(pieceInverseHalfLengths(p, y), y);
		return detail::ordinaryScaledPotential(pieceToward(p, y), y);
	}

	// The maximiser lies in the octant of dir's signs.
	[[gnu::noinline]] Vec3 pieceSupportPoint(const ShapeParams& p, const Vec3& dir)
	{
		return fromOctantOrigin(p, detail::ordinarySupportPoint(pieceToward(p, dir), dir));
	}

	[[gnu::noinline]] double pieceSupportValue(const ShapeParams& p, const Vec3& dir)
	{
		return detail::ordinarySupportValue(pieceToward(p, dir), dir) + dir.dot(p.octantOrigin);
	}
}

double detail::ordinaryGauge(const ShapeParams& p, const Vec3& x)
{
	if (isEllipsoid(p)) return scaledCoordinates(p, x).norm(); // the common case, without the derivatives' ratios
	return gaugeDerivatives(p, x, false).value;
}

double gauge(const ShapeParams& p, const Vec3& x) { return isOrdinary(p) ? detail::ordinaryGauge(p, x) : pieceGauge(p, x); }

double insideOutside(const ShapeParams& p, const Vec3& x) { return std::pow(gauge(p, x), p.s1) - 1; }

Vec3 insideOutsideGradient(const ShapeParams& p, const Vec3& x)
{
	if (!isOrdinary(p)) {
		const Vec3 y = x - p.octantOrigin;
		return insideOutsideGradient(pieceToward(p, y), y);
	}
	// F = G^s1 - 1, so grad F = s1 G^(s1-1) grad G (grad G is bounded; grad F vanishes at the origin).
	const GaugeDerivatives g = gaugeDerivatives(p, x, false);
	return p.s1 * std::pow(g.value, p.s1 - 1) * g.gradient;
}

Vec3 outwardNormal(const ShapeParams& p, const Vec3& x)
{
	if (!isOrdinary(p)) {
		const Vec3 y = x - p.octantOrigin;
		return outwardNormal(pieceToward(p, y), y);
	}
	return gaugeDerivatives(p, x, false).gradient.normalized();
}

Potential detail::ordinaryScaledPotential(const ShapeParams& p, const Vec3& x)
{
	const Vec3 invHalf = p.halfLengths.cwiseInverse();
	if (isEllipsoid(p)) return ellipsoidPotential(invHalf, x); // hot path
	const GaugeDerivatives g = gaugeDerivatives(p, x, true);
	if (g.value == 0) {
		// The Hessian has no limit at the centre for indices > 2; return the ellipsoid's value (finite, positive definite).
		return { -1, Vec3::Zero(), Mat3((2 * invHalf.cwiseAbs2()).asDiagonal()) };
	}
	// psi = G^2 - 1: grad = 2 G grad G, Hessian = 2 (grad G grad G^T + G H_G)
	return { g.value * g.value - 1, 2 * g.value * g.gradient, 2 * (g.gradient * g.gradient.transpose() + g.hessianTimesValue) };
}

Potential scaledPotential(const ShapeParams& p, const Vec3& x) { return isOrdinary(p) ? detail::ordinaryScaledPotential(p, x) : pieceScaledPotential(p, x); }

Vec3 detail::ordinarySupportPoint(const ShapeParams& p, const Vec3& dir)
{
	// max dir . x = max d' . u over G(u) <= 1 with d' = (a dx, b dy, c dz): Hoelder at the inner level on (d'x, d'y),
	// then at the outer level on (||(d'x, d'y)||_q2, d'z).
	const Vec3          d     = dir.cwiseProduct(p.halfLengths);
	const DualMaximizer inner = dualMaximizer(d[0], d[1], p.s2);
	const DualMaximizer outer = dualMaximizer(inner.dualNorm, d[2], p.s1);
	if (outer.dualNorm == 0) return Vec3(p.halfLengths[0], 0, 0); // no direction: every surface point maximises 0
	const double radial = outer.unitMaximizer[0];
	const Vec3   u(radial * inner.unitMaximizer[0], radial * inner.unitMaximizer[1], outer.unitMaximizer[1]);
	return u.cwiseProduct(p.halfLengths);
}

Vec3 supportPoint(const ShapeParams& p, const Vec3& dir) { return isOrdinary(p) ? detail::ordinarySupportPoint(p, dir) : pieceSupportPoint(p, dir); }

double volume(const ShapeParams& p)
{
	if (!isMirrorSymmetric(p)) return pieceMoments(p).volume;
	const double e1 = 2 / p.s1, e2 = 2 / p.s2;
	return 2 * p.halfLengths.prod() * e1 * e2 * beta(e1 / 2 + 1, e1) * beta(e2 / 2, e2 / 2);
}

Vec3 centroid(const ShapeParams& p) { return isMirrorSymmetric(p) ? Vec3::Zero() : Vec3(p.octantOrigin + pieceMoments(p).centroid); }

Mat3 inertiaTensor(const ShapeParams& p, double density)
{
	if (isMirrorSymmetric(p)) {
		const Vec3 moments = symmetricPrincipalInertia(p, density);
		return moments.asDiagonal();
	}
	const Mat3 second = pieceMoments(p).second; // about the centre of mass
	return density * (second.trace() * Mat3::Identity() - second);
}

PrincipalInertia principalInertiaAxes(const ShapeParams& p, double density)
{
	const Mat3 I = inertiaTensor(p, density);
	if (I.isDiagonal(0)) return { I.diagonal(), Mat3::Identity() };
	const Eigen::SelfAdjointEigenSolver<Mat3> eigen(I);
	// Of the rotations whose columns are the principal axes (in any order, either way), the smallest turn from the body's
	// frame: the largest trace. Not the solver's order and signs, which may make it a half-turn.
	PrincipalInertia best { Vec3::Zero(), Mat3::Zero() };
	double           bestTrace = -4;
	int              order[3]  = { 0, 1, 2 };
	do {
		for (int signs = 0; signs < 8; ++signs) {
			Mat3 axes;
			for (int k = 0; k < 3; ++k)
				axes.col(k) = (signs >> k & 1 ? -1.0 : 1.0) * eigen.eigenvectors().col(order[k]);
			if (axes.determinant() < 0 || axes.trace() <= bestTrace) continue;
			bestTrace = axes.trace();
			best      = { Vec3(eigen.eigenvalues()[order[0]], eigen.eigenvalues()[order[1]], eigen.eigenvalues()[order[2]]), axes };
		}
	} while (std::next_permutation(order, order + 3));
	return best;
}

Vec3 principalInertia(const ShapeParams& p, double density) { return principalInertiaAxes(p, density).moments; }

Vec3 surfacePoint(const ShapeParams& p, double eta, double omega)
{
	if (!isOrdinary(p)) return fromOctantOrigin(p, surfacePoint(pieceToward(p, Vec3(std::cos(omega), std::sin(omega), std::sin(eta))), eta, omega));
	const double e1 = 2 / p.s1, e2 = 2 / p.s2;
	const double ring = signedPow(std::cos(eta), e1);
	return Vec3(
	        p.halfLengths[0] * ring * signedPow(std::cos(omega), e2),
	        p.halfLengths[1] * ring * signedPow(std::sin(omega), e2),
	        p.halfLengths[2] * signedPow(std::sin(eta), e1));
}

namespace {
	// Largest |x|^2 over one octant of the parametric surface, (eta, omega) in [0, pi/2]^2 mapped to that octant:
	// coarse grid, then a shrinking pattern search from every grid local maximum (there may be several basins).
	template <class Radius2> double largestRadius2(const Radius2& radius2)
	{
		constexpr int       n       = 16;
		const double        quarter = std::acos(0.0), cell = quarter / n;
		std::vector<double> grid((n + 1) * (n + 1));
		auto                at = [&grid](int i, int j) -> double& { return grid[i * (n + 1) + j]; };
		for (int i = 0; i <= n; ++i)
			for (int j = 0; j <= n; ++j)
				at(i, j) = radius2(i * cell, j * cell);

		double best = 0;
		for (int i = 0; i <= n; ++i)
			for (int j = 0; j <= n; ++j) {
				bool isLocalMax = true;
				for (int di = -1; di <= 1 && isLocalMax; ++di)
					for (int dj = -1; dj <= 1; ++dj) {
						const int ii = i + di, jj = j + dj;
						if (ii < 0 || ii > n || jj < 0 || jj > n) continue;
						// ties go to the earlier grid point, so that a plateau is refined once
						const bool earlier = ii < i || (ii == i && jj < j);
						if (at(ii, jj) > at(i, j) || (earlier && at(ii, jj) == at(i, j))) {
							isLocalMax = false;
							break;
						}
					}
				if (!isLocalMax) continue;
				double eta = i * cell, omega = j * cell, value = at(i, j);
				for (double step = cell; step > 1e-10; step *= 0.5) {
					bool moved = true;
					while (moved) {
						moved = false;
						for (const Vec2& delta : { Vec2(step, 0), Vec2(-step, 0), Vec2(0, step), Vec2(0, -step) }) {
							const double e = std::clamp(eta + delta[0], 0.0, quarter),
							             o = std::clamp(omega + delta[1], 0.0, quarter);
							const double v = radius2(e, o);
							if (v > value) {
								eta   = e;
								omega = o;
								value = v;
								moved = true;
							}
						}
					}
				}
				best = std::max(best, value);
			}
		return best;
	}
}

double boundingRadius(const ShapeParams& p)
{
	const bool symmetric = isMirrorSymmetric(p);
	if (symmetric && isEllipsoid(p)) return p.halfLengths.maxCoeff() * (1 + 1e-9); // its longest semi-axis, inflated as the search's
	// The first octant for a mirror-symmetric shape; otherwise all eight, the angles mirrored into each.
	const double pi   = 2 * std::acos(0.0);
	double       best = 0;
	for (int octant = 0; octant < (symmetric ? 1 : 8); ++octant) {
		const double zSign   = octant & 4 ? -1 : 1;
		const auto   omegaIn = [octant, pi](double omega) {
                        const double mirrored = octant & 1 ? pi - omega : omega; // x < 0
                        return octant & 2 ? -mirrored : mirrored;                // y < 0
		};
		best = std::max(best, largestRadius2([&](double eta, double omega) { return surfacePoint(p, zSign * eta, omegaIn(omega)).squaredNorm(); }));
	}
	// The search stops at a ~1e-10 rad step around a stationary point: the residual error is far below this inflation.
	return std::sqrt(best) * (1 + 1e-9);
}

double detail::ordinarySupportValue(const ShapeParams& p, const Vec3& dir)
{
	if (isEllipsoid(p)) return dir.cwiseProduct(p.halfLengths).norm(); // the support point's dot product, closed form
	return dir.dot(ordinarySupportPoint(p, dir));
}

double supportValue(const ShapeParams& p, const Vec3& dir) { return isOrdinary(p) ? detail::ordinarySupportValue(p, dir) : pieceSupportValue(p, dir); }

double polyHalfWidth(const ShapeParams& p, const Vec3& dir)
{
	if (isMirrorSymmetric(p)) return supportValue(p, dir);
	return 0.5 * (supportValue(p, dir) + supportValue(p, -dir));
}

Vec3 supportValues(const ShapeParams& p, const Quat& orientation, const Mat3& directions)
{
	// In local coordinates the direction d is R^T d, and h(d) = (R^T d) . s(R^T d).
	const Mat3 localDirections = directions * orientation.normalized().toRotationMatrix();
	Vec3       values;
	for (int k = 0; k < 3; ++k) {
		values[k] = supportValue(p, localDirections.row(k).transpose());
	}
	return values;
}

// The half-extent along global axis k is the larger support value of h(e_k) and h(-e_k), the same under mirror symmetry.
Vec3 aabbHalfExtents(const ShapeParams& p, const Quat& orientation)
{
	const Vec3 upper = supportValues(p, orientation, Mat3::Identity());
	if (isMirrorSymmetric(p)) return upper;
	return upper.cwiseMax(supportValues(p, orientation, -Mat3::Identity()));
}

namespace {
	// K = P H P / |grad psi| at the surface point, with the tangent projector P = I - n n^T: D^T K D = (P D)^T H (P D) /
	// |grad psi|. Along the ray from the octant origin through x the Hessian of psi = G^2 - 1 is constant and its
	// gradient scales like G, so evaluating at x and multiplying by G(x) = sqrt(psi(x) + 1) gives the surface point's
	// value without projecting x. Inlined, as it was before it served two callers.
	[[gnu::always_inline]] inline Mat2 curvatureFrom(const Potential& psi, const Mat32& directions)
	{
		const double inverse = 1 / psi.gradient.norm();
		const Vec3   n       = psi.gradient * inverse;
		const Mat32  tangent = directions - n * (n.transpose() * directions);
		return tangent.transpose() * psi.hessian * tangent * (std::sqrt(psi.value + 1) * inverse);
	}
}

Mat2 detail::ordinaryCurvatureAlong(const ShapeParams& p, const Vec3& x, const Mat32& directions)
{
	return curvatureFrom(ordinaryScaledPotential(p, x), directions);
}

Mat2 curvatureAlong(const ShapeParams& p, const Vec3& x, const Mat32& directions) { return curvatureFrom(scaledPotential(p, x), directions); }

} // namespace sqmath
