// Contact detection for super-ellipsoids, see ContactSolver.hpp.
//
// Pairs (You & Zhao 2018): the deepest point P1 of body 1 minimises psi2 over the surface psi1 = 0, found by Newton on
// the KKT system of L = psi2 + lambda psi1 in body 1's frame; P2 likewise with the roles swapped. Every iterate is put
// back on the surface exactly along its ray from the centre (the gauge is homogeneous), each step is solved in the
// tangent plane, made a descent step when the Lagrangian Hessian is indefinite, and backtracked on psi2.
// Deviation from the paper, for blocky shapes: normal = normalize(n1(P1) - n2(P2)) from the two outward surface normals,
// depth = (P1 - P2) . normal, because P1 and P2 need not lie on a common normal (see superellipsoidPair).
#include "ContactSolver.hpp"
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace sqmath {
namespace {

	// Orthonormal basis of the plane perpendicular to the unit vector n (Duff et al. 2017, "Building an orthonormal
	// basis, revisited"). Callers only use basis-independent quantities, so its discontinuity at n.z = 0 is harmless.
	Mat32 tangentBasis(const Vec3& n)
	{
		const double sign = std::copysign(1.0, n.z());
		const double a    = -1.0 / (sign + n.z());
		const double b    = n.x() * n.y() * a;
		Mat32        t;
		t.col(0) = Vec3(1 + sign * n.x() * n.x() * a, sign * b, -sign * n.x());
		t.col(1) = Vec3(b, sign + n.y() * n.y() * a, -n.y());
		return t;
	}

	// Eigenvalues (ascending) of a symmetric 2x2 matrix, closed form.
	Vec2 symmetricEigenvalues(const Mat2& m)
	{
		const double mean = 0.5 * (m(0, 0) + m(1, 1));
		const double diff = 0.5 * (m(0, 0) - m(1, 1));
		const double half = std::sqrt(diff * diff + m(0, 1) * m(0, 1));
		return Vec2(mean - half, mean + half);
	}

	// Unit eigenvectors (columns, in the order of the ascending eigenvalues `eig`) of a symmetric 2x2 matrix: the longer
	// row of m - eig[1] I is orthogonal to the eigenvector of eig[1] (no row: m is a multiple of I, any basis will do).
	Mat2 symmetricEigenvectors(const Mat2& m, const Vec2& eig)
	{
		const Vec2  r0(m(0, 0) - eig[1], m(0, 1)), r1(m(0, 1), m(1, 1) - eig[1]);
		const Vec2& r  = r0.squaredNorm() >= r1.squaredNorm() ? r0 : r1;
		const Vec2  v1 = r.squaredNorm() > 0 ? Vec2(Vec2(-r[1], r[0]).normalized()) : Vec2::UnitX();
		Mat2        v;
		v << -v1[1], v1[0], v1[0], v1[1];
		return v;
	}

	// W^-1 g for a symmetric W, each eigenvalue of W that is not positive beyond rounding replaced by
	// max(1e-2 max |eigenvalue|, minFloor). The closed-form determinant of a singular W (both potentials flat along a
	// tangent, as on the flat faces of blocky shapes) is cancellation noise of either sign, and so is the smaller
	// eigenvalue up to about eps |eig[1]|: taken at face value they give an infinite or uphill step.
	Vec2 modifiedInverse(const Mat2& W, const Vec2& g, double minFloor)
	{
		const Vec2   eig   = symmetricEigenvalues(W);
		const double noise = 1e-10 * std::abs(eig[1]);
		if (eig[0] > noise) // positive definite: Cramer's rule (the common case, kept cheap)
			return Vec2(W(1, 1) * g[0] - W(0, 1) * g[1], W(0, 0) * g[1] - W(0, 1) * g[0]) / (W(0, 0) * W(1, 1) - W(0, 1) * W(0, 1));
		const Mat2   v     = symmetricEigenvectors(W, eig);
		const double floor = std::max(1e-2 * eig.cwiseAbs().maxCoeff(), minFloor);
		return v.col(0).dot(g) / floor * v.col(0) + v.col(1).dot(g) / (eig[1] > 0 ? eig[1] : floor) * v.col(1);
	}

	// Direction of the ray from the centre through x; the centre itself has none, any direction will do there.
	Vec3 rayThrough(const Vec3& x) { return x.squaredNorm() > 0 ? x : Vec3::UnitX(); }

	// Point where the ray from the centre through x (local frame) crosses the surface: exact, because the gauge is
	// homogeneous of degree 1.
	Vec3 radialProjection(const ShapeParams& s, const Vec3& x)
	{
		const Vec3 ray = rayThrough(x);
		return ray / gauge(s, ray);
	}

	// Whether the local point x is inside the shape. The gauge lies between the max-norm and the 2-norm of x / halfLengths
	// (index >= 2), which settles most cases without evaluating it.
	bool isInside(const ShapeParams& s, const Vec3& x)
	{
		const Vec3 u = x.cwiseQuotient(s.halfLengths);
		if (u.cwiseAbs().maxCoeff() >= 1) return false;
		return u.squaredNorm() < 1 || gauge(s, x) < 1;
	}

	// Maps body A's local frame to body B's: xB = rotation * xA + offset.
	struct RelativeFrame {
		Mat3 rotation;
		Vec3 offset;
	};

	// A point of surface A (local frame) with both scaled potentials there; B's gradient and Hessian rotated into A's frame.
	struct PotentialsAt {
		Vec3      point;
		Potential own, other;
		bool      finite() const { return point.allFinite() && std::isfinite(other.value) && other.gradient.allFinite() && other.hessian.allFinite(); }
	};

	// The point of surface A on the ray through y, and both potentials there. psi_A is evaluated at y itself, which
	// saves a gauge evaluation: G is homogeneous of degree 1, so G(y) = sqrt(psi_A(y) + 1), and along the ray grad psi_A
	// scales like G while the Hessian of psi_A is constant. Not finite when y is the centre.
	// Flattened, like kktNewtonStep (the two hot functions of every Newton iteration): otherwise GCC leaves small Eigen
	// helpers out of line once the rest of this file uses them too, which costs a few per cent.
	[[gnu::flatten]] PotentialsAt potentialsOnRay(const ShapeParams& a, const ShapeParams& b, const RelativeFrame& toB, const Vec3& y)
	{
		PotentialsAt p;
		p.own                 = scaledPotential(a, y);
		const double G        = std::sqrt(p.own.value + 1);
		const double inverseG = 1 / G;
		p.point               = y * inverseG;
		p.own.value           = 0;
		p.own.gradient *= inverseG;
		p.other          = scaledPotential(b, toB.rotation * p.point + toB.offset);
		p.other.gradient = toB.rotation.transpose() * p.other.gradient;
		p.other.hessian  = toB.rotation.transpose() * p.other.hessian * toB.rotation;
		return p;
	}

	// One Newton step of the KKT system [grad psiB + lambda grad psiA = 0, psiA = 0] from a point on surface A. At a
	// feasible point the 4x4 system reduces exactly to the 2x2 one in the tangent plane (null-space method), which shows
	// when the Lagrangian Hessian is indefinite or singular (far from the solution, or on flat faces): its offending
	// eigenvalue is then raised so that the step always descends psiB, Newton's step kept along the other eigenvector.
	// lambda comes from least squares, which keeps the convergence quadratic.
	struct TangentStep {
		Vec3   normal;       // outward unit normal of A at the point, local frame
		Vec3   step;         // tangent to surface A, local frame
		double lambda;       // least-squares multiplier
		double misalignment; // sine of the angle between grad psiB and the normal of A: the scale-free KKT residual
		double decrement;    // predicted decrease of psiB
	};

	[[gnu::flatten]] TangentStep kktNewtonStep(const PotentialsAt& p, double maxStep)
	{
		const Vec3&  gA     = p.own.gradient;
		const Vec3&  gB     = p.other.gradient;
		const double gAnorm = gA.norm(), gBnorm = gB.norm(), inverseA = 1 / gAnorm;
		TangentStep  s;
		s.normal      = gA * inverseA;
		const Vec3& n = s.normal;
		s.lambda      = -gB.dot(n) * inverseA;
		const Mat32 T = tangentBasis(n);
		const Vec2  g = T.transpose() * gB;
		Mat2        W = T.transpose() * (p.other.hessian + s.lambda * p.own.hessian) * T;
		W(0, 1) = W(1, 0) = 0.5 * (W(0, 1) + W(1, 0));
		Vec2 d            = -modifiedInverse(W, g, gBnorm / maxStep); // the floor bounds the step by maxStep along that eigenvector
		if (!(d.norm() <= maxStep)) d *= maxStep / d.norm();
		s.step         = T * d;
		s.misalignment = gBnorm > 0 ? g.norm() / gBnorm : 0;
		s.decrement    = -g.dot(d);
		return s;
	}

	// Predicted rotation (rad) of the normal of A and of psiB's level set over the step (infinite where psiB is flat).
	double normalTurn(const PotentialsAt& p, const Vec3& step)
	{
		const auto turnOf = [&step](const Potential& psi) {
			const double gradNorm = psi.gradient.norm();
			if (!(gradNorm > 0)) return std::numeric_limits<double>::infinity();
			const Vec3 n = psi.gradient / gradNorm, turn = psi.hessian * step;
			return (turn - turn.dot(n) * n).norm() / gradNorm;
		};
		return std::max(turnOf(p.own), turnOf(p.other));
	}

	// Converged when the step is below the length tolerance, or when it no longer changes the normals nor psiB
	// measurably (the flat faces of blocky shapes locate the deepest point poorly but the normal and depth well).
	// From a warm start (the previous step's solution, so inside Newton's quadratic region) a step shorter than
	// sqrt(tol) * size leaves an error below tol * size once applied to second order, which the caller does: that
	// spares the confirming iteration. The residual check guards against a small step caused by a huge Hessian.
	// The normals' turn is only computed when the step is not already short (the common, warm case).
	bool isConverged(const PotentialsAt& p, const TangentStep& s, double tolLength, double tol, bool warm)
	{
		if (!(s.misalignment < std::sqrt(tol))) return false;
		const double stepLimit = warm ? tolLength / std::sqrt(tol) : tolLength;
		return s.step.norm() < stepLimit || (s.decrement < tolLength * p.other.gradient.norm() && normalTurn(p, s.step) < tol);
	}

	// Backtracking on psiB along the projected step (every trial is put back on surface A by the gauge), so the
	// iterates stay feasible and psiB never increases beyond rounding. False when no trial is acceptable.
	bool lineSearch(const ShapeParams& a, const ShapeParams& b, const RelativeFrame& toB, const TangentStep& s, PotentialsAt& p)
	{
		const double noise = 1e-12 * (1 + std::abs(p.other.value));
		double       alpha = 1;
		for (int halving = 0; halving < 30; ++halving, alpha *= 0.5) {
			const PotentialsAt trial = potentialsOnRay(a, b, toB, p.point + alpha * s.step);
			if (trial.finite() && trial.other.value <= p.other.value + noise) {
				p = trial;
				return true;
			}
		}
		return false;
	}

	// Deepest point of body A in body B: minimiser of psiB over surface A, local frame of A.
	struct DeepestPoint {
		Vec3   point { Vec3::Zero() };
		Vec3   normal { Vec3::UnitZ() }; // outward unit normal of A at point
		double otherPotential { 0 };     // psiB at point
		double lambda { 0 };
		int    iterations { 0 };
		bool   converged { false };
		bool   otherCentreInside { false }; // B's centre lies inside A: a deep overlap
	};

	// `warm`: the guess is the previous step's solution.
	DeepestPoint newtonDeepestPoint(
	        const ShapeParams&    a,
	        const ShapeParams&    b,
	        const RelativeFrame&  toB,
	        const Vec3&           guess,
	        bool                  warm,
	        double                tolLength,
	        const SolverSettings& settings)
	{
		const double maxStep = a.halfLengths.maxCoeff();
		DeepestPoint r;
		PotentialsAt p = potentialsOnRay(a, b, toB, rayThrough(guess));
		while (r.iterations < settings.maxIterations && p.finite()) {
			++r.iterations;
			const TangentStep s = kktNewtonStep(p, maxStep);
			r.point             = p.point;
			r.normal            = s.normal;
			r.otherPotential    = p.other.value; // its change over a converged step is of second order
			r.lambda            = s.lambda;
			if (isConverged(p, s, tolLength, settings.relativeTolerance, warm && r.iterations == 1)) {
				// Converged on the normal and depth while the step is still long (flat faces): the current point is on
				// the surface and as deep as any within tolerance; such a step is not to be trusted to second order.
				if (s.step.norm() > std::sqrt(settings.relativeTolerance) * a.halfLengths.minCoeff()) {
					r.converged = true;
					return r;
				}
				// A short last step is applied to second order without new evaluations (it may still turn the normal by
				// ~tolerance): psi_A(x + step) = step.H.step / 2, radial projection, gradient updated by H step.
				const Vec3 turn = p.own.hessian * s.step;
				r.point         = (p.point + s.step) * (1 - 0.25 * s.step.dot(turn));
				r.normal        = (p.own.gradient + turn).normalized();
				r.converged     = r.point.allFinite() && r.normal.allFinite();
				return r;
			}
			if (!lineSearch(a, b, toB, s, p)) return r;
		}
		return r;
	}

	// Where to restart Newton when a start fails, best first: the support points of A towards B's centre and along the
	// hint axis (e.g. the previous normal), then the box-grid points of A (face centres, edge midpoints, corners, put on
	// the surface) with the lowest psiB. A cold start from the centre line can fail where the centre line misses the
	// overlap (long bodies crossing end to end) or both potentials are flat (flat faces of blocky shapes).
	std::vector<Vec3> restartPoints(const ShapeParams& a, const ShapeParams& b, const RelativeFrame& toB, const Vec3& centreB, const Vec3& hint)
	{
		std::vector<Vec3> starts { supportPoint(a, rayThrough(centreB)) };
		if (hint.squaredNorm() > 0) starts.push_back(supportPoint(a, hint));
		std::vector<std::pair<double, Vec3>> grid;
		for (int i = -1; i <= 1; ++i)
			for (int j = -1; j <= 1; ++j)
				for (int k = -1; k <= 1; ++k)
					if (i || j || k) {
						const Vec3 x = radialProjection(a, Vec3(i, j, k).cwiseProduct(a.halfLengths));
						grid.emplace_back(gauge(b, toB.rotation * x + toB.offset), x);
					}
		const int kept = 2; // the two lowest: at a crossing of long bodies, the corner and end-face centre nearest the other
		std::partial_sort(grid.begin(), grid.begin() + kept, grid.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
		for (int n = 0; n < kept; ++n)
			starts.push_back(grid[n].second);
		return starts;
	}

	// The retries of deepestPoint after a failed first start (a separate function: the common path stays small). A
	// centre inside A is a deep overlap, which the caller flags whatever the deepest point: no restart points then.
	[[gnu::noinline]] DeepestPoint
	retried(const ShapeParams&    a,
	        const ShapeParams&    b,
	        const RelativeFrame&  toB,
	        bool                  fromGuess,
	        const Vec3&           centreB,
	        bool                  centreBInside,
	        const Vec3&           hint,
	        double                tolLength,
	        const SolverSettings& settings,
	        DeepestPoint          r)
	{
		const auto acceptable = [&] { return r.converged && (r.lambda >= 0 || centreBInside); };
		const auto retry      = [&](const Vec3& start) {
                        const int spent = r.iterations;
                        r               = newtonDeepestPoint(a, b, toB, start, false, tolLength, settings);
                        r.iterations += spent;
                        return acceptable();
		};
		if (fromGuess && retry(centreB)) return r;
		if (!centreBInside)
			for (const Vec3& start : restartPoints(a, b, toB, centreB, hint))
				if (retry(start)) return r;
		r.converged = acceptable();
		return r;
	}

	// Newton from `guess` (or from the centre line when null). When that fails or ends at a spurious local minimum
	// (lambda < 0: psiB decreases into A although B's centre is outside A), retried from the centre line, then from the
	// restart points. `hint`: a direction (local frame of A) along which the deepest point may lie, or zero.
	DeepestPoint deepestPoint(
	        const ShapeParams&    a,
	        const ShapeParams&    b,
	        const RelativeFrame&  toB,
	        const Vec3*           guess,
	        bool                  warm,
	        const Vec3&           hint,
	        double                tolLength,
	        const SolverSettings& settings)
	{
		const Vec3   centreB       = -(toB.rotation.transpose() * toB.offset);
		const bool   centreBInside = isInside(a, centreB);
		DeepestPoint r             = newtonDeepestPoint(a, b, toB, guess ? *guess : centreB, warm, tolLength, settings);
		if (!(r.converged && (r.lambda >= 0 || centreBInside)))
			r = retried(a, b, toB, guess != nullptr, centreB, centreBInside, hint, tolLength, settings, r);
		r.otherCentreInside = centreBInside;
		return r;
	}

	// Unit vector along v, or `fallback` when v vanishes.
	Vec3 normalizedOr(const Vec3& v, const Vec3& fallback)
	{
		const double n = v.norm();
		return n > 0 && std::isfinite(n) ? Vec3(v / n) : fallback;
	}

	// Barycentric coordinates of a point of the triangle's plane.
	Vec3 barycentric(const Vec3& x, const Vec3& v0, const Vec3& v1, const Vec3& v2)
	{
		const Vec3   e1 = v1 - v0, e2 = v2 - v0, w = x - v0;
		const double d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2), w1 = w.dot(e1), w2 = w.dot(e2);
		const double den = d11 * d22 - d12 * d12;
		const double b1 = (d22 * w1 - d12 * w2) / den, b2 = (d11 * w2 - d12 * w1) / den;
		return Vec3(1 - b1 - b2, b1, b2);
	}

	// Minimiser of psi over the segment from a to b (local frame). psi is convex, so its slope along the segment is
	// monotone: Newton on the slope, safeguarded by bisection of the bracket [0, 1].
	Vec3 segmentMinimiser(const ShapeParams& s, const Vec3& a, const Vec3& b, double guess, double tolLength)
	{
		const Vec3 e     = b - a;
		const auto slope = [&](double t) { return scaledPotential(s, a + t * e).gradient.dot(e); };
		if (slope(0) >= 0) return a;
		if (slope(1) <= 0) return b;
		double lo = 0, hi = 1, t = guess > 0 && guess < 1 ? guess : 0.5;
		for (int i = 0; i < 200; ++i) {
			const Potential q = scaledPotential(s, a + t * e);
			const double    d = q.gradient.dot(e);
			(d > 0 ? hi : lo) = t;
			double next       = t - d / e.dot(q.hessian * e);
			if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
			const bool done = std::abs(next - t) * e.norm() < tolLength;
			t               = next;
			if (done) break;
		}
		return a + t * e;
	}

	// Contact of the particle with the point Q (global) of a flat body that is deepest in it. The level sets of psi are
	// scaled copies of the surface, so the particle point S with the normal of the level set through Q is the radial
	// projection of Q, and depth = distance between the tangent planes at S and at Q. Continuous in Q; for a plane it is
	// the support-point depth, for a sphere r - |Q - c|. `fallbackNormal` serves when Q is the centre.
	ContactPoint contactWithDeepestPoint(const ShapeParams& s, const Pose& p, const Mat3& R, const Vec3& Q, const Vec3& fallbackNormal)
	{
		const Vec3   local = R.transpose() * (Q - p.position);
		const double G     = gauge(s, local);
		ContactPoint c;
		c.point1 = Q;
		if (G > 1e-12) {
			c.normal = -(R * outwardNormal(s, local));
			c.point2 = p.position + (Q - p.position) / G;
		} else {
			c.normal = fallbackNormal;
			c.point2 = p.position + R * supportPoint(s, R.transpose() * -fallbackNormal);
		}
		c.depth        = (Q - c.point2).dot(c.normal);
		c.contactPoint = c.point2;
		c.overlapping  = c.depth > 0;
		return c;
	}

} // namespace

namespace {
	// Extent of a placed, centrally symmetric shape along the unit (global) axis u, from its centre.
	double extentAlong(const ShapeParams& s, const Quat& orientation, const Vec3& u) { return supportValue(s, orientation.conjugate() * u); }

	// Radius of a sphere about the centre enclosing the shape enlarged to the box of half-extents e: e's largest
	// component for an ellipsoid (whose enlarged box holds it with margin to spare), else the box's corner.
	double enclosingRadius(const ShapeParams& s, const Vec3& e) { return s.s1 == 2 && s.s2 == 2 ? e.maxCoeff() : e.norm(); }

	// Whether the unit axis u separates the two shapes (exact: support functions).
	bool separatedAlong(const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, const Pose& p2, const Vec3& u, double margin)
	{
		return std::abs((p2.position - p1.position).dot(u)) > extentAlong(s1, p1.orientation, u) + extentAlong(s2, p2.orientation, u) + 2 * margin;
	}
}

bool mayOverlap(const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, const Pose& p2, double margin, const Vec3& hintAxis)
{
	// The shape lies in its box (|x_i| <= halfLength_i for s >= 2): test enclosing spheres, the exact extents along the
	// centre line and the hint, then the 15 separating axes of the two oriented boxes.
	const Vec3 e1 = s1.halfLengths.array() + margin, e2 = s2.halfLengths.array() + margin;
	const Vec3 d = p2.position - p1.position;
	if (d.norm() > enclosingRadius(s1, e1) + enclosingRadius(s2, e2)) return false;
	if (d.squaredNorm() > 0 && separatedAlong(s1, p1, s2, p2, d.normalized(), margin)) return false;
	if (hintAxis.squaredNorm() > 0 && separatedAlong(s1, p1, s2, p2, hintAxis.normalized(), margin)) return false;
	const Mat3 R1 = p1.orientation.toRotationMatrix();
	const Mat3 R  = R1.transpose() * p2.orientation.toRotationMatrix(); // box 2's axes in box 1's frame
	const Vec3 t  = R1.transpose() * d;
	const Mat3 A  = R.cwiseAbs().array() + 1e-12; // keeps the edge-edge axes safe when edges are parallel
	for (int i = 0; i < 3; ++i)
		if (std::abs(t[i]) > e1[i] + A.row(i).dot(e2)) return false;
	for (int j = 0; j < 3; ++j)
		if (std::abs(R.col(j).dot(t)) > A.col(j).dot(e1) + e2[j]) return false;
	for (int i = 0; i < 3; ++i) {
		const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
		for (int j = 0; j < 3; ++j) {
			const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
			if (std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j)) > e1[i1] * A(i2, j) + e1[i2] * A(i1, j) + e2[j1] * A(i, j2) + e2[j2] * A(i, j1))
				return false;
		}
	}
	return true;
}

