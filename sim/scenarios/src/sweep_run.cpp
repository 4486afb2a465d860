// Running a sweep (sweep.hpp): the trials on threads, each row appended as it finishes, resumed
// from the rows already written, and the outputs rewritten in trial order at the end.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <exception>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <ostream>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "softfinger/sim/cli_format.hpp"
#include "softfinger/sim/sweep.hpp"

namespace softfinger::sim {
namespace {

// The inputs, then the outputs; a column is added among its kind and never renamed or dropped, and
// wall_s stays the last.
constexpr const char* kCsvColumns[] = {"trial",         "scenario",      "fingertip",       "object",   "friction",
                                       "limit_surface", "iterations",    "dt",              "mu",       "k",
                                       "mass",          "offset",        "wrist_angle",     "grip_force",
                                       "grasp_shift_x", "grasp_shift_z", "grasp_angle_deg", "quantity", "unit",
                                       "predicted",     "measured",      "ratio",           "slipped",  "sim_time_s",
                                       "steps",         "wall_s"};

nlohmann::json optional_json(const std::optional<double>& v) { return v ? json_number(*v) : nlohmann::json(nullptr); }
std::optional<double> optional_from_json(const nlohmann::json& v) {
  if (v.is_null()) return std::nullopt;
  return number_from_json(v);
}
std::string optional_csv(const std::optional<double>& v) { return v ? exact_number(*v) : ""; }

// A file that rows are appended to, each with one write() so that a killed run leaves whole lines.
class AppendFile {
 public:
  explicit AppendFile(const std::filesystem::path& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(path.string() + ": cannot write: " + std::strerror(errno));
  }
  ~AppendFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  void append(const std::string& line) {
    std::size_t written = 0;
    while (written < line.size()) {
      const ssize_t n = ::write(fd_, line.data() + written, line.size() - written);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw std::runtime_error(path_.string() + ": cannot write: " + std::strerror(errno));
      written += static_cast<std::size_t>(n);
    }
  }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

// The whole rows of a JSON lines output in file order. A line that is not JSON is the partly
// written tail of a killed run: skipped (its trial is run again, or reported missing by a merge).
std::vector<SweepRow> read_rows(const std::filesystem::path& jsonl) {
  std::vector<SweepRow> rows;
  std::ifstream in(jsonl);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    nlohmann::json parsed = nlohmann::json::parse(line, nullptr, false);
    if (parsed.is_discarded()) continue;
    try {
      rows.push_back(sweep_row_from_json(parsed));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(jsonl.string() + ": " + e.what());
    }
  }
  return rows;
}

// The spec's trial of that index (the trials are in index order; a shard's skip some), or null.
const SweepTrial* find_trial(const SweepSpec& spec, long index) {
  const auto it = std::lower_bound(spec.trials.begin(), spec.trials.end(), index,
                                   [](const SweepTrial& trial, long i) { return trial.index < i; });
  return it != spec.trials.end() && it->index == index ? &*it : nullptr;
}

// Its inputs as the spec gives them, and the perturbation drawn for it (which the inputs hold only
// as the spec's bounds and seed).
bool is_trial_of(const SweepSpec& spec, const SweepRow& row) {
  const SweepTrial* trial = find_trial(spec, row.trial);
  const GraspPerturbation drawn{row.grasp_shift_x_m, row.grasp_shift_z_m, row.grasp_angle_deg};
  return trial != nullptr && row.inputs == trial->inputs && drawn == trial->options.grasp;
}

std::string trial_text(const SweepRow& row) { return "trial " + std::to_string(row.trial) + " " + json_text(row.inputs); }

// The rows already in the JSON lines output that belong to this spec's trials; a row of another
// spec (or of another shard) is refused.
std::map<long, SweepRow> rows_already_written(const SweepSpec& spec, const std::filesystem::path& jsonl) {
  std::map<long, SweepRow> rows;
  for (SweepRow& row : read_rows(jsonl)) {
    if (!is_trial_of(spec, row))
      throw std::invalid_argument(jsonl.string() + ": holds rows of another spec or shard (" + trial_text(row) +
                                  "); write the sweep to another output");
    rows.emplace(row.trial, std::move(row));
  }
  return rows;
}

// Both outputs in trial order, each written whole and renamed over the target.
void write_in_order(const std::map<long, SweepRow>& rows, const std::filesystem::path& csv_path,
                    const std::filesystem::path& jsonl_path) {
  ReplacingFile csv(csv_path, "--output"), jsonl(jsonl_path, "--output");
  {
    std::ofstream csv_out(csv.temporary()), jsonl_out(jsonl.temporary());
    csv_out << sweep_csv_header();
    for (const auto& [trial, row] : rows) {
      csv_out << sweep_csv_line(row);
      jsonl_out << json_text(sweep_row_json(row)) << '\n';
    }
    if (!csv_out.flush() || !jsonl_out.flush())
      throw std::runtime_error(csv_path.string() + ": cannot write the sweep's output");
  }
  csv.commit();
  jsonl.commit();
}

// A whole number of at most 9 digits (no sign, no spaces), or nullopt.
std::optional<long> whole_number(std::string_view text) {
  if (text.empty() || text.size() > 9 || !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  return std::stol(std::string(text));
}

struct ShardFileName {
  std::string name;
  SweepShard shard;
};

// What a file name NAME.shard-I-of-N.jsonl names, written as sweep_shard_prefix writes it (no
// leading zeros), or nullopt.
std::optional<ShardFileName> parse_shard_file_name(const std::string& file_name) {
  const std::string_view tail = ".jsonl", mark = ".shard-";
  if (!file_name.ends_with(tail)) return std::nullopt;
  const std::string_view stem = std::string_view(file_name).substr(0, file_name.size() - tail.size());
  const std::size_t at = stem.rfind(mark);
  if (at == std::string_view::npos) return std::nullopt;
  const std::string_view middle = stem.substr(at + mark.size());
  const std::size_t of = middle.find("-of-");
  if (of == std::string_view::npos) return std::nullopt;
  const std::optional<long> number = whole_number(middle.substr(0, of)), count = whole_number(middle.substr(of + 4));
  if (!number || !count || *count < 1 || *number < 1 || *number > *count) return std::nullopt;
  if (std::to_string(*number) + "-of-" + std::to_string(*count) != middle) return std::nullopt;
  return ShardFileName{std::string(stem.substr(0, at)), SweepShard{*number, *count}};
}

// "3, 5-7, 12" for sorted trial numbers, the first `most` runs of them and "..." after.
std::string trial_ranges(const std::vector<long>& trials, std::size_t most) {
  std::string text;
  std::size_t runs = 0;
  for (std::size_t i = 0; i < trials.size(); ++runs) {
    std::size_t j = i;
    while (j + 1 < trials.size() && trials[j + 1] == trials[j] + 1) ++j;
    if (runs == most) return text + ", ...";
    if (!text.empty()) text += ", ";
    text += std::to_string(trials[i]);
    if (j > i) text += "-" + std::to_string(trials[j]);
    i = j + 1;
  }
  return text;
}

std::string shard_list(const std::set<long>& numbers, long count) {
  std::string text;
  for (const long number : numbers) {
    if (!text.empty()) text += ", ";
    text += SweepShard{number, count}.text();
  }
  return text;
}

class Progress {
 public:
  Progress(const SweepRunOptions& options, long total, long resumed)
      : out_(options.progress), terminal_(options.progress_is_terminal), total_(total), done_(resumed),
        resumed_(resumed), start_(std::chrono::steady_clock::now()) {
    if (out_ && resumed_ > 0) *out_ << "sweep: " << resumed_ << " of " << total_ << " trials already done\n";
  }

  void trial_done() {
    ++done_;
    if (out_ == nullptr) return;
    const long run = done_ - resumed_, to_run = total_ - resumed_;
    const bool tenth = to_run > 0 && (run * 10 / to_run) != ((run - 1) * 10 / to_run);
    if (!terminal_ && !tenth && done_ != total_) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = elapsed > 0.0 ? double(run) / elapsed : 0.0;
    const double left = rate > 0.0 ? double(total_ - done_) / rate : 0.0;
    char line[160];
    std::snprintf(line, sizeof line, "[%*ld/%ld] %.2f trials/s, %.0f s left", width(), done_, total_, rate, left);
    if (terminal_) {
      *out_ << '\r' << line << (done_ == total_ ? "\n" : "") << std::flush;
    } else {
      *out_ << line << '\n' << std::flush;
    }
  }

 private:
  int width() const { return static_cast<int>(std::to_string(total_).size()); }
  std::ostream* out_;
  bool terminal_;
  long total_, done_, resumed_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

SweepRow sweep_row(const SweepTrial& trial, const ScenarioResult& r) {
  SweepRow row;
  row.trial = trial.index;
  row.inputs = trial.inputs;
  row.scenario = std::string(to_string(r.scenario));
  row.fingertip = std::string(models::to_string(r.fingertip.shape));
  row.object = std::string(to_string(r.object));
  row.friction = r.friction == plugin::ContactFriction::native ? "native" : "soft";
  row.limit_surface = std::string(models::to_string(r.fingertip.limit_surface));
  row.iterations = r.solver_iterations;
  row.dt_s = r.time_step;
  row.mu = r.fingertip.mu;
  row.k = r.fingertip.k;
  row.mass_kg = r.mass;
  row.offset_m = r.offset;
  row.grip_force_N = r.grip_force;
  row.grasp_shift_x_m = r.grasp.shift_x;
  row.grasp_shift_z_m = r.grasp.shift_z;
  row.grasp_angle_deg = r.grasp.angle_deg;
  row.wrist_angle_deg = r.wrist_angle_deg;
  const MainQuantity q = main_quantity(r.outcome);
  row.quantity = std::string(q.key);
  row.unit = std::string(q.unit);
  row.predicted = q.predicted;
  if (r.slipped || r.scenario == Scenario::hold || r.scenario == Scenario::lift) row.measured = q.measured;
  row.ratio = r.ratio;
  row.slipped = r.slipped;
  row.sim_time_s = r.sim_time_s;
  row.steps = r.steps;
  row.wall_s = r.wall_s;
  row.result = scenario_json(r);
  return row;
}

nlohmann::json sweep_row_json(const SweepRow& row) {
  return {{"trial", row.trial},
          {"inputs", row.inputs},
          {"scenario", row.scenario},
          {"fingertip", row.fingertip},
          {"object", row.object},
          {"friction", row.friction},
          {"limit_surface", row.limit_surface},
          {"iterations", row.iterations},
          {"dt", json_number(row.dt_s)},
          {"mu", json_number(row.mu)},
          {"k", json_number(row.k)},
          {"mass", json_number(row.mass_kg)},
          {"offset", json_number(row.offset_m)},
          {"wrist_angle", optional_json(row.wrist_angle_deg)},
          {"grip_force", json_number(row.grip_force_N)},
          {"grasp_shift_x", json_number(row.grasp_shift_x_m)},
          {"grasp_shift_z", json_number(row.grasp_shift_z_m)},
          {"grasp_angle_deg", json_number(row.grasp_angle_deg)},
          {"quantity", row.quantity},
          {"unit", row.unit},
          {"predicted", optional_json(row.predicted)},
          {"measured", optional_json(row.measured)},
          {"ratio", optional_json(row.ratio)},
          {"slipped", row.slipped},
          {"sim_time_s", json_number(row.sim_time_s)},
          {"steps", row.steps},
          {"wall_s", json_number(row.wall_s)},
          {"result", row.result}};
}

SweepRow sweep_row_from_json(const nlohmann::json& j) {
  try {
    SweepRow row;
    row.trial = j.at("trial").get<long>();
    row.inputs = j.at("inputs");
    row.scenario = j.at("scenario").get<std::string>();
    row.fingertip = j.at("fingertip").get<std::string>();
    row.object = j.at("object").get<std::string>();
    row.friction = j.at("friction").get<std::string>();
    row.limit_surface = j.at("limit_surface").get<std::string>();
    row.iterations = j.at("iterations").get<int>();
    row.dt_s = number_from_json(j.at("dt"));
    row.mu = number_from_json(j.at("mu"));
    row.k = number_from_json(j.at("k"));
    row.mass_kg = number_from_json(j.at("mass"));
    row.offset_m = number_from_json(j.at("offset"));
    row.grip_force_N = number_from_json(j.at("grip_force"));
    // Rows written before the grasp's perturbation was a column had none.
    const auto grasp = [&j](const char* key) { return j.contains(key) ? number_from_json(j.at(key)) : 0.0; };
    row.grasp_shift_x_m = grasp("grasp_shift_x");
    row.grasp_shift_z_m = grasp("grasp_shift_z");
    row.grasp_angle_deg = grasp("grasp_angle_deg");
    if (j.contains("wrist_angle")) row.wrist_angle_deg = optional_from_json(j.at("wrist_angle"));  // older rows have none
    row.quantity = j.at("quantity").get<std::string>();
    row.unit = j.at("unit").get<std::string>();
    row.predicted = optional_from_json(j.at("predicted"));
    row.measured = optional_from_json(j.at("measured"));
    row.ratio = optional_from_json(j.at("ratio"));
    row.slipped = j.at("slipped").get<bool>();
    row.sim_time_s = number_from_json(j.at("sim_time_s"));
    row.steps = j.at("steps").get<long>();
    row.wall_s = number_from_json(j.at("wall_s"));
    row.result = j.at("result");
    return row;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("not a sweep row: ") + e.what());
  }
}

std::vector<SweepRow> read_sweep_rows(const std::filesystem::path& jsonl) { return read_rows(jsonl); }

namespace {
// The cells separated by commas, with a newline.
template <class Cells>
std::string csv_line(const Cells& cells) {
  std::string line;
  for (const auto& cell : cells) {
    if (!line.empty()) line += ',';
    line += cell;
  }
  line += '\n';
  return line;
}
}  // namespace

std::string sweep_csv_header() { return csv_line(kCsvColumns); }

std::string sweep_csv_line(const SweepRow& row) {
  const std::string cells[] = {std::to_string(row.trial),
                               row.scenario,
                               row.fingertip,
                               row.object,
                               row.friction,
                               row.limit_surface,
                               std::to_string(row.iterations),
                               exact_number(row.dt_s),
                               exact_number(row.mu),
                               exact_number(row.k),
                               exact_number(row.mass_kg),
                               exact_number(row.offset_m),
                               optional_csv(row.wrist_angle_deg),
                               exact_number(row.grip_force_N),
                               exact_number(row.grasp_shift_x_m),
                               exact_number(row.grasp_shift_z_m),
                               exact_number(row.grasp_angle_deg),
                               row.quantity,
                               row.unit,
                               optional_csv(row.predicted),
                               optional_csv(row.measured),
                               optional_csv(row.ratio),
                               row.slipped ? "1" : "0",
                               exact_number(row.sim_time_s),
                               std::to_string(row.steps),
                               exact_number(row.wall_s)};
  static_assert(std::size(cells) == std::size(kCsvColumns));
  return csv_line(cells);
}

SweepSummary run_sweep(const SweepSpec& spec, const SweepRunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (options.jobs < 1) throw std::invalid_argument("--jobs: must be >= 1 (got " + std::to_string(options.jobs) + ")");
  require_replaceable_file(options.csv, "--output");
  require_replaceable_file(options.jsonl, "--output");
  std::map<long, SweepRow> rows = rows_already_written(spec, options.jsonl);

  SweepSummary summary;
  summary.trials = static_cast<long>(spec.trials.size());
  summary.resumed = static_cast<long>(rows.size());
  std::vector<const SweepTrial*> pending;
  for (const SweepTrial& trial : spec.trials)
    if (!rows.contains(trial.index)) pending.push_back(&trial);

  // The rows already there, in order, so that the files hold exactly them before appending.
  write_in_order(rows, options.csv, options.jsonl);
  {
    AppendFile csv(options.csv), jsonl(options.jsonl);
    Progress progress(options, summary.trials, summary.resumed);
    std::mutex mutex;
    std::atomic<std::size_t> next{0};
    std::exception_ptr failure;
    const auto work = [&] {
      for (std::size_t i = next++; i < pending.size(); i = next++) {
        {
          const std::lock_guard<std::mutex> lock(mutex);
          if (failure) return;
        }
        try {
          SweepRow row = sweep_row(*pending[i], run_scenario(pending[i]->options));
          const std::lock_guard<std::mutex> lock(mutex);
          jsonl.append(json_text(sweep_row_json(row)) + "\n");
          csv.append(sweep_csv_line(row));
          rows.emplace(row.trial, std::move(row));
          progress.trial_done();
        } catch (...) {
          const std::lock_guard<std::mutex> lock(mutex);
          if (!failure) failure = std::current_exception();
        }
      }
    };
    std::vector<std::thread> pool;
    const int threads = std::min<int>(options.jobs, std::max<int>(1, static_cast<int>(pending.size())));
    for (int t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);  // the rows written so far stay for a resume
  }
  write_in_order(rows, options.csv, options.jsonl);
  summary.run = static_cast<long>(pending.size());
  for (const auto& [trial, row] : rows) summary.slipped += row.slipped ? 1 : 0;
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

SweepShard parse_sweep_shard(std::string_view text, std::string_view option) {
  const std::string given = " (got '" + std::string(text) + "')";
  const std::size_t slash = text.find('/');
  const std::optional<long> number = whole_number(text.substr(0, slash));
  const std::optional<long> count =
      slash == std::string_view::npos ? std::nullopt : whole_number(text.substr(slash + 1));
  if (!number || !count)
    throw std::invalid_argument(std::string(option) + ": expected I/N, shard I of N counted from 1, e.g. 1/4" + given);
  if (*count < 1) throw std::invalid_argument(std::string(option) + ": the shard count N must be >= 1" + given);
  if (*number < 1 || *number > *count)
    throw std::invalid_argument(std::string(option) + ": the shard I must be from 1 to " + std::to_string(*count) + given);
  return SweepShard{*number, *count};
}

std::filesystem::path sweep_shard_prefix(const std::filesystem::path& prefix, const SweepShard& shard) {
  return prefix.string() + ".shard-" + std::to_string(shard.number) + "-of-" + std::to_string(shard.count);
}

SweepShardFiles find_sweep_shards(const std::filesystem::path& folder) {
  SweepShardFiles found;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    if (const std::optional<ShardFileName> file = parse_shard_file_name(entry.path().filename().string()))
      found[file->name][file->shard.count][file->shard.number] = entry.path();
  }
  return found;
}

SweepMergeSummary merge_sweep(const SweepSpec& spec, const std::filesystem::path& folder, const std::string& name,
                              const std::filesystem::path& csv, const std::filesystem::path& jsonl) {
  const std::string where = "--merge: " + folder.string();
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) throw std::invalid_argument(where + ": not a folder");
  require_replaceable_file(csv, "--output");
  require_replaceable_file(jsonl, "--output");
  const SweepShardFiles found = find_sweep_shards(folder);
  if (found.empty())
    throw std::invalid_argument(where + ": holds no shard outputs NAME.shard-I-of-N.jsonl (written by sweep --shard I/N)");
  auto sweep = found.find(name);
  if (sweep == found.end() && found.size() == 1) sweep = found.begin();
  if (sweep == found.end()) {
    std::string names;
    for (const auto& other : found) {
      if (!names.empty()) names += ", ";
      names += json_text(other.first);
    }
    throw std::invalid_argument(where + ": holds the shards of several sweeps (" + names + "), none named " +
                                json_text(name) + " as --output; give --output a prefix named as the shards");
  }
  const std::string& shards_name = sweep->first;
  if (sweep->second.size() > 1) {
    std::string counts;
    for (const auto& shards : sweep->second) {
      if (!counts.empty()) counts += " and ";
      counts += std::to_string(shards.first);
    }
    throw std::invalid_argument(where + ": holds the shards of runs in " + counts + " shards (" + shards_name +
                                ".shard-I-of-N.jsonl); merge one set, move the others away");
  }
  const long count = sweep->second.begin()->first;
  const std::map<long, std::filesystem::path>& files = sweep->second.begin()->second;
  std::set<long> absent;
  for (long number = 1; number <= count; ++number)
    if (!files.contains(number)) absent.insert(number);
  if (!absent.empty())
    throw std::invalid_argument(where + ": shard " + shard_list(absent, count) + " missing (no " +
                                sweep_shard_prefix(shards_name, {*absent.begin(), count}).string() +
                                ".jsonl): run it, then merge");

  std::map<long, SweepRow> rows;
  for (const auto& [number, file] : files) {
    const SweepShard shard{number, count};
    for (SweepRow& row : read_rows(file)) {
      const std::string at = "--merge: " + file.string() + ": ";
      if (!is_trial_of(spec, row))
        throw std::invalid_argument(at + "holds rows of another spec (" + trial_text(row) + "); merge with the spec the shards ran");
      if (!shard.holds(row.trial))
        throw std::invalid_argument(at + "trial " + std::to_string(row.trial) + " is one of shard " +
                                    SweepShard{row.trial % count + 1, count}.text() + "'s, not of " + shard.text() + "'s");
      const long trial = row.trial;
      if (!rows.emplace(trial, std::move(row)).second)
        throw std::invalid_argument(at + "holds trial " + std::to_string(trial) + " twice");
    }
  }
  std::vector<long> missing;
  std::set<long> unfinished;
  for (const SweepTrial& trial : spec.trials) {
    if (rows.contains(trial.index)) continue;
    missing.push_back(trial.index);
    unfinished.insert(trial.index % count + 1);
  }
  if (!missing.empty())
    throw std::invalid_argument(where + ": " + std::to_string(missing.size()) + " of " + std::to_string(spec.trials.size()) +
                                " trials missing: " + trial_ranges(missing, 20) + " (shard " + shard_list(unfinished, count) +
                                "; rerun it, it resumes, then merge)");
  write_in_order(rows, csv, jsonl);

  SweepMergeSummary summary;
  summary.trials = static_cast<long>(rows.size());
  summary.shards = count;
  for (const auto& [trial, row] : rows) summary.slipped += row.slipped ? 1 : 0;
  return summary;
}

}  // namespace softfinger::sim
