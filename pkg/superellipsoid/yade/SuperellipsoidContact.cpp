#include "SuperellipsoidContact.hpp"
#include "Conversions.hpp"
#include "FunctorErrors.hpp"
#include <core/Interaction.hpp>
#include <core/Scene.hpp>
#include <omp.h>
#include <optional>
#include <superellipsoid/math/BoundaryContact.hpp>
#include <superellipsoid/math/ContactRejection.hpp>
#include <type_traits>

namespace yade {

YADE_PLUGIN((SuperellipsoidGeom)(Ig2_Superellipsoid_Base)(Ig2_Superellipsoid_Newton)(Ig2_Superellipsoid_Superellipsoid_SuperellipsoidGeom)(Ig2_Sphere_Superellipsoid_SuperellipsoidGeom)(Ig2_Wall_Superellipsoid_SuperellipsoidGeom)(Ig2_Facet_Superellipsoid_SuperellipsoidGeom)(Ig2_Box_Superellipsoid_SuperellipsoidGeom)(Ig2_Sphere_Sphere_SuperellipsoidGeom)(Ig2_Wall_Sphere_SuperellipsoidGeom)(Ig2_Facet_Sphere_SuperellipsoidGeom)(Ig2_Box_Sphere_SuperellipsoidGeom));

CREATE_LOGGER(Ig2_Superellipsoid_Newton);

namespace {
	// A placed body in the math's terms: a sphere, and a super-ellipsoid oriented as its shape's frame (shapeOrientation).
	sqmath::Pose poseOf(const State& s, const Vector3r& shift = Vector3r::Zero()) { return { toMath(s.pos + shift), toMath(s.ori) }; }
	sqmath::Pose poseOf(const Superellipsoid& shape, const State& s, const Vector3r& shift = Vector3r::Zero())
	{
		return { toMath(s.pos + shift), toMath(shape.shapeOrientation(s.ori)) };
	}
	const Superellipsoid& superellipsoidOf(const shared_ptr<Shape>& s) { return static_cast<const Superellipsoid&>(*s); }


