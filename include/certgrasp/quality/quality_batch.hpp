#pragma once
/// @file
/// Many grasps (or wrench sets) at once: each row is what grasp_quality (wrench_set_quality)
/// decides for it, computed on several threads and kept as a compact row, so that a dataset of
/// thousands of grasps costs what its hulls cost (docs/design.md sections 3 and 6).

#include <optional>
#include <string>
#include <vector>

#include "certgrasp/quality/grasp_quality.hpp"

namespace certgrasp {

/// How a batch runs.
struct BatchSettings {
  int threads = 0;            ///< workers, >= 0 (0: all cores); the rows do not depend on it
  bool exact_values = false;  ///< keep each row's exact Q^2 (certified modes)
};

/// One grasp's answer, as grasp_quality gives it for the main side (inner, or outer when that is
/// the only one; a sandwich row carries the inner side and both bounds in `quality_lower` /
/// `quality_upper`).
struct QualityRow {
  /// Empty when the row was decided; otherwise why it was not (a float hull failure, a
  /// geometry error such as no friction left under the uncertainty), and the rest is unset.
  std::string error;
  ClosureStatus status = ClosureStatus::degenerate;
  Certifies certifies = Certifies::nothing;
  int rank = -1;            ///< affine rank of the wrenches
  double quality = 0;       ///< Q (0 unless interior), correctly rounded in certified modes
  double quality_lower = 0, quality_upper = 0;  ///< sandwich bounds (0 otherwise)
  std::optional<Exact> quality_squared;         ///< exact Q^2 when BatchSettings::exact_values
  /// Filtered mode: decided `outside` by interval enclosures alone (docs/design.md P3.3), without
  /// rationals or a hull; the answer is the same.
  bool by_intervals = false;
  bool decided() const { return error.empty(); }
};

/// The quality of every grasp of `grasps` (rows of point indices; rows may differ in length) on
/// `object`, in the order given. Every row is checked before any hull is built: InputError ("grasps") names
/// the first bad row (an index out of range, a duplicate or a degenerate point) and the
/// settings are checked as grasp_quality checks them. A row that fails while it is decided
/// (HullError of the float engine, GeometryError) is kept with its error; the others are
/// unaffected. Throws Cancelled when the token of `control` asks (polled by every hull); its
/// progress stage "grasps" counts the rows done. In filtered mode with one linearisation and no
/// uncertainty a row is first tried by the outside certificate of docs/design.md P3.3.
std::vector<QualityRow> grasp_quality_batch(const GraspObject& object, const std::vector<std::vector<int>>& grasps,
                                            const GraspQualitySettings& settings, const BatchSettings& batch = {},
                                            const RunControl& control = {});

/// The quality of every wrench set of `sets` decided in `mode` (wrench_set_quality per row), as
/// grasp_quality_batch runs grasps.
std::vector<QualityRow> wrench_set_quality_batch(const std::vector<WrenchSet<Exact>>& sets, Arithmetic mode,
                                                 const BatchSettings& batch = {}, const RunControl& control = {});

}  // namespace certgrasp
