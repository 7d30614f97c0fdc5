#pragma once
//! \file
//! A std::vector whose growth leaves new elements of a trivial type unwritten: for arrays that are
//! written in full before they are read (a solver's index and value arrays), where value-initialized
//! growth would clear each array once more than needed (on issue 6's patch about 2 MB a map for the
//! multigrid levels alone).

#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace meshfit {

//! std::allocator, except that construction without arguments default-initializes (leaves a
//! double or an int unwritten) instead of value-initializing.
template <class T>
struct UninitializedAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <class U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}  // NOLINT(google-explicit-constructor)
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <class T, class U>
bool operator==(const UninitializedAllocator<T>&, const UninitializedAllocator<U>&) noexcept {
  return true;
}

//! A vector whose resize and size constructor leave new trivial elements unwritten.
template <class T>
using UninitializedVector = std::vector<T, UninitializedAllocator<T>>;

}  // namespace meshfit