	sqmath::ShapeParams sphereAsSuperellipsoid(Real radius) { return { sqmath::Vec3(radius, radius, radius), 2, 2 }; }

}

/* SuperellipsoidGeom */

namespace {
	// Rotation by `angle` about the unit `axis`. A step's twist is tiny: below 1e-3 rad the series of cos and sin of the
	// half angle, to the x^4 and x^5 terms, is exact to rounding (next terms < 1e-20), without a call to sincos.
	Quaternionr twistAbout(const Vector3r& axis, Real angle)
	{
		const Real x = 0.5 * angle, x2 = x * x;
		if (std::abs(angle) >= 1e-3) return Quaternionr(AngleAxisr(angle, axis));
		const Real c = 1 - x2 / 2 * (1 - x2 / 12), s = x * (1 - x2 / 6 * (1 - x2 / 20));
		return Quaternionr(c, s * axis.x(), s * axis.y(), s * axis.z());
	}
}

Vector3r SuperellipsoidGeom::rotateTangential(const Vector3r& v) const
{
	const Vector3r rotated = tangentRotation * v;
	return rotated - rotated.dot(normal) * normal; // remove round-off out of the contact plane
}

void SuperellipsoidGeom::update(
        const sqmath::ContactPoint& contact,
        const State&                s1,
        const State&                s2,
        const Vector3r&             shift2,
        const Vector3r&             shiftVelocity2,
        Real                        dt,
        const sqmath::HertzRadii&   radii,
        bool                        exactDepth,
        bool                        isNew)
{
	const Vector3r newNormal       = toYade(contact.normal);
	const Vector3r meanNormal      = normal + newNormal; // vanishes when the normal flips (a wall crossed): twist about the new one
	const Vector3r twistAxis       = isNew || meanNormal.squaredNorm() < 1e-12 ? newNormal : meanNormal.normalized();
	const Real     twist           = 0.5 * (s1.angVel + s2.angVel).dot(twistAxis) * dt;
	tangentRotation                = isNew ? Quaternionr::Identity() : twistAbout(newNormal, twist) * Quaternionr::FromTwoVectors(normal, newNormal);
	normal                         = newNormal;
	contactPoint                   = toYade(contact.contactPoint);
	point1                         = toYade(contact.point1);
	point2                         = toYade(contact.point2);
	penetrationDepth               = contact.depth;
	const Vector3r previousBranch1 = branch1, previousBranch2 = branch2;
	branch1 = contactPoint - s1.pos;
	branch2 = contactPoint - (s2.pos + shift2);
	refR1   = branch1.norm();
	refR2   = branch2.norm();
	// The velocities are those of the middle of the step (leapfrog): so are the branches, to second order.
	const Vector3r middle1            = isNew ? branch1 : Vector3r(0.5 * (branch1 + previousBranch1));
	const Vector3r middle2            = isNew ? branch2 : Vector3r(0.5 * (branch2 + previousBranch2));
	relativeVelocity                  = (s2.vel + shiftVelocity2 + s2.angVel.cross(middle2)) - (s1.vel + s1.angVel.cross(middle1));
	relativeAngularVelocity           = s2.angVel - s1.angVel;
	const Vector3r tangentialVelocity = relativeVelocity - relativeVelocity.dot(normal) * normal;
	shearIncrement                    = tangentialVelocity * dt;
	hertzRadius                       = radii.forceRadius;
	contactRadius                     = radii.contactRadius;
	forceExponent                     = radii.forceExponent;
	depthIsExact                      = exactDepth;
	iterations                        = contact.iterations;
}

/* SolverCounters */

SolverCounters::SolverCounters()
        : perThread(std::max(1, omp_get_max_threads()))
{
}

void SolverCounters::record(int iterations, bool converged)
{
	PerThread& t = perThread[omp_get_thread_num() % perThread.size()];
	++t.solved;
	t.iterations += iterations;
	t.maxIterations = std::max(t.maxIterations, iterations);
	if (!converged) ++t.failed;
}

void SolverCounters::recordRadiiReused() { ++perThread[omp_get_thread_num() % perThread.size()].radiiReused; }

long SolverCounters::failures() const
{
	long n = 0;
	for (const auto& t : perThread)
		n += t.failed;
	return n;
}

boost::python::dict SolverCounters::toDict() const
{
	long solved = 0, iterations = 0, radiiReused = 0;
	int  maxIterations = 0;
	for (const auto& t : perThread) {
		solved += t.solved;
		iterations += t.iterations;
		radiiReused += t.radiiReused;
		maxIterations = std::max(maxIterations, t.maxIterations);
	}
	boost::python::dict d;
	d["contactsSolved"] = solved;
	d["meanIterations"] = solved ? Real(iterations) / solved : 0.0;
	d["maxIterations"]  = maxIterations;
	d["failures"]       = failures();
	d["radiiReused"]    = radiiReused;
	return d;
}

void SolverCounters::reset() { std::fill(perThread.begin(), perThread.end(), PerThread()); }

/* Ig2_Superellipsoid_Base, Ig2_Superellipsoid_Newton */

sqmath::SolverSettings Ig2_Superellipsoid_Newton::settings() const { return { relativeTolerance, maxIterations }; }

sqmath::HertzRadii Ig2_Superellipsoid_Base::hertzRadiiFor(
        const sqmath::ContactSurface& body1, const sqmath::ContactSurface& body2, const sqmath::ContactPoint& contact, Real sizeScale) const
{
	return sqmath::contactHertzRadii(body1, body2, contact.normal, contact.depth, minHertzRadiusFactor * sizeScale);
}

void Ig2_Superellipsoid_Newton::record(const sqmath::ContactPoint& contact, Body::id_t id1, Body::id_t id2)
{
	counters.record(contact.iterations, contact.converged);
	if (!contact.converged && !failureLogged.exchange(true))
		LOG_WARN(
		        getClassName() << ": deepest-point Newton did not converge for bodies " << id1 << " and " << id2 << " at iteration " << scene->iter
		                       << " (the smallest separating-axis overlap is used for that step); further failures are only counted, see stats().");
}

bool Ig2_Superellipsoid_Base::store(
        const sqmath::ContactPoint&    contact,
        const State&                   s1,
        const State&                   s2,
        const Vector3r&                shift2,
        const sqmath::HertzRadii&      radii,
        bool                           depthIsExact,
        bool                           force,
        const shared_ptr<Interaction>& c)
{
	if (!contact.overlapping && !c->isReal() && !force) return false;
	if (!c->geom) c->geom = shared_ptr<SuperellipsoidGeom>(new SuperellipsoidGeom);
	const bool isNew = !c->isReal(); // a geometry kept for a potential pair holds no contact yet
	// Body 2's image in a periodic cell moves with the cell's velocity gradient on top of its own velocity.
	const Vector3r shiftVelocity2 = scene->isPeriodic ? scene->cell->intrShiftVel(c->cellDist) : Vector3r::Zero();
	static_cast<SuperellipsoidGeom&>(*c->geom).update(contact, s1, s2, shift2, shiftVelocity2, scene->dt, radii, depthIsExact, isNew);
	return true;
}

/* Ig2_Superellipsoid_Superellipsoid_SuperellipsoidGeom */

namespace {
	// Ig2_Superellipsoid_Base::hertzRadiiTolerance: the Hertz radii of an existing contact that still hold, its points
	// `local1`, `local2` (bodies' frames) being within `reach` [m] of where they were computed; else none.
	std::optional<sqmath::HertzRadii> keptRadii(const shared_ptr<Interaction>& c, const sqmath::Vec3& local1, const sqmath::Vec3& local2, Real reach)
	{
		if (!(reach > 0) || !c->isReal() || !c->geom) return std::nullopt;
		const auto& g      = static_cast<const SuperellipsoidGeom&>(*c->geom);
		const Real  reach2 = reach * reach;
		const bool  holds  = g.radiiReusable && (toMath(g.radiiLocal1) - local1).squaredNorm() <= reach2
		        && (toMath(g.radiiLocal2) - local2).squaredNorm() <= reach2;
		if (!holds) return std::nullopt;
		return sqmath::HertzRadii { g.hertzRadius, g.contactRadius, 1 };
	}

