#include "intentguide/training/dataset.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>

#include "intentguide/core/rng.hpp"

namespace intentguide::training {

namespace {

// Features of every row of `t` (already resampled): [row][object][2].
std::vector<float> trialFeatures(const Trial& raw, const Trial& t, const DatasetConfig& c) {
  if (c.mode == features::FeatureMode::EeAxis && !raw.has_orientation)
    throw std::invalid_argument(raw.source + ": no orientation columns; train with --feature-mode heading");
  const int n = t.num_objects;
  features::FeatureExtractor fx({c.mode, c.rate}, n);
  std::vector<float> feats(t.rows() * static_cast<std::size_t>(n) * 2);
  std::vector<Eigen::Vector3d> objects(static_cast<std::size_t>(n));
  for (std::size_t r = 0; r < t.rows(); ++r) {
    for (int k = 0; k < n; ++k) objects[static_cast<std::size_t>(k)] = t.object(r, k);
    fx.update(t.ee_position[r], t.has_orientation ? t.ee_orientation[r] : Eigen::Quaterniond::Identity(), objects.data(), n,
              feats.data() + r * static_cast<std::size_t>(n) * 2);
  }
  return feats;
}

// Splits `trials` by trial (seeded shuffle, the first share to validation) into d.train and
// d.validation through `append` (appendWindows or appendSequences), recording the sources.
template <class D, class Append>
void splitByTrial(const std::vector<Trial>& trials, const DatasetConfig& c, D& d, Append append) {
  if (trials.size() < 2)
    throw std::invalid_argument("training needs at least 2 trials (split by trial into training and validation)");
  std::vector<std::size_t> order(trials.size());
  std::iota(order.begin(), order.end(), 0);
  Rng rng(c.seed);
  for (std::size_t i = order.size() - 1; i > 0; --i)
    std::swap(order[i], order[static_cast<std::size_t>(rng.index(static_cast<int>(i + 1)))]);
  const auto n_val =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(c.validation_fraction * static_cast<double>(trials.size()))));
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Trial& t = trials[order[i]];
    append(t, c, i < n_val ? d.validation : d.train);
    (i < n_val ? d.validation_trials : d.train_trials).push_back(t.source);
  }
}

// Mean and standard deviation of interleaved [sample][2] features.
void featureStats(const std::vector<float>& x, std::array<float, 2>& mean_out, std::array<float, 2>& sd_out) {
  double sum[2] = {0, 0}, sq[2] = {0, 0};
  const std::size_t m = x.size() / 2;
  for (std::size_t i = 0; i < m; ++i)
    for (int j = 0; j < 2; ++j) {
      const double v = x[2 * i + static_cast<std::size_t>(j)];
      sum[j] += v;
      sq[j] += v * v;
    }
  for (std::size_t j = 0; j < 2; ++j) {
    const double mean = sum[j] / static_cast<double>(m);
    mean_out[j] = static_cast<float>(mean);
    sd_out[j] = static_cast<float>(std::sqrt(std::max(sq[j] / static_cast<double>(m) - mean * mean, 1e-12)));
  }
}

}  // namespace

void appendSequences(const Trial& raw, const DatasetConfig& c, Sequences& out) {
  const Trial t = resampleTrial(raw, c.rate);
  const std::vector<float> feats = trialFeatures(raw, t, c);
  const int n = t.num_objects;
  out.trials.push_back(out.count());
  for (int k = 0; k < n; ++k) {
    out.offset.push_back(out.y.size());
    out.length.push_back(t.rows());
    for (std::size_t r = 0; r < t.rows(); ++r) {
      const float* f = feats.data() + (r * static_cast<std::size_t>(n) + static_cast<std::size_t>(k)) * 2;
      out.x.push_back(f[0]);
      out.x.push_back(f[1]);
      out.y.push_back(t.goal[r] < 0 ? -1.0f : (k == t.goal[r] ? 1.0f : 0.0f));
    }
  }
}

SequenceDataset buildSequenceDataset(const std::vector<Trial>& trials, const DatasetConfig& c) {
  SequenceDataset d;
  splitByTrial(trials, c, d, appendSequences);
  if (d.train.samples() == 0 || d.validation.samples() == 0) throw std::invalid_argument("training: empty trials");
  featureStats(d.train.x, d.mean, d.stddev);
  double pos = 0, labelled = 0;
  for (float y : d.train.y) {
    pos += y > 0.5f;
    labelled += y >= 0.0f;
  }
  d.positive_fraction = labelled > 0 ? pos / labelled : 0.0;
  return d;
}

void appendWindows(const Trial& raw, const DatasetConfig& c, Windows& out) {
  const Trial t = resampleTrial(raw, c.rate);
  const std::vector<float> feats = trialFeatures(raw, t, c);
  const int n = t.num_objects;
  const int w = c.window;
  out.window = w;
  for (std::size_t r = static_cast<std::size_t>(w - 1); r < t.rows(); r += static_cast<std::size_t>(c.stride)) {
    if (t.goal[r] < 0) continue;
    out.groups.push_back(out.count());
    for (int k = 0; k < n; ++k) {
      for (int s = 0; s < w; ++s) {
        const float* f =
            feats.data() + ((r + 1 - static_cast<std::size_t>(w) + static_cast<std::size_t>(s)) * static_cast<std::size_t>(n) +
                            static_cast<std::size_t>(k)) *
                               2;
        out.x.push_back(f[0]);
        out.x.push_back(f[1]);
      }
      out.y.push_back(k == t.goal[r] ? 1.0f : 0.0f);
    }
  }
}

Dataset buildDataset(const std::vector<Trial>& trials, const DatasetConfig& c) {
  Dataset d;
  splitByTrial(trials, c, d, appendWindows);
  if (d.train.count() == 0 || d.validation.count() == 0) throw std::invalid_argument("training: trials too short for the window");
  featureStats(d.train.x, d.mean, d.stddev);
  double pos = 0;
  for (float y : d.train.y) pos += y;
  d.positive_fraction = pos / static_cast<double>(d.train.count());
  return d;
}

}  // namespace intentguide::training
