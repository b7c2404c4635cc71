// Conversions between YADE's math types and the math library's (both double, Eigen; YADE's may be unaligned).
#pragma once
#include <lib/base/Math.hpp>
#include <superellipsoid/math/SuperellipsoidGeometry.hpp>

namespace yade {

inline sqmath::Vec3 toMath(const Vector3r& v) { return sqmath::Vec3(v[0], v[1], v[2]); }
inline Vector3r     toYade(const sqmath::Vec3& v) { return Vector3r(v[0], v[1], v[2]); }
inline sqmath::Quat toMath(const Quaternionr& q) { return sqmath::Quat(q.w(), q.x(), q.y(), q.z()); }
inline Quaternionr  toYade(const sqmath::Quat& q) { return Quaternionr(q.w(), q.x(), q.y(), q.z()); }

} // namespace yade
