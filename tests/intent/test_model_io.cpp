#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <H5Cpp.h>
#include <sys/resource.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "intentguide/core/error.hpp"
#include "intentguide/intent/engine.hpp"
#include "intentguide/intent/keras_import.hpp"
#include "intentguide/intent/model_file.hpp"
#include "reference_lstm.hpp"
#include "trajectron_network.hpp"

using namespace intentguide;
using namespace intentguide::intent;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

const std::string kDl4j = std::string(INTENTGUIDE_SHARED_DATA) + "/keras/dl4j/";

IntentModel sampleModel() {
  Rng rng(8);
  IntentModel m;
  m.network = std::make_shared<const Network>(testing_support::thesisNetwork(rng, 2));
  m.window = 40;
  m.feature_mode = features::FeatureMode::Heading;
  m.mean = {0.4f, 1.1f};
  m.stddev = {0.2f, 0.6f};
  m.provenance = {{"seed", "8"}, {"data", "unit test"}};
  return m;
}

// The message `parse` (parseModel or parseTrajectron) refuses `bytes` with.
template <class Parse>
std::string errorOf(Parse parse, const std::string& bytes) {
  try {
    (void)parse(bytes, "m.igm");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted a bad model";
  return {};
}
std::string expectError(const std::string& bytes) { return errorOf(parseModel, bytes); }

// Runs both networks on the same random input; returns the largest difference.
double compareWithReference(const Network& net, int window, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<float> in(static_cast<std::size_t>(window * net.inputSize()));
  for (auto& v : in) v = static_cast<float>(rng.uniform(-1, 1));
  InferenceEngine engine(std::make_shared<const Network>(net), 1, window);
  std::vector<float> out(static_cast<std::size_t>(net.outputSteps(window) * net.outputSize()));
  EXPECT_EQ(engine.forward(in.data(), 1, window, out.data()), EngineStatus::Ok);
  const auto ref = testing_support::referenceForward(net, in.data(), window);
  EXPECT_EQ(ref.size(), out.size());
  double worst = 0;
  for (std::size_t i = 0; i < out.size(); ++i) worst = std::max(worst, std::abs(out[i] - ref[i]));
  return worst;
}

}  // namespace

TEST(ModelFile, RoundTripKeepsEverything) {
  const IntentModel m = sampleModel();
  const std::string bytes = serialiseModel(m);
  const IntentModel back = parseModel(bytes, "m.igm");
  EXPECT_EQ(serialiseModel(back), bytes);
  EXPECT_EQ(back.window, 40);
  EXPECT_EQ(back.feature_mode, features::FeatureMode::Heading);
  EXPECT_FLOAT_EQ(back.stddev[1], 0.6f);
  EXPECT_EQ(back.provenance.size(), 2u);
  EXPECT_EQ(std::get<LstmLayer>(back.network->layers()[0]).kernel, std::get<LstmLayer>(m.network->layers()[0]).kernel);
}

TEST(ModelFile, TruncatedCorruptedAndForeignFilesAreRejectedClearly) {
  const std::string bytes = serialiseModel(sampleModel());
  EXPECT_THAT(expectError(bytes.substr(0, bytes.size() - 7)), HasSubstr("truncated"));
  std::string flipped = bytes;
  flipped[flipped.size() - 100] ^= 0x01;
  EXPECT_THAT(expectError(flipped), HasSubstr("checksum"));
  EXPECT_THAT(expectError("hello world\n"), HasSubstr("not an intentguide model"));
  EXPECT_THAT(expectError("intentguide-model 2\n{}\n"), HasSubstr("unsupported model format"));
  std::string header_cut = bytes.substr(0, 60);
  EXPECT_THAT(expectError(header_cut), HasSubstr("m.igm"));
  std::string extra_key = bytes;
  extra_key.insert(extra_key.find("\"window\""), "\"colour\":1,");
  EXPECT_THAT(expectError(extra_key), AllOf(HasSubstr("'colour'"), HasSubstr("unknown key")));
  std::string bad_arch = bytes;
  bad_arch.replace(bad_arch.find("\"units\":50"), 10, "\"units\":51");
  EXPECT_THAT(expectError(bad_arch), HasSubstr("m.igm:2"));
  std::string bad_scores = bytes;
  bad_scores.insert(bad_scores.find("\"window\""), "\"scores\":\"argmax\",");
  EXPECT_THAT(expectError(bad_scores), AllOf(HasSubstr("'scores'"), HasSubstr("softmax")));
}

