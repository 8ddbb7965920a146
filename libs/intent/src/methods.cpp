#include "intentguide/intent/methods.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "intentguide/core/error.hpp"
#include "intentguide/intent/lstm_predictor.hpp"

namespace intentguide::intent {
namespace {

// `inner` under the registry's name (fusion-lstm is the product "fusion×lstm").
class Named final : public Predictor {
 public:
  Named(std::string name, std::unique_ptr<Predictor> inner) : name_(std::move(name)), inner_(std::move(inner)) {}
  std::string name() const override { return name_; }
  void reset(int n) override { inner_->reset(n); }
  bool update(const Sample& s, double* p) noexcept override { return inner_->update(s, p); }

 private:
  std::string name_;
  std::unique_ptr<Predictor> inner_;
};

}  // namespace

const std::vector<std::string>& methodNames() {
  static const std::vector<std::string> names{"fusion", "lstm",    "lstm+filter", "fusion-lstm", "bayes", "javdani",
                                              "hmm",    "closing", "nearest",     "heading",     "angle", "trajectron"};
  return names;
}

bool methodNeedsModel(const std::string& name) { return name == "lstm" || name == "lstm+filter" || name == "fusion-lstm"; }

bool methodNeedsTrajectron(const std::string& name) { return name == "trajectron"; }

std::unique_ptr<Predictor> makeMethod(const std::string& name, const MethodOptions& o) {
  if (name == "fusion") return makeFusion(o.fusion);
  if (methodNeedsModel(name)) {
    if (!o.model) throw std::invalid_argument("intent method " + name + " needs a model file");
    auto lstm = std::make_unique<LstmPredictor>(*o.model, o.max_objects);
    if (name == "lstm") return lstm;
    if (name == "fusion-lstm")
      return std::make_unique<Named>(
          name, makeProduct(makeFusion(o.fusion), std::move(lstm), o.fusion_lstm.weight, o.max_objects, o.fusion_lstm.tau));
    return makeGoalFilter(std::move(lstm), {}, o.max_objects);
  }
  if (methodNeedsTrajectron(name)) {
    if (!o.trajectron)
      throw std::invalid_argument("intent method " + name + " needs a Robot Trajectron-style model file (train --trajectron)");
    return makeTrajectron(*o.trajectron, o.max_objects);
  }
  if (name == "bayes") return makeBayes();
  if (name == "javdani") return makeJavdani();
  if (name == "hmm") return makeHmm();
  if (name == "closing") return makeClosing();
  if (name == "nearest") return makeNearest();
  if (name == "heading") return makeHeading();
  if (name == "angle") return makeAngle();
  throw std::invalid_argument("unknown intent method '" + name + "'");
}

namespace {

std::string findShipped(const char* file, const std::string& option) {
  namespace fs = std::filesystem;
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
  if (option.empty())  // a command without a model option (the demo)
    throw InputError(file, 0, "INTENTGUIDE_MODELS",
                     "shipped model not found in " + searched + " (set INTENTGUIDE_MODELS to its folder)", "variable");
  throw InputError(file, 0, option,
                   "shipped model not found in " + searched + " (set INTENTGUIDE_MODELS to its folder or pass " + option + ")",
                   "option");
}

}  // namespace

std::string shippedModel(bool has_orientation, const std::string& option) {
  return findShipped(has_orientation ? "intent_ee_axis.igm" : "intent_heading.igm", option);
}

std::string shippedTrajectronModel(const std::string& option) { return findShipped("trajectron.igm", option); }

}  // namespace intentguide::intent
