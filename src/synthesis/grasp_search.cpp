// Grasp synthesis by hill climbing over mesh neighbours (see grasp_search.hpp for the method).
#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/synthesis/grasp_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>

#include "certgrasp/errors.hpp"
#include "certgrasp/hull/convex_hull.hpp"
#include "run_stage.hpp"
#include "contact/point_wrench_cache.hpp"
#include "synthesis/region_objective.hpp"

namespace certgrasp {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr double kRelativeImprovement = 1e-10;
constexpr int kStartCandidates = 8;
constexpr int kMaxVerificationRounds = 5;  // 1 + at most 4 refinements
constexpr std::size_t kRingSamples = 8;     // move targets per contact on a ring of radius > 1

/// Unbiased integer in [0, n) from a 64-bit engine, by rejection of the short last block.
/// Platform independent (mt19937_64's output sequence is fixed by the standard).
std::uint64_t uniform_below(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t threshold = (0 - n) % n;  // 2^64 mod n
  for (;;) {
    const std::uint64_t r = rng();
    if (r >= threshold) return r % n;
  }
}

/// s improves on ref by more than the relative tolerance.
bool improves(double s, double ref) {
  if (!(s > ref)) return false;
  if (ref == kNegInf) return true;
  return s - ref > kRelativeImprovement * std::max(std::abs(ref), std::abs(s));
}

std::vector<int> sorted(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  return v;
}

struct Counters {
  std::size_t evaluations = 0, hull_failures = 0, exact_evaluations = 0;
  Arithmetic arithmetic = Arithmetic::filtered;
  FilterStats filter;
  std::size_t degenerate = 0, outside = 0, boundary = 0, interior = 0;
};

/// Float and exact evaluation of grasps with per-point wrench caches and a float score memo.
class Evaluator {
public:
  Evaluator(const GraspObject& object, const ContactModel& model, Counters& counters, const RunControl& control)
      : model_(model), counters_(counters), float_w_(object, model), exact_w_(object, model) {
    control_.token = control.token;  // the many small hulls poll the token but report nothing
  }

  /// The float score (grasp-order independent; memoised by the sorted indices).
  double score(const std::vector<int>& grasp) {
    std::vector<int> key = sorted(grasp);
    auto it = memo_.find(key);
    if (it != memo_.end()) return it->second;
    control_.check();
    const std::vector<Wrench<Float>> w = float_wrenches(key);
    double s = kNegInf;
    ++counters_.evaluations;
    try {
      const ConvexHull<Float> hull = convex_hull<Float>(w);
      const ClosureResult<Float> r = evaluate_closure(hull);
      switch (r.status) {
        case ClosureStatus::interior:
          ++counters_.interior;
          s = r.quality;
          break;
        case ClosureStatus::degenerate: ++counters_.degenerate; break;
        case ClosureStatus::boundary:
        case ClosureStatus::outside:
          ++(r.status == ClosureStatus::boundary ? counters_.boundary : counters_.outside);
          s = std::numeric_limits<double>::infinity();
          for (const auto& f : hull.facets) s = std::min(s, f.offset);
          if (!(s <= 0)) s = 0;  // qhull and evaluate_closure agree on the sign; be safe
          break;
      }
    } catch (const HullError&) {
      ++counters_.hull_failures;
      s = kNegInf;
    }
    memo_.emplace(std::move(key), s);
    return s;
  }

  /// Float closure of a grasp whose float score was finite (its hull did not fail).
  ClosureResult<Float> floating(const std::vector<int>& grasp) {
    return evaluate_closure(convex_hull<Float>(float_wrenches(sorted(grasp))));
  }

  /// Exact closure of a grasp.
  ClosureResult<Exact> exact(const std::vector<int>& grasp) {
    std::vector<int> key = sorted(grasp);
    auto it = exact_memo_.find(key);
    if (it != exact_memo_.end()) return it->second;
    control_.check();
    WrenchSet<Exact> w;
    for (std::size_t c = 0; c < key.size(); ++c)
      for (const auto& x : exact_w_.wrenches(key[c])) w.add(x, static_cast<int>(c));
    ++counters_.exact_evaluations;
    ClosureResult<Exact> r = certified_closure(w, counters_.arithmetic, &counters_.filter, control_);
    exact_memo_.emplace(std::move(key), r);
    return r;
  }

