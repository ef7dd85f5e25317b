// SPDX-License-Identifier: BSD-3-Clause
// Hostile .ot and .bt files, several first found by fuzz/fuzz_ot and fuzz/fuzz_bt: each
// gives one IoError naming the file and the place, never another exception, a crash or an
// allocation sized by the header's claims.
#include "support/octomap_oracle.hpp"
#include "support/scratch_dir.hpp"

#include <octoray/io.hpp>

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace octoray {
namespace {

const std::string kOtHeader = "# Octomap OcTree file\nid OcTree\nsize {SIZE}\nres 0.1\ndata\n";
const std::string kBtHeader = "# Octomap OcTree binary file\nid OcTree\nsize {SIZE}\nres 0.1\ndata\n";

std::string header(std::string text, const std::string& size) {
  text.replace(text.find("{SIZE}"), 6, size);
  return text;
}

/// The IoError message of reading `bytes` as a tree file named `name`, or "" when it reads.
std::string read_error(const test::ScratchDir& dir, const std::string& name, const std::string& bytes) {
  try {
    read_tree(dir.write(name, bytes), to_log_odds(MapConfig{}));
  } catch (const IoError& error) {
    return error.what();
  }
  return "";
}

/// .ot records: log-odds 0.5 and the mask; a chain of `depth` inner nodes through child 0.
std::string ot_chain(int depth) {
  std::string bytes;
  const float value = 0.5f;
  for (int level = 0; level <= depth; ++level) {
    bytes.append(reinterpret_cast<const char*>(&value), sizeof value);
    bytes.push_back(level < depth ? '\x01' : '\x00');
  }
  return bytes;
}

// fuzz_ot crash-9ebf061: from_preorder's std::runtime_error escaped read_tree.
TEST(TreeFileErrors, OtChainBelowTheFinestLevelIsAnIoErrorWithItsOffset) {
  test::ScratchDir dir;
  EXPECT_EQ(read_error(dir, "sixteen.ot", header(kOtHeader, "17") + ot_chain(16)), "");
  const std::string text = read_error(dir, "deep.ot", header(kOtHeader, "18") + ot_chain(17));
  EXPECT_NE(text.find("deep.ot: byte "), std::string::npos) << text;
  EXPECT_NE(text.find("below the finest tree level"), std::string::npos) << text;
}

// The reader counts the offset itself (it once asked the stream, a seek per node).
TEST(TreeFileErrors, OtTruncatedOrTrailingBytesNameTheExactOffset) {
  test::ScratchDir dir;
  const std::string head = header(kOtHeader, "3");
  const std::string chain = ot_chain(2);  // 3 records of 5 bytes
  std::string text = read_error(dir, "cut.ot", head + chain.substr(0, chain.size() - 2));
  EXPECT_NE(text.find("cut.ot: truncated: node data ends at byte " + std::to_string(head.size() + 10)),
            std::string::npos)
      << text;
  text = read_error(dir, "long.ot", head + chain + "xy");
  EXPECT_NE(text.find("long.ot: unexpected bytes after the node data at byte " + std::to_string(head.size() + 15)),
            std::string::npos)
      << text;
}

TEST(TreeFileErrors, BtChainBelowTheFinestLevelIsAnIoError) {
  test::ScratchDir dir;
  // Every record says "child 0 is an inner node": the chain never ends in a leaf.
  const std::string text = read_error(dir, "deep.bt", header(kBtHeader, "40") + std::string(40, '\x03'));
  EXPECT_NE(text.find("deep.bt"), std::string::npos) << text;
  EXPECT_NE(text.find("below the finest tree level"), std::string::npos) << text;
}

TEST(TreeFileErrors, HugeSizeClaimWithLittleDataFailsWithoutAllocating) {
  test::ScratchDir dir;
  for (const std::string& size : {std::string("4294967295"), std::string("18446744073709551615")}) {
    SCOPED_TRACE(size);
    std::string text = read_error(dir, "huge.ot", header(kOtHeader, size) + ot_chain(2));
    EXPECT_NE(text.find("huge.ot: header says size " + size), std::string::npos) << text;
    text = read_error(dir, "huge.bt", header(kBtHeader, size) + std::string("\x01\x00", 2));
    EXPECT_NE(text.find("huge.bt: header says size " + size), std::string::npos) << text;
  }
  EXPECT_NE(read_error(dir, "over.ot", header(kOtHeader, "99999999999999999999999")).find("bad value"),
            std::string::npos);
}

TEST(TreeFileErrors, BadResolutionIsRefused) {
  test::ScratchDir dir;
  for (const std::string res : {"0", "-0.1", "nan", "1e999", "abc"}) {
    SCOPED_TRACE(res);
    std::string bytes = header(kOtHeader, "0");
    bytes.replace(bytes.find("res 0.1"), 7, "res " + res);
    EXPECT_NE(read_error(dir, "res.ot", bytes).find("res.ot:"), std::string::npos);
  }
}

// fuzz_ot crash-c780927: not a reader bug, a property of the format. The header prints
// the resolution to 6 significant digits (as OcTree::write does), so a tree read back from
// an .ot has the rounded resolution and the same nodes; writing it again gives the same
// bytes. (The CLI's checkpoints resume at the run's exact resolution for this reason.)
TEST(TreeFileErrors, ResolutionIsWrittenToSixDigitsAsOctoMapWritesIt) {
  test::ScratchDir dir;
  const std::string bytes = header(kOtHeader, "17") + ot_chain(16);
  const Octree tree = read_tree(dir.write("chain.ot", bytes), to_log_odds(MapConfig{}));
  std::vector<PreorderNode> nodes;
  tree.for_each_node_preorder([&](const PreorderNode& node) { nodes.push_back(node); });
  std::size_t next = 0;
  const Octree fine = Octree::from_preorder(1.0 / 15.0, tree.params(), [&] { return nodes[next++]; });
  write_ot(fine, dir.path() / "fine.ot");
  const Octree again = read_tree(dir.path() / "fine.ot", tree.params());
  EXPECT_EQ(again.resolution_m(), 0.0666667);
  EXPECT_EQ(again.node_count(), fine.node_count());
  write_ot(again, dir.path() / "again.ot");
  EXPECT_EQ(test::read_file_bytes((dir.path() / "again.ot").string()),
            test::read_file_bytes((dir.path() / "fine.ot").string()));
}

}  // namespace
}  // namespace octoray
