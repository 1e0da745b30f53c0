#pragma once
// printf output: kernels append records to a buffer; after a batch the host prints
// them in point order (grid by grid, point by point, call by call) and clears it.
#include <cstdint>
#include <string>
#include <vector>

#include "glsl_emit.h"
#include "string_table.h"
#include "vk/context.h"

namespace slvk {

class PrintBuffer {
 public:
  explicit PrintBuffer(vk::Context& ctx, uint32_t records = 1u << 16);
  vk::Buffer& buffer() { return buffer_; }
  // Formats every record; kernels[k] are the sites of the kernel dispatched with
  // kernelId k. Returns the text (the caller writes it to stdout) and clears.
  std::string flush(const std::vector<const std::vector<slc::PrintSite>*>& kernels,
                    const slc::StringTable& strings);
  uint32_t dropped() const { return dropped_; }

 private:
  vk::Buffer buffer_;
  uint32_t capacity_;
  uint32_t dropped_ = 0;
};

// RSL printf formatting of one record's argument words.
std::string formatPrint(const slc::PrintSite& site, const uint32_t* words,
                        const slc::StringTable& strings);

}  // namespace slvk