// Numbers out of the range of the field they fill: a float in an integer field, or one no float
// holds, is refused naming the key (nlohmann's get<int>() would cast it: undefined behaviour,
// found by fuzz_model_file with a new seed).
TEST(ModelFile, NumbersOutOfTheirFieldsRangeAreRefusedNamingTheKey) {
  // The header with key's first value (up to the next ',' or '}') replaced by `value`.
  const auto with = [](std::string b, const std::string& key, const std::string& value) {
    const auto at = b.find("\"" + key + "\":");
    EXPECT_NE(at, std::string::npos) << key;
    const auto from = at + key.size() + 3;
    return b.replace(from, b.find_first_of(",}", from) - from, value);
  };
  const std::string bytes = serialiseModel(sampleModel());
  const auto lstmError = [&](const std::string& key, const std::string& value) { return expectError(with(bytes, key, value)); };
  EXPECT_THAT(lstmError("window", "1e129"), AllOf(HasSubstr("m.igm:2"), HasSubstr("'window'"), HasSubstr("integer")));
  EXPECT_THAT(lstmError("window", "40.5"), AllOf(HasSubstr("'window'"), HasSubstr("integer")));
  EXPECT_THAT(lstmError("window", "-9223372036854775808"), HasSubstr("'window'"));
  EXPECT_THAT(lstmError("window", "18446744073709551615"), HasSubstr("'window'"));
  EXPECT_THAT(lstmError("units", "4.4e91"), AllOf(HasSubstr("'architecture'"), HasSubstr("LSTM units must be an integer")));
  EXPECT_THAT(lstmError("units", "-3"), HasSubstr("LSTM units must be an integer in [1, 100000]"));
  EXPECT_THAT(lstmError("floats", "1e129"), AllOf(HasSubstr("'payload'"), HasSubstr("'floats' must be an integer")));
  EXPECT_THAT(lstmError("floats", "4611686018427387904"), HasSubstr("'floats' must be an integer"));  // 2^62 floats: 2^64 bytes
  EXPECT_THAT(lstmError("std", "[1e300"), HasSubstr("'normalisation'"));
  EXPECT_THAT(lstmError("mean", "[-1e39"), HasSubstr("'normalisation'"));

  const std::string tb =
      serialiseTrajectron(intentguide::intent::testing_support::constantTrajectron(Eigen::Vector3d(0.2, -0.1, 0.0)));
  const auto trajectronError = [&](const std::string& key, const std::string& value) {
    return errorOf(parseTrajectron, with(tb, key, value));
  };
  EXPECT_THAT(trajectronError("history", "1e129"), AllOf(HasSubstr("trajectron.history"), HasSubstr("integer in [1, 1000]")));
  EXPECT_THAT(trajectronError("components", "5e300"), AllOf(HasSubstr("trajectron.components"), HasSubstr("integer in [1, 64]")));
  EXPECT_THAT(trajectronError("components", "5.0"), HasSubstr("trajectron.components"));
}

TEST(ModelFile, SoftmaxScoresRoundTripAndDefaultToIndependent) {
  IntentModel m = sampleModel();
  EXPECT_EQ(parseModel(serialiseModel(m), "m.igm").scores, IntentModel::Scores::Independent);
  EXPECT_EQ(serialiseModel(m).find("\"scores\""), std::string::npos) << "files of earlier versions stay the same";
  m.scores = IntentModel::Scores::Softmax;
  EXPECT_EQ(parseModel(serialiseModel(m), "m.igm").scores, IntentModel::Scores::Softmax);
}

