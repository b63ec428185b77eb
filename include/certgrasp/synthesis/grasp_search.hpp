#pragma once
/// @file
/// Grasp synthesis on a mesh: locally optimal force-closure grasps found by hill climbing over
/// mesh neighbours with random restarts, in the spirit of Roa & Suarez, "Finding locally optimum
/// force-closure grasps" (2009), the first step of Algorithm 1 ("find a starting grasp").
///
/// The search evaluates candidates with the fast float quality (qhull); only the returned grasps
/// are certified in exact arithmetic (docs/design.md section 3): their exact status and Q^2, and an
/// exact check that no single neighbour move improves Q^2. In float arithmetic nothing is
/// certified: the returned grasps carry their float answers and the check is done in float.
///
/// Search, precisely:
/// - Points. A point is usable when its exact normal and its double normal are both non-zero
///   (degenerate faces are never chosen). Moves follow the object's neighbour lists (faces that
///   share an edge, docs/design.md section 1).
/// - Score. A candidate's float score is the minimum over the float hull's facets of the offset
///   b_k (qhull's facet normals are unit): it equals the float Ferrari-Canny Q when the origin is
///   inside CH(W), and it is <= 0 otherwise (minus the largest facet violation), so that climbing
///   also leads a start that is not force closure towards force closure. A degenerate W
///   (affine rank < 6) or a qhull failure (HullError, counted in hull_failures) scores -infinity:
///   such a candidate has quality 0 and is never accepted as an improvement.
/// - Climbing. Steepest ascent, coarse to fine: each iteration evaluates moves of one contact
///   (skipping points already in the grasp) and accepts the best one, if it improves the score
///   by more than a relative 1e-10 (so float noise between exactly equal qualities, frequent on
///   symmetric objects, never makes the climb wander). Moves go to ring r: for r = 1 every
///   neighbour; for r > 1 up to 8 usable points at exactly r hops, evenly spaced in index order.
///   A climb starts at r = move_radius (automatic: about sqrt(usable points) / 16, so a fine mesh
///   is crossed in few moves) and halves r whenever no move improves; at r = 1 it is the single
///   neighbour climb. Ties are broken by the first move found (contacts in grasp order, targets
///   ascending). A climb stops at a float local optimum for single neighbour moves (no
///   improving move at r = 1), after max_iterations accepted moves, or when the time budget is
///   exhausted.
/// - Starts. Restart 0 starts from `initial` when it is given. Other starts are random and spread
///   over the surface by best-candidate sampling: the first contact is a uniform random usable
///   point; each further contact is, among 8 uniform random usable points not yet chosen, the one
///   farthest (Euclidean, in double) from the contacts chosen so far.
/// - Randomness. std::mt19937_64 seeded with `seed`, and our own unbiased bounded integers by
///   rejection (not std::uniform_int_distribution, whose algorithm is implementation defined):
///   the sequence of starts is the same on every platform. The result is deterministic for a seed
///   as long as the time budget is 0 or is not reached (qhull itself is deterministic).
/// - Selection. The end points of all climbs with float score > 0 are ranked by float score
///   (descending; ties by contact indices, ascending). Grasps are taken in that order and kept
///   when they are far enough from the grasps already kept (min_spacing below) and certified
///   force closure exactly; a candidate the exact hull finds not force closure is dropped (the
///   message says how many).
/// - Spacing. min_spacing is a graph distance: two kept grasps A, B must have Hausdorff distance
///   >= max(1, min_spacing) in BFS hops over the neighbour graph, where
///   d(A, B) = max(max_{a in A} min_{b in B} hops(a, b), max_{b in B} min_{a in A} hops(a, b)).
///   With min_spacing <= 1 kept grasps are merely distinct sets of points.
/// - Exact verification (verify_local_optimum). For a kept grasp, the exact Q^2 of every single
///   neighbour move is computed (one exact hull each: about 1 + 3 n hulls on a triangle mesh).
///   local_optimum_verified is true when none exceeds the grasp's exact Q^2. When one does (the
///   float climb missed an improvement smaller than its tolerance or its rounding), the grasp
///   moves to the best such neighbour, float climbing resumes from there (if the time budget
///   allows), and the result is verified again, at most 4 times; if it still fails,
///   local_optimum_verified is false and the grasp is kept as found.
/// - Budget. restarts x max_iterations bounds the climbs, and time_budget_seconds (if > 0) bounds
///   the search wall time; both are checked before every float evaluation. The exact
///   certification of the kept grasps runs after the search and is not cut by the time budget:
///   about best x (1 + moves) exact hulls, at most 5 times that when refinements are needed,
///   plus one per candidate found not force closure (moves: about 3 n on a triangle mesh).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "certgrasp/quality/closure.hpp"
#include "certgrasp/contact/contact_model.hpp"
#include "certgrasp/contact/uncertainty.hpp"
#include "certgrasp/enum_names.hpp"
#include "certgrasp/icr/search_zones.hpp"
#include "certgrasp/grasp_object.hpp"
#include "certgrasp/run_control.hpp"

