#include "physics/fem/fem_data.h"

namespace skinbot::physics::fem {

FemData::FemData(const FemModel& model) {
  const int N = model.numDofs();
  x = model.elastic.restPositions();
  v = VecX::Zero(N);
  terms.x_hat = VecX::Zero(N);
  terms.x_ref = VecX::Zero(N);
  terms.force = VecX::Zero(N);
  terms.stiffness_ref.assign(model.elastic.hessianPattern().nonZeros(), 0.0);
  elastic_ws = model.elastic.makeWorkspace();
  system_matrix = model.elastic.hessianPattern().pattern();
  gradient = VecX::Zero(N);
  gradient_trial = VecX::Zero(N);
  dx = VecX::Zero(N);
  x_iterate = VecX::Zero(N);
  x_trial = VecX::Zero(N);
  scratch = VecX::Zero(N);
  scratch2 = VecX::Zero(N);
  rhs = VecX::Zero(N);
}

}  // namespace skinbot::physics::fem
