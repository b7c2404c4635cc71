// Contact geometry of super-ellipsoids with each other, spheres, walls, facets and boxes: YADE adapters over
// math/PairContact (the deepest-point method of You & Zhao 2018), math/BoundaryContact and math/ContactHertzRadii.
#pragma once
#include "Superellipsoid.hpp"
#include <core/State.hpp>
#include <pkg/common/Box.hpp>
#include <pkg/common/Facet.hpp>
#include <pkg/common/Sphere.hpp>
#include <pkg/common/Wall.hpp>
#include <pkg/dem/DemXDofGeom.hpp>
#include <atomic>
#include <superellipsoid/math/ContactHertzRadii.hpp>
#include <superellipsoid/math/PairContact.hpp>
#include <vector>

namespace yade {

// Whether a body is a facet, for every test of the plugin (the contacts, the collider's stride, the coplanar table): the
// class index costs a virtual call, a dynamic_cast across YADE's libraries compares type names.
inline bool isFacet(const Body& b) { return b.shape && b.shape->getClassIndex() == Facet::getClassIndexStatic(); }

class SuperellipsoidGeom : public GenericSpheresContact {
public:
	virtual ~SuperellipsoidGeom() = default;
	// Rotation of the contact plane during the last step (normal change plus the mean twist about the normal): tangential
	// history vectors (shear force, rolling moment) are carried along by rotateTangential.
	Quaternionr tangentRotation { Quaternionr::Identity() };
	Vector3r    rotateTangential(const Vector3r& v) const;
	Vector3r    previousNormal() const { return tangentRotation.conjugate() * normal; } // the normal before the last step
	// Set by the functor every step (not saved): whether penetrationDepth is itself a potential whose gradient is the
	// normal at the contact point (spheres against spheres and boundaries), and the local exponent of the force law of
	// hertzRadius (d ln F / d ln depth: 1.5, 1 between flat faces).
	bool depthIsExact { false };
	Real forceExponent { 1.5 };

