#pragma once
// What a frame's stages did and how long they took (slrender --stats).
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

namespace slvk {

struct FrameStats {
  double diceSeconds = 0, shadeSeconds = 0, compileSeconds = 0, filterSeconds = 0, totalSeconds = 0;
  // Device time of the stages that share a submit (timestamp queries): the shading
  // kernels, the hider's passes, resolving and filtering the samples; and the time the
  // host takes to clear them between buckets (in this row, as it sits between them).
  struct Device {
    double shade = 0, hide = 0, clear = 0, resolve = 0, filter = 0;
  } device;
  long long grids = 0, points = 0, micropolygons = 0;
  // The same by the request that made the primitives ("Sphere", "SubdivisionMesh", ...),
  // with the primitives of each.
  struct Kind {
    long long primitives = 0, grids = 0, micropolygons = 0;
  };
  std::map<std::string, Kind> byKind;
  // byKind's entry of a kind, looked up once for a run of it: the kinds are string
  // literals (a mesh's million grids, or its primitives, made a million map lookups).
  class KindCounts {
   public:
    explicit KindCounts(FrameStats& s) : stats_(s) {}
    Kind& operator[](const char* name) {
      if (name != name_) name_ = name, kind_ = &stats_.byKind[name];
      return *kind_;
    }

   private:
    FrameStats& stats_;
    const char* name_ = nullptr;
    Kind* kind_ = nullptr;
  };
  // Buckets, and grids shaded again because they reach into more than one bucket.
  int buckets = 0, bucketRetries = 0;
  int bucketWidth = 0, bucketHeight = 0;  // the largest tile, as the renderer chose it
  int displaysNotWritten = 0;  // displays whose file could not be written (the messages say why)
  long long gridsReshaded = 0;
  // Occlusion culling: grids behind what the bucket had drawn, found by the host before
  // dicing or by the device before shading, and the micropolygons the device's saved;
  // shaded micropolygons the hider culled one by one (hide.comp's behindTiles).
  long long gridsCulled = 0, gridsCulledOnDevice = 0, micropolygonsCulled = 0;
  long long micropolygonsCulledInHider = 0;
  size_t hiderBytes = 0;  // device memory of the sample buffers
  uint32_t fragmentsDropped = 0;
  // Pixel channels that came out NaN or infinite (a shader's result, a degenerate
  // transform): written as 0, and said once per frame.
  long long nonFiniteValues = 0;
  // Procedurals: expanded when a bucket reached them; still waiting at the frame's end
  // (no bucket reached them, or only behind what was drawn); the times a bucket was
  // planned and drawn again after expanding some, and the time spent running them.
  int proceduralsExpanded = 0, proceduralsWaiting = 0, proceduralRounds = 0;
  double proceduralSeconds = 0;
  int kernelsBuilt = 0, kernelProbes = 0;
  // The paper's elaborated instances: records completed on the device per frame.
  int instancesElaborated = 0;
  double elaborateSeconds = 0;
  // The words of the frame's and instances' records, and whether the kernels read them
  // as a uniform buffer (ParamRecords::fitsUniform; beyond it, slower storage reads).
  long long recordWords = 0;
  bool recordsUniform = false;
  // The frame was shaded, hidden and filtered again over the grids kept from an earlier
  // one (Renderer::keepGrids): the counts are that frame's, the times this one's.
  bool replayed = false;
  bool redisplaced = false;  // and displacement ran again first (a displacement edit)
  // Or only shaded again, and its pixels summed from the kept frame's record of the
  // samples' winners (Renderer::recolourEdits): no hiding or filtering.
  bool recoloured = false;
  // And with the edited parameter's split (slc::KernelVariant::Split): its kernels
  // loaded what the parameter does not reach, cached by the edit before.
  bool splitReplayed = false;
  // The host's time building the map of a replay that records the winners for the next
  // edit (RecolourMap::addTile, every bucket).
  double recolourMapSeconds = 0;
  // The texture cache (maps on the device): the paper's "texture on demand".
  struct Maps {
    int maps = 0, read = 0, levels = 0, levelsDropped = 0, probes = 0;
    size_t bytes = 0, budgetBytes = 0;
    double seconds = 0;
  } maps;
};

}  // namespace slvk
