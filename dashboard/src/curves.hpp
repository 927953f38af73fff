#pragma once
// A job's progress as an SVG line chart, drawn by the server so the page needs no plotting script.

#include <string>
#include <vector>

#include "cgpip/server/sync_record.hpp"

namespace cgpip::dashboard {

enum class CurveAxis { evaluations, seconds };

// The best fitness (lower is better) and the best's validation score of each accepted improvement, over
// evaluations or over seconds. `validation_is_mcc`: the score is an MCC (drawn on the fitness axis, 0..1);
// otherwise a mean absolute error, scaled to its largest value.
std::string curve_svg(const std::vector<SyncRecord>& history, CurveAxis axis, bool validation_is_mcc);

}  // namespace cgpip::dashboard
