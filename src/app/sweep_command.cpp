// pancake sweep: one run per value of a key, several at a time, each in its own subfolder;
// --resume continues an interrupted sweep (completed runs kept, checkpointed runs resumed).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/commands.hpp"
#include "app/thread_tuner.hpp"
#include "core/errors.hpp"
#include "io/checkpoint.hpp"
#include "io/run_info.hpp"
#include "scene/scene_file.hpp"

namespace pancake::app {

namespace {

struct SweepOptions {
  std::string scene;
  std::string vary;
  std::string out;
  std::vector<std::string> sets;  // --set overrides common to every run
  int jobs = 0;
  int threads = 1;
  bool force = false;
  bool resume = false;
  double status_every = 60.0;  // s between status lines (0: none)
};

struct Variant {
  std::string value;
  std::filesystem::path dir;
};

// the binary now running, to start the variants with
std::string self_path() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("sweep: cannot find the pancake binary (/proc/self/exe): " + ec.message());
  return p.string();
}

// what --resume does with a variant, from what its folder holds
enum class Plan { start, resume, completed, failed, stuck };

Plan plan_for(const Variant& v) {
  std::error_code ec;
  if (!std::filesystem::exists(v.dir, ec) || std::filesystem::is_empty(v.dir, ec)) return Plan::start;
  const std::string status = read_run_json_status(v.dir);
  if (status == "completed") return Plan::completed;
  if (status.rfind("failed", 0) == 0) return Plan::failed;
  if (std::filesystem::exists(checkpoint_file(v.dir), ec)) return Plan::resume;
  return Plan::stuck;
}

pid_t start_run(const std::string& exe, const SweepOptions& o, const std::string& key, const Variant& v, bool resume) {
  std::vector<std::string> args = {exe, "run", o.scene, "-o", v.dir.string(), "--set", key + "=" + v.value,
                                   "--threads", std::to_string(o.threads), "--quiet"};
  for (const std::string& set : o.sets) {
    args.push_back("--set");
    args.push_back(set);
  }
  if (resume) args.push_back("--resume");
  else if (o.force) args.push_back("--force");
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("sweep: fork failed");
  if (pid == 0) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    std::perror("sweep: exec");
    ::_exit(127);
  }
  return pid;
}

}  // namespace

