#pragma once
// The trial file contract (../shared/DESIGN.md, "Trial files"): one CSV per trial,
// `# key: value` metadata lines, a header row, then one row per sample:
//   t, ee_x, ee_y, ee_z, [ee_qx, ee_qy, ee_qz, ee_qw,] goal, obj0_x, obj0_y, obj0_z, obj1_x, ...
// Readers ignore extra columns; a bad row is an InputError naming file, line and column.
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace intentguide {

/// One recorded (or simulated) trial. Rows are samples; all per-row vectors have rows() entries.
struct Trial {
  std::string source;                                         ///< file it was read from (for messages)
  std::vector<std::pair<std::string, std::string>> metadata;  ///< `# key: value` lines, in file order
  int num_objects{0};                                         ///< K >= 1 object columns per row
  bool has_orientation{false};                                ///< true when ee_q* columns exist

  std::vector<double> t;                           ///< seconds, strictly increasing, any rate
  std::vector<Eigen::Vector3d> ee_position;        ///< EE position, world frame (m)
  std::vector<Eigen::Quaterniond> ee_orientation;  ///< unit, world frame; empty if !has_orientation
  std::vector<int> goal;                           ///< intended object index at that row, -1 = unknown
  std::vector<Eigen::Vector3d> object_position;    ///< row-major: [row * num_objects + k] (m)

  /// Extra columns written after the contract columns (forces, joints, ...). Writers emit
  /// them; readers do not fill them (extra columns are ignored by the contract).
  std::vector<std::string> extra_names;
  std::vector<double> extra;  ///< row-major: [row * extra_names.size() + j]

  [[nodiscard]] std::size_t rows() const noexcept { return t.size(); }
  [[nodiscard]] const Eigen::Vector3d& object(std::size_t row, int k) const {
    return object_position[row * static_cast<std::size_t>(num_objects) + static_cast<std::size_t>(k)];
  }
  /// Value of metadata key, if present.
  [[nodiscard]] std::optional<std::string> meta(std::string_view key) const;
  void setMeta(const std::string& key, const std::string& value);
  /// Throws std::logic_error when the per-row vectors disagree in length.
  void checkConsistent() const;
};

/// Parses trial CSV text. `source` names the file in error messages. Throws InputError.
[[nodiscard]] Trial parseTrialCsv(std::string_view text, const std::string& source);

/// Reads a trial file. Throws InputError (unreadable file, or any bad row).
[[nodiscard]] Trial readTrialCsv(const std::string& path);

/// Moves the EE position `offset_m` metres along the EE's tool axis (+z of its orientation) on
/// every row: the hand's point when the file records one behind it on the tool, e.g. the flange
/// (`tool0`) logged instead of the fingertips (offset > 0; < 0 moves it back). Throws InputError
/// (the trial's file, `option`) when the trial has no orientation or the offset is not finite.
void offsetAlongToolAxis(Trial& trial, double offset_m, const std::string& option);
/// The same for a point anywhere in the EE frame: every row's position += R_row · offset_m
/// (`tcp_m` of the session config).
void offsetInToolFrame(Trial& trial, const Eigen::Vector3d& offset_m, const std::string& option);

/// The median over rows of the distance from the EE to its nearest object, in the file's
/// units: the scale of a trial's positions. A tabletop scene's is a fraction of a metre; a
/// file written in millimetres (a motion-capture export) reads as hundreds.
[[nodiscard]] double medianNearestObjectDistance(const Trial& trial);
/// m: a median EE-to-nearest-object distance above this is taken for positions not in metres.
inline constexpr double kMaxPlausibleReach = 5.0;
/// What is wrong with the units of `trial`'s positions, or empty when they look like metres
/// (medianNearestObjectDistance ≤ kMaxPlausibleReach): the file, the median distance and the
/// factors that would make it metres (0.001 for millimetres, 0.01 for centimetres).
[[nodiscard]] std::string positionUnitsWarning(const Trial& trial);
/// Multiplies every EE and object position by `factor` (a file in millimetres: 0.001), so the
/// trial is in metres as the contract states. InputError naming `option` for a factor that is
/// not finite and positive; 1 leaves the trial as it is.
void scalePositions(Trial& trial, double factor, const std::string& option);

/// Serialises a trial in the contract format (fixed precision: same trial, same bytes).
[[nodiscard]] std::string formatTrialCsv(const Trial& trial);

/// Writes a trial file atomically (temporary file, then rename). Refuses to replace an
/// existing file unless `overwrite`; throws InputError naming the path.
void writeTrialCsv(const std::string& path, const Trial& trial, bool overwrite = false);

/// How resampleTrial fills a grid point that falls between two rows.
enum class Resample {
  /// Positions linearly and orientations by slerp between the rows around it: smooth, but a
  /// grid point reads the next row up to one row period early (at 9.4 Hz, 106 ms ahead).
  Linear,
  /// The last row at or before it (zero-order hold): causal, what a loop that reads the latest
  /// pose each period sees (the runtime's prediction at 100 Hz behind a slower tracker).
  Hold,
};

/// Resamples onto a uniform grid t0, t0 + 1/rate, ... <= t_end: positions, orientations and
/// object positions as `how` says, the goal by the last row at or before each sample
/// (zero-order hold) either way. Extra columns are dropped. Throws std::invalid_argument for
/// rate <= 0 or an empty trial, InputError (column 't') when the output would hold more than
/// 2·10⁷ positions (samples × (objects + 2)): 6 h at 100 Hz with 7 objects.
[[nodiscard]] Trial resampleTrial(const Trial& trial, double rate_hz = 100.0, Resample how = Resample::Linear);

}  // namespace intentguide