TEST(ModelFile, SaveRefusesToOverwrite) {
  const fs::path p = fs::temp_directory_path() / "intentguide_model_io_test.igm";
  fs::remove(p);
  saveModel(p.string(), sampleModel());
  EXPECT_THROW(saveModel(p.string(), sampleModel()), InputError);
  EXPECT_EQ(loadModel(p.string()).window, 40);
  fs::remove(p);
}

// The trajectron kind: its constants and weights round-trip; each reader refuses the other
// kind by name; bad constants are refused naming the key.
TEST(ModelFile, TrajectronModelsRoundTripAndAreToldFromLstmModels) {
  TrajectronModel m = intentguide::intent::testing_support::constantTrajectron(Eigen::Vector3d(0.2, -0.1, 0.0));
  m.config.goal_window = 0.05;
  m.provenance = {{"seed", "3"}};
  const std::string bytes = serialiseTrajectron(m);
  const TrajectronModel back = parseTrajectron(bytes, "t.igm");
  EXPECT_EQ(serialiseTrajectron(back), bytes);
  EXPECT_DOUBLE_EQ(back.config.goal_window, 0.05);
  EXPECT_EQ(back.config.components, 5);
  EXPECT_EQ(std::get<DenseLayer>(back.network->layers()[1]).bias, std::get<DenseLayer>(m.network->layers()[1]).bias);
  EXPECT_THAT(expectError(bytes), AllOf(HasSubstr("m.igm:2"), HasSubstr("Robot Trajectron"), HasSubstr("--trajectron-model")));
  const auto trajectronError = [](const std::string& b) { return errorOf(parseTrajectron, b); };
  EXPECT_THAT(trajectronError(serialiseModel(sampleModel())), AllOf(HasSubstr("'kind'"), HasSubstr("train --trajectron")));
  std::string bad = bytes;
  bad.replace(bad.find("\"components\":5"), 14, "\"components\":0");
  EXPECT_THAT(trajectronError(bad), AllOf(HasSubstr("trajectron.components"), HasSubstr("[1, 64]")));
  bad = bytes;
  bad.replace(bad.find("\"components\":5"), 14, "\"components\":4");  // the head holds 5
  EXPECT_THAT(trajectronError(bad), HasSubstr("components*7"));
  bad = bytes;
  bad.replace(bad.find("\"dt_s\":0.1"), 10, "\"dt_s\":-1 ");
  EXPECT_THAT(trajectronError(bad), HasSubstr("trajectron.dt_s"));
  bad = bytes;
  bad.insert(bad.find("\"dt_s\""), "\"horizon\":3,");
  EXPECT_THAT(trajectronError(bad), AllOf(HasSubstr("trajectron.horizon"), HasSubstr("unknown key")));
  bad = bytes;
  bad.insert(bad.find("\"kind\""), "\"window\":40,");
  EXPECT_THAT(trajectronError(bad), AllOf(HasSubstr("'window'"), HasSubstr("unknown key")));
  bad = bytes;
  bad.replace(bad.find("\"kind\":\"trajectron\""), 19, "\"kind\":\"diffusion\" ");
  EXPECT_THAT(trajectronError(bad), HasSubstr("unknown model kind"));
}

// dl4j-test-resources: Keras 2.0.8 functional model, LSTM(8, hard_sigmoid) -> Dense(5, softmax).
TEST(KerasImport, FunctionalLstmSoftmaxMatchesIndependentImplementation) {
  const IntentModel m = importKeras(kDl4j + "lstm_functional_tf_keras_2.h5");
  ASSERT_EQ(m.network->layers().size(), 2u);
  const auto& l = std::get<LstmLayer>(m.network->layers()[0]);
  EXPECT_EQ(l.units, 8);
  EXPECT_EQ(l.input, 4);
  EXPECT_EQ(l.recurrent_activation, Activation::HardSigmoid);
  EXPECT_EQ(std::get<DenseLayer>(m.network->layers()[1]).activation, Activation::Softmax);
  EXPECT_EQ(m.window, 10) << "from batch_input_shape";
  EXPECT_LT(compareWithReference(*m.network, 10, 1), 1e-6);
}

