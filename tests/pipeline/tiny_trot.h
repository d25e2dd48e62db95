#pragma once
// The end-to-end motion tests' scenario: a 21-frame beetle trot (0.2 s cycle at 10 ms), checked
// on a 1,200-vertex skin with one alternation round, rendered small (plan_command_test,
// run_motion_test).
#include <string>

namespace skinbot::test {

/// The tiny trot as scenario TOML; `extra_tables` (whole tables, e.g. "[design]\n...") is
/// appended, `extra_output` goes into [output].
inline std::string tinyTrotScenario(const std::string& name = "tiny_trot",
                                    const std::string& extra_tables = "",
                                    const std::string& extra_output = "") {
  return "[scenario]\nname = \"" + name +
         "\"\nrobot = \"beetle\"\n[motion]\ngait = \"trot\"\nspeed_m_s = 0.05\ncycle_s = 0.2\n"
         "cycles = 1\nstep_height_m = 0.02\ntimestep_s = 0.01\n[simulation]\nskin_vertices = "
         "1200\n[planner]\nrounds_max = 1\n[output]\nwidth_px = 160\nheight_px = 120\nfps = 10\n" +
         extra_output + extra_tables;
}

}  // namespace skinbot::test
