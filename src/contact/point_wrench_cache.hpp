#pragma once
// Per-point wrenches computed once and kept: the workspace of a search over one object and one
// model (the grasp synthesis evaluates the same points in many grasps). The generation itself is
// point_wrenches (certgrasp/contact/point_wrenches.hpp). The ICR region growing does not keep
// them: it tests each point once per region, and keeping them for a million-face object would
// cost hundreds of bytes per face.

#include <optional>
#include <vector>

#include "certgrasp/contact/point_wrenches.hpp"

namespace certgrasp::internal {

/// The object and the model must outlive the cache. Not thread-safe: one cache per thread.
/// Memory: one slot per point, filled only for the points asked for. Indices must be in range.
template <class T>
class PointWrenchCache {
public:
  PointWrenchCache(const GraspObject& object, const ContactModel& model);

  /// The wrenches of point `index` (as point_wrenches); computed on the first call.
  const std::vector<Wrench<T>>& wrenches(int index);

  /// The certified generator's scale of mu at point `index` (GeneratorReport::mu_scale; exact
  /// mode only, 1 in float mode).
  const Exact& mu_scale(int index);

private:
  struct Entry {
    std::vector<Wrench<T>> wrenches;
    Exact mu_scale;
  };
  const Entry& entry(int index);

  const GraspObject& object_;
  const ContactModel& model_;
  TorqueFrame<T> frame_;
  std::vector<std::optional<Entry>> entries_;
};

}  // namespace certgrasp::internal
