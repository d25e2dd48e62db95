// Kill safety (issue 16): `skinbot simulate` killed with SIGKILL while it simulates and after
// its video, into the same run directory, leaves the previous complete output or partial work
// under a temporary name (".tmp-<pid>", ".enc-<pid>"), never a truncated summary.json, PDF,
// MP4 or CSV under its final name; the run after a killed one succeeds. Every output goes
// through io/atomic_file (temporary sibling + rename), summary.json last.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "pipeline/cli_short_names.h"
#include "pipeline/cli_util.h"

namespace fs = std::filesystem;

namespace kill_safety_test {

/// Starts `skinbot simulate scenario --out out`, output to `log`.
pid_t startSimulate(const fs::path& scenario, const fs::path& out, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execl(SKINBOT_BINARY, SKINBOT_BINARY, "simulate", scenario.c_str(), "--out", out.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

/// Polls every 2 ms until `ready()` and then SIGKILLs `pid`; returns false when the process
/// ended on its own first (exit code in `code`).
bool killWhen(pid_t pid, const std::function<bool()>& ready, int& code) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      return false;
    }
    if (ready()) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  ADD_FAILURE() << "the kill point was not reached in 5 minutes";
  return true;
}

bool isTemporary(const fs::path& p) {
  const std::string n = p.filename().string();
  return n.find(".tmp-") != std::string::npos || n.find(".enc-") != std::string::npos;
}

bool anyFile(const fs::path& dir, const std::function<bool(const fs::path&)>& pred) {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
       it.increment(ec))
    if (it->is_regular_file(ec) && pred(it->path())) return true;
  return false;
}

/// Every file under its final name is complete: JSON parses, a PDF ends with %%EOF, an MP4 has
/// its index (moov), a CSV ends with a newline. Returns how many temporary files there are.
int expectNoTruncatedFinalFile(const fs::path& dir, const std::string& when) {
  int temporaries = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const fs::path& p = e.path();
    if (isTemporary(p)) {
      ++temporaries;
      continue;
    }
    const std::string ext = p.extension().string();
    const std::string text = skinbot::test::readText(p);
    if (ext == ".json") {
      EXPECT_TRUE(nlohmann::json::accept(text)) << when << ": " << p << " does not parse";
    } else if (ext == ".pdf") {
      EXPECT_NE(text.find("%%EOF", text.size() > 32 ? text.size() - 32 : 0), std::string::npos)
          << when << ": " << p << " has no %%EOF at its end";
    } else if (ext == ".mp4") {
      EXPECT_NE(text.find("moov"), std::string::npos) << when << ": " << p << " has no moov";
    } else if (ext == ".csv") {
      EXPECT_TRUE(!text.empty() && text.back() == '\n') << when << ": " << p << " is cut";
    }
  }
  return temporaries;
}

}  // namespace kill_safety_test

TEST(Cli, SimulateKilledAtAnyStageLeavesNoTruncatedOutput) {
  using namespace kill_safety_test;
  const fs::path d = freshDir("kill_safety");
  write(d / "s.toml",
        "[scenario]\nname = \"stand\"\nrobot = \"beetle\"\n[motion]\ngait = \"stand\"\ntimestep_s "
        "= 0.005\n[simulation]\nduration_s = 0.05\ndrive = \"servo\"\nskin_vertices = 1200\n"
        "[output]\nwidth_px = 320\nheight_px = 180\nfps = 50\n");
  const fs::path out = d / "out";
  int code = 0;

  // 1. Killed while simulating (after the first step is logged), into an empty directory.
  pid_t pid = startSimulate(d / "s.toml", out, d / "log1.txt");
  const bool killed1 = killWhen(
      pid,
      [&] { return skinbot::test::readText(out / "log.txt").find("t = ") != std::string::npos; },
      code);
  EXPECT_TRUE(killed1) << "the run ended (code " << code << ") before its first step was logged";
  EXPECT_FALSE(fs::exists(out / "summary.json")) << "a killed run must not leave a summary";
  expectNoTruncatedFinalFile(out, "killed while simulating");

  // 2. The next run into the same directory succeeds and is complete.
  pid = startSimulate(d / "s.toml", out, d / "log2.txt");
  ASSERT_FALSE(killWhen(
      pid, [] { return false; }, code));
  ASSERT_EQ(code, 0) << skinbot::test::readText(d / "log2.txt");
  EXPECT_EQ(expectNoTruncatedFinalFile(out, "after a complete run"), 0)
      << "a complete run leaves no temporary file";
  const std::string summary = skinbot::test::readText(out / "summary.json");
  ASSERT_TRUE(nlohmann::json::accept(summary));
  const auto mp4_time = fs::last_write_time(out / "video/simulation.mp4");

  // 3. Killed after its video was replaced (writing the report or the summary): the previous
  //    summary.json stays whole, the PDF and MP4 under their names are complete.
  pid = startSimulate(d / "s.toml", out, d / "log3.txt");
  const bool killed3 = killWhen(
      pid,
      [&] {
        std::error_code ec;
        return fs::last_write_time(out / "video/simulation.mp4", ec) > mp4_time ||
               anyFile(out,
                       [](const fs::path& p) { return p.extension() == ".pdf" && isTemporary(p); });
      },
      code);
  EXPECT_TRUE(killed3) << "the run ended (code " << code << ") before its video was written";
  const std::string after = skinbot::test::readText(out / "summary.json");
  if (after != summary)  // the kill came after the new summary's rename: it must be whole
    EXPECT_TRUE(nlohmann::json::accept(after) &&
                nlohmann::json::parse(after).contains("schema_version"))
        << "summary.json is neither the previous one nor a complete new one";
  expectNoTruncatedFinalFile(out, "killed after the video");
}
