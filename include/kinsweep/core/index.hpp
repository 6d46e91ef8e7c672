// Typed indices into a Model's frames, joints, inputs, bodies and pairs, in the style of
// Drake's TypeSafeIndex: a FrameIndex cannot be passed where a BodyIndex is expected,
// nor made from a raw int without saying so. They read as an int (comparisons, printing,
// arithmetic), so code that only reads an index needs no cast.
#pragma once

#include <cstddef>
#include <functional>

namespace kinsweep {

template <class Tag>
class TypeSafeIndex {
 public:
  /// Invalid (-1): "none", as a root frame's parent or a fixed joint's input.
  constexpr TypeSafeIndex() = default;
  constexpr explicit TypeSafeIndex(int value) : value_(value) {}
  /// One kind of index is never another: FrameIndex(joint_index) does not compile.
  template <class Other>
  TypeSafeIndex(TypeSafeIndex<Other>) = delete;

  constexpr operator int() const { return value_; }
  /// For std containers indexed by size_t; valid indices only.
  constexpr std::size_t index() const { return static_cast<std::size_t>(value_); }
  constexpr bool is_valid() const { return value_ >= 0; }

  constexpr TypeSafeIndex& operator++() {
    ++value_;
    return *this;
  }
  constexpr TypeSafeIndex operator++(int) {
    TypeSafeIndex old = *this;
    ++value_;
    return old;
  }

 private:
  int value_ = -1;
};

using FrameIndex = TypeSafeIndex<struct FrameTag>;
using JointIndex = TypeSafeIndex<struct JointTag>;
using InputIndex = TypeSafeIndex<struct InputTag>;
using BodyIndex = TypeSafeIndex<struct BodyTag>;
using PairIndex = TypeSafeIndex<struct PairTag>;

/// [0, n) as indices of one kind: `for (JointIndex j : indices<JointIndex>(model.joints().size()))`.
template <class Index>
class IndexRange {
 public:
  constexpr explicit IndexRange(std::size_t n) : n_(static_cast<int>(n)) {}
  struct iterator {
    int i;
    constexpr Index operator*() const { return Index(i); }
    constexpr iterator& operator++() {
      ++i;
      return *this;
    }
    constexpr bool operator!=(const iterator& o) const { return i != o.i; }
  };
  constexpr iterator begin() const { return {0}; }
  constexpr iterator end() const { return {n_}; }

 private:
  int n_;
};

template <class Index>
constexpr IndexRange<Index> indices(std::size_t n) {
  return IndexRange<Index>(n);
}

}  // namespace kinsweep

template <class Tag>
struct std::hash<kinsweep::TypeSafeIndex<Tag>> {
  std::size_t operator()(kinsweep::TypeSafeIndex<Tag> i) const noexcept { return std::hash<int>{}(int(i)); }
};
