// The pair contact solver's copy for pairs with a poly-super-ellipsoid, see PairSolver.hpp.
#include "PairSolver.hpp"

namespace sqmath {
namespace detail {

	// Solved from the octant origins, about which the gauge is homogeneous, the warm start's points moved there.
	ContactPoint polyPairContact(
	        const ShapeParams&    s1,
	        const Pose&           p1,
	        const ShapeParams&    s2,
	        const Pose&           p2,
	        PairWarmStart&        warm,
	        const SolverSettings& settings,
	        const Vec3&           hintAxis)
	{
		const OctantCentred c1 = octantCentred(s1, p1), c2 = octantCentred(s2, p2);
		warm.local1 -= c1.origin;
		warm.local2 -= c2.origin;
		const ContactPoint c = pairContact<AnyShapes>(c1.shape, c1.pose, c2.shape, c2.pose, warm, settings, hintAxis);
		warm.local1 += c1.origin;
		warm.local2 += c2.origin;
		return c;
	}

} // namespace detail
} // namespace sqmath
