// Corrupted input files of a skeletal job: meshes (OBJ, OFF, ASCII and binary PLY), TGF skeleton,
// handle and pose DMATs, truncated, flipped and seeded with bad numbers; and degenerate rigs.
#include "robustness/robust_harness.hpp"
#include "robustness/synthetic.hpp"

#include <Eigen/Core>
#include <functional>

#include "core/atomic_file.hpp"
#include "mesh/write_mesh.hpp"

using namespace robust;
using nlohmann::json;

namespace {

const std::vector<std::string> kInputs = {"rest.obj", "rest.off", "rest.ply", "skeleton.tgf", "handles.dmat",
                                          "pose.dmat", "job.json"};

/// Write the tube rig into `dir`; `rest` names the mesh file the job uses.
void write_rig(const fs::path& dir, const std::string& rest) {
  const Tube t;
  write_bytes(dir / "rest.obj", t.obj());
  write_bytes(dir / "rest.off", t.off());
  write_bytes(dir / "rest.ply", t.ply());
  write_bytes(dir / "skeleton.tgf", tube_tgf());
  write_bytes(dir / "handles.dmat", t.handles_dmat());
  write_bytes(dir / "pose.dmat", tube_pose_dmat());
  write_bytes(dir / "job.json", tube_job(rest).dump(1));
}

/// A case in its own folder `base/NNN`: the rig with `file` replaced by `bytes`.
Case rig_case(const fs::path& base, std::vector<Case>& cases, const std::string& rest, const std::string& file,
              const std::string& bytes, const std::string& what) {
  const fs::path dir = base / std::to_string(cases.size());
  write_rig(dir, rest);
  if (!file.empty()) write_bytes(dir / file, bytes);
  cases.push_back({file + ": " + what, "run " + (dir / "job.json").string(), kInputs, dir / "out"});
  return cases.back();
}

Run run_rig(const fs::path& dir) {
  fs::remove_all(dir / "out");
  const Run r = run("run " + (dir / "job.json").string());
  check_run(r, Command::kJob, kInputs, dir / "out");
  return r;
}

/// Corruptions of `file`: truncations, byte flips, bad tokens (a seeded few of bad_tokens()), CRLF
/// or empty lines. `prefix` aims the tokens at lines of one kind (`v `, `f `).
void corrupt_each_way(const fs::path& base, std::vector<Case>& cases, const std::string& rest, const std::string& file,
                      std::uint64_t seed, const std::string& prefix, int tokens = 2) {
  Rng rng(seed);
  const fs::path probe = base / "probe";
  write_rig(probe, rest);
  const std::string good = read_bytes(probe / file);
  // Three of the offsets (the first bytes, the middle, the end, seeded ones): a seeded sample keeps
  // the suite within its minute; another seed tries others.
  const auto offsets = cut_offsets(good.size(), rng, 3);
  for (int i = 0; i < 3; ++i) {
    const std::size_t at = offsets[rng.below(offsets.size())];
    rig_case(base, cases, rest, file, good.substr(0, at), "cut at " + std::to_string(at));
  }
  rig_case(base, cases, rest, file, flip_bytes(good, rng, 1 + static_cast<int>(seed % 4)), "flipped bytes");
  for (int i = 0; i < tokens; ++i) {
    const std::string tok = bad_tokens()[rng.below(bad_tokens().size())];
    rig_case(base, cases, rest, file, replace_token(good, rng, tok, prefix), "token '" + tok + "'");
  }
  if (seed % 2) rig_case(base, cases, rest, file, to_crlf(good), "CRLF");
  else rig_case(base, cases, rest, file, insert_empty_lines(good, rng, 3), "empty lines");
}

}  // namespace

TEST_CASE("the tube rig runs clean (the baseline every corruption starts from)") {
  const ScratchDir dir("robust-tube");
  write_rig(dir, "rest.obj");
  const Run r = run_rig(dir);
  CHECK(r.code == 0);
  CHECK(fs::exists(dir / "out/tube.0003.obj"));
}

