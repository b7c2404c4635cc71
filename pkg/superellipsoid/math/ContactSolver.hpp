// Contact detection for super-ellipsoids: the geometric-potential "deepest point" method (You & Zhao 2018),
// plus planes, triangles, boxes and spheres. Needs only Eigen; YADE adapters are thin wrappers around these functions.
// All points and normals are global unless a name says local.
#pragma once
#include "HertzContact.hpp"
#include "SuperellipsoidGeometry.hpp"
#include <limits>

namespace sqmath {

// Placement of a body: global = position + orientation * local.
struct Pose {
	Vec3 position { 0, 0, 0 };
	Quat orientation { Quat::Identity() };
};

struct SolverSettings {
	double relativeTolerance { 1e-6 }; // Newton stops when the step is below relativeTolerance * min half-length of the smaller body
	int    maxIterations { 30 };
};

// Per-contact memory carried from one step to the next (stored in the interaction's geometry).
struct PairWarmStart {
	bool valid { false };
	Vec3 local1 { 0, 0, 0 }; // deepest point of body 1, in body 1's local frame
	Vec3 local2 { 0, 0, 0 }; // deepest point of body 2, in body 2's local frame
};

// Depth of a contact point that a boundary does not make at all (a facet whose coplanar neighbour takes the contact, a
// sliver facet): an existing contact ends at once, its history passed on to the neighbour.
constexpr double noContactDepth = -std::numeric_limits<double>::infinity();

struct ContactPoint {
	bool overlapping { false };      // depth > 0
	bool converged { true };         // false: Newton did not converge, or a centre is inside the other body (then overlapping
	                                 // is true); the other fields are then not to be used (see separatingAxisContact)
	int    iterations { 0 };         // Newton iterations spent (both sub-problems)
	Vec3   point1 { 0, 0, 0 };       // deepest point of body 1 (on its surface, inside body 2 when overlapping)
	Vec3   point2 { 0, 0, 0 };       // deepest point of body 2
	Vec3   contactPoint { 0, 0, 0 }; // midpoint of point1 and point2
	Vec3   normal { 0, 0, 1 };       // unit, from body 1 towards body 2
	double depth { 0 };              // penetration depth (m), > 0 when overlapping, < 0 (approximate gap) when apart
};

// Cheap rejection: false when the two shapes certainly do not overlap (bounding spheres; the exact support extents
// along the centre line and along `hintAxis`, e.g. the previous step's normal, when non-zero; then a separating-axis
// test on the oriented bounding boxes). `margin` (m) enlarges both shapes.
bool mayOverlap(const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, const Pose& p2, double margin = 0, const Vec3& hintAxis = Vec3::Zero());

// Two super-ellipsoids. Warm-starts from `warm` when valid (and updates it), else starts from the centre line. A start
// that fails is retried from other points before `converged` is set false: the support points along the centre line
// and along `hintAxis` (e.g. the previous step's normal, from body 1 towards body 2; zero when none) and the box-grid
// points of each body nearest the other. Warm-started solves that succeed cost nothing more.
ContactPoint superellipsoidPair(
        const ShapeParams&    s1,
        const Pose&           p1,
        const ShapeParams&    s2,
        const Pose&           p2,
        PairWarmStart&        warm,
        const SolverSettings& settings = {},
        const Vec3&           hintAxis = Vec3::Zero());

// Fallback when superellipsoidPair does not converge (or a centre is inside the other body): the separating-axis
// overlap. Over the candidate axes (centre line, `hintAxis` when non-zero, e.g. the previous normal, the principal axes
// of both bodies and their cross products) the one along which the support extents overlap least: depth = that
// overlap, normal = that axis (from body 1 towards body 2). Never a gap when the bodies overlap (no axis separates
// overlapping convex bodies), a gap only when that axis really separates them; always finite, bounded by the bodies'
// sizes. contactPoint = the least-squares fit of the middles of the common extents along all candidate axes, the
// narrowest weighing most (in the overlap, not on a centre line that misses it); point1, point2 = contactPoint +-
// depth/2 normal (not on the surfaces). `converged` stays true, iterations 0.
ContactPoint separatingAxisContact(const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, const Pose& p2, const Vec3& hintAxis = Vec3::Zero());

// How deep two placed super-ellipsoids overlap [m]: the pair's depth (cold start; the separating-axis contact where it
// does not converge), 0 when they do not overlap. For placing bodies, e.g. a cloud that must not overlap.
double overlapDepth(const ShapeParams& s1, const Pose& p1, const ShapeParams& s2, const Pose& p2);

// A super-ellipsoid (body 2) against the plane through planePoint with unit normal planeNormal, the half-space behind
// the plane being solid; body 1 is the plane. Deepest point = support point along -planeNormal; depth measured along
// planeNormal; contactPoint = the deepest point; normal = planeNormal.
ContactPoint superellipsoidPlane(const ShapeParams& s, const Pose& p, const Vec3& planePoint, const Vec3& planeNormal);

// A super-ellipsoid (body 2) against the triangle v0 v1 v2 (body 1, two-sided, zero thickness): face, edge and vertex
// contacts. normal points from the triangle towards the particle. Bit i of coplanarEdges marks edge (v_i, v_{i+1}) as
// shared with a coplanar neighbour: of the facets of a flat region (a split rectangle) only the one holding the deepest
// point of the merged face returns the contact, with that point's depth; the others return none (not overlapping).
// Exact for convex merged faces whose facets' angles at the ends of each shared edge are at most 90 degrees.
ContactPoint superellipsoidTriangle(const ShapeParams& s, const Pose& p, const Vec3& v0, const Vec3& v1, const Vec3& v2, unsigned coplanarEdges = 0);

// A super-ellipsoid (body 2) against a solid box (body 1) with given centre, orientation and half-extents, from the box
// point deepest in the particle as for a triangle: a face contact is exactly the plane contact of that face; at edges
// and corners point1 = that box point, normal = the particle's level-set normal there (from the box towards the
// particle), and no contact across the gap beyond them. Particle centre inside the box: the least-penetrated face's plane.
ContactPoint superellipsoidBox(const ShapeParams& s, const Pose& p, const Vec3& boxCentre, const Quat& boxOrientation, const Vec3& boxHalfExtents);

// A body at a contact, as the Hertz radii see it.
struct ContactSurface {
	const ShapeParams* shape { nullptr };             // nullptr: a flat boundary (zero curvature, does not bound the contact's width)
	Mat3               rotation { Mat3::Identity() }; // local -> global
	Vec3               localPoint { 0, 0, 0 };        // the body's contact point, local frame (put on the surface along its ray)
	bool               sphere { false };              // a sphere of radius halfLengths[0]: curvature 1/radius along every tangent
};

// The placed shape at the global point `globalPoint` of (or near) its surface.
ContactSurface surfaceAt(const ShapeParams& s, const Pose& p, const Vec3& globalPoint, bool sphere = false);

// Radii of Hertz's elliptical contact (HertzContact.hpp) between two bodies touching with unit `normal` at overlap
// `depth`, from their surfaces' curvature tensors at their contact points: principal relative curvatures in the
// tangent plane, each bounded below by depth / w^2 with w the half-width of the narrower particle along that principal
// direction (support extent; a contact cannot be wider than the bodies, which keeps flat faces finite), and both radii
// at least minRadius (sharp edges of blocky shapes).
HertzRadii contactHertzRadii(const ContactSurface& body1, const ContactSurface& body2, const Vec3& normal, double depth, double minRadius);

} // namespace sqmath
