// SPDX-License-Identifier: BSD-3-Clause
// The public backend functions, answered by the backend table.
#include <octoray/backend.hpp>

#include "core/backend_table.hpp"

#include <octoray/config.hpp>

#include <stdexcept>

namespace octoray {

using detail::backend_entry;
using detail::backend_table;
using detail::BackendEntry;

namespace detail {

const BackendEntry& backend_entry(Backend backend) {
  for (const BackendEntry& entry : backend_table())
    if (entry.backend == backend) return entry;
  throw std::invalid_argument("no backend table row for backend " + std::to_string(static_cast<int>(backend)));
}

std::unique_ptr<UpdateStage> make_update_stage(Backend backend, const TraversalParams& traversal, int threads,
                                               int device_index) {
  const BackendEntry& entry = backend_entry(backend);
  if (const std::string why = entry.unavailable_reason(); !why.empty())
    throw std::runtime_error("backend '" + std::string(entry.name) + "' is not available: " + why);
  if (traversal.bbx && !entry.bounding_box_limit)
    throw InvalidConfig("bbx", "backend '" + std::string(entry.name) +
                                   "' cannot apply a bounding-box limit (use serial or tbb)");
  return entry.make_stage(StageOptions{traversal, threads, device_index});
}

std::unique_ptr<GridCaster> make_grid_caster(Backend backend, int device_index) {
  const BackendEntry& entry = backend_entry(backend);
  if (const std::string why = entry.unavailable_reason(); !why.empty())
    throw std::runtime_error("backend '" + std::string(entry.name) + "' is not available: " + why);
  return entry.make_grid_caster ? entry.make_grid_caster(device_index) : nullptr;
}

}  // namespace detail

std::string_view to_string(Backend backend) {
  if (backend == Backend::automatic) return "auto";
  for (const BackendEntry& entry : backend_table())
    if (entry.backend == backend) return entry.name;
  return "unknown";
}

std::optional<Backend> parse_backend(std::string_view name) {
  if (name == "auto") return Backend::automatic;
  for (const BackendEntry& entry : backend_table())
    if (name == entry.name) return entry.backend;
  return std::nullopt;
}

std::vector<Backend> all_backends() {
  std::vector<Backend> backends;
  for (const BackendEntry& entry : backend_table()) backends.push_back(entry.backend);
  return backends;
}

std::string_view backend_help(Backend backend) {
  if (backend == Backend::automatic) return "the best available here, as `octoray devices` says";
  return backend_entry(backend).help;
}

std::string backend_unavailable_reason(Backend backend) {
  return backend == Backend::automatic ? std::string() : backend_entry(backend).unavailable_reason();
}

bool backend_available(Backend backend) { return backend_unavailable_reason(backend).empty(); }

Backend resolve_backend(Backend backend) {
  if (backend != Backend::automatic) return backend;
  const BackendEntry* best = nullptr;
  for (const BackendEntry& entry : backend_table()) {
    if (entry.auto_rank == 0 || (best != nullptr && entry.auto_rank <= best->auto_rank)) continue;
    if (entry.auto_offer().taken) best = &entry;
  }
  if (best == nullptr) throw std::logic_error("the backend table offers no backend for auto");
  return best->backend;
}

std::string explain_backend(Backend requested) {
  const Backend resolved = resolve_backend(requested);
  const BackendEntry& chosen = backend_entry(resolved);
  std::string line = requested == Backend::automatic ? "backend auto: " : "backend ";
  line += chosen.name;
  if (chosen.auto_offer != nullptr) {
    if (const detail::AutoOffer offer = chosen.auto_offer(); offer.taken && !offer.note.empty()) line += " " + offer.note;
  }
  if (requested != Backend::automatic) return line;
  // Why auto passed over the backends it prefers.
  for (const BackendEntry& entry : backend_table())
    if (entry.auto_rank > chosen.auto_rank) line += " (" + entry.auto_offer().note + ")";
  return line;
}

std::vector<ComputeDevice> list_compute_devices() {
  std::vector<ComputeDevice> devices;
  for (const BackendEntry& entry : backend_table()) {
    if (entry.devices == nullptr) continue;
    for (ComputeDevice& device : entry.devices()) devices.push_back(std::move(device));
  }
  return devices;
}

}  // namespace octoray
