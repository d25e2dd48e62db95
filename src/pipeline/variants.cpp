#include "pipeline/variants.h"

#include <cctype>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>

#include "core/error.h"
#include "core/log.h"
#include "core/timer.h"
#include "io/atomic_file.h"
#include "io/config.h"
#include "pipeline/compare.h"

namespace skinbot::pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// Merges `over` into `base`: tables key by key, everything else (values, arrays) replaced.
void mergeInto(json& base, const json& over) {
  for (auto it = over.begin(); it != over.end(); ++it) {
    if (it.value().is_object() && base.contains(it.key()) && base[it.key()].is_object())
      mergeInto(base[it.key()], it.value());
    else
      base[it.key()] = it.value();
  }
}

}  // namespace

bool scenarioHasVariants(const fs::path& file) {
  try {
    const io::ConfigDoc doc = io::loadToml(file);
    return doc.root->contains("variant");
  } catch (const Error&) {
    return false;
  }
}

std::vector<Variant> loadVariants(const fs::path& file) {
  const io::ConfigDoc doc = io::loadToml(file);
  const io::ConfigSection root(doc);
  const std::vector<io::ConfigSection> tables = root.tables("variant");
  json base = *doc.root;
  base.erase("variant");
  const json& raw = (*doc.root)["variant"];
  std::vector<Variant> out;
  std::set<std::string> names;
  for (size_t i = 0; i < tables.size(); ++i) {
    const io::ConfigSection& t = tables[i];
    Variant v;
    v.name = t.string("name");
    if (v.name.empty()) t.fail("name", "a non-empty name (it names the variant's directory)");
    for (char c : v.name)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'))
        t.fail("name", "use letters, digits, '_' and '-' only (it names the variant's directory)");
    if (!names.insert(v.name).second) t.fail("name", "'" + v.name + "' is used by two variants");
    v.expect = t.choice("expect", {"feasible", "infeasible"}, "feasible");
    if (v.expect == "feasible") v.expect.clear();

    json over = raw[i];
    over.erase("name");
    over.erase("expect");
    json merged = base;
    mergeInto(merged, over);
    io::ConfigDoc vdoc;
    vdoc.file = doc.file;
    vdoc.root = std::make_shared<const json>(merged);
    vdoc.lines = doc.lines;
    // The variant's own keys keep the line they were written on.
    const std::string prefix = "variant[" + std::to_string(i) + "].";
    for (const auto& [key, line] : doc.lines)
      if (key.rfind(prefix, 0) == 0) vdoc.lines[key.substr(prefix.size())] = line;
    try {
      v.scenario = loadScenarioDoc(vdoc);
    } catch (const Error& e) {
      throw Error(e.kind(), "variant '" + v.name + "': " + e.what());
    }
    v.simulate = merged.contains("simulation");
    out.push_back(std::move(v));
  }
  return out;
}

int runVariants(const fs::path& file, const std::string& out_dir, VariantStage stage) {
  // ---- validate everything before the run directory is touched ----
  const Scenario base = loadScenario(file);
  const std::vector<Variant> variants = loadVariants(file);
  const fs::path out = out_dir.empty() ? fs::path("runs") / base.name : fs::path(out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throwIo("cannot create run directory '" + out.string() + "': " + ec.message());
  io::writeFileAtomic(out / "scenario.toml", io::readFile(file));

  std::vector<ComparedRun> runs;
  json list = json::array();
  for (const Variant& v : variants) {
    const fs::path dir = out / v.name;
    // A fresh directory: files of an earlier run must not stand in for a variant that fails.
    fs::remove_all(dir, ec);
    fs::create_directories(dir, ec);
    ComparedRun r;
    r.name = v.name;
    r.dir = dir;
    r.expect = v.expect;
    const double t0 = nowSeconds();
    std::fprintf(stderr, "skinbot: variant '%s' -> %s\n", v.name.c_str(), dir.string().c_str());
    try {
      if (stage == VariantStage::kSimulate || v.simulate)
        simulateScenario(v.scenario, dir);
      else
        runScenario(v.scenario, dir);
    } catch (const Error& e) {
      r.error = e.what();
      log::setFileSink("");
      log::error("variant '" + v.name + "' failed: " + r.error);
      io::writeFileAtomic(dir / "error.txt", r.error + "\n");
    }
    r.seconds = nowSeconds() - t0;
    const bool met = v.expect == "infeasible" ? !r.error.empty() : r.error.empty();
    list.push_back({{"name", v.name},
                    {"dir", v.name},
                    {"expect", v.expect.empty() ? "feasible" : v.expect},
                    {"error", r.error.empty() ? json(nullptr) : json(r.error)},
                    {"expectation_met", met},
                    {"seconds", r.seconds}});
    runs.push_back(std::move(r));
  }
  io::writeFileAtomic(out / "variants.json",
                      json({{"scenario", base.name}, {"variants", list}}).dump(2) + "\n");
  writeComparison(runs, out, base.name, base.description);

  std::string unmet;
  for (const auto& j : list)
    if (!j["expectation_met"].get<bool>())
      unmet += (unmet.empty() ? "" : "; ") + j["name"].get<std::string>() +
               (j["error"].is_null() ? std::string(" was expected to be infeasible but ran")
                                     : " failed: " + j["error"].get<std::string>());
  std::printf("%s\n", fs::absolute(out).lexically_normal().string().c_str());
  if (!unmet.empty())
    throw Error(ErrorKind::kCheckFailed, "variants that did not meet their expectation: " + unmet +
                                             " (comparison written to '" + out.string() + "')");
  return 0;
}

}  // namespace skinbot::pipeline
