// SPDX-License-Identifier: LGPL-3.0-or-later
// Shared plumbing of the command-line tools: argument parsing, exit codes, progress bar.
// Tools only; the library itself never prints or reads files.
#ifndef DEFORMABLE_SHAPES_COMMAND_LINE_H
#define DEFORMABLE_SHAPES_COMMAND_LINE_H

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace command_line {

// Exit codes shared by every tool.
enum Exit_code { exit_ok = 0, exit_bad_input = 1, exit_failure = 2 };

// Thrown for anything wrong with what the user gave: exit code 1.
struct Bad_input : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Thrown when valid input could not be processed (a diverging flow, ...): exit code 2.
struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A declared flag: "--name VALUE" (takes_value) or "--name" (a switch); may repeat.
struct Flag {
  std::string name;
  std::string value_name;  // empty for a switch
  std::string help;
};

// Parses "positional... --flag value --switch" against declared flags; rejects unknown flags.
class Arguments {
public:
  Arguments(std::string tool, std::string synopsis, std::string description,
            std::vector<Flag> flags)
      : tool_(std::move(tool)), synopsis_(std::move(synopsis)),
        description_(std::move(description)), flags_(std::move(flags)) {
    flags_.push_back({"help", "", "print this help and exit"});
    flags_.push_back({"quiet", "", "no progress bar"});
  }

  void parse(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
      std::string a = argv[i];
      if (a.size() > 2 && a.compare(0, 2, "--") == 0) {
        std::string name = a.substr(2), value;
        auto eq = name.find('=');
        bool inline_value = eq != std::string::npos;
        if (inline_value) { value = name.substr(eq + 1); name = name.substr(0, eq); }
        const Flag* f = find(name);
        if (!f) throw Bad_input(tool_ + ": unknown option --" + name + " (see --help)");
        if (!f->value_name.empty() && !inline_value) {
          if (i + 1 >= argc) throw Bad_input(tool_ + ": option --" + name + " needs a value");
          value = argv[++i];
        }
        values_[name].push_back(value);
      } else if (a == "-o") {
        if (i + 1 >= argc) throw Bad_input(tool_ + ": -o needs a file name");
        values_["o"].push_back(argv[++i]);
      } else {
        positional_.push_back(a);
      }
    }
  }

  bool help_requested() const { return has("help"); }
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  const std::vector<std::string>& positional() const { return positional_; }

  std::string get(const std::string& name, const std::string& fallback = "") const {
    auto it = values_.find(name);
    return it == values_.end() ? fallback : it->second.back();
  }
  std::vector<std::string> all(const std::string& name) const {
    auto it = values_.find(name);
    return it == values_.end() ? std::vector<std::string>{} : it->second;
  }
  double get_double(const std::string& name, double fallback) const {
    if (!has(name)) return fallback;
    return to_double(get(name), "--" + name);
  }
  long get_int(const std::string& name, long fallback) const {
    if (!has(name)) return fallback;
    const std::string s = get(name);
    try {
      std::size_t used = 0;
      long v = std::stol(s, &used);
      if (used != s.size()) throw std::invalid_argument(s);
      return v;
    } catch (const std::exception&) {
      throw Bad_input(tool_ + ": --" + name + " expects an integer, got '" + s + "'");
    }
  }
  double to_double(const std::string& s, const std::string& what) const {
    try {
      std::size_t used = 0;
      double v = std::stod(s, &used);
      if (used != s.size() || !std::isfinite(v)) throw std::invalid_argument(s);
      return v;
    } catch (const std::exception&) {
      throw Bad_input(tool_ + ": " + what + " expects a finite number, got '" + s + "'");
    }
  }

  void print_help(std::ostream& os) const {
    os << "Usage: " << tool_ << " " << synopsis_ << "\n\n" << description_ << "\n\nOptions:\n";
    for (const Flag& f : flags_) {
      std::string left = "  --" + f.name + (f.value_name.empty() ? "" : " " + f.value_name);
      os << left << std::string(left.size() < 30 ? 30 - left.size() : 1, ' ') << f.help << "\n";
    }
    os << "\nExit codes: 0 success, 1 bad input, 2 processing failure.\n";
  }

  const std::string& tool() const { return tool_; }

private:
  const Flag* find(const std::string& name) const {
    for (const Flag& f : flags_)
      if (f.name == name) return &f;
    return nullptr;
  }
  std::string tool_, synopsis_, description_;
  std::vector<Flag> flags_;
  std::vector<std::string> positional_;
  std::map<std::string, std::vector<std::string>> values_;
};

// A progress bar on stderr, drawn only when stderr is a terminal and not --quiet.
class Progress_bar {
public:
  Progress_bar(std::string label, bool quiet)
      : label_(std::move(label)), enabled_(!quiet && isatty(fileno(stderr))) {}
  ~Progress_bar() { finish(); }
  // fraction in [0,1]; text is a short status (e.g. the energy).
  void update(double fraction, const std::string& text = "") {
    if (!enabled_) return;
    const int width = 30;
    int filled = static_cast<int>(std::round(std::clamp(fraction, 0.0, 1.0) * width));
    std::fprintf(stderr, "\r%s [%s%s] %3d%% %s\033[K", label_.c_str(),
                 std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(),
                 static_cast<int>(std::round(100 * std::clamp(fraction, 0.0, 1.0))), text.c_str());
    drawn_ = true;
  }
  void finish() {
    if (enabled_ && drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
};

// Wall-clock seconds since construction.
class Stopwatch {
public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// Runs a tool body, mapping exceptions to the shared exit codes and messages on stderr.
template <class Body>
int run_tool(const char* tool, Body&& body) {
  try {
    return body();
  } catch (const Bad_input& e) {
    std::cerr << e.what() << "\n";
    return exit_bad_input;
  } catch (const Failure& e) {
    std::cerr << e.what() << "\n";
    return exit_failure;
  } catch (const std::invalid_argument& e) {
    std::cerr << tool << ": " << e.what() << "\n";
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << tool << ": failed: " << e.what() << "\n";
    return exit_failure;
  }
}

}  // namespace command_line

#endif
