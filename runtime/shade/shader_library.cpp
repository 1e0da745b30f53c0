#include "shade/shader_library.h"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#ifndef SLVK_BUILTIN_SHADER_DIR
#define SLVK_BUILTIN_SHADER_DIR "shaders"
#endif

namespace slvk {

namespace fs = std::filesystem;

namespace {
// A name the file system refuses (too long, say) names no shader; it is not thrown.
bool isFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}
}  // namespace

ShaderLibrary::ShaderLibrary(std::vector<std::string> searchPath) : path_(std::move(searchPath)) {
  if (const char* env = std::getenv("SLVK_SHADERPATH")) {
    std::stringstream ss(env);
    std::string dir;
    while (std::getline(ss, dir, ':'))
      if (!dir.empty()) path_.push_back(dir);
  }
  path_.push_back(SLVK_BUILTIN_SHADER_DIR);
}

void ShaderLibrary::setSearchPath(const std::string& list) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::stringstream ss(list);
  std::string dir;
  std::vector<std::string> dirs;
  while (std::getline(ss, dir, ':'))
    if (!dir.empty() && dir != "&" && dir != "@") dirs.push_back(dir);
  path_.insert(path_.begin(), dirs.begin(), dirs.end());
  failures_.clear();  // a shader missing before may be found now
}

std::shared_ptr<const slc::ShaderInterface> ShaderLibrary::reload(const std::string& name,
                                                                  const std::string& file,
                                                                  std::string& error) {
  std::string found = file;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (found.empty()) {
      std::string f = fs::path(name).extension() == ".sl" ? name : name + ".sl";
      for (const auto& dir : path_)
        if (isFile(fs::path(dir) / f)) {
          found = (fs::path(dir) / f).string();
          break;
        }
    }
  }
  if (found.empty() || !isFile(found)) {
    error =
        "shader '" + name + "' not found" + (file.empty() ? " on the search path" : " at " + file);
    return nullptr;
  }
  slc::CompileOptions opts;
  opts.includeDirs = path_;
  slc::CompileResult r = slc::compileFile(found, opts, strings_);
  if (!r.shader) {
    error = "shader '" + name + "' does not compile (the last good one stays):\n" + r.diagnostics;
    return nullptr;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  cache_[name] = r.interface;
  failures_.erase(name);
  return r.interface;
}

std::shared_ptr<const slc::ShaderInterface> ShaderLibrary::find(const std::string& name,
                                                                std::string& error) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++probes_;
  auto it = cache_.find(name);
  if (it != cache_.end()) return it->second;
  auto f = failures_.find(name);
  if (f != failures_.end()) {
    error = f->second;
    return nullptr;
  }
  ++misses_;
  std::string file = name;
  if (fs::path(file).extension() != ".sl") file += ".sl";
  std::string found;
  if (fs::path(file).is_absolute() && isFile(file)) found = file;
  for (const auto& dir : path_) {
    if (!found.empty()) break;
    fs::path p = fs::path(dir) / file;
    if (isFile(p)) found = p.string();
  }
  if (found.empty()) {
    error = "shader '" + name + "' not found on the search path";
    failures_[name] = error;
    return nullptr;
  }
  slc::CompileOptions opts;
  opts.includeDirs = path_;
  auto t0 = std::chrono::steady_clock::now();
  slc::CompileResult r = slc::compileFile(found, opts, strings_);
  compileSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.shader) {
    error = "shader '" + name + "' does not compile:\n" + r.diagnostics;
    failures_[name] = error;
    return nullptr;
  }
  cache_[name] = r.interface;
  if (r.warnings > 0) warnings_[name] = r.diagnostics;
  return r.interface;
}

std::string ShaderLibrary::takeWarnings(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = warnings_.find(name);
  if (it == warnings_.end()) return "";
  std::string w = std::move(it->second);
  warnings_.erase(it);
  return w;
}

}  // namespace slvk
