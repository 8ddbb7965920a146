// libFuzzer target: the model file loaders (the LSTM intent model and the Robot Trajectron-style
// baseline's) reject anything malformed with InputError; a trajectron model they accept runs.
#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "intentguide/core/error.hpp"
#include "intentguide/intent/model_file.hpp"
#include "intentguide/intent/trajectron.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    (void)intentguide::intent::parseModel(bytes, "fuzz.igm");
  } catch (const intentguide::InputError&) {
  }
  try {
    const auto model = intentguide::intent::parseTrajectron(bytes, "fuzz.igm");
    auto p = intentguide::intent::makeTrajectron(model, 3);
    p->reset(3);
    const Eigen::Vector3d objects[3] = {{0.5, 0.0, 0.1}, {0.3, 0.2, 0.1}, {0.4, -0.2, 0.1}};
    double probs[3];
    for (int i = 0; i < 50; ++i) {
      intentguide::intent::Sample s;
      s.t = 0.01 * i;
      s.ee = Eigen::Vector3d(0.3 + 0.002 * i, 0.0, 0.2);
      s.objects = objects;
      s.count = 3;
      (void)p->update(s, probs);
    }
  } catch (const intentguide::InputError&) {
  }
  return 0;
}
