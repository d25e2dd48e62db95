// After its first step, the coupled step allocates no heap memory: every per-step buffer lives
// in CoupledData (coupled_data.h), sized once. Counted with the interposed allocator of
// malloc_counter.h on the two-link leg of coupling_leg_fixture.h dropped onto the ground (the
// contact rounds stick, slide and break during the counted steps).
//
// Exclusion: CHOLMOD itself allocates inside cholmod_factorize (a permuted copy of the matrix
// per numeric factorization, freed before it returns) and inside cholmod_solve2 when the number
// of right-hand sides changes between calls (its reused workspaces are resized: the Newton
// solve alternates nv columns and one). Those allocations are counted separately and excluded;
// everything else (skinbot, Eigen, libstdc++) must be zero. The counts are printed and recorded
// as test properties.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include "physics/coupling/coupled_step.h"
#include "physics/coupling/leg_fixture.h"
#include "physics/malloc_counter.h"

using namespace skinbot;
using namespace skinbot::physics;
namespace cp = skinbot::physics::coupling;
using skinbot::test::CountAllocations;
using skinbot::test::Fixture;
using skinbot::test::legFixture;

namespace {

/// The leg dropped from 15 mm above the ground with `drive` on the knee.
struct Drop {
  Fixture f;
  cp::Actuation act;
};

Drop dropWith(cp::JointDrive drive) {
  Drop d{legFixture(true, true, true, 2e5, 0.045), {}};
  d.f.model.contact.friction_mu = 0.3;  // low enough for some vertices to slide
  d.f.model.skin.rayleigh_alpha_per_s = 2.0;
  // The servo saturates; the imposed joint does not (an imposed joint that saturates on landing
  // inverts skin tets of this coarse sleeve, with or without this refactor).
  d.f.model.skeleton.links[1].torque_limit_nm = drive == cp::JointDrive::kImposed ? 50.0 : 0.05;
  d.act.drive = {drive};
  d.act.target_rad = VecX::Constant(1, drive == cp::JointDrive::kImposed ? 0.0 : 0.4);
  d.act.torque_nm = VecX::Constant(1, 0.3);
  d.act.skin_force_n = VecX::Zero(d.f.model.skin.numDofs());
  d.act.skin_force_n[2] = -0.01;
  return d;
}

const char* driveName(cp::JointDrive d) {
  return d == cp::JointDrive::kTorque  ? "torque"
         : d == cp::JointDrive::kServo ? "servo"
                                       : "imposed";
}

}  // namespace

TEST(CoupledStepAlloc, StepsAfterTheFirstAllocateNothingOutsideCholmod) {
  for (const cp::JointDrive drive :
       {cp::JointDrive::kServo, cp::JointDrive::kImposed, cp::JointDrive::kTorque}) {
    Drop drop = dropWith(drive);
    cp::CoupledData d(drop.f.model, drop.f.q0);
    d.v[0] = 0.4;  // moving sideways when it lands: some contacts slide
    fem::NewtonOptions newton;
    newton.max_iterations = 8;
    // First step: the symbolic analysis and CHOLMOD's workspaces.
    cp::coupledStep(drop.f.model, d, drop.act, newton);
    int iterations = 0, rounds = 0, stick = 0, slide = 0, saturated = 0;
    long total = 0, cholmod = 0, calls = 0;
    {
      CountAllocations c;
      for (int s = 0; s < 40; ++s) {
        if (drive == cp::JointDrive::kImposed)  // a smooth imposed motion (a jump inverts tets)
          drop.act.target_rad[0] = 0.3 * std::sin(20.0 * (s + 1) * drop.f.model.timestep_s);
        const cp::CoupledStepReport rep = cp::coupledStep(drop.f.model, d, drop.act, newton);
        iterations += rep.newton_iterations;
        rounds += rep.contact_rounds;
        stick += rep.stick_contacts;
        slide += rep.slide_contacts;
        saturated += rep.saturated_joints;
      }
      total = c.count();
      cholmod = c.insideCholmod();
      calls = c.cholmodCalls();
    }
    const std::string name = driveName(drive);
    std::cout << "[ alloc    ] " << name << ": 40 steps, " << iterations << " Newton iterations, "
              << rounds << " contact rounds, " << calls
              << " CHOLMOD calls; allocations: " << total - cholmod << " outside CHOLMOD, "
              << cholmod << " inside\n";
    ::testing::Test::RecordProperty(name + "_allocations_outside_cholmod",
                                    std::to_string(total - cholmod));
    ::testing::Test::RecordProperty(name + "_allocations_inside_cholmod", std::to_string(cholmod));
    EXPECT_EQ(total - cholmod, 0) << name;
    // The counted steps did the work that could allocate: Newton solves through CHOLMOD, more
    // than one contact round, sticking and sliding contacts, saturated joints.
    EXPECT_GT(calls, 40) << name << ": the CHOLMOD calls were not seen (exclusion unchecked)";
    EXPECT_GT(iterations, 40) << name;
    EXPECT_GT(rounds, 40) << name;
    EXPECT_GT(stick, 0) << name;
    EXPECT_GT(slide, 0) << name;
    if (drive == cp::JointDrive::kServo) EXPECT_GT(saturated, 0) << name;
    EXPECT_TRUE(d.q.allFinite() && d.fem.x.allFinite()) << name;
  }
}

TEST(CoupledStepAlloc, CounterSeesAnAllocationInTheStepsInputs) {
  // Control: the same loop with an actuation rebuilt per step (a heap-allocated VecX) is seen,
  // so the zero above is not a counter that stopped counting.
  Drop drop = dropWith(cp::JointDrive::kServo);
  cp::CoupledData d(drop.f.model, drop.f.q0);
  cp::coupledStep(drop.f.model, d, drop.act);
  CountAllocations c;
  for (int s = 0; s < 3; ++s) {
    cp::Actuation act = drop.act;  // copies three vectors
    cp::coupledStep(drop.f.model, d, act);
  }
  EXPECT_GE(c.outsideCholmod(), 9);
}