ContactPoint superellipsoidPair(
        const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, const Pose& p2, PairWarmStart& warm, const SolverSettings& settings, const Vec3& hintAxis)
{
	const Mat3          R1 = p1.orientation.toRotationMatrix(), R2 = p2.orientation.toRotationMatrix();
	const RelativeFrame to2 { R2.transpose() * R1, R2.transpose() * (p1.position - p2.position) };
	const RelativeFrame to1 { to2.rotation.transpose(), R1.transpose() * (p2.position - p1.position) };
	const double        tolLength = settings.relativeTolerance * std::min(s1.halfLengths.minCoeff(), s2.halfLengths.minCoeff());

	// New contacts: P1 from the centre line; P2 from P1, which is close to it unless the overlap is deep.
	// Failed starts are retried (see deepestPoint), towards body 2 along the hint axis for P1 and away from it for P2.
	const Vec3         hint1 = R1.transpose() * hintAxis, hint2 = R2.transpose() * -hintAxis;
	const DeepestPoint d1     = deepestPoint(s1, s2, to2, warm.valid ? &warm.local1 : nullptr, warm.valid, hint1, tolLength, settings);
	const Vec3         p1In2  = to2.rotation * d1.point + to2.offset;
	const Vec3*        guess2 = warm.valid ? &warm.local2 : d1.converged ? &p1In2 : nullptr;
	const DeepestPoint d2     = deepestPoint(s2, s1, to1, guess2, warm.valid, hint2, tolLength, settings);

	// With a centre inside the other body (deep overlap, or containment, where the deepest point of the contained body
	// is not in the container at all) the deepest points no longer describe a contact: overlapping but flagged.
	const bool   deep = d1.otherCentreInside || d2.otherCentreInside;
	ContactPoint c;
	c.converged    = d1.converged && d2.converged && !deep;
	c.iterations   = d1.iterations + d2.iterations;
	c.point1       = p1.position + R1 * d1.point;
	c.point2       = p2.position + R2 * d2.point;
	c.contactPoint = 0.5 * (c.point1 + c.point2);
	// Normal from the surface normals and depth measured along it, rather than along P1 - P2: the deepest points need
	// not lie on a common normal (on the flat faces of blocky shapes they are offset sideways by up to the face size).
	c.normal      = normalizedOr(R1 * d1.normal - R2 * d2.normal, normalizedOr(p2.position - p1.position, Vec3::UnitZ()));
	c.depth       = (c.point1 - c.point2).dot(c.normal);
	c.overlapping = deep || (c.converged && c.depth > 0 && d1.otherPotential < 0);

	warm.valid  = c.converged;
	warm.local1 = d1.point;
	warm.local2 = d2.point;
	return c;
}

