// The pair contact solver of PairContact.cpp (which describes it) as templates on the shapes' functions, OrdinaryShapes
// or AnyShapes (ContactInternals.hpp); not part of the interface. Each file that includes it compiles its own copy for
// one kind, PairContact.cpp for ordinary super-ellipsoids and PolyPairContact.cpp for pairs with a poly-super-ellipsoid:
// with one kind per file the ordinary solver compiles as before poly-super-ellipsoids (both in one file, GCC no longer
// inlines the helpers that each solver calls once, which costs a few per cent).
#pragma once
#include "ContactInternals.hpp"
#include "PairContact.hpp"
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace sqmath {
namespace detail {

	// superellipsoidPair with a poly-super-ellipsoid in the pair (PolyPairContact.cpp).
	ContactPoint polyPairContact(
	        const ShapeParams&    s1,
	        const Pose&           p1,
	        const ShapeParams&    s2,
	        const Pose&           p2,
	        PairWarmStart&        warm,
	        const SolverSettings& settings,
	        const Vec3&           hintAxis);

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

		// The functions below are templates on the shapes' functions (OrdinaryShapes or AnyShapes), every shape's pieces
		// meeting at its local origin (the centre, or the octant origin of a poly-super-ellipsoid: see polyPairContact).

		// Point where the ray from the centre through x (local frame) crosses the surface: exact, because the gauge is
		// homogeneous of degree 1.
		template <class Shapes> Vec3 radialProjection(const ShapeParams& s, const Vec3& x)
		{
			const Vec3 ray = rayThrough(x);
			return ray / Shapes::gauge(s, ray);
		}

		// Whether the local point x is inside the shape. The gauge lies between the max-norm and the 2-norm of u, the
		// octant's scaled coordinates (index >= 2), which settles most cases without evaluating it.
		template <class Shapes> bool isInside(const ShapeParams& s, const Vec3& x)
		{
			const Vec3 u = x.cwiseQuotient(Shapes::octantHalfLengths(s, x));
			if (u.cwiseAbs().maxCoeff() >= 1) return false;
			return u.squaredNorm() < 1 || Shapes::gauge(s, x) < 1;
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
			bool      finite() const
			{
				return point.allFinite() && std::isfinite(other.value) && other.gradient.allFinite() && other.hessian.allFinite();
			}
		};

		// The point of surface A on the ray through y, and both potentials there. psi_A is evaluated at y itself, which
		// saves a gauge evaluation: G is homogeneous of degree 1, so G(y) = sqrt(psi_A(y) + 1), and along the ray grad psi_A
		// scales like G while the Hessian of psi_A is constant. Not finite when y is the centre.
		// Flattened, like kktNewtonStep (the two hot functions of every Newton iteration): otherwise GCC leaves small Eigen
		// helpers out of line once the rest of this file uses them too, which costs a few per cent.
		template <class Shapes>
		[[gnu::flatten]] PotentialsAt potentialsOnRay(const ShapeParams& a, const ShapeParams& b, const RelativeFrame& toB, const Vec3& y)
		{
			PotentialsAt p;
			p.own                 = Shapes::scaledPotential(a, y);
			const double G        = std::sqrt(p.own.value + 1);
			const double inverseG = 1 / G;
			p.point               = y * inverseG;
			p.own.value           = 0;
			p.own.gradient *= inverseG;
			p.other          = Shapes::scaledPotential(b, toB.rotation * p.point + toB.offset);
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
		template <class Shapes>
		bool lineSearch(const ShapeParams& a, const ShapeParams& b, const RelativeFrame& toB, const TangentStep& s, PotentialsAt& p)
		{
			const double noise = 1e-12 * (1 + std::abs(p.other.value));
			double       alpha = 1;
			for (int halving = 0; halving < 30; ++halving, alpha *= 0.5) {
				const PotentialsAt trial = potentialsOnRay<Shapes>(a, b, toB, p.point + alpha * s.step);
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
		template <class Shapes>
		DeepestPoint newtonDeepestPoint(
		        const ShapeParams&    a,
		        const ShapeParams&    b,
		        const RelativeFrame&  toB,
		        const Vec3&           guess,
		        bool                  warm,
		        double                tolLength,
		        const SolverSettings& settings)
		{
			const double maxStep = Shapes::largestHalfLength(a);
			DeepestPoint r;
			PotentialsAt p = potentialsOnRay<Shapes>(a, b, toB, rayThrough(guess));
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
					if (s.step.norm() > std::sqrt(settings.relativeTolerance) * Shapes::smallestHalfLength(a)) {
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
				if (!lineSearch<Shapes>(a, b, toB, s, p)) return r;
			}
			return r;
		}

		// Where to restart Newton when a start fails, best first: the support points of A towards B's centre and along the
		// hint axis (e.g. the previous normal), then the box-grid points of A (face centres, edge midpoints, corners, put on
		// the surface) with the lowest psiB. A cold start from the centre line can fail where the centre line misses the
		// overlap (long bodies crossing end to end) or both potentials are flat (flat faces of blocky shapes).
		template <class Shapes>
		std::vector<Vec3> restartPoints(const ShapeParams& a, const ShapeParams& b, const RelativeFrame& toB, const Vec3& centreB, const Vec3& hint)
		{
			std::vector<Vec3> starts { Shapes::supportPoint(a, rayThrough(centreB)) };
			if (hint.squaredNorm() > 0) starts.push_back(Shapes::supportPoint(a, hint));
			std::vector<std::pair<double, Vec3>> grid;
			for (int i = -1; i <= 1; ++i)
				for (int j = -1; j <= 1; ++j)
					for (int k = -1; k <= 1; ++k)
						if (i || j || k) {
							const Vec3 corner(i, j, k);
							const Vec3 x = radialProjection<Shapes>(a, corner.cwiseProduct(Shapes::octantHalfLengths(a, corner)));
							grid.emplace_back(Shapes::gauge(b, toB.rotation * x + toB.offset), x);
						}
			const int kept = 2; // the two lowest: at a crossing of long bodies, the corner and end-face centre nearest the other
			std::partial_sort(grid.begin(), grid.begin() + kept, grid.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
			for (int n = 0; n < kept; ++n)
				starts.push_back(grid[n].second);
			return starts;
		}

		// The retries of deepestPoint after a failed first start (a separate function: the common path stays small). A
		// centre inside A is a deep overlap, which the caller flags whatever the deepest point: no restart points then.
		template <class Shapes>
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
                                r               = newtonDeepestPoint<Shapes>(a, b, toB, start, false, tolLength, settings);
                                r.iterations += spent;
                                return acceptable();
			};
			if (fromGuess && retry(centreB)) return r;
			if (!centreBInside)
				for (const Vec3& start : restartPoints<Shapes>(a, b, toB, centreB, hint))
					if (retry(start)) return r;
			r.converged = acceptable();
			return r;
		}

		// Newton from `guess` (or from the centre line when null). When that fails or ends at a spurious local minimum
		// (lambda < 0: psiB decreases into A although B's centre is outside A), retried from the centre line, then from the
		// restart points. `hint`: a direction (local frame of A) along which the deepest point may lie, or zero.
		template <class Shapes>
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
			const bool   centreBInside = isInside<Shapes>(a, centreB);
			DeepestPoint r             = newtonDeepestPoint<Shapes>(a, b, toB, guess ? *guess : centreB, warm, tolLength, settings);
			if (!(r.converged && (r.lambda >= 0 || centreBInside)))
				r = retried<Shapes>(a, b, toB, guess != nullptr, centreB, centreBInside, hint, tolLength, settings, r);
			r.otherCentreInside = centreBInside;
			return r;
		}

		// Unit vector along v, or `fallback` when v vanishes.
		Vec3 normalizedOr(const Vec3& v, const Vec3& fallback)
		{
			const double n = v.norm();
			return n > 0 && std::isfinite(n) ? Vec3(v / n) : fallback;
		}

		// Inlined into superellipsoidPair for ordinary shapes, so that they pay no call for the dispatch.
		template <class Shapes>
		[[gnu::always_inline]] inline ContactPoint pairContact(
		        const ShapeParams&    s1,
		        const Pose&           p1,
		        const ShapeParams&    s2,
		        const Pose&           p2,
		        PairWarmStart&        warm,
		        const SolverSettings& settings,
		        const Vec3&           hintAxis)
		{
			const Mat3          R1 = p1.orientation.toRotationMatrix(), R2 = p2.orientation.toRotationMatrix();
			const RelativeFrame to2 { R2.transpose() * R1, R2.transpose() * (p1.position - p2.position) };
			const RelativeFrame to1 { to2.rotation.transpose(), R1.transpose() * (p2.position - p1.position) };
			const double        tolLength = settings.relativeTolerance * std::min(Shapes::smallestHalfLength(s1), Shapes::smallestHalfLength(s2));

			// New contacts: P1 from the centre line; P2 from P1, which is close to it unless the overlap is deep.
			// Failed starts are retried (see deepestPoint), towards body 2 along the hint axis for P1 and away from it for P2.
			const Vec3         hint1 = R1.transpose() * hintAxis, hint2 = R2.transpose() * -hintAxis;
			const DeepestPoint d1 = deepestPoint<Shapes>(s1, s2, to2, warm.valid ? &warm.local1 : nullptr, warm.valid, hint1, tolLength, settings);
			const Vec3         p1In2  = to2.rotation * d1.point + to2.offset;
			const Vec3*        guess2 = warm.valid ? &warm.local2 : d1.converged ? &p1In2 : nullptr;
			const DeepestPoint d2     = deepestPoint<Shapes>(s2, s1, to1, guess2, warm.valid, hint2, tolLength, settings);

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

	} // namespace

} // namespace detail
} // namespace sqmath
