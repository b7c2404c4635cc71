// YADE adapter for the super-ellipsoid shape and its bound functor. The geometry itself lives in math/ (Eigen only).
#pragma once
#include <core/Dispatching.hpp>
#include <core/Shape.hpp>
#include <pkg/common/InsertionSortCollider.hpp>
#include <omp.h>
#include <superellipsoid/math/SuperellipsoidGeometry.hpp>

namespace yade {

class Superellipsoid : public Shape {
public:
	virtual ~Superellipsoid() = default;
	// Loading a derived shape calls this before the derived attributes are read: the derived postLoad rebuilds it.
	void postLoad(Superellipsoid&)
	{
		if (getClassIndex() == getClassIndexStatic()) rebuild();
	}

	// Geometry in the math library's terms (valid after postLoad), in the shape's frame, and the cached enclosing radius.
	const sqmath::ShapeParams& params() const { return shapeParams; }
	Real                       boundingRadius() const { return enclosingRadius; }
	bool                       isSphere() const;
	// The rotation from the shape's frame (that of params()) to the body's, whose axes are principal axes of inertia:
	// the identity but for a poly-super-ellipsoid with products of inertia (hasShapeFrame false then).
	const Quaternionr& shapeFrame() const { return frame; }
	bool               hasShapeFrame() const { return framed; }
	// The orientation of the shape's frame for a body of orientation `bodyOrientation` (what the math's Pose takes).
	Quaternionr shapeOrientation(const Quaternionr& bodyOrientation) const { return framed ? Quaternionr(bodyOrientation * frame) : bodyOrientation; }