ContactPoint separatingAxisContact(const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, const Pose& p2, const Vec3& hintAxis)
{
	// Candidate axes: the centre line, the hint, the principal axes of both bodies and their cross products (the
	// edge-edge axes of blocky shapes crossing).
	const Mat3        R1 = p1.orientation.toRotationMatrix(), R2 = p2.orientation.toRotationMatrix();
	const Vec3        d = p2.position - p1.position;
	std::vector<Vec3> axes { normalizedOr(d, Vec3::Zero()), normalizedOr(hintAxis, Vec3::Zero()) };
	for (int i = 0; i < 3; ++i) {
		axes.push_back(R1.col(i));
		axes.push_back(R2.col(i));
		for (int j = 0; j < 3; ++j)
			axes.push_back(R1.col(i).cross(R2.col(j)));
	}
	// Along each axis: the overlap of the two extents (sum of the support extents minus the centre distance) and the
	// middle of their common part (of the gap when apart). The contact point fits these middles by least squares, the
	// narrow overlaps weighing most: it then sits in the overlap region (at the crossing of two long bodies, not on
	// their centre line).
	const double tiny = 1e-6 * std::min(s1.halfLengths.minCoeff(), s2.halfLengths.minCoeff());
	ContactPoint c;
	c.depth           = std::numeric_limits<double>::infinity();
	Mat3 normalMatrix = Mat3::Zero();
	Vec3 rhs          = Vec3::Zero();
	for (const Vec3& axis : axes) {
		if (!(axis.norm() > 1e-6)) continue; // none: centres coincide, no hint, parallel axes
		const Vec3   u  = d.dot(axis) < 0 ? Vec3(-axis.normalized()) : Vec3(axis.normalized());
		const double r1 = extentAlong(s1, p1.orientation, u), r2 = extentAlong(s2, p2.orientation, u);
		const double c1 = p1.position.dot(u), c2 = p2.position.dot(u);
		const double overlap = r1 + r2 - (c2 - c1);
		const double middle  = 0.5 * (std::max(c1 - r1, c2 - r2) + std::min(c1 + r1, c2 + r2));
		const double weight  = 1 / (overlap * overlap + tiny * tiny);
		normalMatrix += weight * u * u.transpose();
		rhs += weight * middle * u;
		if (overlap < c.depth) {
			c.depth  = overlap;
			c.normal = u;
		}
	}
	c.contactPoint = normalMatrix.ldlt().solve(rhs); // positive definite: body 1's axes are among the candidates
	c.point1       = c.contactPoint + 0.5 * c.depth * c.normal;
	c.point2       = c.contactPoint - 0.5 * c.depth * c.normal;
	c.overlapping  = c.depth > 0;
	return c;
}

