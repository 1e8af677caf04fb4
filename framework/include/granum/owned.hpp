#pragma once
// Objects made by a plugin's factory keep that plugin's library loaded for as long as they live: the deleter holds
// a reference to the library and runs the destructor (code inside the library) before letting go
// (Boost.DLL tutorial8 pattern; ARCHITECTURE.md pitfall 1). Objects made directly in C++ have an empty holder.
#include <memory>

namespace granum {

template <class I>
struct LibraryHoldingDeleter {
  std::shared_ptr<const void> library;  // keeps the shared library mapped
  void operator()(I* p) const noexcept { delete p; }
};

template <class I>
using Owned = std::unique_ptr<I, LibraryHoldingDeleter<I>>;

template <class I>
Owned<I> own(std::unique_ptr<I> p, std::shared_ptr<const void> library = nullptr) {
  return Owned<I>(p.release(), LibraryHoldingDeleter<I>{std::move(library)});
}

}  // namespace granum