	Real     volume() const;
	Vector3r principalInertia(Real density) const;
	Real     insideOutside(const Vector3r& localPoint) const;
	Vector3r gradient(const Vector3r& localPoint) const;
	Vector3r normal(const Vector3r& localPoint) const;
	Vector3r supportPoint(const Vector3r& localDirection) const;
	Vector3r surfacePoint(Real eta, Real omega) const;
	// (vertices, triangles): the closed surface mesh of sqmath::surfaceMesh, local frame, for Python (VTK export).
	boost::python::tuple surfaceMesh(int subdivisions) const;
	Real                 overlapDepth(
	                        const Vector3r&       position,
	                        const Quaternionr&    orientation,
	                        const Superellipsoid& other,
	                        const Vector3r&       otherPosition,
	                        const Quaternionr&    otherOrientation) const;


protected:
	// Remakes params() from the attributes: std::invalid_argument (the previous values kept) when they are invalid.
	virtual void rebuild();
	void         setShape(const sqmath::ShapeParams& params, const Quaternionr& shapeFrame);
	// Vectors between the body's frame (Python's local coordinates) and the shape's.
	sqmath::Vec3 toShapeFrame(const Vector3r& v) const;
	Vector3r     toBodyFrame(const sqmath::Vec3& v) const;

private:
	sqmath::ShapeParams shapeParams;
	Real                enclosingRadius { 0 };
	Quaternionr         frame { Quaternionr::Identity() };
	bool                framed { false };

	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(Superellipsoid, Shape,
		"Super-ellipsoid particle shape (Barr 1981), defined in the body's local frame by the inside-outside function "
		":math:`F(x,y,z) = (|x/a|^{s_2} + |y/b|^{s_2})^{s_1/s_2} + |z/c|^{s_1} - 1` (negative inside). "
		":math:`s_1 = s_2 = 2` is an ellipsoid, larger indices are blockier (towards a box), :math:`a=b=c` with :math:`s_1=s_2=2` is a sphere. "
		"The body's orientation maps local to global axes. Supported shape indices: 2 to 10; indices below 1 are non-convex, "
		"indices in [1, 2) have edges that the Newton contact solver cannot handle: both are rejected with ValueError, as are "
		"non-positive or non-finite half-lengths. Build bodies with ``superellipsoid.superellipsoid()``, which sets mass, inertia "
		"and :yref:`Body.aspherical` from the exact volume and moments.",
		((Vector3r, halfLengths, Vector3r(1, 1, 1), Attr::triggerPostLoad, "Half-lengths (a, b, c) along the local x, y, z axes [m]."))
		((Vector2r, shapeIndices, Vector2r(2, 2), Attr::triggerPostLoad, "Shape indices (s1, s2) [-]: s1 shapes the local z profile (north-south), s2 the x-y cross-section (east-west). 2 to 10.")),
		/*ctor*/ createIndex(); postLoad(*this);,
		/*py*/
		.def("volume", &Superellipsoid::volume, "Exact volume [m^3] (closed form with Beta functions).")
		.def("principalInertia", &Superellipsoid::principalInertia, (boost::python::arg("density") = 1.0),
		     "Exact principal moments of inertia about the body's axes through the centre of mass [kg m^2] for the given density [kg/m^3]; with the default density 1 this is the geometric inertia [m^5].")
		.def("insideOutside", &Superellipsoid::insideOutside, (boost::python::arg("point")), "Inside-outside function F [-] at a point in local coordinates [m]: < 0 inside, 0 on the surface.")
		.def("gradient", &Superellipsoid::gradient, (boost::python::arg("point")), "Gradient of F [1/m] at a point in local coordinates [m].")
		.def("normal", &Superellipsoid::normal, (boost::python::arg("point")), "Outward unit normal (local) of the level set of F through a local point.")
		.def("supportPoint", &Superellipsoid::supportPoint, (boost::python::arg("direction")), "The surface point (local, m) farthest along a local direction, where the outward normal is that direction.")
		.def("surfacePoint", &Superellipsoid::surfacePoint, (boost::python::arg("eta"), boost::python::arg("omega")), "Surface point (local, m) at Barr's parametric angles eta in [-pi/2, pi/2], omega in [-pi, pi] [rad].")
		.def("surfaceMesh", &Superellipsoid::surfaceMesh, (boost::python::arg("subdivisions") = 12),
		     "Closed triangle mesh of the surface in local coordinates: (vertices [m] as a list of Vector3, triangles as a list of vertex index triples wound counter-clockwise seen from outside). Every edge is shared by two triangles and no vertex is repeated. The vertices are a box lattice (``subdivisions`` cells along the shortest half-length, proportionally more along the others, at most twice) projected onto the surface, evenly spread on round and blocky shapes; the enclosed volume is within 1 % of :yref:`volume<Superellipsoid.volume>` at the default 12. ValueError outside 1 to 64.")
		.def("boundingRadius", &Superellipsoid::boundingRadius, "Radius of the smallest sphere centred on the body enclosing the shape [m].")
		.def("smallestHalfLength", +[](const Superellipsoid& s) { return Real(sqmath::smallestHalfLength(s.params())); }, "The smallest half-length [m] (of the six of a :yref:`PolySuperellipsoid`).")
		.def("isSphere", &Superellipsoid::isSphere, "True when a = b = c and s1 = s2 = 2 (never for a :yref:`PolySuperellipsoid`).")
		.def("shapeFrame", +[](const Superellipsoid& s) { return Quaternionr(s.shapeFrame()); },
		     "Rotation from the shape's frame (that of the half-lengths) to the body's, whose axes are principal axes of inertia: the identity but for a :yref:`PolySuperellipsoid` whose inertia tensor has products. Local coordinates of every method are the body's.")
		.def("overlapDepth", &Superellipsoid::overlapDepth, (boost::python::arg("position"), boost::python::arg("orientation"), boost::python::arg("other"), boost::python::arg("otherPosition"), boost::python::arg("otherOrientation")),
		     "How deep this shape, placed at position [m] with orientation (local to global), and ``other``, placed at otherPosition with otherOrientation, overlap [m]: the contact solver's depth from a cold start (the separating-axis overlap where it does not converge, which never misses an overlap), 0 when they do not overlap. For placing bodies without overlaps; ``superellipsoid.pack`` uses it.")
	);
	// clang-format on
	REGISTER_CLASS_INDEX(Superellipsoid, Shape);
};
REGISTER_SERIALIZABLE(Superellipsoid);

class PolySuperellipsoid : public Superellipsoid {
public:
	virtual ~PolySuperellipsoid() = default;
	void postLoad(PolySuperellipsoid&) { rebuild(); }
	// Where the eight pieces meet, body frame [m] (the body's centre is the centre of mass).
	Vector3r octantOrigin() const { return toBodyFrame(params().octantOrigin); }
	Matrix3r inertiaTensor(Real density) const;

protected:
	void rebuild() override;

	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(PolySuperellipsoid, Superellipsoid,
		"Poly-super-ellipsoid particle shape (Zhao & Zhao 2019): eight octant pieces of super-ellipsoids that share the "
		"shape indices, each with the half-lengths of its side of each axis, :yref:`halfLengths<Superellipsoid.halfLengths>` "
		"along +x, +y, +z and :yref:`negativeHalfLengths<PolySuperellipsoid.negativeHalfLengths>` along -x, -y, -z of the "
		"shape's frame: continuous and convex, for eggs, grains and tablets with one domed face. The pieces meet at "
		":yref:`octantOrigin<PolySuperellipsoid.octantOrigin>`, off the body's centre, which is the centre of mass. Where "
		"two axes are asymmetric the inertia tensor of the shape's frame has products: the body's frame is then its principal "
		"frame, rotated from the shape's by :yref:`shapeFrame<Superellipsoid.shapeFrame>`, and every method takes and returns "
		"body-frame coordinates. Equal half-lengths on both sides give the super-ellipsoid's geometry (to round-off). "
		"Build bodies with ``superellipsoid.polySuperellipsoid()``.",
		((Vector3r, negativeHalfLengths, Vector3r(1, 1, 1), Attr::triggerPostLoad, "Half-lengths along the shape frame's -x, -y, -z axes [m] (:yref:`halfLengths<Superellipsoid.halfLengths>` along +x, +y, +z)."))
		,
		/*ctor*/ createIndex(); rebuild();,
		/*py*/
		.def("octantOrigin", &PolySuperellipsoid::octantOrigin, "Where the eight pieces meet, in the body's frame [m] (its origin is the centre of mass).")
		.def("inertiaTensor", &PolySuperellipsoid::inertiaTensor, (boost::python::arg("density") = 1.0),
		     "Inertia tensor about the centre of mass in the shape's frame [kg m^2] for the given density [kg/m^3]: with products of inertia where two axes are asymmetric; its eigenvalues are :yref:`principalInertia<Superellipsoid.principalInertia>`.")
	);
	// clang-format on
	REGISTER_CLASS_INDEX(PolySuperellipsoid, Superellipsoid);
};
REGISTER_SERIALIZABLE(PolySuperellipsoid);

class Bo1_Superellipsoid_Aabb : public BoundFunctor {
public:
	void go(const shared_ptr<Shape>& shape, shared_ptr<Bound>& bound, const Se3r& se3, const Body* body) override;
	// Per body id, the orientation its bound was made for (owned and sized by SuperellipsoidCollider; none without one).
	std::vector<Quaternionr>* boundOrientations { nullptr };
	FUNCTOR1D(Superellipsoid);
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(Bo1_Superellipsoid_Aabb, BoundFunctor,
		"Creates the exact :yref:`Aabb` of a rotated :yref:`Superellipsoid` from its support function (not from a bounding sphere). "
		"The collider's verlet distance (sweep length) is added by the bound dispatcher as for YADE's other shapes; "
		":yref:`rotationMargin<Bo1_Superellipsoid_Aabb.rotationMargin>` adds room for rotation (set by :yref:`SuperellipsoidCollider`).",
		((Real, aabbEnlargeFactor, ((void)"deactivated", -1), , "Relative enlargement of the bounding box about the body's centre; deactivated if negative."))
		((Real, rotationMargin, 0, , "Rotation [rad] the box stays valid for: each half-extent grows by rotationMargin times the bounding radius, up to the bounding radius."))
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(Bo1_Superellipsoid_Aabb);

// What SuperellipsoidCollider tells the facet contact functors.
// - Per body id, the bit mask of a facet's edges shared with a coplanar facet (bit i: edge from vertex i to vertex i+1):
//   only one facet carries a flat contact across such an edge.
// - Its stride: while it is active, between two runs no body's centre moves farther than its bound's sweep length
//   along any axis, no super-ellipsoid turns by more than rotationMargin, and no facet that rested at the last run
//   moves (else the collider runs at once). A potential pair of such a facet whose clearance exceeds the particle's
//   travel stays apart until the next run, so a functor may set it aside (functorCache.geomExists false: the
//   interaction loop skips it); the collider sets every such pair back at its next run. The stride holds only in the
//   steps the collider watched (strideStep, written by its isActivated): a collider removed or made dead stops it, and
//   ContactRecorder then sets the pairs back (wakeSetAsidePairs).
class FacetColliderInfo {
public:
	unsigned edgesOf(Body::id_t facet) const { return table && size_t(facet) < table->size() ? (*table)[facet] : 0; }
	// Whether the pairs of this facet may be set aside in this step.
	bool mayBeSetAside(Body::id_t facet, long step) const
	{
		return strideWakesPairs && strideStep == step && facetAtRest && size_t(facet) < facetAtRest->size() && (*facetAtRest)[facet];
	}
	void countSetAside() const { ++setAsideCounts[omp_get_thread_num() % setAsideCounts.size()].n; }
	long pairsSetAside() const; // since the functor was made, all threads

	shared_ptr<const std::vector<unsigned char>> table;
	bool                                         strideWakesPairs { false };    // the collider sets aside pairs back at each run
	long                                         strideStep { -1 };             // the last step the collider watched
	Real                                         strideRotation { 0 };          // rotationMargin of that stride [rad]
	const std::vector<Quaternionr>*              boundOrientations { nullptr }; // per body id, the orientation its bound was made for
	const std::vector<unsigned char>*            facetAtRest { nullptr };       // per body id, 1: a facet at rest since the last run

private:
	struct alignas(64) Count {
		long n { 0 };
	};
	mutable std::vector<Count> setAsideCounts = std::vector<Count>(std::max(1, omp_get_max_threads()));
};

// FacetColliderInfo::pairsSetAside for Python, as a method of each facet functor.
template <class FacetFunctor> long pairsSetAsideOf(const FacetFunctor& f) { return f.pairsSetAside(); }

// Sets back the potential pairs a facet functor set aside (FacetColliderInfo); a pair whose shapes have no functor keeps
// its mark (it has no functor in its cache).
void wakeSetAsidePairs(Scene& scene);

class SuperellipsoidCollider : public InsertionSortCollider {
public:
	bool isActivated() override;
	void action() override;

private:
	void                                         refuseInvalidScene() const;
	void                                         shareWithFunctors();
	void                                         recordRestingFacets();
	bool                                         restingFacetMoved() const;
	bool                                         movedUnseen() const; // a body farther from its bound than its sweep length
	void                                         markWatched();
	shared_ptr<const std::vector<unsigned char>> coplanarEdges; // found again whenever the set of facet bodies changes
	size_t                                       facetsOfTable { 0 };
	std::vector<Quaternionr>                     boundOrientations;
	std::vector<Body::id_t>                      rotatingBodies; // the super-ellipsoids bounded by the last run, watched by isActivated
	struct RestingFacet {
		Body::id_t   id;
		Vector3r     pos;
		Quaternionr  ori;
		const Shape* shape; // the facet then (a shape replaced is a move)
		Vector3r     vertices[3];
	};
	std::vector<RestingFacet>                  restingFacets; // the facets at rest at the last run (with a stride), watched by isActivated
	std::vector<unsigned char>                 facetAtRest;   // per body id, 1 for those; shared with the facet functors
	std::vector<boost::weak_ptr<IGeomFunctor>> facetFunctors; // those it shared its stride with, told each step it watched

public:
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(SuperellipsoidCollider, InsertionSortCollider,
		"An :yref:`InsertionSortCollider` that also reruns when a :yref:`Superellipsoid` has rotated by more than "
		":yref:`rotationMargin<SuperellipsoidCollider.rotationMargin>` since its bound was made: YADE's collider only "
		"watches translations, while a rotating elongated particle changes its box in place. It gives its "
		":yref:`Bo1_Superellipsoid_Aabb` functors that margin, and a negative :yref:`verletDist<InsertionSortCollider.verletDist>` "
		"is relative to the smallest sphere radius or super-ellipsoid half-length (YADE's own counts spheres only). "
		"When facets are added, erased or replaced it also finds the edges shared by coplanar facets "
		"(e.g. the diagonals of ``geom.facetBox`` faces), so that a flat contact across such an edge is counted once. "
		"It also reruns when a facet that was at rest (not dynamic, no velocity) at its last run moves or gets a velocity, so "
		"that the facet functors may pass by the pairs of resting facets they proved apart for the rest of the stride. "
		"In a periodic cell (``O.periodic``, also sheared or deforming) the bounds are made in the cell's unsheared frame. "
		"It refuses, with RuntimeError from ``O.step()``/``O.run()``, a body with a non-finite position or orientation or a material other than FrictMat (the contact law serves FrictMat only), "
		"a sphere or super-ellipsoid whose enclosing sphere is wider than half the narrowest width of the periodic cell "
		"(two bodies would touch through two images, and YADE keeps one interaction per pair), "
		"and reports there the errors its bound functors met.",
		((Real, rotationMargin, 0.02, , "Rotation [rad] allowed between collider runs when the verlet stride is active (the bounds of super-ellipsoids carry that margin)."))
		((Real, superellipsoidVerletDist, 0, , "Verlet distance [m] that replaces :yref:`verletDist<InsertionSortCollider.verletDist>` at the first run whose scene holds super-ellipsoids (negative: relative to the smallest half-length or sphere radius); 0 keeps verletDist. Consumed by that run (set to 0). A super-ellipsoid's potential pairs are more numerous (its box is looser) and costlier than a sphere's, so a tighter margin pays for it while clumps of spheres lose by it; :yref:`engines()<superellipsoid.engines>` sets -0.03 (docs/performance.md)."))
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(SuperellipsoidCollider);

} // namespace yade