  /// mu times the worst certified generator scale over the grasp's contacts.
  Exact mu_effective(const std::vector<int>& grasp) {
    const bool inner = model_.linearisation() == Linearisation::inner;
    Exact worst;
    bool first = true;
    for (int p : grasp) {
      const Exact& m = exact_w_.mu_scale(p);
      if (first || (inner ? m < worst : m > worst)) worst = m;
      first = false;
    }
    return model_.mu() * worst;
  }

private:
  /// The float primitive wrenches of the points `key`, in that order.
  std::vector<Wrench<Float>> float_wrenches(const std::vector<int>& key) {
    std::vector<Wrench<Float>> w;
    for (int p : key) {
      const auto& pw = float_w_.wrenches(p);
      w.insert(w.end(), pw.begin(), pw.end());
    }
    return w;
  }

  const ContactModel& model_;
  Counters& counters_;
  RunControl control_;
  internal::PointWrenchCache<Float> float_w_;
  internal::PointWrenchCache<Exact> exact_w_;
  std::map<std::vector<int>, double> memo_;
  std::map<std::vector<int>, ClosureResult<Exact>> exact_memo_;
};

/// Thrown inside a climb when the time budget is exhausted.
struct OutOfTime {};

class Search {
public:
  Search(const GraspObject& object, const SynthesisSettings& s, const SynthesisProgress& progress,
         const RunControl& control)
      : object_(object), settings_(s), progress_(progress), control_(control),
        eval_(object, s.model, counters_, control),
        rng_(s.seed), start_time_(Clock::now()) {
    counters_.arithmetic = s.arithmetic;
    const auto& fp = object.float_points();
    usable_.assign(object.num_points(), false);
    for (std::size_t i = 0; i < object.num_points(); ++i) {
      const auto& fn = fp.normals[i];
      const bool float_ok = std::isfinite(fn[0]) && std::isfinite(fn[1]) && std::isfinite(fn[2]) &&
                            !is_zero(fn);
      usable_[i] = object.usable(static_cast<int>(i)) && float_ok;
      if (usable_[i]) usable_list_.push_back(static_cast<int>(i));
    }
    seen_.assign(object.num_points(), 0);
    // A budget beyond what the clock can represent from now (about 292 years of nanoseconds)
    // can never run out: no deadline, rather than an overflowed one in the past.
    const double representable =
        std::chrono::duration<double>(Clock::time_point::max() - start_time_).count() / 2;
    if (s.time_budget_seconds > 0 && s.time_budget_seconds < representable)
      deadline_ = start_time_ + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(s.time_budget_seconds));
  }

  const std::vector<int>& usable_list() const { return usable_list_; }
  bool usable(int p) const { return usable_[p]; }

  SynthesisResult run();

private:
  struct ClimbEnd {
    std::vector<int> grasp;  // grasp order
    double score;
    int restart;
  };

  /// Calls f(moved) for every single neighbour move of `grasp`: contact i moved to a usable
  /// neighbour of it that is not in the grasp (grasp order kept).
  template <class F>
  void for_each_neighbour_move(const std::vector<int>& grasp, F&& f) const {
    const std::set<int> in_grasp(grasp.begin(), grasp.end());
    for (std::size_t i = 0; i < grasp.size(); ++i)
      for (int nb : object_.neighbours(grasp[i])) {
        if (!usable_[nb] || in_grasp.count(nb)) continue;
        std::vector<int> moved = grasp;
        moved[i] = nb;
        f(moved);
      }
  }

  void check_time() {
    if (deadline_ && Clock::now() >= *deadline_) throw OutOfTime{};
  }
  double score(const std::vector<int>& g) {
    check_time();
    return eval_.score(g);
  }
  void report(int restart, int iteration) {
    if (progress_) progress_(restart, iteration, best_quality_);
  }
  void note_score(double s) {
    if (s > 0) best_quality_ = std::max(best_quality_, s);
  }