CommandAction add_sweep_command(CLI::App& cli) {
  auto opt = std::make_shared<SweepOptions>();
  auto* sub = cli.add_subcommand("sweep",
                                 "Run a scene once per value of a key, N runs at a time (separate processes), "
                                 "each in DIR/KEY=VALUE; e.g. the paper's Figure 3 over waves.height");
  sub->add_option("SCENE", opt->scene, "scene file (TOML)")->required();
  sub->add_option("--vary", opt->vary, "KEY=V1,V2,... e.g. waves.height=3,3.5,4,4.5,5")->required();
  sub->add_option("-o,--output", opt->out, "folder for the runs (one subfolder each)")->required();
  sub->add_option("--set", opt->sets, "override a scene key in every run, e.g. --set run.duration=60 (repeatable)");
  sub->add_option("-j,--jobs", opt->jobs, "runs at a time (0: one per CPU this process may use)")->check(CLI::NonNegativeNumber);
  sub->add_option("--threads", opt->threads,
                  "threads of each run (default 1; 0: automatic, each run steps on the count that is fastest "
                  "as it goes, so the last runs take the cores the finished ones left); results do not depend on it")
      ->check(CLI::NonNegativeNumber);
  auto* force = sub->add_flag("--force", opt->force, "start each run over when its folder is not empty");
  sub->add_option("--status-every", opt->status_every,
                  "seconds between status lines with each running run's simulated time, as of its last "
                  "checkpoint (0: none; default 60)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--resume", opt->resume,
                "continue an interrupted sweep: runs that completed are kept, runs with a checkpoint are resumed "
                "(run --resume), runs not started yet start; a failed run, or one stopped before its first "
                "checkpoint, is reported and left as it is (start it over with --force)")
      ->excludes(force);
  return [opt] {
    const auto eq = opt->vary.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 >= opt->vary.size())
      throw InputError("--vary: expected KEY=V1,V2,... (got '" + opt->vary + "')");
    const std::string key = opt->vary.substr(0, eq);
    std::vector<Variant> variants;
    std::stringstream values(opt->vary.substr(eq + 1));
    for (std::string v; std::getline(values, v, ',');) {
      if (v.empty()) throw InputError("--vary: empty value in '" + opt->vary + "'");
      variants.push_back({v, std::filesystem::path(opt->out) / (key + "=" + v)});
    }
    // every variant is validated before anything runs or is written
    for (const Variant& v : variants) {
      std::vector<std::string> overrides = opt->sets;
      overrides.push_back(key + "=" + v.value);
      load_scene(opt->scene, overrides);
    }

    std::filesystem::create_directories(opt->out);
    const std::string exe = self_path();
    const int jobs = opt->jobs > 0 ? opt->jobs : usable_cpus();
    std::map<pid_t, const Variant*> running;
    std::size_t next = 0, failed = 0;
    // what each running run has simulated, from its run.json (written at each checkpoint)
    auto print_status = [&] {
      std::string line = "sweep: running";
      char part[160];
      std::vector<const Variant*> now;  // in the order of --vary (the variants' order in memory)
      for (const auto& [pid, v] : running) now.push_back(v);
      std::sort(now.begin(), now.end());
      for (const Variant* v : now) {
        std::snprintf(part, sizeof part, " %s=%s t = %.0f/%.0f s;", key.c_str(), v->value.c_str(),
                      read_run_json_number(v->dir, "sim_time"), read_run_json_number(v->dir, "duration"));
        line += part;
      }
      line.back() = '\n';
      std::fputs(line.c_str(), stderr);
    };
    auto last_status = std::chrono::steady_clock::now();
    auto wait_one = [&] {
      int status = 0;
      pid_t pid = 0;
      while ((pid = ::waitpid(-1, &status, WNOHANG)) == 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        const auto now = std::chrono::steady_clock::now();
        if (opt->status_every > 0 && std::chrono::duration<double>(now - last_status).count() >= opt->status_every) {
          print_status();
          last_status = now;
        }
      }
      if (pid < 0) return;
      const Variant* v = running[pid];
      running.erase(pid);
      const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      std::fprintf(stderr, "sweep: %s=%s %s (exit %d) -> %s\n", key.c_str(), v->value.c_str(),
                   rc == 0 ? "done" : "FAILED", rc, v->dir.c_str());
      if (rc != 0) ++failed;
    };
    // with --resume, what each variant's folder holds decides what it needs
    std::vector<const Variant*> to_run;
    std::vector<bool> resumes;
    for (const Variant& v : variants) {
      const Plan plan = opt->resume ? plan_for(v) : Plan::start;
      const char* name = v.value.c_str();
      switch (plan) {
        case Plan::completed:
          std::fprintf(stderr, "sweep: %s=%s already completed, kept -> %s\n", key.c_str(), name, v.dir.c_str());
          break;
        case Plan::failed:
          std::fprintf(stderr, "sweep: %s=%s had failed (%s), left as it is; start it over with --force -> %s\n",
                       key.c_str(), name, read_run_json_status(v.dir).c_str(), v.dir.c_str());
          ++failed;
          break;
        case Plan::stuck:
          std::fprintf(stderr,
                       "sweep: %s=%s has output but no checkpoint to resume from, left as it is; start it over "
                       "with --force -> %s\n",
                       key.c_str(), name, v.dir.c_str());
          ++failed;
          break;
        case Plan::start:
        case Plan::resume:
          to_run.push_back(&v);
          resumes.push_back(plan == Plan::resume);
          break;
      }
    }
    while (next < to_run.size() || !running.empty()) {
      if (next < to_run.size() && static_cast<int>(running.size()) < jobs) {
        const Variant& v = *to_run[next];
        const bool resume = resumes[next++];
        std::fprintf(stderr, "sweep: %s %s=%s\n", resume ? "resuming" : "starting", key.c_str(), v.value.c_str());
        running[start_run(exe, *opt, key, v, resume)] = &v;
      } else {
        wait_one();
      }
    }
    std::fprintf(stderr, "sweep: %zu of %zu runs completed in %s\n", variants.size() - failed, variants.size(),
                 opt->out.c_str());
    return failed == 0 ? exit_ok : exit_other;
  };
}

}  // namespace pancake::app
