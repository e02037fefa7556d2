// registry.hpp: how binding files attach themselves to the extension module.
//
// Each src_cpp/bindings/*_bindings.cpp defines a static BindingRegistrar holding its
// register function; module.cpp runs them all, in a fixed (name) order, when Python imports
// incremesh._core. Adding a binding file therefore never touches module.cpp.
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <utility>
#include <vector>

namespace incremesh {

using BindingFn = void (*)(pybind11::module_&);
std::vector<std::pair<std::string, BindingFn>>& binding_registry();

struct BindingRegistrar {
  // `order` sorts registration (lower first): types that others use register first.
  BindingRegistrar(const char* name, BindingFn f) { binding_registry().emplace_back(name, f); }
  explicit BindingRegistrar(BindingFn f) : BindingRegistrar("~", f) {}
};

}  // namespace incremesh