	// After a contact computed its radii at the points `local1`, `local2`: whether and where they may be kept.
	void rememberRadii(const shared_ptr<IGeom>& geom, const sqmath::Vec3& local1, const sqmath::Vec3& local2, bool reusable)
	{
		auto& g         = static_cast<SuperellipsoidGeom&>(*geom);
		g.radiiReusable = reusable;
		g.radiiLocal1   = toYade(local1);
		g.radiiLocal2   = toYade(local2);
	}

	// Carries the Newton warm start between the solver and the (serialised) geometry.
	sqmath::PairWarmStart warmStartOf(const shared_ptr<IGeom>& geom)
	{
		sqmath::PairWarmStart w;
		if (!geom) return w;
		const auto& g = static_cast<const SuperellipsoidGeom&>(*geom);
		w.valid       = g.warmValid;
		w.local1      = toMath(g.warmLocal1);
		w.local2      = toMath(g.warmLocal2);
		return w;
	}

	void saveWarmStart(const shared_ptr<IGeom>& geom, const sqmath::PairWarmStart& w)
	{
		if (!geom) return;
		auto& g      = static_cast<SuperellipsoidGeom&>(*geom);
		g.warmValid  = w.valid;
		g.warmLocal1 = toYade(w.local1);
		g.warmLocal2 = toYade(w.local2);
	}

