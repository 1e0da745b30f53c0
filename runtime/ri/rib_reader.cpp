#include "ri/rib_reader.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/glm.hpp>
#include <map>
#include <memory>
#include <sstream>

#include "core/numbers.h"
#include "ri/procedural.h"
#include "ri/requests.h"

namespace slvk {

namespace {

// Reads a RIB file, gzip-compressed or not (zlib reads both).
bool loadRibFile(const std::string& path, std::string& text) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) return false;
  char buf[1 << 16];
  int n;
  while ((n = gzread(f, buf, sizeof buf)) > 0) text.append(buf, static_cast<size_t>(n));
  bool ok = n == 0;
  gzclose(f);
  return ok;
}

// A RIB argument: a number, a string, or an array of either.
struct Arg {
  enum Kind { Number, String, NumArray, StrArray } kind;
  float number = 0;
  std::string str;
  std::vector<float> nums;
  std::vector<std::string> strs;
  int line = 0;
};

// Archives are read by the reader of the top-level file and of every archive in it:
// which files and inline archives are open (reading one inside itself is refused, or a
// file that reads itself twice would be read 2^32 times), and a budget of expansions
// against a wide fan-out.
struct ArchiveReads {
  std::vector<std::string> files, inlines;
  // Shared with the readers of the procedurals read here, however late they expand.
  std::shared_ptr<long long> expansions = std::make_shared<long long>(0);
};
constexpr long long kMaxArchiveExpansions = 1000000;

std::string canonicalName(const std::string& file) {
  std::error_code ec;
  auto p = std::filesystem::weakly_canonical(file, ec);
  return ec ? file : p.string();
}

class RibReader {
 public:
  RibReader(Scene& scene, std::string name, const std::string& text, ArchiveReads* reads = nullptr)
      : scene_(scene), name_(std::move(name)), text_(text), reads_(reads ? reads : &ownReads_) {
    if (!reads) ownReads_.files.push_back(canonicalName(name_));
  }

  int run() {
    std::string request;
    int requestLine = 0;
    std::vector<Arg> args;
    while (true) {
      skipSpace();
      if (pos_ >= text_.size()) break;
      char c = text_[pos_];
      if (scene_.aborted()) break;
      if (std::isalpha(static_cast<unsigned char>(c))) {
        std::string word = readWord();
        if (!request.empty()) execute(request, requestLine, args);
        request = word;
        requestLine = line_;
        args.clear();
        continue;
      }
      Arg a;
      a.line = line_;
      if (!readArg(a)) continue;
      if (request.empty()) {
        error(a.line, "value outside any request ignored");
        continue;
      }
      args.push_back(std::move(a));
    }
    // (An aborted scene takes no more requests, not even the one being read.)
    if (!request.empty() && !scene_.aborted()) execute(request, requestLine, args);
    return errors_;
  }

