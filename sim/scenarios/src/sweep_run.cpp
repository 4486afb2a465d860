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
#include <ostream>
#include <stdexcept>
#include <thread>

#include "softfinger/sim/cli_format.hpp"
#include "softfinger/sim/sweep.hpp"

namespace softfinger::sim {
namespace {

constexpr const char* kCsvColumns[] = {"trial",      "scenario", "fingertip", "object",   "friction",   "limit_surface",
                                       "iterations", "dt",       "mu",        "k",        "mass",       "offset",
                                       "grip_force", "quantity", "unit",      "predicted", "measured",  "ratio",
                                       "slipped",    "sim_time_s", "steps",   "wall_s"};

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

// The rows already in the JSON lines output that belong to this spec's trials. A line that is not
// a whole row (the tail of a killed run) is dropped; a row of another spec is refused.
std::map<long, SweepRow> rows_already_written(const SweepSpec& spec, const std::filesystem::path& jsonl) {
  std::map<long, SweepRow> rows;
  std::ifstream in(jsonl);
  if (!in) return rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    nlohmann::json parsed = nlohmann::json::parse(line, nullptr, false);
    if (parsed.is_discarded()) continue;  // a partly written last line
    SweepRow row = sweep_row_from_json(parsed);
    if (row.trial < 0 || row.trial >= static_cast<long>(spec.trials.size()) ||
        row.inputs != spec.trials[static_cast<std::size_t>(row.trial)].inputs)
      throw std::invalid_argument(jsonl.string() + ": holds rows of another spec (trial " + std::to_string(row.trial) +
                                  " " + json_text(row.inputs) + "); write the sweep to another output");
    rows.emplace(row.trial, std::move(row));
  }
  return rows;
}

// Both outputs in trial order, each written whole and renamed over the target.
void write_in_order(const std::map<long, SweepRow>& rows, const SweepRunOptions& options) {
  ReplacingFile csv(options.csv, "--output"), jsonl(options.jsonl, "--output");
  {
    std::ofstream csv_out(csv.temporary()), jsonl_out(jsonl.temporary());
    csv_out << sweep_csv_header();
    for (const auto& [trial, row] : rows) {
      csv_out << sweep_csv_line(row);
      jsonl_out << json_text(sweep_row_json(row)) << '\n';
    }
    if (!csv_out.flush() || !jsonl_out.flush())
      throw std::runtime_error(options.csv.string() + ": cannot write the sweep's output");
  }
  csv.commit();
  jsonl.commit();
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
          {"grip_force", json_number(row.grip_force_N)},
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
                               exact_number(row.grip_force_N),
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
  write_in_order(rows, options);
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
  write_in_order(rows, options);
  summary.run = static_cast<long>(pending.size());
  for (const auto& [trial, row] : rows) summary.slipped += row.slipped ? 1 : 0;
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace softfinger::sim
