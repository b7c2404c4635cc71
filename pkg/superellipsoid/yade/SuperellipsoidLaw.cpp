#include "SuperellipsoidLaw.hpp"
#include "Conversions.hpp"
#include "FunctorErrors.hpp"
#include "Superellipsoid.hpp"
#include <lib/pyutil/gil.hpp>
#include <core/Clump.hpp>
#include <core/InteractionLoop.hpp>
#include <core/Scene.hpp>
#include <pkg/common/Facet.hpp>
#include <algorithm>
#include <cmath>
#include <omp.h>
#include <stdexcept>
#include <superellipsoid/math/RigidRotation.hpp>

namespace yade {

YADE_PLUGIN((
        SuperellipsoidPhys)(SuperellipsoidSpringPhys)(SuperellipsoidTwistPhys)(Ip2_FrictMat_FrictMat_SuperellipsoidPhys)(Law2_SuperellipsoidGeom_SuperellipsoidPhys_HertzMindlin)(ContactRecorder)(ContactBookkeeper)(SuperellipsoidIntegrator));

namespace {
	// The linear law's rule, raised as Error: ValueError when an attribute is set, RuntimeError from O.step().
	template <class Error> void requireLinearStiffness(bool linear, Real normalStiffness)
	{
		if (linear && !(normalStiffness > 0))
			throw Error(
			        "Ip2_FrictMat_FrictMat_SuperellipsoidPhys: linear=True needs normalStiffness > 0 [N/m], got "
			        + std::to_string(normalStiffness));
	}

	void requireNonNegative(Real value, const char* name)
	{
		if (!(value >= 0 && std::isfinite(value)))
			throw std::invalid_argument(
			        std::string("Ip2_FrictMat_FrictMat_SuperellipsoidPhys: ") + name + " must be finite and >= 0, got " + std::to_string(value));
	}

	std::runtime_error needsSphereFunctor(const std::string& geometry)
	{
		return std::runtime_error(
		        "Ip2_FrictMat_FrictMat_SuperellipsoidPhys: the contacts of " + geometry
		        + " are not SuperellipsoidGeom and need sphereFunctor (e.g. Ip2_FrictMat_FrictMat_MindlinPhys).");
	}

	void requireRestitution(Real e, const char* name)
	{
		if (!(e > 0 && e <= 1))
			throw std::invalid_argument(
			        std::string("Ip2_FrictMat_FrictMat_SuperellipsoidPhys: ") + name + " must be in (0, 1], got " + std::to_string(e));
	}

	// Mass seen by the dashpot: the reduced mass, or the mass of the only dynamic body.
	Real effectiveMass(const Body& b1, const Body& b2)
	{
		const Real m1 = b1.state->mass, m2 = b2.state->mass;
		if (!b1.isDynamic()) return m2;
		if (!b2.isDynamic()) return m1;
		return m1 * m2 / (m1 + m2);
	}

	// Moment of inertia of a body about `axis` through the contact point at `branch` from its centre (parallel-axis
	// theorem); infinite when fixed.
	Real inertiaAboutContact(const Body& b, const Vector3r& branch, const Vector3r& axis)
	{
		if (!b.isDynamic()) return std::numeric_limits<Real>::infinity();
		const State&   s           = *b.state;
		const Vector3r localAxis   = s.ori.conjugate() * axis;
		const Real     aboutCentre = localAxis.cwiseProduct(localAxis).dot(s.inertia);
		return aboutCentre + s.mass * branch.cross(axis).squaredNorm();
	}

	// Effective inertia of relative rotation about `axis` (unit) through the contact, 1/I = 1/I_1 + 1/I_2, of the bodies
	// that carry the masses of members 1 and 2 (the geometry's branches start at the members' centres, body 2's
	// periodic image included).
	Real
	relativeInertia(const Body& member1, const Body& carrier1, const Body& member2, const Body& carrier2, const SuperellipsoidGeom& g, const Vector3r& axis)
	{
		const Vector3r branch1 = &member1 == &carrier1 ? g.branch1 : g.branch1 + (member1.state->pos - carrier1.state->pos);
		const Vector3r branch2 = &member2 == &carrier2 ? g.branch2 : g.branch2 + (member2.state->pos - carrier2.state->pos);
		return 1 / (1 / inertiaAboutContact(carrier1, branch1, axis) + 1 / inertiaAboutContact(carrier2, branch2, axis));
	}

