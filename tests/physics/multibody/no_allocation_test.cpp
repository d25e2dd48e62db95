// No multibody algorithm allocates heap memory once its Data is built (allocations counted by
// the interposed allocator of malloc_counter.h).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "physics/malloc_counter.h"
#include "physics/multibody/test_models.h"
#include "physics/multibody/bias_forces.h"
#include "physics/multibody/center_of_mass.h"
#include "physics/multibody/data.h"
#include "physics/multibody/energy.h"
#include "physics/multibody/external_forces.h"
#include "physics/multibody/forward_dynamics.h"
#include "physics/multibody/forward_kinematics.h"
#include "physics/multibody/integrate.h"
#include "physics/multibody/inverse_dynamics.h"
#include "physics/multibody/link_jacobian.h"
#include "physics/multibody/mass_matrix.h"
#include "physics/multibody/momentum.h"
#include "physics/multibody/semi_implicit_step.h"
#include "physics/multibody/test_models.h"

using namespace skinbot;
using namespace skinbot::physics::multibody;
using namespace skinbot::multibody_test;
using skinbot::test::CountAllocations;

TEST(MultibodyAlloc, AlgorithmsDoNotAllocateAfterDataConstruction) {
  std::mt19937 rng(400);
  for (bool floating : {true, false}) {
    Model m = makeQuadruped(rng, floating);
    for (int k = 1; k < m.numLinks(); ++k) m.links[k].damping_nms = 0.1;
    Data d(m);
    const VecX q = randomConfiguration(m, rng);
    const VecX v = randomVector(m.nv(), rng, 1.0);
    const VecX a = randomVector(m.nv(), rng, 1.0);
    const VecX tau = randomVector(m.nv(), rng, 1.0);
    std::vector<LinkWrench> w(m.numLinks());
    w[3].force_W = Vec3(1, 2, 3);
    VecX q_next(m.nq()), v_next(m.nv()), dv(m.nv()), tau_ext(m.nv());
    MatX J(6, m.nv());
    double sink = 0;
    CountAllocations c;
    forwardKinematics(m, d, q);
    forwardKinematics(m, d, q, v);
    linkJacobian(m, d, 7, Vec3(0.1, 0.2, 0.3), J);
    sink += linkJacobian(m, d, 7, Vec3(0.1, 0.2, 0.3))(0, 0);
    sink += centerOfMass(m, d, q).x();
    sink += comJacobian(m, d, q)(0, 0);
    sink += massMatrix(m, d, q)(0, 0);
    sink += biasForces(m, d, q, v)(0);
    sink += inverseDynamics(m, d, q, v, a, w)(0);
    sink += inverseDynamics(m, d, q, v, a)(0);
    sink += forwardDynamics(m, d, q, v, tau, w)(0);
    computeGeneralizedExternalForces(m, d, w, tau_ext);
    semiImplicitStep(m, d, q, v, tau, 1e-3, w, q_next, v_next);
    semiImplicitStep(m, d, q_next, v_next, tau, 1e-3, {}, q_next, v_next);
    integrate(m, q, v, q_next);
    difference(m, q, q_next, dv);
    sink += kineticEnergy(m, d, q, v) + potentialEnergy(m, d, q);
    sink += momentum(m, d, q, v).linear_W.x();
    const long n = c.count();
    EXPECT_EQ(n, 0) << "floating " << floating;
    EXPECT_TRUE(std::isfinite(sink));
  }
}
