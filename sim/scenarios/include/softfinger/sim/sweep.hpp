#pragma once
// Parameter sweeps over the gripper scenarios (`softfinger sweep`): a spec file lists values of
// the scenario options, every combination is one trial (one run_scenario), and each trial gives
// one row of every input and every output, in CSV and in JSON lines.
//
// Spec (JSON, or YAML for a file ending in .yaml or .yml; README "Sweeps" has an example):
//   {"scenario": "pivot", "fingertip": ["hemicylinder", "hemisphere"],
//    "offset": {"from": 0.01, "to": 0.03, "count": 3}, "friction": ["soft", "native"]}
// Axes, each a value, a non-empty list of values, or for the numbers a range {from, to, count}
// (count >= 1 evenly spaced values from `from` to `to`):
//   scenario       hold, release, pivot, wrist-rotate, lift                    (required)
//   fingertip      hemicylinder, hemisphere                                     (required)
//   object         box, cylinder, bar, or a URDF object file (ending in .urdf or holding a '/'),
//                  a relative path relative to the spec's folder
//   friction       soft, native
//   limit_surface  ellipse, integrated
//   iterations     Bullet solver iterations, 1 to 10000
//   dt             time step (s), 1e-5 to 0.02
//   mu, k, mass (kg), offset (m), grip_force (N): as `softfinger simulate`'s options
//   wrist_angle    wrist-rotate: the wrist angle to hold (deg, 0 to 90), as simulate --wrist-angle
// An axis left out takes the scenario's default. "trials": a list of such objects, each a grid
// of its own merged over the top-level axes (a list of grids instead of one). "name" and
// "description" are free text. Anything else is refused. At most 100,000 trials in all.
//
// Random perturbations of the grasp (scenarios.hpp, Perturbed grasps), on the top level or in a
// grid of "trials" (one per grid, not an axis):
//   perturbation   {position: 0.002, angle: 5, seed: 7}: each trial's shift along the object's x
//                  and its z is drawn uniformly from -position to position (m, each on its own),
//                  its turn about the grip axis from -angle to angle (deg, at most 45); seed a
//                  whole number from 0 to 2^53 - 1 (required). position and angle default to 0.
//   samples        n >= 1 draws per grid point (needs a perturbation; default 1), each a trial.
// Trial i's draw comes from std::mt19937_64 seeded (std::seed_seq) with the seed and i alone, and
// the mapping to reals is written out (draw_grasp_perturbation): the same on every standard
// library, whatever the threads, shards or resumed rows. A draw that takes the grip point off the
// object's face (simulate's --grasp-shift-x / -z) refuses the spec, as any value out of range.
// The trial's inputs hold the perturbation as given and, with samples, "sample" (0 to n - 1); its
// row holds the drawn values (grasp_shift_x, grasp_shift_z, grasp_angle_deg).
//
// Trials are numbered 0, 1, ... in expansion order: the grids in order, and in each the product of
// its axes in the order above with grip_force varying fastest, then the samples faster still.
//
// Stability maps (`sweep --map DIR`, stability_map.hpp): the rows of hold trials over grip force
// x offset, and of wrist-rotate trials held at a wrist_angle over grip force x wrist angle, held
// or slipped, with the model's predicted boundary; a panel per fingertip shape, a row of panels
// per friction. Drawn from the rows (a whole run's, resumed or not, or a merge's), never a shard's.
//
// On a cluster the trials are split into shards (SweepShard), each read (read_sweep_spec with the
// shard) and run on its own into its own outputs, and merge_sweep joins those into the outputs a
// run of the whole spec writes.
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "softfinger/sim/scenarios.hpp"