	// About the direction of relative rolling (0 when there is none).
	Real rollingInertia(const Body& member1, const Body& carrier1, const Body& member2, const Body& carrier2, const SuperellipsoidGeom& g)
	{
		const Vector3r rolling = g.relativeAngularVelocity - g.relativeAngularVelocity.dot(g.normal) * g.normal;
		return rolling.squaredNorm() == 0 ? 0 : relativeInertia(member1, carrier1, member2, carrier2, g, rolling.normalized());
	}

	// Lever of the rolling resistance: the Hertz radius R*, which is the radius of Ai et al.'s spheres, bounded by the
	// branches combined as radii, 1/R = 1/|b1| + 1/|b2| (a body that does not move counting as flat): R* of flat faces
	// grows as the faces' width squared over the overlap, which would give a lever far beyond the bodies and a rolling
	// spring too stiff for the time step. A sphere's branch is its radius, so spheres keep R*.
	Real rollingRadius(const Body& carrier1, const Body& carrier2, const SuperellipsoidGeom& g)
	{
		const Real inverse = (carrier1.isDynamic() ? 1 / g.branch1.norm() : 0) + (carrier2.isDynamic() ? 1 / g.branch2.norm() : 0);
		return inverse > 0 ? std::min(g.hertzRadius, 1 / inverse) : g.hertzRadius;
	}

	// The springs of a facet's contact (the facet body 1) as a contact that continues on a coplanar neighbour takes them.
	PreviousContacts::FacetContact facetContactOf(Body::id_t facet, const SuperellipsoidGeom& geom, const SuperellipsoidTwistPhys& phys)
	{
		return { facet,
			 geom.normal,
			 phys.elasticShearForce,
			 phys.rollingMoment,
			 phys.elasticOverlap,
			 phys.forceCoefficient,
			 phys.forceExponent,
			 phys.stiffnessRadius,
			 phys.ks,
			 phys.rollingStiffness,
			 phys.twistingMoment,
			 phys.twistingStiffness,
			 phys.age };
	}

	// A new contact of a particle with a facet continues its previous contact with a coplanar neighbour facet (the flat
	// contact crossed their shared edge): same plane, so the springs carry over as they are.
	void inheritCoplanarHistory(
	        const PreviousContacts& previous, Body::id_t particle, Body::id_t facet, const SuperellipsoidGeom& geom, SuperellipsoidTwistPhys& phys)
	{
		if (const auto* before = previous.coplanarFacetContact(particle, facet, geom.normal)) {
			phys.elasticShearForce = before->elasticShearForce;
			phys.rollingMoment     = before->rollingMoment;
			phys.elasticOverlap    = before->elasticOverlap;
			phys.forceCoefficient  = before->forceCoefficient;
			phys.forceExponent     = before->forceExponent;
			phys.stiffnessRadius   = before->stiffnessRadius;
			phys.ks                = before->ks;
			phys.rollingStiffness  = before->rollingStiffness;
			phys.twistingMoment    = before->twistingMoment;
			phys.twistingStiffness = before->twistingStiffness;
			phys.age               = before->age;
		}
	}

