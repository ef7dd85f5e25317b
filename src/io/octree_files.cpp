// SPDX-License-Identifier: BSD-3-Clause
// OctoMap's .ot and .bt files, byte for byte as OcTree::write and OcTree::writeBinary.
#include "io/atomic_file.hpp"
#include "io/binary_tree_body.hpp"
#include "io/input_file.hpp"
#include "io/text_numbers.hpp"
#include "io/tree_header.hpp"

#include <octoray/io.hpp>

#include <fstream>
#include <optional>
#include <stdexcept>
#include <sstream>
#include <string>
#include <vector>

namespace octoray {

namespace {

const char* const kOtFirstLine = "# Octomap OcTree file";
const char* const kBtFirstLine = "# Octomap OcTree binary file";
const char* const kCommentLines =
    "\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n";

}  // namespace

void detail::write_tree_header(std::ostream& out, bool binary, std::size_t node_count, double resolution_m) {
  out << (binary ? kBtFirstLine : kOtFirstLine) << kCommentLines;
  out << "id OcTree\n";
  out << "size " << node_count << "\n";
  out << "res " << resolution_m << "\n";
  out << "data\n";
}

void write_ot(const Octree& tree, const std::filesystem::path& path) {
  detail::write_atomically(path, [&](std::ostream& out) {
    detail::write_tree_header(out, false, tree.node_count(), tree.resolution_m());
    // 5 bytes a node, gathered into blocks: two stream calls a node cost more than the tree walk.
    constexpr std::size_t kBlockBytes = std::size_t{1} << 20;
    std::vector<char> block;
    block.reserve(kBlockBytes);
    tree.for_each_node_preorder([&](const PreorderNode& node) {
      const char* value = reinterpret_cast<const char*>(&node.log_odds);
      block.insert(block.end(), value, value + sizeof(float));
      block.push_back(static_cast<char>(node.child_mask));
      if (block.size() + 5 > kBlockBytes) {
        out.write(block.data(), static_cast<std::streamsize>(block.size()));
        block.clear();
      }
    });
    out.write(block.data(), static_cast<std::streamsize>(block.size()));
  });
}

void write_bt(const Octree& tree, const std::filesystem::path& path) {
  // writeBinary's max-likelihood, pruned tree, read off this tree without copying it.
  const detail::BinaryTreeBody body = detail::binary_tree_body(tree);
  detail::write_atomically(path, [&](std::ostream& out) {
    detail::write_tree_header(out, true, body.node_count, tree.resolution_m());
    out.write(body.bytes.data(), static_cast<std::streamsize>(body.bytes.size()));
  });
}

void write_tree(const Octree& tree, const std::filesystem::path& path) {
  const std::string extension = path.extension().string();
  if (extension == ".bt") write_bt(tree, path);
  else if (extension == ".ot") write_ot(tree, path);
  else throw IoError(path.string() + ": unknown octree extension '" + extension + "' (use .ot or .bt)");
}

namespace {

struct Header {
  std::string id;
  std::size_t size = 0;
  double resolution_m = 0.0;
  bool has_size = false, has_res = false;
};

// OctoMap's header lines are a keyword and a number; anything longer is not a header.
constexpr std::size_t kMaxHeaderLineChars = 4096;
constexpr std::size_t kMaxFirstLineChars = 80;

std::string line_place(const std::string& name, int line_number) { return name + ":" + std::to_string(line_number) + ": "; }

/// A node count as OctoMap writes it: decimal digits only ("-1" is not 2^64 - 1).
bool parse_size(std::istream& fields, std::size_t& size) {
  std::string token, rest;
  if (!(fields >> token) || (fields >> rest)) return false;
  if (token.find_first_not_of("0123456789") != std::string::npos) return false;
  std::istringstream digits(token);
  return static_cast<bool>(digits >> size);
}

Header read_header(std::istream& in, const std::string& name) {
  Header header;
  std::string line;
  int line_number = 1;
  while (detail::read_bounded_line(in, line, kMaxHeaderLineChars, line_place(name, line_number + 1))) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string token;
    fields >> token;
    if (token == "data") {
      if (header.id.empty() || !header.has_size || !header.has_res)
        throw IoError(name + ":" + std::to_string(line_number) + ": header lacks id, size or res");
      if (header.id != "OcTree")
        throw IoError(line_place(name, line_number) + "tree type " + detail::quote_token(header.id) + " is not OcTree");
      if (!(header.resolution_m > 0.0))
        throw IoError(name + ":" + std::to_string(line_number) + ": resolution must be > 0");
      return header;
    }
    bool ok = true;
    if (token == "id") ok = static_cast<bool>(fields >> header.id);
    else if (token == "size") ok = header.has_size = parse_size(fields, header.size);
    else if (token == "res") ok = header.has_res = static_cast<bool>(fields >> header.resolution_m);
    else throw IoError(line_place(name, line_number) + "unknown header line " + detail::quote_token(line));
    if (!ok) throw IoError(line_place(name, line_number) + "bad value in " + detail::quote_token(line));
  }
  throw IoError(name + ": header ends before its 'data' line");
}

/// Reads bytes and names the offset of a short read. The offset is counted, not asked of
/// the stream: tellg() is a seek system call, and a read per node made it most of the time.
class ByteReader {
 public:
  ByteReader(std::istream& in, std::string name)
      : in_(in), name_(std::move(name)), offset_(static_cast<long long>(in.tellg())) {}
  void read(void* out, std::size_t bytes) {
    if (!in_.read(static_cast<char*>(out), static_cast<std::streamsize>(bytes)))
      throw IoError(name_ + ": truncated: node data ends at byte " + std::to_string(offset_));
    offset_ += static_cast<long long>(bytes);
  }
  std::istream& stream() { return in_; }
  long long offset() const { return offset_; }
  const std::string& name() const { return name_; }