TEST(KerasImport, SequencesAndReluActivationsOfTfKeras224) {
  const IntentModel a = importKeras(kDl4j + "rnn_4.h5");
  EXPECT_EQ(a.network->outputSteps(3), 3);
  EXPECT_EQ(a.network->outputSize(), 6);
  EXPECT_LT(compareWithReference(*a.network, 3, 2), 1e-6);
  const IntentModel b = importKeras(kDl4j + "rnn_28.h5");
  EXPECT_EQ(b.network->layers().size(), 4u);
  EXPECT_EQ(b.network->outputSize(), 4);
  EXPECT_LT(compareWithReference(*b.network, 3, 3), 1e-6);
}

// Keras's own activations, stored next to the model by dl4j's test generator.
TEST(KerasImport, ReproducesKerasOwnActivationsAndPredictions) {
  const IntentModel m = importKeras(kDl4j + "simple_flatten_lstm_tf_keras_2_model.h5");
  H5::H5File io(kDl4j + "simple_flatten_lstm_tf_keras_2_inputs_and_outputs.h5", H5F_ACC_RDONLY);
  auto read = [&](const char* name) {
    H5::DataSet ds = io.openDataSet(name);
    std::vector<float> v(static_cast<std::size_t>(ds.getSpace().getSimpleExtentNpoints()));
    ds.read(v.data(), H5::PredType::NATIVE_FLOAT);
    return v;
  };
  const auto input = read("inputs/lstm_1_input");    // 25 x 1 x 1
  const auto lstm_act = read("activations/lstm_1");  // 25 x 50
  const auto pred = read("predictions/dense_1");     // 25 x 1
  InferenceEngine engine(m.network, 25, 1);
  std::vector<float> out(25);
  ASSERT_EQ(engine.forward(input.data(), 25, 1, out.data()), EngineStatus::Ok);
  for (int i = 0; i < 25; ++i) EXPECT_NEAR(out[static_cast<std::size_t>(i)], pred[static_cast<std::size_t>(i)], 1e-5) << i;
  auto lstm_only = std::make_shared<const Network>(1, std::vector<Layer>{m.network->layers()[0]});
  InferenceEngine e2(lstm_only, 25, 1);
  std::vector<float> h(25 * 50);
  ASSERT_EQ(e2.forward(input.data(), 25, 1, h.data()), EngineStatus::Ok);
  double worst = 0;
  for (std::size_t i = 0; i < h.size(); ++i) worst = std::max(worst, static_cast<double>(std::abs(h[i] - lstm_act[i])));
  EXPECT_LT(worst, 1e-5);
}

TEST(KerasImport, BadFilesGiveClearErrors) {
  const fs::path dir = fs::temp_directory_path() / "intentguide_keras_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path text = dir / "model.h5";
  std::ofstream(text) << "not hdf5";
  EXPECT_THAT([&] { (void)importKeras(text.string()); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("model.h5"), HasSubstr("not an HDF5"))));
  // A truncated copy of a real model.
  const fs::path cut = dir / "cut.h5";
  {
    std::ifstream in(kDl4j + "lstm_functional_tf_keras_2.h5", std::ios::binary);
    std::string all((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(cut, std::ios::binary) << all.substr(0, all.size() / 2);
  }
  EXPECT_THROW((void)importKeras(cut.string()), InputError);
  // Keras's own inputs/outputs file has no model_config.
  EXPECT_THAT([&] { (void)importKeras(kDl4j + "simple_flatten_lstm_tf_keras_2_inputs_and_outputs.h5"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("model_config")));
  EXPECT_THROW((void)importKeras((dir / "missing.h5").string()), InputError);
  fs::remove_all(dir);
}

// Under AddressSanitizer (the asan preset) an allocation past the bound must fail as malloc does.
extern "C" const char* __asan_default_options() { return "allocator_may_return_null=1"; }

// ../shared/data/regressions/keras-oom-4k.h5: 4,179 bytes that made HDF5 allocate 2.1 GB and
// take 16 s inside H5Aexists before failing (found by fuzz_keras with another seed).
TEST(KerasImport, CraftedFileIsRefusedWithinTheMemoryAndTimeBound) {
  const std::string path = std::string(INTENTGUIDE_SHARED_DATA) + "/regressions/keras-oom-4k.h5";
  ASSERT_TRUE(fs::exists(path));
  KerasImportOptions bounded;
  bounded.memory_limit_mb = 256;
  bounded.time_limit_s = 5;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THAT([&] { (void)importKeras(path, bounded); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("keras-oom-4k.h5"), HasSubstr("256 MiB"))));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 6.0);
}

