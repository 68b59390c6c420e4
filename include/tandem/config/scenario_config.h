#pragma once
// Scenario YAML -> sim::Scenario (units converted once; unknown keys are errors
// with file:line). The key reference is in docs/simulator.md#scenario-yaml.
#include <string>

#include "tandem/core/result.h"
#include "tandem/sim/scenario.h"

namespace tandem::config {

Result<sim::Scenario> loadScenario(const std::string& path);

}  // namespace tandem::config
