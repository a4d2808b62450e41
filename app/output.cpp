#include "app/output.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <stdexcept>

namespace vibrocoat::app {

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  const std::filesystem::path tmp =
      path.parent_path() / fmt::format(".{}.tmp{}", path.filename().string(), ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << content;
    out.flush();
    if (!out) {
      std::filesystem::remove(tmp);
      throw std::runtime_error("cannot write " + path.string());
    }
  }
  std::filesystem::rename(tmp, path);
}

std::string json_escape(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) out += fmt::format("\\u{:04x}", c);
        else out += c;
    }
  }
  return out + "\"";
}

std::string json_number(double x) {
  if (std::isnan(x)) return "null";
  if (std::isinf(x)) return x > 0 ? "\"inf\"" : "\"-inf\"";
  return fmt::format("{:.17g}", x);
}

JsonObject& JsonObject::add(const std::string& key, double value) {
  fields_.emplace_back(key, json_number(value));
  return *this;
}
JsonObject& JsonObject::add(const std::string& key, long value) {
  fields_.emplace_back(key, std::to_string(value));
  return *this;
}
JsonObject& JsonObject::add(const std::string& key, bool value) {
  fields_.emplace_back(key, value ? "true" : "false");
  return *this;
}
JsonObject& JsonObject::add(const std::string& key, const std::string& value) {
  fields_.emplace_back(key, json_escape(value));
  return *this;
}
JsonObject& JsonObject::add_raw(const std::string& key, const std::string& json) {
  fields_.emplace_back(key, json);
  return *this;
}

std::string JsonObject::str(int indent) const {
  const std::string pad(indent, ' ');
  const std::string sep = indent ? "\n" : "";
  std::string out = "{" + sep;
  for (size_t i = 0; i < fields_.size(); ++i) {
    out += pad + json_escape(fields_[i].first) + ": " + fields_[i].second;
    out += (i + 1 < fields_.size() ? "," : "") + sep;
  }
  return out + "}";
}

bool run_plot_script(const std::string& script, const std::vector<std::string>& args) {
  const char* env = std::getenv("VIBROCOAT_SCRIPTS");
  const std::string dir = env ? env : VIBROCOAT_SCRIPTS_DIR;
  // Debian's interpreter, where python3-matplotlib lives (a PATH python3 may be another one).
  const char* py_env = std::getenv("VIBROCOAT_PYTHON");
  const std::string python = py_env                                             ? py_env
                             : std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3"
                                                                            : "python3";
  std::string cmd = python + " '" + dir + "/" + script + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " >/dev/null";
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "vibrocoat: warning: plot " << script << " failed (is python3-matplotlib "
                 "installed? run scripts/setup.sh)\n";
    return false;
  }
  return true;
}

}  // namespace vibrocoat::app
