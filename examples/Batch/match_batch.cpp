// SPDX-License-Identifier: LGPL-3.0-or-later
// match_batch JOBS.tsv: runs one matching tool (match_meshes, or match_cortex) per line of a
// jobs file, under `mpirun -np K` (rank 0 hands out jobs, ranks 1..K-1 run them) or alone (one
// job after another). Each job is a child process with its own report and stderr log, so a job
// that crashes or fails on bad input fails alone; a summary JSON gathers every job's status,
// time and distances. Restartable: jobs whose output and successful report exist are skipped.
// The manual is doc/Batch/README.md.
#include "Command_line.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <thread>

#ifdef MATCH_BATCH_WITH_MPI
#include <boost/mpi/collectives.hpp>
#include <boost/mpi/communicator.hpp>
#include <boost/mpi/environment.hpp>
#include <boost/serialization/string.hpp>
#endif

extern char** environ;

namespace {

using namespace command_line;
namespace fs = std::filesystem;
using json = nlohmann::json;

// The tools a job may run: all take TEMPLATE TARGET -o OUT --report FILE [options].
const std::vector<std::string> known_tools = {"match_meshes", "match_cortex"};
// Lines of a failed job's stderr copied into the summary.
constexpr std::size_t stderr_tail_lines = 8;

bool is_known_tool(const std::string& name) {
  return std::find(known_tools.begin(), known_tools.end(), name) != known_tools.end();
}

struct Settings {
  std::string default_tool = "match_meshes";
  fs::path tool_dir;      // where the tools are: next to match_batch unless --tool-dir
  fs::path reports_dir;   // empty: each report and log next to its job's output
  fs::path summary;
  bool force = false;
  double time_limit = 0;  // seconds per job, 0: none
  bool quiet = false;
};

struct Job {
  std::size_t line = 0;  // 1-based line of the jobs file
  std::string tool, template_path, target, output;
  std::vector<std::string> options;
  fs::path report, log;
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

// Splits an options column like a shell does for plain words: whitespace separates words,
// '...' and "..." group them, a backslash escapes the next character outside '...'.
// Hand-written because the words go to posix_spawn directly (no shell runs, nothing expands).
std::vector<std::string> split_options(const std::string& s, const std::string& where) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false;
  char quote = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (quote) {
      if (c == quote) quote = 0;
      else if (c == '\\' && quote == '"' && i + 1 < s.size()) word += s[++i];
      else word += c;
    } else if (c == '\'' || c == '"') {
      quote = c;
      in_word = true;
    } else if (c == '\\' && i + 1 < s.size()) {
      word += s[++i];
      in_word = true;
    } else if (c == ' ' || c == '\t') {
      if (in_word) words.push_back(word);
      word.clear();
      in_word = false;
    } else {
      word += c;
      in_word = true;
    }
  }
  if (quote) throw Bad_input(where + ": unterminated " + std::string(1, quote) + " quote in the options");
  if (in_word) words.push_back(word);
  return words;
}

// Parses the jobs file's text; throws Bad_input naming the first malformed line.
std::vector<Job> parse_jobs(const std::string& text, const std::string& jobs_name, const Settings& settings) {
  std::vector<Job> jobs;
  std::map<std::string, std::size_t> claimed;  // output, report and log paths -> line
  std::istringstream in(text);
  std::string raw;
  for (std::size_t number = 1; std::getline(in, raw); ++number) {
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    const std::string stripped = trim(raw);
    if (stripped.empty() || stripped[0] == '#') continue;
    const std::string where = jobs_name + ":" + std::to_string(number);
    std::vector<std::string> fields;
    std::size_t start = 0;
    for (std::size_t tab; (tab = raw.find('\t', start)) != std::string::npos; start = tab + 1)
      fields.push_back(raw.substr(start, tab - start));
    fields.push_back(raw.substr(start));
    Job job;
    job.line = number;
    job.tool = settings.default_tool;
    if (is_known_tool(trim(fields[0]))) {
      job.tool = trim(fields[0]);
      fields.erase(fields.begin());
    }
    if (fields.size() < 3 || fields.size() > 4)
      throw Bad_input(where + ": expected [tool<TAB>]template<TAB>target<TAB>output[<TAB>options], got " +
                      std::to_string(fields.size()) + " tab-separated field(s) after the tool column");
    job.template_path = trim(fields[0]);
    job.target = trim(fields[1]);
    job.output = trim(fields[2]);
    for (const auto& [value, name] : {std::pair{&job.template_path, "template"}, {&job.target, "target"},
                                      {&job.output, "output"}})
      if (value->empty()) throw Bad_input(where + ": the " + std::string(name) + " column is empty");
    if (fields.size() == 4) job.options = split_options(fields[3], where);
    for (const std::string& w : job.options)
      if (w == "-o" || w == "--report" || w.rfind("--report=", 0) == 0)
        throw Bad_input(where + ": the options may not hold " + w + " (match_batch sets the output and the report)");
    const fs::path output(job.output);
    const fs::path stem = output.stem();
    const fs::path dir = settings.reports_dir.empty() ? output.parent_path() : settings.reports_dir;
    job.report = dir / stem.string().append(".report.json");
    job.log = dir / stem.string().append(".log");
    for (const fs::path& p : {output, job.report, job.log}) {
      const std::string key = fs::absolute(p).lexically_normal().string();
      if (auto [it, fresh] = claimed.emplace(key, number); !fresh)
        throw Bad_input(where + ": " + p.string() + " is also written by the job on line " +
                        std::to_string(it->second) + " (outputs must differ in their names)");
    }
    jobs.push_back(std::move(job));
  }
  if (jobs.empty()) throw Bad_input(jobs_name + ": holds no jobs");
  return jobs;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Bad_input("match_batch: cannot open the jobs file " + path);
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw Bad_input("match_batch: cannot read the jobs file " + path);
  return s.str();
}

