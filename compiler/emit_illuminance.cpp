// illuminance, unrolled over the bound lights (or a predicated loop over them), and
// the light statements illuminate and solar.
#include "emitter.h"

namespace slc {

bool Emitter::illuminanceAllAtP() const {
  std::function<bool(const Stmt&)> walk = [&](const Stmt& s) {
    if (s.kind == StmtKind::Illuminance && !isGlobalP(*s.exprs[illuminancePosition(s)]))
      return false;
    for (const auto& b : s.body)
      if (b && !walk(*b)) return false;
    if (s.func && s.func->body && !walk(*s.func->body)) return false;
    return true;
  };
  if (cs_.program.shader && cs_.program.shader->body && !walk(*cs_.program.shader->body))
    return false;
  for (const Function* f : cs_.usedFunctions)
    if (f->body && !walk(*f->body)) return false;
  return true;
}

size_t Emitter::illuminancePosition(const Stmt& s) {
  return (!s.exprs.empty() && s.exprs[0]->type.base == Base::String) ? 1 : 0;
}

bool Emitter::isGlobalP(const Expr& e) {
  return e.kind == ExprKind::Ident && e.sym && e.sym->kind == SymKind::Global &&
         e.sym->global == int(Global::P);
}

Emitter::IlluminanceHead Emitter::illuminanceHead(const Stmt& s) {
  size_t first = illuminancePosition(s);
  IlluminanceHead h;
  h.pos = tmp("ipos");
  h.axis = tmp("iaxis");
  h.cosA = tmp("icos");
  line("{");
  ++indent_;
  line("vec3 " + h.pos + " = " + conv(*s.exprs[first], T(Base::Point)) + ";");
  h.cone = s.exprs.size() == first + 3;
  if (h.cone) {
    line("vec3 " + h.axis + " = " + conv(*s.exprs[first + 1], T(Base::Vector)) + ";");
    line("float " + h.cosA + " = cos(" + conv(*s.exprs[first + 2], T(Base::Float)) + ");");
  }
  // illuminance("name", ...): lights whose __category lists name; "-name": the others.
  if (first == 1 && s.exprs[0]->kind == ExprKind::String) {
    std::string c = s.exprs[0]->name;
    h.exclude = !c.empty() && c[0] == '-';
    if (h.exclude) c.erase(0, 1);
    int bit = st_.categoryBit(c);
    h.categoryMask = bit < 0 ? "0u" : std::to_string(1u << bit) + "u";
  }
  return h;
}

std::string Emitter::categoryTest(const IlluminanceHead& h, int j) const {
  if (h.categoryMask.empty()) return "";
  return "((slvk_pw(slvk_light_base(" + std::to_string(j) + "u) + " +
         std::to_string((*lights_)[j]->categoryWord) + "u) & " + h.categoryMask + ") " +
         (h.exclude ? "== 0u)" : "!= 0u)");
}

void Emitter::illuminance(const Stmt& s) {
  IlluminanceHead head = illuminanceHead(s);
  const std::string &pos = head.pos, &axis = head.axis, &cosA = head.cosA;
  std::string brk = tmp("ibrk");
  line("bool " + brk + " = false;");
  std::string cont = tmp("icont");
  line("bool " + cont + " = false;");
  std::string L = pre_ + "L", Cl = pre_ + "Cl", Ol = pre_ + "Ol";
  int n = lights_ ? static_cast<int>(lights_->size()) : 0;
  bool cached = cacheLightsAtP_ && isGlobalP(*s.exprs[illuminancePosition(s)]);
  if (head.cone && !cached) line("slvk_solar_axis = slvk_normalize(" + axis + ");");
  LoopFrame frame{brk, cont, true, {}};
  for (int j = 0; j < n; ++j) {
    if ((*lights_)[j]->ambientLight) continue;
    std::string js = std::to_string(j);
    if (std::string c = categoryTest(head, j); !c.empty()) line("if " + c);
    if (cached) {
      // The lights at P were evaluated once at the start of the kernel.
      line("if (!" + brk + " && slvk_lc_lit_" + js + ") do {");
      line("  " + L + " = slvk_lc_L_" + js + "; " + Cl + " = slvk_lc_Cl_" + js + "; " + Ol +
           " = slvk_lc_Ol_" + js + ";");
    } else {
      std::string lt = "slvk_light_" + std::to_string(lightTypes_[j]);
      line("if (!" + brk + " && " + lt + "(slvk_light_base(" + js + "u), " + pos + ", " + L + ", " +
           Cl + ", " + Ol + ")) do {");
    }
    line("  " + L + " = -" + L + ";");
    if (head.cone) line("  if (!slvk_in_cone(" + L + ", " + axis + ", " + cosA + ")) break;");
    // The body once per light, so that lightsource() can name this light's values.
    ++indent_;
    loops_.push_back({brk, cont, true, {}});
    int savedLight = currentLight_;
    currentLight_ = j;
    branch(*s.body[0]);
    currentLight_ = savedLight;
    frame = loops_.back();
    loops_.pop_back();
    --indent_;
    line("} while (false);");
  }
  --indent_;
  line("}");
  afterLoop(frame);
}

void Emitter::maskedIlluminance(const Stmt& s) {
  std::string run = tmp("irun"), iter = tmp("iiter"), outer = mask_;
  IlluminanceHead head = illuminanceHead(s);
  line("bool " + run + " = " + activeMask() + ";");
  if (head.cone) line("slvk_solar_axis = slvk_normalize(" + head.axis + ");");
  std::string L = pre_ + "L", Cl = pre_ + "Cl", Ol = pre_ + "Ol";
  int n = lights_ ? static_cast<int>(lights_->size()) : 0;
  for (int j = 0; j < n; ++j) {
    if ((*lights_)[j]->ambientLight) continue;
    std::string js = std::to_string(j);
    std::string lt = "slvk_light_" + std::to_string(lightTypes_[j]);
    line("{");
    ++indent_;
    line("bool " + iter + js + " = " + lt + "(slvk_light_base(" + js + "u), " + head.pos + ", " +
         L + ", " + Cl + ", " + Ol + ");");
    line(L + " = -" + L + ";");
    std::string it = iter + js;
    if (std::string c = categoryTest(head, j); !c.empty()) line(it + " = " + it + " && " + c + ";");
    if (head.cone)
      line(it + " = " + it + " && slvk_in_cone(" + L + ", " + head.axis + ", " + head.cosA + ");");
    line(it + " = " + it + " && " + run + ";");
    mloops_.push_back({run, it, false});
    mask_ = "true";
    openMasks_.push_back(run);
    openMasks_.push_back(it);
    int savedLight = currentLight_;
    currentLight_ = j;
    maskedStmt(*s.body[0]);
    currentLight_ = savedLight;
    openMasks_.pop_back();
    openMasks_.pop_back();
    mloops_.pop_back();
    mask_ = outer;
    --indent_;
    line("}");
  }
  --indent_;
  line("}");
}

void Emitter::lightStatement(const Stmt& s) {
  std::string L = pre_ + "L", Ps = pre_ + "Ps";
  line("{");
  ++indent_;
  std::string test = "true";
  if (s.kind == StmtKind::Illuminate) {
    std::string from = tmp("from");
    line("vec3 " + from + " = " + conv(*s.exprs[0], T(Base::Point)) + ";");
    line(L + " = " + Ps + " - " + from + ";");
    if (s.exprs.size() == 3)
      test = "slvk_in_cone(" + L + ", " + conv(*s.exprs[1], T(Base::Vector)) + ", cos(" +
             conv(*s.exprs[2], T(Base::Float)) + "))";
  } else {
    if (s.exprs.size() == 2)
      line(L + " = " + conv(*s.exprs[0], T(Base::Vector)) + ";");
    else
      line(L + " = -slvk_solar_axis;");  // from everywhere: along the asking axis
  }
  if (s.masked || !mask_.empty()) {
    // The body takes derivatives (or sits in predicated code): every point runs it;
    // writes are kept for the points inside the cone and active around it.
    std::string m = tmp("lit"), outer = mask_;
    line("bool " + m + " = " + (outer.empty() ? std::string("true") : activeMask()) + " && " +
         test + ";");
    line(pre_ + "lit = " + pre_ + "lit || " + m + ";");
    mask_ = m;
    openMasks_.push_back(m);
    maskedStmt(*s.body[0]);
    openMasks_.pop_back();
    mask_ = outer;
  } else {
    line("if (" + test + ") {");
    line("  " + pre_ + "lit = true;");
    ++indent_;
    branch(*s.body[0]);
    --indent_;
    line("}");
  }
  --indent_;
  line("}");
}

}  // namespace slc
