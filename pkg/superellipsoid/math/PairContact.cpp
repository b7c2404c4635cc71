// Contact of two super-ellipsoids, see PairContact.hpp.
//
// Pairs (You & Zhao 2018): the deepest point P1 of body 1 minimises psi2 over the surface psi1 = 0, found by Newton on
// the KKT system of L = psi2 + lambda psi1 in body 1's frame; P2 likewise with the roles swapped. Every iterate is put
// back on the surface exactly along its ray from the centre (the gauge is homogeneous), each step is solved in the
// tangent plane, made a descent step when the Lagrangian Hessian is indefinite, and backtracked on psi2.
// Deviation from the paper, for blocky shapes: normal = normalize(n1(P1) - n2(P2)) from the two outward surface normals,
// depth = (P1 - P2) . normal, because P1 and P2 need not lie on a common normal (see superellipsoidPair).
#include "PairContact.hpp"
#include "ContactInternals.hpp"
#include "ContactRejection.hpp"
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace sqmath {
using namespace detail;

namespace {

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

	// Point where the ray from the centre through x (local frame) crosses the surface: exact, because the gauge is
	// homogeneous of degree 1.
	Vec3 radialProjection(const ShapeParams& s, const Vec3& x)
	{
		const Vec3 ray = rayThrough(x);
		return ray / gauge(s, ray);
	}

	// Whether the local point x is inside the shape. The gauge lies between the max-norm and the 2-norm of u, the
	// octant's scaled coordinates (index >= 2), which settles most cases without evaluating it.
	bool isInside(const ShapeParams& s, const Vec3& x)
	{
		const Vec3 y = isOrdinary(s) ? x : Vec3(x - s.octantOrigin);
		const Vec3 u = y.cwiseQuotient(octantHalfLengths(s, y));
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
		const double maxStep = largestHalfLength(a);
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
				if (s.step.norm() > std::sqrt(settings.relativeTolerance) * smallestHalfLength(a)) {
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
						const Vec3 corner(i, j, k);
						const Vec3 x = radialProjection(a, corner.cwiseProduct(octantHalfLengths(a, corner)));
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

} // namespace

namespace {
	// superellipsoidPair for poly-super-ellipsoids: solved from the octant origins, the warm start's points moved there.
	[[gnu::noinline]] ContactPoint octantCentredPair(
	        const ShapeParams&    s1,
	        const Pose&           p1,
	        const ShapeParams&    s2,
	        const Pose&           p2,
	        PairWarmStart&        warm,
	        const SolverSettings& settings,
	        const Vec3&           hintAxis)
	{
		const OctantCentred c1 = octantCentred(s1, p1), c2 = octantCentred(s2, p2);
		warm.local1 -= s1.octantOrigin;
		warm.local2 -= s2.octantOrigin;
		const ContactPoint c = superellipsoidPair(c1.shape, c1.pose, c2.shape, c2.pose, warm, settings, hintAxis);
		warm.local1 += s1.octantOrigin;
		warm.local2 += s2.octantOrigin;
		return c;
	}
}

ContactPoint superellipsoidPair(
        const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, const Pose& p2, PairWarmStart& warm, const SolverSettings& settings, const Vec3& hintAxis)
{
	if (hasOctantOffset(s1) || hasOctantOffset(s2)) return octantCentredPair(s1, p1, s2, p2, warm, settings, hintAxis);
	const Mat3          R1 = p1.orientation.toRotationMatrix(), R2 = p2.orientation.toRotationMatrix();
	const RelativeFrame to2 { R2.transpose() * R1, R2.transpose() * (p1.position - p2.position) };
	const RelativeFrame to1 { to2.rotation.transpose(), R1.transpose() * (p2.position - p1.position) };
	const double        tolLength = settings.relativeTolerance * std::min(smallestHalfLength(s1), smallestHalfLength(s2));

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
	// Along each axis: the overlap of the two extents (body 1's towards body 2 plus body 2's towards body 1, minus the
	// centre distance) and the middle of their common part (of the gap when apart). The contact point fits these
	// middles by least squares, the narrow overlaps weighing most: it then sits in the overlap region (at the crossing
	// of two long bodies, not on their centre line). An ordinary shape's extents are the same both ways.
	const double tiny = 1e-6 * std::min(smallestHalfLength(s1), smallestHalfLength(s2));
	ContactPoint c;
	c.depth           = std::numeric_limits<double>::infinity();
	Mat3 normalMatrix = Mat3::Zero();
	Vec3 rhs          = Vec3::Zero();
	for (const Vec3& axis : axes) {
		if (!(axis.norm() > 1e-6)) continue; // none: centres coincide, no hint, parallel axes
		const Vec3   u   = d.dot(axis) < 0 ? Vec3(-axis.normalized()) : Vec3(axis.normalized());
		const double up1 = extentAlong(s1, p1.orientation, u), down1 = isOrdinary(s1) ? up1 : extentAlong(s1, p1.orientation, -u);
		const double up2 = extentAlong(s2, p2.orientation, u), down2 = isOrdinary(s2) ? up2 : extentAlong(s2, p2.orientation, -u);
		const double c1 = p1.position.dot(u), c2 = p2.position.dot(u);
		const double overlap = up1 + down2 - (c2 - c1);
		const double middle  = 0.5 * (std::max(c1 - down1, c2 - down2) + std::min(c1 + up1, c2 + up2));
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

} // namespace sqmath