namespace softfinger::sim {

struct SweepTrial {
  long index = 0;
  ScenarioOptions options;
  // the axes' values of this trial as the spec gives them (and its perturbation and sample)
  nlohmann::json inputs;
};

// The random perturbation of a grid's grasps (the spec's "perturbation").
struct SweepPerturbation {
  double position = 0.0;   // m, the largest |shift| along the object's x and along its z
  double angle_deg = 0.0;  // deg, the largest |turn| about the grip axis
  std::uint64_t seed = 0;
};
// Trial `trial`'s perturbation: shift_x, shift_z and angle_deg drawn in that order, each
// largest * u with u = (b - 2^53) / 2^53 for the top 54 bits b of one draw of std::mt19937_64
// seeded by std::seed_seq{seed low and high 32 bits, trial low and high 32 bits}; exactly 0 where
// the bound is 0.
GraspPerturbation draw_grasp_perturbation(const SweepPerturbation& perturbation, long trial);

struct SweepSpec {
  std::filesystem::path source;
  std::vector<SweepTrial> trials;  // in index order
  long total_trials = 0;           // of the whole spec: more than trials.size() for a shard's
};

// One shard of a sweep (`sweep --shard I/N`, numbered from 1 like Slurm's array `--array=1-N`):
// shard I of N holds the trials whose index modulo N is I - 1. Round robin rather than blocks
// of consecutive trials, because neighbours in a grid cost alike (the last axes vary fastest)
// and blocks would give one shard all the slow ones.
struct SweepShard {
  long number = 1;  // I, from 1 to count
  long count = 1;   // N
  bool holds(long trial) const { return trial % count == number - 1; }
  std::string text() const { return std::to_string(number) + "/" + std::to_string(count); }
};

// Reads and expands a spec; urdf_dir is where the scenarios find their URDFs. Throws
// std::invalid_argument "<file>: <what>" naming the key or value that is wrong: an unknown key,
// an empty list or range, a value of the wrong type or outside its range, a file that cannot
// be read or parsed. With a shard, only its trials are made (and their values checked): the
// others are counted, so that a shard of a large spec does not build every other shard's trials.
SweepSpec read_sweep_spec(const std::filesystem::path& file, const std::filesystem::path& urdf_dir,
                          const std::optional<SweepShard>& shard = std::nullopt);

// Checks every trial as run_scenario would, without simulating (each gripper URDF is loaded once
// for its force limit). Throws std::invalid_argument "<file>: trial <n> (<inputs>): <what>".
void check_sweep(const SweepSpec& spec);

// One trial's row: every input (as resolved for the run) and every output.
struct SweepRow {
  long trial = 0;
  nlohmann::json inputs;  // SweepTrial::inputs
  std::string scenario, fingertip, object, friction, limit_surface;
  int iterations = 0;
  double dt_s = 0.0, mu = 0.0, k = 0.0, mass_kg = 0.0, offset_m = 0.0, grip_force_N = 0.0;
  // The grasp's perturbation (ScenarioOptions::grasp), drawn for the trial; 0 without one.
  double grasp_shift_x_m = 0.0, grasp_shift_z_m = 0.0, grasp_angle_deg = 0.0;
  std::optional<double> wrist_angle_deg;  // a held wrist angle (wrist-rotate), else empty
  std::string quantity, unit;  // the scenario's main quantity (MainQuantity)
  std::optional<double> predicted, measured, ratio;
  bool slipped = false;
  double sim_time_s = 0.0;
  long steps = 0;
  double wall_s = 0.0;
  nlohmann::json result;  // scenario_json of the run: every prediction and measurement
};

SweepRow sweep_row(const SweepTrial& trial, const ScenarioResult& result);
// The JSON line of a row, and back (throws std::invalid_argument on a line that is not one).
nlohmann::json sweep_row_json(const SweepRow& row);
SweepRow sweep_row_from_json(const nlohmann::json& line);
// The whole rows of a JSON lines output in file order (a partly written last line is not one;
// std::invalid_argument naming the file for a line that is JSON but not a row).
std::vector<SweepRow> read_sweep_rows(const std::filesystem::path& jsonl);
// CSV: a header and one line per row, numbers in shortest round-trip form, absent values empty.
std::string sweep_csv_header();
std::string sweep_csv_line(const SweepRow& row);

// "I/N" given to `option`: whole numbers, N >= 1 and I from 1 to N; throws
// std::invalid_argument "<option>: <what>" otherwise.
SweepShard parse_sweep_shard(std::string_view text, std::string_view option);
// Where a shard's rows go: PREFIX.shard-I-of-N, to which .csv and .jsonl are added. The name
// says the shard so that `--merge` finds every shard's output by name in one folder.
std::filesystem::path sweep_shard_prefix(const std::filesystem::path& prefix, const SweepShard& shard);

// The shards' JSON lines outputs NAME.shard-I-of-N.jsonl in `folder`, by NAME, N and I (all that
// are there, so that a caller can refuse a folder holding shards of two sweeps or two counts).
using SweepShardFiles = std::map<std::string, std::map<long, std::map<long, std::filesystem::path>>>;
SweepShardFiles find_sweep_shards(const std::filesystem::path& folder);

struct SweepRunOptions {
  std::filesystem::path csv, jsonl;  // the outputs
  int jobs = 1;                      // threads
  std::ostream* progress = nullptr;  // the progress bar (stderr); null: none
  bool progress_is_terminal = false; // redraw one line, else print a line every tenth of the trials
};

struct SweepSummary {
  long trials = 0;
  long resumed = 0;  // rows already in the output, not run again
  long run = 0;
  long slipped = 0;
  double wall_s = 0.0;
};

// Runs the trials not yet in `jsonl` (resumable: a row already there is kept, a partly written
// last line from a killed run is dropped; rows of another spec are refused with
// std::invalid_argument naming the file). Each finished row is appended to both files at once, so
// a kill leaves whole rows; at the end both files are rewritten in trial order, so that the
// outputs are the same whatever the number of jobs, apart from each row's wall time. `spec` may be
// a shard's: only its trials are run, and a row of any other trial is refused.
SweepSummary run_sweep(const SweepSpec& spec, const SweepRunOptions& options);

struct SweepMergeSummary {
  long trials = 0;
  long shards = 0;
  long slipped = 0;
};

// Joins the shard outputs NAME.shard-I-of-N.jsonl in `folder` into `csv` and `jsonl`: those
// named `name` if there are any, else those of the one NAME in the folder. They are written in
// trial order as run_sweep writes a run of the whole spec, the same bytes apart from each row's
// wall time. The shards' CSV files are not read (the JSON lines hold every column); a partly
// written last line is not a row. Throws std::invalid_argument "--merge: ..." before writing
// anything when the folder holds no shards, shards of several sweeps none named `name`, or shards
// of two counts; when a shard is missing; when a row is not a trial of its shard of this spec or
// is there twice; or when trials are missing (naming them and their shards).
SweepMergeSummary merge_sweep(const SweepSpec& spec, const std::filesystem::path& folder, const std::string& name,
                              const std::filesystem::path& csv, const std::filesystem::path& jsonl);

}  // namespace softfinger::sim