 private:
  void error(int line, const std::string& msg) {
    ++errors_;
    scene_.where = name_ + ":" + std::to_string(line);
    scene_.error(msg);
  }
  void skipSpace() {
    while (pos_ < text_.size()) {
      char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else if (c == '#') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
  }
  std::string readWord() {
    size_t s = pos_;
    while (pos_ < text_.size() &&
           (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_'))
      ++pos_;
    return text_.substr(s, pos_ - s);
  }
  bool readString(std::string& out) {
    int startLine = line_;
    ++pos_;
    while (pos_ < text_.size() && text_[pos_] != '"') {
      char c = text_[pos_++];
      if (c == '\n') ++line_;
      if (c == '\\' && pos_ < text_.size()) {
        char e = text_[pos_++];
        out += e == 'n' ? '\n' : e == 't' ? '\t' : e;
        continue;
      }
      out += c;
    }
    if (pos_ >= text_.size()) {
      error(startLine, "unterminated string");
      return false;
    }
    ++pos_;
    return true;
  }
  // std::from_chars, not strtof: it reads a number as strtof does but for the locale,
  // hexadecimal (which RIB does not have) and a leading '+' (taken here), several times
  // faster (strtof was most of the time reading a mesh of a million triangles).
  bool readNumber(float& v) {
    const char* s = text_.data() + pos_;
    const char* last = text_.data() + text_.size();
    const char* from = s < last && *s == '+' ? s + 1 : s;
    if (from != s && from < last && *from == '-') return false;  // "+-1" is no number
    auto [end, ec] = std::from_chars(from, last, v);
    if (ec == std::errc::result_out_of_range) {
      v = std::strtof(from, nullptr);  // what strtof makes of it, +-inf or 0 (end is past it)
    } else if (ec != std::errc()) {
      return false;
    }
    pos_ += static_cast<size_t>(end - s);
    return true;
  }
  // The memory guard (Option "limits" "memory") inside one array, which can hold a
  // scene's worth of numbers before any primitive is placed: looked at every 2^20
  // values; false (the scene aborted, with the error at the array's line) past it.
  bool roomForArray(const Arg& a) {
    size_t n = a.nums.size() + a.strs.size();
    if (n & ((size_t(1) << 20) - 1)) return true;
    scene_.where = name_ + ":" + std::to_string(a.line);
    if (scene_.memoryLeft()) return true;
    ++errors_;
    return false;
  }
  bool readArg(Arg& a) {
    char c = text_[pos_];
    if (c == '"') {
      a.kind = Arg::String;
      return readString(a.str);
    }
    if (c == '[') {
      ++pos_;
      a.kind = Arg::NumArray;
      bool any = false;
      while (true) {
        skipSpace();
        if (pos_ >= text_.size()) {
          error(a.line, "unterminated array");
          return false;
        }
        if (text_[pos_] == ']') {
          ++pos_;
          return true;
        }
        if (text_[pos_] == '"') {
          std::string s;
          if (!readString(s)) return false;
          if (any && a.kind == Arg::NumArray) error(line_, "array mixes strings and numbers");
          a.kind = Arg::StrArray;
          a.strs.push_back(s);
        } else {
          float v;
          if (!readNumber(v)) {
            error(line_, std::string("unexpected '") + text_[pos_] + "' in array");
            ++pos_;
            continue;
          }
          if (a.kind == Arg::StrArray) error(line_, "array mixes strings and numbers");
          a.nums.push_back(v);
        }
        any = true;
        if (!roomForArray(a)) return false;
      }
    }
    float v;
    if (readNumber(v)) {
      a.kind = Arg::Number;
      a.number = v;
      return true;
    }
    error(line_, std::string("unexpected character '") + c + "'");
    ++pos_;
    return false;
  }

  // ---- argument helpers
  struct Call {
    RibReader& r;
    const std::string& name;
    int line;
    std::vector<Arg>& args;
    size_t next = 0;
    bool ok = true;
    float num() {
      if (next < args.size() && args[next].kind == Arg::Number) return args[next++].number;
      if (next < args.size() && args[next].kind == Arg::NumArray && args[next].nums.size() == 1)
        return args[next++].nums[0];
      fail("a number");
      return 0;
    }
    std::string str() {
      if (next < args.size() && args[next].kind == Arg::String) return args[next++].str;
      if (next < args.size() && args[next].kind == Arg::StrArray && args[next].strs.size() == 1)
        return args[next++].strs[0];
      fail("a string");
      return {};
    }
    std::vector<float> nums(size_t n) {
      std::vector<float> v;
      if (next < args.size() && args[next].kind == Arg::NumArray) {
        v = args[next++].nums;
      } else {
        while (v.size() < n && next < args.size() && args[next].kind == Arg::Number)
          v.push_back(args[next++].number);
      }
      if (n && v.size() != n) fail(std::to_string(n) + " numbers");
      return v;
    }
    ParamList params() {
      ParamList list;
      while (next < args.size()) {
        if (args[next].kind != Arg::String) {
          fail("a parameter name");
          return list;
        }
        ParamValue p = makeParam(args[next++].str);
        if (next >= args.size()) {
          fail("a value for parameter \"" + p.name + "\"");
          return list;
        }
        Arg& v = args[next++];
        switch (v.kind) {
          case Arg::Number:
            p.floats.push_back(v.number);
            break;
          case Arg::String:
            p.strings.push_back(v.str);
            break;
          case Arg::NumArray:
            p.floats = v.nums;
            break;
          case Arg::StrArray:
            p.strings = v.strs;
            break;
        }
        list.push_back(std::move(p));
      }
      return list;
    }
    void fail(const std::string& what) {
      if (ok) r.error(line, name + " expects " + what + " as argument " + std::to_string(next + 1));
      ok = false;
    }
  };

  // The arguments of a shared request, by its kinds (requests.h).
  static void readArgs(Call& c, const char* kinds, RequestArgs& ra) {
    for (const char* k = kinds; *k && c.ok; ++k) {
      if (*k == 'f')
        ra.f.push_back(c.num());
      else if (*k == 's')
        ra.s.push_back(c.str());
      else if (*k == 'p')
        ra.params = c.params();
      else if (*k == 'T')
        readTags(c, ra);
      else if (*k == 'S')
        readStrings(c, ra);
      else
        ra.a.push_back(c.nums(arrayKindLength(*k)));
    }
  }

  // An array of strings (an empty one reads as an empty array of numbers).
  static void readStrings(Call& c, RequestArgs& ra) {
    if (c.next < c.args.size() && c.args[c.next].kind == Arg::StrArray) {
      for (const std::string& t : c.args[c.next++].strs) ra.s.push_back(t);
    } else if (c.next < c.args.size() && c.args[c.next].kind == Arg::NumArray &&
               c.args[c.next].nums.empty()) {
      ++c.next;
    } else {
      c.fail("an array of strings");
    }
  }

  // A SubdivisionMesh's tags, nargs, intargs and floatargs, which RIB may leave out: they
  // are there when a string array (or an empty one) comes next.
  static void readTags(Call& c, RequestArgs& ra) {
    bool given = c.next < c.args.size() &&
                 (c.args[c.next].kind == Arg::StrArray ||
                  (c.args[c.next].kind == Arg::NumArray && c.args[c.next].nums.empty()));
    if (given)
      for (const std::string& t : c.args[c.next++].strs) ra.s.push_back(t);
    for (int i = 0; i < 3; ++i) ra.a.push_back(given ? c.nums(0) : std::vector<float>{});
  }

  // Basis: each basis a name or 16 numbers, then its step.
  void readBasis(Call& c, int line, RequestArgs& ra) {
    for (int k = 0; k < 2 && c.ok; ++k) {
      if (c.next < c.args.size() && c.args[c.next].kind == Arg::String) {
        std::string n = c.str();
        const geom::BasisMatrix* b = geom::basisByName(n);
        if (!b) {
          error(line, "unknown basis '" + n + "'");
          c.ok = false;
          return;
        }
        ra.a.emplace_back(b->begin(), b->end());
      } else {
        ra.a.push_back(c.nums(16));
      }
      ra.f.push_back(c.num());
    }
  }

  // The requests that depend on this reader's state: archives, light ids. Returns false for the
  // others.
  bool executeOwn(const std::string& req, int line, Call& c) {
    Scene& s = scene_;
    if (req == "ArchiveBegin") {
      std::string n = c.str();
      c.params();
      if (c.ok) {
        recording_ = n;
        archives_[n].clear();
      }
    } else if (req == "LightSource" || req == "AreaLightSource") {
      std::string n = c.str();
      int id = saturatingInt(c.num());
      ParamList p = c.params();
      if (!c.ok) return true;
      if (std::string bad = nonFiniteArgument({{}, {}, {}, p}); !bad.empty()) {
        error(line, req + ": " + bad + "; ignored");
        return true;
      }
      // The area's geometry is not sampled: the light acts as an ordinary light source,
      // as the spec allows for renderers without area lights.
      if (req == "AreaLightSource")
        s.warn("AreaLightSource \"" + n + "\" is treated as a LightSource (no area sampling)");
      lightIds_[id] = s.lightSource(n, p);
      s.setLightId(lightIds_[id], id);
    } else if (req == "Illuminate") {
      int id = saturatingInt(c.num());
      bool on = c.num() != 0;
      if (c.ok) {
        auto it = lightIds_.find(id);
        if (it == lightIds_.end())
          error(line, "Illuminate: no light with id " + std::to_string(id));
        else
          s.illuminate(it->second, on);
      }
    } else if (req == "Procedural") {
      procedural(c, line);
    } else if (req == "ReadArchive") {
      std::string file = c.str();
      if (c.ok) {
        auto it = archives_.find(file);
        auto& open = reads_->inlines;
        if (it == archives_.end()) {
          readArchive(file, line);
        } else if (std::find(open.begin(), open.end(), file) != open.end()) {
          error(line, "ReadArchive: archive '" + file + "' is read inside itself; skipped");
        } else if (replaying_ > 32) {
          error(line, "ReadArchive nested too deeply");
        } else if (oneMoreArchive(line)) {
          // An archive defined in this file by ArchiveBegin: play its requests back.
          ++replaying_;
          open.push_back(file);
          std::vector<Recorded> calls = it->second;
          for (Recorded& r : calls) execute(r.req, r.line, r.args);
          open.pop_back();
          --replaying_;
        }
      }
    } else {
      return false;
    }
    return true;
  }

  void execute(const std::string& req, int line, std::vector<Arg>& args) {
    scene_.where = name_ + ":" + std::to_string(line);
    if (!recording_.empty()) {
      if (req == "ArchiveEnd")
        recording_.clear();
      else
        archives_[recording_].push_back({req, line, args});
      return;
    }
    Call c{*this, req, line, args};
    Scene& s = scene_;
    if (req == "version") return;
    if (req == "ArchiveEnd") {
      error(line, "ArchiveEnd without ArchiveBegin");
      return;
    }
    if (req == "ColorSamples") {
      error(line, "ColorSamples: slvk colours have 3 components (rgb); ignored");
      return;
    }
    if (!executeOwn(req, line, c)) {
      const Request* r = findRequest(req);
      if (!r) {
        error(line, "unknown RIB request '" + req + "' ignored");
        return;
      }
      RequestArgs ra;
      if (req == "DepthOfField" && args.empty())  // no arguments: a pinhole again
        ra.f = {1e30f, 0, 0};
      else if (req == "Basis")
        readBasis(c, line, ra);
      else
        readArgs(c, r->kinds, ra);
      if (!c.ok) return;
      if (std::string bad = nonFiniteArgument(ra); !bad.empty()) {
        error(line, req + ": " + bad + "; ignored");
        return;
      }
      runRequest(*r, s, ra);
    }
    if (c.ok && c.next < args.size() && req != "version")
      error(line, req + ": " + std::to_string(args.size() - c.next) + " extra argument(s) ignored");
  }

  // Counts an archive read against the budget; false (with the error) past it.
  bool oneMoreArchive(int line) {
    if (++*reads_->expansions <= kMaxArchiveExpansions) return true;
    error(line, "ReadArchive: more than " + std::to_string(kMaxArchiveExpansions) +
                    " archives read; skipped");
    return false;
  }

  // Procedural "DelayedReadArchive" [file] | "RunProgram" [program data] |
  // "DynamicLoad" [library data], then its bound: handed to the scene, which expands it
  // now or when the renderer's buckets reach it (Scene::procedural). Then it runs in a
  // reader of its own that keeps what this one knows: the file it is named in (for
  // relative names and messages), the light ids, the depth and the archives open.
  void procedural(Call& c, int line) {
    std::string kind = c.str();
    RequestArgs strings;
    if (c.ok) readStrings(c, strings);
    const std::vector<std::string>& args = strings.s;
    std::vector<float> b = c.nums(6);
    if (!c.ok) return;
    if (std::string bad = nonFiniteArgument({{}, {}, {b}, {}}); !bad.empty()) {
      error(line, "Procedural: the bound " + bad.substr(bad.find("holds")) + "; ignored");
      return;
    }
    size_t want = kind == "DelayedReadArchive" ? 1 : 2;
    if (kind != "DelayedReadArchive" && kind != "RunProgram" && kind != "DynamicLoad") {
      error(line, "Procedural: unknown type \"" + kind +
                      "\" (DelayedReadArchive, RunProgram, DynamicLoad)");
      return;
    }
    if (args.size() < want) {
      error(line, "Procedural " + kind + " needs " + std::to_string(want) + " strings");
      return;
    }
    ArchiveReads open;  // the files open now, and the budget of expansions
    open.files = reads_->files;
    open.expansions = reads_->expansions;
    scene_.procedural(b.data(), [name = name_, ids = lightIds_, depth = depth_, open, kind, args,
                                 line](Scene& into, float detail) {
      static const std::string kNoText;
      ArchiveReads reads = open;
      RibReader r(into, name, kNoText, &reads);
      r.lightIds_ = ids;
      r.depth_ = depth;
      r.expand(kind, args, detail, line);
    });
  }

  // A procedural's requests into this reader's scene.
  void expand(const std::string& kind, const std::vector<std::string>& args, float detail,
              int line) {
    if (kind == "DelayedReadArchive") {
      readArchive(args[0], line);
    } else if (kind == "RunProgram") {
      std::string rib, why;
      if (oneMoreArchive(line)) {
        if (procedural::runProgram(args[0], detail, args[1], rib, why))
          readInner(args[0], rib);
        else
          error(line, "Procedural RunProgram: " + why);
      }
    } else {
      namespace fs = std::filesystem;
      fs::path lib = fs::path(args[0]).is_absolute() || args[0].find('/') == std::string::npos
                         ? fs::path(args[0])
                         : fs::path(name_).parent_path() / args[0];
      std::string why;
      if (!procedural::dynamicLoad(scene_, lib.string(), detail, args[1], why))
        error(line, "Procedural DynamicLoad: " + why);
      scene_.where = name_ + ":" + std::to_string(line);
    }
  }

  // RIB text from elsewhere (an archive, a helper program's answer) read into this
  // scene, with this file's light ids.
  void readInner(const std::string& name, const std::string& text) {
    if (depth_ > 32) return;
    RibReader inner(scene_, name, text, reads_);
    inner.lightIds_ = lightIds_;
    inner.depth_ = depth_ + 1;
    errors_ += inner.run();
    lightIds_ = inner.lightIds_;
  }

  // ReadArchive: the file relative to this one, read into the same scene and light ids.
  void readArchive(const std::string& file, int line) {
    namespace fs = std::filesystem;
    fs::path p =
        fs::path(file).is_absolute() ? fs::path(file) : fs::path(name_).parent_path() / file;
    if (depth_ > 32) {
      error(line, "ReadArchive nested too deeply");
      return;
    }
    std::string canonical = canonicalName(p.string());
    auto& open = reads_->files;
    if (std::find(open.begin(), open.end(), canonical) != open.end()) {
      error(line, "ReadArchive: '" + p.string() + "' is read inside itself; skipped");
      return;
    }
    if (!oneMoreArchive(line)) return;
    std::string text;
    if (!loadRibFile(p.string(), text)) {
      error(line, "ReadArchive: cannot read '" + p.string() + "'");
      return;
    }
    open.push_back(canonical);
    readInner(p.string(), text);
    open.pop_back();
  }

  Scene& scene_;
  std::string name_;
  const std::string& text_;
  int depth_ = 0;
  size_t pos_ = 0;
  int line_ = 1;
  int errors_ = 0;
  std::map<int, int> lightIds_;
  // ArchiveBegin "name" ... ArchiveEnd: the requests recorded for ReadArchive "name".
  struct Recorded {
    std::string req;
    int line;
    std::vector<Arg> args;
  };
  std::string recording_;
  std::map<std::string, std::vector<Recorded>> archives_;
  int replaying_ = 0;
  ArchiveReads ownReads_;  // the top-level file's
  ArchiveReads* reads_;
};

}  // namespace

int readRibText(Scene& scene, const std::string& name, const std::string& text) {
  return RibReader(scene, name, text).run();
}

int readRib(Scene& scene, const std::string& path) {
  std::string text;
  if (!loadRibFile(path, text)) {
    scene.where = path;
    scene.warn("cannot open RIB file");
    return 1;
  }
  return readRibText(scene, path, text);
}

}  // namespace slvk
