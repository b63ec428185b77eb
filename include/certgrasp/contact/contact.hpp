#pragma once
/// @file
/// A contact of a grasp (point and inward normal) and the frame torques are taken in
/// (docs/design.md section 1): the object model hands these to the primitive generator.

#include "certgrasp/vec3.hpp"

namespace certgrasp {

/// A contact on the object: point p and inward normal N (any positive length), in mesh units.
template <class T>
struct Contact {
  Vec3<T> point;
  Vec3<T> normal;
};

/// Where torques are taken and how they are scaled: w = (f, (p - c) x f / rho).
template <class T>
struct TorqueFrame {
  Vec3<T> center;  ///< reference point c, mesh units
  T rho = T(1);    ///< torque scale rho > 0, mesh units
};

}  // namespace certgrasp