	// Deepest-point solve of two placed super-ellipsoids with the interaction's warm start; a failed solve (or a centre
	// inside the other body) falls back to the smallest separating-axis overlap for this step (never a gap when the
	// bodies overlap) and restarts Newton cold next step.
	template <class Functor>
	bool solvePair(
	        Functor&                       functor,
	        const sqmath::ShapeParams&     p1,
	        const sqmath::Pose&            pose1,
	        const sqmath::ShapeParams&     p2,
	        const sqmath::Pose&            pose2,
	        bool                           sphere1, // body 1 is a sphere (constant curvature)
	        Real                           sizeScale,
	        const State&                   s1,
	        const State&                   s2,
	        const Vector3r&                shift2,
	        bool                           force,
	        const shared_ptr<Interaction>& c)
	{
		const sqmath::Vec3 previousNormal = c->geom ? toMath(static_cast<const SuperellipsoidGeom&>(*c->geom).normal) : sqmath::Vec3::Zero();
		if (!force && !c->isReal() && !sqmath::mayOverlap(p1, pose1, p2, pose2, 0, previousNormal)) return false;
		sqmath::PairWarmStart warm    = warmStartOf(c->geom);
		sqmath::ContactPoint  contact = sqmath::superellipsoidPair(p1, pose1, p2, pose2, warm, functor.settings(), previousNormal);
		functor.record(contact, c->getId1(), c->getId2());
		const bool solved = contact.converged;
		if (!solved) contact = sqmath::separatingAxisContact(p1, pose1, p2, pose2, previousNormal); // counted; never a gap when overlapping
		sqmath::HertzRadii                radii {};
		std::optional<sqmath::HertzRadii> kept;
		if (contact.depth > 0) { // also an existing contact that the solver no longer calls overlapping: the law acts on depth
			const Real reach = functor.hertzRadiiTolerance * std::min(sqmath::smallestHalfLength(p1), sqmath::smallestHalfLength(p2));
			if (solved) kept = keptRadii(c, warm.local1, warm.local2, reach);
			if (kept) {
				radii = *kept;
				functor.counters.recordRadiiReused();
			} else {
				radii = functor.hertzRadiiFor(
				        sqmath::surfaceAt(p1, pose1, contact.point1, sphere1),
				        sqmath::surfaceAt(p2, pose2, contact.point2),
				        contact,
				        sizeScale);
			}
		}
		if (!functor.store(contact, s1, s2, shift2, radii, false, force, c)) {
			// Not touching yet: keep the warm start, and the normal as the next step's candidate separating axis, on
			// the potential interaction through a geometry without physics.
			if (!c->geom) c->geom = shared_ptr<SuperellipsoidGeom>(new SuperellipsoidGeom);
			static_cast<SuperellipsoidGeom&>(*c->geom).normal = toYade(contact.normal);
			saveWarmStart(c->geom, warm);
			return false;
		}
		saveWarmStart(c->geom, warm);
		if (!kept) rememberRadii(c->geom, warm.local1, warm.local2, warm.valid && contact.depth > 0 && !radii.dependsOnDepth);
		return true;
	}
}

bool Ig2_Superellipsoid_Superellipsoid_SuperellipsoidGeom::go(
        const shared_ptr<Shape>&       shape1,
        const shared_ptr<Shape>&       shape2,
        const State&                   s1,
        const State&                   s2,
        const Vector3r&                shift2,
        const bool&                    force,
        const shared_ptr<Interaction>& c)
{
	return functorErrors::guarded("Ig2_Superellipsoid_Superellipsoid_SuperellipsoidGeom", [&] {
		const Superellipsoid &b1 = superellipsoidOf(shape1), &b2 = superellipsoidOf(shape2);
		const Real            sizeScale = std::min(b1.boundingRadius(), b2.boundingRadius());
		return solvePair(*this, b1.params(), poseOf(b1, s1), b2.params(), poseOf(b2, s2, shift2), false, sizeScale, s1, s2, shift2, force, c);
	});
}

bool Ig2_Sphere_Superellipsoid_SuperellipsoidGeom::go(
        const shared_ptr<Shape>&       shape1,
        const shared_ptr<Shape>&       shape2,
        const State&                   s1,
        const State&                   s2,
        const Vector3r&                shift2,
        const bool&                    force,
        const shared_ptr<Interaction>& c)
{
	return functorErrors::guarded("Ig2_Sphere_Superellipsoid_SuperellipsoidGeom", [&] {
		const Real            radius    = static_cast<const Sphere&>(*shape1).radius;
		const Superellipsoid& b2        = superellipsoidOf(shape2);
		const Real            sizeScale = std::min(radius, b2.boundingRadius());
		return solvePair(
		        *this, sphereAsSuperellipsoid(radius), poseOf(s1), b2.params(), poseOf(b2, s2, shift2), true, sizeScale, s1, s2, shift2, force, c);
	});
}

/* Spheres */

bool Ig2_Sphere_Sphere_SuperellipsoidGeom::go(
        const shared_ptr<Shape>&       shape1,
        const shared_ptr<Shape>&       shape2,
        const State&                   s1,
        const State&                   s2,
        const Vector3r&                shift2,
        const bool&                    force,
        const shared_ptr<Interaction>& c)
{
	return functorErrors::guarded("Ig2_Sphere_Sphere_SuperellipsoidGeom", [&] {
		const Real     r1 = static_cast<const Sphere&>(*shape1).radius, r2 = static_cast<const Sphere&>(*shape2).radius;
		const Vector3r d        = s2.pos + shift2 - s1.pos;
		const Real     distance = d.norm();
		if (!force && !c->isReal() && distance >= r1 + r2) return false;
		sqmath::ContactPoint contact;
		contact.normal       = distance > 0 ? toMath(d / distance) : sqmath::Vec3::UnitZ();
		contact.depth        = r1 + r2 - distance;
		contact.overlapping  = contact.depth > 0;
		contact.point1       = toMath(s1.pos) + r1 * contact.normal;
		contact.point2       = toMath(s2.pos + shift2) - r2 * contact.normal;
		contact.contactPoint = 0.5 * (contact.point1 + contact.point2);
		const Real radius    = r1 * r2 / (r1 + r2);
		return store(contact, s1, s2, shift2, { radius, radius, 1 }, true, force, c);
	});
}

/* Boundaries: analytic, body 1 is flat (zero curvature) */

namespace {
	// A particle as the boundary functors see it: its shape in the math library's terms, its bounding radius, whether
	// it is a sphere (constant curvature), and the super-ellipsoid (none for a sphere).
	struct Particle {
		sqmath::ShapeParams   params;
		Real                  boundingRadius;
		const Superellipsoid* shape; // null for a sphere
		bool                  isSphere() const { return shape == nullptr; }
	};
	Particle particleOf(const Superellipsoid& s) { return { s.params(), s.boundingRadius(), &s }; }
	Particle particleOf(const Sphere& s) { return { sphereAsSuperellipsoid(s.radius), s.radius, nullptr }; }

