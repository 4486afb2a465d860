// `softfinger sweep`: the trials of a spec file (sim/scenarios/include/softfinger/sim/sweep.hpp),
// every input and output of each as a CSV row and a JSON line; resumable, on --jobs threads.
// On a cluster: one shard of the trials (--shard), the shards joined (--merge), and the Slurm
// array job that runs the shards and then the merge (--slurm, --submit).
#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <array>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "softfinger/sim/cli_format.hpp"
#include "softfinger/sim/figures.hpp"
#include "softfinger/sim/resources.hpp"
#include "softfinger/sim/stability_map.hpp"
#include "softfinger/sim/sweep.hpp"

extern char** environ;

namespace {

namespace sim = softfinger::sim;

struct SweepCommandOptions {
  std::string spec;
  std::string output;  // prefix; empty: the spec's path without its extension
  int jobs = 1;
  bool quiet = false;
  std::string shard;  // "I/N"; empty: every trial
  std::string merge;  // the folder of the shards' outputs to join; empty: no merge
  std::string map;    // the folder to draw the stability maps into; empty: none
  std::string map_format = "svg";
  // --slurm: the array job's script instead of a run.
  bool slurm = false;
  bool submit = false;
  long shards = 0;
  std::string time = "1:00:00";
  std::string memory = "2G";
  int cpus_per_task = 1;
  std::string partition, account;
};

std::filesystem::path output_prefix(const SweepCommandOptions& options) {
  if (!options.output.empty()) return options.output;
  return std::filesystem::path(options.spec).replace_extension();
}

// The whole spec's trials, or with --shard only that shard's (`spec` holds only those then) into
// PREFIX.shard-I-of-N.*.
void run_trials(const sim::SweepSpec& spec, const std::optional<sim::SweepShard>& shard,
                const std::filesystem::path& prefix, const SweepCommandOptions& options) {
  // Every trial of the run is checked before the first one runs; a shard checks only its own, so
  // that N shards do the work of one run (--slurm has checked them all).
  sim::check_sweep(spec);
  const std::filesystem::path written = shard ? sim::sweep_shard_prefix(prefix, *shard) : prefix;
  sim::SweepRunOptions run;
  run.csv = written.string() + ".csv";
  run.jsonl = written.string() + ".jsonl";
  run.jobs = options.jobs;
  if (!options.quiet) {
    run.progress = &std::cerr;
    run.progress_is_terminal = ::isatty(STDERR_FILENO) == 1;
  }
  const sim::SweepSummary summary = sim::run_sweep(spec, run);
  if (shard) std::cout << "shard " << shard->text() << ": ";
  std::cout << summary.trials << (shard ? " of " + std::to_string(spec.total_trials) : std::string()) << " trials ("
            << summary.run << " run, " << summary.resumed << " already done), " << summary.slipped << " slipped, in "
            << sim::fixed_number(summary.wall_s, 1) << " s: " << run.csv.string() << ", " << run.jsonl.string() << "\n";
}

void merge_shards(const sim::SweepSpec& spec, const std::filesystem::path& prefix, const SweepCommandOptions& options) {
  const std::filesystem::path csv = prefix.string() + ".csv", jsonl = prefix.string() + ".jsonl";
  const sim::SweepMergeSummary summary =
      sim::merge_sweep(spec, options.merge, prefix.filename().string(), csv, jsonl);
  std::cout << summary.trials << " trials from " << summary.shards << " shards, " << summary.slipped
            << " slipped: " << csv.string() << ", " << jsonl.string() << "\n";
}

// ---- Stability maps ----

std::filesystem::path map_file(const SweepCommandOptions& options, const sim::StabilityMapName& name) {
  return std::filesystem::path(options.map) / (name.file_stem + "." + options.map_format);
}

// Before any trial runs: the folder, a map to draw, targets that may be replaced, and gnuplot.
void check_map_targets(const sim::SweepSpec& spec, const SweepCommandOptions& options) {
  if (!std::filesystem::is_directory(options.map)) throw std::invalid_argument("--map: not a folder: " + options.map);
  std::vector<nlohmann::json> inputs;
  for (const sim::SweepTrial& trial : spec.trials) inputs.push_back(trial.inputs);
  const std::vector<sim::StabilityMapName> names = sim::stability_map_names(inputs);
  if (names.empty())
    throw std::invalid_argument("--map: the sweep has no trial to map (hold trials, or wrist-rotate trials with a "
                                "wrist_angle)");
  for (const sim::StabilityMapName& name : names) sim::require_replaceable_file(map_file(options, name), "--map");
  sim::find_gnuplot();
}

// The maps of the rows in PREFIX.jsonl (all of them, resumed or run), all drawn or none replaced.
void draw_maps(const std::filesystem::path& prefix, const SweepCommandOptions& options) {
  const std::vector<sim::StabilityMap> maps = sim::build_stability_maps(sim::read_sweep_rows(prefix.string() + ".jsonl"));
  std::vector<std::pair<const sim::FigureSpec*, std::filesystem::path>> figures;
  for (const sim::StabilityMap& map : maps) figures.emplace_back(&map.figure, map_file(options, map.name));
  sim::render_figures(figures, "--map");
  for (std::size_t i = 0; i < maps.size(); ++i)
    std::cout << "stability map: " << figures[i].second.string() << " (" << maps[i].trials << " trials, "
              << maps[i].against_prediction << " against the model's prediction)\n";
}

// ---- Slurm ----

// A word for the shell, in single quotes (a quote inside as '\'').
std::string shell_word(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// An #SBATCH --output value: PATH (a folder and a file name) followed by `symbols`, Slurm's
// replacement symbols such as %A. sbatch reads a % in the path as one of those (%% is a %) and
// splits at blanks unless the value is in double quotes; a double quote, a backslash or a control
// character cannot be carried at all.
std::string sbatch_output(const std::filesystem::path& path, const std::string& symbols) {
  const std::string text = path.string();
  std::string escaped;
  for (const char c : text) {
    if (c == '"' || c == '\\' || static_cast<unsigned char>(c) < 0x20)
      throw std::invalid_argument("--output: " + sim::json_text(text) +
                                  ": a Slurm script cannot name a path with a double quote, a backslash or a control "
                                  "character");
    escaped += c == '%' ? std::string("%%") : std::string(1, c);
  }
  escaped += symbols;
  return text.find(' ') == std::string::npos ? escaped : "\"" + escaped + "\"";
}

// Refuses a value that sbatch would not take, naming the option, before anything is written.
void require_slurm_value(const std::string& value, const std::regex& form, const std::string& option,
                         const std::string& expected) {
  if (!std::regex_match(value, form))
    throw std::invalid_argument(option + ": expected " + expected + " (got " + sim::json_text(value) + ")");
}

void check_slurm_options(const SweepCommandOptions& options, long trials) {
  require_slurm_value(options.time,
                      std::regex(R"((\d+-)?\d+(:\d+){0,2}|UNLIMITED|INFINITE)"), "--time",
                      "Slurm's time limit: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS");
  require_slurm_value(options.memory, std::regex(R"(\d+[KMGTkmgt]?)"), "--mem",
                      "Slurm's memory per task: a whole number of megabytes, or with a unit K, M, G or T");
  const std::regex name(R"([A-Za-z0-9_.,+-]+)");
  if (!options.partition.empty())
    require_slurm_value(options.partition, name, "--partition", "a partition name (letters, digits, _ . , + -)");
  if (!options.account.empty())
    require_slurm_value(options.account, name, "--account", "an account name (letters, digits, _ . , + -)");
  if (options.shards > trials)
    throw std::invalid_argument("--shards: more shards (" + std::to_string(options.shards) + ") than trials (" +
                                std::to_string(trials) + ")");
}

// The job name: softfinger-NAME, with what a job name should not hold made '_'.
std::string job_name(const std::string& name) {
  std::string job = "softfinger-";
  for (const char c : name) job += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' ? c : '_';
  return job;
}

struct SlurmPaths {
  std::filesystem::path program, spec, prefix;  // all absolute
  std::filesystem::path folder;                 // PREFIX.slurm: the scripts, the shards, the logs
  std::string name;                             // the prefix's file name
  std::filesystem::path shards_script() const { return folder / "shards.sbatch"; }
  std::filesystem::path merge_script() const { return folder / "merge.sbatch"; }
};

std::string sbatch_resources(const SweepCommandOptions& options, int cpus) {
  std::string lines = "#SBATCH --time=" + options.time + "\n#SBATCH --mem=" + options.memory +
                      "\n#SBATCH --cpus-per-task=" + std::to_string(cpus) + "\n";
  if (!options.partition.empty()) lines += "#SBATCH --partition=" + options.partition + "\n";
  if (!options.account.empty()) lines += "#SBATCH --account=" + options.account + "\n";
  return lines;
}

std::string shards_script(const SlurmPaths& paths, const SweepCommandOptions& options) {
  const std::string n = std::to_string(options.shards);
  return "#!/bin/bash\n"
         "# Written by `softfinger sweep --slurm`: array task I runs shard I/" + n + " of the sweep\n"
         "# " + paths.spec.string() + " into " + paths.folder.string() + ".\n"
         "# merge.sbatch, submitted with --dependency=afterok:<this job's id>, then joins the shards into\n"
         "# " + paths.prefix.string() + ".csv and .jsonl. A task run again resumes its shard.\n"
         "#SBATCH --job-name=" + job_name(paths.name) + "\n"
         "#SBATCH --array=1-" + n + "\n" +
         sbatch_resources(options, options.cpus_per_task) +
         "#SBATCH --output=" + sbatch_output(paths.folder / (paths.name + ".shard-"), "%a-of-" + n + ".%A.log") + "\n" +
         "exec " + shell_word(paths.program.string()) + " sweep --spec " + shell_word(paths.spec.string()) +
         " --output " + shell_word((paths.folder / paths.name).string()) + " --shard \"${SLURM_ARRAY_TASK_ID}/" + n +
         "\" --jobs " + std::to_string(options.cpus_per_task) + "\n";
}

std::string merge_script(const SlurmPaths& paths, const SweepCommandOptions& options) {
  return "#!/bin/bash\n"
         "# Written by `softfinger sweep --slurm`: joins the shards in " + paths.folder.string() + "\n"
         "# into " + paths.prefix.string() + ".csv and .jsonl; submit it with\n"
         "# --dependency=afterok:<the id of the array job of shards.sbatch>.\n"
         "#SBATCH --job-name=" + job_name(paths.name) + "-merge\n" +
         sbatch_resources(options, 1) +
         "#SBATCH --output=" + sbatch_output(paths.folder / (paths.name + ".merge."), "%j.log") + "\n" +
         "exec " + shell_word(paths.program.string()) + " sweep --spec " + shell_word(paths.spec.string()) +
         " --output " + shell_word(paths.prefix.string()) + " --merge " + shell_word(paths.folder.string()) + "\n";
}

void write_script(const std::filesystem::path& path, const std::string& text) {
  sim::ReplacingFile file(path, "--output");
  {
    std::ofstream out(file.temporary());
    out << text;
    if (!out.flush()) throw std::runtime_error(path.string() + ": cannot write the Slurm script");
  }
  std::filesystem::permissions(file.temporary(), std::filesystem::perms::owner_exec | std::filesystem::perms::group_exec |
                                                     std::filesystem::perms::others_exec,
                               std::filesystem::perm_options::add);
  file.commit();
}

struct ProgramOutput {
  int exit_code = -1;
  std::string out, err;
};

// Runs a program found on PATH, with this environment, and collects what it prints.
ProgramOutput run_program(const std::vector<std::string>& arguments) {
  std::array<int, 2> out_pipe{}, err_pipe{};
  if (::pipe(out_pipe.data()) != 0 || ::pipe(err_pipe.data()) != 0)
    throw std::runtime_error(std::string("cannot run ") + arguments[0] + ": " + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], STDERR_FILENO);
  for (const int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) posix_spawn_file_actions_addclose(&actions, fd);
  std::vector<std::string> words = arguments;
  std::vector<char*> argv;
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = ::posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  ProgramOutput result;
  if (spawned == 0) {
    // Both pipes read as they fill, so that neither stream can block the program.
    std::array<pollfd, 2> streams{pollfd{out_pipe[0], POLLIN, 0}, pollfd{err_pipe[0], POLLIN, 0}};
    std::array<std::string*, 2> texts{&result.out, &result.err};
    int open_streams = 2;
    while (open_streams > 0) {
      if (::poll(streams.data(), streams.size(), -1) < 0) {
        if (errno == EINTR) continue;
        break;
      }
      for (std::size_t i = 0; i < streams.size(); ++i) {
        if (streams[i].fd < 0 || streams[i].revents == 0) continue;
        char buffer[4096];
        const ssize_t n = ::read(streams[i].fd, buffer, sizeof buffer);
        if (n > 0) {
          texts[i]->append(buffer, static_cast<std::size_t>(n));
        } else if (n == 0 || errno != EINTR) {
          streams[i].fd = -1;
          --open_streams;
        }
      }
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  ::close(out_pipe[0]);
  ::close(err_pipe[0]);
  if (spawned != 0)
    throw std::runtime_error(arguments[0] + ": cannot run it (" + std::strerror(spawned) + "); --submit needs Slurm's " +
                             arguments[0] + " on PATH");
  return result;
}

std::string first_line(const std::string& text) {
  const std::size_t start = text.find_first_not_of(" \n");
  if (start == std::string::npos) return "";
  return text.substr(start, text.find('\n', start) - start);
}

// sbatch --parsable SCRIPT: the job id it prints ("id" or "id;cluster").
std::string submit(std::vector<std::string> arguments, const std::filesystem::path& script) {
  arguments.insert(arguments.begin(), {"sbatch", "--parsable"});
  arguments.push_back(script.string());
  const ProgramOutput sbatch = run_program(arguments);
  const std::string printed = first_line(sbatch.out);
  const std::string id = printed.substr(0, printed.find(';'));
  if (sbatch.exit_code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw std::runtime_error("sbatch " + script.string() + ": exit code " + std::to_string(sbatch.exit_code) + ": " +
                             first_line(sbatch.err + "\n" + sbatch.out));
  return id;
}

// --slurm: every trial checked, then the array job's script and the merge job's, and with
// --submit both submitted, the merge after the whole array has succeeded.
void write_slurm_jobs(const sim::SweepSpec& spec, const std::filesystem::path& prefix, const SweepCommandOptions& options) {
  check_slurm_options(options, static_cast<long>(spec.trials.size()));
  sim::check_sweep(spec);
  SlurmPaths paths;
  std::error_code error;
  paths.program = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) throw std::runtime_error("--slurm: cannot find the softfinger program itself: " + error.message());
  paths.spec = std::filesystem::absolute(options.spec).lexically_normal();
  paths.prefix = std::filesystem::absolute(prefix).lexically_normal();
  paths.name = paths.prefix.filename().string();
  paths.folder = paths.prefix.string() + ".slurm";
  const sim::SweepShardFiles found = sim::find_sweep_shards(paths.folder);
  if (const auto sweep = found.find(paths.name); sweep != found.end())
    for (const auto& shards : sweep->second)
      if (const long count = shards.first; count != options.shards)
        throw std::invalid_argument("--shards: " + paths.folder.string() + " holds the shards of a run in " +
                                    std::to_string(count) + " shards; keep --shards " + std::to_string(count) +
                                    " (they resume) or move them away");
  const std::string shards_text = shards_script(paths, options), merge_text = merge_script(paths, options);
  std::filesystem::create_directories(paths.folder, error);
  if (error) throw std::runtime_error("--output: cannot make " + paths.folder.string() + ": " + error.message());
  write_script(paths.shards_script(), shards_text);
  write_script(paths.merge_script(), merge_text);
  const std::string what = std::to_string(options.shards) + " shards of " + std::to_string(spec.trials.size()) + " trials";
  if (!options.submit) {
    std::cout << "wrote " << paths.shards_script().string() << " (" << what << ") and "
              << paths.merge_script().string() << "; submit both with\n  sbatch --dependency=afterok:$(sbatch --parsable "
              << shell_word(paths.shards_script().string()) << ") " << shell_word(paths.merge_script().string()) << "\n";
    return;
  }
  const std::string array_job = submit({}, paths.shards_script());
  std::string merge_job;
  try {
    merge_job = submit({"--dependency=afterok:" + array_job}, paths.merge_script());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string(e.what()) + " (array job " + array_job + " is submitted; submit the merge with " +
                             "sbatch --dependency=afterok:" + array_job + " " + paths.merge_script().string() + ")");
  }
  std::cout << "submitted array job " << array_job << " (" << what << ", " << paths.shards_script().string()
            << ") and merge job " << merge_job << " after it: " << paths.prefix.string() << ".csv, "
            << paths.prefix.string() << ".jsonl\n";
}

void run(const SweepCommandOptions& options) {
  // The option values first: a bad --shard is named even when the spec is fine.
  std::optional<sim::SweepShard> shard;
  if (!options.shard.empty()) shard = sim::parse_sweep_shard(options.shard, "--shard");
  const sim::SweepSpec spec = sim::read_sweep_spec(options.spec, sim::urdf_directory(), shard);
  const std::filesystem::path prefix = output_prefix(options);
  if (!options.map.empty()) check_map_targets(spec, options);
  if (!options.merge.empty()) {
    merge_shards(spec, prefix, options);
  } else if (options.slurm) {
    write_slurm_jobs(spec, prefix, options);
  } else {
    run_trials(spec, shard, prefix, options);
  }
  if (!options.map.empty()) draw_maps(prefix, options);
}

void setup_sweep(CLI::App& parent) {
  auto* command = parent.add_subcommand(
      "sweep", "Run every combination of a spec's scenario options: one CSV row and JSON line per trial");
  auto options = std::make_shared<SweepCommandOptions>();
  command->add_option("--spec", options->spec, "Sweep spec, JSON or YAML (.yaml, .yml); see the README")
      ->required();
  command->add_option("--output", options->output,
                      "Output prefix: writes PREFIX.csv and PREFIX.jsonl (default: the spec's path without "
                      "its extension); rows already there are kept and not run again");
  auto* jobs =
      command->add_option("--jobs", options->jobs, "Threads, >= 1")->check(CLI::PositiveNumber)->capture_default_str();
  command->add_flag("--quiet", options->quiet, "No progress on stderr");
  auto* shard = command
                    ->add_option("--shard", options->shard,
                                 "Run only shard I of N (I from 1 to N): the trials whose index modulo N is I-1, "
                                 "into PREFIX.shard-I-of-N.csv and .jsonl (resumable as a whole run is)")
                    ->type_name("I/N");
  auto* merge = command
                    ->add_option("--merge", options->merge,
                                 "Join the shards' outputs in folder DIR (NAME.shard-I-of-N.jsonl: NAME the file "
                                 "name of PREFIX, or the only NAME there) into PREFIX.csv and PREFIX.jsonl, as a "
                                 "run of the whole spec writes them")
                    ->type_name("DIR");
  auto* map = command
                  ->add_option("--map", options->map,
                               "After the run (or --merge), draw stability maps into folder DIR with gnuplot: hold "
                               "trials over grip force x offset, wrist-rotate trials at a wrist_angle over grip "
                               "force x wrist angle, held and slipped against the model's boundary; one panel per "
                               "fingertip shape, a row per friction (stability_map_offset.svg, "
                               "stability_map_wrist_angle.svg, a combination of other inputs in the name)")
                  ->type_name("DIR");
  auto* map_format = command->add_option("--map-format", options->map_format, "With --map: the image format")
                         ->check(CLI::IsMember({"svg", "png"}))
                         ->capture_default_str();
  auto* slurm = command->add_flag(
      "--slurm", options->slurm,
      "Write a Slurm array job running --shards shards into PREFIX.slurm/ and a job merging them");
  auto* submit = command->add_flag("--submit", options->submit,
                                   "With --slurm: submit both jobs with sbatch, the merge after the array (afterok)");
  auto* shards = command->add_option("--shards", options->shards, "With --slurm: the number of shards (array tasks)")
                     ->check(CLI::Range(1L, 100'000L));  // at most one shard a trial
  auto* time = command->add_option("--time", options->time, "With --slurm: each task's time limit (sbatch --time)")
                   ->capture_default_str();
  auto* memory = command->add_option("--mem", options->memory, "With --slurm: each task's memory (sbatch --mem)")
                     ->capture_default_str();
  auto* cpus = command
                   ->add_option("--cpus-per-task", options->cpus_per_task,
                                "With --slurm: CPUs of each task, and the threads its shard runs on")
                   ->check(CLI::Range(1, 4096))
                   ->capture_default_str();
  auto* partition = command->add_option("--partition", options->partition, "With --slurm: sbatch --partition");
  auto* account = command->add_option("--account", options->account, "With --slurm: sbatch --account");
  shard->excludes(merge);
  shard->excludes(slurm);
  merge->excludes(slurm);
  merge->excludes(jobs);
  slurm->excludes(jobs);  // a task's threads are its --cpus-per-task
  slurm->needs(shards);
  map->excludes(shard);  // a shard's map would be a part of the map: map the merge
  map->excludes(slurm);
  map_format->needs(map);
  for (CLI::Option* slurm_option : {submit, shards, time, memory, cpus, partition, account}) slurm_option->needs(slurm);
  softfinger::app::on_run(*command, [options] { run(*options); });
}

const softfinger::app::CommandRegistration registration{"sweep", setup_sweep};

}  // namespace