  std::vector<int> random_start();
  /// Steepest-ascent float climb from `g` (modified in place) with moves of `radius` rings
  /// first, halved whenever none improves, down to single neighbour moves; returns its score.
  /// Throws OutOfTime (with `g` and `current_score_` holding the last accepted grasp).
  double climb(std::vector<int>& g, int restart, int radius);
  /// The move targets of point p at ring r: its neighbours for r = 1; otherwise up to
  /// kRingSamples usable points at hop distance exactly r, evenly spaced in index order.
  const std::vector<int>& ring(int p, int r);
  /// The largest move radius of a climb (settings, or automatic).
  int move_radius() const;
  bool too_close(const std::vector<int>& a, const std::vector<int>& b) const;
  std::set<int> ball(int p, int radius) const;

  const GraspObject& object_;
  const SynthesisSettings& settings_;
  const SynthesisProgress& progress_;
  const RunControl& control_;
  Counters counters_;
  Evaluator eval_;
  std::mt19937_64 rng_;
  Clock::time_point start_time_;
  std::optional<Clock::time_point> deadline_;
  std::vector<bool> usable_;
  std::vector<int> usable_list_;
  double best_quality_ = 0;
  double current_score_ = kNegInf;
  std::size_t moves_ = 0;
  // ring(): visited stamps per point, BFS buffers and the result.
  std::vector<unsigned> seen_;
  unsigned stamp_ = 0;
  std::vector<int> frontier_, next_, ring_;
};

int Search::move_radius() const {
  if (settings_.move_radius > 0) return settings_.move_radius;
  // About a sixteenth of the hop diameter of a surface with this many points.
  const double side = std::sqrt(static_cast<double>(usable_list_.size()));
  return std::max(1, static_cast<int>(side / 16));
}

std::vector<int> Search::random_start() {
  const int n = settings_.fingers;
  const std::size_t u = usable_list_.size();
  const auto& pts = object_.float_points().points;
  std::vector<int> g;
  std::set<int> chosen;
  g.push_back(usable_list_[uniform_below(rng_, u)]);
  chosen.insert(g.back());
  while (static_cast<int>(g.size()) < n) {
    int best = -1;
    double best_d = -1;
    for (int c = 0; c < kStartCandidates; ++c) {
      int p;
      do {
        p = usable_list_[uniform_below(rng_, u)];
      } while (chosen.count(p));
      double d = std::numeric_limits<double>::infinity();
      for (int q : g) d = std::min(d, squared_norm(pts[p] - pts[q]));
      if (d > best_d) best_d = d, best = p;
    }
    g.push_back(best);
    chosen.insert(best);
  }
  return g;
}

const std::vector<int>& Search::ring(int p, int r) {
  ring_.clear();
  if (r == 1) {
    for (int nb : object_.neighbours(p)) ring_.push_back(nb);
    return ring_;
  }
  // BFS to depth r with a stamp per search (no per-call allocation of the visited set).
  if (++stamp_ == 0) {
    std::fill(seen_.begin(), seen_.end(), 0u);
    stamp_ = 1;
  }
  seen_[static_cast<std::size_t>(p)] = stamp_;
  std::vector<int>& frontier = frontier_;
  std::vector<int>& next = next_;
  frontier.assign(1, p);
  for (int depth = 0; depth < r && !frontier.empty(); ++depth) {
    next.clear();
    for (int q : frontier)
      for (int nb : object_.neighbours(q))
        if (seen_[static_cast<std::size_t>(nb)] != stamp_) {
          seen_[static_cast<std::size_t>(nb)] = stamp_;
          next.push_back(nb);
        }
    std::swap(frontier, next);
  }
  // The points at depth exactly r, ascending, thinned to kRingSamples evenly spaced ones.
  std::vector<int> at(frontier.begin(), frontier.end());
  std::sort(at.begin(), at.end());
  at.erase(std::remove_if(at.begin(), at.end(), [&](int q) { return !usable_[static_cast<std::size_t>(q)]; }), at.end());
  const std::size_t m = at.size(), k = std::min<std::size_t>(m, kRingSamples);
  for (std::size_t j = 0; j < k; ++j) ring_.push_back(at[j * m / k]);
  return ring_;
}