	// Updates the geometry from a solved contact; relative velocities use the true branch vectors.
	// `shift2` and `shiftVelocity2`: the position and velocity offsets of body 2's periodic image (zero without a cell).
	void
	update(const sqmath::ContactPoint& contact,
	       const State&                state1,
	       const State&                state2,
	       const Vector3r&             shift2,
	       const Vector3r&             shiftVelocity2,
	       Real                        dt,
	       const sqmath::HertzRadii&   radii,
	       bool                        depthIsExact,
	       bool                        isNew);

	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(SuperellipsoidGeom, GenericSpheresContact,
		"Geometry of a contact involving a :yref:`Superellipsoid`: deepest points, contact point, normal and overlap by the "
		"geometric-potential method; branch vectors from both centres to the contact point; the shear displacement increment "
		"from both bodies' linear and angular velocities at the contact point. "
		"As a :yref:`GenericSpheresContact`, :yref:`contactPoint<GenericSpheresContact.contactPoint>` is the midpoint of the two "
		"deepest points [m], :yref:`normal<GenericSpheresContact.normal>` the unit normal from body 1 towards body 2, and "
		":yref:`refR1<GenericSpheresContact.refR1>`, :yref:`refR2<GenericSpheresContact.refR2>` the distances [m] from the "
		"centres to the contact point, so that YADE's engines that read that class (PeriTriaxController, "
		"GlobalStiffnessTimeStepper) see this geometry.",
		((Real, penetrationDepth, 0, , "Overlap along the normal [m]; > 0 in contact."))
		((Vector3r, point1, Vector3r::Zero(), , "Deepest point of body 1 inside body 2 (global) [m]; for walls, facets and boxes the particle's deepest point's projection."))
		((Vector3r, point2, Vector3r::Zero(), , "Deepest point of body 2 inside body 1 (global) [m]."))
		((Vector3r, branch1, Vector3r::Zero(), , "Vector from body 1's centre to the contact point [m]."))
		((Vector3r, branch2, Vector3r::Zero(), , "Vector from body 2's centre to the contact point [m]."))
		((Vector3r, shearIncrement, Vector3r::Zero(), , "Tangential relative displacement of body 2 with respect to body 1 at the contact point during the last step [m]."))
		((Vector3r, relativeVelocity, Vector3r::Zero(), , "Velocity of body 2's material point at the contact relative to body 1's [m/s], in the middle of the last step (YADE's velocities are those of the half step: the branch vectors are the mean of the last two steps')."))
		((Vector3r, relativeAngularVelocity, Vector3r::Zero(), , "Angular velocity of body 2 minus that of body 1 [rad/s]."))
		((Real, hertzRadius, 0, , "Equivalent Hertz radius R* [m] of the normal force F = 4/3 E* sqrt(R*) depth^1.5, from Hertz's elliptical solution for the principal curvatures of both surfaces at the contact (see :yref:`Ig2_Superellipsoid_Base`)."))
		((Real, contactRadius, 0, , "Radius [m] such that the contact ellipse's semi-axes give a b = contactRadius * depth (Hertz's elliptical solution); the shear stiffness is 8 G* sqrt(a b)."))
		((int, iterations, 0, , "Newton iterations spent on this contact in the last step (0 for analytic boundaries)."))
		((bool, warmValid, false, , "Whether the warm-start points below hold a previous solution."))
		((Vector3r, warmLocal1, Vector3r::Zero(), , "Warm start: body 1's deepest point in its local frame [m]."))
		((Vector3r, warmLocal2, Vector3r::Zero(), , "Warm start: body 2's deepest point in its local frame [m]."))
		((bool, radiiReusable, false, , "Whether hertzRadius and contactRadius may be kept while the contact's points stay near radiiLocal1, radiiLocal2 (see :yref:`Ig2_Superellipsoid_Base.hertzRadiiTolerance`); false for radii that depend on the overlap (flat faces) and after a fallback solve."))
		((Vector3r, radiiLocal1, Vector3r::Zero(), , "Body 1's contact point, local frame, when the Hertz radii were last computed (zero for a wall, facet or box) [m]."))
		((Vector3r, radiiLocal2, Vector3r::Zero(), , "Body 2's contact point, local frame, when the Hertz radii were last computed [m].")),
		createIndex(); normal = Vector3r::UnitZ(); contactPoint = Vector3r::Zero(); refR1 = refR2 = 0;,
		/*py*/
	);
	// clang-format on
	REGISTER_CLASS_INDEX(SuperellipsoidGeom, GenericSpheresContact);
};
REGISTER_SERIALIZABLE(SuperellipsoidGeom);

// Per-thread counters of the Newton solver, merged on read (no atomics in the hot loop).
class SolverCounters {
public:
	SolverCounters();
	void                record(int iterations, bool converged);
	void                recordRadiiReused();
	boost::python::dict toDict() const;
	void                reset();
	long                failures() const;

private:
	struct alignas(64) PerThread {
		long solved { 0 }, failed { 0 }, iterations { 0 }, radiiReused { 0 };
		int  maxIterations { 0 };
	};
	std::vector<PerThread> perThread;
};

// Hertz radius bounds and contact storage of the SuperellipsoidGeom functors.
class Ig2_Superellipsoid_Base : public IGeomFunctor {
public:
	sqmath::HertzRadii
	hertzRadiiFor(const sqmath::ContactSurface& body1, const sqmath::ContactSurface& body2, const sqmath::ContactPoint& contact, Real sizeScale) const;
	// Stores a solved contact in the interaction; returns what IGeomFunctor::go must return.
	bool
	store(const sqmath::ContactPoint&    contact,
	      const State&                   s1,
	      const State&                   s2,
	      const Vector3r&                shift2,
	      const sqmath::HertzRadii&      radii,
	      bool                           depthIsExact,
	      bool                           force,
	      const shared_ptr<Interaction>& c);

	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(Ig2_Superellipsoid_Base, IGeomFunctor,
		"Base of the :yref:`SuperellipsoidGeom` functors. The Hertz radii come from Hertz's elliptical solution (Johnson 1985, "
		"4.2) for the principal relative curvatures :math:`k_1, k_2` (eigenvalues of the sum of both surfaces' curvature "
		"tensors in the contact plane): :yref:`hertzRadius<SuperellipsoidGeom.hertzRadius>` makes the normal force exact, "
		":yref:`contactRadius<SuperellipsoidGeom.contactRadius>` the contact ellipse's area; for spheres both are "
		":math:`1/k`. Flat faces (large shape indices: zero curvature) are bounded by the rule that a contact cannot be wider "
		"than the bodies: along each principal direction :math:`k \\geq \\delta / w^2`, with :math:`w` the particles' "
		"smaller half-width in that direction, which makes a flat face a contact linear in the overlap, "
		":math:`F = 4/3 E^* \\sqrt{w_1 w_2} \\delta`, the scaling of a flat punch. Both radii are at least "
		"minHertzRadiusFactor times the smaller particle's bounding radius (sharp edges). An error met inside the "
		"interaction loop is reported by :yref:`ContactBookkeeper` as a RuntimeError from ``O.step()``/``O.run()``.",
		((Real, minHertzRadiusFactor, 0.01, , "Lower bound of the Hertz radii, relative to the smaller particle's bounding radius [-]."))
		((Real, hertzRadiiTolerance, 1e-4, , "An existing contact keeps its Hertz radii while its points stay within hertzRadiiTolerance * min(a, b, c) of the smaller particle, on each body and in its frame, of where the radii were last computed [-]: the radii depend only on where the contact sits on each surface (not on the bodies' poses, nor on the overlap except on flat faces, which are always recomputed), so a settled bed skips most of their cost. The radii then lag by at most that move: the normal force changes by at most 5 * hertzRadiiTolerance relative over a move of that size anywhere on ellipsoids up to aspect 5 and on s = 4 bodies (worst near the poles of the most elongated; unit test Hertz.RadiiChangeLittleWithinTheReuseTolerance). Against walls, facets and boxes only the particle's point counts (the boundary is flat); sphere pairs ignore it (constant radius). 0 (or negative, or NaN): recomputed every step."))
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(Ig2_Superellipsoid_Base);

// Settings and statistics of the functors that solve for deepest points by Newton (super-ellipsoid pairs, sphere and
// super-ellipsoid); the boundary and sphere-sphere functors are analytic.
class Ig2_Superellipsoid_Newton : public Ig2_Superellipsoid_Base {
public:
	sqmath::SolverSettings settings() const;
	// Counts a Newton solve; logs the first failure only.
	void                record(const sqmath::ContactPoint& contact, Body::id_t id1, Body::id_t id2);
	SolverCounters      counters;
	std::atomic<bool>   failureLogged { false };
	boost::python::dict stats() const { return counters.toDict(); }
	void                resetStats() { counters.reset(); }

	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(Ig2_Superellipsoid_Newton, Ig2_Superellipsoid_Base,
		"Base of the functors that find deepest points by the Newton solver (deepest-point method of You & Zhao 2018).",
		((Real, relativeTolerance, 1e-6, , "Newton stops when its step is below relativeTolerance * min(a, b, c) of the smaller body [-]."))
		((int, maxIterations, 30, , "Iteration cap of each deepest-point Newton solve.")),
		/*ctor*/,
		.def("stats", &Ig2_Superellipsoid_Newton::stats, "Newton statistics since the last reset: dict with contactsSolved, meanIterations, maxIterations, failures, and radiiReused (contact steps that kept their Hertz radii, see :yref:`hertzRadiiTolerance<Ig2_Superellipsoid_Base.hertzRadiiTolerance>`).")
		.def("resetStats", &Ig2_Superellipsoid_Newton::resetStats, "Zero the Newton statistics.")
	);
	// clang-format on
	DECLARE_LOGGER;
};
REGISTER_SERIALIZABLE(Ig2_Superellipsoid_Newton);

#define SUPERELLIPSOID_IG2_GO                                                                                                                                  \
	bool go(const shared_ptr<Shape>&       shape1,                                                                                                         \
	        const shared_ptr<Shape>&       shape2,                                                                                                         \
	        const State&                   state1,                                                                                                         \
	        const State&                   state2,                                                                                                         \
	        const Vector3r&                shift2,                                                                                                         \
	        const bool&                    force,                                                                                                          \
	        const shared_ptr<Interaction>& c) override;

class Ig2_Superellipsoid_Superellipsoid_SuperellipsoidGeom : public Ig2_Superellipsoid_Newton {
public:
	SUPERELLIPSOID_IG2_GO
	// clang-format off
	YADE_CLASS_BASE_DOC(Ig2_Superellipsoid_Superellipsoid_SuperellipsoidGeom, Ig2_Superellipsoid_Newton,
		"Contact of two :yref:`Superellipsoid` bodies by the deepest-point method (You & Zhao 2018): the deepest point of each "
		"body inside the other minimises the other's potential on its surface (Lagrange multiplier, Newton-Raphson), "
		"warm-started from the previous step. Far pairs are rejected by bounding spheres and a separating-axis test first. "
		"A cold start that fails is retried from other starts (support points along the centre line and the previous normal, "
		"the surface points deepest in the other body). A solve that still does not converge, or a pair so deep that a "
		"centre is inside the other body, is counted in :yref:`stats<Ig2_Superellipsoid_Newton.stats>` (failures) and uses for "
		"that step the smallest support-function overlap over several axes (centre line, previous normal, both bodies' axes "
		"and their cross products), which is finite, never a gap while the bodies overlap, and pushes them apart.");
	// clang-format on
	FUNCTOR2D(Superellipsoid, Superellipsoid);
	DEFINE_FUNCTOR_ORDER_2D(Superellipsoid, Superellipsoid);
};
REGISTER_SERIALIZABLE(Ig2_Superellipsoid_Superellipsoid_SuperellipsoidGeom);

class Ig2_Sphere_Superellipsoid_SuperellipsoidGeom : public Ig2_Superellipsoid_Newton {
public:
	SUPERELLIPSOID_IG2_GO
	// clang-format off
	YADE_CLASS_BASE_DOC(Ig2_Sphere_Superellipsoid_SuperellipsoidGeom, Ig2_Superellipsoid_Newton,
		"Contact of a :yref:`Sphere` (body 1, also a clump member) with a :yref:`Superellipsoid` (body 2), by the same "
		"deepest-point method with the sphere as a super-ellipsoid of equal half-lengths and indices 2.");
	// clang-format on
	FUNCTOR2D(Sphere, Superellipsoid);
	DEFINE_FUNCTOR_ORDER_2D(Sphere, Superellipsoid);
};
REGISTER_SERIALIZABLE(Ig2_Sphere_Superellipsoid_SuperellipsoidGeom);

class Ig2_Wall_Superellipsoid_SuperellipsoidGeom : public Ig2_Superellipsoid_Base {
public:
	SUPERELLIPSOID_IG2_GO
	// clang-format off
	YADE_CLASS_BASE_DOC(Ig2_Wall_Superellipsoid_SuperellipsoidGeom, Ig2_Superellipsoid_Base,
		"Contact of a :yref:`Wall` (body 1) with a :yref:`Superellipsoid` (body 2), analytic: the deepest point is the support "
		"point towards the wall, the overlap is measured perpendicular to the wall and the contact acts at the deepest point. "
		"A wall with :yref:`sense<Wall.sense>` 0 acts on the side where the particle's centre is.");
	// clang-format on
	FUNCTOR2D(Wall, Superellipsoid);
	DEFINE_FUNCTOR_ORDER_2D(Wall, Superellipsoid);
};
REGISTER_SERIALIZABLE(Ig2_Wall_Superellipsoid_SuperellipsoidGeom);

class Ig2_Facet_Superellipsoid_SuperellipsoidGeom : public Ig2_Superellipsoid_Base, public FacetColliderInfo {
public:
	SUPERELLIPSOID_IG2_GO
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(Ig2_Facet_Superellipsoid_SuperellipsoidGeom, Ig2_Superellipsoid_Base,
		"Contact of a triangular :yref:`Facet` (body 1, two-sided, no thickness) with a :yref:`Superellipsoid` (body 2): "
		"face contacts at the particle's deepest point, edge and vertex contacts at the facet point deepest inside the particle. "
		"Across an edge shared with a coplanar facet (found by :yref:`SuperellipsoidCollider`) only the facet under the "
		"particle's deepest point makes the contact. A potential pair proven apart by more than the particle can travel before "
		"the collider's next run (its stride), with a facet at rest, is passed by until that run.", , ,
		.def("pairsSetAside", &pairsSetAsideOf<Ig2_Facet_Superellipsoid_SuperellipsoidGeom>, "How many times a potential pair was set aside for the rest of a stride, since the functor was made.")
	);
	// clang-format on
	FUNCTOR2D(Facet, Superellipsoid);
	DEFINE_FUNCTOR_ORDER_2D(Facet, Superellipsoid);
};
REGISTER_SERIALIZABLE(Ig2_Facet_Superellipsoid_SuperellipsoidGeom);

class Ig2_Box_Superellipsoid_SuperellipsoidGeom : public Ig2_Superellipsoid_Base {
public:
	SUPERELLIPSOID_IG2_GO
	// clang-format off
	YADE_CLASS_BASE_DOC(Ig2_Box_Superellipsoid_SuperellipsoidGeom, Ig2_Superellipsoid_Base,
		"Contact of a :yref:`Box` (body 1, e.g. from ``utils.box`` or ``utils.aabbWalls``) with a :yref:`Superellipsoid` "
		"(body 2), from the box point deepest in the particle: on a face exactly the plane contact of that face, at edges and "
		"corners the exact overlap, and no contact across the gap beyond an edge or corner. A particle whose centre is "
		"inside the box uses the least-penetrated face's plane.");
	// clang-format on
	FUNCTOR2D(Box, Superellipsoid);
	DEFINE_FUNCTOR_ORDER_2D(Box, Superellipsoid);
};
REGISTER_SERIALIZABLE(Ig2_Box_Superellipsoid_SuperellipsoidGeom);

// Spheres (free, or members of multi-sphere clumps) against spheres and boundaries, with the same geometry type, so that
// one Ip2 and one law give both particle models the same physics (damping from the clump's mass, Hertz radii, rolling).
class Ig2_Sphere_Sphere_SuperellipsoidGeom : public Ig2_Superellipsoid_Base {
public:
	SUPERELLIPSOID_IG2_GO
	// clang-format off
	YADE_CLASS_BASE_DOC(Ig2_Sphere_Sphere_SuperellipsoidGeom, Ig2_Superellipsoid_Base,
		"Contact of two :yref:`Sphere` bodies (free or clump members) as a :yref:`SuperellipsoidGeom`, analytic: normal along "
		"the centre line, overlap r1 + r2 - d, contact point midway between the two deepest points, Hertz radius r1 r2 / (r1 + r2). "
		"With it, :yref:`Law2_SuperellipsoidGeom_SuperellipsoidPhys_HertzMindlin` treats multi-sphere clumps and super-ellipsoids alike.");
	// clang-format on
	FUNCTOR2D(Sphere, Sphere);
	DEFINE_FUNCTOR_ORDER_2D(Sphere, Sphere);
};
REGISTER_SERIALIZABLE(Ig2_Sphere_Sphere_SuperellipsoidGeom);

class Ig2_Wall_Sphere_SuperellipsoidGeom : public Ig2_Superellipsoid_Base {
public:
	SUPERELLIPSOID_IG2_GO
	// clang-format off
	YADE_CLASS_BASE_DOC(Ig2_Wall_Sphere_SuperellipsoidGeom, Ig2_Superellipsoid_Base,
		"Contact of a :yref:`Wall` (body 1) with a :yref:`Sphere` (body 2) as a :yref:`SuperellipsoidGeom`, as "
		":yref:`Ig2_Wall_Superellipsoid_SuperellipsoidGeom` does for super-ellipsoids; Hertz radius = sphere radius.");
	// clang-format on
	FUNCTOR2D(Wall, Sphere);
	DEFINE_FUNCTOR_ORDER_2D(Wall, Sphere);
};
REGISTER_SERIALIZABLE(Ig2_Wall_Sphere_SuperellipsoidGeom);

class Ig2_Facet_Sphere_SuperellipsoidGeom : public Ig2_Superellipsoid_Base, public FacetColliderInfo {
public:
	SUPERELLIPSOID_IG2_GO
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(Ig2_Facet_Sphere_SuperellipsoidGeom, Ig2_Superellipsoid_Base,
		"Contact of a :yref:`Facet` (body 1) with a :yref:`Sphere` (body 2) as a :yref:`SuperellipsoidGeom`, as "
		":yref:`Ig2_Facet_Superellipsoid_SuperellipsoidGeom` does (one contact across edges shared by coplanar facets, pairs "
		"proven apart set aside for the rest of the collider's stride); Hertz radius = sphere radius on faces, edges and vertices alike.", , ,
		.def("pairsSetAside", &pairsSetAsideOf<Ig2_Facet_Sphere_SuperellipsoidGeom>, "How many times a potential pair was set aside for the rest of a stride, since the functor was made.")
	);
	// clang-format on
	FUNCTOR2D(Facet, Sphere);
	DEFINE_FUNCTOR_ORDER_2D(Facet, Sphere);
};
REGISTER_SERIALIZABLE(Ig2_Facet_Sphere_SuperellipsoidGeom);

class Ig2_Box_Sphere_SuperellipsoidGeom : public Ig2_Superellipsoid_Base {
public:
	SUPERELLIPSOID_IG2_GO
	// clang-format off
	YADE_CLASS_BASE_DOC(Ig2_Box_Sphere_SuperellipsoidGeom, Ig2_Superellipsoid_Base,
		"Contact of a :yref:`Box` (body 1) with a :yref:`Sphere` (body 2) as a :yref:`SuperellipsoidGeom`, as "
		":yref:`Ig2_Box_Superellipsoid_SuperellipsoidGeom` does; Hertz radius = sphere radius, as against a :yref:`Wall` "
		"(YADE's Ig2_Box_Sphere_ScGeom halves it).");
	// clang-format on
	FUNCTOR2D(Box, Sphere);
	DEFINE_FUNCTOR_ORDER_2D(Box, Sphere);
};
REGISTER_SERIALIZABLE(Ig2_Box_Sphere_SuperellipsoidGeom);

#undef SUPERELLIPSOID_IG2_GO

} // namespace yade