	// Mass of the body that moves: a clump member's clump carries the mass.
	// The body whose mass a contact of `b` moves: its clump, or itself (also for a member whose clump this scene lacks, as
	// a yade.mpy subdomain holding a mirror of another subdomain's member).
	const Body& massCarrier(const shared_ptr<Body>& b, Scene* scene)
	{
		const bool  known = b->isClumpMember() && size_t(b->clumpId) < scene->bodies->size();
		const Body* clump = known ? Body::byId(b->clumpId, scene).get() : nullptr;
		return clump ? *clump : *b;
	}
}

void Ip2_FrictMat_FrictMat_SuperellipsoidPhys::postLoad(Ip2_FrictMat_FrictMat_SuperellipsoidPhys&)
{
	requireRestitution(restitution, "restitution");
	if (shearRestitution >= 0) requireRestitution(shearRestitution, "shearRestitution");
	requireNonNegative(normalStiffness, "normalStiffness");
	requireNonNegative(shearStiffnessRatio, "shearStiffnessRatio");
	requireNonNegative(rollingFriction, "rollingFriction");
	requireNonNegative(rollingDamping, "rollingDamping");
	requireLinearStiffness<std::invalid_argument>(linear, normalStiffness);
}

void Ip2_FrictMat_FrictMat_SuperellipsoidPhys::requireUsableWith(const IGeomDispatcher& geometry) const
{
	requireLinearStiffness<std::runtime_error>(linear, normalStiffness);
	if (sphereFunctor) return;
	for (const auto& f : geometry.functors)
		if (!dynamic_cast<const Ig2_Superellipsoid_Base*>(f.get())) throw needsSphereFunctor(f->getClassName());
}

// YADE asserts that an Ip2 made the physics: the cases that would throw here are refused before the loop by
// requireUsableWith (SuperellipsoidCollider calls it), so an exception here is a bug, not bad input.
void Ip2_FrictMat_FrictMat_SuperellipsoidPhys::go(const shared_ptr<Material>& m1, const shared_ptr<Material>& m2, const shared_ptr<Interaction>& interaction)
{
	if (interaction->phys) return;
	if (!dynamic_cast<SuperellipsoidGeom*>(interaction->geom.get())) {
		if (!sphereFunctor) throw needsSphereFunctor(interaction->geom->getClassName());
		sphereFunctor->scene = scene;
		sphereFunctor->go(m1, m2, interaction);
		return;
	}
	requireRestitution(restitution, "restitution");
	const Real es = shearRestitution < 0 ? restitution : shearRestitution;
	requireRestitution(es, "shearRestitution");
	requireLinearStiffness<std::runtime_error>(linear, normalStiffness);
	const auto& mat1             = static_cast<const FrictMat&>(*m1);
	const auto& mat2             = static_cast<const FrictMat&>(*m2);
	auto        phys             = shared_ptr<SuperellipsoidTwistPhys>(new SuperellipsoidTwistPhys);
	phys->tangensOfFrictionAngle = math::tan(math::min(mat1.frictionAngle, mat2.frictionAngle));
	phys->effectiveYoung         = sqmath::effectiveYoung(mat1.young, mat1.poisson, mat2.young, mat2.poisson);
	phys->effectiveShear         = sqmath::effectiveShear(mat1.young, mat1.poisson, mat2.young, mat2.poisson);
	phys->linear                 = linear;
	phys->rollingFriction        = rollingFriction;
	phys->rollingDamping         = rollingDamping;
	if (twistingResistance) phys->twistingModulus = sqmath::torsionalShear(mat1.young, mat1.poisson, mat2.young, mat2.poisson);
	phys->overlapRelaxation = overlapRelaxation;
	if (linear) {
		phys->linearNormalStiffness = normalStiffness;
		phys->linearShearStiffness  = shearStiffnessRatio * normalStiffness;
		phys->dampingNormal         = sqmath::linearDampingRatio(restitution);
		phys->dampingShear          = sqmath::linearDampingRatio(es);
	} else {
		phys->dampingNormal = sqmath::hertzDampingRatio(restitution);
		phys->dampingShear  = sqmath::hertzDampingRatio(es);
	}
	interaction->phys = phys;
}

bool Law2_SuperellipsoidGeom_SuperellipsoidPhys_HertzMindlin::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* interaction)
{
	return functorErrors::guarded("Law2_SuperellipsoidGeom_SuperellipsoidPhys_HertzMindlin", [&] { return applyForces(ig, ip, interaction); });
}

namespace {
	sqmath::ContactParameters parametersOf(const SuperellipsoidTwistPhys& phys)
	{
		sqmath::ContactParameters p;
		p.model             = phys.linear ? sqmath::NormalModel::linear : sqmath::NormalModel::hertzMindlin;
		p.effectiveYoung    = phys.effectiveYoung;
		p.effectiveShear    = phys.effectiveShear;
		p.normalStiffness   = phys.linearNormalStiffness;
		p.shearStiffness    = phys.linearShearStiffness;
		p.dampingNormal     = phys.dampingNormal;
		p.dampingShear      = phys.dampingShear;
		p.friction          = phys.tangensOfFrictionAngle;
		p.rollingFriction   = phys.rollingFriction;
		p.rollingDamping    = phys.rollingDamping;
		p.twistingModulus   = phys.twistingModulus;
		p.overlapRelaxation = phys.overlapRelaxation;
		return p;
	}

	// The springs' state (tangential vectors rotated into the current contact plane); with `dashpots`, also the dashpots'
	// forces of the previous step, which only the energy bookkeeping needs.
	sqmath::ContactHistory historyOf(const SuperellipsoidTwistPhys& phys, const SuperellipsoidGeom& geom, bool dashpots)
	{
		sqmath::ContactHistory h;
		h.elasticShearForce = toMath(geom.rotateTangential(phys.elasticShearForce));
		h.rollingMoment     = toMath(geom.rotateTangential(phys.rollingMoment));
		h.normal            = { phys.elasticOverlap, phys.forceCoefficient, phys.forceExponent, phys.stiffnessRadius };
		h.shearStiffness    = phys.ks;
		h.rollingStiffness  = phys.rollingStiffness;
		h.twistingMoment    = phys.twistingMoment;
		h.twistingStiffness = phys.twistingStiffness;
		h.age               = phys.age;
		if (dashpots && phys.forceCoefficient > 0) {
			h.previousNormalDamping   = phys.normalForce.norm() - h.normal.force();
			h.previousShearDamping    = toMath(geom.rotateTangential(phys.shearForce - phys.elasticShearForce));
			h.previousRollingDamping  = toMath(geom.rotateTangential(phys.rollingDampingMoment));
			h.previousTwistingDamping = phys.twistingDampingMoment;
		}
		return h;
	}