double Search::climb(std::vector<int>& g, int restart, int radius) {
  current_score_ = kNegInf;
  current_score_ = score(g);
  note_score(current_score_);
  report(restart, 0);
  int r = std::max(1, radius);
  for (int it = 0; it < settings_.max_iterations;) {
    std::vector<int> best_move;
    double best_score = current_score_;
    std::set<int> in_grasp(g.begin(), g.end());
    for (std::size_t i = 0; i < g.size(); ++i) {
      for (int nb : ring(g[i], r)) {
        if (!usable_[nb] || in_grasp.count(nb)) continue;
        std::vector<int> cand = g;
        cand[i] = nb;
        const double s = score(cand);
        if (improves(s, best_score)) best_score = s, best_move = std::move(cand);
      }
    }
    if (best_move.empty()) {
      if (r == 1) break;
      r /= 2;  // no better move this far out: look closer
      continue;
    }
    g = std::move(best_move);
    current_score_ = best_score;
    ++moves_;
    ++it;
    note_score(current_score_);
    report(restart, it);
  }
  return current_score_;
}

std::set<int> Search::ball(int p, int radius) const {
  std::set<int> seen{p};
  std::vector<int> frontier{p};
  for (int r = 0; r < radius && !frontier.empty(); ++r) {
    std::vector<int> next;
    for (int q : frontier)
      for (int nb : object_.neighbours(q))
        if (seen.insert(nb).second) next.push_back(nb);
    frontier = std::move(next);
  }
  return seen;
}

bool Search::too_close(const std::vector<int>& a, const std::vector<int>& b) const {
  // Hausdorff hop distance < D, i.e. every point of each grasp is within D - 1 hops of a point
  // of the other.
  const int D = std::max(1, settings_.min_spacing);
  auto covered = [&](const std::vector<int>& x, const std::vector<int>& y) {
    for (int p : x) {
      const std::set<int> near = ball(p, D - 1);
      bool hit = false;
      for (int q : y) hit |= near.count(q) > 0;
      if (!hit) return false;
    }
    return true;
  };
  return covered(a, b) && covered(b, a);
}

