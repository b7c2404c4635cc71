// Unit tests of the contact force law against closed forms: Hertz-Mindlin stiffnesses, the restitution that the
// damping ratios give when a collision is integrated, parallel dashpots that add up to one of the group's stiffness,
// and the energy consistency of the springs (conservation over loading cycles whose stiffness changes).
#include "ContactLaw.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace sqmath;

namespace {

ContactParameters hertz(double restitution)
{
	ContactParameters p;
	p.effectiveYoung = 5e6;
	p.effectiveShear = 2e6;
	p.dampingNormal  = hertzDampingRatio(restitution);
	p.dampingShear   = p.dampingNormal;
	p.friction       = 0.5;
	return p;
}

ContactKinematics approaching(double depth, double speed)
{
	ContactKinematics k;
	k.depth            = depth;
	k.hertzRadius      = 0.01;
	k.contactRadius    = 0.01;
	k.effectiveMass    = 0.01;
	k.relativeVelocity = Vec3(0, 0, -speed);
	k.dt               = 1e-6;
	return k;
}

// Rebound speed / impact speed of a central collision integrated with the leapfrog scheme of YADE's integrator, with
// `contacts` identical contacts in parallel, each told the others' stiffness.
double restitutionOf(const ContactParameters& p, int contacts, double dt)
{
	const double mass = 0.01, speed = 1;
	double       depth = 0, velocity = speed; // approach velocity (depth rate)
	double       stiffness = 0;
	do {
		double force = 0;
		if (depth > 0) {
			ContactKinematics k = approaching(depth, velocity);
			k.effectiveMass     = mass;
			k.dt                = dt;
			k.parallelStiffness = (contacts - 1) * stiffness;
			ContactHistory      h;
			const ContactForces f = contactForces(p, k, h);
			force                 = contacts * f.normalForce.z();
			stiffness             = f.normalStiffness;
		}
		velocity -= force / mass * dt;
		depth += velocity * dt;
	} while (depth > 0 || velocity > 0);
	return -velocity / speed;
}

} // namespace

TEST(Law, HertzMindlinStiffnessesMatchClosedForms)
{
	ContactParameters p = hertz(1);
	ContactKinematics k = approaching(1e-4, 0);
	k.hertzRadius       = 0.02;
	k.contactRadius     = 0.008;
	ContactHistory      h;
	const ContactForces f = contactForces(p, k, h);
	EXPECT_NEAR(f.normalForce.z(), 4.0 / 3.0 * 5e6 * std::sqrt(0.02) * std::pow(1e-4, 1.5), 1e-12);
	EXPECT_NEAR(f.normalStiffness, 2 * 5e6 * std::sqrt(0.02 * 1e-4), 1e-6);
	EXPECT_NEAR(f.shearStiffness, 8 * 2e6 * std::sqrt(0.008 * 1e-4), 1e-6);
	// the twisting spring's modulus: the two shear moduli G = E / (2 (1 + nu)) in series
	EXPECT_NEAR(torsionalShear(1e7, 0.3, 1e7, 0.3), 0.5 * 1e7 / 2.6, 1e-9);
	EXPECT_NEAR(torsionalShear(1e7, 0.25, 2e9, 0.3), 1 / (2.5 / 1e7 + 2.6 / 2e9), 1e-9);
}

TEST(Law, IntegratedCollisionGivesTheRequestedRestitution)
{
	for (double e : { 0.3, 0.5, 0.9 }) {
		ContactParameters linear = hertz(e);
		linear.model             = NormalModel::linear;
		linear.normalStiffness   = 1e4;
		linear.dampingNormal     = linearDampingRatio(e);
		EXPECT_NEAR(restitutionOf(linear, 1, 1e-7), e, 2e-3 * e) << "linear, e = " << e;
		// Thornton et al.'s fit is stated to within ~1 % of the exact Hertzian dashpot solution
		EXPECT_NEAR(restitutionOf(hertz(e), 1, 1e-7), e, 1e-2 * e) << "Hertz, e = " << e;
	}
}

