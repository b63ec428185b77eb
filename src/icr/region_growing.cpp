#include "certgrasp/icr/region_growing.hpp"

#include <deque>

#include "certgrasp/errors.hpp"

namespace certgrasp {

template <class T>
std::vector<Wrench<T>> point_wrenches(const GraspObject& object, const ContactModel& model, int index) {
  const Contact<T> c = object.contact<T>(index);
  WrenchSet<T> w;
  append_contact_wrenches(c, contact_primitives<T>(c.normal, model), object.torque_frame<T>(), 0, w);
  return std::move(w.wrenches);
}

namespace {

bool has_zero_normal(const GraspObject& object, int index) {
  const auto& n = object.exact_points().normals[index];
  return sgn(n[0]) == 0 && sgn(n[1]) == 0 && sgn(n[2]) == 0;
}

}  // namespace

template <class T>
bool point_in_zone(const GraspObject& object, const ContactModel& model, const SearchZones<T>& zones,
                   int contact, int index) {
  if (has_zero_normal(object, index)) return false;
  return passes_rule(zones, contact, point_wrenches<T>(object, model, index));
}

template <class T>
std::vector<int> grow_region(const GraspObject& object, const ContactModel& model,
                             const SearchZones<T>& zones, int contact, int start, bool keep_start,
                             GrowthStats* stats) {
  CERTGRASP_ASSERT(contact >= 0 && contact < static_cast<int>(zones.contacts.size()), "contact index");
  const std::size_t n = object.num_points();
  if (start < 0 || static_cast<std::size_t>(start) >= n)
    throw InputError("contacts", std::to_string(start), "start point out of range");
  GrowthStats local;
  GrowthStats& st = stats ? *stats : local;
  std::vector<int> region;
  if (!keep_start) {
    ++st.points_tested;
    if (!point_in_zone(object, model, zones, contact, start)) return region;
  }
  const auto& pts = object.exact_points();
  std::vector<unsigned char> seen(n, 0);
  std::deque<int> open;
  seen[start] = 1;
  region.push_back(start);
  open.push_back(start);
  while (!open.empty()) {
    const int h = open.front();
    open.pop_front();
    for (int k = pts.neighbour_offsets[h]; k < pts.neighbour_offsets[h + 1]; ++k) {
      const int s = pts.neighbours[k];
      if (seen[s]) continue;
      seen[s] = 1;
      if (has_zero_normal(object, s)) {
        ++st.points_skipped;
        continue;
      }
      ++st.points_tested;
      if (passes_rule(zones, contact, point_wrenches<T>(object, model, s), &st.zone_tests)) {
        region.push_back(s);
        open.push_back(s);
      }
    }
  }
  return region;
}

template std::vector<Wrench<Exact>> point_wrenches<Exact>(const GraspObject&, const ContactModel&, int);
template std::vector<Wrench<Float>> point_wrenches<Float>(const GraspObject&, const ContactModel&, int);
template bool point_in_zone<Exact>(const GraspObject&, const ContactModel&, const SearchZones<Exact>&, int, int);
template bool point_in_zone<Float>(const GraspObject&, const ContactModel&, const SearchZones<Float>&, int, int);
template std::vector<int> grow_region<Exact>(const GraspObject&, const ContactModel&,
                                             const SearchZones<Exact>&, int, int, bool, GrowthStats*);
template std::vector<int> grow_region<Float>(const GraspObject&, const ContactModel&,
                                             const SearchZones<Float>&, int, int, bool, GrowthStats*);

}  // namespace certgrasp
