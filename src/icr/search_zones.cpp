#include "certgrasp/icr/search_zones.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "certgrasp/errors.hpp"

namespace certgrasp {

std::string to_string(InclusionRule r) { return r == InclusionRule::primitive ? "primitive" : "paper"; }

InclusionRule parse_inclusion_rule(std::string_view text) {
  if (text == "primitive") return InclusionRule::primitive;
  if (text == "paper") return InclusionRule::paper;
  throw InputError("rule", std::string(text), "expected 'primitive' or 'paper'");
}

template <class T>
SearchZones<T> search_zones(const ConvexHull<T>& hull, const WrenchSet<T>& w, const Exact& qr_squared,
                            InclusionRule rule, const Exact& dp_over_rho) {
  CERTGRASP_ASSERT(hull.affine_rank == 6, "search zones need a full-dimensional hull");
  SearchZones<T> z;
  z.qr_squared = qr_squared;
  z.rule = rule;
  const double qr = std::sqrt(to_double(qr_squared));
  if constexpr (is_exact_v<T>) {
    z.position_term = dp_over_rho * dp_over_rho;
  } else {
    z.position_term = to_double(dp_over_rho);
  }
  for (const auto& f : hull.facets) {
    ZoneFacet<T> zf;
    zf.normal = f.normal;
    zf.offset = f.offset;
    const T norm_sq = dot6(f.normal, f.normal);
    zf.torque_norm_sq = f.normal[3] * f.normal[3] + f.normal[4] * f.normal[4] + f.normal[5] * f.normal[5];
    if constexpr (is_exact_v<T>) {
      zf.threshold = qr_squared * norm_sq;
    } else {
      zf.threshold = qr * std::sqrt(norm_sq);
    }
    z.facets.push_back(zf);
  }
  // facets_through[k]: hull facets containing primitive wrench k.
  std::vector<std::vector<int>> facets_through(w.size());
  for (std::size_t k = 0; k < hull.facets.size(); ++k)
    for (int p : hull.facets[k].on_facet) facets_through[p].push_back(static_cast<int>(k));
  z.contacts.resize(w.num_contacts);
  std::vector<int> first_of(w.num_contacts, -1);
  for (std::size_t p = 0; p < w.size(); ++p)
    if (first_of[w.contact_of[p]] < 0) first_of[w.contact_of[p]] = static_cast<int>(p);
  for (int c = 0; c < w.num_contacts; ++c) {
    ContactZones& cz = z.contacts[c];
    std::map<int, int> local;  // global facet -> index in cz.facets
    for (std::size_t p = 0; p < w.size(); ++p) {
      if (w.contact_of[p] != c || facets_through[p].empty()) continue;
      std::vector<int> zone;
      for (int k : facets_through[p]) {
        auto [it, inserted] = local.emplace(k, static_cast<int>(cz.facets.size()));
        if (inserted) cz.facets.push_back(k);
        zone.push_back(it->second);
      }
      cz.primitive_zones.push_back(std::move(zone));
      cz.zone_primitive.push_back(static_cast<int>(p) - first_of[c]);
    }
  }
  return z;
}

template <class T>
bool in_zone_halfspace(const SearchZones<T>& z, int facet, const Wrench<T>& x) {
  const ZoneFacet<T>& f = z.facets[facet];
  const T A = dot6(f.normal, x);
  if constexpr (is_exact_v<T>) {
    if (sgn(A) <= 0) return false;
    if (!z.robust()) return A * A > f.threshold;
    // X = (dp/rho)^2 |f|^2 |a_tau|^2, Y = Q_r^2 |a|^2.
    const Exact X = z.position_term * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) * f.torque_norm_sq;
    const Exact& Y = f.threshold;
    const Exact D = A * A - X - Y;
    if (sgn(D) <= 0) return false;
    return D * D > 4 * X * Y;
  } else {
    if (!z.robust()) return A > f.threshold;
    const double force = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    return A - z.position_term * force * std::sqrt(f.torque_norm_sq) > f.threshold;
  }
}

template <class T>
bool passes_rule(const SearchZones<T>& z, int contact, const std::vector<Wrench<T>>& point_wrenches) {
  const ContactZones& cz = z.contacts[contact];
  if (z.rule == InclusionRule::paper) {
    for (const auto& x : point_wrenches) {
      bool all = true;
      for (int k : cz.facets)
        if (!in_zone_halfspace(z, k, x)) {
          all = false;
          break;
        }
      if (all) return true;
    }
    return false;
  }
  // primitive rule: every primitive zone must hold some wrench of the point. Cache the
  // half-space decisions: decided[w * |F(i)| + local facet] = 0 unknown, 1 in, 2 out.
  std::vector<unsigned char> decided(point_wrenches.size() * cz.facets.size(), 0);
  for (const auto& zone : cz.primitive_zones) {
    bool served = false;
    for (std::size_t w = 0; w < point_wrenches.size() && !served; ++w) {
      bool all = true;
      for (int lf : zone) {
        unsigned char& d = decided[w * cz.facets.size() + lf];
        if (d == 0) d = in_zone_halfspace(z, cz.facets[lf], point_wrenches[w]) ? 1 : 2;
        if (d == 2) {
          all = false;
          break;
        }
      }
      served = all;
    }
    if (!served) return false;
  }
  return true;
}

template SearchZones<Exact> search_zones<Exact>(const ConvexHull<Exact>&, const WrenchSet<Exact>&,
                                                const Exact&, InclusionRule, const Exact&);
template SearchZones<Float> search_zones<Float>(const ConvexHull<Float>&, const WrenchSet<Float>&,
                                                const Exact&, InclusionRule, const Exact&);
template bool in_zone_halfspace<Exact>(const SearchZones<Exact>&, int, const Wrench<Exact>&);
template bool in_zone_halfspace<Float>(const SearchZones<Float>&, int, const Wrench<Float>&);
template bool passes_rule<Exact>(const SearchZones<Exact>&, int, const std::vector<Wrench<Exact>>&);
template bool passes_rule<Float>(const SearchZones<Float>&, int, const std::vector<Wrench<Float>>&);

}  // namespace certgrasp