	void keepHistory(SuperellipsoidTwistPhys& phys, const sqmath::ContactHistory& h)
	{
		phys.elasticShearForce     = toYade(h.elasticShearForce);
		phys.rollingMoment         = toYade(h.rollingMoment);
		phys.elasticOverlap        = h.normal.overlap;
		phys.forceCoefficient      = h.normal.coefficient;
		phys.forceExponent         = h.normal.exponent;
		phys.stiffnessRadius       = h.normal.radius;
		phys.rollingStiffness      = h.rollingStiffness;
		phys.twistingMoment        = h.twistingMoment;
		phys.twistingStiffness     = h.twistingStiffness;
		phys.twistingDampingMoment = h.previousTwistingDamping;
		phys.age                   = h.age;
		phys.rollingDampingMoment  = toYade(h.previousRollingDamping);
	}

	// Work [J] that moving bodies which the integrator does not move by forces (walls, facets turned by a
	// RotationEngine, ...) do on the contact in this step: `force` and `moment` act on body 2, their reactions on body 1.
	Real boundaryWork(
	        const Body&               b1,
	        const Body&               carrier1,
	        const Body&               b2,
	        const Body&               carrier2,
	        const SuperellipsoidGeom& g,
	        const Vector3r&           force,
	        const Vector3r&           moment)
	{
		Real power = 0;
		if (!carrier1.isDynamic()) power += force.dot(b1.state->vel + b1.state->angVel.cross(g.branch1)) + moment.dot(b1.state->angVel);
		if (!carrier2.isDynamic()) power -= force.dot(b2.state->vel + b2.state->angVel.cross(g.branch2)) + moment.dot(b2.state->angVel);
		return power;
	}

	// Whether the law has not yet made the contact's spring: a new contact, or one of a scene saved before the spring
	// existed (then made from the geometry).
	bool springNotMade(const SuperellipsoidTwistPhys& phys) { return !(phys.forceCoefficient > 0); }

	// The physics of a contact as the law keeps it: a SuperellipsoidPhys or SuperellipsoidSpringPhys of a scene saved
	// before their successors' state existed is replaced by a SuperellipsoidTwistPhys with their values (a spring not
	// saved is then made from the geometry; no twisting resistance).
	SuperellipsoidTwistPhys& springPhysOf(shared_ptr<IPhys>& ip)
	{
		if (ip->getClassIndex() == SuperellipsoidTwistPhys::getClassIndexStatic()) return static_cast<SuperellipsoidTwistPhys&>(*ip);
		auto upgraded = shared_ptr<SuperellipsoidTwistPhys>(new SuperellipsoidTwistPhys);
		if (const auto* spring = dynamic_cast<const SuperellipsoidSpringPhys*>(ip.get())) static_cast<SuperellipsoidSpringPhys&>(*upgraded) = *spring;
		else
			static_cast<SuperellipsoidPhys&>(*upgraded) = static_cast<const SuperellipsoidPhys&>(*ip);
		ip = upgraded;
		return *upgraded;
	}
}