void check_tools(const std::vector<Job>& jobs, const Settings& settings) {
  std::map<std::string, std::string> missing;  // tool -> lines
  for (const Job& j : jobs)
    if (access((settings.tool_dir / j.tool).c_str(), X_OK) != 0)
      missing[j.tool] += (missing[j.tool].empty() ? "" : ", ") + std::to_string(j.line);
  for (const auto& [tool, lines] : missing)
    throw Bad_input("match_batch: no executable " + (settings.tool_dir / tool).string() + " (needed by line(s) " +
                    lines + "); build it or give --tool-dir");
}

std::optional<json> read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  json j = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return std::nullopt;
  return j;
}

// A report written by a tool that finished: the tools write it only on success, and a flow
// that failed says so in "status".
bool report_succeeded(const std::optional<json>& report) {
  if (!report) return false;
  const auto status = report->find("status");
  return status == report->end() || !status->is_string() ||
         (*status != "diverged" && *status != "solver_failed");
}

// The report's distances, copied as they are: its top-level numbers whose names speak of a
// distance or an error (hausdorff_final, pseudo_hausdorff_final, bbox_diagonal, ..._rms_...).
json distances_of(const json& report) {
  json d = json::object();
  for (const auto& [key, value] : report.items())
    if (value.is_number())
      for (const char* word : {"hausdorff", "distance", "error", "rms", "diagonal"})
        if (key.find(word) != std::string::npos) {
          d[key] = value;
          break;
        }
  return d;
}

std::vector<std::string> last_lines(const fs::path& path, std::size_t n) {
  std::ifstream in(path);
  std::deque<std::string> lines;
  for (std::string l; std::getline(in, l);) {
    if (trim(l).empty()) continue;
    lines.push_back(l);
    if (lines.size() > n) lines.pop_front();
  }
  return {lines.begin(), lines.end()};
}

std::string host_name() {
  char name[256] = {0};
  gethostname(name, sizeof name - 1);
  return name;
}

