#include "certgrasp/quality/quality_batch.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>

#include <CGAL/Interval_nt.h>

#include "certgrasp/errors.hpp"
#include "contact/interval_wrenches.hpp"
#include "quality/outside_certificate.hpp"
#include "parallel_rows.hpp"
#include "run_stage.hpp"

namespace certgrasp {

namespace {

/// Runs row(i, control) for every i < n on `threads` workers (0: all cores); the rows' hulls poll
/// the token of `control` but report no progress (several run at once); the stage "grasps"
/// counts the rows done; the exception of the lowest failing row is rethrown (parallel_rows).
template <class Row>
void run_rows(std::size_t n, int threads, const RunControl& control, Row&& row) {
  if (threads < 0) throw InputError("threads", std::to_string(threads), "must be >= 0 (0: all cores)");
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  internal::RunStage stage(control, "grasps", n);
  RunControl row_control;
  row_control.token = control.token;
  internal::parallel_rows(n, internal::worker_count(n, threads), [&](std::size_t i) {
    control.check();
    row(i, row_control);
    const std::size_t d = ++done;
    const std::lock_guard lock(progress_mutex);
    stage.step(d);
  });
  stage.finish(n);
}

void fill_side(const QualitySide& side, bool certified, bool exact_values, QualityRow& row) {
  row.status = side.status();
  row.quality = side.quality();
  row.rank = certified ? side.exact.rank : side.floating.rank;
  if (certified && exact_values) row.quality_squared = side.exact.quality_squared;
}

}  // namespace

std::vector<QualityRow> grasp_quality_batch(const GraspObject& object, const std::vector<std::vector<int>>& grasps,
                                            const GraspQualitySettings& settings, const BatchSettings& batch,
                                            const RunControl& control) {
  for (std::size_t r = 0; r < grasps.size(); ++r) {
    try {
      object.contacts<Float>(grasps[r]);
    } catch (const InputError& e) {
      throw InputError("grasps", "", "row " + std::to_string(r) + ": " + e.what());
    }
  }
  std::vector<QualityRow> rows(grasps.size());
  const bool certified = is_certified(settings.arithmetic);
  // Filtered mode, one linearisation, no uncertainty: a row whose interval wrenches prove the
  // origin outside (P3.3) needs no exact hull; it is exactly what grasp_quality would answer.
  std::optional<internal::IntervalWrenches> filter;
  Linearisation side = Linearisation::inner;
  if (settings.arithmetic == Arithmetic::filtered && settings.linearisation != QualityLinearisation::sandwich &&
      !settings.uncertainty.friction_changes() && sgn(settings.uncertainty.dp) == 0) {
    side = settings.linearisation == QualityLinearisation::inner ? Linearisation::inner : Linearisation::outer;
    filter.emplace(object, settings.model.with_linearisation(side));
  }
  run_rows(grasps.size(), batch.threads, control, [&](std::size_t i, const RunControl& row_control) {
    QualityRow& row = rows[i];
    if (filter) {
      bool outside = false;
      {
        CGAL::Protect_FPU_rounding<true> upward;
        std::vector<Wrench<CGAL::Interval_nt<false>>> boxes;
        bool enclosed = true;
        for (const int p : grasps[i]) enclosed = enclosed && filter->append(p, boxes);
        outside = enclosed && internal::certify_outside(boxes);
      }
      if (outside) {
        row.status = ClosureStatus::outside;
        row.by_intervals = true;
        row.rank = 6;
        row.certifies = certifies(ClosureStatus::outside, side, settings.arithmetic);
        if (batch.exact_values) row.quality_squared = Exact(0);
        return;
      }
    }
    try {
      const GraspQuality q = grasp_quality(object, grasps[i], settings, row_control);
      fill_side(q.inner ? *q.inner : *q.outer, certified, batch.exact_values, row);
      row.certifies = q.certifies;
      row.quality_lower = q.quality_lower;
      row.quality_upper = q.quality_upper;
    } catch (const HullError& e) {
      row.error = e.what();
    } catch (const GeometryError& e) {
      row.error = e.what();
    }
  });
  return rows;
}

std::vector<QualityRow> wrench_set_quality_batch(const std::vector<WrenchSet<Exact>>& sets, Arithmetic mode,
                                                 const BatchSettings& batch, const RunControl& control) {
  std::vector<QualityRow> rows(sets.size());
  const bool certified = is_certified(mode);
  run_rows(sets.size(), batch.threads, control, [&](std::size_t i, const RunControl& row_control) {
    QualityRow& row = rows[i];
    try {
      const WrenchSetQuality q = wrench_set_quality(sets[i], mode, row_control);
      row.status = q.status();
      row.quality = q.quality();
      row.rank = certified ? q.exact.rank : q.floating.rank;
      row.certifies = q.certifies;
      if (certified && batch.exact_values) row.quality_squared = q.exact.quality_squared;
    } catch (const HullError& e) {
      row.error = e.what();
    } catch (const GeometryError& e) {
      row.error = e.what();
    }
  });
  return rows;
}

}  // namespace certgrasp
