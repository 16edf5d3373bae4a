#pragma once
// 2D vector type and the two small operations 2D rigid-body mechanics needs beyond Eigen.
#include <Eigen/Core>

namespace mush::dem {

using Vec2 = Eigen::Vector2d;

// z-component of the 3D cross product of in-plane vectors (a torque from a lever and a force).
inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
// omega (about z) cross r: the velocity of a point at lever r on a body spinning at omega.
inline Vec2 cross(double omega, const Vec2& r) { return {-omega * r.y(), omega * r.x()}; }
// Rotation of a body-frame vector by angle (rad) into the world frame.
inline Vec2 rotate(const Vec2& v, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}
// Left normal: the tangent of a contact whose normal is n (n rotated +90 degrees).
inline Vec2 perp(const Vec2& n) { return {-n.y(), n.x()}; }

} // namespace mush::dem
