#include "scene/solids.h"

namespace slvk {

std::string SolidBuilder::begin(const std::string& op) {
  if (!stack_.empty() && (stack_.back() < 0 || nodes_[stack_.back()].op == Op::Primitive)) {
    stack_.push_back(-1);
    return "SolidBegin \"" + op +
           "\" inside a \"primitive\" solid (which holds surfaces only); taken as part of it";
  }
  std::string err;
  Node n;
  if (op == "primitive")
    n.op = Op::Primitive;
  else if (op == "union")
    n.op = Op::Union;
  else if (op == "intersection")
    n.op = Op::Intersection;
  else if (op == "difference")
    n.op = Op::Difference;
  else
    err = "SolidBegin: unknown operation \"" + op +
          "\" (primitive, union, intersection or difference); taken as \"union\"";
  if (stack_.empty()) {
    tree_ = std::make_shared<SolidTree>();
    nodes_.clear();
    fullWarned_ = looseWarned_ = false;
  }
  int parent = stack_.empty() ? -1 : stack_.back();
  if (n.op == Op::Primitive) {
    int node = addLeaf(parent);
    if (node < 0) {
      stack_.push_back(-1);  // no leaf left: its surfaces are plain ones
      if (!fullWarned_) {
        fullWarned_ = true;
        if (err.empty())
          err = "SolidBegin: a solid holds at most " + std::to_string(kMaxLeaves) +
                " primitive solids; the rest are drawn as surfaces";
      }
      return err;
    }
    stack_.push_back(node);
    return err;
  }
  nodes_.push_back(n);
  int node = static_cast<int>(nodes_.size()) - 1;
  if (parent >= 0) nodes_[parent].children.push_back(node);
  stack_.push_back(node);
  return err;
}

int SolidBuilder::addLeaf(int parent) {
  if (tree_->leaves >= kMaxLeaves) return -1;
  Node n;
  n.op = Op::Primitive;
  n.leaf = std::make_shared<SolidLeaf>(SolidLeaf{tree_, tree_->leaves++});
  nodes_.push_back(n);
  int node = static_cast<int>(nodes_.size()) - 1;
  if (parent >= 0) nodes_[parent].children.push_back(node);
  return node;
}

std::string SolidBuilder::end() {
  if (stack_.empty()) return "SolidEnd without SolidBegin; ignored";
  stack_.pop_back();
  looseRequest_ = ~0ull;
  if (!stack_.empty()) return "";
  // The outermost block: the tree is complete (its root is node 0, or a leaf that could
  // not be made).
  if (!nodes_.empty()) emit(0, tree_->program);
  tree_.reset();
  nodes_.clear();
  return "";
}

void SolidBuilder::emit(int node, std::vector<uint32_t>& program) const {
  const Node& n = nodes_[node];
  if (n.op == Op::Primitive) {
    program.push_back(abi::kSolidOpLeaf | static_cast<uint32_t>(n.leaf->leaf)
                                              << abi::kSolidOpShift);
    return;
  }
  for (int c : n.children) emit(c, program);
  uint32_t kind = n.op == Op::Union          ? abi::kSolidOpUnion
                  : n.op == Op::Intersection ? abi::kSolidOpIntersection
                                             : abi::kSolidOpDifference;
  program.push_back(kind | static_cast<uint32_t>(n.children.size()) << abi::kSolidOpShift);
}

std::shared_ptr<const SolidLeaf> SolidBuilder::leafFor(uint64_t request, std::string& warning) {
  if (stack_.empty()) return nullptr;
  int top = stack_.back();
  if (top < 0) {
    // Inside a block taken as part of a leaf: the nearest real block's leaf.
    for (auto it = stack_.rbegin(); it != stack_.rend(); ++it)
      if (*it >= 0) return nodes_[*it].op == Op::Primitive ? nodes_[*it].leaf : nullptr;
    return nullptr;
  }
  if (nodes_[top].op == Op::Primitive) return nodes_[top].leaf;
  if (request == looseRequest_) return looseLeaf_;
  looseRequest_ = request;
  int node = addLeaf(top);
  looseLeaf_ = node < 0 ? nullptr : nodes_[node].leaf;
  if (node < 0 && !fullWarned_) {
    fullWarned_ = true;
    warning = "a solid holds at most " + std::to_string(kMaxLeaves) +
              " primitive solids; the rest are drawn as surfaces";
  } else if (node >= 0 && !looseWarned_) {
    looseWarned_ = true;
    warning =
        "geometry straight inside a set operation's SolidBegin (not inside SolidBegin "
        "\"primitive\"): each request taken as a primitive solid of its own";
  }
  return looseLeaf_;
}

}  // namespace slvk