SynthesisResult Search::run() {
  SynthesisResult result;
  const SynthesisSettings& s = settings_;
  std::vector<ClimbEnd> ends;

  // ---- search (float)
  internal::RunStage climbs(control_, "climbs", static_cast<std::size_t>(s.restarts));
  for (int r = 0; r < s.restarts && !result.budget_exhausted; ++r) {
    climbs.step(static_cast<std::size_t>(r));
    std::vector<int> g = (r == 0 && !s.initial.empty()) ? s.initial : random_start();
    ++result.restarts_done;
    try {
      const double sc = climb(g, r, move_radius());
      ends.push_back({g, sc, r});
    } catch (const OutOfTime&) {
      result.budget_exhausted = true;
      // Keep the last accepted grasp of the interrupted climb if it was evaluated.
      if (current_score_ > kNegInf && current_score_ > 0) ends.push_back({g, current_score_, r});
    }
  }
  climbs.finish(static_cast<std::size_t>(result.restarts_done));

  // ---- rank the climb end points
  std::vector<ClimbEnd> candidates;
  {
    std::set<std::vector<int>> seen;
    for (auto& e : ends) {
      if (!(e.score > 0)) continue;
      if (seen.insert(sorted(e.grasp)).second) candidates.push_back(e);
    }
  }
  result.local_optima = candidates.size();
  std::stable_sort(candidates.begin(), candidates.end(), [](const ClimbEnd& a, const ClimbEnd& b) {
    if (a.score != b.score) return a.score > b.score;
    return sorted(a.grasp) < sorted(b.grasp);
  });

  // ---- select, certify and verify exactly
  std::size_t dropped_not_fc = 0, dropped_close = 0;
  for (const ClimbEnd& c : candidates) {
    if (static_cast<int>(result.grasps.size()) >= s.best) break;
    bool close = false;
    for (const auto& kept : result.grasps) close |= too_close(sorted(c.grasp), kept.contacts);
    if (close) {
      ++dropped_close;
      continue;
    }
    SynthesizedGrasp sg;
    sg.restart = c.restart;
    std::vector<int> g = c.grasp;
    double fscore = c.score;
    if (!is_certified(s.arithmetic)) {
      // Float arithmetic: the float answers; the check compares float scores, as the climb does.
      bool improvable = false;
      if (s.verify_local_optimum)
        for_each_neighbour_move(g, [&](const std::vector<int>& cand) {
          improvable |= improves(eval_.score(cand), fscore);
          ++sg.neighbour_moves_checked;
        });
      sg.contacts = sorted(g);
      sg.float_quality = fscore;
      sg.floating = eval_.floating(g);
      sg.local_optimum_verified = s.verify_local_optimum && !improvable;
      sg.mu_effective = eval_.mu_effective(g);
      result.grasps.push_back(std::move(sg));
      continue;
    }
    ClosureResult<Exact> ex = eval_.exact(sorted(g));
    if (!ex.force_closure()) {
      ++dropped_not_fc;
      continue;
    }
    bool verified = false;
    for (int round = 0; round < kMaxVerificationRounds && s.verify_local_optimum; ++round) {
      // Exact Q^2 of every single neighbour move.
      std::optional<std::vector<int>> better;
      Exact better_q2 = ex.quality_squared;
      std::size_t checked = 0;
      for_each_neighbour_move(g, [&](const std::vector<int>& cand) {
        const ClosureResult<Exact> r = eval_.exact(sorted(cand));
        ++checked;
        if (r.force_closure() && r.quality_squared > better_q2) {
          better_q2 = r.quality_squared;
          better = cand;
        }
      });
      sg.neighbour_moves_checked = checked;
      if (!better) {
        verified = true;
        break;
      }
      if (round + 1 == kMaxVerificationRounds) break;
      // An exactly better neighbour: move there and resume the float climb if time allows.
      g = *better;
      ++sg.refinements;
      try {
        check_time();
        fscore = climb(g, c.restart, 1);
      } catch (const OutOfTime&) {
        result.budget_exhausted = true;
        fscore = eval_.score(g);
      }
      ex = eval_.exact(sorted(g));
      if (!ex.force_closure()) break;  // cannot happen: exact Q^2 only increased
    }
    if (!ex.force_closure()) {
      ++dropped_not_fc;
      continue;
    }
    sg.contacts = sorted(g);
    if (sg.refinements > 0) {
      bool now_close = false;
      bool duplicate = false;
      for (const auto& kept : result.grasps) {
        now_close |= too_close(sg.contacts, kept.contacts);
        duplicate |= kept.contacts == sg.contacts;
      }
      if (now_close || duplicate) {
        ++dropped_close;
        continue;
      }
    }
    sg.float_quality = fscore > 0 ? fscore : 0;
    sg.exact = ex;
    sg.local_optimum_verified = verified;
    sg.mu_effective = eval_.mu_effective(g);
    result.grasps.push_back(std::move(sg));
  }
  std::stable_sort(result.grasps.begin(), result.grasps.end(),
                   [certified = is_certified(s.arithmetic)](const SynthesizedGrasp& a, const SynthesizedGrasp& b) {
                     return certified ? a.exact.quality_squared > b.exact.quality_squared
                                      : a.float_quality > b.float_quality;
                   });

  // ---- counters and message
  result.evaluations = counters_.evaluations;
  result.moves = moves_;
  result.hull_failures = counters_.hull_failures;
  result.exact_evaluations = counters_.exact_evaluations;
  result.filter = counters_.filter;
  std::ostringstream msg;
  auto budget_text = [&]() {
    std::ostringstream t;
    t << result.restarts_done << " of " << s.restarts << " restart(s), " << counters_.evaluations
      << " float evaluations";
    if (result.budget_exhausted) t << ", time budget of " << s.time_budget_seconds << " s exhausted";
    return t.str();
  };
  if (result.grasps.empty()) {
    msg << "no force-closure grasp with " << s.fingers << " contacts found (" << budget_text()
        << "; grasps evaluated: " << counters_.interior << " force closure, " << counters_.outside
        << " origin outside, " << counters_.boundary << " origin on the boundary, "
        << counters_.degenerate << " with wrench rank < 6, " << counters_.hull_failures
        << " hull failures)";
    if (counters_.interior == 0 && counters_.outside == 0 && counters_.boundary == 0 &&
        counters_.degenerate > 0)
      msg << ": every grasp tried has primitive wrenches of affine rank < 6 (e.g. two hard "
             "fingers can never be force closure); use more contacts or a soft-finger model";
    else if (counters_.interior == 0)
      msg << ": more contacts, more friction, more restarts or a larger budget may help";
    if (dropped_not_fc > 0)
      msg << "; " << dropped_not_fc << " float force-closure grasp(s) were not force closure "
          << "in exact arithmetic";
  } else {
    if (static_cast<int>(result.grasps.size()) < s.best)
      msg << "found " << result.grasps.size() << " of " << s.best << " requested grasps ("
          << candidates.size() << " distinct float local optima, " << dropped_close
          << " too close to a better one, " << dropped_not_fc
          << " not force closure exactly; " << budget_text() << ")";
    else if (result.budget_exhausted)
      msg << "time budget of " << s.time_budget_seconds << " s exhausted after "
          << result.restarts_done << " restart(s)";
  }
  result.message = msg.str();
  result.seconds = std::chrono::duration<double>(Clock::now() - start_time_).count();
  return result;
}

}  // namespace

