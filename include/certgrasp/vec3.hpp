#pragma once
/// @file
/// A 3-vector over any scalar of the closed arithmetic set (exact rationals or double).

#include <array>

#include "certgrasp/arithmetic.hpp"

namespace certgrasp {

/// (x, y, z) in the units of the data (mesh units for points, any for normals).
template <class T>
using Vec3 = std::array<T, 3>;

/// Componentwise a + b.
template <class T>
Vec3<T> operator+(const Vec3<T>& a, const Vec3<T>& b) {
  return {T(a[0] + b[0]), T(a[1] + b[1]), T(a[2] + b[2])};
}
/// Componentwise a - b.
template <class T>
Vec3<T> operator-(const Vec3<T>& a, const Vec3<T>& b) {
  return {T(a[0] - b[0]), T(a[1] - b[1]), T(a[2] - b[2])};
}
/// The scalar multiple s a.
template <class T>
Vec3<T> operator*(const T& s, const Vec3<T>& a) {
  return {T(s * a[0]), T(s * a[1]), T(s * a[2])};
}
/// a . b.
template <class T>
T dot(const Vec3<T>& a, const Vec3<T>& b) {
  return T(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
}
/// The cross product a x b (right-handed), as in the torque (p - c) x f of docs/design.md section 1.
template <class T>
Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
  return {T(a[1] * b[2] - a[2] * b[1]), T(a[2] * b[0] - a[0] * b[2]), T(a[0] * b[1] - a[1] * b[0])};
}
/// |a|^2 = a . a (no square root: exact for T = Exact).
template <class T>
T squared_norm(const Vec3<T>& a) {
  return dot(a, a);
}

/// Converts an exact vector to T (each component rounded to nearest for double).
template <class T>
Vec3<T> vec3_from_exact(const Vec3<Exact>& a) {
  return {from_exact<T>(a[0]), from_exact<T>(a[1]), from_exact<T>(a[2])};
}

}  // namespace certgrasp
