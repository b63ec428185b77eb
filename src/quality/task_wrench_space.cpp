#include "certgrasp/quality/task_wrench_space.hpp"

#include <fstream>
#include <sstream>

#include "certgrasp/errors.hpp"
#include "certgrasp/io/wrench_file.hpp"
#include "icr/zone_lp.hpp"
#include "io/input_bytes.hpp"

namespace certgrasp {

namespace {

Exact dot(const Wrench<Exact>& a, const Wrench<Exact>& b) {
  Exact s = 0;
  for (int i = 0; i < 6; ++i) s += a[i] * b[i];
  return s;
}

Exact quadratic_form(const std::array<Wrench<Exact>, 6>& m, const Wrench<Exact>& a) {
  Exact s = 0;
  for (int i = 0; i < 6; ++i) s += a[i] * dot(m[i], a);
  return s;
}

/// h_T(a) > 0, = 0 or < 0, exactly (ellipsoid: a.c + sqrt(q), q > 0).
int support_sign(const TaskThreshold& h, TaskKind kind) {
  if (kind == TaskKind::polytope) return sgn(h.shift);
  if (sgn(h.shift) >= 0) return sgn(h.root_argument) > 0 ? 1 : sgn(h.shift);
  return cmp(h.root_argument, h.shift * h.shift);
}

}  // namespace

void TaskWrenchSpace::validate() const {
  if (kind == TaskKind::polytope) {
    if (vertices.empty()) throw InputError("task-wrenches", "", "a task polytope needs at least one vertex");
    return;
  }
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < i; ++j)
      if (matrix[i][j] != matrix[j][i])
        throw InputError("task-wrenches", "M[" + std::to_string(i + 1) + "][" + std::to_string(j + 1) + "] = " +
                                              to_string(matrix[i][j]) + ", M[" + std::to_string(j + 1) + "][" +
                                              std::to_string(i + 1) + "] = " + to_string(matrix[j][i]),
                         "the ellipsoid matrix must be symmetric");
  // Positive definite iff every pivot of the symmetric elimination without row exchanges is > 0
  // (the k-th pivot is the ratio of the k-th and (k-1)-th leading principal minors, Sylvester).
  std::array<Wrench<Exact>, 6> a = matrix;
  for (int k = 0; k < 6; ++k) {
    if (sgn(a[k][k]) <= 0)
      throw InputError("task-wrenches", "leading minor " + std::to_string(k + 1),
                       "the ellipsoid matrix must be positive definite (this leading principal minor is not > 0)");
    for (int i = k + 1; i < 6; ++i) {
      const Exact f = a[i][k] / a[k][k];
      for (int j = k; j < 6; ++j) a[i][j] -= f * a[k][j];
    }
  }
}

TaskWrenchSpace parse_task_wrenches(const std::string& text, const std::string& name, const InputLimits& limits) {
  // The keyword line, if any, is blanked (its newline kept) so that line numbers stay the file's.
  std::string body = text;
  bool ellipsoid = false;
  std::size_t pos = 0;
  while (pos < body.size()) {
    std::size_t end = body.find('\n', pos);
    if (end == std::string::npos) end = body.size();
    std::string_view line(body.data() + pos, end - pos);
    if (auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    const std::size_t a = line.find_first_not_of(" \t\r");
    if (a != std::string_view::npos) {
      const std::size_t b = line.find_last_not_of(" \t\r");
      if (line.substr(a, b - a + 1) == "ellipsoid") {
        ellipsoid = true;
        for (std::size_t i = pos; i < end; ++i) body[i] = ' ';
      }
      break;
    }
    pos = end + 1;
  }
  std::istringstream in(body);
  const WrenchSet<Exact> rows = parse_wrenches(in, name, limits);
  TaskWrenchSpace t;
  if (!ellipsoid) {
    t.kind = TaskKind::polytope;
    t.vertices = rows.wrenches;
  } else {
    t.kind = TaskKind::ellipsoid;
    if (rows.size() != 7)
      throw FileError(name, 0, "an ellipsoid needs 7 rows (the centre, then the 6 rows of M), got " +
                                   std::to_string(rows.size()));
    t.centre = rows.wrenches[0];
    for (int i = 0; i < 6; ++i) t.matrix[i] = rows.wrenches[i + 1];
  }
  t.validate();
  return t;
}

TaskWrenchSpace read_task_wrench_file(const std::string& path, const InputLimits& limits) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, 0, "cannot open file");
  internal::check_file_size(path, limits.file_bytes);
  std::ostringstream s;
  s << in.rdbuf();
  return parse_task_wrenches(s.str(), path, limits);
}

