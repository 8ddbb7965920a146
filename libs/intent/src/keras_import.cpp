#include "intentguide/intent/keras_import.hpp"

#include <H5Cpp.h>
#include <fmt/format.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <new>
#include <nlohmann/json.hpp>
#include <system_error>

#include "intentguide/core/error.hpp"
#include "json_number.hpp"

namespace intentguide::intent {
namespace {

using nlohmann::json;

IntentModel importInProcess(const std::string& path, const KerasImportOptions& options);

std::string readStringAttribute(const H5::H5Object& obj, const std::string& name) {
  H5::Attribute a = obj.openAttribute(name);
  H5::StrType t = a.getStrType();
  std::string s;
  a.read(t, s);
  return s;
}

std::vector<std::string> readStringArrayAttribute(const H5::H5Object& obj, const std::string& name) {
  H5::Attribute a = obj.openAttribute(name);
  const auto n = static_cast<std::size_t>(a.getSpace().getSimpleExtentNpoints());
  std::vector<std::string> out;
  if (n == 0) return out;
  H5::DataType dt = a.getDataType();
  if (dt.getClass() != H5T_STRING) throw std::runtime_error("attribute '" + name + "' is not a string array");
  H5::StrType st = a.getStrType();
  if (st.isVariableStr()) {
    std::vector<char*> ptrs(n);
    a.read(st, ptrs.data());
    for (char* p : ptrs) {
      out.emplace_back(p ? p : "");
      std::free(p);
    }
    return out;
  }
  const std::size_t len = st.getSize();
  std::vector<char> buf(n * len);
  a.read(st, buf.data());
  for (std::size_t i = 0; i < n; ++i) {
    std::string s(buf.data() + i * len, len);
    s.erase(s.find_last_not_of('\0') + 1);
    out.push_back(s);
  }
  return out;
}

std::vector<float> readDataset(const H5::Group& g, const std::string& path, std::vector<hsize_t>& dims) {
  H5::DataSet ds = g.openDataSet(path);
  H5::DataSpace sp = ds.getSpace();
  dims.assign(static_cast<std::size_t>(sp.getSimpleExtentNdims()), 0);
  sp.getSimpleExtentDims(dims.data());
  std::vector<float> v(static_cast<std::size_t>(sp.getSimpleExtentNpoints()));
  ds.read(v.data(), H5::PredType::NATIVE_FLOAT);
  return v;
}

// Bytes of address space this process has mapped now (VmSize), 0 when unknown.
std::size_t mappedBytes() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmSize:") {
      std::size_t kb = 0;
      status >> kb;
      return kb * 1024;
    }
    status.ignore(4096, '\n');
  }
  return 0;
}

void writeAll(int fd, const std::string& bytes) noexcept {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return;
    done += static_cast<std::size_t>(w);
  }
}

// The child's answer: 'M' + model file bytes, or 'E' + file \0 line \0 column \0 label \0 message,
// or 'O' (out of memory).
std::string childAnswer(const std::string& path, const KerasImportOptions& options) {
  try {
    std::string a(1, 'M');
    a += serialiseModel(importInProcess(path, options));
    return a;
  } catch (const InputError& e) {
    std::string a = "E";
    for (const std::string& part : {e.file(), std::to_string(e.line()), e.column(), e.label(), e.message()}) {
      a += part;
      a += '\0';
    }
    return a;
  } catch (const std::bad_alloc&) {
    return "O";
  } catch (const std::exception& e) {
    return std::string("E") + path + '\0' + "0" + '\0' + '\0' + "column" + '\0' + e.what() + '\0';
  }
}

