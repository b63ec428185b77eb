#include "certgrasp/quality/cross_check.hpp"

#include <cmath>

#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/errors.hpp"

namespace certgrasp {

CrossCheck cross_check(const std::vector<Wrench<Exact>>& wrenches, double relative_tolerance) {
  if (!std::isfinite(relative_tolerance) || relative_tolerance < 0)
    throw InputError("relative tolerance", format_double(relative_tolerance), "must be a finite number >= 0");
  CrossCheck r;
  r.exact = evaluate_closure(convex_hull(wrenches));
  std::vector<Wrench<Float>> rounded;
  rounded.reserve(wrenches.size());
  for (const auto& w : wrenches) {
    Wrench<Float> d;
    for (int i = 0; i < 6; ++i) d[i] = to_double(w[i]);
    rounded.push_back(d);
  }
  try {
    r.floating = evaluate_closure(convex_hull(rounded));
  } catch (const HullError& e) {
    r.float_failed = true;
    r.float_error = e.what();
    r.disagreements.push_back(std::string("float engine failed: ") + e.what());
    return r;
  }
  if (r.exact.status != r.floating.status)
    r.disagreements.push_back("status: exact " + to_string(r.exact.status) + ", float " +
                              to_string(r.floating.status));
  if (r.exact.rank != r.floating.rank)
    r.disagreements.push_back("rank: exact " + std::to_string(r.exact.rank) + ", float " +
                              std::to_string(r.floating.rank));
  if (r.exact.num_facets != r.floating.num_facets)
    r.disagreements.push_back("facets: exact " + std::to_string(r.exact.num_facets) + ", float " +
                              std::to_string(r.floating.num_facets));
  const double qe = r.exact.quality, qf = r.floating.quality;
  if (std::fabs(qe - qf) > relative_tolerance * std::fmax(qe, 1e-300))
    r.disagreements.push_back("quality: exact " + format_double(qe) + ", float " + format_double(qf));
  return r;
}

CrossCheck cross_check(const GraspObject& object, const std::vector<int>& contacts, const ContactModel& model,
                       double relative_tolerance) {
  const WrenchSet<Exact> w = primitive_wrenches(object.contacts<Exact>(contacts), model, object.torque_frame<Exact>());
  return cross_check(w.wrenches, relative_tolerance);
}

}  // namespace certgrasp
