// Until the render/report branch is merged (same session).
#include "core/error.h"
#include "pipeline/commands.h"
namespace skinbot::pipeline {
int runCommand(const RunArgs&) { throwInternal("run: not built yet"); }
}  // namespace skinbot::pipeline
