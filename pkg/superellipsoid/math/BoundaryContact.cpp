// Contact of a super-ellipsoid with planes, triangles and boxes, see BoundaryContact.hpp.
#include "BoundaryContact.hpp"
#include "ContactInternals.hpp"
#include <algorithm>
#include <cmath>
#include <limits>

namespace sqmath {
using namespace detail;

namespace {

	// Barycentric coordinates of a point of the triangle's plane.
	Vec3 barycentric(const Vec3& x, const Vec3& v0, const Vec3& v1, const Vec3& v2)
	{
		const Vec3   e1 = v1 - v0, e2 = v2 - v0, w = x - v0;
		const double d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2), w1 = w.dot(e1), w2 = w.dot(e2);
		const double den = d11 * d22 - d12 * d12;
		const double b1 = (d22 * w1 - d12 * w2) / den, b2 = (d11 * w2 - d12 * w1) / den;
		return Vec3(1 - b1 - b2, b1, b2);
	}

	// segmentMinimiser for ellipsoids and their poly pieces (pieces meeting at the local origin), exact: psi is quadratic
	// on each stretch of the segment between the coordinate planes it crosses, so its slope is continuous, piecewise
	// linear and increasing, and its zero is found stretch by stretch. Newton would take one step more per plane crossed
	// (the Hessian jumps there) and two evaluations at the ends.
	Vec3 ellipsoidSegmentMinimiser(const ShapeParams& s, const Vec3& a, const Vec3& b)
	{
		const Vec3 e = b - a;
		double     ends[5] { 0 }; // 0, the crossings in order, 1
		int        n = 1;
		for (int i = 0; i < 3; ++i) {
			const double crossing = -a[i] / e[i];
			if (!(crossing > 0 && crossing < 1)) continue;
			int j = n++;
			for (; ends[j - 1] > crossing; --j) // insertion
				ends[j] = ends[j - 1];
			ends[j] = crossing;
		}
		ends[n++]                  = 1;
		const Vec3 positiveWeights = s.halfLengths.cwiseAbs2().cwiseInverse(), negativeWeights = negativeSideHalfLengths(s).cwiseAbs2().cwiseInverse();
		for (int k = 0; k + 1 < n; ++k) {
			const Vec3   middle  = a + 0.5 * (ends[k] + ends[k + 1]) * e;
			const Vec3   weights = (middle.array() < 0).select(negativeWeights, positiveWeights);
			const double at0 = e.dot(weights.cwiseProduct(a)), rate = e.dot(weights.cwiseProduct(e)); // slope / 2 = at0 + t rate
			const double from = at0 + ends[k] * rate, to = at0 + ends[k + 1] * rate;
			if (from >= 0) return k == 0 ? a : Vec3(a + ends[k] * e);
			if (to > 0) return a - at0 / rate * e;
		}
		return b;
	}

	// Minimiser of psi over the segment from a to b (local frame). psi is convex, so its slope along the segment is
	// monotone: Newton on the slope, safeguarded by bisection of the bracket [0, 1].
	Vec3 segmentMinimiser(const ShapeParams& s, const Vec3& a, const Vec3& b, double guess, double tolLength)
	{
		if (isEllipsoid(s)) return ellipsoidSegmentMinimiser(s, a, b);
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
	if (hasOctantOffset(s)) { // scaled towards the centre below: from the octant origin, where the gauge is homogeneous
		const OctantCentred c = octantCentred(s, p);
		return superellipsoidTriangle(c.shape, c.pose, v0, v1, v2, coplanarEdges);
	}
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
	const double tolLength = 1e-10 * smallestHalfLength(s);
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
	// Plane contact through the box face of least penetration (face offset plus the particle's extent into the box
	// through that face, from the support function). For a particle centre inside the box, where no deepest point
	// describes the contact.
	ContactPoint leastPenetratedFace(const ShapeParams& s, const Pose& p, const Vec3& boxCentre, const Mat3& B, const Mat3& R, const Vec3& half)
	{
		const Vec3 offset     = B.transpose() * (p.position - boxCentre);
		double     least      = std::numeric_limits<double>::infinity();
		Vec3       faceNormal = B.col(2);
		double     faceOffset = half[2];
		for (int k = 0; k < 3; ++k) {
			const Vec3 axis = B.col(k);
			for (const double sign : { 1.0, -1.0 }) {
				const double reach       = supportValue(s, R.transpose() * (-sign * axis));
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

namespace {
	// The point of the triangle a b t nearest x: the Voronoi region of x among the triangle's vertices, edges and face,
	// from the projections of x - a, x - b, x - t on the edges a b and a t (Ericson 2005, Real-Time Collision
	// Detection, sec. 5.1.5).
	Vec3 nearestTrianglePoint(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& t)
	{
		const Vec3   ab = b - a, at = t - a;
		const double d1 = ab.dot(x - a), d2 = at.dot(x - a);
		if (d1 <= 0 && d2 <= 0) return a;
		const double d3 = ab.dot(x - b), d4 = at.dot(x - b);
		if (d3 >= 0 && d4 <= d3) return b;
		const double onAB = d1 * d4 - d3 * d2;
		if (onAB <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
		const double d5 = ab.dot(x - t), d6 = at.dot(x - t);
		if (d6 >= 0 && d5 <= d6) return t;
		const double onAT = d5 * d2 - d1 * d6;
		if (onAT <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * at;
		const double onBT = d3 * d6 - d5 * d4;
		if (onBT <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (t - b);
		const double scale = 1 / (onAB + onAT + onBT);
		return a + onAT * scale * ab + onAB * scale * at;
	}
}

double triangleClearance(const ShapeParams& s, double boundingRadius, const Pose& p, const Vec3& v0, const Vec3& v1, const Vec3& v2)
{
	const Vec3   gap      = p.position - nearestTrianglePoint(p.position, v0, v1, v2);
	const double distance = gap.norm();
	if (distance > boundingRadius) return distance - boundingRadius; // beyond the enclosing sphere: no support value needed
	if (!(distance > 0)) return 0;
	return distance - supportValue(s, p.orientation.conjugate() * (-gap / distance));
}

double strideTravel(double displaced, double sweepLength, double turned, double rotationMargin, double boundingRadius)
{
	return displaced + std::sqrt(3.0) * sweepLength + 2 * boundingRadius * std::sin(0.5 * std::min(turned + rotationMargin, M_PI));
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
	if (hasOctantOffset(s)) { // as for a triangle
		const OctantCentred c = octantCentred(s, p);
		return superellipsoidBox(c.shape, c.pose, boxCentre, boxOrientation, boxHalfExtents);
	}
	const Mat3   B          = boxOrientation.toRotationMatrix();
	const Mat3   R          = p.orientation.toRotationMatrix();
	const Vec3   centre     = B.transpose() * (p.position - boxCentre);                                // particle centre, box frame
	const auto   toParticle = [&](const Vec3& x) { return Vec3(R.transpose() * (B * (x - centre))); }; // box frame -> particle frame
	const double tolLength  = 1e-10 * smallestHalfLength(s);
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

} // namespace sqmath
