#pragma once
/// The scene of one simulation frame: the skin coloured by von Mises stress, the skeleton's
/// links and joints, the ground forces as arrows, the support polygon and the COP.
#include "core/types.h"
#include "pipeline/step_recorder.h"
#include "report/render/scene.h"

namespace skinbot::pipeline {

/// Scene of `frame` with the outer skin faces `faces` (#F by 3 into frame.outer), stress
/// coloured on [0, stress_max_pa] (Pa, > 0), force arrows scaled so that a twentieth of
/// `weight_n` (N, > 0) draws 15 cm, a ground grid around the skin.
report::render::Scene simulationScene(const FrameSnapshot& frame, const MatX3i& faces,
                                      double stress_max_pa, double weight_n);

}  // namespace skinbot::pipeline