double overlapDepth(const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, const Pose& p2)
{
	if (!mayOverlap(s1, p1, s2, p2)) return 0;
	PairWarmStart      cold;
	const ContactPoint c     = superellipsoidPair(s1, p1, s2, p2, cold);
	const double       depth = c.converged ? c.depth : separatingAxisContact(s1, p1, s2, p2).depth;
	return depth > 0 ? depth : 0;
}

ContactPoint superellipsoidPlane(const ShapeParams& s, const Pose& p, const Vec3& planePoint, const Vec3& planeNormal)
{
	const Mat3   R = p.orientation.toRotationMatrix();
	ContactPoint c;
	c.point2       = p.position + R * supportPoint(s, R.transpose() * -planeNormal);
	c.depth        = (planePoint - c.point2).dot(planeNormal);
	c.point1       = c.point2 + c.depth * planeNormal;
	c.contactPoint = c.point2;
	c.normal       = planeNormal;
	c.overlapping  = c.depth > 0;
	return c;
}

namespace {
	ContactPoint noContactHere()
	{
		ContactPoint none;
		none.depth = noContactDepth;
		return none;
	}
}

ContactPoint superellipsoidTriangle(const ShapeParams& s, const Pose& p, const Vec3& v0, const Vec3& v1, const Vec3& v2, unsigned coplanarEdges)
{
	// Q = the triangle point deepest in the particle = minimiser of the convex psi over the triangle. The minimiser over
	// the triangle's plane is the support point scaled towards the centre; when it falls outside the triangle, Q lies
	// on an edge (or vertex) whose opposite barycentric coordinate is negative there.
	const Vec3   faceNormal  = (v1 - v0).cross(v2 - v0);
	const double longestEdge = std::max({ (v1 - v0).norm(), (v2 - v1).norm(), (v0 - v2).norm() });
	if (!(faceNormal.norm() > 1e-12 * longestEdge * longestEdge)) return noContactHere(); // sliver: its neighbours' edges act
	const Mat3  R    = p.orientation.toRotationMatrix();
	const Vec3& c    = p.position;
	Vec3        side = faceNormal.normalized(); // towards the particle centre
	double      h    = (c - v0).dot(side);
	if (h < 0) {
		side = -side;
		h    = -h;
	}
	const Vec3 support  = c + R * supportPoint(s, R.transpose() * -side);
	const Vec3 planeMin = c + h / (c - support).dot(side) * (support - c);
	const Vec3 bary     = barycentric(planeMin, v0, v1, v2);

	// Coplanar neighbours (a split rectangle): the contact belongs to the facet that holds the deepest point of the
	// merged face, and each facet can tell from its own Q. A Q off the shared edges is also the merged face's (the
	// merged face is this facet around it, and a local minimum of a convex function over a convex face is global); a Q
	// on a shared edge is the merged face's only if no neighbour offers a descent, so it is claimed only when psi's
	// in-plane descent at Q points into this facet: exact where the facets' angles at the ends of the shared edge are
	// at most 90 degrees (always so across the diagonal of a rectangle). Where the two facets tie (the plane's minimiser
	// on the shared edge, or the descent along it) the side of the plane through the shared edge and the particle
	// centre decides, which both facets compute alike.
	const Vec3   vertex[3] = { v0, v1, v2 };
	const auto   isShared  = [&](int k) { return bool(coplanarEdges >> ((k + 1) % 3) & 1u); }; // the edge opposite vertex k
	const double tieBand   = 1e-12 * longestEdge;
	const auto   ownsTies  = [&](int k) { // the shared edge's ends in lexicographic order: the same for both facets
                const Vec3 &x = vertex[(k + 1) % 3], &y = vertex[(k + 2) % 3];
                const bool  ordered = std::lexicographical_compare(x.data(), x.data() + 3, y.data(), y.data() + 3);
                const Vec3 &a = ordered ? x : y, &b = ordered ? y : x;
                return (b - a).cross(vertex[k] - a).dot(c - a) > 0;
	};
	const auto distanceToEdge = [&](int k) { return bary[k] * faceNormal.norm() / (vertex[(k + 2) % 3] - vertex[(k + 1) % 3]).norm(); };
	bool       inside = true, faceClaimed = true;
	for (int k = 0; k < 3; ++k) {
		if (isShared(k) && std::abs(distanceToEdge(k)) <= tieBand) faceClaimed = faceClaimed && ownsTies(k);
		else if (!(bary[k] >= 0))
			inside = false;
	}
	if (inside) return faceClaimed ? contactWithDeepestPoint(s, p, R, planeMin, side) : noContactHere();

	const Vec3   local[3]  = { R.transpose() * (v0 - c), R.transpose() * (v1 - c), R.transpose() * (v2 - c) };
	const Vec3   localMin  = R.transpose() * (planeMin - c);
	const double tolLength = 1e-10 * s.halfLengths.minCoeff();
	Vec3         best      = Vec3::Zero();
	double       bestGauge = std::numeric_limits<double>::infinity();
	unsigned     bestEdges = 0; // bit k: best lies on the edge opposite vertex k
	for (int k = 0; k < 3; ++k) {
		if (!(bary[k] < 0)) continue;
		const Vec3&  a = local[(k + 1) % 3];
		const Vec3&  b = local[(k + 2) % 3];
		const Vec3   q = segmentMinimiser(s, a, b, (localMin - a).dot(b - a) / (b - a).squaredNorm(), tolLength);
		const double G = gauge(s, q);
		if (G < bestGauge) {
			bestGauge = G;
			best      = q;
			// an end is a vertex, on the edges opposite the two other vertices
			bestEdges = 1u << k | (q == a ? 1u << (k + 2) % 3 : 0u) | (q == b ? 1u << (k + 1) % 3 : 0u);
		}
	}
	bool claimed = true;
	for (int k = 0; k < 3; ++k) {
		if (!(bestEdges >> k & 1u) || !isShared(k)) continue;
		const Vec3&  a = vertex[(k + 1) % 3];
		const Vec3   e = vertex[(k + 2) % 3] - a, w = vertex[k] - a;
		const Vec3   into    = w - w.dot(e) / e.squaredNorm() * e; // in the plane, across the edge into this facet
		const Vec3   g       = R * scaledPotential(s, best).gradient;
		const double descent = -g.dot(into) / into.norm();
		claimed              = claimed && (std::abs(descent) <= 1e-12 * g.norm() ? ownsTies(k) : descent > 0);
	}
	return claimed ? contactWithDeepestPoint(s, p, R, c + R * best, side) : noContactHere();
}

