// libFuzzer target: the SL preprocessor on any text (#include, #define, #if).
#include <cstddef>
#include <cstdint>
#include <string>

#include "preprocessor.h"
#include "source.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  slc::SourceManager sources;
  slc::Diagnostics diags(sources);
  slc::Preprocessor pp(sources, diags, {});
  pp.runText("fuzz.sl", text);
  return 0;
}
