#pragma once
// Window-length sweep (thesis Tables 5.2-5.5): one model trained per window length on the same
// training trials, each scored with every method on the same held-out suites.
#include <string>
#include <utility>
#include <vector>

#include "intentguide/core/trial.hpp"
#include "intentguide/training/dataset.hpp"

namespace intentguide::experiments {

struct SweepOptions {
  std::vector<int> windows{20, 40, 60, 80, 100, 120};              ///< samples at dataset.rate
  std::vector<Trial> train;                                        ///< training trials (split 80/20 by trial inside)
  std::vector<std::pair<std::string, std::vector<Trial>>> suites;  ///< held-out suites: name, trials
  training::DatasetConfig dataset{};                               ///< window is overwritten per sweep step
  int epochs{12};                                                  ///< maximum epochs per model
  std::string out;        ///< report folder: model_wW.igm, summary.json, summary.md, tpr_vs_window.svg
  std::string data_note;  ///< where the training data came from (model provenance, report)
  bool force{false};
  bool reuse{false};  ///< load OUT/model_wW.igm when present instead of training (re-score on other suites)
  bool progress{true};
  bool print{true};
};

/// Trains and evaluates one model per window. OUT/summary.json holds {"windows": [{"window",
/// "window_s", "best_epoch", "epochs_run", "val_loss", "val_accuracy", "train_s", "suites":
/// [{"suite", "trials", "results": [score_json.hpp's keys + "tpr_pooled_common_start"]}]}]};
/// tpr_pooled_common_start scores every window
/// from the longest window's first full window. Throws InputError when this build has no LibTorch.
int runSweep(const SweepOptions& options);

}  // namespace intentguide::experiments
