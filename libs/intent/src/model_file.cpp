#include "intentguide/intent/model_file.hpp"

#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "intentguide/core/error.hpp"
#include "intentguide/core/file_io.hpp"
#include "json_number.hpp"

namespace intentguide::intent {
namespace {

using nlohmann::ordered_json;
using Provenance = std::vector<std::pair<std::string, std::string>>;
constexpr const char* kMagic = "intentguide-model 1";
static_assert(std::endian::native == std::endian::little, "model payload is little-endian float32");

std::uint64_t fnv1a64(const char* data, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 0x100000001b3ULL;
  }
  return h;
}

void append(std::string& out, const std::vector<float>& v) {
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
}

}  // namespace

namespace {

// The architecture's JSON and the weights' bytes, layer by layer.
std::pair<ordered_json, std::string> serialiseNetwork(const Network& net) {
  ordered_json arch;
  arch["input"] = net.inputSize();
  arch["layers"] = ordered_json::array();
  std::string payload;
  for (const auto& layer : net.layers()) {
    if (const auto* l = std::get_if<LstmLayer>(&layer)) {
      arch["layers"].push_back({{"type", "lstm"},
                                {"input", l->input},
                                {"units", l->units},
                                {"activation", toString(l->activation)},
                                {"recurrent_activation", toString(l->recurrent_activation)},
                                {"return_sequences", l->return_sequences}});
      append(payload, l->kernel);
      append(payload, l->recurrent);
      append(payload, l->bias);
    } else if (const auto* d = std::get_if<DenseLayer>(&layer)) {
      arch["layers"].push_back(
          {{"type", "dense"}, {"input", d->input}, {"units", d->units}, {"activation", toString(d->activation)}});
      append(payload, d->kernel);
      append(payload, d->bias);
    } else {
      arch["layers"].push_back({{"type", "activation"}, {"activation", toString(std::get<ActivationLayer>(layer).activation)}});
    }
  }
  return {arch, payload};
}

// The file: magic line, header (`fields` then provenance and the payload's size and checksum), payload.
std::string container(const Network& net, ordered_json fields, const Provenance& provenance) {
  auto [arch, payload] = serialiseNetwork(net);
  ordered_json j;
  j["format"] = "intentguide-model";
  j["version"] = 1;
  j["architecture"] = arch;
  for (auto& [k, v] : fields.items()) j[k] = v;
  ordered_json prov = ordered_json::object();
  for (const auto& [k, v] : provenance) prov[k] = v;
  j["provenance"] = prov;
  j["payload"] = {{"floats", payload.size() / sizeof(float)},
                  {"fnv1a64", fmt::format("{:016x}", fnv1a64(payload.data(), payload.size()))}};
  return std::string(kMagic) + "\n" + j.dump() + "\n" + payload;
}

}  // namespace

std::string serialiseModel(const IntentModel& m) {
  if (!m.network) throw std::invalid_argument("serialiseModel: no network");
  ordered_json j;
  j["window"] = m.window;
  if (m.streaming) j["streaming"] = true;
  if (m.scores == IntentModel::Scores::Softmax) j["scores"] = "softmax";
  j["rate_hz"] = m.rate;
  j["feature_mode"] = features::toString(m.feature_mode);
  j["normalisation"] = {{"mean", {m.mean[0], m.mean[1]}}, {"std", {m.stddev[0], m.stddev[1]}}};
  return container(*m.network, j, m.provenance);
}

std::string serialiseTrajectron(const TrajectronModel& m) {
  if (!m.network) throw std::invalid_argument("serialiseTrajectron: no network");
  const TrajectronConfig& c = m.config;
  ordered_json j;
  j["kind"] = "trajectron";
  j["trajectron"] = {{"dt_s", c.dt},
                     {"history", c.history},
                     {"components", c.components},
                     {"position_scale_m", c.position_scale},
                     {"velocity_scale_m_s", c.velocity_scale},
                     {"acceleration_scale_m_s2", c.acceleration_scale},
                     {"endpoint_scale_m", c.endpoint_scale},
                     {"goal_window_m", c.goal_window},
                     {"min_history_s", c.min_history}};
  return container(*m.network, j, m.provenance);
}

