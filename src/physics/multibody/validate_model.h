#pragma once
/// Checks that a multibody::Model describes a physically valid kinematic tree.
#include "physics/multibody/model.h"

namespace skinbot::physics::multibody {

/// Throws Error(kBadInput) naming the link (index and name) and the field at fault unless:
///  - there is at least one link; link 0 is the only root (parent -1); every other link's
///    parent index is in [0, own index) (topological order);
///  - every value is finite; axis_J has unit length (|norm - 1| <= 1e-9);
///  - R_PJ is a rotation (R^T R = I and det R = +1 within 1e-9);
///  - mass_kg > 0; I_Com_L is symmetric (within 1e-9 relative), positive definite and its
///    principal moments satisfy the triangle inequality A + B >= C (within 1e-9 relative),
///    as every rigid body's do and as URDF/MJCF loaders require;
///  - lower_rad <= upper_rad, damping_nms >= 0, torque_limit_nm >= 0, velocity_limit_rps > 0;
///  - gravity_W is finite.
void validateModel(const Model& model);

}  // namespace skinbot::physics::multibody
