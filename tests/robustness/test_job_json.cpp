// JSON mutations of every job in configs/: each field dropped, set to null, to another type, to an
// empty array, to negative / zero / huge / non-finite numbers, unknown fields at every level; and
// job files truncated at many offsets. A bounded, seeded sample of the mutations of each config.
#include "robustness/robust_harness.hpp"

#include <nlohmann/json.hpp>

#include "support/configs.hpp"

using namespace robust;
using nlohmann::json;

namespace {

const fs::path kConfigs = deform_test::kConfigsDir;
using deform_test::read_json;

/// A config in a scratch folder: its inputs absolute (relocated_config: a missing input fails the
/// test, naming its maker, instead of being refused as a mutation would be), outputs into out/ there.
json scratch_job(const fs::path& config) {
  const json output = read_json(config)["output"];
  json j = deform_test::relocated_config(config);
  json o = json::object();
  if (output.contains("mesh")) o["mesh"] = "out/m.####" + fs::path(output["mesh"].get<std::string>()).extension().string();
  if (output.contains("image")) o["image"] = "out/i.####.exr";
  if (output.contains("report")) o["report"] = "out/report.json";
  if (j["kind"] == "planar") o["size"] = {64, 64};
  j["output"] = o;
  if (j["kind"] == "planar") j["density"] = 40;
  return j;
}

/// JSON pointers of the values of `j`: every object member; of an array its first and last element.
void pointers(const json& j, const std::string& at, std::vector<std::string>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string p = at + "/" + it.key();
      out.push_back(p);
      pointers(it.value(), p, out);
    }
  } else if (j.is_array() && !j.empty()) {
    out.push_back(at + "/0");
    pointers(j[0], at + "/0", out);
    if (j.size() > 1) {
      out.push_back(at + "/" + std::to_string(j.size() - 1));
      pointers(j.back(), at + "/" + std::to_string(j.size() - 1), out);
    }
  }
}

struct Mutation {
  std::string what;
  std::string text;  // the job file's bytes
};

const char* const kRaw = "@@RAW@@";

std::string with_raw(json j, const std::string& ptr, const std::string& raw) {
  j[json::json_pointer(ptr)] = kRaw;
  std::string s = j.dump(1);
  const std::string q = std::string("\"") + kRaw + "\"";
  s.replace(s.find(q), q.size(), raw);
  return s;
}

std::vector<Mutation> mutations(const json& base) {
  std::vector<Mutation> m;
  std::vector<std::string> ptrs;
  pointers(base, "", ptrs);
  const std::vector<std::pair<std::string, json>> values = {
      {"null", nullptr},         {"int 42", 42},        {"string", "x"},      {"empty string", ""},
      {"bool", true},            {"empty array", json::array()}, {"empty object", json::object()},
      {"-1", -1},                {"0", 0},              {"1.5", 1.5},         {"huge", 1e308},
      {"-huge", -1e308},         {"array of strings", {"a", "b"}}, {"point", {1, 2}},
      {"big int", 9223372036854775807LL}, {"string array of points", {{"1", "2"}, {"3", "4"}}}};
  const std::vector<std::string> raws = {"1e400", "-1e400", "-0", "99999999999999999999999", "NaN", "1e-400"};
  for (const auto& p : ptrs) {
    const json::json_pointer jp(p);
    json d = base;
    d[jp.parent_pointer()].is_object() ? (void)d[jp.parent_pointer()].erase(jp.back())
                                       : (void)d[jp.parent_pointer()].erase(std::stoul(jp.back()));
    m.push_back({"drop " + p, d.dump(1)});
    for (const auto& [name, v] : values) {
      json c = base;
      c[jp] = v;
      m.push_back({name + " at " + p, c.dump(1)});
    }
    for (const auto& r : raws) m.push_back({r + " at " + p, with_raw(base, p, r)});
    if (base[jp].is_object()) {
      json u = base;
      u[jp]["bogus_field"] = 1;
      m.push_back({"unknown field in " + p, u.dump(1)});
    }
    if (base[jp].is_array() && !base[jp].empty() && base[jp][0].is_array()) {
      json h = base;
      json big = json::array();
      for (int i = 0; i < 50000; ++i) big.push_back(base[jp][i % base[jp].size()]);
      h[jp] = big;
      m.push_back({"50000 points at " + p, h.dump()});
    }
  }
  json u = base;
  u["bogus_field"] = 1;
  m.push_back({"unknown field at the top", u.dump(1)});
  m.push_back({"an array job", "[" + base.dump() + "]"});
  m.push_back({"a number job", "42"});
  m.push_back({"kind unknown", [&] { json k = base; k["kind"] = "conformal"; return k.dump(); }()});
  return m;
}

