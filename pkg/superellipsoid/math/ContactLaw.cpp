#include "ContactLaw.hpp"
#include <algorithm>
#include <cmath>

namespace sqmath {

double hertzDampingRatio(double e)
{
	if (e >= 1) return 0;
	// Thornton et al. (2013), eq. (B7): alpha(e) as a degree-10 polynomial, then (B6).
	static const double h[]  = { -6.918798, -16.41105, 146.8049, -796.4559, 2928.711, -7206.864, 11494.29, -11342.18, 6276.757, -1489.915 };
	double              poly = 0;
	for (int i = 9; i >= 0; --i)
		poly = h[i] + e * poly;
	const double alpha = e * poly;
	return std::sqrt(1.0 / (1.0 - (1 + e) * (1 + e) * std::exp(alpha)) - 1.0);
}

namespace {
	// Restitution of the linear spring-dashpot with damping ratio zeta when the contact ends where the force vanishes
	// (no attraction), before the overlap does (Schwager & Poeschel 2008): e = exp(-zeta (pi - 2 asin zeta) / sqrt(1 -
	// zeta^2)), continued analytically to the overdamped case, e = exp(-2 zeta acosh(zeta) / sqrt(zeta^2 - 1)).
	double linearRestitution(double zeta)
	{
		if (zeta < 1) return std::exp(-zeta * (M_PI - 2 * std::asin(zeta)) / std::sqrt(1 - zeta * zeta));
		if (zeta == 1) return std::exp(-2.0);
		return std::exp(-2 * zeta * std::acosh(zeta) / std::sqrt(zeta * zeta - 1));
	}
}

double linearDampingRatio(double e)
{
	if (e >= 1) return 0;
	double lo = 0, hi = 1;
	while (linearRestitution(hi) > e) // e(zeta) decreases monotonically, to 0 as zeta grows
		hi *= 2;
	for (int i = 0; i < 100 && hi - lo > 1e-15 * hi; ++i)
		(linearRestitution(0.5 * (lo + hi)) > e ? lo : hi) = 0.5 * (lo + hi);
	return 0.5 * (lo + hi);
}

double effectiveYoung(double E1, double nu1, double E2, double nu2) { return 1.0 / ((1 - nu1 * nu1) / E1 + (1 - nu2 * nu2) / E2); }

double effectiveShear(double E1, double nu1, double E2, double nu2)
{
	const double G1 = E1 / (2 * (1 + nu1)), G2 = E2 / (2 * (1 + nu2));
	return 1.0 / ((2 - nu1) / G1 + (2 - nu2) / G2);
}

namespace {
	struct Stiffness {
		double normalForce; // elastic normal force magnitude [N]
		double kn;          // tangent normal stiffness [N/m]
		double ks;          // shear stiffness [N/m]
	};

	Stiffness elasticStiffness(const ContactParameters& p, const ContactKinematics& k)
	{
		if (p.model == NormalModel::linear) return { p.normalStiffness * k.depth, p.normalStiffness, p.shearStiffness };
		// Hertz: F = 4/3 E* sqrt(R*) delta^1.5 (elliptical contacts through R*), kn = dF/ddelta; Mindlin: ks = 8 G* sqrt(a b)
		const double forceScale = std::sqrt(k.hertzRadius * k.depth);
		return { 4.0 / 3.0 * p.effectiveYoung * forceScale * k.depth,
			 2 * p.effectiveYoung * forceScale,
			 8 * p.effectiveShear * std::sqrt(k.contactRadius * k.depth) };
	}

	// Elastic-plastic spring-dashpot rolling resistance (Ai et al. 2011, model C): spring kr = 2.25 kn mu_r^2 R*^2 capped at
	// |M| <= mu_r R* Fn, dashpot 2 eta_r sqrt(I_r kr) while the spring is below its cap. Returns the total moment and
	// updates the spring part in `spring`.
	Vec3 rollingMoment(const ContactParameters& p, const ContactKinematics& k, double kn, double normalForce, Vec3& spring)
	{
		const Vec3   rolling   = k.relativeAngularVelocity - k.relativeAngularVelocity.dot(k.normal) * k.normal;
		const double kr        = 2.25 * kn * p.rollingFriction * p.rollingFriction * k.hertzRadius * k.hertzRadius;
		const double maxMoment = p.rollingFriction * k.hertzRadius * normalForce;
		spring -= kr * rolling * k.dt;
		if (spring.norm() > maxMoment) {
			spring *= maxMoment / spring.norm();
			return spring;
		}
		return spring - 2 * p.rollingDamping * std::sqrt(k.rollingInertia * kr) * rolling;
	}
}

ContactForces contactForces(const ContactParameters& p, const ContactKinematics& k, ContactHistory& history)
{
	ContactForces   out;
	const Stiffness s  = elasticStiffness(p, k);
	const double    vn = k.relativeVelocity.dot(k.normal); // < 0 when approaching
	const Vec3      vs = k.relativeVelocity - vn * k.normal;
	// Parallel dashpots 2 beta k_i sqrt(m / K) add up to 2 beta sqrt(m K), the damping of the group's stiffness K = sum k_i.
	const double mass   = k.parallelStiffness > 0 ? k.effectiveMass * s.kn / (s.kn + k.parallelStiffness) : k.effectiveMass;
	const double cn     = 2 * p.dampingNormal * std::sqrt(mass * s.kn);
	const double cs     = 2 * p.dampingShear * std::sqrt(mass * s.ks);
	const double fn     = std::max(0.0, s.normalForce - cn * vn); // no attraction from the dashpot
	out.normalForce     = fn * k.normal;
	out.normalStiffness = s.kn;
	out.shearStiffness  = s.ks;

	// Incremental Mindlin no-slip shear with the current stiffness; Coulomb cap on the elastic part, damping while sticking.
	history.elasticShearForce -= s.ks * vs * k.dt;
	const double maxShear = p.friction * fn;
	if (history.elasticShearForce.norm() > maxShear) {
		const double norm = history.elasticShearForce.norm();
		history.elasticShearForce *= (norm > 0 ? maxShear / norm : 0.0);
		out.shearForce = history.elasticShearForce;
		out.sliding    = true;
	} else {
		out.shearForce = history.elasticShearForce - cs * vs;
	}

	if (p.rollingFriction > 0) out.rollingMoment = rollingMoment(p, k, s.kn, fn, history.rollingMoment);
	return out;
}

} // namespace sqmath