bool Law2_SuperellipsoidGeom_SuperellipsoidPhys_HertzMindlin::applyForces(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* interaction)
{
	auto& geom = static_cast<SuperellipsoidGeom&>(*ig);
	auto& phys = springPhysOf(ip);
	if (geom.penetrationDepth == sqmath::noContactDepth) return false; // a coplanar facet took the contact over
	const shared_ptr<Body>& b1 = Body::byId(interaction->getId1(), scene);
	const shared_ptr<Body>& b2 = Body::byId(interaction->getId2(), scene);
	if ((b1->isClumpMember() || b2->isClumpMember()) && !metClumpContact.load(std::memory_order_relaxed))
		metClumpContact.store(true, std::memory_order_relaxed);

	sqmath::ContactKinematics k;
	k.depth                          = geom.penetrationDepth;
	k.normal                         = toMath(geom.normal);
	k.previousNormal                 = toMath(geom.previousNormal());
	k.depthIsExact                   = geom.depthIsExact;
	k.hertzRadius                    = geom.hertzRadius;
	k.forceExponent                  = geom.forceExponent;
	k.contactRadius                  = geom.contactRadius;
	const Body& carrier1             = massCarrier(b1, scene);
	const Body& carrier2             = massCarrier(b2, scene);
	k.effectiveMass                  = effectiveMass(carrier1, carrier2);
	const PreviousContacts* previous = previousContacts && previousContacts->iter == scene->iter ? previousContacts.get() : nullptr;
	// The other contacts between the same two bodies at the previous step (this one's kn is 0 when it is new).
	if (previous && (b1->isClumpMember() || b2->isClumpMember()))
		k.parallelStiffness = std::max(Real(0), previous->stiffnessBetween(carrier1.id, carrier2.id) - phys.kn);
	if (previous && springNotMade(phys) && isFacet(*b1)) inheritCoplanarHistory(*previous, b2->id, b1->id, geom, phys);
	k.rollingInertia          = phys.rollingFriction > 0 ? rollingInertia(*b1, carrier1, *b2, carrier2, geom) : 0;
	k.rollingRadius           = phys.rollingFriction > 0 ? rollingRadius(carrier1, carrier2, geom) : 0;
	k.twistingInertia         = phys.twistingModulus > 0 ? relativeInertia(*b1, carrier1, *b2, carrier2, geom, geom.normal) : 0;
	k.relativeVelocity        = toMath(geom.relativeVelocity);
	k.relativeAngularVelocity = toMath(geom.relativeAngularVelocity);
	k.dt                      = scene->dt;
	k.bookEnergy              = scene->trackEnergy;

	sqmath::ContactHistory      history = historyOf(phys, geom, scene->trackEnergy);
	const sqmath::ContactForces f       = sqmath::contactForces(parametersOf(phys), k, history);
	keepHistory(phys, history);
	phys.normalForce = toYade(f.normalForce);
	phys.shearForce  = toYade(f.shearForce);
	phys.kn          = f.normalStiffness;
	phys.ks          = f.shearStiffness;
	phys.sliding     = f.sliding;
	if (scene->trackEnergy) {
		energy.add(*scene, f.energy); // the tangential springs' energy released at the end included
		energy.addBoundaryWork(
		        *scene, scene->dt * boundaryWork(*b1, carrier1, *b2, carrier2, geom, phys.normalForce + phys.shearForce, toYade(f.moment)));
	}
	// A contact ends when the bodies part and its normal spring is released (the elastic overlap may outlast the
	// geometric one by its drift: the force still pushes until the energy is given back).
	if (geom.penetrationDepth <= 0 && !(phys.elasticOverlap > 0)) return false;
	balance.count(interaction->linIx, scene->interactions->size());
	if (loggingStep == scene->iter && isFacet(*b1))
		facetContactLog[omp_get_thread_num() % facetContactLog.size()].push_back({ b2->id, facetContactOf(b1->id, geom, phys) });

	// The force on body 2 acts at the contact point; body 1 gets the reaction.
	const Vector3r force  = phys.normalForce + phys.shearForce;
	const Vector3r moment = toYade(f.moment);
	scene->forces.addForce(b2->id, force);
	scene->forces.addTorque(b2->id, geom.branch2.cross(force) + moment);
	scene->forces.addForce(b1->id, -force);
	scene->forces.addTorque(b1->id, -geom.branch1.cross(force) - moment);
	return true;
}

namespace {
	enum EnergyTerm {
		elasticTerm,
		normalDampingTerm,
		shearDampingTerm,
		frictionTerm,
		rollingTerm,
		twistingTerm,
		relaxationTerm,
		stiffnessTerm,
		boundaryTerm,
		energyTerms
	};
	const char* const energyNames[energyTerms] = { "elastPotential", "normDampDissip",    "shearDampDissip",           "plastDissip", "rollDissip",
		                                       "twistDissip",    "overlapRelaxation", "tangentialStiffnessChange", "boundaryWork" };
}

void ContactEnergyTracker::lookUpIds(Scene& scene)
{
	if (lookedUpAt.load(std::memory_order_acquire) == scene.iter) return;
#pragma omp critical(superellipsoidEnergyIds)
	{
		if (lookedUpAt.load(std::memory_order_relaxed) != scene.iter) {
			for (int t = 0; t < energyTerms; ++t) {
				ids[t] = -1;
				scene.energy->findId(energyNames[t], ids[t], /*reset every step*/ t == elasticTerm);
			}
			lookedUpAt.store(scene.iter, std::memory_order_release);
		}
	}
}

void ContactEnergyTracker::add(Scene& scene, const sqmath::ContactEnergy& e)
{
	lookUpIds(scene);
	const Real values[] = { e.elastic, e.normalDamping, e.shearDamping, e.friction, e.rolling, e.twisting, e.relaxation, e.stiffnessChange };
	for (int t = 0; t <= stiffnessTerm; ++t)
		if (values[t] != 0 || t == elasticTerm) scene.energy->energies.add(ids[t], values[t]);
}

