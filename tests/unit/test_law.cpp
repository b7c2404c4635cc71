// Unit tests of the contact force law against closed forms: Hertz-Mindlin stiffnesses, the restitution that the
// damping ratios give when a collision is integrated, and parallel dashpots that add up to one of the group's stiffness.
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
	ContactHistory    h;
	const double      unshared = contactForces(linear, k, h).normalForce.z();
	k.parallelStiffness        = 4e4;
	const double shared        = contactForces(linear, k, h).normalForce.z();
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
