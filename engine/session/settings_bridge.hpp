// The run's one configuration (engine/config) mapped onto the parameter
// structs of the stages the Session calls.
#pragma once

#include "engine/analysis/analyse_scan.hpp"
#include "engine/config/config.hpp"
#include "engine/grid/planner_config.hpp"
#include "engine/registration/scan_registration.hpp"
#include "engine/session/session_params.hpp"
#include "kernels/planning/projection.hpp"

namespace vantage {

AnalysisConfig analysis_config(const Config& c);
planning::ProjectionParams projection_params(const Config& c);
NbvPlannerConfig planner_config(const Config& c);
RegistrationParams registration_params(const Config& c);
SessionParams session_params(const Config& c);

}  // namespace vantage
