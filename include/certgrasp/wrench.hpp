#pragma once
/// @file
/// Wrenches w = (f, tau / rho) in R^6 (docs/design.md section 1) and primitive-wrench sets grouped by
/// contact.

#include <array>
#include <cstddef>
#include <vector>

#include "certgrasp/arithmetic.hpp"

namespace certgrasp {

/// A wrench (f_x, f_y, f_z, tau_x / rho, tau_y / rho, tau_z / rho): force in force units, torque
/// divided by the torque scale rho (mesh units), so all six components share the force unit.
/// Primitive wrenches are w = (f, ((p - c) x f + tau n_hat) / rho) (paper eq. 2 with the soft-finger
/// torsion of eqs. 6-7).
template <class T>
using Wrench = std::array<T, 6>;

/// The primitive wrenches W of a grasp: wrenches[k] belongs to contact contact_of[k].
/// Shape: total primitives x 6; contacts numbered 0..num_contacts-1 in grasp order.
template <class T>
struct WrenchSet {
  std::vector<Wrench<T>> wrenches;
  std::vector<int> contact_of;
  int num_contacts = 0;

  std::size_t size() const { return wrenches.size(); }
  void add(const Wrench<T>& w, int contact) {
    wrenches.push_back(w);
    contact_of.push_back(contact);
    if (contact + 1 > num_contacts) num_contacts = contact + 1;
  }
};

/// The dot product a . b in R^6 (exact for T = Exact).
template <class T>
T dot6(const std::array<T, 6>& a, const std::array<T, 6>& b) {
  T s = a[0] * b[0];
  for (int i = 1; i < 6; ++i) s += a[i] * b[i];
  return s;
}

/// Converts exact wrenches to T (rounding to nearest for double).
template <class T>
WrenchSet<T> convert_wrenches(const WrenchSet<Exact>& w) {
  WrenchSet<T> out;
  out.contact_of = w.contact_of;
  out.num_contacts = w.num_contacts;
  out.wrenches.reserve(w.size());
  for (const auto& x : w.wrenches) {
    Wrench<T> y;
    for (int i = 0; i < 6; ++i) y[i] = from_exact<T>(x[i]);
    out.wrenches.push_back(y);
  }
  return out;
}

}  // namespace certgrasp
