#include "physics/fem/static_equilibrium.h"

#include <string>

#include "core/error.h"
#include "physics/fem/incremental_potential.h"

namespace skinbot::physics::fem {

StepStats solveStatic(const FemModel& model, FemData& data, const Eigen::Ref<const VecX>& f_ext,
                      const NewtonOptions& options) {
  if (f_ext.size() != 0 && f_ext.size() != model.numDofs()) {
    throwBadInput("fem::solveStatic: f_ext has " + std::to_string(f_ext.size()) +
                  " entries, expected 3 #V = " + std::to_string(model.numDofs()) + " or none");
  }
  if (!data.x.allFinite()) throwNumerical("fem::solveStatic: the start positions are not finite");
  IncrementalPotentialTerms& t = data.terms;
  t.inertia_weight = 0.0;
  t.mass_damping_weight = 0.0;
  t.stiffness_damping_weight = 0.0;
  t.x_ref = data.x;
  t.force = model.gravity_force_W;
  if (f_ext.size() != 0) t.force += f_ext;
  VecX& x = data.x_iterate;
  x = data.x;
  StepStats st = minimizeIncrementalPotential(model, data, x, options, "FEM static solve");
  if (!x.allFinite()) {
    throwNumerical("FEM static solve: non-finite positions; the previous state is kept");
  }
  data.x.swap(x);
  data.v.setZero();
  data.last_stats = st;
  return st;
}

}  // namespace skinbot::physics::fem