namespace certgrasp {

/// What the returned grasps are chosen for: the largest certified Q (the search above), or the
/// largest certified independent contact regions they start (icr-total: the number of region
/// points; icr-min: the smallest region), for a given Q_r.
enum class SynthesisObjective { quality, icr_total, icr_min };
/// Names "quality", "icr-total" and "icr-min" (to_string(SynthesisObjective)).
template <>
struct EnumNames<SynthesisObjective> {
  static constexpr std::string_view field = "objective";
  static constexpr std::array<EnumName<SynthesisObjective>, 3> names{{{SynthesisObjective::quality, "quality"},
                                                                     {SynthesisObjective::icr_total, "icr-total"},
                                                                     {SynthesisObjective::icr_min, "icr-min"}}};
};
/// Parses "quality", "icr-total" or "icr-min"; throws InputError otherwise.
inline SynthesisObjective parse_synthesis_objective(std::string_view text) {
  return parse_enum<SynthesisObjective>(text);
}

/// The ICR objectives (docs/design.md section 6, "Starting grasps for large regions"): the search
/// above runs with best = max(best, candidates), and its certified grasps are ranked by the size of
/// the certified regions independent_contact_regions grows from each (minimal ones under
/// uncertainty), with Q_r = alpha Q_s of the candidate or the absolute qr (exactly one).
struct RegionObjective {
  SynthesisObjective objective = SynthesisObjective::quality;
  std::optional<Exact> alpha, qr;
  InclusionRule rule = InclusionRule::primitive;
  Uncertainty uncertainty;
  int candidates = 8;  ///< K >= 1: certified local optima of the quality search that are ranked
};

/// Settings of synthesize(); the contact model is that of the quality (docs/design.md section 2).
struct SynthesisSettings {
  ContactModel model;
  int fingers;                        ///< n >= 2 contacts (>= 7 frictionless), at most the usable points
  std::uint64_t seed = 1;
  int restarts = 8;                   ///< climbs, >= 1 (restart 0 from `initial` when given)
  int max_iterations = 200;           ///< accepted moves per climb, >= 0
  int move_radius = 0;                ///< first move radius in neighbour rings; 0 = automatic, 1 = neighbours only
  double time_budget_seconds = 0;     ///< wall-time bound of the search; 0 = none
  int best = 1;                       ///< how many distinct grasps to return, >= 1
  int min_spacing = 0;                ///< Hausdorff hop distance between kept grasps (see above)
  std::vector<int> initial = {};      ///< optional start: `fingers` distinct point indices
  bool verify_local_optimum = true;   ///< exact check of all single neighbour moves
  /// Arithmetic of the returned grasps: Arithmetic::filtered (default) or ::exact certify them
  /// (the same answers); ::floating returns their float answers, uncertified, with the
  /// local-optimum check done on float scores and no exact hull at all.
  Arithmetic arithmetic = Arithmetic::filtered;
  /// quality (default) or an ICR objective, which needs a certified arithmetic.
  RegionObjective objective = {};
};

/// One returned grasp with its exact certificate (Ferrari-Canny Q^2, docs/design.md section 3).
struct SynthesizedGrasp {
  std::vector<int> contacts;          ///< point indices, ascending
  double float_quality = 0;           ///< float Q of the grasp (qhull)
  /// Exact status and Q^2 (always interior for a kept grasp); certified arithmetic only.
  ClosureResult<Exact> exact;
  /// Float status and Q from qhull (interior for a kept grasp); float arithmetic only.
  ClosureResult<Float> floating;
  /// No single neighbour move has a larger Q^2: exact Q^2 in certified arithmetic, the float
  /// score by more than the climb's relative tolerance in float arithmetic.
  bool local_optimum_verified = false;
  Exact mu_effective;                 ///< mu times the certified generator's worst scale
  int restart = -1;                   ///< the climb that found it (0-based)
  std::size_t neighbour_moves_checked = 0;  ///< exact hulls of the verification (last round)
  int refinements = 0;                ///< exact-improving moves taken after float convergence
  /// ICR objectives: the sizes of the certified regions of this start (grasp order), their sum
  /// and minimum, and why they are empty when they are.
  std::vector<std::size_t> region_sizes;
  std::size_t region_total = 0, region_min = 0;
  std::string region_note;
};

/// All returned grasps and the counters of the search.
struct SynthesisResult {
  std::vector<SynthesizedGrasp> grasps;  ///< best first (by exact Q^2, float Q in float); empty if none
  std::size_t evaluations = 0;        ///< float hulls computed (distinct grasps; cached)
  std::size_t moves = 0;              ///< accepted moves of all climbs (refinements included)
  std::size_t hull_failures = 0;      ///< float hulls that threw HullError (scored -infinity)
  std::size_t exact_evaluations = 0;  ///< exact hulls computed (certification, verification)
  FilterStats filter;                 ///< filtered certification: the filter's counts
  int restarts_done = 0;              ///< climbs run (one cut by the time budget included)
  std::size_t local_optima = 0;       ///< distinct float-force-closure climb end points
  bool budget_exhausted = false;      ///< the time budget stopped the search
  double seconds = 0;                 ///< wall time, search and certification
  std::size_t candidates_ranked = 0;  ///< ICR objectives: certified grasps whose regions were grown
  double seconds_regions = 0;         ///< ICR objectives: wall time of growing their regions
  /// Why nothing (or fewer than `best` grasps) was found, and other remarks; empty otherwise.
  std::string message;
};

/// Progress of the search: called at the start of each climb (iteration 0) and after each
/// accepted move, with the restart (0-based), the iteration within it and the best float Q of
/// a force-closure grasp seen so far (0 if none). A refinement climb after a failed exact
/// verification reports the restart that found the grasp. An exception thrown by the callback
/// (e.g. a user interrupt) propagates out of synthesize.
using SynthesisProgress = std::function<void(int restart, int iteration, double best)>;

/// Finds up to settings.best locally optimal force-closure grasps (see the file comment), best
/// first by the objective (ICR objectives: region size, ties by exact Q^2, then contacts).
/// ICR objectives also throw InputError in float arithmetic, for candidates < 1, and for a Q_r
/// setting that independent_contact_regions refuses (not exactly one of alpha, qr; alpha outside
/// (0, 1]; qr <= 0; bad uncertainty).
/// Throws InputError for invalid settings: fingers < 2 (< 7 frictionless) or more than the usable points,
/// restarts < 1, max_iterations < 0, move_radius < 0, time budget negative or not finite, best < 1,
/// min_spacing < 0, an `initial` of the wrong size or with an invalid, duplicate or degenerate
/// point. Throws Cancelled when the token of `control` asks (polled before every float and exact
/// evaluation; run_control.hpp); its progress stage "climbs" counts the restarts. Never prints.
SynthesisResult synthesize(const GraspObject& object, const SynthesisSettings& settings,
                           const SynthesisProgress& progress = {}, const RunControl& control = {});

}  // namespace certgrasp
