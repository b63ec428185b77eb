#pragma once
// The ICR objectives of synthesize() (include/certgrasp/synthesis/grasp_search.hpp): the quality
// search's certified local optima ranked by the size of the certified regions they start.

#include "certgrasp/synthesis/grasp_search.hpp"

namespace certgrasp::internal {

/// synthesize() for settings.objective.objective != quality (validated here).
SynthesisResult synthesize_for_regions(const GraspObject& object, const SynthesisSettings& settings,
                                       const SynthesisProgress& progress, const RunControl& control);

}  // namespace certgrasp::internal
