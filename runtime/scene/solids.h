#pragma once
// Solid modelling (RiSolidBegin/RiSolidEnd): set operations over closed surfaces. A
// "primitive" block's surfaces bound one primitive solid (a leaf), their normals pointing
// out of it; "union", "intersection" and "difference" (the first minus the rest) combine
// the solids inside them. A top-level solid is a tree, which the hider's resolve pass
// evaluates per sample: walking a sample's fragments front to back, a solid's surface is
// seen where crossing it changes whether the sample's ray is inside the tree's result
// (glsl_prelude/resolve.comp).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "slvk_abi.h"

namespace slvk {

// A finished top-level solid: its set operations as a postfix program over its leaves,
// each word an op kind | its argument << abi::kSolidOpShift (a leaf's index, or an
// operation's child count).
struct SolidTree {
  std::vector<uint32_t> program;
  int leaves = 0;
};

// The primitive solid that a primitive bounds: a leaf of a tree (set once the tree's
// outermost SolidEnd is read).
struct SolidLeaf {
  std::shared_ptr<const SolidTree> tree;
  int leaf = 0;
};

class SolidBuilder {
 public:
  // The most leaves one tree holds (a bit each in the resolve pass's state).
  static constexpr int kMaxLeaves = static_cast<int>(abi::kSolidMaxLeaves);
  // SolidBegin and SolidEnd; "" or what was wrong (reported by the caller, which goes on:
  // an unknown operation is taken as "union", a nested block of a primitive solid as
  // part of it, and SolidEnd outside a solid is ignored).
  std::string begin(const std::string& op);
  std::string end();
  bool open() const { return !stack_.empty(); }
  // The leaf that a primitive made now bounds; null outside solids. A primitive straight
  // inside a set operation (which the spec does not allow) is a primitive solid of its
  // own, one per request (`request` tells them apart); `warning` says so, and that a
  // tree's leaves ran out (the rest are drawn as plain surfaces).
  std::shared_ptr<const SolidLeaf> leafFor(uint64_t request, std::string& warning);

 private:
  enum class Op { Primitive, Union, Intersection, Difference };
  struct Node {
    Op op = Op::Union;
    std::vector<int> children;
    std::shared_ptr<const SolidLeaf> leaf;  // a primitive solid's
  };
  int addLeaf(int parent);
  void emit(int node, std::vector<uint32_t>& program) const;

  std::shared_ptr<SolidTree> tree_;  // the tree being read
  std::vector<Node> nodes_;
  std::vector<int> stack_;  // open blocks (node indices); -1: a block ignored inside a leaf
  uint64_t looseRequest_ = ~0ull;
  std::shared_ptr<const SolidLeaf> looseLeaf_;
  bool fullWarned_ = false, looseWarned_ = false;  // each said once per tree
};

}  // namespace slvk
