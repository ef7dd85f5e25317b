// SPDX-License-Identifier: BSD-3-Clause
// What the binding files share: the Mapper's state and the handle a Python Tree holds.
#pragma once

#include <octoray/mapper.hpp>
#include <octoray/octree.hpp>

#include <pybind11/pybind11.h>

#include <memory>
#include <mutex>
#include <utility>

namespace octoray::python {

namespace py = pybind11;

/// @brief A Mapper and the lock that keeps it to one thread at a time: its calls run with
/// the GIL released, so two Python threads could otherwise reach it together.
struct MapperState {
  template <typename... Args>
  explicit MapperState(Args&&... args) : mapper(std::forward<Args>(args)...) {}
  Mapper mapper;
  std::recursive_mutex mutex;  // recursive: a == b may read one mapper twice
};

/// @brief The tree a Python `Tree` shows: a Mapper's live tree (every inserted scan merged
/// when it is read) or a tree of its own (read from a file).
class TreeHandle {
 public:
  explicit TreeHandle(std::shared_ptr<MapperState> mapper) : mapper_(std::move(mapper)) {}
  explicit TreeHandle(Octree tree) : owned_(std::make_shared<Octree>(std::move(tree))) {}

  /// @brief Calls `read(const Octree&)` with the tree, holding the Mapper's lock; call
  /// it with the GIL released when the work is long.
  template <typename Read>
  decltype(auto) read(Read&& read) const {
    if (owned_) return read(static_cast<const Octree&>(*owned_));
    std::lock_guard lock(mapper_->mutex);
    return read(static_cast<const Octree&>(mapper_->mapper.tree()));
  }

 private:
  std::shared_ptr<MapperState> mapper_;
  std::shared_ptr<Octree> owned_;
};

void bind_mapper(py::module_& module);
void bind_tree(py::module_& module);
void bind_scans(py::module_& module);
void bind_mls(py::module_& module);
void bind_elevation(py::module_& module);

}  // namespace octoray::python
