// Contact law for SuperellipsoidGeom: Hertz-Mindlin (no slip) or linear spring-dashpot, restitution-based damping,
// Coulomb friction, optional rolling resistance; the force acts at the contact point (torque = branch x force, normal
// force included). The force computation is math/ContactLaw; this is the YADE adapter.
#pragma once
#include "SuperellipsoidContact.hpp"
#include <core/Callbacks.hpp>
#include <core/GlobalEngine.hpp>
#include <pkg/common/ElastMat.hpp>
#include <pkg/dem/FrictPhys.hpp>
#include <pkg/dem/NewtonIntegrator.hpp>
#include <array>
#include <atomic>
#include <set>
#include <superellipsoid/math/ContactLaw.hpp>
#include <superellipsoid/math/LoopBalance.hpp>
#include <unordered_map>
#include <vector>

namespace yade {

class SuperellipsoidPhys : public FrictPhys {
public:
	virtual ~SuperellipsoidPhys() = default;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR(SuperellipsoidPhys, FrictPhys,
		"Physics of a :yref:`SuperellipsoidGeom` contact: the parameters and the tangential history. "
		":yref:`normalForce<NormPhys.normalForce>` and :yref:`shearForce<NormShearPhys.shearForce>` are the forces on body 2; "
		":yref:`kn<NormPhys.kn>`, :yref:`ks<NormShearPhys.ks>` the current tangent stiffnesses. Contacts are made as "
		":yref:`SuperellipsoidTwistPhys`, which adds the normal and twisting springs; a scene saved before they existed holds this class, "
		"which the law replaces by a SuperellipsoidTwistPhys with the same values at its first step (its spring made from "
		"the geometry).",
		((bool, linear, false, , "Linear spring-dashpot instead of Hertz-Mindlin."))
		((Real, effectiveYoung, 0, , "Effective Young's modulus E* = 1/((1-nu1^2)/E1 + (1-nu2^2)/E2) [Pa] (Hertz-Mindlin)."))
		((Real, effectiveShear, 0, , "Effective shear modulus G* = 1/((2-nu1)/G1 + (2-nu2)/G2) [Pa] (Hertz-Mindlin)."))
		((Real, linearNormalStiffness, 0, , "Normal stiffness of the linear model [N/m]."))
		((Real, linearShearStiffness, 0, , "Shear stiffness of the linear model [N/m]."))
		((Real, dampingNormal, 0, , "Normal damping ratio beta_n [-], from the coefficient of restitution."))
		((Real, dampingShear, 0, , "Tangential damping ratio beta_s [-]."))
		((Real, rollingFriction, 0, Attr::triggerPostLoad, "Rolling resistance coefficient mu_r [-], finite and >= 0 (ValueError) (0: none)."))
		((Real, rollingDamping, sqmath::recommendedRollingDamping, , "Rolling dashpot ratio eta_r [-] (set by the Ip2)."))
		((Vector3r, elasticShearForce, Vector3r::Zero(), , "Elastic part of the shear force on body 2 [N] (history)."))
		((Vector3r, rollingMoment, Vector3r::Zero(), , "Spring part of the rolling resistance moment on body 2 [N m] (history)."))
		((bool, sliding, false, , "Whether the contact slid (Coulomb limit) in the last step.")),
		createIndex();
	);
	// clang-format on
	REGISTER_CLASS_INDEX(SuperellipsoidPhys, FrictPhys);
};
REGISTER_SERIALIZABLE(SuperellipsoidPhys);

class SuperellipsoidSpringPhys : public SuperellipsoidPhys {
public:
	virtual ~SuperellipsoidSpringPhys() = default;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR(SuperellipsoidSpringPhys, SuperellipsoidPhys,
		":yref:`SuperellipsoidPhys` and the state of the energy-consistent normal spring and of the dashpots (see "
		":yref:`Law2_SuperellipsoidGeom_SuperellipsoidPhys_HertzMindlin`). Contacts are made as "
		":yref:`SuperellipsoidTwistPhys`; a scene saved before it existed holds this class, which the law replaces at its "
		"first step (no twisting resistance for that contact).",
		((Real, overlapRelaxation, sqmath::defaultOverlapRelaxation, , "Contact durations over which elasticOverlap relaxes to the geometric overlap [-] (set by the Ip2)."))
		((Real, elasticOverlap, 0, , "Overlap of the elastic normal spring [m] (history): advanced every step by the relative normal velocity at the contact point, so that the spring's energy changes by exactly the work of its force, and rescaled at the same stored energy when the stiffness changes; equal to the geometric overlap for spheres. <= 0: no elastic force."))
		((Real, forceCoefficient, 0, , "Coefficient K of the normal spring F = K elasticOverlap^forceExponent [N/m^forceExponent] (Hertz: 4/3 E* sqrt(R*))."))
		((Real, forceExponent, 1.5, , "Exponent of the normal spring [-]: 1.5 (Hertz), 1 between flat faces and for the linear law."))
		((Real, stiffnessRadius, 0, , "The Hertz radius R* [m] from which forceCoefficient was made; a new radius from the geometry remakes the spring at the same stored energy."))
		((Real, rollingStiffness, 0, , "Stiffness k_r of the rolling spring in the last step [N m/rad]."))
		((Vector3r, rollingDampingMoment, Vector3r::Zero(), , "Dashpot part of the rolling resistance moment on body 2 in the last step [N m]."))
		((Real, age, 0, , "How long the contact has lasted [s].")),
		createIndex();
	);
	// clang-format on
	REGISTER_CLASS_INDEX(SuperellipsoidSpringPhys, SuperellipsoidPhys);
};
REGISTER_SERIALIZABLE(SuperellipsoidSpringPhys);

// Each class keeps the saved layout of its version, so that scenes saved before a state existed still load.
class SuperellipsoidTwistPhys : public SuperellipsoidSpringPhys {
public:
	virtual ~SuperellipsoidTwistPhys() = default;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR(SuperellipsoidTwistPhys, SuperellipsoidSpringPhys,
		"Physics of a :yref:`SuperellipsoidGeom` contact, made by :yref:`Ip2_FrictMat_FrictMat_SuperellipsoidPhys`: "
		":yref:`SuperellipsoidSpringPhys` and the state of the twisting resistance (see "
		":yref:`Ip2_FrictMat_FrictMat_SuperellipsoidPhys.twistingResistance`).",
		((Real, twistingModulus, 0, , "Shear modulus G_t = 1/(1/G1 + 1/G2) of the twisting resistance [Pa] (set by the Ip2; 0: none)."))
		((Real, twistingMoment, 0, , "Spring part of the twisting moment on body 2, along the normal [N m] (history)."))
		((Real, twistingStiffness, 0, , "Stiffness k_t of the twisting spring in the last step [N m/rad]."))
		((Real, twistingDampingMoment, 0, , "Dashpot part of the twisting moment on body 2 in the last step, along the normal [N m]."))
		,
		createIndex();
	);
	// clang-format on
	REGISTER_CLASS_INDEX(SuperellipsoidTwistPhys, SuperellipsoidSpringPhys);
};
REGISTER_SERIALIZABLE(SuperellipsoidTwistPhys);

class Ip2_FrictMat_FrictMat_SuperellipsoidPhys : public IPhysFunctor {
public:
	void go(const shared_ptr<Material>& m1, const shared_ptr<Material>& m2, const shared_ptr<Interaction>& interaction) override;
	void postLoad(Ip2_FrictMat_FrictMat_SuperellipsoidPhys&);
	// Throws std::runtime_error if contacts made by these geometry functors would fail in go() (inside the interaction
	// loop, where YADE aborts): linear without stiffness, a foreign geometry type without sphereFunctor.
	void requireUsableWith(const IGeomDispatcher& geometry) const;
	FUNCTOR2D(FrictMat, FrictMat);
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(Ip2_FrictMat_FrictMat_SuperellipsoidPhys, IPhysFunctor,
		"Makes :yref:`SuperellipsoidPhys` for :yref:`SuperellipsoidGeom` contacts between :yref:`FrictMat` materials: with "
		"``superellipsoid.engines()`` every contact, super-ellipsoids, spheres and clump members alike. A contact of another "
		"geometry (e.g. YADE's own ScGeom functors added by hand) is passed to "
		":yref:`sphereFunctor<Ip2_FrictMat_FrictMat_SuperellipsoidPhys.sphereFunctor>`. "
		"Damping ratios come from the coefficient of restitution: for Hertz-Mindlin by the fit of Thornton et al. (2013), "
		"as YADE's :yref:`Ip2_FrictMat_FrictMat_MindlinPhys`, for the linear model exactly.",
		((Real, restitution, 0.5, Attr::triggerPostLoad, "Normal coefficient of restitution e_n in (0, 1] [-]; other values raise ValueError."))
		((Real, shearRestitution, -1, Attr::triggerPostLoad, "Tangential coefficient e_s in (0, 1] for the shear damping ratio [-]; negative: same as restitution."))
		((bool, linear, false, , "Use the linear spring-dashpot model (stiffnesses below) instead of Hertz-Mindlin; needs normalStiffness > 0 (checked when the functor is made or normalStiffness set, and at the first step: ValueError or RuntimeError)."))
		((Real, normalStiffness, 0, Attr::triggerPostLoad, "Normal stiffness of the linear model [N/m]; must be > 0 when linear, finite and >= 0 always (ValueError)."))
		((Real, shearStiffnessRatio, 0.5, Attr::triggerPostLoad, "ks/kn of the linear model [-], finite and >= 0 (ValueError)."))
		((Real, rollingFriction, 0, Attr::triggerPostLoad, "Rolling resistance coefficient mu_r [-], finite and >= 0 (ValueError) (elastic-plastic spring-dashpot of Ai et al. 2011, model C: k_r = 2.25 k_n mu_r^2 R_r^2, |M| <= mu_r R_r F_n, the lever R_r being the Hertz radius R* bounded by the branches combined as radii, 1/R_r >= 1/|b1| + 1/|b2| (a body that does not move counts as flat): flat faces' R* would put the lever far beyond the bodies and make the rolling spring too stiff for the time step; spheres keep R*); 0 disables it."))
		((Real, rollingDamping, sqmath::recommendedRollingDamping, Attr::triggerPostLoad, "Rolling dashpot ratio eta_r [-] of the rolling resistance (0.3 as recommended by Ai et al. 2011), finite and >= 0 (ValueError)."))
		((bool, twistingResistance, true, Attr::noSave, "Resist relative spin about the contact normal (a top spinning on a corner, a block pivoting on a face) as Coulomb friction over Hertz's contact area does (Lubkin 1951; Johnson 1985, sec. 7.4): a spring k_t = 16/3 G_t a^3 (G_t = 1/(1/G1 + 1/G2), a = sqrt(a b) of the contact ellipse) up to full slip at |M| = 3 pi/16 mu F_n a, with the shear dashpot's ratio while it sticks; no new material parameter. False (YADE's Hertz-Mindlin): spin about the normal is free. Not saved (scenes saved before it existed still load): ``O.load`` restores the default, True; the contacts keep what they were made with."))
		((Real, overlapRelaxation, sqmath::defaultOverlapRelaxation, Attr::noSave, "Once a super-ellipsoid contact has lasted two contact durations t_c = pi sqrt(m* / k_n), its elastic overlap (:yref:`SuperellipsoidPhys.elasticOverlap`) relaxes to the geometric overlap at the rate dt / (overlapRelaxation t_c) [-]: a collision keeps its energy, while a contact that lasts and whose Hertz radius keeps changing (a blocky particle rocking on its rounded edges) cannot drift away from the geometry; the energy this takes out of (or puts into) the springs is booked in O.energy as overlapRelaxation. <= 0: never (energy exact, the overlaps may drift apart). Not saved (scenes saved before it existed still load): ``O.load`` restores the default; the contacts keep the value they were made with."))
		((shared_ptr<IPhysFunctor>, sphereFunctor, , , "Functor for contacts that are not :yref:`SuperellipsoidGeom` (e.g. :yref:`Ip2_FrictMat_FrictMat_MindlinPhys` with the same restitution for YADE's ScGeom functors); None (as in ``engines()``): such contacts are an error."))
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(Ip2_FrictMat_FrictMat_SuperellipsoidPhys);

// What the law of one step needs to know about the other contacts of the previous step: the normal stiffness [N/m]
// summed over the contacts between each two bodies (a clump counted as one body), and each particle's contacts with
// facets (shear history handed over when a flat contact passes to a coplanar neighbour facet).
class PreviousContacts {
public:
	// The springs of a particle's contact with a facet, as a contact that continues on a coplanar neighbour takes them.
	struct FacetContact {
		Body::id_t facet;
		Vector3r   normal, elasticShearForce, rollingMoment;
		Real       elasticOverlap, forceCoefficient, forceExponent, stiffnessRadius, ks, rollingStiffness, twistingMoment, twistingStiffness, age;
	};
	explicit PreviousContacts(long iter)
	        : iter(iter)
	{
	}
	void addStiffness(Body::id_t body1, Body::id_t body2, Real kn) { stiffness[key(body1, body2)] += kn; }
	Real stiffnessBetween(Body::id_t body1, Body::id_t body2) const
	{
		const auto found = stiffness.find(key(body1, body2));
		return found == stiffness.end() ? 0 : found->second;
	}
	void addFacetContact(Body::id_t particle, const FacetContact& contact) { facetContacts[particle].push_back(contact); }
	// The particle's previous contact with another facet in the plane of `normal` (of several, the lowest facet id: the
	// same whatever order they were recorded in), or null.
	const FacetContact* coplanarFacetContact(Body::id_t particle, Body::id_t facet, const Vector3r& normal) const;
	const long          iter; // the step whose interaction loop uses this record (made before that loop)

private:
	static uint64_t                    key(Body::id_t a, Body::id_t b) { return uint64_t(uint32_t(std::min(a, b))) << 32 | uint32_t(std::max(a, b)); }
	std::unordered_map<uint64_t, Real> stiffness;
	std::unordered_map<Body::id_t, std::vector<FacetContact>> facetContacts;
};

// Adds each contact's energy terms to YADE's energy tracker (O.energy) under YADE's names: elastPotential (stored in the
// contacts' springs), normDampDissip, shearDampDissip, plastDissip (Coulomb sliding), rollDissip (rolling resistance),
// twistDissip (twisting resistance),
// overlapRelaxation (what the relaxation of elastic overlaps took out of the springs), tangentialStiffnessChange (what
// the changes of the tangential springs' stiffness took out of them) and boundaryWork (minus the work of walls and facets moved kinematically, as gravWork). Safe inside the interaction
// loop: the names' ids are looked up once per step, serially.
class ContactEnergyTracker {
public:
	void add(Scene& scene, const sqmath::ContactEnergy& energy);
	void addBoundaryWork(Scene& scene, Real work); // [J] done on the contact by bodies moved kinematically

private:
	void               lookUpIds(Scene& scene);
	std::atomic<long>  lookedUpAt { -1 }; // the step whose ids are valid (O.energy.clear() forgets the names)
	std::array<int, 9> ids {};
};

// Per-thread counts of the contacts a law met in the last interaction loop, in all and in the first piece of the loop's
// guided schedule (math/LoopBalance), merged and cleared by ContactBookkeeper; no atomics in the loop.
class LoopBalanceCounters {
public:
	struct Totals {
		long contacts { 0 }, inFirstPiece { 0 };
		int  threads { 1 };
	};
	LoopBalanceCounters();
	void   count(int containerIndex, std::size_t interactions); // inside the loop
	Totals takeTotals();                                        // after it

private:
	struct alignas(64) PerThread {
		long contacts { 0 }, inFirstPiece { 0 };
		int  threads { 1 };
	};
	std::vector<PerThread> perThread;
};

class Law2_SuperellipsoidGeom_SuperellipsoidPhys_HertzMindlin : public LawFunctor {
public:
	bool go(shared_ptr<IGeom>& geom, shared_ptr<IPhys>& phys, Interaction* interaction) override;
	bool applyForces(shared_ptr<IGeom>& geom, shared_ptr<IPhys>& phys, Interaction* interaction);
	// Published by ContactRecorder before each interaction loop, for it; read-only during the loop.
	shared_ptr<const PreviousContacts> previousContacts;
	// Whether this loop met a contact of a clump member; ContactRecorder reads and clears it, and skips its pass over
	// the interactions when no law met one.
	std::atomic<bool> metClumpContact { false };
	// The facet contacts this loop kept, as they leave it (particle, contact), per thread: the next step's record of
	// them without a pass over the interactions. Kept only in the steps ContactRecorder opened it for (loggingStep).
	std::vector<std::vector<std::pair<Body::id_t, PreviousContacts::FacetContact>>> facetContactLog;
	long                                                                            loggingStep { -1 };
	LoopBalanceCounters                                                             balance;
	ContactEnergyTracker                                                            energy;
	FUNCTOR2D(SuperellipsoidGeom, SuperellipsoidPhys);
	// clang-format off
	YADE_CLASS_BASE_DOC(Law2_SuperellipsoidGeom_SuperellipsoidPhys_HertzMindlin, LawFunctor,
		"Contact law of super-ellipsoids: Hertz-Mindlin no-slip (F_n = 4/3 E* sqrt(R*) delta^1.5, k_s = 8 G* sqrt(a b)) or "
		"linear spring-dashpot per :yref:`SuperellipsoidPhys.linear`, viscous damping c = 2 beta sqrt(m* k) in both directions, "
		"Coulomb friction, optional rolling and twisting resistance. R* is :yref:`SuperellipsoidGeom.hertzRadius`, a b = :yref:`SuperellipsoidGeom.contactRadius` delta. The mass m* is the reduced mass "
		"of the two bodies, a clump member's being its clump's; when several contacts join the same two bodies (members of a clump, "
		"see :yref:`ContactRecorder`) their dashpots act in parallel and each takes the share k_n / sum(k_n) of m*, so that the "
		"group has the requested restitution. A new contact of a particle with a facet takes over the shear history of its "
		"contact with a coplanar neighbour facet at the previous step (a flat contact crossing a shared edge). The total force acts at "
		":yref:`SuperellipsoidGeom.contactPoint`: each body receives branch x force as torque, the normal force included. "
		"Energy consistency: the normal force comes from an elastic spring whose overlap (:yref:`SuperellipsoidPhys.elasticOverlap`) "
		"advances with the relative normal velocity at the contact point and is remade at the same stored energy when the Hertz "
		"radius changes, so that an elastic collision returns the energy it took (spheres use the geometric overlap itself, an "
		"exact potential); the tangential springs are incremental, as YADE's Hertz-Mindlin. With ``O.trackEnergy`` every "
		"contact feeds ``O.energy``: elastPotential, normDampDissip, shearDampDissip, plastDissip, rollDissip, twistDissip, overlapRelaxation, "
		"tangentialStiffnessChange and boundaryWork (minus the work of walls and facets moved kinematically). "
		"A contact is removed when the bodies parted and its spring is released.");
	// clang-format on
};
REGISTER_SERIALIZABLE(Law2_SuperellipsoidGeom_SuperellipsoidPhys_HertzMindlin);

// Contacts of clump members act in parallel when several of them join the same two bodies (a clump lying flat on a wall
// touches it with several members): their dashpots must together give the requested damping ratio, not each. A flat
// contact passing from a facet to its coplanar neighbour is one contact: it keeps its shear history. Made before each
// loop from the contacts as they are, so that a loaded scene continues as the uninterrupted run.
class ContactRecorder : public IntrCallback {
public:
	FuncPtr stepInit() override;

private:
	void recordContacts(PreviousContacts& record) const; // the pass over the interactions
	long lastIter { -1 };                                // the step of the last record (-1: none in this process)
	// The facet contacts the laws logged in the previous loop, into the record.
	static void replayFacetContacts(const std::vector<Law2_SuperellipsoidGeom_SuperellipsoidPhys_HertzMindlin*>& laws, PreviousContacts& record);
	// clang-format off
	YADE_CLASS_BASE_DOC(ContactRecorder, IntrCallback,
		"A callback of the :yref:`InteractionLoop` (``superellipsoid.engines()`` puts it in the loop's "
		":yref:`callbacks<InteractionLoop.callbacks>`) that records, before the loop, what "
		":yref:`Law2_SuperellipsoidGeom_SuperellipsoidPhys_HertzMindlin` needs from the other contacts: "
		"(1) the normal stiffnesses of the contacts that involve clump members summed per pair of bodies (a clump counted as "
		"one body), from which each such contact's dashpot takes its share of the mass, so that the group has the requested "
		"restitution (a new contact joins its group at the next step); (2) each particle's contacts with facets, so that a new "
		"facet contact in the plane of the previous one (a flat contact crossing the edge shared by two coplanar facets) keeps "
		"its springs. The sums are made serially in the interactions' order and the facet contact taken is the same in any "
		"order, so the result does not depend on the number of threads. The "
		"record is made from the contacts as they were left by the previous step, which a saved scene holds: after ``O.load`` "
		"the run continues as it would have. The facet contacts come from the laws, which log them as they leave the previous "
		"loop; the pass over the interactions is made only when that loop met a contact of a clump member (or at the first "
		"step in this process). A hand-made engine list without it damps every contact on its own and hands no "
		"facet history over.");
	// clang-format on
};
REGISTER_SERIALIZABLE(ContactRecorder);

// Reports the functors' errors met inside the interaction loop and keeps the loop balanced across threads.
class ContactBookkeeper : public GlobalEngine {
public:
	void action() override;

private:
	void                    interleaveInteractions();
	long                    lastRebalanceIter { -1 };
	bool                    recordersChecked { false }; // whether the interaction loops were given their ContactRecorder (old scenes)
	std::set<const Engine*> checkedVtkRecorders;        // YADE VTKRecorders whose recorders were read
	                                                    // clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(ContactBookkeeper, GlobalEngine,
		"Runs after the :yref:`InteractionLoop` (``superellipsoid.engines()`` places it there): it reports, as a RuntimeError "
		"from ``O.step()``/``O.run()``, the first error that the plugin's functors met inside the interaction loop (where an "
		"exception would abort the process), and with more than one thread it keeps the interaction loop balanced (see "
		"balanceTolerance). It refuses YADE's :yref:`VTKRecorder` with its 'stress' or 'intr' recorder (or 'all', its default), "
		"which would crash on the plugin's contacts. What the contacts need from each other is recorded by :yref:`ContactRecorder`; an interaction loop "
		"that holds the plugin's law without one (a scene saved before it existed) is given one at the first step.",
		((Real, balanceTolerance, 0.02, Attr::noSave, "With N > 1 threads, YADE's interaction loop (a guided OpenMP schedule) gives its first 1/N of the "
		"interactions to one thread in one piece; the container keeps old interactions, mostly contacts, at its front and appends new, "
		"mostly potential ones at its end, so that piece can hold far more than 1/N of the contacts while the other threads wait. When "
		"it held more than 1/N + balanceTolerance of the contacts the plugin's law met (and at least 200 of them), the container's "
		"order is rearranged in 64 blocks taken alternately from its front and back (at most every 50 steps): the order of "
		"interactions inside a block, and so memory locality, is kept, and forces are only summed in another order (round-off). "
		"Never with one thread, where the order stays YADE's; negative (or NaN): never. Not saved (scenes saved before it existed "
		"still load): ``O.load`` restores the default [-]."))
		((long, rebalanced, 0, Attr::readonly | Attr::noSave, "How many times the interaction container was rearranged for balance (see balanceTolerance)."))
	);
	                                                    // clang-format on
};
REGISTER_SERIALIZABLE(ContactBookkeeper);

// YADE's NewtonIntegrator with the rotation of aspherical bodies integrated by a symplectic splitting and their
// rotational kinetic energy in O.energy corrected.
class SuperellipsoidIntegrator : public NewtonIntegrator {
public:
	void action() override;

private:
	struct StartOrientation {
		Body::id_t  id;
		Quaternionr orientation;
	};
	bool                          integratesItsRotation(const Body& b) const; // as NewtonIntegrator's aspherical rotation
	void                          correctKineticEnergy();
	std::vector<StartOrientation> rotated; // the bodies whose rotation this step re-integrates, with their orientations before it
	                                       // clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(SuperellipsoidIntegrator, NewtonIntegrator,
		":yref:`NewtonIntegrator` (every attribute and behaviour, translation unchanged) with two corrections for "
		":yref:`aspherical<Body.aspherical>` bodies (super-ellipsoids and clumps), used by ``superellipsoid.engines()``: "
		"(1) the orientation over a step is integrated at the step's angular momentum by the symmetric splitting of the free "
		"rigid body into rotations about its principal axes (Dullweber, Leimkuhler & McLachlan 1997; symplectic, "
		"time-reversible, second order): YADE 2023.02a's explicit quaternion update gains rotational energy (+3.2 % in 0.2 s "
		"for tumbling triaxial bodies at w dt = 3e-3, +1.1 % at a 4 times smaller step), this one keeps it within O(dt^2) "
		"without drift; the angular momentum, integrated by NewtonIntegrator, is untouched. Bodies with a blocked rotation, "
		"and runs with density scaling, keep NewtonIntegrator's rotation. "
		"(2) With ``O.trackEnergy`` the kinetic energy (``kinetic``, or ``kinRot`` with kinSplit) is right: NewtonIntegrator "
		"weighs an aspherical body's spin with R^T I R instead of R I R^T (R the orientation).",
		((bool, symplecticRotation, true, , "Integrate aspherical rotations by the splitting (False: NewtonIntegrator's own update, e.g. to compare)."))
	);
	                                       // clang-format on
};
REGISTER_SERIALIZABLE(SuperellipsoidIntegrator);

} // namespace yade
