#pragma once
/// The skin's action on the skeleton, for the space-time pass of the alternation (DESIGN.md
/// "Alternation": the coupling forces lambda of the last pass, stored in link frames).
///
/// The space-time plans the skeleton with the skin lumped into the links as static mass
/// (addSkinMass) and with its own contact wrenches at the soles. What the coupled simulation
/// adds on top is the load of the skin beyond its static weight: its elastic resistance to
/// bending, its inertia, and where the ground's push enters the skeleton. Per link k:
///   load_k = G_k - W_k - C_k
///   G_k  the glue forces on link k (minus the glue force on the skin, at the glue points),
///   W_k  the weight of the skin lumped into link k (m_k g at the lumped skin COM),
///   C_k  the ground forces on the contact vertices that follow link k (DesignedRobot::skinning),
///        moved to link k: the space-time supplies these through its own sole wrenches.
/// For a skin at rest, unstrained and off the ground, load = 0; for the whole robot standing
/// still, sum_k load_k = 0 (the skin's weight is in W, the ground's push in C).
/// Loads are expressed about the link origin in link axes, so that a later space-time round,
/// whose links move a little, carries them along with the links.
#include <vector>

#include "core/types.h"
#include "physics/coupling/coupled_data.h"
#include "physics/coupling/coupled_model.h"
#include "physics/multibody/external_forces.h"
#include "physics/multibody/model.h"

namespace skinbot::motion {

/// One link's load: force (N) and torque about the link origin (N·m), both in link axes.
struct LinkLoad {
  Vec3 force_L = Vec3::Zero();
  Vec3 torque_L = Vec3::Zero();
};

/// The skin lumped into each link (the difference between the model with the skin as static
/// mass and the bare skeleton): mass (kg) and its COM in the link frame (m).
struct LumpedSkin {
  double mass_kg = 0;
  Vec3 p_LCom = Vec3::Zero();
};

/// Per link, what addSkinMass added: with_skin and bare must have the same links.
/// Throws Error(kBadInput) when they do not match or a link lost mass.
std::vector<LumpedSkin> lumpedSkin(const physics::multibody::Model& with_skin,
                                   const physics::multibody::Model& bare);

/// The skin load of every link (numLinks entries) at the state of `data` after a step
/// (data.glue_force and data.contact_force are the last step's). `vertex_link` has one link per
/// skin vertex; `lumped` is empty (no weight subtracted) or one entry per link.
/// Throws Error(kBadInput) on size mismatches.
std::vector<LinkLoad> skinLinkLoads(const physics::coupling::CoupledModel& model,
                                    const physics::coupling::CoupledData& data,
                                    const VecXi& vertex_link,
                                    const std::vector<LumpedSkin>& lumped);

/// Loads in link axes turned into the space-time's external wrenches (world axes, applied at
/// the link origin) at configuration q of `model` (e.g. the previous plan's frame).
std::vector<physics::multibody::LinkWrench> loadsAsWrenches(
    const physics::multibody::Model& model, const VecX& q, const std::vector<LinkLoad>& loads);

/// Moving average over +-half_window frames of a per-frame load sequence (the contact's
/// stick/slide switches make single steps noisy); half_window = 0 returns the input.
std::vector<std::vector<LinkLoad>> smoothLoads(const std::vector<std::vector<LinkLoad>>& loads,
                                               int half_window);

}  // namespace skinbot::motion