	template <class Functor>
	bool storeBoundaryContact(
	        Functor&                       functor,
	        const sqmath::ContactPoint&    contact,
	        const Particle&                particle,
	        const sqmath::Pose&            pose,
	        const State&                   s1,
	        const State&                   s2,
	        const Vector3r&                shift2,
	        bool                           force,
	        const shared_ptr<Interaction>& c)
	{
		if (!contact.overlapping && !c->isReal() && !force) return false;
		if (contact.depth == sqmath::noContactDepth) { // no contact here at all: an existing one ends (the law removes it)
			if (c->geom) static_cast<SuperellipsoidGeom&>(*c->geom).penetrationDepth = contact.depth;
			return c->isReal();
		}
		// The boundary is flat: the radii depend on the particle's point only.
		const sqmath::Vec3 local = pose.orientation.conjugate() * (contact.point2 - pose.position);
		const auto         kept  = keptRadii(c, sqmath::Vec3::Zero(), local, functor.hertzRadiiTolerance * sqmath::smallestHalfLength(particle.params));
		const sqmath::HertzRadii radii = kept ? *kept
		                                      : functor.hertzRadiiFor(
		                                              sqmath::ContactSurface {},
		                                              sqmath::surfaceAt(particle.params, pose, contact.point2, particle.isSphere()),
		                                              contact,
		                                              particle.boundingRadius);
		if (!functor.store(contact, s1, s2, shift2, radii, particle.isSphere(), force, c)) return false;
		if (!kept) rememberRadii(c->geom, sqmath::Vec3::Zero(), local, contact.depth > 0 && !radii.dependsOnDepth);
		return true;
	}