namespace {
	// Plane contact through the box face of least penetration (face offset minus the particle's extent along the face
	// normal: support function, the shape being centrally symmetric). For a particle centre inside the box, where no
	// deepest point describes the contact.
	ContactPoint leastPenetratedFace(const ShapeParams& s, const Pose& p, const Vec3& boxCentre, const Mat3& B, const Mat3& R, const Vec3& half)
	{
		const Vec3 offset     = B.transpose() * (p.position - boxCentre);
		double     least      = std::numeric_limits<double>::infinity();
		Vec3       faceNormal = B.col(2);
		double     faceOffset = half[2];
		for (int k = 0; k < 3; ++k) {
			const Vec3   axis  = B.col(k);
			const double reach = supportValue(s, R.transpose() * axis);
			for (const double sign : { 1.0, -1.0 }) {
				const double penetration = half[k] + reach - sign * offset[k];
				if (penetration < least) {
					least      = penetration;
					faceNormal = sign * axis;
					faceOffset = half[k];
				}
			}
		}
		return superellipsoidPlane(s, p, boxCentre + faceOffset * faceNormal, faceNormal);
	}
}

ContactPoint superellipsoidBox(const ShapeParams& s, const Pose& p, const Vec3& boxCentre, const Quat& boxOrientation, const Vec3& boxHalfExtents)
{
	// Q = the box point deepest in the particle = minimiser of the convex psi over the solid box. With the particle
	// centre outside, Q lies on a face whose plane has the centre on its outer side (psi decreases outwards through the
	// face there), which leaves at most three faces. On such a face the minimiser over its plane is the support point
	// scaled towards the centre: when it lies within the face it is Q (no box point is deeper than the plane's deepest)
	// and the contact is exactly the plane contact. Otherwise each of these faces has its minimiser on one of its edges
	// towards that point, and Q is the deepest of them: an edge or corner contact, continuous with the face contact
	// (where the plane's minimiser reaches the edge both are the same point), and a gap when the edge is out of reach.
	const Mat3   B          = boxOrientation.toRotationMatrix();
	const Mat3   R          = p.orientation.toRotationMatrix();
	const Vec3   centre     = B.transpose() * (p.position - boxCentre);                                // particle centre, box frame
	const auto   toParticle = [&](const Vec3& x) { return Vec3(R.transpose() * (B * (x - centre))); }; // box frame -> particle frame
	const double tolLength  = 1e-10 * s.halfLengths.minCoeff();
	Vec3         best       = Vec3::Zero();
	double       bestGauge  = std::numeric_limits<double>::infinity();
	Vec3         bestNormal = B.col(2);
	for (int k = 0; k < 3; ++k) {
		const double height = std::abs(centre[k]) - boxHalfExtents[k];
		if (!(height > 0)) continue;
		const double sign     = centre[k] > 0 ? 1 : -1;
		const Vec3   normal   = sign * B.col(k);
		const Vec3   support  = B.transpose() * (R * supportPoint(s, R.transpose() * -normal)); // from the centre, box frame
		const Vec3   planeMin = centre + height / (-sign * support[k]) * support;
		const int    i = (k + 1) % 3, j = (k + 2) % 3;
		if (std::abs(planeMin[i]) <= boxHalfExtents[i] && std::abs(planeMin[j]) <= boxHalfExtents[j])
			return superellipsoidPlane(s, p, boxCentre + boxHalfExtents[k] * normal, normal);
		for (const int e : { i, j }) {
			if (!(std::abs(planeMin[e]) > boxHalfExtents[e])) continue;
			const int o    = e == i ? j : i; // the edge x_k = +-h_k, x_e = +-h_e runs along axis o
			Vec3      a    = Vec3::Zero();
			a[k]           = sign * boxHalfExtents[k];
			a[e]           = std::copysign(boxHalfExtents[e], planeMin[e]);
			a[o]           = -boxHalfExtents[o];
			Vec3 b         = a;
			b[o]           = boxHalfExtents[o];
			const Vec3   q = segmentMinimiser(s, toParticle(a), toParticle(b), 0.5 * (planeMin[o] / boxHalfExtents[o] + 1), tolLength);
			const double G = gauge(s, q);
			if (G < bestGauge) {
				bestGauge  = G;
				best       = q;
				bestNormal = normal;
			}
		}
	}
	if (bestGauge == std::numeric_limits<double>::infinity()) return leastPenetratedFace(s, p, boxCentre, B, R, boxHalfExtents);
	return contactWithDeepestPoint(s, p, R, p.position + R * best, bestNormal);
}

