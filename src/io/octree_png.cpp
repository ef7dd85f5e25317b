// SPDX-License-Identifier: BSD-3-Clause
// Pictures of an octree at one depth: each pixel is a node of that depth; a coarser
// (pruned) leaf paints every pixel it covers.
#include "io/png_file.hpp"
#include "io/view_depth.hpp"
#include "mls/mls_colours.hpp"

#include <octoray/io.hpp>
#include <octoray/octree_views.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace octoray {

namespace {

constexpr Rgb kOccupied{0, 0, 0}, kFree{255, 255, 255}, kUnknown{128, 128, 128};

/// Finest keys a leaf covers on one axis: [lower, lower + span).
struct KeySpan {
  int lower = 0, span = 1;
};
KeySpan key_span(const LeafView& leaf, int axis) {
  const int span = 1 << (kTreeDepth - leaf.depth);
  return {leaf.key[axis] & ~(span - 1), span};  // the centre key lies in the upper half
}

/// The pixel grid: nodes of the view's depth over the leaves' bounds, north up.
class PixelGrid {
 public:
  PixelGrid(const Octree& tree, int depth, const std::filesystem::path& path) : shift_(kTreeDepth - depth) {
    int low[2] = {std::numeric_limits<int>::max(), std::numeric_limits<int>::max()}, high[2] = {-1, -1};
    for (const LeafView& leaf : tree.leaves(depth))
      for (int axis = 0; axis < 2; ++axis) {
        const KeySpan s = key_span(leaf, axis);
        low[axis] = std::min(low[axis], s.lower >> shift_);
        high[axis] = std::max(high[axis], (s.lower + s.span - 1) >> shift_);
      }
    if (high[0] < 0) throw IoError(path.string() + ": the map is empty, nothing to render");
    min_x_ = low[0];
    max_y_ = high[1];
    width_ = static_cast<std::size_t>(high[0] - low[0] + 1);
    height_ = static_cast<std::size_t>(high[1] - low[1] + 1);
    detail::check_png_size(path, width_, height_, "nodes at depth " + std::to_string(depth));
  }
  std::size_t width() const { return width_; }
  std::size_t height() const { return height_; }
  /// Calls `paint(pixel index)` for every pixel the leaf covers.
  template <class Paint>
  void cover(const LeafView& leaf, Paint&& paint) const {
    const KeySpan sx = key_span(leaf, 0), sy = key_span(leaf, 1);
    for (int y = sy.lower >> shift_; y <= (sy.lower + sy.span - 1) >> shift_; ++y)
      for (int x = sx.lower >> shift_; x <= (sx.lower + sx.span - 1) >> shift_; ++x)
        paint(static_cast<std::size_t>(max_y_ - y) * width_ + static_cast<std::size_t>(x - min_x_));
  }

 private:
  int shift_;
  int min_x_ = 0, max_y_ = 0;
  std::size_t width_ = 0, height_ = 0;
};

void put(detail::RgbImage& image, std::size_t pixel, Rgb colour) {
  uint8_t* p = &image.pixels[pixel * 3];
  p[0] = colour.r;
  p[1] = colour.g;
  p[2] = colour.b;
}

detail::RgbImage render_slice(const Octree& tree, const PixelGrid& grid, const OctreeView& view,
                              const std::filesystem::path& path) {
  const auto key = tree.coord_to_key(Eigen::Vector3d(0.0, 0.0, *view.slice_z_m));
  if (!key) {
    std::ostringstream message;
    message << path.string() << ": slice height " << *view.slice_z_m << " m is outside the map's key range";
    throw IoError(message.str());
  }
  detail::RgbImage image(static_cast<uint32_t>(grid.width()), static_cast<uint32_t>(grid.height()), kUnknown.r);
  const KeyBox slab{Key{0, 0, key->z}, Key{65535, 65535, key->z}};
  for (const LeafView& leaf : tree.leaves_in(slab, view.depth)) {
    // The box test also takes nodes whose upper face touches the slab (OctoMap's rule).
    const KeySpan sz = key_span(leaf, 2);
    if (key->z < sz.lower || key->z >= sz.lower + sz.span) continue;
    const Rgb colour = tree.is_occupied(leaf.log_odds) ? kOccupied : kFree;
    grid.cover(leaf, [&](std::size_t pixel) { put(image, pixel, colour); });
  }
  return image;
}

detail::RgbImage render_top(const Octree& tree, const PixelGrid& grid, int depth) {
  const float unseen = -std::numeric_limits<float>::infinity();
  std::vector<float> top_m(grid.width() * grid.height(), unseen);
  std::vector<bool> seen(top_m.size(), false);
  for (const LeafView& leaf : tree.leaves(depth)) {
    const bool occupied = tree.is_occupied(leaf.log_odds);
    const auto face_m = static_cast<float>(leaf.center_m.z() + 0.5 * leaf.size_m);
    grid.cover(leaf, [&](std::size_t pixel) {
      seen[pixel] = true;
      if (occupied) top_m[pixel] = std::max(top_m[pixel], face_m);
    });
  }
  std::vector<float> heights;
  for (float h : top_m)
    if (h != unseen) heights.push_back(h);
  const auto [low, high] = colour_range(std::move(heights));
  detail::RgbImage image(static_cast<uint32_t>(grid.width()), static_cast<uint32_t>(grid.height()), kUnknown.r);
  for (std::size_t pixel = 0; pixel < top_m.size(); ++pixel) {
    if (top_m[pixel] != unseen)
      put(image, pixel, height_colour((top_m[pixel] - low) / (high - low)));
    else if (seen[pixel])
      put(image, pixel, kFree);
  }
  return image;
}

}  // namespace

void write_octree_png(const Octree& tree, const std::filesystem::path& path, const OctreeView& view) {
  detail::check_view_depth(view.depth);
  const PixelGrid grid(tree, view.depth, path);
  const detail::RgbImage image =
      view.slice_z_m ? render_slice(tree, grid, view, path) : render_top(tree, grid, view.depth);
  detail::write_png(image, path);
}

}  // namespace octoray