	// Contacts of a wall or box (body 1, state s1) with a particle at `pose` (body 2).
	sqmath::ContactPoint contactWith(const Wall& wall, const State& s1, const Particle& particle, const sqmath::Pose& pose)
	{
		const int    axis  = wall.axis;
		const Real   side  = wall.sense != 0 ? Real(wall.sense) : (pose.position[axis] >= s1.pos[axis] ? 1. : -1.);
		sqmath::Vec3 plane = sqmath::Vec3::Zero();
		plane[axis]        = side;
		return sqmath::superellipsoidPlane(particle.params, pose, toMath(s1.pos), plane);
	}

	sqmath::ContactPoint contactWith(const Box& box, const State& s1, const Particle& particle, const sqmath::Pose& pose)
	{
		return sqmath::superellipsoidBox(particle.params, pose, toMath(s1.pos), toMath(s1.ori), toMath(box.extents));
	}

	// A facet in the global frame: its vertices and its normal. A facet without rotation (as utils.facet makes them)
	// takes its local vertices as they are, which the rotation would leave exactly so.
	struct Triangle {
		sqmath::Vec3 vertices[3];
		sqmath::Vec3 normal;
	};
	Triangle globalTriangle(const Facet& facet, const State& s1)
	{
		const auto& v = facet.vertices;
		if (s1.ori.coeffs() == Quaternionr::Identity().coeffs())
			return { { toMath(s1.pos + v[0]), toMath(s1.pos + v[1]), toMath(s1.pos + v[2]) }, toMath(facet.normal) };
		const Matrix3r rotation = s1.ori.toRotationMatrix();
		return { { toMath(s1.pos + rotation * v[0]), toMath(s1.pos + rotation * v[1]), toMath(s1.pos + rotation * v[2]) },
			 toMath(rotation * facet.normal) };
	}

	// A lower bound on the gap between a facet and the particle, found before the contact solver [m] (<= 0: they may
	// touch): the facet's plane beyond the enclosing sphere (a dot product: a slanted facet's box holds many particles
	// that its plane does not come near), else the particle short of the facet's point nearest its centre (the
	// neighbours of a facet in contact, nearly in its plane, whose edge searches would cost several times the contact's).
	Real clearanceOf(const Triangle& t, const Particle& particle, const sqmath::Pose& pose)
	{
		const Real plane = std::abs((pose.position - t.vertices[0]).dot(t.normal)) - particle.boundingRadius;
		if (plane > 0) return plane;
		return sqmath::triangleClearance(particle.params, particle.boundingRadius, pose, t.vertices[0], t.vertices[1], t.vertices[2]);
	}

	// How far the particle's surface may move before the collider's next run [m] (FacetColliderInfo); a sphere's turns
	// leave its surface where it is.
	Real travelBeforeNextRun(const FacetColliderInfo& stride, const Body& body, const Particle& particle)
	{
		const State& s         = *body.state;
		const Real   displaced = (s.pos - body.bound->refPos).norm();
		if (particle.isSphere()) return sqmath::strideTravel(displaced, body.bound->sweepLength, 0, 0, particle.boundingRadius);
		const auto* ref    = stride.boundOrientations;
		const bool  known  = ref && size_t(body.id) < ref->size();
		const Real  turned = known ? 2 * std::acos(std::min(Real(1), std::abs((*ref)[body.id].dot(s.ori)))) : M_PI;
		return sqmath::strideTravel(displaced, body.bound->sweepLength, turned, stride.strideRotation, particle.boundingRadius);
	}

