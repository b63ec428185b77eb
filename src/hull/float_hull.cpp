// Float 6D convex hull: reentrant qhull (libqhull_r) in double with its default options (facet
// merging, 'Qx' pre-merges in 6D), and the affine rank by an SVD with a relative tolerance.
// No certificate: this is the fast path users compare against (design.md section 5).
//
// Thread safety: every call owns its qhT, its error stream and its point copy; nothing global
// is touched, so convex_hull<Float> may run on several threads at once.
// The library never prints: qhull's messages go to an in-memory stream and are reported, when
// qhull fails, as the text of a HullError.

// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen 3.4's triangular products.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Dense>
#pragma GCC diagnostic pop

#include <libqhull_r/qhull_ra.h>  // declares its functions extern "C" itself

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "certgrasp/errors.hpp"
#include "certgrasp/hull/convex_hull.hpp"

namespace certgrasp {

namespace {

constexpr double kRelativeRankTolerance = 1e-12;

void check_finite(const std::vector<Wrench<Float>>& points) {
  for (std::size_t p = 0; p < points.size(); ++p)
    for (int i = 0; i < 6; ++i)
      if (!std::isfinite(points[p][i]))
        throw HullError("float hull: wrench " + std::to_string(p) + " has a non-finite coordinate");
}

/// An in-memory FILE* for qhull's messages (open_memstream), closed on scope exit.
class MessageStream {
public:
  MessageStream() : file_(open_memstream(&buffer_, &size_)) {
    if (!file_) throw HullError("float hull: cannot open an in-memory stream for qhull messages");
  }
  MessageStream(const MessageStream&) = delete;
  MessageStream& operator=(const MessageStream&) = delete;
  ~MessageStream() {
    if (file_) std::fclose(file_);
    std::free(buffer_);
  }
  FILE* file() const { return file_; }
  /// Everything written so far.
  std::string text() {
    std::fflush(file_);
    return buffer_ ? std::string(buffer_, size_) : std::string();
  }

private:
  char* buffer_ = nullptr;
  std::size_t size_ = 0;
  FILE* file_ = nullptr;
};

/// The line of qhull's output that states the error: the first line carrying an error code
/// QH6xxx (qhull's error range), else the first line mentioning "error", else the first
/// non-empty line. Warnings (QH7xxx) may precede it.
std::string first_error_line(const std::string& text) {
  std::vector<std::string_view> lines;
  std::string_view rest(text);
  while (!rest.empty()) {
    auto nl = rest.find('\n');
    std::string_view line = rest.substr(0, nl);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
    while (!line.empty() && line.front() == ' ') line.remove_prefix(1);
    if (!line.empty()) lines.push_back(line);
    if (nl == std::string_view::npos) break;
    rest.remove_prefix(nl + 1);
  }
  for (auto l : lines)
    if (l.size() >= 6 && l.substr(0, 3) == "QH6") return std::string(l);
  for (auto l : lines)
    if (l.find("error") != std::string_view::npos) return std::string(l);
  if (!lines.empty()) return std::string(lines.front());
  return "no message";
}

/// qhull's "the input is lower-dimensional" errors: QH6154 (initial simplex is flat) and
/// QH6214 (not enough points for an initial simplex).
bool is_flat_error(const std::string& text) {
  return text.find("QH6154") != std::string::npos || text.find("QH6214") != std::string::npos ||
         text.find("simplex is flat") != std::string::npos;  // "Initial simplex is flat"
}

/// Owns a qhT for one run; frees all of qhull's memory on scope exit (also after an error).
class QhullRun {
public:
  explicit QhullRun(FILE* errfile) { qh_zero(&qh_, errfile); }
  QhullRun(const QhullRun&) = delete;
  QhullRun& operator=(const QhullRun&) = delete;
  ~QhullRun() {
    int curlong = 0, totlong = 0;
    qh_freeqhull(&qh_, !qh_ALL);
    qh_memfreeshort(&qh_, &curlong, &totlong);
  }
  qhT* get() { return &qh_; }

private:
  qhT qh_;
};

}  // namespace

template <>
int affine_rank<Float>(const std::vector<Wrench<Float>>& points) {
  if (points.empty()) return -1;
  check_finite(points);
  if (points.size() == 1) return 0;
  const Eigen::Index rows = static_cast<Eigen::Index>(points.size() - 1);
  Eigen::Matrix<double, Eigen::Dynamic, 6> diff(rows, 6);
  double max_coord = 0;
  for (const auto& p : points)
    for (int i = 0; i < 6; ++i) max_coord = std::max(max_coord, std::abs(p[i]));
  for (Eigen::Index r = 0; r < rows; ++r)
    for (int i = 0; i < 6; ++i) diff(r, i) = points[r + 1][i] - points[0][i];
  if (max_coord == 0) return 0;
  // Singular values only (no U, V). JacobiSVD QR-preconditions tall matrices: O(n * 36).
  Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 6>> svd(diff);
  const auto& sigma = svd.singularValues();  // sorted, decreasing
  const double largest = sigma.size() > 0 ? sigma(0) : 0.0;
  // Relative to the largest singular value and to the coordinate magnitude: a difference of two
  // coordinates of size c carries a rounding error of about 1e-16 c.
  const double tol = kRelativeRankTolerance * std::max(largest, max_coord);
  int rank = 0;
  for (Eigen::Index k = 0; k < sigma.size(); ++k)
    if (sigma(k) > tol) ++rank;
  return rank;
}

template <>
ConvexHull<Float> convex_hull<Float>(const std::vector<Wrench<Float>>& points) {
  ConvexHull<Float> hull;
  hull.num_points = points.size();
  hull.affine_rank = affine_rank<Float>(points);
  if (hull.affine_rank < 6) return hull;

  std::vector<coordT> coords(points.size() * 6);
  for (std::size_t p = 0; p < points.size(); ++p)
    for (int i = 0; i < 6; ++i) coords[6 * p + i] = points[p][i];

  MessageStream messages;
  QhullRun run(messages.file());
  qhT* qh = run.get();
  char command[] = "qhull";
  const int exitcode = qh_new_qhull(qh, 6, static_cast<int>(points.size()), coords.data(), False,
                                    command, nullptr, messages.file());
  if (exitcode != 0) {
    const std::string text = messages.text();
    const std::string line = first_error_line(text);
    if (is_flat_error(text)) {
      // Our rank test said 6 (we would not have called qhull otherwise): qhull's tolerance is
      // coarser than ours, so the input is nearly flat. Report it rather than guess a rank.
      throw HullError("float hull: qhull found the input flat although its relative-1e-12 affine "
                      "rank is 6: " + line);
    }
    throw HullError("float hull: qhull failed (exit code " + std::to_string(exitcode) + "): " +
                    line);
  }

  facetT* facet;
  vertexT *vertex, **vertexp;
  hull.facets.reserve(static_cast<std::size_t>(qh->num_facets));
  FORALLfacets {
    HullFacet<Float> f;
    // qhull: normal . x + offset <= 0 inside, unit outward normal; ours: normal . x <= offset.
    for (int i = 0; i < 6; ++i) f.normal[i] = facet->normal[i];
    f.offset = -facet->offset;
    FOREACHvertex_(facet->vertices) { f.on_facet.push_back(qh_pointid(qh, vertex->point)); }
    std::sort(f.on_facet.begin(), f.on_facet.end());
    hull.facets.push_back(std::move(f));
  }
  return hull;
}

}  // namespace certgrasp