// As gravWork: minus the work done on the particles, so that O.energy.total() is conserved.
void ContactEnergyTracker::addBoundaryWork(Scene& scene, Real work)
{
	if (work == 0) return;
	lookUpIds(scene);
	scene.energy->energies.add(ids[boundaryTerm], -work);
}

LoopBalanceCounters::LoopBalanceCounters()
        : perThread(std::max(1, omp_get_max_threads()))
{
}

void LoopBalanceCounters::count(int containerIndex, std::size_t interactions)
{
	const int  threads = omp_get_num_threads();
	PerThread& t       = perThread[omp_get_thread_num() % perThread.size()];
	++t.contacts;
	t.inFirstPiece += std::size_t(containerIndex) < sqmath::firstPieceSize(interactions, threads);
	t.threads = threads;
}

LoopBalanceCounters::Totals LoopBalanceCounters::takeTotals()
{
	Totals sum;
	for (const auto& t : perThread) {
		sum.contacts += t.contacts;
		sum.inFirstPiece += t.inFirstPiece;
		sum.threads = std::max(sum.threads, t.threads);
	}
	std::fill(perThread.begin(), perThread.end(), PerThread());
	return sum;
}

const PreviousContacts::FacetContact* PreviousContacts::coplanarFacetContact(Body::id_t particle, Body::id_t facet, const Vector3r& normal) const
{
	const auto found = facetContacts.find(particle);
	if (found == facetContacts.end()) return nullptr;
	const FacetContact* lowest = nullptr;
	for (const FacetContact& c : found->second)
		if (c.facet != facet && c.normal.dot(normal) > 1 - 1e-9 && (!lowest || c.facet < lowest->facet)) lowest = &c;
	return lowest;
}

namespace {
	// The plugin's contact laws in an interaction loop, appended to `laws`.
	void superellipsoidLawsOf(const InteractionLoop& loop, std::vector<Law2_SuperellipsoidGeom_SuperellipsoidPhys_HertzMindlin*>& laws)
	{
		for (const auto& law : loop.lawDispatcher->functors)
			if (auto* ours = dynamic_cast<Law2_SuperellipsoidGeom_SuperellipsoidPhys_HertzMindlin*>(law.get())) laws.push_back(ours);
	}

	// The plugin's contact laws in the scene's interaction loops.
	std::vector<Law2_SuperellipsoidGeom_SuperellipsoidPhys_HertzMindlin*> superellipsoidLaws(const Scene& scene)
	{
		std::vector<Law2_SuperellipsoidGeom_SuperellipsoidPhys_HertzMindlin*> laws;
		for (const auto& engine : scene.engines)
			if (const auto* loop = dynamic_cast<const InteractionLoop*>(engine.get())) superellipsoidLawsOf(*loop, laws);
		return laws;
	}

	// Gives every interaction loop that holds the plugin's law a ContactRecorder if it has none (a scene saved before the
	// recorder existed, whose ContactBookkeeper made the record after the loop).
	void addMissingRecorders(Scene& scene)
	{
		for (const auto& engine : scene.engines) {
			auto* loop = dynamic_cast<InteractionLoop*>(engine.get());
			if (!loop) continue;
			std::vector<Law2_SuperellipsoidGeom_SuperellipsoidPhys_HertzMindlin*> laws;
			superellipsoidLawsOf(*loop, laws);
			const bool recorded = std::any_of(loop->callbacks.begin(), loop->callbacks.end(), [](const shared_ptr<IntrCallback>& c) {
				return dynamic_cast<const ContactRecorder*>(c.get());
			});
			if (!laws.empty() && !recorded) loop->callbacks.push_back(shared_ptr<IntrCallback>(new ContactRecorder));
		}
	}

