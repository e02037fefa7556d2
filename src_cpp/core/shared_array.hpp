// shared_array.hpp: a flat, read-mostly array whose storage some other object owns.
//
// Owns: nothing geometric; only the lifetime of a result buffer. The mesher's largest result,
// the tetrahedra, is written over the 3D kernel's slot array in place
// (Triangulation3D::write_rows_in_place) instead of into a second array as large; the slot
// array then outlives the kernel as the result's storage, and the Python binding hands that
// same storage to numpy without a copy.
#pragma once

#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

namespace incremesh {

template <class T>
class SharedArray {
 public:
  SharedArray() = default;
  // n values at data, alive as long as a copy of owner is.
  SharedArray(std::shared_ptr<void> owner, T* data, size_t n) : owner_(std::move(owner)), data_(data), size_(n) {}
  // Takes over a vector's storage (no copy).
  explicit SharedArray(std::vector<T> v) {
    auto held = std::make_shared<std::vector<T>>(std::move(v));
    data_ = held->data();
    size_ = held->size();
    owner_ = std::move(held);
  }

  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  T* data() { return data_; }
  const T* data() const { return data_; }
  T& operator[](size_t i) { return data_[i]; }
  const T& operator[](size_t i) const { return data_[i]; }
  const std::shared_ptr<void>& owner() const { return owner_; }

 private:
  std::shared_ptr<void> owner_;
  T* data_ = nullptr;
  size_t size_ = 0;
};

}  // namespace incremesh
