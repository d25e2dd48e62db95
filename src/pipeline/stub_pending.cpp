// Temporary until the run pipeline lands (this session).
#include "core/error.h"
#include "pipeline/commands.h"
namespace skinbot::pipeline {
int urdfCommand(const UrdfArgs&) { throwInternal("urdf: not built yet"); }
}  // namespace skinbot::pipeline
namespace skinbot::pipeline {
int runCommand(const RunArgs&) { throwInternal("run: not built yet"); }
}  // namespace skinbot::pipeline
