// Curvatures and Hertz radii of a contact, see ContactHertzRadii.hpp.
#include "ContactHertzRadii.hpp"
#include "ContactInternals.hpp"
#include <algorithm>
#include <limits>

namespace sqmath {
using namespace detail;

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
	template <class Shapes> Mat2 surfaceCurvature(const ContactSurface& b, const Mat32& directions)
	{
		if (b.sphere) return Mat2::Identity() / b.shape->halfLengths[0];
		return Shapes::curvatureAlong(*b.shape, rayThrough(b.localPoint), directions);
	}

	// Inlined into contactHertzRadii for ordinary shapes, as ContactRejection's mayOverlapAs.
	template <class Shapes>
	[[gnu::always_inline]] inline HertzRadii
	hertzRadii(const ContactSurface& body1, const ContactSurface& body2, const Vec3& normal, double depth, double minRadius)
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
			K += surfaceCurvature<Shapes>(*bodies[b], local[b]);
			const Vec3 half = Shapes::octantHalfLengths(s, bodies[b]->localPoint - s.octantOrigin); // of the contact's octant
			bounds += local[b].transpose() * half.cwiseAbs2().cwiseInverse().asDiagonal() * local[b];
			smallest = std::min(smallest, Shapes::smallestHalfLength(s));
		}
		K(0, 1) = K(1, 0) = 0.5 * (K(0, 1) + K(1, 0));
		// Principal directions of K, made definite where K is (nearly) isotropic, e.g. flat, by a bound-sized term along the
		// particles' axes: the curvatures along them are K's eigenvalues exactly for isotropic K and to second order in
		// depth / (w^2 |k1 - k2|) otherwise.
		Mat2 definite  = K + depth * bounds;
		definite(0, 1) = definite(1, 0) = 0.5 * (definite(0, 1) + definite(1, 0));
		const Mat2 principal            = symmetricEigenvectors(definite, symmetricEigenvalues(definite));
		// A particle's half-width along any direction is at least its smallest half-length (it holds the inscribed sphere), so
		// the bound depth / w^2 cannot act where k >= depth / smallest^2: the support extents are only needed on flat parts.
		double k[2], width[2];
		for (int i = 0; i < 2; ++i) {
			const Vec2 v = principal.col(i);
			k[i]         = std::max(0.0, v.dot(K * v));
			width[i]     = std::numeric_limits<double>::infinity();
			if (k[i] * smallest * smallest >= depth) continue;
			for (int b = 0; b < 2; ++b)
				if (bodies[b]->shape) width[i] = std::min(width[i], Shapes::halfWidth(*bodies[b]->shape, local[b] * v));
		}
		HertzRadii r = ellipticalHertz(k[0], k[1], depth, width[0], width[1]);
		if (r.forceRadius < minRadius) {
			r.forceRadius   = minRadius;
			r.forceExponent = 1.5; // a fixed radius: Hertz's exponent
		}
		r.contactRadius = std::max(r.contactRadius, minRadius);
		return r;
	}
}

namespace {
	[[gnu::noinline]] HertzRadii
	polyHertzRadii(const ContactSurface& body1, const ContactSurface& body2, const Vec3& normal, double depth, double minRadius)
	{
		return hertzRadii<AnyShapes>(body1, body2, normal, depth, minRadius);
	}
}

HertzRadii contactHertzRadii(const ContactSurface& body1, const ContactSurface& body2, const Vec3& normal, double depth, double minRadius)
{
	const auto ordinary = [](const ContactSurface& b) { return !b.shape || isOrdinary(*b.shape); };
	if (!(ordinary(body1) && ordinary(body2))) return polyHertzRadii(body1, body2, normal, depth, minRadius);
	return hertzRadii<OrdinaryShapes>(body1, body2, normal, depth, minRadius);
}

} // namespace sqmath
