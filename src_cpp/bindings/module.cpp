// module.cpp: the extension module incremesh._core; runs every registered binding.
#include <algorithm>

#include "bindings/registry.hpp"

namespace incremesh {
std::vector<std::pair<std::string, BindingFn>>& binding_registry() {
  static std::vector<std::pair<std::string, BindingFn>> registry;
  return registry;
}
}  // namespace incremesh

PYBIND11_MODULE(_core, m) {
  m.doc() = "incremesh compiled core: exact predicates, Delaunay kernels, meshers";
  auto& reg = incremesh::binding_registry();
  // Deterministic order: by name, stable (registrars without a name sort last).
  std::stable_sort(reg.begin(), reg.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  for (auto& entry : reg) entry.second(m);
}