SynthesisResult synthesize(const GraspObject& object, const SynthesisSettings& settings,
                           const SynthesisProgress& progress, const RunControl& control) {
  if (settings.objective.objective != SynthesisObjective::quality)
    return internal::synthesize_for_regions(object, settings, progress, control);
  const SynthesisSettings& s = settings;
  if (s.model.linearisation() != Linearisation::inner)
    throw InputError("linearisation", to_string(s.model.linearisation()),
                     "synthesis certifies force closure, which only the inner linearisation proves");
  if (s.fingers < 2)
    throw InputError("fingers", std::to_string(s.fingers), "at least 2 contacts are needed");
  if (const std::string why = s.model.too_few_contacts(static_cast<std::size_t>(s.fingers)); !why.empty())
    throw InputError("fingers", std::to_string(s.fingers), why);
  if (s.restarts < 1) throw InputError("restarts", std::to_string(s.restarts), "must be >= 1");
  if (s.max_iterations < 0)
    throw InputError("iterations", std::to_string(s.max_iterations), "must be >= 0");
  if (s.move_radius < 0)
    throw InputError("move radius", std::to_string(s.move_radius), "must be >= 0 (0 = automatic)");
  if (!std::isfinite(s.time_budget_seconds) || s.time_budget_seconds < 0)
    throw InputError("time-budget", std::to_string(s.time_budget_seconds),
                     "must be a finite number of seconds >= 0 (0 = no limit)");
  if (s.best < 1) throw InputError("best", std::to_string(s.best), "must be >= 1");
  if (s.min_spacing < 0)
    throw InputError("min-spacing", std::to_string(s.min_spacing), "must be >= 0");
  Search search(object, settings, progress, control);
  const std::size_t usable = search.usable_list().size();
  if (static_cast<std::size_t>(s.fingers) > usable)
    throw InputError("fingers", std::to_string(s.fingers),
                     "more contacts than usable contact points (" + std::to_string(usable) +
                         " " + to_string(object.point_kind()) + " with a non-zero normal)");
  if (!s.initial.empty()) {
    if (s.initial.size() != static_cast<std::size_t>(s.fingers))
      throw InputError("initial", std::to_string(s.initial.size()) + " contacts",
                       "the initial grasp must have exactly " + std::to_string(s.fingers) +
                           " contacts");
    object.contacts<Exact>(s.initial);  // range, duplicates, zero exact normal
    for (int p : s.initial)
      if (!search.usable(p))
        throw InputError("initial", std::to_string(p), "point has a zero normal in double");
  }
  return search.run();
}

}  // namespace certgrasp
