// SPDX-License-Identifier: BSD-3-Clause
#include "cli_checks.hpp"

#include "io/atomic_file.hpp"
#include "io/input_file.hpp"
#include "io/text_numbers.hpp"

#include <octoray/io.hpp>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace octoray::cli {

namespace {

/// The option's text as a number; nothing when it is not one (CLI11 reports that itself).
std::optional<double> number_of(const std::string& text) {
  double value = 0.0;
  const char* begin = text.data() + (text.size() > 1 && text[0] == '+' ? 1 : 0);
  const auto [end, error] = std::from_chars(begin, text.data() + text.size(), value);
  if (end != text.data() + text.size() || error == std::errc::invalid_argument) return std::nullopt;
  if (error == std::errc::result_out_of_range) return HUGE_VAL;  // 1e400: as good as Inf
  return value;
}

std::string shown(const std::string& text) { return detail::quote_token(text); }

CLI::Validator number_check(const std::string& description, const std::function<bool(double)>& accept,
                            const std::string& rule) {
  return CLI::Validator(
      [accept, rule](std::string& text) -> std::string {
        const auto value = number_of(text);
        if (!value) return "";  // not a number: the option's own conversion says so
        if (!std::isfinite(*value)) return "must be a finite number (got " + shown(text) + ")";
        if (!accept(*value)) return rule + " (got " + shown(text) + ")";
        return "";
      },
      description);
}

std::string number_text(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  struct stat sa {}, sb {};
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

}  // namespace

CLI::Validator finite_number() {
  return number_check("", [](double) { return true; }, "");
}

CLI::Validator at_least(double minimum) {
  return number_check(">= " + number_text(minimum), [minimum](double v) { return v >= minimum; },
                      "must be at least " + number_text(minimum));
}

CLI::Validator positive_number() {
  return number_check("> 0", [](double v) { return v > 0.0; }, "must be positive");
}

void check_output(const std::filesystem::path& output, std::initializer_list<const char*> extensions,
                  const std::vector<std::filesystem::path>& inputs) {
  const std::string name = output.string();
  const std::string extension = output.extension().string();
  bool known = false;
  std::string allowed;
  for (const char* e : extensions) {
    known = known || extension == e;
    allowed += (allowed.empty() ? "" : " or ") + std::string(e);
  }
  if (!known)
    throw IoError(name + ": unknown output extension " + detail::quote_token(extension) + " (use " + allowed + ")");
  std::error_code ignored;
  if (std::filesystem::is_directory(output, ignored)) throw IoError(name + ": cannot write: it is a folder");
  for (const auto& input : inputs)
    if (same_file(output, input))
      throw IoError(name + ": is also an input (" + input.string() + "): refusing to write over it");
  const std::filesystem::path target = detail::resolve_output_link(output);
  const std::filesystem::path folder = target.parent_path().empty() ? "." : target.parent_path();
  if (::access(folder.c_str(), W_OK) != 0)
    throw IoError(name + ": cannot write: folder '" + folder.string() + "': " + std::strerror(errno));
  detail::remove_stale_temporaries(output);
}

const std::string& help_footer() {
  static const std::string text =
      "Exit codes: 0 success; 1 compare: the trees differ, bench: a map differs from OctoMap's; 2 bad "
      "arguments, bad input or a failed write (one line 'octoray: ...' names the file); 3 localize: the filter "
      "diverged; 128+N stopped by signal N "
      "(130 Ctrl-C, 143 SIGTERM).\n"
      "Inputs: regular files only (no FIFOs or devices), all checked before the first scan is mapped. .graph "
      "and KITTI .bin scans carry their poses: a .bin named by its scan number (000003.bin) takes line 3 "
      "(from 0) of poses.txt in its folder. --origin and --pose apply to .ply and .xyz scans only. No command "
      "writes over one of its inputs; an output that is a symbolic link is written through the link.";
  return text;
}

void add_help_footers(CLI::App& app) {
  const std::string own = app.get_footer();
  app.footer(own.empty() ? help_footer() : own + "\n" + help_footer());
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) add_help_footers(*sub);
}

}  // namespace octoray::cli
