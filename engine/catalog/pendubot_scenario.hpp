#pragma once
// The `pendubot` scenario: Ackermann state feedback for one linearization and
// one target design per point, and the closed-loop step response on theta1.
// Parameters: linearization (top|mid), design (dominant|cdm|cra|proposed; the sweep's
// methods axis), k (the proposed design's Theorem 2 scaling), r (step amplitude).

#include <memory>

#include "engine/scenario/scenario.hpp"

namespace ctrlsweep {

std::unique_ptr<Scenario> make_pendubot_scenario();

}  // namespace ctrlsweep
