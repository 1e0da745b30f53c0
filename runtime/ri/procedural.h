#pragma once
// RenderMan's procedural primitives, as both front ends run them: a helper program
// (RunProgram) and a shared library (DynamicLoad). Each runs in its own attribute block
// when the scene expands it (Scene::procedural: when a bucket reaches its bound, or at
// once inside objects, motion blocks and solids), and never when its bound lies outside
// the frame.
#include <string>

namespace slvk {

class Scene;

namespace procedural {

// Whether RunProgram and DynamicLoad may run what a scene names (on by default; the
// fuzzing harness turns them off, since mutated input would run arbitrary commands).
// Off, each is an error naming the procedural.
void allowExternal(bool allow);

// RunProgram: `program` (a command line, started once by /bin/sh and kept running for
// later requests, as RenderMan renderers do) gets the line "detail data" on its input
// and answers RIB on its output, ended by the byte 0377. False with `error` when it
// cannot start, dies, or stays silent past two minutes.
bool runProgram(const std::string& program, float detail, const std::string& data, std::string& rib,
                std::string& error);

// DynamicLoad: the library's ConvertParameters(data), then Subdivide(blind, detail),
// then Free(blind). Its Ri calls act on `scene` (ri_attach.h). Libraries stay loaded.
bool dynamicLoad(Scene& scene, const std::string& path, float detail, const std::string& data,
                 std::string& error);

}  // namespace procedural
}  // namespace slvk
