#include "shade/print_buffer.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace slvk {

namespace {
// The buffer's header: the records allocated, and the first not written (prelude.glsl).
constexpr size_t kHeaderWords = 2;
void clearHeader(uint32_t* p) {
  p[0] = 0;
  p[1] = ~0u;
}
}  // namespace

// Only the header is written: the records' pages are touched when a kernel prints (a
// first touch costs this machine 2 ns a byte, and most frames print nothing).
PrintBuffer::PrintBuffer(vk::Context& ctx, uint32_t records)
    : buffer_(ctx,
              kHeaderWords * 4 + static_cast<VkDeviceSize>(records) * abi::kPrintRecordWords * 4),
      capacity_(records) {
  clearHeader(buffer_.as<uint32_t>());
}

std::string formatPrint(const slc::PrintSite& site, const uint32_t* words,
                        const slc::StringTable& strings) {
  std::string out;
  const std::string& f = site.format;
  size_t arg = 0, word = 0;
  auto fl = [&](size_t w) {
    float v;
    std::memcpy(&v, &words[w], 4);
    return v;
  };
  for (size_t i = 0; i < f.size(); ++i) {
    if (f[i] != '%') {
      out += f[i];
      continue;
    }
    size_t j = i + 1;
    while (j < f.size() && std::strchr("-+ #0123456789.", f[j])) ++j;
    if (j >= f.size()) break;
    char conv = f[j];
    std::string spec = f.substr(i, j - i);
    i = j;
    if (conv == '%') {
      out += '%';
      continue;
    }
    if (arg >= site.args.size()) {
      out += "<missing>";
      continue;
    }
    slc::Base b = site.args[arg++].base;
    char buf[128];
    auto number = [&](float v, char c) {
      if (c == 'd' || c == 'i')
        std::snprintf(buf, sizeof buf, (spec + "d").c_str(), static_cast<int>(v));
      else
        std::snprintf(buf, sizeof buf, (spec + (std::strchr("feEgG", c) ? c : 'f')).c_str(), v);
      return std::string(buf);
    };
    if (b == slc::Base::String) {
      std::snprintf(buf, sizeof buf, (spec + "s").c_str(), strings.lookup(words[word++]).c_str());
      out += buf;
    } else if (b == slc::Base::Float || b == slc::Base::Bool) {
      out += number(fl(word++), conv);
    } else if (b == slc::Base::Matrix) {
      for (int k = 0; k < 16; ++k) out += (k ? " " : "") + number(fl(word + k), 'f');
      word += 16;
    } else {
      for (int k = 0; k < 3; ++k) out += (k ? " " : "") + number(fl(word + k), 'f');
      word += 3;
    }
  }
  return out;
}

std::string PrintBuffer::flush(const std::vector<const std::vector<slc::PrintSite>*>& kernels,
                               const slc::StringTable& strings) {
  uint32_t* p = buffer_.as<uint32_t>();
  uint32_t count = p[0];
  if (count == 0) return {};
  // The records before the first allocation that did not fit are all written.
  uint32_t n = std::min({count, capacity_, p[1]});
  dropped_ += count - n;
  // First records only; their continuations follow them (allocated together).
  auto at = [&](uint32_t i) {
    return p + kHeaderWords + static_cast<size_t>(i) * abi::kPrintRecordWords;
  };
  std::vector<uint32_t> heads;
  for (uint32_t i = 0; i < n; ++i)
    if (at(i)[1] != abi::kPrintContinuation) heads.push_back(i);
  std::sort(heads.begin(), heads.end(), [&](uint32_t a, uint32_t b) {
    return at(a)[0] != at(b)[0] ? at(a)[0] < at(b)[0] : at(a)[2] < at(b)[2];
  });
  std::string out;
  std::vector<uint32_t> words;
  for (uint32_t i : heads) {
    const uint32_t* r = at(i);
    uint32_t kernel = r[1] >> 16, site = r[1] & 0xffffu;
    if (kernel >= kernels.size() || !kernels[kernel] || site >= kernels[kernel]->size()) continue;
    const slc::PrintSite& ps = (*kernels[kernel])[site];
    uint32_t records = slc::printRecords(ps);
    if (i + records > n) continue;  // its continuations did not fit
    words.clear();
    for (uint32_t k = 0; k < records; ++k)
      words.insert(words.end(), at(i + k) + abi::kPrintHeaderWords,
                   at(i + k) + abi::kPrintRecordWords);
    out += formatPrint(ps, words.data(), strings);
  }
  if (count > n)
    out += "slvk: " + std::to_string(count - n) + " printf records did not fit and were dropped\n";
  clearHeader(p);
  return out;
}

}  // namespace slvk