TEST(Law, ParallelContactsShareOneDashpot)
{
	// n identical linear contacts in parallel are one contact of n times the stiffness: same restitution when each
	// dashpot takes its share of the mass; without the share the group is overdamped (sqrt(n) times the damping ratio).
	ContactParameters linear = hertz(0.5);
	linear.model             = NormalModel::linear;
	linear.normalStiffness   = 1e4;
	linear.dampingNormal     = linearDampingRatio(0.5);
	const double alone       = restitutionOf(linear, 1, 1e-7);
	for (int n : { 2, 5, 17 })
		EXPECT_NEAR(restitutionOf(linear, n, 1e-7), alone, 2e-3) << n << " contacts";
	// the same law told nothing about the others: overdamped
	ContactKinematics k = approaching(1e-4, 1);
	ContactHistory    alone1, alone2;
	const double      unshared = contactForces(linear, k, alone1).normalForce.z();
	k.parallelStiffness        = 4e4;
	const double shared        = contactForces(linear, k, alone2).normalForce.z();
	EXPECT_GT(unshared, shared); // less dashpot force with its share of the mass
	const double elastic = 1e4 * 1e-4, dashpot = unshared - elastic;
	EXPECT_NEAR(shared - elastic, dashpot / std::sqrt(5.0), 1e-12);
}

TEST(Law, ZeroStiffnessGivesNoForceAndNoNaN)
{
	// a contact stored with zero Hertz radii (no curvature scale) has zero stiffness: no force, never NaN
	ContactParameters p = hertz(0.5);
	ContactKinematics k = approaching(1e-6, 1);
	k.hertzRadius = k.contactRadius = 0;
	for (double parallel : { 0.0, 1e4 }) {
		k.parallelStiffness = parallel;
		ContactHistory h { Vec3(1e-3, 0, 0), Vec3::Zero() };
		k.relativeVelocity    = Vec3(0.1, 0, -1);
		const ContactForces f = contactForces(p, k, h);
		EXPECT_TRUE(f.normalForce.allFinite() && f.shearForce.allFinite()) << parallel;
		EXPECT_EQ(f.normalForce.norm(), 0);
	}
}

namespace {

// One step of an elastic frictionless contact whose overlap changes by `increment` over the step (relative normal
// velocity -increment / dt), at a geometry of Hertz radius `radius`; returns the elastic normal force.
double springStep(const ContactParameters& p, ContactHistory& h, double depth, double increment, double radius)
{
	ContactKinematics k = approaching(depth, increment / 1e-6);
	k.hertzRadius       = radius;
	return contactForces(p, k, h).normalForce.z();
}

} // namespace

TEST(Law, NormalSpringFollowsTheRelativeNormalVelocity)
{
	// a contact of constant radius: the elastic overlap is the sum of the increments, the force Hertz's of it
	const ContactParameters p = hertz(1);
	ContactHistory          h;
	double                  depth = 2e-6, force = springStep(p, h, depth, 0, 0.01);
	for (int i = 0; i < 50; ++i) {
		depth += 1e-6;
		force = springStep(p, h, depth + 3e-7 /* the geometry may say otherwise */, 1e-6, 0.01);
	}
	EXPECT_NEAR(h.normal.overlap, depth, 1e-18);
	EXPECT_NEAR(force, 4.0 / 3.0 * 5e6 * std::sqrt(0.01) * std::pow(depth, 1.5), 1e-12 * force);
	EXPECT_NEAR(h.normal.energy(), 0.4 * force * depth, 1e-15);
}

TEST(Law, ANewRadiusKeepsTheStoredEnergy)
{
	const ContactParameters p = hertz(1);
	ContactHistory          h;
	springStep(p, h, 5e-5, 0, 0.01);
	const double before = h.normal.energy(), forceBefore = h.normal.force();
	const double force = springStep(p, h, 5e-5, 0, 0.04); // the contact point moved to a flatter part
	EXPECT_NEAR(h.normal.energy(), before, 1e-14 * before);
	EXPECT_NEAR(force / forceBefore, std::pow(4.0, 0.2), 1e-12); // F ~ R^(1/2) delta^(3/2) at U ~ R^(1/2) delta^(5/2)
}

