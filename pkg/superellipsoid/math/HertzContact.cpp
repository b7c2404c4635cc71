#include "HertzContact.hpp"
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <utility>

namespace sqmath {

namespace {

	const double pi = std::acos(-1.0);

	// The table covers ln(B/A) in [0, segments * segmentWidth] = [0, 28] > ln(maxRatio) = 27.6.
	constexpr double maxRatio     = 1e12;
	constexpr double segmentWidth = 0.5;
	constexpr int    segments     = 56;
	constexpr int    degree       = 7;

	// The three outputs for k1 = 1, as functions of B/A: forceRadius k1, contactRadius k1, b/a.
	enum Output { forceOut, contactOut, axisOut, outputs };

	struct ExactSolution {
		double logRatio; // ln(B/A)
		double value[outputs];
	};

	// Exact solution for the axis ratio q = b/a in (0, 1]. K and D = (K - E)/e^2 by the arithmetic-geometric mean
	// a_0 = 1, b_0 = q, c_0^2 = e^2 = 1 - q^2: K = pi/(2 a_inf) and K - E = K sum_n 2^(n-1) c_n^2. Dividing the sum by
	// e^2 term by term, with c_(n+1) = c_n^2/(4 a_(n+1)), avoids the cancellation of K - E ~ pi e^2/4 near the circle.
	// B/A = (K - D)/(q^2 D) follows from Johnson's A and B, since K - D = (E - q^2 K)/e^2 > 0.
	ExactSolution exactSolution(double q)
	{
		double a = 1, b = q;
		double c2      = (1 - q) * (1 + q); // c_n^2
		double c2Ratio = 1;                 // c_n^2 / e^2
		double weight  = 0.5;               // 2^(n-1)
		double sum     = 0.5;               // sum_n 2^(n-1) c_n^2 / e^2
		do {
			const double aNext = 0.5 * (a + b);
			b                  = std::sqrt(a * b);
			a                  = aNext;
			const double scale = c2 / (16 * a * a); // c_(n+1)^2 / c_n^2
			c2 *= scale;
			c2Ratio *= scale;
			weight *= 2;
			sum += weight * c2Ratio;
		} while (c2 > 1e-32 * a * a); // c_n < 1e-16 a_n: a and b agree to rounding, the next term is negligible
		const double K = pi / (2 * a), D = K * sum;
		return { std::log((K - D) / (q * q * D)), { pi * pi * D / (2 * K * K * K), 2 * D * q / K, q } };
	}

	// Inverse of ln(B/A)(q), which decreases from 0 at q = 1: bisection on ln q (robust, only used to build the table).
	ExactSolution solutionForLogRatio(double logRatio)
	{
		if (logRatio <= 0) return exactSolution(1);
		double lo = -40, hi = 0; // ln q; q = e^-40 gives B/A ~ 1e35
		for (double mid = 0.5 * (lo + hi); mid != lo && mid != hi; mid = 0.5 * (lo + hi))
			(exactSolution(std::exp(mid)).logRatio > logRatio ? lo : hi) = mid;
		return exactSolution(std::exp(0.5 * (lo + hi)));
	}

	// Per segment and output, the monomial coefficients in x in [0, 1] (the position in the segment) of the polynomial
	// interpolating the exact solution at the Chebyshev-Lobatto points x_j = (1 - cos(pi j/degree))/2. The end points are
	// nodes, so neighbouring pieces agree at the joints and the circle (x = 0 in the first piece) is the exact value;
	// Lobatto points keep the interpolation close to the best polynomial approximation.
	struct Table {
		double coefficient[segments][outputs][degree + 1];

