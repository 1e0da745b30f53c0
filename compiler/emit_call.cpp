// Calls: user functions, builtins by their table rows, and the builtins emitted by
// hand (printf, splines, message passing).
#include "emitter.h"

namespace slc {

std::string Emitter::printfCall(const Expr& e) {
  PrintSite site;
  site.format = e.kids[0]->name;
  for (size_t i = 1; i < e.kids.size(); ++i) site.args.push_back(e.kids[i]->type);
  uint32_t id = static_cast<uint32_t>(prints_->size());
  prints_->push_back(site);
  std::string name = "slvk_printf_" + std::to_string(id);
  // The arguments' words run on through as many records as they need: each record
  // after the first is a continuation (site word kPrintContinuation) of the same slot
  // and sequence, allocated with it (runtime/shade/print_buffer.cpp).
  const uint32_t perRecord = abi::kPrintRecordWords - abi::kPrintHeaderWords;
  const uint32_t records = printRecords(site);
  std::ostringstream h;
  h << "void " << name << "(";
  for (size_t i = 1; i < e.kids.size(); ++i)
    h << (i > 1 ? ", " : "") << glslType(e.kids[i]->type) << " a" << i;
  h << ") {\n  if (slvk_spare) return;\n"
    << "  if ((slvk_grid(slvk_rec + SLVK_GRID_FLAGS) & SLVK_GRID_FLAG_QUIET) != 0u) return;\n"
    << "  uint r = atomicAdd(slvk_print_count, " << records << "u);\n"
    << "  uint w = r * SLVK_PRINT_RECORD_WORDS;\n"
    << "  if (w + " << records
    << "u * SLVK_PRINT_RECORD_WORDS > uint(slvk_print_words.length())) {\n"
    << "    atomicMin(slvk_print_unwritten, r);\n    return;\n  }\n"
    << "  uint seq = slvk_print_seq++;\n";
  for (uint32_t k = 0; k < records; ++k) {
    std::string at = "w + " + std::to_string(k * abi::kPrintRecordWords) + "u";
    h << "  slvk_print_words[" << at << "] = slvk_pt;\n"
      << "  slvk_print_words[" << at << " + 1u] = "
      << (k == 0 ? "(slvk_pc.kernelId << 16) | " + std::to_string(id) + "u"
                 : std::to_string(abi::kPrintContinuation) + "u")
      << ";\n"
      << "  slvk_print_words[" << at << " + 2u] = seq;\n";
  }
  uint32_t word = 0;  // of the arguments
  auto put = [&](const std::string& v) {
    uint32_t at =
        word / perRecord * abi::kPrintRecordWords + abi::kPrintHeaderWords + word % perRecord;
    h << "  slvk_print_words[w + " << at << "u] = " << v << ";\n";
    ++word;
  };
  for (size_t i = 1; i < e.kids.size(); ++i) {
    const Type& t = e.kids[i]->type;
    std::string a = "a" + std::to_string(i);
    switch (t.base) {
      case Base::Float:
        put("floatBitsToUint(" + a + ")");
        break;
      case Base::Bool:
        put(a + " ? 1u : 0u");
        break;
      case Base::String:
        put(a);
        break;
      case Base::Matrix:
        for (int k = 0; k < 16; ++k)
          put("floatBitsToUint(" + a + "[" + std::to_string(k / 4) + "][" + std::to_string(k % 4) +
              "])");
        break;
      default:
        for (int k = 0; k < 3; ++k) put("floatBitsToUint(" + a + "[" + std::to_string(k) + "])");
    }
  }
  h << "}\n";
  (*helpers_)[name] = h.str();
  std::string call = name + "(";
  for (size_t i = 1; i < e.kids.size(); ++i) call += (i > 1 ? ", " : "") + expr(*e.kids[i]);
  return call + ")";
}

std::string Emitter::spline(const Expr& e) {
  size_t first = e.kids[0]->type.base == Base::String ? 1 : 0;
  std::string gt = glslType(e.type);
  std::string values;
  int n;
  if (e.kids.size() == first + 2) {
    n = e.kids[first + 1]->type.arrayLen;
    values = expr(*e.kids[first + 1]);
  } else {
    n = static_cast<int>(e.kids.size() - first - 1);
    values = gt + "[" + std::to_string(n) + "](";
    for (size_t i = first + 1; i < e.kids.size(); ++i)
      values += (i > first + 1 ? ", " : "") + conv(*e.kids[i], e.type);
    values += ")";
  }
  std::string name = "slvk_spline_" + gt + "_" + std::to_string(n);
  if (helpers_ && !helpers_->count(name)) {
    auto id = [&](const char* b) { return std::to_string(st_.intern(b)) + "u"; };
    std::ostringstream h;
    h << gt << " " << name << "(uint basis, float x, " << gt << " v[" << n << "]) {\n"
      << "  const int n = " << n << ";\n"
      << "  mat4 B = mat4(-0.5, 1.0, -0.5, 0.0, 1.5, -2.5, 0.0, 1.0, -1.5, 2.0, 0.5, 0.0, 0.5, "
         "-0.5, 0.0, 0.0);  // catmull-rom (columns weight the 4 values)\n"
      << "  int nseg = n - 3, step = 1, base = 0;\n"
      << "  if (basis == " << id("bezier") << ") {\n"
      << "    B = mat4(-1.0, 3.0, -3.0, 1.0, 3.0, -6.0, 3.0, 0.0, -3.0, 3.0, 0.0, 0.0, 1.0, 0.0, "
         "0.0, "
         "0.0);\n    nseg = (n - 1) / 3; step = 3;\n"
      << "  } else if (basis == " << id("bspline") << " || basis == " << id("b-spline") << ") {\n"
      << "    B = mat4(-1.0, 3.0, -3.0, 1.0, 3.0, -6.0, 0.0, 4.0, -3.0, 3.0, 3.0, 1.0, 1.0, 0.0, "
         "0.0, "
         "0.0) / 6.0;\n"
      << "  } else if (basis == " << id("hermite") << ") {\n"
      << "    B = mat4(2.0, -3.0, 0.0, 1.0, 1.0, -2.0, 1.0, 0.0, -2.0, 3.0, 0.0, 0.0, 1.0, -1.0, "
         "0.0, "
         "0.0);\n    nseg = (n - 2) / 2; step = 2;\n"
      << "  } else if (basis == " << id("linear") << ") {\n"
      << "    B = mat4(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, "
         "0.0, "
         "0.0);\n"
      << "  }\n"
      << "  nseg = max(nseg, 1);\n"
      << "  float t = clamp(x, 0.0, 1.0) * float(nseg);\n"
      << "  int seg = min(int(t), nseg - 1);\n"
      << "  float f = t - float(seg);\n"
      << "  vec4 w = vec4(f * f * f, f * f, f, 1.0) * B;\n"
      << "  int k = seg * step;\n"
      << "  return w.x * v[min(k, n - 1)] + w.y * v[min(k + 1, n - 1)] + w.z * v[min(k + 2, n - "
         "1)] + "
         "w.w * v[min(k + 3, n - 1)];\n"
      << "}\n";
    (*helpers_)[name] = h.str();
  }
  std::string basis = first ? expr(*e.kids[0]) : std::to_string(st_.intern("catmull-rom")) + "u";
  return name + "(" + basis + ", " + conv(*e.kids[first], T(Base::Float)) + ", " + values + ")";
}

std::string Emitter::messagePassing(const Expr& e) {
  const std::string& n = e.name;
  const std::string& name = e.kids[0]->kind == ExprKind::String ? e.kids[0]->name : "";
  const Expr& out = *e.kids[1];
  auto found = [&](const CompiledShader& s, const std::string& prefix) -> std::string {
    int idx = s.paramIndex(name);
    if (idx < 0) return "";
    const ParamInfo& p = s.params[static_cast<size_t>(idx)];
    bool same = p.type == out.type || (isPointLike(p.type.base) && isPointLike(out.type.base));
    if (!same) return "";
    return "((" + expr(out) + " = " + prefix + s.paramSources[static_cast<size_t>(idx)].sym->glsl +
           "), 1.0)";
  };
  if (n == "lightsource" && currentLight_ >= 0 && lights_) {
    const CompiledShader& l = *(*lights_)[static_cast<size_t>(currentLight_)];
    std::string r =
        found(l, "l" + std::to_string(lightTypes_[static_cast<size_t>(currentLight_)]) + "_");
    if (!r.empty()) return r;
  }
  if (n == "surface" && surface_) {
    std::string r = found(*surface_, "g_");
    if (!r.empty()) return r;
  }
  if (n == "option") {
    // The spec's option() table, from the frame record.
    struct Row {
      const char* name;
      uint32_t word;
      int count;
    };
    static const Row rows[] = {{"Format", abi::kFrameFormat, 3},
                               {"FrameAspectRatio", abi::kFrameAspectRatio, 1},
                               {"CropWindow", abi::kFrameCropWindow, 4},
                               {"DepthOfField", abi::kFrameDepthOfField, 3},
                               {"Shutter", abi::kFrameShutter, 2},
                               {"Clipping", abi::kFrameClipping, 2},
                               {"PixelSamples", abi::kFramePixelSamples, 2},
                               {"Exposure", abi::kFrameExposure, 2}};
    for (const Row& r : rows) {
      if (name != r.name || out.type.base != Base::Float) continue;
      if (r.count == 1 && out.type.isArray()) return "0.0";
      if (r.count > 1 && out.type.arrayLen != r.count) return "0.0";
      std::string s = "(";
      for (int k = 0; k < r.count; ++k)
        s += "(" + expr(out) + (r.count > 1 ? "[" + std::to_string(k) + "]" : "") + " = slvk_pf(" +
             std::to_string(r.word + static_cast<uint32_t>(k)) + "u)), ";
      return s + "1.0)";
    }
  }
  if (n == "rendererinfo" && out.type.base == Base::String &&
      (name == "renderer" || name == "versionstring"))
    return "((" + expr(out) + " = " +
           std::to_string(st_.intern(name == "renderer" ? "slvk" : kCompilerVersion)) + "u), 1.0)";
  return "0.0";
}

std::vector<std::string> Emitter::genericArgs(const Expr& e, const Type& t) {
  const Signature& sig = e.builtin->sigs[static_cast<size_t>(e.overload)];
  std::vector<std::string> v;
  for (size_t i = 0; i < e.kids.size(); ++i) {
    const std::string& l = sig.params[std::min(i, sig.params.size() - 1)];
    if (l == "T" || l == "P")
      v.push_back(conv(*e.kids[i], t));
    else if (l == "f")
      v.push_back(conv(*e.kids[i], T(Base::Float)));
    else
      v.push_back(expr(*e.kids[i]));
  }
  return v;
}

std::string Emitter::call(const Expr& e) {
  if (e.name == "spline") return spline(e);
  if (e.name == "arraylength") return num(lengthOf(*e.kids[0]));
  if (e.name == "printf") return printfCall(e);
  if (e.name.rfind("instancestring:", 0) == 0)  // a string made per instance (StringRecipe)
    return "slvk_ps(" + ibase_ + " + " + e.name.substr(15) + "u)";
  if (e.name.rfind("instancefloat:", 0) == 0)  // match() per instance (StringRecipe)
    return "slvk_pf(" + ibase_ + " + " + e.name.substr(14) + "u)";
  if (e.name.rfind("fallback:", 0) == 0) {
    // See checkFallback: a value without the subsystem behind it.
    bool one = e.name == "fallback:transmission" || e.name == "fallback:visibility";
    if (e.type.base == Base::Float) return one ? "1.0" : "0.0";
    return one ? "vec3(1.0)" : "vec3(0.0)";
  }
  if (e.func) {
    std::vector<int> lens;
    for (size_t i = 0; i < e.kids.size(); ++i)
      if (e.func->params[i].type.arrayLen < 0) lens.push_back(lengthOf(*e.kids[i]));
    if (!lens.empty()) {
      std::string key = variantName(e.func, lens);
      if (requested_.insert(key).second) requests_.emplace_back(e.func, lens);
    }
    std::string s = variantName(e.func, lens) + "(";
    for (size_t i = 0; i < e.kids.size(); ++i)
      s += (i ? ", " : "") +
           (e.func->params[i].output ? expr(*e.kids[i]) : conv(*e.kids[i], e.func->params[i].type));
    for (Symbol* x : e.func->externs) s += (s.back() == '(' ? "" : ", ") + symName(x);
    return s + ")";
  }
  const Builtin& b = *e.builtin;
  if (b.emit) return b.emit(*this, e);  // the row's own GLSL
  const Signature& sig = b.sigs[static_cast<size_t>(e.overload)];
  auto argAs = [&](size_t i, const Type& t) { return conv(*e.kids[i], t); };
  // Plain GLSL calls with arguments converted to the signature's types.
  std::string s = b.glsl + "(";
  for (size_t i = 0; i < e.kids.size(); ++i) {
    const std::string& l = sig.params[std::min(i, sig.params.size() - 1)];
    std::string a;
    if (l == "f")
      a = argAs(i, T(Base::Float));
    else if (l == "T" || l == "P")
      a = argAs(i, e.type.base == Base::Float ? T(Base::Float) : T(Base::Vector));
    else
      a = expr(*e.kids[i]);
    s += (i ? ", " : "") + a;
  }
  return s + ")";
}

}  // namespace slc