TEST(Law, LoadingCycleWithMovingRadiiDoesNoNetWork)
{
	// Load and unload along a path whose Hertz radius changes with the overlap history (a contact point moving over a
	// surface of varying curvature), until the spring is released: the work done on the bodies, -integral F d(delta)
	// (trapezoidal), vanishes over the cycle. A force computed from the depth and the radius of the moment (the former
	// law) does net work on the same path.
	const ContactParameters p = hertz(1);
	ContactHistory          h;
	const int               n        = 2000;
	const double            step     = 5e-8;                                                            // overlap increment per step [m]
	auto                    radiusAt = [&](int i) { return 0.01 * (1 + 0.8 * std::sin(3.0 * i / n)); }; // differs on the way out
	double                  depth = step, work = 0, formerWork = 0;
	double                  force = springStep(p, h, depth, 0, radiusAt(0)), former = force;
	for (int i = 1; h.normal.overlap > 0; ++i) {
		ASSERT_LT(i, 4 * n) << "the spring is never released";
		const double increment = i < n ? step : -step;
		depth += increment;
		const double next     = springStep(p, h, depth, increment, radiusAt(i));
		const double nextPast = 4.0 / 3.0 * 5e6 * std::sqrt(radiusAt(i)) * std::pow(std::max(depth, 0.0), 1.5);
		work -= 0.5 * (force + next) * increment;
		formerWork -= 0.5 * (former + nextPast) * increment;
		force  = next;
		former = nextPast;
	}
	const double peak = 0.4 * 4.0 / 3.0 * 5e6 * std::sqrt(0.01) * std::pow(n * step, 2.5); // energy at the peak, order of
	EXPECT_LT(std::abs(work), 1e-3 * peak) << "net work " << work << " for a peak energy of about " << peak;
	EXPECT_GT(std::abs(formerWork), 20 * std::abs(work)) << "the path does not test what it should";
}

namespace {

// A resting Hertz contact (depth 1e-4 m, a = sqrt(contactRadius depth) = 1e-3 m) twisted at `spin` rad/s about its
// normal for `steps` steps, with twisting resistance of modulus 1e6 Pa and inertia 1e-6 kg m^2; returns the last forces.
ContactForces twisted(ContactHistory& h, double spin, int steps, double& booked)
{
	ContactParameters p       = hertz(0.5);
	p.twistingModulus         = 1e6;
	ContactKinematics k       = approaching(1e-4, 0);
	k.relativeAngularVelocity = Vec3(0, 0, spin);
	k.twistingInertia         = 1e-6;
	ContactForces f;
	for (int i = 0; i < steps; ++i) {
		f = contactForces(p, k, h);
		booked += f.energy.twisting;
	}
	return f;
}

} // namespace

TEST(Law, TwistingMomentIsLubkinsSpringUpToFullSlip)
{
	const double a = 1e-3, kt = 16.0 / 3.0 * 1e6 * a * a * a, dt = 1e-6;
	// sticking: the spring part is -k_t times the twist angle, the dashpot 2 beta sqrt(I k_t) times the spin
	ContactHistory h;
	double         booked = 0;
	const double   spin   = 1e-3;
	ContactForces  f      = twisted(h, spin, 100, booked);
	EXPECT_NEAR(h.twistingMoment, -kt * spin * 100 * dt, 1e-12 * kt * spin * 100 * dt);
	const double dashpot = 2 * hertzDampingRatio(0.5) * std::sqrt(1e-6 * kt) * spin;
	EXPECT_NEAR(f.moment.z(), h.twistingMoment - dashpot, 1e-9 * std::abs(h.twistingMoment - dashpot));
	EXPECT_NEAR(f.moment.x(), 0, 0);
	// fast spin: full slip at 3 pi / 16 mu F_n a, and the slip dissipates
	ContactHistory slipping;
	double         slipLoss = 0;
	f                       = twisted(slipping, 50, 2000, slipLoss);
	const double Fn         = f.normalForce.z();
	EXPECT_NEAR(f.moment.z(), -3 * M_PI / 16 * 0.5 * Fn * a, 1e-12 * Fn * a);
	EXPECT_GT(slipLoss, 0);
}

TEST(Law, TwistingEnergyBalancesTheWorkOnTheBodies)
{
	// Twist forth and back past the slip limit: the work done against the moment (trapezoid, as the integrator applies
	// it) equals the spring's stored energy plus what was booked as dissipated.
	ContactParameters p = hertz(0.5);
	p.twistingModulus   = 1e6;
	ContactKinematics k = approaching(1e-4, 0);
	k.twistingInertia   = 1e-6;
	ContactHistory h;
	double         work = 0, dissipated = 0, previous = 0;
	for (int i = 0; i < 6000; ++i) {
		const double spin         = 100 * std::sin(2 * M_PI * i / 3000.0); // twists 0.1 rad, the slip angle is 0.037
		k.relativeAngularVelocity = Vec3(0, 0, spin);
		const ContactForces f     = contactForces(p, k, h);
		work -= 0.5 * (previous + f.moment.z()) * spin * k.dt;
		previous = f.moment.z();
		dissipated += f.energy.twisting;
	}
	const double kt = h.twistingStiffness, stored = 0.5 * h.twistingMoment * h.twistingMoment / kt;
	EXPECT_GT(dissipated, 0);
	EXPECT_NEAR(work, stored + dissipated, 1e-9 * work);
}
