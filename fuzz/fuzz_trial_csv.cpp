// libFuzzer target: the trial CSV reader must reject bad input with InputError, never crash.
#include <cstdint>
#include <string>

#include "intentguide/core/error.hpp"
#include "intentguide/core/trial.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const intentguide::Trial t = intentguide::parseTrialCsv(std::string(reinterpret_cast<const char*>(data), size), "fuzz.csv");
    (void)intentguide::resampleTrial(t, 100.0);
    (void)intentguide::resampleTrial(t, 100.0, intentguide::Resample::Hold);
    (void)intentguide::formatTrialCsv(t);
    (void)intentguide::positionUnitsWarning(t);  // coordinates near the double range: norms overflow to inf
    intentguide::Trial scaled = t;
    intentguide::scalePositions(scaled, 1e-3, "fuzz");
  } catch (const intentguide::InputError&) {
  }
  return 0;
}