namespace {

// What every model file holds: the header (validated against `known` keys), the network, the provenance.
struct Container {
  ordered_json header;
  std::shared_ptr<const Network> network;
  Provenance provenance;
};

Container parseContainer(const std::string& bytes, const std::string& source, const std::set<std::string>& known) {
  const std::size_t nl1 = bytes.find('\n');
  if (nl1 == std::string::npos || bytes.compare(0, nl1, kMagic) != 0) {
    if (bytes.rfind("intentguide-model ", 0) == 0)
      throw InputError(source, 1, "",
                       fmt::format("unsupported model format '{}' (this build reads '{}')",
                                   bytes.substr(0, std::min<std::size_t>(nl1, 40)), kMagic));
    throw InputError(source, 1, "", std::string("not an intentguide model file (expected first line '") + kMagic + "')");
  }
  const std::size_t nl2 = bytes.find('\n', nl1 + 1);
  if (nl2 == std::string::npos) throw InputError(source, 2, "", "truncated: header line incomplete");
  ordered_json j;
  try {
    j = ordered_json::parse(bytes.begin() + static_cast<std::ptrdiff_t>(nl1 + 1),
                            bytes.begin() + static_cast<std::ptrdiff_t>(nl2));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, 2, "", std::string("corrupted header: ") + e.what());
  }
  auto fail = [&](const std::string& key, const std::string& msg) { return InputError(source, 2, key, msg, "key"); };
  if (!j.is_object()) throw fail("", "header is not a JSON object");
  for (const auto& [k, v] : j.items())
    if (!known.count(k) && k != "format" && k != "version" && k != "architecture" && k != "provenance" && k != "payload")
      throw fail(k, "unknown key");
  try {
    if (j.at("format") != "intentguide-model" || j.at("version") != 1) throw fail("version", "unsupported format or version");
    const auto floats_field = detail::integerIn(j.at("payload").at("floats"), 0, static_cast<std::int64_t>(bytes.size()));
    if (!floats_field) throw fail("payload", fmt::format("'floats' must be an integer in [0, {}]", bytes.size()));
    const auto floats = static_cast<std::size_t>(*floats_field);
    const std::string sum = j.at("payload").at("fnv1a64").get<std::string>();
    const std::size_t have = bytes.size() - (nl2 + 1);
    if (have != floats * sizeof(float))
      throw InputError(source, 0, "",
                       fmt::format("truncated or padded: payload has {} bytes, header says {}", have, floats * sizeof(float)));
    const char* payload = bytes.data() + nl2 + 1;
    if (fmt::format("{:016x}", fnv1a64(payload, have)) != sum)
      throw InputError(source, 0, "", "corrupted: payload checksum mismatch");
    std::size_t at = 0;
    auto take = [&](std::size_t n, const char* what) {
      if (at + n > floats) throw fail("architecture", fmt::format("payload too small for {}", what));
      std::vector<float> v(n);
      std::memcpy(v.data(), payload + at * sizeof(float), n * sizeof(float));
      at += n;
      for (float x : v)
        if (!std::isfinite(x)) throw InputError(source, 0, "", fmt::format("non-finite weight in {}", what));
      return v;
    };
    const auto& arch = j.at("architecture");
    const auto size = [&](const ordered_json& v, const std::string& what) {  // a layer's input or units
      const auto n = detail::integerIn(v, 1, 100000);
      if (!n) throw fail("architecture", what + " must be an integer in [1, 100000]");
      return static_cast<int>(*n);
    };
    std::vector<Layer> layers;
    for (const auto& l : arch.at("layers")) {
      const std::string type = l.at("type").get<std::string>();
      if (type == "lstm") {
        LstmLayer x;
        x.input = size(l.at("input"), "LSTM input");
        x.units = size(l.at("units"), "LSTM units");
        x.activation = activationFromString(l.at("activation").get<std::string>());
        x.recurrent_activation = activationFromString(l.at("recurrent_activation").get<std::string>());
        x.return_sequences = l.at("return_sequences").get<bool>();
        const auto g = 4 * static_cast<std::size_t>(x.units);
        x.kernel = take(static_cast<std::size_t>(x.input) * g, "LSTM kernel");
        x.recurrent = take(static_cast<std::size_t>(x.units) * g, "LSTM recurrent kernel");
        x.bias = take(g, "LSTM bias");
        layers.emplace_back(std::move(x));
      } else if (type == "dense") {
        DenseLayer x;
        x.input = size(l.at("input"), "Dense input");
        x.units = size(l.at("units"), "Dense units");
        x.activation = activationFromString(l.at("activation").get<std::string>());
        x.kernel = take(static_cast<std::size_t>(x.input) * static_cast<std::size_t>(x.units), "Dense kernel");
        x.bias = take(static_cast<std::size_t>(x.units), "Dense bias");
        layers.emplace_back(std::move(x));
      } else if (type == "activation") {
        layers.emplace_back(ActivationLayer{activationFromString(l.at("activation").get<std::string>())});
      } else {
        throw fail("architecture", "unknown layer type '" + type + "'");
      }
    }
    if (at != floats) throw fail("payload", fmt::format("payload holds {} floats, the architecture uses {}", floats, at));
    Container c{j, std::make_shared<const Network>(size(arch.at("input"), "input"), std::move(layers)), {}};
    for (const auto& [k, v] : j.at("provenance").items())
      c.provenance.emplace_back(k, v.is_string() ? v.get<std::string>() : v.dump());
    return c;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, 2, "", std::string("malformed header: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(source, 2, "architecture", e.what(), "key");
  }
}

// The keys either kind may have besides the container's; each reader refuses the other's.
const std::set<std::string>& headerKeys() {
  static const std::set<std::string> keys{"window",    "rate_hz", "feature_mode", "normalisation",
                                          "streaming", "scores",  "kind",         "trajectron"};
  return keys;
}

bool isTrajectron(const ordered_json& header) { return header.contains("kind") && header["kind"] == "trajectron"; }

}  // namespace

