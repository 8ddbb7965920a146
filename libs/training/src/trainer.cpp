#include "intentguide/training/trainer.hpp"

#include <fmt/format.h>
#include <torch/torch.h>

#include <dlfcn.h>

#include <chrono>
#include <cstdlib>
#include <numeric>
#include <stdexcept>

#include "intentguide/core/progress.hpp"
#include "intentguide/core/rng.hpp"

namespace intentguide::training {
namespace {

using intent::Activation;
using intent::DenseLayer;
using intent::LstmLayer;

struct NetImpl : torch::nn::Module {
  torch::nn::LSTM l1{nullptr}, l2{nullptr};
  torch::nn::Linear f1{nullptr}, f2{nullptr};
  torch::nn::Dropout d1{nullptr}, d2{nullptr};
  NetImpl(int features, int u1, int u2, int dense, double p) {
    l1 = register_module("l1", torch::nn::LSTM(torch::nn::LSTMOptions(features, u1).batch_first(true)));
    l2 = register_module("l2", torch::nn::LSTM(torch::nn::LSTMOptions(u1, u2).batch_first(true)));
    d1 = register_module("d1", torch::nn::Dropout(p));
    f1 = register_module("f1", torch::nn::Linear(u2, dense));
    d2 = register_module("d2", torch::nn::Dropout(p));
    f2 = register_module("f2", torch::nn::Linear(dense, 1));
  }
  // Logits [B]; the sigmoid is folded into the loss (BCE with logits) for stability.
  torch::Tensor forward(const torch::Tensor& x) {
    auto y = std::get<0>(l1->forward(x));
    y = std::get<0>(l2->forward(y));
    y = y.select(1, y.size(1) - 1);
    y = torch::tanh(f1->forward(d1->forward(y)));
    return f2->forward(d2->forward(y)).squeeze(1);
  }
  using State = std::tuple<torch::Tensor, torch::Tensor>;
  // Per-step logits [B][L] from x [B][L][F], continuing from and updating the LSTM states.
  torch::Tensor forwardSteps(const torch::Tensor& x, torch::optional<State>& s1, torch::optional<State>& s2) {
    auto r1 = l1->forward(x, s1);
    s1 = std::get<1>(r1);
    auto r2 = l2->forward(std::get<0>(r1), s2);
    s2 = std::get<1>(r2);
    auto y = torch::tanh(f1->forward(d1->forward(std::get<0>(r2))));
    return f2->forward(d2->forward(y)).squeeze(2);
  }
};
TORCH_MODULE(Net);

std::vector<float> toVector(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().contiguous().to(torch::kFloat32);
  return {c.data_ptr<float>(), c.data_ptr<float>() + c.numel()};
}

LstmLayer exportLstm(torch::nn::LSTM& m, bool return_sequences) {
  auto p = m->named_parameters();
  const torch::Tensor wih = p["weight_ih_l0"], whh = p["weight_hh_l0"];
  LstmLayer l;
  l.units = static_cast<int>(whh.size(1));
  l.input = static_cast<int>(wih.size(1));
  l.kernel = toVector(wih.t());  // PyTorch (4u, in) gate order i,f,g,o = Keras (in, 4u) i,f,c,o transposed
  l.recurrent = toVector(whh.t());
  l.bias = toVector(p["bias_ih_l0"] + p["bias_hh_l0"]);
  l.activation = Activation::Tanh;
  l.recurrent_activation = Activation::Sigmoid;
  l.return_sequences = return_sequences;
  return l;
}

DenseLayer exportDense(torch::nn::Linear& m, Activation a) {
  DenseLayer d;
  d.units = static_cast<int>(m->weight.size(0));
  d.input = static_cast<int>(m->weight.size(1));
  d.kernel = toVector(m->weight.t());
  d.bias = toVector(m->bias);
  d.activation = a;
  return d;
}

// The head is a sigmoid (independent objective) or the bare logit (softmax across the objects).
intent::Network exportNetwork(Net& net, bool streaming, Objective objective) {
  return intent::Network(static_cast<int>(net->l1->named_parameters()["weight_ih_l0"].size(1)),
                         {exportLstm(net->l1, true), exportLstm(net->l2, streaming), exportDense(net->f1, Activation::Tanh),
                          exportDense(net->f2, objective == Objective::Softmax ? Activation::Linear : Activation::Sigmoid)});
}

// Cross-entropy across the candidates: `logits` [W] (or [W][L]) of flat rows, `index` [G][Nmax]
// naming each group's rows (pad: row W, a logit of −1e9), `target` [G] (or [G][L]) the goal's
// position in its group, kIgnore where unlabelled. Returns the summed loss and the number of
// labelled targets ranked first.
constexpr std::int64_t kIgnore = -100;
std::pair<torch::Tensor, double> groupCrossEntropy(const torch::Tensor& logits, const torch::Tensor& index,
                                                   const torch::Tensor& target) {
  auto pad_shape = logits.sizes().vec();
  pad_shape[0] = 1;
  const torch::Tensor rows = torch::cat({logits, torch::full(pad_shape, -1e9)}, 0);
  auto shape = logits.sizes().vec();
  shape[0] = index.size(1);
  shape.insert(shape.begin(), index.size(0));
  const torch::Tensor grouped = rows.index_select(0, index.flatten()).view(shape);  // [G][Nmax](...)
  const torch::Tensor loss = torch::nn::functional::cross_entropy(
      grouped, target, torch::nn::functional::CrossEntropyFuncOptions().ignore_index(kIgnore).reduction(torch::kSum));
  const double correct = (grouped.argmax(1).eq(target).logical_and(target.ne(kIgnore))).sum().item<double>();
  return {loss, correct};
}

// Groups [from, from + count) of `order` as one batch: their windows normalised, x [W][window][2],
// the index [G][Nmax] and target [G] of groupCrossEntropy.
struct GroupBatch {
  torch::Tensor x, index, target;
};
GroupBatch groupBatch(const Windows& w, const std::vector<std::size_t>& order, std::size_t from, std::size_t count,
                      const torch::Tensor& mean, const torch::Tensor& sd) {
  std::size_t windows = 0, widest = 0;
  for (std::size_t g = from; g < from + count; ++g) {
    windows += w.groupSize(order[g]);
    widest = std::max(widest, w.groupSize(order[g]));
  }
  const auto W = static_cast<std::int64_t>(windows), G = static_cast<std::int64_t>(count);
  const auto per = static_cast<std::size_t>(w.window) * 2;
  std::vector<float> x(windows * per);
  torch::Tensor index = torch::full({G, static_cast<std::int64_t>(widest)}, W, torch::kInt64);
  torch::Tensor target = torch::full({G}, kIgnore, torch::kInt64);
  auto ix = index.accessor<std::int64_t, 2>();
  auto tg = target.accessor<std::int64_t, 1>();
  std::size_t row = 0;
  for (std::int64_t g = 0; g < G; ++g) {
    const std::size_t group = order[from + static_cast<std::size_t>(g)], first = w.groups[group];
    for (std::size_t j = 0; j < w.groupSize(group); ++j, ++row) {
      std::copy_n(w.x.data() + (first + j) * per, per, x.data() + row * per);
      ix[g][static_cast<std::int64_t>(j)] = static_cast<std::int64_t>(row);
      if (w.y[first + j] > 0.5f) tg[g] = static_cast<std::int64_t>(j);
    }
  }
  return {torch::from_blob(x.data(), {W, w.window, 2}).sub(mean).div(sd), index, target};
}

void loadLstm(torch::nn::LSTM& m, const LstmLayer& l) {
  auto p = m->named_parameters();
  const auto g = 4 * l.units;
  p["weight_ih_l0"].copy_(torch::from_blob(const_cast<float*>(l.kernel.data()), {l.input, g}).t());
  p["weight_hh_l0"].copy_(torch::from_blob(const_cast<float*>(l.recurrent.data()), {l.units, g}).t());
  p["bias_ih_l0"].copy_(torch::from_blob(const_cast<float*>(l.bias.data()), {g}));
  p["bias_hh_l0"].zero_();
}

void loadDense(torch::nn::Linear& m, const DenseLayer& d) {
  m->weight.copy_(torch::from_blob(const_cast<float*>(d.kernel.data()), {d.input, d.units}).t());
  m->bias.copy_(torch::from_blob(const_cast<float*>(d.bias.data()), {d.units}));
}

// Builds a torch Net holding `network`'s weights (the thesis chain shape only).
Net netFrom(const intent::Network& n) {
  const auto& L = n.layers();
  if (L.size() != 4 || !std::holds_alternative<LstmLayer>(L[0]) || !std::holds_alternative<LstmLayer>(L[1]) ||
      !std::holds_alternative<DenseLayer>(L[2]) || !std::holds_alternative<DenseLayer>(L[3]))
    throw std::invalid_argument("torch reference: only the thesis chain LSTM, LSTM, Dense, Dense is supported");
  const auto& a = std::get<LstmLayer>(L[0]);
  const auto& b = std::get<LstmLayer>(L[1]);
  const auto& c = std::get<DenseLayer>(L[2]);
  const auto& d = std::get<DenseLayer>(L[3]);
  Net net(a.input, a.units, b.units, c.units, 0.0);
  torch::NoGradGuard ng;
  loadLstm(net->l1, a);
  loadLstm(net->l2, b);
  loadDense(net->f1, c);
  loadDense(net->f2, d);
  net->eval();
  return net;
}

void configureTorch() {
  setenv("OMP_WAIT_POLICY", "PASSIVE", 0);  // a spinning OpenMP pool slows everything else on 2 cores
  torch::set_num_threads(1);
  // OpenBLAS keeps its own thread pool; one thread is faster for these batch sizes and keeps
  // the summation order, hence the trained weights, the same from run to run.
  using SetThreads = void (*)(int);
  if (auto f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(1);
}

// Mean BCE and accuracy over `w` in eval mode.
std::pair<double, double> evaluate(Net& net, const Windows& w, const torch::Tensor& mean, const torch::Tensor& sd, int batch) {
  torch::NoGradGuard ng;
  net->eval();
  double loss = 0, correct = 0;
  const auto n = static_cast<std::int64_t>(w.count());
  for (std::int64_t i = 0; i < n; i += batch) {
    const std::int64_t b = std::min<std::int64_t>(batch, n - i);
    auto x = torch::from_blob(const_cast<float*>(w.x.data()) + i * w.window * 2, {b, w.window, 2}).sub(mean).div(sd);
    auto y = torch::from_blob(const_cast<float*>(w.y.data()) + i, {b});
    auto logits = net->forward(x);
    loss += torch::binary_cross_entropy_with_logits(logits, y, {}, {}, torch::Reduction::Sum).item<double>();
    correct += (logits.gt(0).to(torch::kFloat32) == y).sum().item<double>();
  }
  return {loss / static_cast<double>(n), correct / static_cast<double>(n)};
}

// Mean cross-entropy across the candidates and the share of groups whose goal ranks first, eval mode.
std::pair<double, double> evaluateGroups(Net& net, const Windows& w, const torch::Tensor& mean, const torch::Tensor& sd) {
  torch::NoGradGuard ng;
  net->eval();
  std::vector<std::size_t> order(w.groups.size());
  std::iota(order.begin(), order.end(), 0);
  double loss = 0, correct = 0;
  for (std::size_t i = 0; i < order.size(); i += 128) {
    const std::size_t count = std::min<std::size_t>(128, order.size() - i);
    const GroupBatch b = groupBatch(w, order, i, count, mean, sd);
    const auto [l, c] = groupCrossEntropy(net->forward(b.x), b.index, b.target);
    loss += l.item<double>();
    correct += c;
  }
  const auto n = static_cast<double>(std::max<std::size_t>(order.size(), 1));
  return {loss / n, correct / n};
}

// Best-validation checkpoint and early stopping, shared by both trainers.
struct Checkpoint {
  TrainReport rep;
  std::optional<intent::Network> best;
  int since_best{0};
  bool accuracy{true};  ///< the progress line shows the validation accuracy
  // Records one epoch (snapshotting the network when it is the best so far); true = stop.
  template <class Snapshot>
  bool epoch(int e, double train_loss, double val_loss, double val_acc, Snapshot snapshot, ProgressBar& bar, int patience) {
    rep.train_loss.push_back(train_loss);
    rep.val_loss.push_back(val_loss);
    rep.epochs_run = e;
    if (!best || val_loss < rep.best_val_loss) {
      best = snapshot();
      rep.best_val_loss = val_loss;
      rep.best_val_accuracy = val_acc;
      rep.best_epoch = e;
      since_best = 0;
    } else {
      ++since_best;
    }
    bar.tick(1, accuracy ? fmt::format("loss {:.4f} val {:.4f} acc {:.1f}%", train_loss, val_loss, 100 * val_acc)
                         : fmt::format("NLL {:.4f} val {:.4f}", train_loss, val_loss));
    return since_best >= patience;
  }
};

// The model file's contents from the best network, the dataset settings and the training record.
intent::IntentModel assemble(intent::Network best, const DatasetConfig& dc, const std::array<float, 2>& mean,
                             const std::array<float, 2>& sd, const TrainReport& rep,
                             std::vector<std::pair<std::string, std::string>> provenance) {
  intent::IntentModel m;
  m.network = std::make_shared<const intent::Network>(std::move(best));
  m.window = dc.window;
  m.rate = dc.rate;
  m.feature_mode = dc.mode;
  m.mean = mean;
  m.stddev = sd;
  m.provenance = std::move(provenance);
  m.provenance.emplace_back("best_epoch", fmt::format("{}", rep.best_epoch));
  m.provenance.emplace_back("epochs_run", fmt::format("{}", rep.epochs_run));
  m.provenance.emplace_back("best_val_loss", fmt::format("{:.6f}", rep.best_val_loss));
  m.provenance.emplace_back("best_val_accuracy", fmt::format("{:.4f}", rep.best_val_accuracy));
  return m;
}

// A batch of whole sequences, zero padded to the longest: x [B][L][2] normalised, y and the
// loss mask [B][L] (mask 1 where labelled, inside the sequence and at or after `first`).
struct SeqBatch {
  torch::Tensor x, y, mask;
  std::int64_t steps{0};
};

SeqBatch seqBatch(const Sequences& s, const std::vector<std::size_t>& ids, std::size_t from, std::size_t count,
                  const std::array<float, 2>& mean, const std::array<float, 2>& sd, std::int64_t first) {
  std::size_t longest = 0;
  for (std::size_t j = 0; j < count; ++j) longest = std::max(longest, s.length[ids[from + j]]);
  const auto B = static_cast<std::int64_t>(count), L = static_cast<std::int64_t>(longest);
  SeqBatch b{torch::zeros({B, L, 2}), torch::zeros({B, L}), torch::zeros({B, L}), L};
  auto x = b.x.accessor<float, 3>();
  auto y = b.y.accessor<float, 2>();
  auto m = b.mask.accessor<float, 2>();
  for (std::int64_t j = 0; j < B; ++j) {
    const std::size_t id = ids[from + static_cast<std::size_t>(j)];
    for (std::size_t t = 0; t < s.length[id]; ++t) {
      const std::size_t i = s.offset[id] + t;
      const auto ti = static_cast<std::int64_t>(t);
      x[j][ti][0] = (s.x[2 * i] - mean[0]) / sd[0];
      x[j][ti][1] = (s.x[2 * i + 1] - mean[1]) / sd[1];
      y[j][ti] = std::max(s.y[i], 0.0f);
      m[j][ti] = s.y[i] >= 0.0f && ti >= first ? 1.0f : 0.0f;
    }
  }
  return b;
}

// The sequences of trials [from, from + count) of `order`, in trial order (for the softmax objective).
std::vector<std::size_t> trialSequences(const Sequences& s, const std::vector<std::size_t>& order, std::size_t from,
                                        std::size_t count) {
  std::vector<std::size_t> ids;
  for (std::size_t g = from; g < from + count; ++g)
    for (std::size_t j = 0; j < s.trialSize(order[g]); ++j) ids.push_back(s.trials[order[g]] + j);
  return ids;
}

// groupCrossEntropy's index [T][Nmax] over the batch rows of those trials, and the per-step
// target [T][L]: the goal's position where its row is labelled (mask), else kIgnore.
std::pair<torch::Tensor, torch::Tensor> trialTargets(const Sequences& s, const std::vector<std::size_t>& order, std::size_t from,
                                                     std::size_t count, const SeqBatch& b) {
  std::size_t widest = 0;
  for (std::size_t g = from; g < from + count; ++g) widest = std::max(widest, s.trialSize(order[g]));
  const auto T = static_cast<std::int64_t>(count);
  torch::Tensor index = torch::full({T, static_cast<std::int64_t>(widest)}, b.x.size(0), torch::kInt64);
  torch::Tensor target = torch::full({T, b.steps}, kIgnore, torch::kInt64);
  auto ix = index.accessor<std::int64_t, 2>();
  auto tg = target.accessor<std::int64_t, 2>();
  auto y = b.y.accessor<float, 2>();
  auto m = b.mask.accessor<float, 2>();
  std::int64_t row = 0;
  for (std::int64_t g = 0; g < T; ++g) {
    const auto n = static_cast<std::int64_t>(s.trialSize(order[from + static_cast<std::size_t>(g)]));
    for (std::int64_t j = 0; j < n; ++j, ++row) {
      ix[g][j] = row;
      for (std::int64_t t = 0; t < b.steps; ++t)
        if (m[row][t] > 0 && y[row][t] > 0.5f) tg[g][t] = j;
    }
  }
  return {index, target};
}

// Streaming, softmax objective: mean cross-entropy across each trial's objects per labelled
// step, and the share of those steps whose goal ranks first, eval mode.
std::pair<double, double> evaluateTrialGroups(Net& net, const Sequences& s, const std::array<float, 2>& mean,
                                              const std::array<float, 2>& sd, std::int64_t first) {
  torch::NoGradGuard ng;
  net->eval();
  std::vector<std::size_t> order(s.trials.size());
  std::iota(order.begin(), order.end(), 0);
  double loss = 0, correct = 0, n = 0;
  for (std::size_t i = 0; i < order.size(); i += 16) {
    const std::size_t count = std::min<std::size_t>(16, order.size() - i);
    const std::vector<std::size_t> ids = trialSequences(s, order, i, count);
    const SeqBatch b = seqBatch(s, ids, 0, ids.size(), mean, sd, first);
    const auto [index, target] = trialTargets(s, order, i, count, b);
    torch::optional<NetImpl::State> s1, s2;
    const auto [l, c] = groupCrossEntropy(net->forwardSteps(b.x, s1, s2), index, target);
    loss += l.item<double>();
    correct += c;
    n += target.ne(kIgnore).sum().item<double>();
  }
  return {loss / std::max(n, 1.0), correct / std::max(n, 1.0)};
}

// Masked mean BCE and accuracy of the streaming network over whole sequences, eval mode.
std::pair<double, double> evaluateSequences(Net& net, const Sequences& s, const std::array<float, 2>& mean,
                                            const std::array<float, 2>& sd, std::int64_t first) {
  torch::NoGradGuard ng;
  net->eval();
  std::vector<std::size_t> ids(s.count());
  std::iota(ids.begin(), ids.end(), 0);
  double loss = 0, correct = 0, n = 0;
  for (std::size_t i = 0; i < ids.size(); i += 64) {
    const SeqBatch b = seqBatch(s, ids, i, std::min<std::size_t>(64, ids.size() - i), mean, sd, first);
    torch::optional<NetImpl::State> s1, s2;
    const auto logits = net->forwardSteps(b.x, s1, s2);
    loss += (torch::binary_cross_entropy_with_logits(logits, b.y, {}, {}, torch::Reduction::None) * b.mask).sum().item<double>();
    correct += ((logits.gt(0).to(torch::kFloat32) == b.y).to(torch::kFloat32) * b.mask).sum().item<double>();
    n += b.mask.sum().item<double>();
  }
  return {loss / std::max(n, 1.0), correct / std::max(n, 1.0)};
}

}  // namespace

intent::IntentModel trainStreaming(const SequenceDataset& data, const DatasetConfig& dc, const TrainConfig& c,
                                   TrainReport* report) {
  configureTorch();
  torch::manual_seed(c.seed);
  const auto t0 = std::chrono::steady_clock::now();
  Net net(2, c.lstm1, c.lstm2, c.dense, c.dropout);
  torch::optim::Adam opt(net->parameters(), torch::optim::AdamOptions(c.learning_rate));
  const bool softmax = c.objective == Objective::Softmax;
  // Independent: batches of object sequences; softmax: of whole trials (all their objects).
  std::vector<std::size_t> order(softmax ? data.train.trials.size() : data.train.count());
  std::iota(order.begin(), order.end(), 0);
  Rng rng(c.seed ^ 0x73747265616dULL);
  const std::int64_t warmup = dc.window - 1;
  Checkpoint keeper;
  TrainReport& rep = keeper.rep;
  std::optional<intent::Network>& best = keeper.best;
  ProgressBar bar("train (streaming)", static_cast<std::size_t>(c.epochs), "epochs", c.progress);
  const auto per_batch = static_cast<std::size_t>(c.stream_batch);
  for (int epoch = 1; epoch <= c.epochs; ++epoch) {
    net->train();
    for (std::size_t i = order.size() - 1; i > 0; --i)
      std::swap(order[i], order[static_cast<std::size_t>(rng.index(static_cast<int>(i + 1)))]);
    double total = 0, labelled = 0;
    for (std::size_t i = 0; i < order.size();) {
      std::size_t count = 0;
      SeqBatch b;
      torch::Tensor index, target;
      if (softmax) {  // trials until the batch holds stream_batch sequences
        std::size_t rows = 0;
        while (i + count < order.size() && (count == 0 || rows + data.train.trialSize(order[i + count]) <= per_batch))
          rows += data.train.trialSize(order[i + count++]);
        const std::vector<std::size_t> ids = trialSequences(data.train, order, i, count);
        b = seqBatch(data.train, ids, 0, ids.size(), data.mean, data.stddev, warmup);
        std::tie(index, target) = trialTargets(data.train, order, i, count, b);
      } else {
        count = std::min(per_batch, order.size() - i);
        b = seqBatch(data.train, order, i, count, data.mean, data.stddev, warmup);
      }
      i += count;
      torch::optional<NetImpl::State> s1, s2;
      for (std::int64_t t = 0; t < b.steps; t += c.tbptt) {
        const std::int64_t len = std::min<std::int64_t>(c.tbptt, b.steps - t);
        const auto logits = net->forwardSteps(b.x.narrow(1, t, len), s1, s2);
        torch::Tensor loss;
        double n = 0;
        if (softmax) {
          const auto tg = target.narrow(1, t, len);
          n = tg.ne(kIgnore).sum().item<double>();
          if (n > 0) loss = groupCrossEntropy(logits, index, tg).first / n;
        } else {
          const auto m = b.mask.narrow(1, t, len);
          n = m.sum().item<double>();
          if (n > 0)
            loss = (torch::binary_cross_entropy_with_logits(logits, b.y.narrow(1, t, len), {}, {}, torch::Reduction::None) * m)
                       .sum() /
                   n;
        }
        if (n > 0) {
          opt.zero_grad();
          loss.backward();
          opt.step();
          total += loss.item<double>() * n;
          labelled += n;
        }
        // The state goes on to the next chunk; its gradient does not (truncated BPTT).
        s1 = NetImpl::State{std::get<0>(*s1).detach(), std::get<1>(*s1).detach()};
        s2 = NetImpl::State{std::get<0>(*s2).detach(), std::get<1>(*s2).detach()};
      }
    }
    const double train_loss = total / std::max(labelled, 1.0);
    const auto [val_loss, val_acc] = softmax ? evaluateTrialGroups(net, data.validation, data.mean, data.stddev, warmup)
                                             : evaluateSequences(net, data.validation, data.mean, data.stddev, warmup);
    if (keeper.epoch(
            epoch, train_loss, val_loss, val_acc, [&] { return exportNetwork(net, true, c.objective); }, bar, c.patience))
      break;
  }
  bar.finish();
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  intent::IntentModel m = assemble(std::move(*best), dc, data.mean, data.stddev, rep,
                                   {{"trainer", "intentguide train --streaming (LibTorch " TORCH_VERSION ", truncated BPTT)"},
                                    {"seed", fmt::format("{}", c.seed)},
                                    {"tbptt", fmt::format("{}", c.tbptt)},
                                    {"train_trials", fmt::format("{}", data.train_trials.size())},
                                    {"validation_trials", fmt::format("{}", data.validation_trials.size())},
                                    {"train_sequences", fmt::format("{}", data.train.count())}});
  m.streaming = true;
  if (c.objective == Objective::Softmax) m.scores = intent::IntentModel::Scores::Softmax;
  m.provenance.emplace_back("objective", c.objective == Objective::Softmax ? "softmax" : "independent");
  if (report) *report = rep;
  return m;
}

intent::IntentModel train(const Dataset& data, const DatasetConfig& dc, const TrainConfig& c, TrainReport* report) {
  configureTorch();
  torch::manual_seed(c.seed);
  const auto t0 = std::chrono::steady_clock::now();
  Net net(2, c.lstm1, c.lstm2, c.dense, c.dropout);
  torch::optim::Adam opt(net->parameters(), torch::optim::AdamOptions(c.learning_rate));
  const torch::Tensor mean = torch::tensor({data.mean[0], data.mean[1]});
  const torch::Tensor sd = torch::tensor({data.stddev[0], data.stddev[1]});
  const int w = data.train.window;
  const auto n = static_cast<std::int64_t>(data.train.count());
  std::vector<std::int64_t> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  Rng rng(c.seed ^ 0x7472616eULL);
  std::vector<float> bx(static_cast<std::size_t>(c.batch) * static_cast<std::size_t>(w) * 2),
      by(static_cast<std::size_t>(c.batch));
  const bool softmax = c.objective == Objective::Softmax;
  std::vector<std::size_t> groups(data.train.groups.size());  // softmax: batches of whole groups
  std::iota(groups.begin(), groups.end(), 0);
  Checkpoint keeper;
  TrainReport& rep = keeper.rep;
  std::optional<intent::Network>& best = keeper.best;
  ProgressBar bar("train", static_cast<std::size_t>(c.epochs), "epochs", c.progress);
  for (int epoch = 1; epoch <= c.epochs; ++epoch) {
    net->train();
    double total = 0;
    if (softmax) {
      for (std::size_t i = groups.size() - 1; i > 0; --i)
        std::swap(groups[i], groups[static_cast<std::size_t>(rng.index(static_cast<int>(i + 1)))]);
      for (std::size_t i = 0; i < groups.size();) {
        std::size_t count = 0, windows = 0;
        while (i + count < groups.size() &&
               (count == 0 || windows + data.train.groupSize(groups[i + count]) <= static_cast<std::size_t>(c.batch)))
          windows += data.train.groupSize(groups[i + count++]);
        const GroupBatch b = groupBatch(data.train, groups, i, count, mean, sd);
        i += count;
        opt.zero_grad();
        auto loss = groupCrossEntropy(net->forward(b.x), b.index, b.target).first / static_cast<double>(count);
        loss.backward();
        opt.step();
        total += loss.item<double>() * static_cast<double>(count);
      }
      total /= static_cast<double>(std::max<std::size_t>(groups.size(), 1));  // mean per group
    } else {
      for (std::size_t i = order.size() - 1; i > 0; --i)
        std::swap(order[i], order[static_cast<std::size_t>(rng.index(static_cast<int>(i + 1)))]);
      for (std::int64_t i = 0; i < n; i += c.batch) {
        const std::int64_t b = std::min<std::int64_t>(c.batch, n - i);
        for (std::int64_t j = 0; j < b; ++j) {
          const auto src = static_cast<std::size_t>(order[static_cast<std::size_t>(i + j)]);
          std::copy_n(data.train.x.data() + src * static_cast<std::size_t>(w) * 2, static_cast<std::size_t>(w) * 2,
                      bx.data() + static_cast<std::size_t>(j) * static_cast<std::size_t>(w) * 2);
          by[static_cast<std::size_t>(j)] = data.train.y[src];
        }
        auto x = torch::from_blob(bx.data(), {b, w, 2}).sub(mean).div(sd);
        auto y = torch::from_blob(by.data(), {b});
        opt.zero_grad();
        auto loss = torch::binary_cross_entropy_with_logits(net->forward(x), y);
        loss.backward();
        opt.step();
        total += loss.item<double>() * static_cast<double>(b);
      }
      total /= static_cast<double>(n);  // mean per window
    }
    const double train_loss = total;
    const auto [val_loss, val_acc] =
        softmax ? evaluateGroups(net, data.validation, mean, sd) : evaluate(net, data.validation, mean, sd, 1024);
    if (keeper.epoch(
            epoch, train_loss, val_loss, val_acc, [&] { return exportNetwork(net, false, c.objective); }, bar, c.patience))
      break;
  }
  bar.finish();
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  intent::IntentModel m = assemble(std::move(*best), dc, data.mean, data.stddev, rep,
                                   {{"trainer", "intentguide train (LibTorch " TORCH_VERSION ")"},
                                    {"seed", fmt::format("{}", c.seed)},
                                    {"train_trials", fmt::format("{}", data.train_trials.size())},
                                    {"validation_trials", fmt::format("{}", data.validation_trials.size())},
                                    {"train_windows", fmt::format("{}", data.train.count())}});
  if (c.objective == Objective::Softmax) m.scores = intent::IntentModel::Scores::Softmax;
  m.provenance.emplace_back("objective", c.objective == Objective::Softmax ? "softmax" : "independent");
  if (report) *report = rep;
  return m;
}

namespace {

struct TrajectronNetImpl : torch::nn::Module {
  torch::nn::LSTM lstm{nullptr};
  torch::nn::Linear f1{nullptr}, f2{nullptr};
  TrajectronNetImpl(int units, int dense, int outputs) {
    lstm = register_module("lstm",
                           torch::nn::LSTM(torch::nn::LSTMOptions(intent::kTrajectronStateFeatures, units).batch_first(true)));
    f1 = register_module("f1", torch::nn::Linear(units, dense));
    f2 = register_module("f2", torch::nn::Linear(dense, outputs));
  }
  torch::Tensor forward(const torch::Tensor& x) {
    auto y = std::get<0>(lstm->forward(x));
    y = y.select(1, y.size(1) - 1);
    return f2->forward(torch::relu(f1->forward(y)));
  }
};
TORCH_MODULE(TrajectronNet);

// Summed negative log-likelihood of the targets y [B][3] under the mixtures out [B][K·7].
torch::Tensor mixtureNll(const torch::Tensor& out, const torch::Tensor& y, int components) {
  const auto o = out.view({out.size(0), components, intent::kTrajectronComponentOutputs});
  const auto log_pi = torch::log_softmax(o.select(2, 0), 1);
  const auto mu = o.narrow(2, 1, 3);
  const auto ls = o.narrow(2, 4, 3).clamp(intent::kTrajectronLogSigmaMin, intent::kTrajectronLogSigmaMax);
  const auto e = (y.unsqueeze(1) - mu) * torch::exp(-ls);
  const auto log_n = (-0.5 * e * e - ls).sum(2) - 1.5 * std::log(2 * M_PI);
  return -torch::logsumexp(log_pi + log_n, 1).sum();
}

// Their augmentation: each example turned about the vertical by its own random angle, its
// history (positions, velocities, accelerations) and its target alike. x [B][H][9], y [B][3].
std::pair<torch::Tensor, torch::Tensor> turnedAboutZ(const torch::Tensor& x, const torch::Tensor& y, at::Generator& gen) {
  const auto theta = torch::rand({x.size(0)}, gen) * (2 * M_PI);
  const auto c = torch::cos(theta), s = torch::sin(theta);
  const auto turn = [&](const torch::Tensor& v) {  // v [B][..][3]: rotate components 0, 1
    auto shape = std::vector<std::int64_t>(static_cast<std::size_t>(v.dim()), 1);
    shape[0] = v.size(0);
    const auto cc = c.view(shape), ss = s.view(shape);
    const auto vx = v.narrow(-1, 0, 1), vy = v.narrow(-1, 1, 1);
    return torch::cat({cc * vx - ss * vy, ss * vx + cc * vy, v.narrow(-1, 2, 1)}, -1);
  };
  const auto g = x.view({x.size(0), x.size(1), 3, 3});
  return {turn(g).view_as(x), turn(y)};
}

}  // namespace

intent::TrajectronModel trainTrajectron(const std::vector<const Trial*>& trials, const intent::TrajectronConfig& config,
                                        const TrajectronTrainConfig& c, TrainReport* report) {
  configureTorch();
  torch::manual_seed(c.seed);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<float> xt, yt, xv, yv;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const bool validation = i % 5 == 4;
    intent::trajectronExamples(*trials[i], config, c.stride_s, validation ? xv : xt, validation ? yv : yt);
  }
  const auto count = [](const std::vector<float>& y) { return static_cast<std::int64_t>(y.size() / 3); };
  if (count(yt) < 20 || count(yv) < 1)
    throw std::invalid_argument(fmt::format("trainTrajectron: {} training and {} validation examples from {} trials; too few",
                                            count(yt), count(yv), trials.size()));
  const std::int64_t H = config.history, F = intent::kTrajectronStateFeatures;
  const auto X = torch::from_blob(xt.data(), {count(yt), H, F}).clone(), Y = torch::from_blob(yt.data(), {count(yt), 3}).clone();
  const auto XV = torch::from_blob(xv.data(), {count(yv), H, F}).clone(),
             YV = torch::from_blob(yv.data(), {count(yv), 3}).clone();
  TrajectronNet net(c.units, c.dense, config.components * intent::kTrajectronComponentOutputs);
  torch::optim::Adam opt(net->parameters(), torch::optim::AdamOptions(c.learning_rate));
  const auto snapshot = [&] {
    return intent::Network(static_cast<int>(F), {exportLstm(net->lstm, false), exportDense(net->f1, Activation::Relu),
                                                 exportDense(net->f2, Activation::Linear)});
  };
  Checkpoint keeper;
  keeper.accuracy = false;
  ProgressBar bar("train trajectron", static_cast<std::size_t>(c.epochs), "epochs", c.progress);
  auto gen = at::detail::createCPUGenerator(c.seed);
  for (int epoch = 1; epoch <= c.epochs; ++epoch) {
    net->train();
    const auto order = torch::randperm(X.size(0), gen, torch::kLong);
    double total = 0;
    for (std::int64_t i = 0; i < X.size(0); i += c.batch) {
      const auto idx = order.narrow(0, i, std::min<std::int64_t>(c.batch, X.size(0) - i));
      const auto [xb, yb] = turnedAboutZ(X.index_select(0, idx), Y.index_select(0, idx), gen);
      const auto loss = mixtureNll(net->forward(xb), yb, config.components);
      opt.zero_grad();
      (loss / static_cast<double>(idx.size(0))).backward();
      torch::nn::utils::clip_grad_norm_(net->parameters(), 1.0);  // their grad_clip
      opt.step();
      total += loss.item<double>();
    }
    double val = 0;
    {
      torch::NoGradGuard ng;
      net->eval();
      val = mixtureNll(net->forward(XV), YV, config.components).item<double>() / static_cast<double>(XV.size(0));
    }
    if (keeper.epoch(epoch, total / static_cast<double>(X.size(0)), val, 0.0, snapshot, bar, c.patience)) break;
  }
  bar.finish();
  keeper.rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (report) *report = keeper.rep;
  return {std::make_shared<const intent::Network>(std::move(*keeper.best)),
          config,
          {{"trainer", "intentguide train --trajectron (LibTorch " TORCH_VERSION ", mixture NLL, rotations about z)"},
           {"seed", fmt::format("{}", c.seed)},
           {"train_examples", fmt::format("{}", count(yt))},
           {"validation_examples", fmt::format("{}", count(yv))},
           {"best_epoch", fmt::format("{}", keeper.rep.best_epoch)},
           {"epochs_run", fmt::format("{}", keeper.rep.epochs_run)},
           {"best_val_nll", fmt::format("{:.6f}", keeper.rep.best_val_loss)}}};
}

struct TorchReference::Impl {
  Net net;
};

TorchReference::TorchReference(const intent::Network& network) : impl_(new Impl{netFrom(network)}) { configureTorch(); }
TorchReference::~TorchReference() { delete impl_; }

void TorchReference::forward(const float* x, int batch, int window, float* out) {
  torch::NoGradGuard ng;
  const int f = static_cast<int>(impl_->net->l1->named_parameters()["weight_ih_l0"].size(1));
  auto y = torch::sigmoid(impl_->net->forward(torch::from_blob(const_cast<float*>(x), {batch, window, f})));
  std::copy_n(y.data_ptr<float>(), batch, out);
}

std::vector<float> torchForward(const intent::Network& network, const float* x, int batch, int window) {
  TorchReference ref(network);
  std::vector<float> out(static_cast<std::size_t>(batch));
  ref.forward(x, batch, window, out.data());
  return out;
}

}  // namespace intentguide::training
