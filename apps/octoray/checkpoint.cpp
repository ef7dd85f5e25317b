// SPDX-License-Identifier: BSD-3-Clause
#include "checkpoint.hpp"

#include "io/atomic_file.hpp"
#include "io/input_file.hpp"

#include <octoray/io.hpp>

#include <zlib.h>

#include <cinttypes>
#include <cstdio>
#include <iterator>
#include <sstream>
#include <vector>

namespace octoray::cli {

namespace {

const char* const kSidecarFirstLine = "octoray map checkpoint 2";
// The parameters name every input: a few MB holds a run over a million files.
constexpr std::uint64_t kMaxSidecarBytes = 64u << 20;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::uint32_t crc32_of(const std::string& bytes) {
  uLong crc = crc32(0L, Z_NULL, 0);
  for (std::size_t done = 0; done < bytes.size();) {  // zlib takes 32-bit lengths
    const auto chunk = static_cast<uInt>(std::min<std::size_t>(bytes.size() - done, 1u << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(bytes.data() + done), chunk);
    done += chunk;
  }
  return static_cast<std::uint32_t>(crc);
}

std::string read_whole(const std::filesystem::path& path) {
  std::ifstream in = detail::open_input_file(path);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError(path.string() + ": read failed");
  return bytes;
}

std::string hex(std::uint32_t value) {
  char text[9];
  std::snprintf(text, sizeof text, "%08" PRIx32, value);
  return text;
}

/// What a sidecar records, its own checksum verified.
struct Sidecar {
  std::uint64_t scans_done = 0;
  char slot = 0;
  std::uint64_t tree_bytes = 0;
  std::string tree_crc;
  std::vector<std::string> parameters;
};

Sidecar parse_sidecar(const std::filesystem::path& path) {
  const std::string name = path.string();
  if (detail::check_input_file(path) > kMaxSidecarBytes)
    throw IoError(name + ": larger than any checkpoint sidecar (damaged?)");
  const std::string text = read_whole(path);
  const std::size_t last_line = text.rfind("crc32 ", text.empty() ? 0 : text.size() - 1);
  if (last_line == std::string::npos || text.back() != '\n' || (last_line > 0 && text[last_line - 1] != '\n') ||
      text.substr(last_line + 6, text.size() - last_line - 7) != hex(crc32_of(text.substr(0, last_line))))
    throw IoError(name + ": checksum mismatch: the checkpoint was edited or damaged; refusing to resume (remove it "
                         "to start over)");
  const std::vector<std::string> lines = lines_of(text.substr(0, last_line));
  Sidecar sidecar;
  char slot = 0, crc[9] = {};
  const bool well_formed =
      lines.size() >= 5 && lines[0] == kSidecarFirstLine &&
      std::sscanf(lines[1].c_str(), "scans_done %" SCNu64, &sidecar.scans_done) == 1 &&
      std::sscanf(lines[2].c_str(), "tree %c %" SCNu64 " %8s", &slot, &sidecar.tree_bytes, crc) == 3 &&
      (slot == 'a' || slot == 'b') && lines[3] == "parameters";
  if (!well_formed) throw IoError(name + ": not an octoray checkpoint sidecar of this version");
  sidecar.slot = slot;
  sidecar.tree_crc = crc;
  sidecar.parameters.assign(lines.begin() + 4, lines.end());
  return sidecar;
}

}  // namespace

Checkpoints::Checkpoints(const std::filesystem::path& output, std::string parameters)
    : output_(output), sidecar_(output.string() + ".checkpoint"), parameters_(std::move(parameters)) {}

std::filesystem::path Checkpoints::slot_path(char slot) const {
  return output_.string() + ".checkpoint-" + slot + ".ot";
}

void Checkpoints::write(const Octree& tree, std::uint64_t scans_done) {
  const char slot = current_slot_ == 'a' ? 'b' : 'a';
  const std::filesystem::path tree_file = slot_path(slot);
  write_ot(tree, tree_file);
  const std::string tree_bytes = read_whole(tree_file);
  std::ostringstream text;
  text << kSidecarFirstLine << "\nscans_done " << scans_done << "\ntree " << slot << " " << tree_bytes.size() << " "
       << hex(crc32_of(tree_bytes)) << "\nparameters\n" << parameters_;
  const std::string body = text.str();
  detail::write_atomically(sidecar_, [&](std::ostream& out) { out << body << "crc32 " << hex(crc32_of(body)) << "\n"; });
  std::error_code ignored;  // a stale tree left behind wastes disk, it breaks nothing
  if (current_slot_ != 0) std::filesystem::remove(slot_path(current_slot_), ignored);
  current_slot_ = slot;
}

Resumed Checkpoints::resume(double resolution_m, const LogOddsParams& params) {
  const std::string name = sidecar_.string();
  std::error_code missing;
  if (!std::filesystem::exists(sidecar_, missing))
    throw IoError(name + ": no checkpoint to resume from (run without --resume to start over)");
  const Sidecar sidecar = parse_sidecar(sidecar_);

  const std::vector<std::string> expected = lines_of(parameters_);
  const std::vector<std::string>& recorded = sidecar.parameters;
  for (std::size_t i = 0; i < std::max(expected.size(), recorded.size()); ++i) {
    const std::string was = i < recorded.size() ? recorded[i] : "(nothing)";
    const std::string now = i < expected.size() ? expected[i] : "(nothing)";
    if (was != now)
      throw IoError(name + ": made with '" + was + "' where this run has '" + now +
                    "': refusing to resume (remove the checkpoint to start over)");
  }

  const std::filesystem::path tree_file = slot_path(sidecar.slot);
  const std::string tree_bytes = read_whole(tree_file);
  if (tree_bytes.size() != sidecar.tree_bytes || hex(crc32_of(tree_bytes)) != sidecar.tree_crc)
    throw IoError(tree_file.string() + ": not the tree its checkpoint " + name +
                  " describes (size or checksum differs): refusing to resume");
  current_slot_ = sidecar.slot;
  // read_tree takes the resolution from the .ot header, printed to 6 digits as OctoMap
  // prints it; the tree continues at the run's exact resolution, node for node.
  const Octree read = read_tree(tree_file, params);
  std::vector<PreorderNode> nodes;
  read.for_each_node_preorder([&](const PreorderNode& node) { nodes.push_back(node); });
  Resumed resumed{Octree(resolution_m, params), sidecar.scans_done};
  if (!nodes.empty()) {
    std::size_t next = 0;
    resumed.tree = Octree::from_preorder(resolution_m, params, [&] { return nodes[next++]; });
  }
  return resumed;
}

void Checkpoints::remove() {
  std::error_code ignored;  // the output is written: leftovers are only clutter
  std::filesystem::remove(sidecar_, ignored);
  if (current_slot_ != 0) std::filesystem::remove(slot_path(current_slot_), ignored);
  current_slot_ = 0;
  // Writes of earlier runs that a kill interrupted, to either file of the checkpoint.
  for (const std::filesystem::path& file : {sidecar_, slot_path('a'), slot_path('b')})
    detail::remove_stale_temporaries(file);
}

}  // namespace octoray::cli