 private:
  std::istream& in_;
  std::string name_;
  long long offset_;
};

void expect_end(ByteReader& reader, const Octree& tree, std::size_t header_size) {
  if (tree.node_count() != header_size)
    throw IoError(reader.name() + ": header says size " + std::to_string(header_size) + " but the data holds " +
                  std::to_string(tree.node_count()) + " nodes");
  if (reader.stream().peek() != std::char_traits<char>::eof())
    throw IoError(reader.name() + ": unexpected bytes after the node data at byte " +
                  std::to_string(reader.offset()));
}

/// Reads the 2-byte records of a .bt subtree into pre-order nodes; inner values are set later.
void read_binary_node(ByteReader& reader, const LogOddsParams& params, std::vector<PreorderNode>& nodes,
                      std::size_t self, int depth) {
  if (depth >= kTreeDepth) throw IoError(reader.name() + ": inner node below the finest tree level");
  uint8_t bytes[2];
  reader.read(bytes, 2);
  std::vector<std::pair<int, unsigned>> children;
  uint8_t mask = 0;
  for (int i = 0; i < 8; ++i) {
    const unsigned bits = (bytes[i / 4] >> (2 * (i % 4))) & 3u;
    if (bits == 0) continue;
    mask |= static_cast<uint8_t>(1u << i);
    children.emplace_back(i, bits);
  }
  nodes[self].child_mask = mask;
  for (const auto& [index, bits] : children) {
    nodes.push_back(PreorderNode{bits == 2 ? params.clamp_max : params.clamp_min, 0});
    if (bits == 3) read_binary_node(reader, params, nodes, nodes.size() - 1, depth + 1);
  }
}

Octree from_nodes(double resolution_m, const LogOddsParams& params, const std::vector<PreorderNode>& nodes) {
  std::size_t next = 0;
  return Octree::from_preorder(resolution_m, params, [&] { return nodes.at(next++); });
}

Octree read_tree_file(const std::filesystem::path& path, const LogOddsParams& params) {
  const std::string name = path.string();
  std::ifstream in = detail::open_input_file(path);
  // The first line is one of two known texts: read no more than it could be.
  std::string first_line;
  for (int c; first_line.size() < kMaxFirstLineChars && (c = in.get()) != '\n' && c != std::char_traits<char>::eof();)
    first_line.push_back(static_cast<char>(c));
  if (!first_line.empty() && first_line.back() == '\r') first_line.pop_back();
  const bool binary = first_line.rfind(kBtFirstLine, 0) == 0;
  if (!binary && first_line.rfind(kOtFirstLine, 0) != 0)
    throw IoError(name + ":1: not an OctoMap file (" +
                  (first_line.empty() ? std::string("empty first line") : "first line " + detail::quote_token(first_line)) +
                  ")");
  const Header header = read_header(in, name);
  ByteReader reader(in, name);
  // An empty tree is written as a header alone.
  if (in.peek() == std::char_traits<char>::eof()) {
    if (header.size != 0)
      throw IoError(name + ": header says size " + std::to_string(header.size) + " but there is no node data");
    return Octree(header.resolution_m, params);
  }

  if (!binary) {
    const auto read_node = [&] {
      PreorderNode node;
      reader.read(&node.log_odds, sizeof(float));
      reader.read(&node.child_mask, 1);
      return node;
    };
    std::optional<Octree> tree;
    try {
      tree.emplace(Octree::from_preorder(header.resolution_m, params, read_node));
    } catch (const IoError&) {
      throw;
    } catch (const std::runtime_error& error) {
      // from_preorder's own structural check (children below level 16): name the place.
      throw IoError(name + ": byte " + std::to_string(reader.offset()) + ": " + error.what());
    }
    expect_end(reader, *tree, header.size);
    return std::move(*tree);
  }

  std::vector<PreorderNode> nodes{PreorderNode{params.clamp_max, 0}};
  read_binary_node(reader, params, nodes, 0, 0);
  Octree tree = from_nodes(header.resolution_m, params, nodes);
  // As OcTree::readBinaryNode: inner nodes take the max of their children, the root
  // stays at clamp_max.
  tree.update_inner_occupancy();
  tree.set_log_odds(*tree.root(), params.clamp_max);
  expect_end(reader, tree, header.size);
  return tree;
}

}  // namespace

Octree read_tree(const std::filesystem::path& path, const LogOddsParams& params) {
  return detail::naming_out_of_memory(path, [&] { return read_tree_file(path, params); });
}

}  // namespace octoray
