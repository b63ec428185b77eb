#pragma once
/// @file
/// Task wrench spaces (docs/design.md section 3.2): a required wrench set T, a polytope (its
/// vertices) or an ellipsoid {c + M^(1/2) z : |z| <= 1} (centre c, symmetric positive-definite
/// 6 x 6 matrix M), instead of the ball of radius Q_r. Support function h_T(a) = max over the
/// vertices of a.v, or a.c + sqrt(a^T M a); T lies in {a.x <= b} iff h_T(a) <= b.
///
/// File format (--task-wrenches FILE): a wrench file (io/wrench_file.hpp), one vertex per row;
/// or, when the first line that is neither blank nor a comment is the word `ellipsoid`, a wrench
/// file of exactly 7 rows: the centre c, then the rows of M.

#include <array>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "certgrasp/enum_names.hpp"
#include "certgrasp/hull/convex_hull.hpp"
#include "certgrasp/io/input_limits.hpp"
#include "certgrasp/wrench.hpp"

namespace certgrasp {

enum class TaskKind { polytope, ellipsoid };
/// Names "polytope" and "ellipsoid" (to_string(TaskKind)).
template <>
struct EnumNames<TaskKind> {
  static constexpr std::string_view field = "task-wrenches";
  static constexpr std::array<EnumName<TaskKind>, 2> names{{{TaskKind::polytope, "polytope"},
                                                           {TaskKind::ellipsoid, "ellipsoid"}}};
};

struct TaskWrenchSpace {
  TaskKind kind = TaskKind::polytope;
  std::vector<Wrench<Exact>> vertices;      ///< polytope: the vertices (at least one)
  Wrench<Exact> centre{};                   ///< ellipsoid: c
  std::array<Wrench<Exact>, 6> matrix{};    ///< ellipsoid: M, symmetric positive definite
  /// Throws InputError (naming the offending entry or minor) when a polytope has no vertex or an
  /// ellipsoid's M is not symmetric or not positive definite (a leading minor <= 0, exactly).
  void validate() const;
};

/// Reads a task file exactly (format above). Throws FileError (with the line) for a malformed
/// file and InputError when validate() refuses it.
TaskWrenchSpace read_task_wrench_file(const std::string& path,
                                      const InputLimits& limits = InputLimits::from_environment());
/// Same from text; `name` is used in error messages.
TaskWrenchSpace parse_task_wrenches(const std::string& text, const std::string& name,
                                    const InputLimits& limits = InputLimits::from_environment());

/// A half-space test a.x > h_T(a) written as A - shift > sqrt(Y) (P3.5): polytope shift = h_T(a),
/// Y = 0; ellipsoid shift = a.c, Y = a^T M a.
struct TaskThreshold {
  Exact shift;
  Exact root_argument;
};
TaskThreshold task_threshold(const TaskWrenchSpace& t, const Wrench<Exact>& a);

/// Whether T lies in CH(W) and the largest t >= 0 with t T inside (P3.4, P3.5).
struct TaskContainment {
  bool contained = false;   ///< T ⊆ CH(W): h_T(a_k) <= b_k for every facet
  int violated_facet = -1;  ///< the first facet with h_T(a_k) > b_k (-1 when contained)
  /// The set {t >= 0 : t T ⊆ CH(W)} is an interval; empty when no such t exists.
  bool scale_exists = false;
  bool scale_unbounded = false;  ///< every h_T(a_k) <= 0 on the facets that bound t
  /// Polytope: the largest t, exact. Ellipsoid: only when the origin is interior to CH(W) (else
  /// scale_exists stays false: not computed), a rational lower bound t_low of the largest t with
  /// t_low T ⊆ CH(W) proven (the root rounded up, P3.5).
  Exact scale;
  bool scale_exact = false;
};
/// For a full-dimensional exact hull. Throws InputError when hull.affine_rank < 6.
TaskContainment task_containment(const ConvexHull<Exact>& hull, const TaskWrenchSpace& t);

}  // namespace certgrasp