TaskThreshold task_threshold(const TaskWrenchSpace& t, const Wrench<Exact>& a) {
  if (t.kind == TaskKind::ellipsoid) return {dot(a, t.centre), quadratic_form(t.matrix, a)};
  Exact best = dot(a, t.vertices.front());
  for (const auto& v : t.vertices) {
    const Exact d = dot(a, v);
    if (d > best) best = d;
  }
  return {best, Exact(0)};
}

TaskContainment task_containment(const ConvexHull<Exact>& hull, const TaskWrenchSpace& t) {
  if (hull.affine_rank != 6)
    throw InputError("task-wrenches", "affine rank " + std::to_string(hull.affine_rank),
                     "containment of a task set needs a full-dimensional wrench hull");
  TaskContainment r;
  r.contained = true;
  bool origin_interior = true;
  // Polytope: t in [lo, hi] with hi = min b/h over h > 0, lo = max(0, max b/h over h < 0), and
  // b >= 0 where h = 0 (P3.4).
  Exact lo = 0, hi = 0;
  bool has_hi = false, feasible = true;
  for (std::size_t k = 0; k < hull.facets.size(); ++k) {
    const auto& f = hull.facets[k];
    const TaskThreshold h = task_threshold(t, f.normal);
    // h <= b: b - shift >= sqrt(Y) <=> b - shift >= 0 and (b - shift)^2 >= Y.
    const Exact d = f.offset - h.shift;
    const bool inside = sgn(d) >= 0 && d * d >= h.root_argument;
    if (!inside && r.contained) {
      r.contained = false;
      r.violated_facet = static_cast<int>(k);
    }
    if (sgn(f.offset) <= 0) origin_interior = false;
    if (t.kind != TaskKind::polytope) continue;
    const int s = sgn(h.shift);
    if (s > 0) {
      const Exact q = f.offset / h.shift;
      if (!has_hi || q < hi) hi = q;
      has_hi = true;
    } else if (s < 0) {
      const Exact q = f.offset / h.shift;
      if (q > lo) lo = q;
    } else if (sgn(f.offset) < 0) {
      feasible = false;
    }
  }
  if (t.kind == TaskKind::polytope) {
    r.scale_exact = true;
    if (!has_hi) {
      r.scale_exists = feasible;
      r.scale_unbounded = feasible;
    } else {
      r.scale_exists = feasible && sgn(hi) >= 0 && lo <= hi;
      if (r.scale_exists) r.scale = hi;
    }
    return r;
  }
  // Ellipsoid, origin interior: t_low = min over h > 0 of b / h_up with h_up = a.c + an upper bound
  // of sqrt(a^T M a) >= h > 0, so t_low h <= b on every facet (P3.5); undefined otherwise.
  if (!origin_interior) return r;
  r.scale_exists = true;
  r.scale_unbounded = true;
  for (const auto& f : hull.facets) {
    const TaskThreshold h = task_threshold(t, f.normal);
    if (support_sign(h, t.kind) <= 0) continue;
    const Exact h_up = h.shift + internal::sqrt_upper_bound(h.root_argument);
    const Exact q = f.offset / h_up;
    if (r.scale_unbounded || q < r.scale) r.scale = q;
    r.scale_unbounded = false;
  }
  return r;
}

}  // namespace certgrasp