IntentModel importBounded(const std::string& path, const KerasImportOptions& options) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("import-keras: pipe: " + std::generic_category().message(errno));
  const std::size_t limit = options.memory_limit_mb * 1024 * 1024;
  const std::size_t base = mappedBytes();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error("import-keras: fork: " + std::generic_category().message(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    rlimit as{};
    if (::getrlimit(RLIMIT_AS, &as) == 0 && base > 0) {
      const rlim_t want = base + limit;
      if (as.rlim_cur == RLIM_INFINITY || want < as.rlim_cur) as.rlim_cur = want;
      ::setrlimit(RLIMIT_AS, &as);
    }
    ::alarm(static_cast<unsigned>(std::max(1.0, std::ceil(options.time_limit_s))));
    writeAll(fds[1], childAnswer(path, options));
    ::close(fds[1]);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string answer;
  char buf[65536];
  for (;;) {
    const ssize_t r = ::read(fds[0], buf, sizeof buf);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    answer.append(buf, static_cast<std::size_t>(r));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const std::string bounds = fmt::format("(bounds: {} MiB of memory, {:g} s)", options.memory_limit_mb, options.time_limit_s);
  if (WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM)
    throw InputError(path, 0, "",
                     "the import took longer than its time limit " + bounds + "; the file is not a sane Keras model");
  if (answer.empty() || answer[0] == 'O' || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw InputError(
        path, 0, "",
        "the import ran out of its memory limit " + bounds + " inside HDF5: sizes in the file are not those of a Keras model");
  if (answer[0] == 'M') return parseModel(answer.substr(1), path);
  std::vector<std::string> parts;
  std::size_t at = 1;
  while (parts.size() < 5) {
    const std::size_t end = answer.find('\0', at);
    if (end == std::string::npos) break;
    parts.push_back(answer.substr(at, end - at));
    at = end + 1;
  }
  if (parts.size() != 5) throw InputError(path, 0, "", "the import failed without a message");
  // HDF5 reports a failed allocation as a failed call: say that the bound may be why.
  const bool hdf5 = parts[4].starts_with("HDF5 error");
  throw InputError(parts[0], static_cast<std::size_t>(std::stoul(parts[1])), parts[2],
                   hdf5 ? parts[4] + " " + bounds + "; a size in the file beyond the memory bound fails like this" : parts[4],
                   parts[3]);
}

// Lowers this process's soft address-space limit to the mapped size + `extra` bytes for its
// lifetime (the soft limit may be raised back up to the hard one by any process).
class AddressSpaceLimit {
 public:
  explicit AddressSpaceLimit(std::size_t extra) {
    const std::size_t base = mappedBytes();
    if (base == 0 || ::getrlimit(RLIMIT_AS, &saved_) != 0) return;
    rlimit lower = saved_;
    const rlim_t want = base + extra;
    if (lower.rlim_cur != RLIM_INFINITY && lower.rlim_cur <= want) return;
    lower.rlim_cur = want;
    active_ = ::setrlimit(RLIMIT_AS, &lower) == 0;
  }
  ~AddressSpaceLimit() {
    if (active_) ::setrlimit(RLIMIT_AS, &saved_);
  }
  AddressSpaceLimit(const AddressSpaceLimit&) = delete;
  AddressSpaceLimit& operator=(const AddressSpaceLimit&) = delete;

 private:
  rlimit saved_{};
  bool active_{false};
};

}  // namespace

IntentModel importKeras(const std::string& path, const KerasImportOptions& options) {
  if (options.memory_limit_mb == 0) return importInProcess(path, options);
  if (options.isolation == KerasIsolation::ChildProcess && options.time_limit_s > 0) return importBounded(path, options);
  try {
    const AddressSpaceLimit limit(options.memory_limit_mb * 1024 * 1024);
    return importInProcess(path, options);
  } catch (const InputError& e) {
    if (!e.message().starts_with("HDF5 error")) throw;
    throw InputError(e.file(), e.line(), e.column(),
                     e.message() + fmt::format(" (bound: {} MiB of memory); a size in the file beyond the bound fails like this",
                                               options.memory_limit_mb),
                     e.label());
  } catch (const std::bad_alloc&) {
    throw InputError(path, 0, "", fmt::format("the import ran out of its memory limit ({} MiB)", options.memory_limit_mb));
  }
}

namespace {

IntentModel importInProcess(const std::string& path, const KerasImportOptions& options) {
  H5::Exception::dontPrint();
  if (!std::filesystem::is_regular_file(path)) throw InputError(path, 0, "", "no such file");
  std::string layer_name;  // for messages
  try {
    if (!H5::H5File::isHdf5(path)) throw InputError(path, 0, "", "not an HDF5 file (expected a Keras .h5 model)");
    H5::H5File file(path, H5F_ACC_RDONLY);
    if (!file.attrExists("model_config"))
      throw InputError(path, 0, "model_config", "missing: not a whole Keras model (weights-only file?)", "key");
    const json config = json::parse(readStringAttribute(file, "model_config"));
    const std::string cls = config.value("class_name", "");
    json layers = config.at("config");
    if (layers.is_object()) layers = layers.at("layers");  // Keras >= 2.2 Sequential and functional Models
    if (cls != "Sequential" && cls != "Model" && cls != "Functional")
      throw InputError(path, 0, "model_config", "unsupported model class '" + cls + "'", "key");
    H5::Group weights = file.nameExists("model_weights") ? file.openGroup("model_weights") : file.openGroup("/");

    int input_size = 0, window = 0;
    auto takeShape = [&](const json& c) {
      if (c.contains("batch_input_shape") && c["batch_input_shape"].is_array() && c["batch_input_shape"].size() == 3) {
        const json& s = c["batch_input_shape"];
        if (const auto w = detail::integerIn(s[1], 1, 100000)) window = static_cast<int>(*w);
        if (const auto n = detail::integerIn(s[2], 1, 100000)) input_size = static_cast<int>(*n);
      }
    };
    std::vector<Layer> out;
    std::string previous;
    for (const auto& l : layers) {
      const std::string type = l.at("class_name").get<std::string>();
      const json& c = l.at("config");
      layer_name = c.value("name", l.value("name", type));
      // Functional models: only a plain chain (each layer fed by the previous one).
      if (l.contains("inbound_nodes") && !l["inbound_nodes"].empty()) {
        const json& nodes = l["inbound_nodes"];
        if (nodes.size() != 1 || nodes[0].size() != 1 || nodes[0][0].at(0).get<std::string>() != previous)
          throw InputError(path, 0, layer_name, "only a chain of layers is supported (this layer has other inputs)", "layer");
      }
      previous = layer_name;
      takeShape(c);
      auto weightsOf = [&](std::size_t expected) {
        H5::Group g = weights.openGroup(layer_name);
        const auto names = readStringArrayAttribute(g, "weight_names");
        if (names.size() != expected)
          throw InputError(path, 0, layer_name, fmt::format("has {} weight arrays, expected {}", names.size(), expected),
                           "layer");
        return std::pair{g, names};
      };
      const auto unitsOf = [&] {
        const auto n = detail::integerIn(c.at("units"), 1, 100000);
        if (!n) throw InputError(path, 0, layer_name, "units must be an integer in [1, 100000]", "layer");
        return static_cast<int>(*n);
      };
      if (type == "InputLayer") continue;
      if (type == "Dropout" || type == "SpatialDropout1D" || type == "GaussianNoise") continue;  // identity at inference
      if (type == "Activation") {
        out.emplace_back(ActivationLayer{activationFromString(c.at("activation").get<std::string>())});
      } else if (type == "LSTM") {
        if (c.value("go_backwards", false) || c.value("time_major", false) || c.value("return_state", false))
          throw InputError(path, 0, layer_name, "go_backwards, time_major and return_state LSTMs are not supported", "layer");
        const bool bias = c.value("use_bias", true);
        auto [g, names] = weightsOf(bias ? 3 : 2);
        LstmLayer x;
        x.units = unitsOf();
        x.activation = activationFromString(c.value("activation", "tanh"));
        x.recurrent_activation = activationFromString(c.value("recurrent_activation", "hard_sigmoid"));
        x.return_sequences = c.value("return_sequences", false);
        std::vector<hsize_t> d;
        x.kernel = readDataset(g, names[0], d);
        if (d.size() != 2 || d[1] != 4 * static_cast<hsize_t>(x.units))
          throw InputError(path, 0, layer_name, "kernel shape is not (input, 4*units)", "layer");
        x.input = static_cast<int>(d[0]);
        x.recurrent = readDataset(g, names[1], d);
        if (d.size() != 2 || d[0] != static_cast<hsize_t>(x.units) || d[1] != 4 * static_cast<hsize_t>(x.units))
          throw InputError(path, 0, layer_name, "recurrent_kernel shape is not (units, 4*units)", "layer");
        if (bias) {
          x.bias = readDataset(g, names[2], d);
          if (x.bias.size() != 4 * static_cast<std::size_t>(x.units))
            throw InputError(path, 0, layer_name, "bias is not 4*units long", "layer");
        } else {
          x.bias.assign(4 * static_cast<std::size_t>(x.units), 0.0f);
        }
        if (input_size == 0) input_size = x.input;
        out.emplace_back(std::move(x));
      } else if (type == "Dense") {
        const bool bias = c.value("use_bias", true);
        auto [g, names] = weightsOf(bias ? 2 : 1);
        DenseLayer x;
        x.units = unitsOf();
        x.activation = activationFromString(c.value("activation", "linear"));
        std::vector<hsize_t> d;
        x.kernel = readDataset(g, names[0], d);
        if (d.size() != 2 || d[1] != static_cast<hsize_t>(x.units))
          throw InputError(path, 0, layer_name, "kernel shape is not (input, units)", "layer");
        x.input = static_cast<int>(d[0]);
        x.bias = bias ? readDataset(g, names[1], d) : std::vector<float>(static_cast<std::size_t>(x.units), 0.0f);
        if (input_size == 0) input_size = x.input;
        out.emplace_back(std::move(x));
      } else {
        throw InputError(path, 0, layer_name,
                         "unsupported layer type '" + type + "' (supported: InputLayer, LSTM, Dropout, Dense, Activation)",
                         "layer");
      }
    }
    layer_name.clear();
    if (out.empty()) throw InputError(path, 0, "", "the model has no layers this importer can run");
    IntentModel m;
    m.network = std::make_shared<const Network>(input_size, std::move(out));
    m.window = options.window > 0 ? options.window : (window > 0 ? window : 40);
    m.rate = options.rate;
    m.feature_mode = options.feature_mode;
    m.provenance.emplace_back("source", "keras:" + std::filesystem::path(path).filename().string());
    if (file.attrExists("keras_version")) m.provenance.emplace_back("keras_version", readStringAttribute(file, "keras_version"));
    return m;
  } catch (const H5::Exception& e) {
    throw InputError(path, 0, layer_name, "HDF5 error: " + e.getDetailMsg(), "layer");
  } catch (const json::exception& e) {
    throw InputError(path, 0, layer_name.empty() ? "model_config" : layer_name,
                     std::string("malformed model_config: ") + e.what(), layer_name.empty() ? "key" : "layer");
  } catch (const std::invalid_argument& e) {
    throw InputError(path, 0, layer_name, e.what(), "layer");
  }
}

}  // namespace

}  // namespace intentguide::intent
