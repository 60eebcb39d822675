#pragma once
// Basic scalar, vector and id types shared by the whole engine.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include <cstdint>
#include <functional>
#include <limits>

namespace evenmesh {

using Scalar = double;
using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
using Vec3f = Eigen::Matrix<float, 3, 1>;

inline constexpr std::uint32_t kInvalidIndex = std::numeric_limits<std::uint32_t>::max();

/// A typed 32-bit index. Distinct tags make a VertexId and a FaceId different types, so passing one
/// where the other is expected does not compile. Conversion to and from the raw index is explicit.
template <class Tag>
class Id {
 public:
  constexpr Id() = default;
  constexpr explicit Id(std::uint32_t index) : index_(index) {}

  /// The raw index; kInvalidIndex for an invalid id.
  [[nodiscard]] constexpr std::uint32_t idx() const { return index_; }
  [[nodiscard]] constexpr bool valid() const { return index_ != kInvalidIndex; }
  constexpr explicit operator bool() const { return valid(); }

  constexpr auto operator<=>(const Id&) const = default;

 private:
  std::uint32_t index_ = kInvalidIndex;
};

using VertexId = Id<struct VertexTag>;
using HalfedgeId = Id<struct HalfedgeTag>;
using FaceId = Id<struct FaceTag>;
/// An undirected edge, named by the smaller index of its two halfedges (the only one on a boundary).
using EdgeId = Id<struct EdgeTag>;

}  // namespace evenmesh

template <class Tag>
struct std::hash<evenmesh::Id<Tag>> {
  std::size_t operator()(evenmesh::Id<Tag> id) const noexcept { return std::hash<std::uint32_t>{}(id.idx()); }
};
