// The paper's claims, each tested on a study's ensemble: our numbers, the test used and a
// verdict computed from the data (app/report_stats.h has the rules). Nothing here knows
// files: it reads ReportData, which tests fill with synthetic ensembles.
#pragma once

#include <string>
#include <vector>

#include "app/report_data.h"
#include "app/report_stats.h"

namespace furrow {

enum class ClaimId {
  kForcesGrowWithSpeed,
  kDragIndependentOfAngle,
  kLiftLinearInAngle,
  kRatioIsTanA,
  kReposeConstant,
  kWedgeMassIndependentOfSpeed,
  kInertialAboveNearPlate,
  kInertialBelowInMostOfBed,
  kInertialGrowsWithSpeed,
  kPhiDGrowsWithAngleAndSpeed,
  kConsistencyLiftFalls,
};

struct ClaimResult {
  ClaimId id;
  std::string claim;    // what the paper says
  std::string numbers;  // ours: each sub-test's effect with its standard error
  std::string test;     // the test used
  Verdict verdict = Verdict::kNotResolved;
};

std::vector<ClaimResult> EvaluateClaims(const ReportData& data, const TestMargins& margins = {});

// The measured drag / lift over F_l tan A pooled over the cases (Fig. 7): the weighted
// mean of each case's (drag / lift) / tan A.
Estimate PooledRatioOverTanA(const ReportData& data);

// "12.3 ± 0.4" with digits that follow the error (two significant digits of it).
std::string FormatEstimate(double value, double se);

}  // namespace furrow