	// Whether a potential pair of a facet and a particle is certainly apart (a positive clearance). Farther than the
	// collider's stride lets the particle travel before its next run, from a facet at rest till then, the pair is set aside
	// until then (FacetColliderInfo): a facet's potential pairs are mostly its box's particles far from its plane, and
	// stay so for many steps.
	template <class Functor> bool provenApart(const Functor& functor, const Triangle& t, const Particle& particle, const sqmath::Pose& pose, Interaction& c)
	{
		const Real clearance = clearanceOf(t, particle, pose);
		if (!(clearance > 0)) return false;
		if (functor.mayBeSetAside(c.getId1(), functor.scene->iter)) {
			const Body* body = Body::byId(c.getId2(), functor.scene).get();
			if (body && body->bound && clearance > travelBeforeNextRun(functor, *body, particle)) {
				c.functorCache.geomExists = false;
				functor.countSetAside();
			}
		}
		return true;
	}

	template <class BoundaryShape, class Functor>
	bool boundaryContact(
	        Functor&                       functor,
	        const Shape&                   boundary,
	        const Particle&                particle,
	        const State&                   s1,
	        const State&                   s2,
	        const Vector3r&                shift2,
	        bool                           force,
	        const shared_ptr<Interaction>& c)
	{
		const sqmath::Pose pose = particle.shape ? poseOf(*particle.shape, s2, shift2) : poseOf(s2, shift2);
		if constexpr (std::is_same_v<BoundaryShape, Facet>) {
			const Triangle t = globalTriangle(static_cast<const Facet&>(boundary), s1);
			if (!c->isReal() && !force && provenApart(functor, t, particle, pose, *c)) return false;
			const auto contact = sqmath::superellipsoidTriangle(
			        particle.params, pose, t.vertices[0], t.vertices[1], t.vertices[2], functor.edgesOf(c->getId1()));
			return storeBoundaryContact(functor, contact, particle, pose, s1, s2, shift2, force, c);
		} else {
			const auto contact = contactWith(static_cast<const BoundaryShape&>(boundary), s1, particle, pose);
			return storeBoundaryContact(functor, contact, particle, pose, s1, s2, shift2, force, c);
		}
	}
}

// Each boundary functor: the boundary's contact with body 2 seen as a Particle.
#define SUPERELLIPSOID_BOUNDARY_GO(Functor, BoundaryShape, ParticleShape)                                                                                      \
	bool Functor::go(                                                                                                                                      \
	        const shared_ptr<Shape>&       shape1,                                                                                                         \
	        const shared_ptr<Shape>&       shape2,                                                                                                         \
	        const State&                   s1,                                                                                                             \
	        const State&                   s2,                                                                                                             \
	        const Vector3r&                shift2,                                                                                                         \
	        const bool&                    force,                                                                                                          \
	        const shared_ptr<Interaction>& c)                                                                                                              \
	{                                                                                                                                                      \
		return functorErrors::guarded(#Functor, [&] {                                                                                                  \
			return boundaryContact<BoundaryShape>(                                                                                                 \
			        *this, *shape1, particleOf(static_cast<const ParticleShape&>(*shape2)), s1, s2, shift2, force, c);                             \
		});                                                                                                                                            \
	}

SUPERELLIPSOID_BOUNDARY_GO(Ig2_Wall_Superellipsoid_SuperellipsoidGeom, Wall, Superellipsoid)
SUPERELLIPSOID_BOUNDARY_GO(Ig2_Facet_Superellipsoid_SuperellipsoidGeom, Facet, Superellipsoid)
SUPERELLIPSOID_BOUNDARY_GO(Ig2_Box_Superellipsoid_SuperellipsoidGeom, Box, Superellipsoid)
SUPERELLIPSOID_BOUNDARY_GO(Ig2_Wall_Sphere_SuperellipsoidGeom, Wall, Sphere)
SUPERELLIPSOID_BOUNDARY_GO(Ig2_Facet_Sphere_SuperellipsoidGeom, Facet, Sphere)
SUPERELLIPSOID_BOUNDARY_GO(Ig2_Box_Sphere_SuperellipsoidGeom, Box, Sphere)
#undef SUPERELLIPSOID_BOUNDARY_GO

} // namespace yade
