// Rotation of a rigid body over one time step at constant angular momentum, by the symmetric splitting of the free
// rigid body into rotations about its principal axes (Dullweber, Leimkuhler & McLachlan 1997): symplectic and
// time-reversible, second order, so that the kinetic energy of a freely tumbling body stays within O(dt^2) of its
// value for ever instead of drifting. Eigen only: compiled and unit-tested without YADE.
#pragma once
#include "SuperellipsoidGeometry.hpp"

namespace sqmath {

// Orientation (local -> global) after `dt` [s] of a body of principal inertia `inertia` [kg m^2] (local axes) that
// starts at `orientation` with the global angular momentum `angularMomentum` [kg m^2/s], held constant over the step.
Quat freeRotation(const Quat& orientation, const Vec3& inertia, const Vec3& angularMomentum, double dt);

// The constant global angular velocity [rad/s] that turns `from` into `to` in `dt` [s]: the rotation vector of
// to from^-1 over dt. It moves a body's material points over the step as the step did, to second order with the
// branch vectors of the middle of the step, as YADE's half-step velocities move the centres.
Vec3 meanAngularVelocity(const Quat& from, const Quat& to, double dt);

// Rotational kinetic energy [J] of that body, 1/2 L . w with w = R diag(I)^-1 R^T L.
double rotationalEnergy(const Quat& orientation, const Vec3& inertia, const Vec3& angularMomentum);

} // namespace sqmath
