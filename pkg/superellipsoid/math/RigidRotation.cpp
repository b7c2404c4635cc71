#include "RigidRotation.hpp"
#include <cmath>

namespace sqmath {

namespace {
	// Exact flow of the part L_k^2 / (2 I_k) of the energy for a time h: a rotation about the body's axis k by
	// h L_k / I_k. The body-frame momentum turns the other way; L_k itself is kept.
	void rotateAboutAxis(int k, double h, const Vec3& inertia, Quat& orientation, Vec3& localMomentum)
	{
		const double angle = h * localMomentum[k] / inertia[k];
		const double c = std::cos(0.5 * angle), s = std::sin(0.5 * angle);
		Quat         turn(c, 0, 0, 0);
		turn.vec()[k] = s;
		orientation   = orientation * turn;
		localMomentum = turn.conjugate() * localMomentum;
	}
}

Quat freeRotation(const Quat& orientation, const Vec3& inertia, const Vec3& angularMomentum, double dt)
{
	Quat q = orientation;
	Vec3 L = orientation.conjugate() * angularMomentum;
	rotateAboutAxis(0, 0.5 * dt, inertia, q, L);
	rotateAboutAxis(1, 0.5 * dt, inertia, q, L);
	rotateAboutAxis(2, dt, inertia, q, L);
	rotateAboutAxis(1, 0.5 * dt, inertia, q, L);
	rotateAboutAxis(0, 0.5 * dt, inertia, q, L);
	return q.normalized();
}

Vec3 meanAngularVelocity(const Quat& from, const Quat& to, double dt)
{
	Quat turn = to * from.conjugate();
	if (turn.w() < 0) turn.coeffs() *= -1; // the shorter way round
	const double sine = turn.vec().norm();
	if (sine == 0) return Vec3::Zero();
	return (2 * std::atan2(sine, turn.w()) / (sine * dt)) * turn.vec();
}

double rotationalEnergy(const Quat& orientation, const Vec3& inertia, const Vec3& angularMomentum)
{
	const Vec3 local = orientation.conjugate() * angularMomentum;
	return 0.5 * local.cwiseAbs2().cwiseQuotient(inertia).sum();
}

} // namespace sqmath
