// SPDX-License-Identifier: BSD-3-Clause
#include "checkpoint.hpp"

#include "io/atomic_file.hpp"

#include <octoray/io.hpp>

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

namespace octoray::cli {

namespace {

const char* const kSidecarFirstLine = "octoray map checkpoint 1";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace

Checkpoints::Checkpoints(const std::filesystem::path& output, std::string parameters)
    : output_(output), sidecar_(output.string() + ".checkpoint"), parameters_(std::move(parameters)) {}

std::filesystem::path Checkpoints::tree_path(std::uint64_t scans_done) const {
  return output_.string() + ".checkpoint-" + std::to_string(scans_done) + ".ot";
}

void Checkpoints::write(const Octree& tree, std::uint64_t scans_done) {
  const std::filesystem::path tree_file = tree_path(scans_done);
  write_ot(tree, tree_file);
  detail::write_atomically(sidecar_, [&](std::ostream& out) {
    out << kSidecarFirstLine << "\nscans_done " << scans_done << "\ntree " << tree_file.filename().string()
        << "\nparameters\n" << parameters_;
  });
  std::error_code ignored;  // a stale tree left behind wastes disk, it breaks nothing
  if (!current_tree_.empty() && current_tree_ != tree_file) std::filesystem::remove(current_tree_, ignored);
  current_tree_ = tree_file;
}

Resumed Checkpoints::resume(double resolution_m, const LogOddsParams& params) {
  const std::string name = sidecar_.string();
  std::ifstream in(sidecar_, std::ios::binary);
  if (!in) throw IoError(name + ": no checkpoint to resume from (run without --resume to start over)");
  std::ostringstream text;
  text << in.rdbuf();
  const std::vector<std::string> lines = lines_of(text.str());
  std::uint64_t scans_done = 0;
  std::string tree_name;
  const bool well_formed = lines.size() >= 4 && lines[0] == kSidecarFirstLine &&
                           std::sscanf(lines[1].c_str(), "scans_done %" SCNu64, &scans_done) == 1 &&
                           lines[2].rfind("tree ", 0) == 0 && lines[3] == "parameters";
  if (!well_formed) throw IoError(name + ": not an octoray checkpoint sidecar (damaged?)");
  tree_name = lines[2].substr(5);

  const std::vector<std::string> expected = lines_of(parameters_);
  const std::vector<std::string> recorded(lines.begin() + 4, lines.end());
  for (std::size_t i = 0; i < std::max(expected.size(), recorded.size()); ++i) {
    const std::string was = i < recorded.size() ? recorded[i] : "(nothing)";
    const std::string now = i < expected.size() ? expected[i] : "(nothing)";
    if (was != now)
      throw IoError(name + ": made with '" + was + "' where this run has '" + now +
                    "': refusing to resume (remove the checkpoint to start over)");
  }

  remove_interrupted_writes();
  // read_tree takes the resolution from the .ot header, printed to 6 digits as OctoMap
  // prints it; the tree continues at the run's exact resolution, node for node.
  current_tree_ = sidecar_.parent_path() / tree_name;
  const Octree read = read_tree(current_tree_, params);
  std::vector<PreorderNode> nodes;
  read.for_each_node_preorder([&](const PreorderNode& node) { nodes.push_back(node); });
  Resumed resumed{Octree(resolution_m, params), scans_done};
  if (!nodes.empty()) {
    std::size_t next = 0;
    resumed.tree = Octree::from_preorder(resolution_m, params, [&] { return nodes[next++]; });
  }
  return resumed;
}

void Checkpoints::remove_interrupted_writes() const {
  // A kill in the middle of a write leaves its hidden temporary (see detail::write_atomically).
  const std::string prefix = "." + output_.filename().string() + ".checkpoint";
  const std::filesystem::path folder = output_.parent_path().empty() ? "." : output_.parent_path();
  std::error_code ignored;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ignored)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && name.find(".tmp") != std::string::npos)
      std::filesystem::remove(entry.path(), ignored);
  }
}

void Checkpoints::remove() {
  std::error_code ignored;  // the output is written: leftovers are only clutter
  std::filesystem::remove(sidecar_, ignored);
  if (!current_tree_.empty()) std::filesystem::remove(current_tree_, ignored);
}

}  // namespace octoray::cli
