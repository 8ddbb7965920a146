#include <fmt/format.h>

#include <memory>

#include "commands.hpp"
#include "intentguide/intent/keras_import.hpp"

namespace intentguide::apps {

void addImportKeras(CLI::App& app, Registry& registry) {
  struct Options {
    std::string in, out, mode{"ee_axis"};
    intent::KerasImportOptions import;
    bool force{false};
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("import-keras",
                                 "Convert a Keras 2 HDF5 model (e.g. the thesis's model_LSTM.h5) to an intentguide model file");
  cmd->add_option("model", opt->in, "Keras .h5 file")->required();
  cmd->add_option("--out", opt->out, "Output model file")->required();
  cmd->add_option("--window", opt->import.window, "Window in samples (default: the model's input length, else 40)");
  cmd->add_option("--rate", opt->import.rate, "Sample rate the model expects (Hz)")->capture_default_str();
  cmd->add_option("--feature-mode", opt->mode, "Direction feature")
      ->check(CLI::IsMember({"ee_axis", "heading"}))
      ->capture_default_str();
  cmd->add_flag("--force", opt->force, "Replace an existing output file");
  registry["import-keras"] = [opt] {
    opt->import.feature_mode = features::featureModeFromString(opt->mode);
    const intent::IntentModel m = intent::importKeras(opt->in, opt->import);
    intent::saveModel(opt->out, m, opt->force);
    fmt::print("wrote {}: {} layers, {} inputs -> {} outputs, window {}, {:.2f} M multiply-adds per object\n", opt->out,
               m.network->layers().size(), m.network->inputSize(), m.network->outputSize(), m.window,
               static_cast<double>(m.network->multiplyAdds(m.window, 1)) * 1e-6);
    return 0;
  };
}

}  // namespace intentguide::apps