// tests/data/regressions/keras-hdf5-hang-13k.h5: 13,680 bytes (a mutation of the dl4j corpus file)
// on which HDF5 1.10 loops inside H5Aread of a variable-length string attribute, for minutes (found
// by fuzz_keras, seed 11467, whose in-process import has no time bound). The import's child
// process is killed at the time limit; the message says so and names the file.
TEST(KerasImport, AFileThatHangsHdf5IsRefusedAtTheTimeLimit) {
  const std::string path = std::string(INTENTGUIDE_TEST_DATA) + "/regressions/keras-hdf5-hang-13k.h5";
  ASSERT_TRUE(fs::exists(path));
  KerasImportOptions bounded;
  bounded.time_limit_s = 2;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THAT([&] { (void)importKeras(path, bounded); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("keras-hdf5-hang-13k.h5"), HasSubstr("time limit"))));
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GT(took, 1.5);  // it did hang: the bound, not a parse error, ended it
  EXPECT_LT(took, 4.0);
}

TEST(KerasImport, BoundedImportGivesTheSameModelAndTheSameErrorsAsInProcess) {
  KerasImportOptions in_process;
  in_process.memory_limit_mb = 0;
  const std::string file = kDl4j + "lstm_functional_tf_keras_2.h5";
  EXPECT_EQ(serialiseModel(importKeras(file)), serialiseModel(importKeras(file, in_process)));
  // An error raised in the child keeps its file, key and message.
  const std::string no_config = kDl4j + "simple_flatten_lstm_tf_keras_2_inputs_and_outputs.h5";
  std::string bounded_msg, direct_msg;
  try {
    (void)importKeras(no_config);
  } catch (const InputError& e) {
    bounded_msg = e.what();
    EXPECT_EQ(e.column(), "model_config");
  }
  try {
    (void)importKeras(no_config, in_process);
  } catch (const InputError& e) {
    direct_msg = e.what();
  }
  EXPECT_FALSE(bounded_msg.empty());
  EXPECT_EQ(bounded_msg, direct_msg);
}

TEST(KerasImport, InProcessBoundRefusesTheCraftedFileAndRestoresTheLimit) {
  rlimit before{};
  ASSERT_EQ(getrlimit(RLIMIT_AS, &before), 0);
  KerasImportOptions o;
  o.memory_limit_mb = 256;
  o.isolation = KerasIsolation::InProcess;
  const std::string path = std::string(INTENTGUIDE_SHARED_DATA) + "/regressions/keras-oom-4k.h5";
  EXPECT_THAT([&] { (void)importKeras(path, o); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("keras-oom-4k.h5"), HasSubstr("256 MiB"))));
  rlimit after{};
  ASSERT_EQ(getrlimit(RLIMIT_AS, &after), 0);
  EXPECT_EQ(after.rlim_cur, before.rlim_cur);
  // A real model imports under the same bound.
  EXPECT_NO_THROW((void)importKeras(kDl4j + "lstm_functional_tf_keras_2.h5", o));
}