	// YADE's VTKRecorder crashes on the plugin's contacts: its 'stress' recorder casts every contact's geometry to
	// ScGeom, which SuperellipsoidGeom is not, and its 'intr' recorder (2023.02a) looks up only one end of a contact among
	// the spheres it wrote, so a contact with a wall, facet or super-ellipsoid reads past its table; 'all', its
	// default, holds both. Refused before it meets a contact (its header needs VTK's, so its recorders are read through
	// its Python attributes, once per recorder).
	void refuseCrashingRecorders(const Scene& scene, std::set<const Engine*>& checked)
	{
		for (const auto& engine : scene.engines) {
			if (!engine || engine->getClassName() != "VTKRecorder" || !checked.insert(engine.get()).second) continue;
			bool crashes = false;
			{
				gilLock                     lock;
				const boost::python::object recorders = engine->pyDict()["recorders"];
				for (long i = 0; i < boost::python::len(recorders); ++i) {
					const std::string name = boost::python::extract<std::string>(recorders[i]);
					crashes                = crashes || name == "stress" || name == "intr" || name == "all";
				}
			}
			if (crashes)
				throw std::runtime_error(
				        "VTKRecorder: its 'stress' recorder reads every contact as YADE's ScGeom, which the plugin's SuperellipsoidGeom is "
				        "not, and its 'intr' recorder misreads contacts with bodies it did not write (walls, facets, super-ellipsoids): "
				        "both would crash ('all', its default, holds them); use superellipsoid.export.VtkRecorder, which writes "
				        "super-ellipsoids and the contact network, or list VTKRecorder's recorders without them (e.g. ['spheres'])");
		}
	}

	// Whether the last interaction loop gave one thread too many of the laws' contacts in its first piece (their counts
	// read and cleared).
	bool firstPieceOverloaded(const std::vector<Law2_SuperellipsoidGeom_SuperellipsoidPhys_HertzMindlin*>& laws, Real tolerance)
	{
		bool overloaded = false;
		for (auto* law : laws) {
			const auto t = law->balance.takeTotals();
			overloaded   = sqmath::firstPieceOverloaded(t.inFirstPiece, t.contacts, t.threads, tolerance) || overloaded;
		}
		return overloaded;
	}
}

namespace {
	// A stride that its collider no longer watches (removed from O.engines, or dead) ends here: the facet functors stop
	// setting pairs aside and those they set aside are set back (FacetColliderInfo).
	void endUnwatchedStrides(Scene& scene)
	{
		bool unwatched = false;
		for (const auto& engine : scene.engines)
			if (const auto* loop = dynamic_cast<const InteractionLoop*>(engine.get()))
				for (const auto& f : loop->geomDispatcher->functors) {
					auto* facetFunctor = dynamic_cast<FacetColliderInfo*>(f.get());
					if (facetFunctor && facetFunctor->strideWakesPairs && facetFunctor->strideStep != scene.iter) {
						facetFunctor->strideWakesPairs = false;
						unwatched                      = true;
					}
				}
		if (unwatched) wakeSetAsidePairs(scene);
	}
}

IntrCallback::FuncPtr ContactRecorder::stepInit()
{
	endUnwatchedStrides(*scene);
	const auto laws = superellipsoidLaws(*scene);
	// the previous loop's laws say whether it met a clump member's contact; without a record of the previous step in
	// this process (the first step, after O.load) the pass is made anyway
	bool scan = lastIter != scene->iter - 1;
	for (auto* law : laws)
		scan = law->metClumpContact.exchange(false) || scan;
	auto record = boost::make_shared<PreviousContacts>(scene->iter);
	if (scan) recordContacts(*record);
	else
		replayFacetContacts(laws, *record);
	for (auto* law : laws) {
		law->previousContacts = record;
		law->facetContactLog.resize(std::max(1, omp_get_max_threads()));
		for (auto& thread : law->facetContactLog)
			thread.clear(); // keeps the capacity
		law->loggingStep = scene->iter;
	}
	lastIter = scene->iter;
	return nullptr; // nothing to do per interaction
}

void ContactBookkeeper::action()
{
	functorErrors::rethrowRecorded(); // what the interaction loop's functors met
	refuseCrashingRecorders(*scene, checkedVtkRecorders);
	if (!recordersChecked) {
		addMissingRecorders(*scene);
		recordersChecked = true;
	}
	const auto laws       = superellipsoidLaws(*scene);
	const bool overloaded = firstPieceOverloaded(laws, balanceTolerance); // every step: it clears the counts
	// The order drifts over hundreds of steps, and a rearrangement touches every interaction: at most every 50 steps.
	const bool due = lastRebalanceIter < 0 || scene->iter < lastRebalanceIter /* time reset */ || scene->iter - lastRebalanceIter >= 50;
	if (overloaded && due) {
		interleaveInteractions();
		lastRebalanceIter = scene->iter;
		++rebalanced;
	}
}

void ContactBookkeeper::interleaveInteractions()
{
	constexpr std::size_t                blocks    = 64;
	InteractionContainer&                container = *scene->interactions;
	const std::lock_guard<std::mutex>    lock(container.drawloopmutex); // the 3D view iterates the container
	const std::size_t                    n     = container.size();
	const std::vector<std::size_t>       order = sqmath::interleavedBlockOrder(n, blocks);
	std::vector<shared_ptr<Interaction>> old(n);
	for (std::size_t i = 0; i < n; ++i)
		old[i] = std::move(container[i]);
	for (std::size_t i = 0; i < n; ++i) {
		container[i]        = std::move(old[order[i]]);
		container[i]->linIx = int(i);
	}
}