// Runs one job as a child process and returns its summary entry fields.
json run_job_unguarded(const Job& job, const Settings& settings, int rank) {
  json r = {{"line", job.line}, {"rank", rank}, {"host", host_name()}};
  if (!settings.force && fs::exists(job.output)) {
    const std::optional<json> report = read_json(job.report);
    if (report_succeeded(report)) {
      r["status"] = "skipped";
      r["seconds"] = 0.0;
      r["distances"] = distances_of(*report);
      return r;
    }
  }
  std::error_code ignored;
  fs::remove(job.report, ignored);  // a stale report must not make a failed rerun look finished
  for (const fs::path& p : {fs::path(job.output), job.report, job.log})
    if (p.has_parent_path()) fs::create_directories(p.parent_path(), ignored);

  const std::string tool = (settings.tool_dir / job.tool).string();
  std::vector<std::string> words = {tool, job.template_path, job.target, "-o", job.output,
                                    "--report", job.report.string()};
  words.insert(words.end(), job.options.begin(), job.options.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  // The child does not belong to the MPI job: drop the launcher's variables from its environment.
  std::vector<char*> envp;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "OMPI_", 5) != 0 && std::strncmp(*e, "PMIX_", 5) != 0 && std::strncmp(*e, "PMI_", 4) != 0)
      envp.push_back(*e);
  envp.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);  // stdout repeats the report
  posix_spawn_file_actions_addopen(&actions, 2, job.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  Stopwatch clock;
  pid_t pid = 0;
  const int spawn_error = posix_spawn(&pid, tool.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_error != 0) {
    r["status"] = "failed";
    r["seconds"] = 0.0;
    r["message"] = "cannot start " + tool + ": " + std::strerror(spawn_error);
    return r;
  }
  int wait_status = 0;
  bool timed_out = false;
  double killed_at = 0;
  for (;;) {
    const pid_t done = waitpid(pid, &wait_status, WNOHANG);
    if (done == pid || (done < 0 && errno != EINTR)) break;
    const double t = clock.seconds();
    if (settings.time_limit > 0 && t > settings.time_limit && !timed_out) {
      timed_out = true;
      killed_at = t;
      kill(pid, SIGTERM);
    } else if (timed_out && t > killed_at + 5) {
      kill(pid, SIGKILL);  // ignored SIGTERM for 5 seconds
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  r["seconds"] = clock.seconds();
  const std::optional<json> report = read_json(job.report);
  if (!timed_out && WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0 && report_succeeded(report)) {
    r["status"] = "ok";
    r["exit_code"] = 0;
    r["distances"] = distances_of(*report);
    return r;
  }
  r["status"] = "failed";
  if (timed_out) {
    r["timed_out"] = true;
    std::ostringstream message;
    message << "stopped after the time limit of " << settings.time_limit << " s";
    r["message"] = message.str();
  } else if (WIFSIGNALED(wait_status)) {
    r["signal"] = WTERMSIG(wait_status);
    r["message"] = std::string("killed by signal ") + std::to_string(WTERMSIG(wait_status)) + " (" +
                   strsignal(WTERMSIG(wait_status)) + ")";
  } else if (WIFEXITED(wait_status)) {
    r["exit_code"] = WEXITSTATUS(wait_status);
    r["message"] = WEXITSTATUS(wait_status) == 0 ? "exit code 0 but no successful report"
                                                 : "exit code " + std::to_string(WEXITSTATUS(wait_status));
  }
  r["stderr_tail"] = last_lines(job.log, stderr_tail_lines);
  return r;
}

// run_job_unguarded, with an unexpected error (a full disk, ...) turned into the job's failure,
// so that a worker always answers rank 0.
json run_job(const Job& job, const Settings& settings, int rank) {
  try {
    return run_job_unguarded(job, settings, rank);
  } catch (const std::exception& e) {
    return {{"line", job.line}, {"rank", rank}, {"status", "failed"}, {"seconds", 0.0},
            {"message", std::string("match_batch: ") + e.what()}};
  }
}

// The summary: one entry per job (pending until it finishes) and totals; rewritten after
// every finished job, so that an interrupted batch leaves an up-to-date one.
class Summary {
public:
  Summary(const std::vector<Job>& jobs, const Settings& settings, const std::string& jobs_file, int ranks)
      : settings_(settings) {
    doc_["jobs_file"] = jobs_file;
    doc_["tool_dir"] = settings.tool_dir.string();
    doc_["ranks"] = ranks;
    doc_["force"] = settings.force;
    doc_["time_limit"] = settings.time_limit;
    doc_["jobs"] = json::array();
    for (const Job& j : jobs)
      doc_["jobs"].push_back({{"line", j.line}, {"tool", j.tool}, {"template", j.template_path},
                              {"target", j.target}, {"output", j.output}, {"options", j.options},
                              {"report", j.report.string()}, {"log", j.log.string()}, {"status", "pending"}});
  }

  // Records a finished job; returns its progress line.
  std::string record(std::size_t index, const json& result) {
    json& entry = doc_["jobs"][index];
    for (const auto& [key, value] : result.items()) entry[key] = value;
    ++finished_;
    std::ostringstream line;
    line << std::setprecision(4) << "match_batch: [" << finished_ << "/" << doc_["jobs"].size() << "] "
         << entry["status"].get<std::string>() << "  line " << entry["line"] << "  " << entry["output"].get<std::string>();
    if (entry["status"] != "skipped") line << "  " << entry["seconds"].get<double>() << " s";
    if (entry.contains("distances"))
      for (const char* key : {"hausdorff_final", "pseudo_hausdorff_final"})
        if (entry["distances"].contains(key)) line << "  " << key << "=" << entry["distances"][key].dump();
    if (entry.contains("message")) {
      line << "  " << entry["message"].get<std::string>();
      if (entry.contains("stderr_tail") && !entry["stderr_tail"].empty())
        line << ": " << entry["stderr_tail"].back().get<std::string>();
    }
    return line.str();
  }

  int failed() const { return count("failed"); }

  void write(double seconds, bool finished) {
    doc_["seconds"] = seconds;
    doc_["finished"] = finished;
    double job_seconds = 0;
    for (const json& j : doc_["jobs"])
      if (j.contains("seconds")) job_seconds += j["seconds"].get<double>();
    doc_["totals"] = {{"jobs", doc_["jobs"].size()}, {"ok", count("ok")}, {"failed", count("failed")},
                      {"skipped", count("skipped")}, {"pending", count("pending")}, {"job_seconds", job_seconds}};
    const fs::path tmp = settings_.summary.string() + ".tmp";
    {
      std::ofstream out(tmp);
      out << doc_.dump(2) << "\n";
      if (!out) throw Failure("match_batch: cannot write " + tmp.string());
    }
    fs::rename(tmp, settings_.summary);  // readers never see half a summary
  }

private:
  int count(const char* status) const {
    int n = 0;
    for (const json& j : doc_["jobs"]) n += j["status"] == status;
    return n;
  }
  const Settings& settings_;
  json doc_;
  std::size_t finished_ = 0;
};

// Whether a launcher (mpirun, srun) started this process: only then is MPI initialized, so
// that a plain run needs no MPI runtime.
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

// Messages exchanged under MPI: a worker sends its last result (empty at first) and gets the
// index of its next job, or -1 when none is left.
constexpr int tag_result = 1, tag_job = 2;

int batch_main(int argc, char** argv, int rank, int ranks) {
  Arguments args(
      "match_batch", "JOBS.tsv [options]   (under mpirun -np K: rank 0 distributes, K-1 ranks match)",
      "Runs a matching tool once per line of JOBS.tsv, a line being\n"
      "  [tool<TAB>]template<TAB>target<TAB>output[<TAB>options of the tool]\n"
      "(tool: match_meshes or match_cortex; '#' comments and blank lines allowed). Each job is a\n"
      "child process writing OUTPUT, its --report JSON and a stderr log; jobs whose output and\n"
      "successful report exist are skipped. A summary JSON gathers status, seconds and distances.\n"
      "Exit code 2 when some job failed; --quiet drops the progress lines.",
      {{"tool", "NAME", "tool of the lines without a tool column: match_meshes (default) or match_cortex"},
       {"tool-dir", "DIR", "where the tools are (default: the directory of match_batch)"},
       {"reports", "DIR", "write reports and logs to DIR (default: next to each output)"},
       {"summary", "FILE", "summary JSON (default: JOBS.summary.json next to JOBS.tsv)"},
       {"time-limit", "SECONDS", "stop a job after this long and count it failed (default 0: none)"},
       {"force", "", "rerun jobs that have finished before"}});
  args.parse(argc, argv);
  if (args.help_requested()) {
    if (rank == 0) args.print_help(std::cout);
    return int(exit_ok);
  }
  if (args.positional().size() != 1) throw Bad_input("match_batch: expected one JOBS.tsv (see --help)");
  if (!launched_by_mpi() || ranks < 1) ranks = 1;
#ifndef MATCH_BATCH_WITH_MPI
  if (launched_by_mpi() && std::getenv("OMPI_COMM_WORLD_SIZE") && std::string(std::getenv("OMPI_COMM_WORLD_SIZE")) != "1")
    throw Bad_input("match_batch: built without MPI (libboost-mpi-dev), so every rank would run every job; run it without mpirun");
#endif
  const std::string jobs_file = args.positional()[0];
  Settings settings;
  settings.default_tool = args.get("tool", settings.default_tool);
  if (!is_known_tool(settings.default_tool))
    throw Bad_input("match_batch: unknown --tool " + settings.default_tool + " (match_meshes or match_cortex)");
  std::error_code ec;
  settings.tool_dir = args.has("tool-dir") ? fs::path(args.get("tool-dir"))
                                           : fs::read_symlink("/proc/self/exe", ec).parent_path();
  settings.reports_dir = args.get("reports");
  settings.summary = args.has("summary") ? fs::path(args.get("summary"))
                                         : fs::path(jobs_file).replace_extension(".summary.json");
  settings.force = args.has("force");
  settings.quiet = args.has("quiet");
  settings.time_limit = args.get_double("time-limit", 0);
  if (settings.time_limit < 0) throw Bad_input("match_batch: --time-limit must be >= 0");

  // Rank 0 reads and checks the jobs file and hands its text to the others, so that a bad
  // file stops every rank before any job runs.
  std::string text, error;
  int ok = 1;
  std::optional<Summary> summary;  // rank 0's
  if (rank == 0) {
    try {
      text = read_text(jobs_file);
      const std::vector<Job> jobs = parse_jobs(text, jobs_file, settings);
      check_tools(jobs, settings);
      summary.emplace(jobs, settings, jobs_file, ranks);
      try {  // an unwritable summary stops the batch before it starts
        if (settings.summary.has_parent_path()) fs::create_directories(settings.summary.parent_path());
        summary->write(0, false);
      } catch (const std::exception& e) {
        throw Bad_input("match_batch: cannot write the summary " + settings.summary.string() + ": " + e.what());
      }
    } catch (const std::exception& e) {
      ok = 0;
      error = e.what();
    }
  }
#ifdef MATCH_BATCH_WITH_MPI
  boost::mpi::communicator world;
  if (ranks > 1) {
    boost::mpi::broadcast(world, ok, 0);
    boost::mpi::broadcast(world, text, 0);
  }
#endif
  if (!ok) throw Bad_input(error);
  const std::vector<Job> jobs = parse_jobs(text, jobs_file, settings);

  Stopwatch clock;
  if (ranks == 1) {
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      const std::string line = summary->record(i, run_job(jobs[i], settings, 0));
      if (!settings.quiet) std::cerr << line << std::endl;
      summary->write(clock.seconds(), false);
    }
    summary->write(clock.seconds(), true);
    return summary->failed() ? int(exit_failure) : int(exit_ok);
  }
#ifdef MATCH_BATCH_WITH_MPI
  if (rank != 0) {  // a worker
    std::string result;
    for (;;) {
      world.send(0, tag_result, result);
      int index = -1;
      world.recv(0, tag_job, index);
      if (index < 0) return int(exit_ok);
      result = run_job(jobs[std::size_t(index)], settings, rank).dump();
    }
  }
  try {
    int next = 0, working = ranks - 1;
    while (working > 0) {
      // Polling with a nap: a blocking receive would spin a core the workers' jobs need.
      const auto status = world.iprobe(boost::mpi::any_source, tag_result);
      if (!status) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
      std::string result;
      world.recv(status->source(), tag_result, result);
      if (!result.empty()) {
        const json r = json::parse(result);
        std::size_t index = 0;
        while (jobs[index].line != r["line"].get<std::size_t>()) ++index;
        const std::string line = summary->record(index, r);
        if (!settings.quiet) std::cerr << line << std::endl;
        summary->write(clock.seconds(), false);
      }
      const int job = next < int(jobs.size()) ? next++ : -1;
      world.send(status->source(), tag_job, job);
      if (job < 0) --working;
    }
    summary->write(clock.seconds(), true);
  } catch (const std::exception& e) {
    // The workers wait for rank 0: end them all rather than leave them hanging.
    std::cerr << "match_batch: failed: " << e.what() << std::endl;
    world.abort(int(exit_failure));
  }
  return summary->failed() ? int(exit_failure) : int(exit_ok);
#else
  return int(exit_failure);  // unreachable: ranks is 1 without MPI
#endif
}

}  // namespace

int main(int argc, char** argv) {
  int rank = 0, ranks = 1;
#ifdef MATCH_BATCH_WITH_MPI
  std::optional<boost::mpi::environment> mpi;
  if (launched_by_mpi()) {
    mpi.emplace(argc, argv);
    boost::mpi::communicator world;
    rank = world.rank();
    ranks = world.size();
  }
#else
  // Started by mpirun all the same: let one rank say that this build cannot distribute.
  if (const char* r = std::getenv("OMPI_COMM_WORLD_RANK")) rank = std::atoi(r);
#endif
  if (rank != 0) std::cerr.rdbuf(nullptr);  // only rank 0 speaks; the jobs' stderr goes to their logs
  return run_tool("match_batch", [&] { return batch_main(argc, argv, rank, ranks); });
}
