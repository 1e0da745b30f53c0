#pragma once
// Lends a scene to the C binding (ri.h) for as long as this object lives: the calls of a
// DynamicLoad procedural read from a RIB file act on that file's scene.
namespace slvk {

class Scene;

class AttachedRi {
 public:
  // With keepHandles, the light and object handles the binding gave out so far stay
  // valid (a procedural of the binding's caller, expanded into a scene of its own).
  explicit AttachedRi(Scene& scene, bool keepHandles = false);
  ~AttachedRi();
  AttachedRi(const AttachedRi&) = delete;
  AttachedRi& operator=(const AttachedRi&) = delete;

 private:
  void* previous_;
  void* front_;
};

}  // namespace slvk