ContactSurface surfaceAt(const ShapeParams& s, const Pose& p, const Vec3& globalPoint, bool sphere)
{
	ContactSurface b;
	b.shape      = &s;
	b.rotation   = p.orientation.toRotationMatrix();
	b.localPoint = b.rotation.transpose() * (globalPoint - p.position);
	b.sphere     = sphere;
	return b;
}

namespace {
	// A body's curvature (1/m) seen along `directions`, unit tangents of the contact plane in its local frame: its
	// curvature tensor at the contact point (on its own tangent plane, which may differ slightly from the contact's).
	Mat2 surfaceCurvature(const ContactSurface& b, const Mat32& directions)
	{
		if (b.sphere) return Mat2::Identity() / b.shape->halfLengths[0];
		return curvatureAlong(*b.shape, rayThrough(b.localPoint), directions);
	}
}

HertzRadii contactHertzRadii(const ContactSurface& body1, const ContactSurface& body2, const Vec3& normal, double depth, double minRadius)
{
	const Mat32           T = tangentBasis(normal.normalized());
	const ContactSurface* bodies[2] { &body1, &body2 };
	Mat32                 local[2]; // T in each body's frame
	Mat2                  K        = Mat2::Zero();
	Mat2                  bounds   = Mat2::Zero(); // sum of depth / h^2 along the particles' axes (h their half-lengths), on T
	double                smallest = std::numeric_limits<double>::infinity();
	for (int b = 0; b < 2; ++b) {
		if (!bodies[b]->shape) continue;
		const ShapeParams& s = *bodies[b]->shape;
		local[b]             = bodies[b]->rotation.transpose() * T;
		K += surfaceCurvature(*bodies[b], local[b]);
		bounds += local[b].transpose() * s.halfLengths.cwiseAbs2().cwiseInverse().asDiagonal() * local[b];
		smallest = std::min(smallest, s.halfLengths.minCoeff());
	}
	K(0, 1) = K(1, 0) = 0.5 * (K(0, 1) + K(1, 0));
	// Principal directions of K, made definite where K is (nearly) isotropic, e.g. flat, by a bound-sized term along the
	// particles' axes: the curvatures along them are K's eigenvalues exactly for isotropic K and to second order in
	// depth / (w^2 |k1 - k2|) otherwise.
	Mat2 definite  = K + depth * bounds;
	definite(0, 1) = definite(1, 0) = 0.5 * (definite(0, 1) + definite(1, 0));
	const Mat2 principal            = symmetricEigenvectors(definite, symmetricEigenvalues(definite));
	// A particle's extent along any direction is at least its smallest half-length (it holds the inscribed sphere), so
	// the bound depth / w^2 cannot act where k >= depth / smallest^2: the support extents are only needed on flat parts.
	double k[2], width[2];
	for (int i = 0; i < 2; ++i) {
		const Vec2 v = principal.col(i);
		k[i]         = std::max(0.0, v.dot(K * v));
		width[i]     = std::numeric_limits<double>::infinity();
		if (k[i] * smallest * smallest >= depth) continue;
		for (int b = 0; b < 2; ++b)
			if (bodies[b]->shape) width[i] = std::min(width[i], supportValue(*bodies[b]->shape, local[b] * v));
	}
	HertzRadii r = ellipticalHertz(k[0], k[1], depth, width[0], width[1]);
	if (r.forceRadius < minRadius) {
		r.forceRadius   = minRadius;
		r.forceExponent = 1.5; // a fixed radius: Hertz's exponent
	}
	r.contactRadius = std::max(r.contactRadius, minRadius);
	return r;
}

} // namespace sqmath