IntentModel parseModel(const std::string& bytes, const std::string& source) {
  Container c = parseContainer(bytes, source, headerKeys());
  const ordered_json& j = c.header;
  auto fail = [&](const std::string& key, const std::string& msg) { return InputError(source, 2, key, msg, "key"); };
  if (j.contains("kind"))
    throw fail("kind", isTrajectron(j)
                           ? "a Robot Trajectron-style model, not an LSTM intent model (pass it as --trajectron-model)"
                           : "unknown model kind");
  if (j.contains("trajectron")) throw fail("trajectron", "unknown key");
  try {
    IntentModel m;
    m.network = std::move(c.network);
    const auto window = detail::integerIn(j.at("window"), 1, 100000);
    if (!window) throw fail("window", "must be an integer in [1, 100000]");
    m.window = static_cast<int>(*window);
    m.streaming = j.value("streaming", false);
    const std::string scores = j.value("scores", std::string("independent"));
    if (scores != "independent" && scores != "softmax") throw fail("scores", "must be \"independent\" or \"softmax\"");
    m.scores = scores == "softmax" ? IntentModel::Scores::Softmax : IntentModel::Scores::Independent;
    m.rate = j.at("rate_hz").get<double>();
    if (!(m.rate > 0.0) || !std::isfinite(m.rate)) throw fail("rate_hz", "must be positive");
    m.feature_mode = features::featureModeFromString(j.at("feature_mode").get<std::string>());
    const auto& norm = j.at("normalisation");
    for (int i = 0; i < 2; ++i) {
      const auto mean = detail::finiteFloat(norm.at("mean").at(static_cast<std::size_t>(i)));
      const auto sd = detail::finiteFloat(norm.at("std").at(static_cast<std::size_t>(i)));
      if (!mean || !sd || !(*sd > 0.0f)) throw fail("normalisation", "std must be > 0 and mean finite (float range)");
      m.mean[static_cast<std::size_t>(i)] = *mean;
      m.stddev[static_cast<std::size_t>(i)] = *sd;
    }
    m.provenance = std::move(c.provenance);
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, 2, "", std::string("malformed header: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(source, 2, "architecture", e.what(), "key");
  }
}

TrajectronModel parseTrajectron(const std::string& bytes, const std::string& source) {
  Container c = parseContainer(bytes, source, headerKeys());
  const ordered_json& j = c.header;
  auto fail = [&](const std::string& key, const std::string& msg) { return InputError(source, 2, key, msg, "key"); };
  if (!isTrajectron(j))
    throw fail("kind", j.contains("kind") ? "unknown model kind"
                                          : "an LSTM intent model, not a Robot Trajectron-style one (train one with "
                                            "`intentguide train --trajectron`)");
  for (const char* lstm_only : {"window", "rate_hz", "feature_mode", "normalisation", "streaming", "scores"})
    if (j.contains(lstm_only)) throw fail(lstm_only, "unknown key");
  try {
    const auto& t = j.at("trajectron");
    for (const auto& [k, v] : t.items())
      if (k != "dt_s" && k != "history" && k != "components" && k != "position_scale_m" && k != "velocity_scale_m_s" &&
          k != "acceleration_scale_m_s2" && k != "endpoint_scale_m" && k != "goal_window_m" && k != "min_history_s")
        throw fail("trajectron." + k, "unknown key");
    TrajectronModel m;
    TrajectronConfig& cfg = m.config;
    const auto positive = [&](const char* key, double hi) {
      const double v = t.at(key).get<double>();
      if (!(v > 0) || !(v <= hi)) throw fail(std::string("trajectron.") + key, fmt::format("must be in (0, {:g}]", hi));
      return v;
    };
    cfg.dt = positive("dt_s", 10);
    cfg.position_scale = positive("position_scale_m", 100);
    cfg.velocity_scale = positive("velocity_scale_m_s", 100);
    cfg.acceleration_scale = positive("acceleration_scale_m_s2", 1000);
    cfg.endpoint_scale = positive("endpoint_scale_m", 100);
    const auto history = detail::integerIn(t.at("history"), 1, 1000);
    const auto components = detail::integerIn(t.at("components"), 1, 64);
    if (!history) throw fail("trajectron.history", "must be an integer in [1, 1000]");
    if (!components) throw fail("trajectron.components", "must be an integer in [1, 64]");
    cfg.history = static_cast<int>(*history);
    cfg.components = static_cast<int>(*components);
    cfg.goal_window = t.at("goal_window_m").get<double>();
    cfg.min_history = t.at("min_history_s").get<double>();
    if (!(cfg.goal_window >= 0 && cfg.goal_window <= 10)) throw fail("trajectron.goal_window_m", "must be in [0, 10]");
    if (!(cfg.min_history >= 0 && cfg.min_history <= 100)) throw fail("trajectron.min_history_s", "must be in [0, 100]");
    m.network = std::move(c.network);
    m.provenance = std::move(c.provenance);
    checkTrajectron(m);
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, 2, "trajectron", std::string("malformed: ") + e.what(), "key");
  } catch (const std::invalid_argument& e) {
    throw InputError(source, 2, "architecture", e.what(), "key");
  }
}

void saveModel(const std::string& path, const IntentModel& model, bool overwrite) {
  writeFileAtomically(path, serialiseModel(model), overwrite);
}

IntentModel loadModel(const std::string& path) { return parseModel(readWholeFile(path), path); }

void saveTrajectron(const std::string& path, const TrajectronModel& model, bool overwrite) {
  writeFileAtomically(path, serialiseTrajectron(model), overwrite);
}

TrajectronModel loadTrajectron(const std::string& path) { return parseTrajectron(readWholeFile(path), path); }

}  // namespace intentguide::intent