TEST_CASE("corrupted meshes: OBJ, OFF, ASCII and binary PLY") {
  const ScratchDir base("robust-meshes");
  std::vector<Case> cases;
  corrupt_each_way(base, cases, "rest.obj", "rest.obj", 11, "f ", 2);
  corrupt_each_way(base, cases, "rest.obj", "rest.obj", 12, "v ", 2);
  corrupt_each_way(base, cases, "rest.off", "rest.off", 21, "", 1);
  corrupt_each_way(base, cases, "rest.ply", "rest.ply", 31, "", 1);
  const Tube t;
  Eigen::MatrixXd V(t.v.size(), 3);
  Eigen::MatrixXi F(t.f.size(), 3);
  for (std::size_t i = 0; i < t.v.size(); ++i) V.row(i) << t.v[i][0], t.v[i][1], t.v[i][2];
  for (std::size_t i = 0; i < t.f.size(); ++i) F.row(i) << t.f[i][0], t.f[i][1], t.f[i][2];
  deform::write_mesh((base / "binary.ply").string(), V, F);
  const std::string good = read_bytes(base / "binary.ply");
  Rng rng(41);
  for (std::size_t at : {std::size_t(40), good.size() / 3, good.size() - 5})
    rig_case(base, cases, "rest.ply", "rest.ply", good.substr(0, at), "binary cut at " + std::to_string(at));
  for (int i = 0; i < 2; ++i) rig_case(base, cases, "rest.ply", "rest.ply", flip_bytes(good, rng, 1 + i), "binary flipped");
  run_cases(cases);
}

TEST_CASE("corrupted TGF skeletons and DMAT handles and poses") {
  const ScratchDir base("robust-rig-files");
  std::vector<Case> cases;
  corrupt_each_way(base, cases, "rest.obj", "skeleton.tgf", 51, "");
  corrupt_each_way(base, cases, "rest.obj", "handles.dmat", 52, "");
  corrupt_each_way(base, cases, "rest.obj", "pose.dmat", 53, "");
  for (const char* bytes : {"0 0\n1 74\n\xff\xff\xff\xff\xff\xff\xff\xff\xff", "0 0\n1 999999999999\n", "1 -74\n", "0 0\n-1 -1\n"})
    rig_case(base, cases, "rest.obj", "handles.dmat", bytes, "binary DMAT header");
  run_cases(cases);
}

