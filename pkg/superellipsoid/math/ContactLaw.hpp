// Contact force models for one contact, independent of YADE: Hertz-Mindlin (no slip) with restitution-based damping and
// Coulomb friction, a linear spring-dashpot variant, and an elastic-plastic spring-dashpot rolling resistance.
// Sign conventions: the normal points from body 1 to body 2; forces returned are those acting on body 2 (body 1 gets
// the opposite); relative velocities are body 2's minus body 1's at the contact point.
#pragma once
#include <Eigen/Core>

namespace sqmath {

using Vec3 = Eigen::Vector3d;

// Damping ratio of a viscous dashpot c = 2 beta sqrt(m k) that gives the coefficient of restitution e, for a Hertzian
// (k ~ sqrt(delta)) contact: the fit of Thornton, Cummins & Cleary (2013), eqs. (B6)-(B7). e = 1 gives 0; e must be in (0, 1].
double hertzDampingRatio(double restitution);
// Same for a linear spring-dashpot whose contact ends when its force vanishes (no attraction), exact (Schwager &
// Poeschel 2008); the textbook beta = -ln e / sqrt(ln^2 e + pi^2) assumes a tensile dashpot force at the end of the
// contact and gives e = 0.55 for 0.5 here.
double linearDampingRatio(double restitution);

// Effective moduli of two elastic bodies (Young's moduli E [Pa], Poisson's ratios nu).
double effectiveYoung(double young1, double poisson1, double young2, double poisson2); // 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2
double effectiveShear(double young1, double poisson1, double young2, double poisson2); // 1/G* = (2-nu1)/G1 + (2-nu2)/G2

enum class NormalModel { hertzMindlin, linear };

// Rolling dashpot ratio eta_r [-] recommended by Ai et al. (2011), the default of every rolling resistance.
constexpr double recommendedRollingDamping = 0.3;

struct ContactParameters {
	NormalModel model { NormalModel::hertzMindlin };
	double      effectiveYoung { 0 };  // E* [Pa] (Hertz-Mindlin)
	double      effectiveShear { 0 };  // G* [Pa] (Hertz-Mindlin)
	double      normalStiffness { 0 }; // kn [N/m] (linear)
	double      shearStiffness { 0 };  // ks [N/m] (linear)
	double      dampingNormal { 0 };   // damping ratios beta_n, beta_s [-]
	double      dampingShear { 0 };
	double      friction { 0 };                               // Coulomb coefficient tan(phi) [-]
	double      rollingFriction { 0 };                        // rolling resistance coefficient mu_r [-]; 0 disables it
	double      rollingDamping { recommendedRollingDamping }; // rolling dashpot ratio eta_r [-]
};

struct ContactKinematics {
	double depth { 0 };                         // overlap [m], > 0
	Vec3   normal { 0, 0, 1 };                  // unit, body 1 -> body 2
	double hertzRadius { 0 };                   // equivalent radius R* [m]: normal force 4/3 E* sqrt(R*) depth^1.5, rolling radius
	double contactRadius { 0 };                 // contact ellipse's semi-axes a b = contactRadius depth [m]: shear stiffness 8 G* sqrt(a b)
	double effectiveMass { 0 };                 // m* [kg]
	Vec3   relativeVelocity { 0, 0, 0 };        // at the contact point, body 2 - body 1 [m/s]
	Vec3   relativeAngularVelocity { 0, 0, 0 }; // body 2 - body 1 [rad/s]
	double dt { 0 };                            // time step [s]
	double rollingInertia { 0 };                // effective moment of inertia for relative rolling about the contact [kg m^2]
	double parallelStiffness { 0 };             // normal stiffness of the other contacts between the same two bodies [N/m]: the
	                                            // dashpots act in parallel, this one sees the share kn / (kn + parallel) of the mass
};

// History carried by the contact between steps (already rotated into the current contact plane by the caller).
struct ContactHistory {
	Vec3 elasticShearForce { 0, 0, 0 }; // [N]
	Vec3 rollingMoment { 0, 0, 0 };     // [N m]
};

struct ContactForces {
	Vec3   normalForce { 0, 0, 0 };   // on body 2 [N]
	Vec3   shearForce { 0, 0, 0 };    // on body 2 [N]
	Vec3   rollingMoment { 0, 0, 0 }; // on body 2 [N m]
	double normalStiffness { 0 };     // tangent kn [N/m], for time-step estimates
	double shearStiffness { 0 };      // ks [N/m]
	bool   sliding { false };
};

ContactForces contactForces(const ContactParameters& p, const ContactKinematics& k, ContactHistory& history);

} // namespace sqmath
