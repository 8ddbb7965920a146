#include "intentguide/intent/methods.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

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
  const char* env = std::getenv("INTENTGUIDE_MODELS");  // NOLINT(concurrency-mt-unsafe): read once at start-up
  const std::filesystem::path dir = env ? env : INTENTGUIDE_MODEL_DIR;
  const auto path = dir / (has_orientation ? "intent_ee_axis.igm" : "intent_heading.igm");
  if (!std::filesystem::exists(path))
    throw InputError(path.string(), 0, option, "shipped model not found (set INTENTGUIDE_MODELS or pass --model)", "option");
  return path.string();
}

}  // namespace intentguide::intent