TEST_CASE("degenerate rigs and meshes are refused or run, never crash or write NaN") {
  const ScratchDir base("robust-degenerate-rig");
  const Tube t;
  std::vector<Case> cases;
  // One case: the rig with some files replaced ({name, bytes}), and the exit codes it may give.
  auto add = [&](const std::string& what, std::vector<std::pair<std::string, std::string>> files, std::vector<int> codes) {
    const fs::path dir = base / std::to_string(cases.size());
    write_rig(dir, "rest.obj");
    for (const auto& [name, bytes] : files) write_bytes(dir / name, bytes);
    cases.push_back({what, "run " + (dir / "job.json").string(), kInputs, dir / "out", Command::kJob, codes});
  };
  auto handles = [&](const std::function<std::string(std::size_t)>& h, std::size_t n) {
    std::string s = "1 " + std::to_string(n) + "\n";
    for (std::size_t i = 0; i < n; ++i) s += h(i) + "\n";
    return s;
  };
  const std::size_t nv = t.v.size();
  add("a skeleton with one joint (no bone)", {{"skeleton.tgf", "1 0 0 0\n#\n#\n"}}, {2});
  add("bones of zero length", {{"skeleton.tgf", "1 0 0 0\n2 0 0 0\n3 0 0 0\n#\n1 2\n2 3\n#\n"}}, {0, 2});
  add("a bone from a joint to itself", {{"skeleton.tgf", "1 0 0 0\n2 1 0 0\n#\n1 1\n2 2\n#\n"}}, {0, 2});
  add("a cycle of bones", {{"skeleton.tgf", "1 0 0 0\n2 1 0 0\n3 2 0 0\n#\n1 2\n2 1\n#\n"}}, {0, 2});
  add("a mesh of one triangle", {{"rest.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}, {"handles.dmat", "1 3\n0\n1\n-1\n"}}, {0, 2});
  add("every vertex a handle", {{"handles.dmat", handles([&](std::size_t i) { return t.v[i][0] < 1 ? "0" : "1"; }, nv)}}, {0, 2});
  add("every vertex the same handle", {{"handles.dmat", handles([](std::size_t) { return "0"; }, nv)}}, {0, 2});
  add("handles all -1", {{"handles.dmat", handles([](std::size_t) { return "-1"; }, nv)}}, {2});
  for (const char* bad : {"2", "0.5", "-1e10"}) {
    std::string h = t.handles_dmat();
    h.replace(h.find("\n0\n") + 1, 1, bad);
    add(std::string("a handle of bone ") + bad, {{"handles.dmat", h}}, {2});
  }
  Tube rep = t;
  for (int s = 0; s < rep.seg; ++s) rep.v[4 * rep.seg + s] = rep.v[3 * rep.seg + s];
  add("repeated vertices (two coincident rings)", {{"rest.obj", rep.obj()}}, {2});
  Tube point = t;
  for (auto& p : point.v) p = {1, 1, 1};
  add("every vertex at one point", {{"rest.obj", point.obj()}}, {2});
  add("every vertex at one point, repair on", {{"rest.obj", point.obj()}, {"job.json", [] { auto j = tube_job(); j["repair"] = true; return j.dump(); }()}}, {2});
  {
    std::string h = t.handles_dmat();
    h.replace(0, h.find('\n'), "1 " + std::to_string(nv + 1));
    add("a non-manifold edge (a fin on the tube)",
        {{"rest.obj", t.obj() + "v 0.5 2 0\nf 1 2 " + std::to_string(nv + 1) + "\n"}, {"handles.dmat", h + "-1\n"}}, {2});
  }
  for (const char* extra : {"f 1 1 2\n", "f -1 -2 -3\n", "f 0 1 2\n", "f 2147483648 1 2\n"})
    add(std::string("an extra face ") + extra, {{"rest.obj", t.obj() + extra}}, {0, 2});
  for (const char* q : {"4 2\n0\n0\n0\n0\n0\n0\n0\n0\n", "4 2\n1e300\n0\n0\n0\n0\n0\n1e300\n1\n", "4 0\n",
                        "4 3\n0\n0\n0\n0\n0\n0\n1\n1\n1\n1\n1\n1\n"})
    add(std::string("pose ") + q, {{"pose.dmat", q}}, {1, 2, 3, 0});
  for (const json& poses : {json{{"dmat", "pose.dmat"}, {"ramp", 1000000000}},
                            json{{"dmat", "pose.dmat"}, {"ramp", -1}},
                            json{{"dmat", "pose.dmat"}, {"first_frame", 2147483647}},
                            json{{"keys", {{{"frame", 1}, {"bones", {{"1", {1e300, 1e300, -1e300}}}}}}}},
                            json{{"keys", {{{"frame", 1}, {"bones", {{"1", {0, 0, 1e10}}}}}, {{"frame", 2}, {"bones", {{"1", {0, 0, -1e10}}}}}}}},
                            json{{"keys", json::array()}}}) {
    auto j = tube_job();
    j["poses"] = poses;
    if (poses.contains("ramp") && poses["ramp"].get<long long>() > 100) j["frames"] = "1-3";
    add("poses " + poses.dump(), {{"job.json", j.dump()}}, {0, 2, 3});
  }
  run_cases(cases);
}
