#include "intentguide/sim/batch.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>

#include "intentguide/core/error.hpp"
#include "intentguide/core/parallel.hpp"
#include "intentguide/core/progress.hpp"

namespace intentguide::sim {
namespace fs = std::filesystem;

std::uint64_t trialSeed(std::uint64_t batch_seed, int index) noexcept {
  return splitmix64(batch_seed * 0x100000001B3ULL + static_cast<std::uint64_t>(index));
}

namespace {

bool isOurFile(const fs::path& p) {
  const std::string n = p.filename().string();
  return n == "manifest.jsonl" || (n.rfind("trial_", 0) == 0 && p.extension() == ".csv");
}

void prepareOutDir(const BatchOptions& o) {
  std::error_code ec;
  if (fs::exists(o.out_dir, ec) && !fs::is_directory(o.out_dir, ec))
    throw InputError(o.out_dir, 0, "--out", "exists and is not a directory", "option");
  if (fs::is_directory(o.out_dir, ec)) {
    std::vector<fs::path> ours;
    for (const auto& entry : fs::directory_iterator(o.out_dir))
      if (entry.is_regular_file() && isOurFile(entry.path())) ours.push_back(entry.path());
    if (!ours.empty() && !o.force)
      throw InputError(o.out_dir, 0, "--out",
                       fmt::format("directory already holds {} trial file(s); refusing to overwrite (use --force)", ours.size()),
                       "option");
    for (const auto& p : ours) fs::remove(p);  // --force: replace the previous batch as a whole
  }
  fs::create_directories(o.out_dir, ec);
  if (ec) throw InputError(o.out_dir, 0, "--out", "cannot create directory: " + ec.message(), "option");
}

}  // namespace

std::vector<TrialSummary> runBatch(const BatchOptions& o, std::vector<TrialResult>* keep) {
  if (o.trials < 1) throw InputError("", 0, "--trials", fmt::format("must be >= 1, got {}", o.trials), "option");
  const OperatorProfile profile = operatorProfile(o.operator_profile);
  {
    Rng probe(o.seed);
    (void)makeScene(o.scene, probe, o.random_objects);  // validates the name before any file is touched
  }
  if (!o.out_dir.empty()) prepareOutDir(o);

  std::vector<TrialSummary> summaries(static_cast<std::size_t>(o.trials));
  if (keep) keep->assign(static_cast<std::size_t>(o.trials), TrialResult{});
  ProgressBar bar(fmt::format("simulate {}/{}", o.scene, o.operator_profile), static_cast<std::size_t>(o.trials), "trials",
                  o.progress);
  std::mutex bar_mutex;
  parallelFor(o.trials, o.threads, [&](int i) {
    const std::uint64_t seed = trialSeed(o.seed, i);
    Rng rng(seed);
    const SceneSpec scene = makeScene(o.scene, rng, o.random_objects);
    const int k = static_cast<int>(scene.objects.size());
    // Balanced goals: each object is the first goal equally often, in a seeded order.
    Rng order(o.seed ^ 0x676f616cULL);
    std::vector<int> perm(static_cast<std::size_t>(k));
    for (int j = 0; j < k; ++j) perm[static_cast<std::size_t>(j)] = j;
    for (int j = k - 1; j > 0; --j)
      std::swap(perm[static_cast<std::size_t>(j)], perm[static_cast<std::size_t>(order.index(j + 1))]);
    const int goal = perm[static_cast<std::size_t>(i % k)];
    TrialResult r = runTrial(scene, profile, goal, seed, o.config);
    r.trial.setMeta("trial", fmt::format("{}", i));
    r.trial.source = fmt::format("trial_{:03d}.csv", i);
    TrialSummary& s = summaries[static_cast<std::size_t>(i)];
    s.file = fmt::format("trial_{:03d}.csv", i);
    s.index = i;
    s.seed = seed;
    s.initial_goal = goal;
    s.final_goal = r.final_goal;
    s.outcome = r.outcome;
    s.duration = r.duration;
    s.path_length = r.path_length;
    s.goal_changes = r.goal_changes;
    s.corrections = r.corrections;
    s.ik_failures = r.ik_failures;
    s.rows = static_cast<int>(r.trial.rows());
    if (!o.out_dir.empty()) writeTrialCsv((fs::path(o.out_dir) / s.file).string(), r.trial, false);
    if (keep) (*keep)[static_cast<std::size_t>(i)] = std::move(r);
    std::lock_guard lock(bar_mutex);
    bar.tick();
  });
  bar.finish();

  if (!o.out_dir.empty()) {
    const fs::path manifest = fs::path(o.out_dir) / "manifest.jsonl";
    std::ofstream out(manifest, std::ios::binary | std::ios::trunc);
    for (const auto& s : summaries) {
      nlohmann::ordered_json j;
      j["file"] = s.file;
      j["trial"] = s.index;
      j["seed"] = s.seed;
      j["scene"] = o.scene;
      j["operator"] = o.operator_profile;
      j["initial_goal"] = s.initial_goal;
      j["final_goal"] = s.final_goal;
      j["outcome"] = toString(s.outcome);
      j["duration_s"] = std::round(s.duration * 1000.0) / 1000.0;
      j["path_length_m"] = std::round(s.path_length * 10000.0) / 10000.0;
      j["goal_changes"] = s.goal_changes;
      j["corrections"] = s.corrections;
      j["rows"] = s.rows;
      out << j.dump() << '\n';
    }
    if (!out) throw InputError(manifest.string(), 0, "", "write failed");
  }
  return summaries;
}

}  // namespace intentguide::sim