		Table()
		{
			double node[degree + 1];
			for (int j = 0; j <= degree; ++j)
				node[j] = 0.5 * (1 - std::cos(pi * j / degree));
			// Lagrange basis polynomials in monomial form: basis[j][p] is the coefficient of x^p in L_j(x).
			double basis[degree + 1][degree + 1];
			for (int j = 0; j <= degree; ++j) {
				std::fill(basis[j], basis[j] + degree + 1, 0.0);
				basis[j][0] = 1;
				for (int i = 0, order = 0; i <= degree; ++i) {
					if (i == j) continue;
					const double scale = 1 / (node[j] - node[i]);
					++order;
					for (int p = order; p >= 0; --p) // multiply by (x - node[i]) scale
						basis[j][p] = ((p > 0 ? basis[j][p - 1] : 0) - node[i] * basis[j][p]) * scale;
				}
			}
			for (int s = 0; s < segments; ++s) {
				for (int o = 0; o < outputs; ++o)
					std::fill(coefficient[s][o], coefficient[s][o] + degree + 1, 0.0);
				for (int j = 0; j <= degree; ++j) {
					const ExactSolution exact = solutionForLogRatio(segmentWidth * (s + node[j]));
					for (int o = 0; o < outputs; ++o)
						for (int p = 0; p <= degree; ++p)
							coefficient[s][o][p] += exact.value[o] * basis[j][p];
				}
			}
		}
	};

	const Table& table()
	{
		static const Table instance; // built on first use (a few ms), thread-safe
		return instance;
	}

	// Curvature after the clamps of degenerate input and the flat-face bound k >= depth/width^2 (depth >= 0).
	double boundedCurvature(double k, double depth, double width)
	{
		if (!(k > 0)) k = 0;                          // NaN or negative: flat
		const double bound = depth / (width * width); // NaN (0/0, inf/inf, NaN width) leaves k as it is
		if (bound > k) k = bound;
		return std::min(k, DBL_MAX);
	}

} // namespace

HertzRadii ellipticalHertz(double k1, double k2, double depth, double width1, double width2)
{
	if (!(depth > 0)) depth = 0;
	const double raw1 = k1, raw2 = k2;
	k1                  = boundedCurvature(k1, depth, width1);
	k2                  = boundedCurvature(k2, depth, width2);
	bool       bounded1 = k1 != raw1, bounded2 = k2 != raw2; // these grow in proportion to depth
	const bool dependsOnDepth = bounded1 || bounded2;        // also after a clamp of degenerate input (conservative)
	if (k1 > k2) {
		std::swap(k1, k2);
		std::swap(bounded1, bounded2);
	}
	if (k1 < k2 * (1 / maxRatio)) {
		k1       = k2 * (1 / maxRatio);
		bounded1 = bounded2; // tied to k2
	}
	// No curvature scale (both zero; or so small that 1/k1 would overflow): no contact size, no force.
	if (!(k1 >= DBL_MIN)) return { 0, 0, 1, dependsOnDepth };

	const double scaled  = std::log(k2 / k1) * (1 / segmentWidth);
	const int    segment = std::min(int(scaled), segments - 1);
	const double x       = scaled - segment;
	const auto&  c       = table().coefficient[segment];
	double       value[outputs];
	double       slope = 0; // d forceRadius k1 / dx
	for (int o = 0; o < outputs; ++o) {
		double v = c[o][degree];
		for (int p = degree - 1; p >= 0; --p) {
			if (o == forceOut) slope = slope * x + v;
			v = v * x + c[o][p];
		}
		value[o] = v;
	}
	// forceRadius = v(L) / k1 with L = ln(k2 / k1): d ln forceRadius / d ln depth = v'/v dL/d ln depth - d ln k1 / d ln depth.
	const double logSlope   = slope / (segmentWidth * value[forceOut]);
	const double radiusRate = logSlope * (double(bounded2) - double(bounded1)) - double(bounded1);
	const double inverseK1  = 1 / k1;
	return { value[forceOut] * inverseK1, value[contactOut] * inverseK1, std::min(value[axisOut], 1.0), dependsOnDepth, 1.5 + 0.5 * radiusRate };
}

} // namespace sqmath
