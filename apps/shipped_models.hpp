#pragma once
#include <cstdlib>
#include <filesystem>
#include <string>

#include "intentguide/core/error.hpp"

namespace intentguide::apps {

/// The shipped default model for input with (ee_axis) or without (heading) orientation:
/// $INTENTGUIDE_MODELS, else the source tree's models/ folder.
inline std::string shippedModel(bool has_orientation) {
  const char* env = std::getenv("INTENTGUIDE_MODELS");
  const std::filesystem::path dir = env ? env : INTENTGUIDE_MODEL_DIR;
  const auto path = dir / (has_orientation ? "intent_ee_axis.igm" : "intent_heading.igm");
  if (!std::filesystem::exists(path))
    throw InputError(path.string(), 0, "--model", "shipped model not found (set INTENTGUIDE_MODELS or pass --model)", "option");
  return path.string();
}

}  // namespace intentguide::apps
