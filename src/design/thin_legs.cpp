#include "design/thin_legs.h"

#include <algorithm>
#include <cstdio>
#include <string>

#include "core/error.h"

namespace skinbot::design {

void refuseThinLegs(const RobotSpec& r, const EmbeddedSkeleton& emb, const TriMesh& body) {
  const double length = body.V.col(0).maxCoeff() - body.V.col(0).minCoeff();
  std::string list;
  double factor = 1;
  for (const auto& m : emb.servo_misfits) {
    char b[200];
    std::snprintf(b, sizeof b, "%s%s %s: %.1f mm of body depth, the servo needs %.1f mm",
                  list.empty() ? "" : "; ", m.leg.c_str(), m.joint.c_str(),
                  1e3 * std::max(0.0, m.room_m), 1e3 * m.need_m);
    list += b;
    factor = std::max(factor, m.room_m > 0 ? m.need_m / m.room_m : 10.0);
  }
  char b[320];
  std::snprintf(b, sizeof b,
                "robot '%s': the legs are too thin for the %s servo (%.1f x %.1f x %.1f mm) at a "
                "body length of %.3g m; no point of these leg joints leaves room for it (skin "
                "and clearance taken off): ",
                r.name.c_str(), r.motor.model.c_str(), 1e3 * r.motor.size_m.x(),
                1e3 * r.motor.size_m.y(), 1e3 * r.motor.size_m.z(), length);
  std::string msg = b + list;
  // The room scales with the body but skin and clearance do not: need / room is a lower bound.
  if (factor <= 4)
    std::snprintf(b, sizeof b,
                  ". A body at least %.1f times as large ([body] length_m or scale), thicker "
                  "legs, or [skeleton.embed_options] refuse_thin_legs = false (embed anyway) "
                  "would do",
                  factor);
  else
    std::snprintf(b, sizeof b,
                  ". The legs need to be several times thicker (or the body more than 4 times "
                  "as large); [skeleton.embed_options] refuse_thin_legs = false embeds anyway");
  throwBadInput(msg + b);
}

}  // namespace skinbot::design
