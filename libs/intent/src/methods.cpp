#include "intentguide/intent/methods.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "intentguide/core/error.hpp"
#include "intentguide/intent/lstm_predictor.hpp"

namespace intentguide::intent {

const std::vector<std::string>& methodNames() {
  static const std::vector<std::string> names{"fusion",  "lstm",    "lstm+filter", "bayes", "hmm",
                                              "closing", "nearest", "heading",     "angle"};
  return names;
}

bool methodNeedsModel(const std::string& name) { return name == "lstm" || name == "lstm+filter"; }

std::unique_ptr<Predictor> makeMethod(const std::string& name, const MethodOptions& o) {
  if (name == "fusion") return makeFusion(o.fusion);
  if (methodNeedsModel(name)) {
    if (!o.model) throw std::invalid_argument("intent method " + name + " needs a model file");
    auto lstm = std::make_unique<LstmPredictor>(*o.model, o.max_objects);
    if (name == "lstm") return lstm;
    return makeGoalFilter(std::move(lstm), {}, o.max_objects);
  }
  if (name == "bayes") return makeBayes();
  if (name == "hmm") return makeHmm();
  if (name == "closing") return makeClosing();
  if (name == "nearest") return makeNearest();
  if (name == "heading") return makeHeading();
  if (name == "angle") return makeAngle();
  throw std::invalid_argument("unknown intent method '" + name + "'");
}

std::string shippedModel(bool has_orientation, const std::string& option) {
  namespace fs = std::filesystem;
  const char* file = has_orientation ? "intent_ee_axis.igm" : "intent_heading.igm";
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("INTENTGUIDE_MODELS"))  // NOLINT(concurrency-mt-unsafe): read once at start-up
    dirs.emplace_back(env);
  else {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) dirs.push_back(exe.parent_path().parent_path() / "share" / "intentguide" / "models");
    dirs.emplace_back(INTENTGUIDE_MODEL_DIR);
    dirs.emplace_back(INTENTGUIDE_INSTALLED_MODEL_DIR);
  }
  std::string searched;
  for (const auto& dir : dirs) {
    std::error_code ec;
    if (fs::is_regular_file(dir / file, ec)) return (dir / file).string();
    if (!searched.empty()) searched += ", ";
    searched += dir.string();
  }
  throw InputError(file, 0, option,
                   "shipped model not found in " + searched + " (set INTENTGUIDE_MODELS to its folder or pass " + option + ")",
                   "option");
}

}  // namespace intentguide::intent
