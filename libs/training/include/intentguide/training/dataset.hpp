#pragma once
// Training windows from trial files (no LibTorch here): per trial, features per object per
// sample at the model rate; every `stride`-th sample from the first full window on yields one
// window per object, labelled 1 when that object is the row's goal, else 0. Trials are split
// 80/20 into training and validation *by trial*, from a seed.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "intentguide/core/trial.hpp"
#include "intentguide/features/features.hpp"

namespace intentguide::training {

struct DatasetConfig {
  int window{40};
  double rate{100.0};
  int stride{2};  ///< samples between consecutive windows
  features::FeatureMode mode{features::FeatureMode::EeAxis};
  double validation_fraction{0.2};
  std::uint64_t seed{1};
};

/// Windows as one flat array: [count][window][2], raw (not normalised) features.
struct Windows {
  int window{0};
  std::vector<float> x;
  std::vector<float> y;  ///< labels 0/1
  /// First window of each group: the windows of one sample instant, one per object in object
  /// order, exactly one labelled 1 (what the softmax objective normalises over).
  std::vector<std::size_t> groups;
  [[nodiscard]] std::size_t count() const noexcept { return y.size(); }
  /// Windows in group g.
  [[nodiscard]] std::size_t groupSize(std::size_t g) const noexcept {
    return (g + 1 < groups.size() ? groups[g + 1] : count()) - groups[g];
  }
};

struct Dataset {
  Windows train, validation;
  std::vector<std::string> train_trials, validation_trials;  ///< sources
  std::array<float, 2> mean{}, stddev{};                     ///< of the training windows
  double positive_fraction{0.0};                             ///< share of label-1 training windows
};

/// Whole per-object sequences for the streaming model: sequence i is `length[i]` samples from
/// `offset[i]` in x ([sample][2], raw) and y (per-sample label: 1 when the object is that row's
/// goal, 0 when not, -1 when the row has no goal: masked out of the loss).
struct Sequences {
  std::vector<float> x, y;
  std::vector<std::size_t> offset, length;
  /// First sequence of each trial (its objects' sequences follow in object order, all of one length).
  std::vector<std::size_t> trials;
  [[nodiscard]] std::size_t count() const noexcept { return length.size(); }
  /// Sequences (objects) of trial group g.
  [[nodiscard]] std::size_t trialSize(std::size_t g) const noexcept {
    return (g + 1 < trials.size() ? trials[g + 1] : count()) - trials[g];
  }
  [[nodiscard]] std::size_t samples() const noexcept { return y.size(); }
};

struct SequenceDataset {
  Sequences train, validation;
  std::vector<std::string> train_trials, validation_trials;
  std::array<float, 2> mean{}, stddev{};  ///< of the training samples
  double positive_fraction{0.0};          ///< share of label-1 training samples
};

/// Appends one sequence per object of `trial` (resampled to config.rate) to `out`.
void appendSequences(const Trial& trial, const DatasetConfig& config, Sequences& out);
/// The same split by trial as buildDataset (same seed, same trials on each side).
[[nodiscard]] SequenceDataset buildSequenceDataset(const std::vector<Trial>& trials, const DatasetConfig& config);

/// Appends the windows of one trial (resampled to config.rate) to `out`.
void appendWindows(const Trial& trial, const DatasetConfig& config, Windows& out);
/// Builds the split dataset. Throws std::invalid_argument when fewer than 2 trials are given
/// (a split by trial needs both sides) or a trial lacks orientation in ee_axis mode.
[[nodiscard]] Dataset buildDataset(const std::vector<Trial>& trials, const DatasetConfig& config);

}  // namespace intentguide::training