void ContactRecorder::recordContacts(PreviousContacts& record) const
{
	for (const auto& I : *scene->interactions) {
		if (!I->isReal()) continue;
		const auto* phys = dynamic_cast<const SuperellipsoidTwistPhys*>(I->phys.get());
		if (!phys) continue;
		const shared_ptr<Body>& b1 = Body::byId(I->getId1(), scene);
		const shared_ptr<Body>& b2 = Body::byId(I->getId2(), scene);
		if (b1->isClumpMember() || b2->isClumpMember()) record.addStiffness(massCarrier(b1, scene).id, massCarrier(b2, scene).id, phys->kn);
		if (isFacet(*b1)) record.addFacetContact(b2->id, facetContactOf(b1->id, static_cast<const SuperellipsoidGeom&>(*I->geom), *phys));
	}
}

void ContactRecorder::replayFacetContacts(const std::vector<Law2_SuperellipsoidGeom_SuperellipsoidPhys_HertzMindlin*>& laws, PreviousContacts& record)
{
	for (const auto* law : laws)
		for (const auto& thread : law->facetContactLog)
			for (const auto& [particle, contact] : thread)
				record.addFacetContact(particle, contact);
}

/* SuperellipsoidIntegrator */

bool SuperellipsoidIntegrator::integratesItsRotation(const Body& b) const
{
	if (b.isClumpMember() || !b.isAspherical() || (b.state->blockedDOFs & State::DOF_RXRYRZ) != State::DOF_NONE) return false;
	if (mask > 0 && !b.maskCompatible(mask)) return false;
#ifdef YADE_MPI
	if (scene->subdomain != b.subdomain || b.getIsSubdomain() || b.getIsFluidDomainBbox()) return false;
#endif
	return true;
}

// NewtonIntegrator::updateEnergy takes an aspherical body's rotational energy as 1/2 w.(R^T I R) w, R its orientation
// (local -> global); it is 1/2 L.(R I^-1 R^T) L, L the angular momentum (the step's mean w gives it to O(dt) only). The
// difference goes into the same entry before NewtonIntegrator adds its own.
void SuperellipsoidIntegrator::correctKineticEnergy()
{
	Real error = 0;
	for (const auto& b : *scene->bodies) {
		if (!b || b->isClumpMember() || !b->isAspherical() || (mask > 0 && !b->maskCompatible(mask))) continue;
#ifdef YADE_MPI
		if (scene->subdomain != b->subdomain || b->getIsSubdomain() || b->getIsFluidDomainBbox()) continue;
#endif
		const State& s = *b->state;
		error += sqmath::rotationalEnergy(toMath(s.ori), toMath(s.inertia), toMath(s.angMom)) - 0.5 * (s.ori * s.angVel).cwiseAbs2().dot(s.inertia);
	}
	if (error == 0) return;
	int id = -1;
	scene->energy->findId(kinSplit ? "kinRot" : "kinetic", id, /*reset every step*/ true);
	scene->energy->energies.add(id, error);
}

void SuperellipsoidIntegrator::action()
{
	if (scene->trackEnergy) correctKineticEnergy();
	const bool rotate = symplecticRotation && exactAsphericalRot && !densityScaling;
	if (rotate) {
		rotated.clear();
		for (const auto& b : *scene->bodies)
			if (b && integratesItsRotation(*b)) rotated.push_back({ b->id, b->state->ori });
	}
	NewtonIntegrator::action();
	if (!rotate) return;
	const long n = long(rotated.size());
#pragma omp parallel for schedule(static)
	for (long i = 0; i < n; ++i) {
		const shared_ptr<Body>& b     = Body::byId(rotated[i].id, scene);
		State&                  s     = *b->state;
		const sqmath::Quat      start = toMath(rotated[i].orientation);
		const sqmath::Quat      q     = sqmath::freeRotation(start, toMath(s.inertia), toMath(s.angMom), scene->dt);
		s.ori                         = toYade(q);
		s.angVel                      = toYade(sqmath::meanAngularVelocity(start, q, scene->dt)); // as vel, the step's
		if (b->isClump()) Clump::moveMembers(b, scene, static_cast<NewtonIntegrator*>(this));
	}
#ifdef YADE_OPENMP
	for (const Real v : threadMaxVelocitySq) // the members' displacements, for the collider
		maxVelocitySq = math::max(maxVelocitySq, v);
#endif
}

} // namespace yade
