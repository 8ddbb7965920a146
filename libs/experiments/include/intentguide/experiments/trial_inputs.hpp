#pragma once
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "intentguide/core/error.hpp"
#include "intentguide/core/trial.hpp"

namespace intentguide::experiments {

/// Reads trial files given as files or directories (every *.csv below, recursively, sorted).
inline std::vector<Trial> loadTrialInputs(const std::vector<std::string>& inputs, const std::string& option) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  for (const auto& in : inputs) {
    if (fs::is_directory(in)) {
      std::vector<std::string> here;
      for (const auto& e : fs::recursive_directory_iterator(in))
        if (e.is_regular_file() && e.path().extension() == ".csv") here.push_back(e.path().string());
      std::sort(here.begin(), here.end());
      if (here.empty()) throw InputError(in, 0, option, "directory holds no .csv trial files", "option");
      files.insert(files.end(), here.begin(), here.end());
    } else {
      files.push_back(in);
    }
  }
  std::vector<Trial> trials;
  trials.reserve(files.size());
  for (const auto& f : files) trials.push_back(readTrialCsv(f));
  return trials;
}

}  // namespace intentguide::experiments