bool heavy(const std::string& name) {
  return name.find("human") != std::string::npos || name.find("armadillo") != std::string::npos ||
         name.find("cylinder") != std::string::npos;
}

}  // namespace

TEST_CASE("mutations of every job in configs/ are refused with the field named, or run") {
  const std::vector<fs::path> configs = deform_test::config_jobs();
  REQUIRE(configs.size() >= 10);
  Rng rng(301);
  const ScratchDir base("robust-configs");
  std::vector<Case> cases;
  for (const auto& config : configs) {
    const std::string name = config.stem().string();
    std::vector<Mutation> all = mutations(scratch_job(config));
    // A fixed-seed sample: the parser refuses most in milliseconds; a mutation that stays valid runs
    // the whole validate, seconds on the heavy meshes.
    const std::size_t budget = heavy(name) ? 1 : 4;
    for (std::size_t i = 0; i < budget && !all.empty(); ++i) {
      const std::size_t k = rng.below(all.size());
      const fs::path dir = base / std::to_string(cases.size());
      write_bytes(dir / "job.json", all[k].text);
      // Light jobs alternate run and validate; the heavy meshes (seconds to load and condition) are
      // parsed by a dry run.
      const std::string command = heavy(name) ? "run --dry-run " : i % 2 == 0 ? "run --frames 1 " : "validate ";
      cases.push_back({name + ": " + all[k].what, command + (dir / "job.json").string(),
                       {"job.json", ".obj", ".off", ".tgf", ".dmat", ".png"}, dir / "out"});
      all.erase(all.begin() + static_cast<long>(k));
    }
  }
  run_cases(cases);
}

TEST_CASE("job files truncated at many offsets, flipped bytes, CRLF") {
  Rng rng(302);
  const ScratchDir base("robust-job-bytes");
  std::vector<Case> cases;
  auto add = [&](const std::string& what, const std::string& bytes, std::vector<int> codes) {
    const fs::path dir = base / std::to_string(cases.size());
    write_bytes(dir / "job.json", bytes);
    cases.push_back({what, "validate " + (dir / "job.json").string(), {"job.json"}, dir / "out", Command::kJob, codes});
  };
  int c = 0;
  for (const char* cfg : {"hand-poisson.json", "horse-p2p.json"}) {
    const std::string good = scratch_job(kConfigs / cfg).dump(1);
    for (std::size_t at : cut_offsets(good.size(), rng, 1)) {
      if (c++ % 3) continue;  // every third offset of each file, seeded ones included
      add(std::string(cfg) + " cut at " + std::to_string(at), good.substr(0, at), {2});
    }
    for (int i = 0; i < 2; ++i) add(std::string(cfg) + " flipped", flip_bytes(good, rng, 1 + i), {});
  }
  const std::string hand = scratch_job(kConfigs / "hand-poisson.json").dump(1);
  add("CRLF", to_crlf(hand), {0});
  add("a UTF-8 BOM", "\xEF\xBB\xBF" + hand, {0, 2});
  add("two objects", hand + hand, {2});
  add("NUL bytes", std::string(16, '\0'), {2});
  add("deep nesting", std::string(100000, '[') + std::string(100000, ']'), {2});
  run_cases(cases);
}
